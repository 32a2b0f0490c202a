"""Fourier blocks of a block-circulant subdivision matrix, the sector symbol B(omega), and dihedral real blocks.

With the labelling sector after sector, S commutes with the rotation of
sectors, and the mode-j vectors x_(k,p) = omega^(jk) y_p (omega = zeta_n)
are invariant: S acts on them by the block
    S^_j[p, q] = sum_k S[(0,p), (k,q)] omega^(jk)
(umlauf2000 §3, with the sign convention that makes (3.1) an eigenvector).
The centre is fixed by the rotation and appears in block 0 only. Since S is
real, S^_(n-j) = conj(S^_j).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from flint import fmpq, fmpq_poly

from rigsub.exact.cyclotomic import Cyclo, CyclotomicField, Exact, exact_is_zero, exact_sum, simplify
from rigsub.exact.linalg import ExactMatrix
from rigsub.exact.symbol import LaurentMatrix, SymbolSpectrum
from rigsub.subdivision.circulant import CirculantRule
from rigsub.subdivision.lattice import CENTER
from rigsub.subdivision.matrix import SubdivisionMatrix


def _sector_couplings(matrix: SubdivisionMatrix) -> dict[tuple[int, int], dict[int, Exact]]:
    """For sector-0 rows p and sector columns q: the weights S[(0,p),(k,q)] by sector offset k (the couplings of a
    circulant part left out: its rule gives them)."""
    n = matrix.valence
    position = {p: i for i, p in enumerate(matrix.sector_labels)}
    circulant = {(p, q) for p, q, _ in matrix.circulant}
    couplings: dict[tuple[int, int], dict[int, Exact]] = {}
    for i, row in enumerate(matrix.sector_rows):
        for label, w in row.items():
            if label == CENTER:
                continue
            s, cx, cy = label
            key = (i, position[(cx, cy)])
            if key not in circulant:
                couplings.setdefault(key, {})[s % n] = w
    return couplings


_CORRECTED: dict[tuple[LaurentMatrix, tuple[tuple[int, int, int, int], ...]], LaurentMatrix] = {}
_CORRECTED_LIMIT = 64
"""Symbols corrected at a circulant's frequencies, by the symbol and the corrections (the same at every valence
whose symbol and transform coincide: built, hashed and factorised once); bounded."""


@dataclass(frozen=True)
class SectorFamily:
    """S^_j = B(zeta_n^j) + sum over the circulant parts (p, q, rule) of (hat w_j - fixed) E_pq, for every j (j = 0
    without the centre's row and column), with B a Laurent matrix of rational coefficients: a circulant's coupling is
    the constant ``fixed`` in B, and departs from it only at the rule's frequencies (rigsub.subdivision.circulant)."""

    symbol: LaurentMatrix
    circulant: tuple[tuple[int, int, CirculantRule], ...] = ()

    def symbol_at(self, n: int, j: int) -> LaurentMatrix:
        """A Laurent matrix B_j of rational coefficients with S^_j = B_j(zeta_n^j) at this j (j = 0 without the
        centre): B where no circulant departs, else B with each departing coupling's constant moved to the rule's
        transform at j (the same matrix at every valence where the transform is the same, e.g. Doo–Sabin's lambda
        at j = +-1)."""
        deltas = [(p, q, rule.transform(n, j) - rule.fixed) for p, q, rule in self.circulant]
        if all(delta == 0 for _, _, delta in deltas):
            return self.symbol
        key = (self.symbol, tuple((p, q, int(d.p), int(d.q)) for p, q, d in deltas))
        corrected = _CORRECTED.get(key)
        if corrected is None:
            entries = self.symbol.as_dict()
            for p, q, delta in deltas:
                terms = entries.setdefault((p, q), {})
                terms[0] = terms.get(0, fmpq(0)) + delta
            corrected = LaurentMatrix.build(self.symbol.size, entries)
            if len(_CORRECTED) >= _CORRECTED_LIMIT:
                _CORRECTED.clear()
            _CORRECTED[key] = corrected
        return corrected

    def rows_at(self, n: int, j: int) -> list[dict[int, Exact]]:
        """The rows of the sector-0 part of S^_j, exactly: O(1) exact work per circulant coupling."""
        rows = self.symbol.rows_at(n, j)
        for p, q, rule in self.circulant:
            delta = rule.transform(n, j) - rule.fixed
            if delta != 0:
                total = simplify(rows[p].get(q, fmpq(0)) + delta)
                if exact_is_zero(total):
                    rows[p].pop(q, None)
                else:
                    rows[p][q] = total
        return rows


def sector_family(matrix: SubdivisionMatrix) -> SectorFamily | None:
    """The family of the sector-0 blocks when every sector weight outside circulant parts is rational (sector offsets
    k taken in (-n/2, n/2], so B is the same Laurent matrix for every valence whose sector stencils and circulant
    rules coincide); None otherwise. O(n) once per valence (the circulant rows' dense weights are skipped, not
    summed)."""
    regular = matrix.regular_symbol
    if regular is not None:
        return SectorFamily(regular)
    n = matrix.valence
    entries: dict[tuple[int, int], dict[int, fmpq]] = {}
    for key, by_sector in _sector_couplings(matrix).items():
        terms: dict[int, fmpq] = {}
        for k, w in by_sector.items():
            if isinstance(w, Cyclo):
                return None
            e = k if 2 * k <= n else k - n
            terms[e] = terms.get(e, fmpq(0)) + w
        entries[key] = terms
    for p, q, rule in matrix.circulant:
        entries.setdefault((p, q), {})[0] = rule.fixed
    return SectorFamily(LaurentMatrix.build(len(matrix.sector_labels), entries), matrix.circulant)


def fourier_block(matrix: SubdivisionMatrix, j: int, family: SectorFamily | None = None) -> ExactMatrix:
    """The exact block S^_j over Q(zeta_n); block 0 carries the centre as its first row and column. With the
    matrix's ``family`` (sector_family, given or derived), O(1) exact work per entry; else each entry sums its n
    sector weights."""
    n = matrix.valence
    offset = 1 if (matrix.has_center and j % n == 0) else 0
    size = len(matrix.sector_labels) + offset
    rows: list[dict[int, Exact]] = [{} for _ in range(size)]
    if family is None and matrix.regular_symbol is not None:
        family = SectorFamily(matrix.regular_symbol)
    if family is not None:
        for p, symbol_row in enumerate(family.rows_at(n, j)):
            rows[p + offset] = {q + offset: w for q, w in symbol_row.items()}
    else:
        field = CyclotomicField.of(n)
        for (p, q), by_sector in _sector_couplings(matrix).items():
            rows[p + offset][q + offset] = _mode_sum(field, j, by_sector)
        for p, q, rule in matrix.circulant:
            rows[p + offset][q + offset] = rule.transform(n, j)
    if offset:
        centre = matrix.centre_row
        assert centre is not None
        position = matrix.sector_position
        rows[0][0] = centre.get(CENTER, fmpq(0))
        by_column: dict[int, list[Exact]] = {}
        for label, w in centre.items():
            if label != CENTER:
                by_column.setdefault(position[(label[1], label[2])] + 1, []).append(w)
        for column, weights in by_column.items():
            rows[0][column] = exact_sum(weights)
        for p, row in enumerate(matrix.sector_rows):
            to_centre = row.get(CENTER)
            if to_centre is not None:
                rows[p + 1][0] = to_centre
    return ExactMatrix(size, rows)


def _mode_sum(field: CyclotomicField, j: int, by_sector: dict[int, Exact]) -> Exact:
    """sum_k w_k zeta_n^(jk), exactly: the rational weights as one element of Q(zeta_n); the products of the others
    taken in Q[x] (zeta_n = x) and their sum reduced modulo the n-th cyclotomic polynomial once, not after every
    product (reduction is a ring homomorphism, and the reduced form is canonical: the same element)."""
    n = field.order
    rational: dict[int, fmpq] = {}
    products = fmpq_poly([])
    irrational = False
    for k, w in by_sector.items():
        e = (j * k) % n
        if isinstance(w, Cyclo):
            if w.field.order != n:
                raise ValueError(f"cannot mix Q(zeta_{n}) and Q(zeta_{w.field.order})")
            products += w.poly.left_shift(e)
            irrational = True
        else:
            rational[e] = rational.get(e, fmpq(0)) + w
    base: Exact = field.from_exponents(rational) if set(rational) - {0} else rational.get(0, fmpq(0))
    if not irrational:
        return simplify(base)
    return simplify(field.element(products) + base)


def sector_symbol(matrix: SubdivisionMatrix) -> LaurentMatrix | None:
    """B(omega) with S^_j = B(zeta_n^j) for every j != 0, when all sector weights are rational and no circulant part
    departs from B (sector_family); else None.

    Sector offsets k are taken in (-n/2, n/2], so B is the same Laurent matrix
    for every valence whose sector stencils coincide.
    """
    family = sector_family(matrix)
    if family is None or family.circulant:
        return None
    return family.symbol


@lru_cache(maxsize=64)
def symbol_spectrum(symbol: LaurentMatrix) -> SymbolSpectrum:
    """The exact factorisation of a symbol, shared by every valence with the same sector stencils."""
    return SymbolSpectrum(symbol)


def dihedral_real_block(matrix: SubdivisionMatrix, j: int) -> ExactMatrix:
    """A real matrix similar to S^_j, exactly, over Q(zeta_4n) (dihedral symmetry).

    The reflection R and complex conjugation together map mode j to itself;
    their fixed vectors y_p = theta_p z_p with theta_p = zeta_2n^(j(1 - [p on ray E_0]))
    and z_p = conj(z_(sigma p)) (sigma swaps the chart coordinates) form a real
    form of the mode-j space that S preserves. In the real coordinates
    (z_p real on rays and the bisector; (Re z_p, Im z_p) for a pair
    {p, sigma p}) the block is real, so its characteristic polynomial is real.
    """
    n = matrix.valence
    big = CyclotomicField.of(4 * n)
    block = fourier_block(matrix, j)
    offset = block.size - len(matrix.sector_labels)
    coords = [None] * offset + list(matrix.sector_labels)
    theta: list[Exact] = []
    for c in coords:
        on_ray = c is not None and c[1] == 0
        theta.append(fmpq(1) if (c is None or on_ray) else big.zeta(2 * j))
    # real coordinates: singles (fixed by sigma) and pairs (p, sigma p)
    position = {c: i for i, c in enumerate(coords) if c is not None}
    basis: list[tuple[int, ...]] = []
    seen: set[int] = set()
    for i, c in enumerate(coords):
        if i in seen:
            continue
        partner = i if (c is None or c[1] == 0 or c[0] == c[1]) else position[(c[1], c[0])]
        seen |= {i, partner}
        basis.append((i,) if partner == i else (i, partner))
    i_unit = big.zeta(n)
    size = block.size
    # columns of T: real coordinate -> z vector
    t_cols: list[dict[int, Exact]] = []
    for group in basis:
        if len(group) == 1:
            t_cols.append({group[0]: fmpq(1)})
        else:
            p, q = group
            t_cols.append({p: fmpq(1), q: fmpq(1)})
            t_cols.append({p: i_unit, q: -i_unit})
    embedded = [[_embed(block.entry(r, c), big) for c in range(size)] for r in range(size)]
    # M = T^-1 Theta^-1 B Theta T ; compute B' = Theta^-1 B Theta then apply T
    b_prime = [[simplify(embedded[r][c] * theta[c] * _inv(theta[r])) for c in range(size)] for r in range(size)]
    image = []
    for col in t_cols:
        image.append([simplify(sum((b_prime[r][k] * v for k, v in col.items()), fmpq(0))) for r in range(size)])
    rows: list[dict[int, Exact]] = [{} for _ in range(size)]
    for out_col, vec in enumerate(image):
        out_row = 0
        for group in basis:
            if len(group) == 1:
                rows[out_row][out_col] = vec[group[0]]
                out_row += 1
            else:
                p, q = group
                rows[out_row][out_col] = simplify((vec[p] + vec[q]) * fmpq(1, 2))
                rows[out_row + 1][out_col] = simplify((vec[p] - vec[q]) * fmpq(1, 2) * _inv(i_unit))
                out_row += 2
    return ExactMatrix(size, rows)


def _inv(x: Exact) -> Exact:
    return simplify(x.inverse()) if isinstance(x, Cyclo) else fmpq(1) / x


def _embed(x: Exact, big: CyclotomicField) -> Exact:
    """Q(zeta_m) -> Q(zeta_M) for m | M (zeta_m = zeta_M^(M/m))."""
    if not isinstance(x, Cyclo):
        return x
    ratio = big.order // x.field.order
    return simplify(big.from_exponents({ratio * e: c for e, c in enumerate(x.poly.coeffs())}))


__all__ = ["SectorFamily", "dihedral_real_block", "fourier_block", "sector_family", "sector_symbol", "symbol_spectrum"]
