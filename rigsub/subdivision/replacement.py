"""Eigenvalue replacement in one Fourier block, exactly, and S rebuilt from changed blocks (umlauf2005 Procedure 6.4).

Let B = S^_j with characteristic polynomial chi, and let T = prod f_i^(m_i) collect the roots to replace (each f_i
square-free and real, m_i the exact multiplicity of its roots in chi, T coprime to rest = chi / T). With
e = rest (rest^-1 mod T), E = e(B) is the spectral projector onto W = ker T(B), the generalised eigenspace of the
replaced roots; B = B (I - E) + B E, and every eigenvector outside W lies in the image of I - E.

* ``keep_eigenvectors``: B' = B (I - E) + r(B) E with r = c_i mod f_i^(m_i) (Chinese remainders): every root of f_i
  becomes c_i, on W as c_i I (no Jordan block), and every eigenvector of B is kept -- Procedure 6.4 proper. The new
  values must lie in Q(zeta_n), the field of the block.
* ``replace_on_subspace``: B' = B (I - E) + K C G E, K a basis of W, G K = I, C a real matrix with the new
  characteristic polynomial: the invariant subspace W and every eigenvector outside it are kept, the eigenvalues
  on W become the roots of the new polynomial, which need not lie in Q(zeta_n) (Catmull-Clark's lambda^2 lies in a
  quadratic extension: only an exact matrix over Q(zeta_n) with that characteristic polynomial exists on W, not
  one with W's old eigenvectors). K is a Krylov basis w, Bw, ... when W is cyclic (then B' - B has rank 1 and C is
  the companion matrix), else any basis with C block diagonal (semisimple).

S stays real and reflection symmetric: the reflection R (sector s -> -s-1, (x, y) -> (y, x)) maps mode j to mode -j,
so J = conj o R maps block j to itself and commutes with B; K is built from J-fixed vectors (for the real blocks
j = 0 and n/2, from real vectors fixed or negated by R), which makes B' commute with J. The change of block j
(0 < j < n/2) is applied to block n - j conjugated; the sector couplings change by (1/n) sum_j omega^(-jm) (B'_j -
B_j), a real matrix (umlauf2000 §3).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence

from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, CyclotomicField, Exact, exact_is_zero, simplify
from rigsub.exact.linalg import ExactMatrix
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.errors import SchemeError
from rigsub.subdivision.fourier import fourier_block
from rigsub.subdivision.lattice import CENTER
from rigsub.subdivision.matrix import SubdivisionMatrix

Vector = list[Exact]
Z = FieldPoly([fmpq(0), fmpq(1)])


def inverse(x: Exact) -> Exact:
    """1 / x for a nonzero exact number (rational or element of Q(zeta_n)), exactly."""
    return simplify(x.inverse()) if isinstance(x, Cyclo) else fmpq(1) / x


def conjugate(x: Exact) -> Exact:
    """The complex conjugate of an exact number, exactly (a rational is its own)."""
    return x.conjugate() if isinstance(x, Cyclo) else x


def is_real_poly(p: FieldPoly) -> bool:
    """All coefficients real (the block's characteristic polynomial is: S commutes with the reflection)."""
    return all(not isinstance(c, Cyclo) or c.is_real() for c in p.coeffs)


def multiplicity(chi: FieldPoly, factor: FieldPoly) -> int:
    """The largest m with factor^m | chi; SchemeError when factor's roots do not all have that multiplicity."""
    count, rest = 0, chi
    while True:
        quotient, remainder = rest.divmod(factor)
        if not remainder.is_zero():
            break
        rest, count = quotient, count + 1
    if count == 0:
        raise SchemeError(f"{factor} does not divide the block's characteristic polynomial")
    if rest.gcd(factor).degree > 0:
        raise SchemeError(f"the roots of {factor} have different multiplicities in the block")
    return count


@dataclasses.dataclass(frozen=True)
class Projector:
    """The spectral projector E = e(B) onto W = ker T(B) and what it is made of."""

    block: ExactMatrix
    target: FieldPoly
    rest: FieldPoly
    matrix: ExactMatrix

    @property
    def dimension(self) -> int:
        """dim W = deg T: the sum of the algebraic multiplicities of the replaced roots."""
        return self.target.degree


def projector(block: ExactMatrix, factors: Sequence[FieldPoly]) -> Projector:
    """E onto the generalised eigenspace of the roots of ``factors`` (distinct, monic, square-free, pairwise
    coprime); SchemeError when they are not eigenvalues or share a factor."""
    chi = block.charpoly()
    target = FieldPoly([fmpq(1)])
    for factor in factors:
        target = target * power(factor, multiplicity(chi, factor))
    rest, remainder = chi.divmod(target)
    if not remainder.is_zero() or rest.gcd(target).degree > 0:
        raise SchemeError("the replaced eigenvalues are not separated from the block's other eigenvalues")
    idempotent = (rest * rest.inverse_mod(target)) % chi
    return Projector(block, target, rest, block.evaluate_poly(idempotent))


def power(p: FieldPoly, k: int) -> FieldPoly:
    """p^k for k >= 0, exactly (1 for k = 0)."""
    out = FieldPoly([fmpq(1)])
    for _ in range(k):
        out = out * p
    return out


def crt(residues: Sequence[tuple[FieldPoly, FieldPoly]]) -> FieldPoly:
    """r with r = a_i mod m_i for pairwise coprime moduli m_i (Chinese remainders, exactly)."""
    r, modulus = FieldPoly([]), FieldPoly([fmpq(1)])
    for a, m in residues:
        correction = ((a - r) * modulus.inverse_mod(m)) % m
        r, modulus = r + modulus * correction, modulus * m
    return r % modulus


def keep_eigenvectors(block: ExactMatrix, targets: Sequence[tuple[FieldPoly, Exact]]) -> ExactMatrix:
    """B' = B (I - E) + r(B) E: every root of each factor becomes its value (semisimple), every eigenvector of B
    kept (umlauf2005 Procedure 6.4; the module docstring)."""
    factors = [f for f, _ in targets]
    e = projector(block, factors)
    chi = e.target * e.rest
    residues = []
    for f, value in targets:
        residues.append((FieldPoly([value]), power(f, multiplicity(chi, f))))
    r = crt(residues)
    kept = block @ identity_minus(e.matrix)
    return kept + block.evaluate_poly(r) @ e.matrix


def identity_minus(m: ExactMatrix) -> ExactMatrix:
    """I - M, exactly."""
    return (-m).shifted(fmpq(-1))


def apply(m: ExactMatrix, v: Sequence[Exact]) -> Vector:
    """The product M v, exactly."""
    return [simplify(sum((w * v[k] for k, w in row.items()), fmpq(0))) for row in m.rows]


class BlockReflection:
    """The reflection R on the coordinates of block j: (R y)_p = omega^(j s_p) y_(q_p) where R maps the sector-0
    point p to (s_p, q_p) (the centre to itself); R maps mode j to mode -j, J = conj o R maps mode j to itself."""

    def __init__(self, matrix: SubdivisionMatrix, j: int) -> None:
        n = matrix.valence
        self.real = j % n == 0 or 2 * (j % n) == n
        field = CyclotomicField.of(n)
        offset = 1 if (matrix.has_center and j % n == 0) else 0
        position = {p: i + offset for i, p in enumerate(matrix.sector_labels)}
        self.image: list[tuple[int, Exact]] = [(0, fmpq(1))] * offset
        for x, y in matrix.sector_labels:
            label = matrix.charts.reflect((0, x, y))
            assert label != CENTER
            s, qx, qy = label
            self.image.append((position[(qx, qy)], simplify(field.zeta(j * s)) if (j * s) % n else fmpq(1)))
        self.unit = field.zeta(1)

    def reflect(self, v: Sequence[Exact]) -> Vector:
        """R v, exactly: (R v)_p = omega^(j s_p) v_(q_p) (the class docstring)."""
        return [simplify(phase * v[q]) for q, phase in self.image]

    def fixed_candidates(self, v: Sequence[Exact]) -> list[Vector]:
        """Vectors fixed by J (blocks 0 < j < n/2), or real vectors fixed or negated by R (blocks 0, n/2), made from
        v: the pieces a basis of W compatible with the reflection is chosen from."""
        if self.real:
            r = self.reflect(v)
            return [_combine(v, r, 1), _combine(v, r, -1)]
        out = []
        for scale in (fmpq(1), self.unit):
            u = [simplify(scale * a) for a in v]
            ju = [conjugate(a) for a in self.reflect(u)]
            out.append(_combine(u, ju, 1))
        return out


def companion(poly: FieldPoly) -> list[list[Exact]]:
    """The companion matrix of a monic polynomial (z^d = -sum c_k z^k on the basis 1, z, ..., z^(d-1))."""
    d = poly.degree
    c = poly.monic().coeffs
    out: list[list[Exact]] = [[fmpq(0)] * d for _ in range(d)]
    for i in range(1, d):
        out[i][i - 1] = fmpq(1)
    for i in range(d):
        out[i][d - 1] = simplify(-c[i])
    return out


def block_diagonal(parts: Sequence[list[list[Exact]]]) -> list[list[Exact]]:
    """The dense block-diagonal matrix with the square ``parts`` on its diagonal, in order (exact zeros elsewhere)."""
    d = sum(len(p) for p in parts)
    out: list[list[Exact]] = [[fmpq(0)] * d for _ in range(d)]
    at = 0
    for p in parts:
        for i, row in enumerate(p):
            for k, v in enumerate(row):
                out[at + i][at + k] = v
        at += len(p)
    return out


def _independent(vectors: Sequence[Vector]) -> list[int]:
    """Indices of a maximal independent subset (exact Gaussian elimination, in order)."""
    basis: list[tuple[int, Vector]] = []
    chosen: list[int] = []
    for index, v in enumerate(vectors):
        w = list(v)
        for pivot, b in basis:
            if not exact_is_zero(w[pivot]):
                t = simplify(w[pivot] * inverse(b[pivot]))
                w = [simplify(x - t * y) for x, y in zip(w, b, strict=True)]
        lead = next((k for k, x in enumerate(w) if not exact_is_zero(x)), None)
        if lead is not None:
            basis.append((lead, w))
            chosen.append(index)
    return chosen


def _solve_square(a: list[list[Exact]]) -> list[list[Exact]]:
    """The inverse of an invertible exact square matrix (Gauss-Jordan)."""
    d = len(a)
    m = [list(row) + [fmpq(1) if i == k else fmpq(0) for k in range(d)] for i, row in enumerate(a)]
    for col in range(d):
        pivot = next(r for r in range(col, d) if not exact_is_zero(m[r][col]))
        m[col], m[pivot] = m[pivot], m[col]
        inv = inverse(m[col][col])
        m[col] = [simplify(x * inv) for x in m[col]]
        for r in range(d):
            if r != col and not exact_is_zero(m[r][col]):
                t = m[r][col]
                m[r] = [simplify(x - t * y) for x, y in zip(m[r], m[col], strict=True)]
    return [row[d:] for row in m]


def replace_on_subspace(
    block: ExactMatrix, reflection: BlockReflection, factors: Sequence[FieldPoly], new: Sequence[FieldPoly]
) -> ExactMatrix:
    """B' = B (I - E) + K C G E: on W (the generalised eigenspace of the roots of ``factors``) the eigenvalues
    become the roots of the real polynomials ``new`` (total degree dim W), W and every eigenvector outside it kept
    (the module docstring). SchemeError when no basis of W is compatible with the reflection."""
    e = projector(block, factors)
    d = e.dimension
    target = FieldPoly([fmpq(1)])
    for p in new:
        if not is_real_poly(p):
            raise SchemeError(f"the new characteristic polynomial {p} is not real")
        target = target * p.monic()
    if target.degree != d:
        raise SchemeError(f"{target.degree} new eigenvalues for a {d}-dimensional eigenspace")
    columns = [[e.matrix.entry(i, k) for i in range(block.size)] for k in range(block.size)]
    candidates = [c for column in columns for c in reflection.fixed_candidates(column) if any(map(_nonzero, c))]
    basis = _krylov(block, candidates, d) if target.gcd(target.derivative()).degree == 0 else None
    if basis is not None:
        inner = companion(target)
    else:
        basis = _parity_basis(candidates, d, reflection)
        inner = block_diagonal([companion(p) for p in new])
    k = [[basis[c][i] for c in range(d)] for i in range(block.size)]
    rows = _independent([[k[i][c] for c in range(d)] for i in range(block.size)])[:d]
    pivots = _solve_square([[k[i][c] for c in range(d)] for i in rows])
    kc = [[_dot(k[i], [inner[a][b] for a in range(d)]) for b in range(d)] for i in range(block.size)]
    kcg: list[dict[int, Exact]] = []
    for i in range(block.size):
        row: dict[int, Exact] = {}
        for c, r in enumerate(rows):
            v = _dot(kc[i], [pivots[b][c] for b in range(d)])
            if not exact_is_zero(v):
                row[r] = v
        kcg.append(row)
    new_part = ExactMatrix(block.size, kcg) @ e.matrix
    return block @ identity_minus(e.matrix) + new_part


def _dot(a: Sequence[Exact], b: Sequence[Exact]) -> Exact:
    return simplify(sum((x * y for x, y in zip(a, b, strict=True)), fmpq(0)))


def _combine(a: Sequence[Exact], b: Sequence[Exact], sign: int) -> Vector:
    return [simplify(x + y) if sign > 0 else simplify(x - y) for x, y in zip(a, b, strict=True)]


def _nonzero(x: Exact) -> bool:
    return not exact_is_zero(x)


def _krylov(block: ExactMatrix, candidates: Sequence[Vector], d: int) -> list[Vector] | None:
    """w, Bw, ..., B^(d-1) w for the first candidate w whose Krylov vectors are independent (W cyclic)."""
    for w in candidates:
        chain = [w]
        for _ in range(d - 1):
            chain.append(apply(block, chain[-1]))
        if len(_independent(chain)) == d:
            return chain
    return None


def _parity_basis(candidates: Sequence[Vector], d: int, reflection: BlockReflection) -> list[Vector]:
    chosen = _independent(candidates)
    if len(chosen) < d:
        raise SchemeError("no basis of the replaced eigenspace is compatible with the reflection")
    if reflection.real:
        signs = {_parity(candidates[i], reflection) for i in chosen[:d]}
        if len(signs) > 1:
            raise SchemeError(
                "the replaced eigenvectors are neither all symmetric nor all antisymmetric under the reflection"
            )
    return [candidates[i] for i in chosen[:d]]


def _parity(v: Vector, reflection: BlockReflection) -> int:
    return 1 if reflection.reflect(v) == v else -1


def rebuilt(matrix: SubdivisionMatrix, tuned: dict[int, ExactMatrix]) -> SubdivisionMatrix:
    """S with Fourier block j (0 <= j <= n/2) replaced by tuned[j] and block n - j by its conjugate: the sector
    couplings change by (1/n) sum_j omega^(-jm) (B'_j - B_j), the centre's row and column by block 0's change."""
    n = matrix.valence
    field = CyclotomicField.of(n)
    sector = matrix.sector_labels
    rows = [dict(r) for r in matrix.sector_rows]
    centre = dict(matrix.centre_row) if matrix.centre_row is not None else None

    def change(row: dict, key: object, delta: Exact) -> None:
        total = simplify(row.get(key, fmpq(0)) + delta)
        if exact_is_zero(total):
            row.pop(key, None)
        else:
            row[key] = total

    for j, new in tuned.items():
        j %= n
        block = fourier_block(matrix, j)
        offset = block.size - len(sector)
        for p in range(block.size):
            for q in set(new.rows[p]) | set(block.rows[p]):
                delta = simplify(new.entry(p, q) - block.entry(p, q))
                if exact_is_zero(delta):
                    continue
                if p < offset or q < offset:
                    _centre_change(rows, centre, sector, p, q, offset, delta, n, change)
                    continue
                for m in range(n):
                    coupling = _coupling(delta, field, j, m, n)
                    if not exact_is_zero(coupling):
                        change(rows[p - offset], (m, *sector[q - offset]), coupling)
    return dataclasses.replace(
        matrix, sector_rows=tuple(rows), centre_row=centre, shared=frozenset(), regular=None, circulant=()
    )


def _coupling(delta: Exact, field: CyclotomicField, j: int, m: int, n: int) -> Exact:
    """The change of S[(0,p),(m,q)] from a change delta of block j's entry (p, q) (and of block n - j's, conjugated)."""
    term = delta * field.zeta(-j * m) if (j * m) % n else delta
    if j == 0 or 2 * j == n:
        return simplify(term * fmpq(1, n))
    return simplify((term + conjugate(term)) * fmpq(1, n))


def _centre_change(
    rows: list[dict],
    centre: dict | None,
    sector: Sequence[tuple[int, int]],
    p: int,
    q: int,
    offset: int,
    delta: Exact,
    n: int,
    change: Callable[[dict, object, Exact], None],
) -> None:
    """Block 0's centre row and column: S[c, c], S[(0,p), c] change by the entry, S[c, (m,q)] by 1/n of it."""
    assert centre is not None
    if p == 0 and q == 0:
        change(centre, CENTER, delta)
    elif p == 0:
        for m in range(n):
            change(centre, (m, *sector[q - offset]), simplify(delta * fmpq(1, n)))
    else:
        change(rows[p - offset], CENTER, delta)
