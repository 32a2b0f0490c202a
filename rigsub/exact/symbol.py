"""Matrix families B(omega) with Laurent-polynomial entries: exact factorisation once, spectra at every root of unity.

For a symmetric scheme whose sector stencils do not depend on the valence,
the Fourier block j of the subdivision matrix is B(omega_n^j) for one fixed
matrix B of Laurent polynomials with rational coefficients (umlauf2000 §3,
the discrete Fourier transform of the block-circulant matrix). Its
characteristic polynomial factors once over Q[omega, z]; the factorisation
specialises to every omega, and the roots of distinct factors stay simple and
distinct except at the finitely many roots of unity that are zeros of a
discriminant or a resultant (found exactly as cyclotomic factors). Blocks at
those exceptional orders are left to the generic exact route.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import gcd
from typing import cast

from flint import acb, acb_mat, acb_poly, arb, ctx, fmpq, fmpq_mpoly, fmpq_mpoly_ctx, fmpq_poly, fmpz_poly

from rigsub.exact.algebraic import GUARD_BITS, AlgebraicNumber, isolate_ball_roots, isolate_roots
from rigsub.exact.cyclotomic import CyclotomicField, Exact, exact_is_zero, simplify
from rigsub.exact.eigen import Eigenvalue
from rigsub.exact.linalg import ExactMatrix
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.balls import precision
from rigsub.kernel.errors import Undecided
from rigsub.kernel.structure import berkowitz

Laurent = dict[int, fmpq]
"""A Laurent polynomial sum c_e omega^e, as a map exponent -> nonzero rational coefficient."""

_CTX = fmpq_mpoly_ctx.get(("y", "w"), "lex")
_Y, _W = _CTX.gens()


@dataclass(frozen=True)
class LaurentMatrix:
    """A square matrix of Laurent polynomials in omega with rational coefficients (sparse)."""

    size: int
    entries: tuple[tuple[tuple[int, int], tuple[tuple[int, fmpq], ...]], ...]

    @staticmethod
    def build(size: int, entries: dict[tuple[int, int], Laurent]) -> LaurentMatrix:
        """The Laurent matrix of {(row, column): {exponent: coefficient}} in canonical form (zero terms and entries
        dropped, sorted)."""
        clean = []
        for key in sorted(entries):
            terms = tuple(sorted((e, fmpq(c)) for e, c in entries[key].items() if c != 0))
            if terms:
                clean.append((key, terms))
        return LaurentMatrix(size, tuple(clean))

    def __hash__(self) -> int:
        cached: int | None = self.__dict__.get("_hash")
        if cached is None:  # numerators and denominators as ints: python-flint hashes an fmpq through Fraction (slow)
            entries = tuple((key, tuple((e, int(c.p), int(c.q)) for e, c in terms)) for key, terms in self.entries)
            cached = hash((self.size, entries))
            object.__setattr__(self, "_hash", cached)
        return cached

    def rows_at(self, order: int, power: int) -> list[dict[int, Exact]]:
        """The rows of B(zeta_order^power), exactly: rational where zeta_order^power = +-1 (the same for every order:
        built once per sign), else over Q(zeta_order)."""
        if (2 * power) % order == 0:
            return [dict(row) for row in self._rows_at_sign(-1 if (power % order) else 1)]
        rows: list[dict[int, Exact]] = [{} for _ in range(self.size)]
        field = CyclotomicField.of(order)
        for (i, j), terms in self.entries:
            reduced: dict[int, fmpq] = {}
            for e, c in terms:
                k = (power * e) % order
                reduced[k] = reduced.get(k, fmpq(0)) + c
            rows[i][j] = simplify(field.from_exponents(reduced))
        return rows

    def ball_at(self, order: int, power: int) -> acb_mat:
        """B(zeta_order^power) in balls at the working precision, entry by entry from its few Laurent terms (O(1) per
        entry, whatever the order: no element of Q(zeta_order) is formed)."""
        entries = [[acb(0)] * self.size for _ in range(self.size)]
        for (i, j), terms in self.entries:
            total = acb(0)
            for e, c in terms:
                k = (power * e) % order
                total += c * (acb(fmpq(2 * k, order)).exp_pi_i() if k else acb(1))
            entries[i][j] = total
        return acb_mat(entries)

    def _rows_at_sign(self, sign: int) -> list[dict[int, Exact]]:
        """The rational rows of B(sign), sign = +-1, computed once (not to be modified)."""
        key = f"_rows_{sign}"
        cached: list[dict[int, Exact]] | None = self.__dict__.get(key)
        if cached is None:
            cached = [{} for _ in range(self.size)]
            for (i, j), terms in self.entries:
                cached[i][j] = sum((c if sign == 1 or e % 2 == 0 else -c for e, c in terms), fmpq(0))
            object.__setattr__(self, key, cached)
        return cached

    def as_dict(self) -> dict[tuple[int, int], Laurent]:
        """The entries as {(row, column): {exponent: coefficient}}."""
        return {key: dict(terms) for key, terms in self.entries}

    def min_exponent(self) -> int:
        """The smallest exponent of omega in any entry (0 for the zero matrix)."""
        return min((e for _, terms in self.entries for e, _ in terms), default=0)

    def components(self) -> list[list[int]]:
        """The strongly connected components of the entries' nonzero pattern, in an order that makes B(omega) block
        upper triangular for every omega."""
        pattern = ExactMatrix(self.size, [{} for _ in range(self.size)])
        for (i, j), _ in self.entries:
            pattern.rows[i][j] = fmpq(1)
        return pattern.block_triangular_components()


def _univariate_in_w(p: fmpq_mpoly) -> fmpq_poly:
    coeffs: dict[int, fmpq] = {}
    for (ey, ew), c in p.to_dict().items():
        if ey:
            raise ValueError("expected a polynomial in w only")
        coeffs[ew] = fmpq(c)
    top = max(coeffs, default=-1)
    return fmpq_poly([coeffs.get(k, fmpq(0)) for k in range(top + 1)])


def cyclotomic_orders(p: fmpq_poly) -> set[int]:
    """The orders d such that the primitive d-th roots of unity are zeros of p (exact factorisation)."""
    if p.is_zero():
        raise ValueError("the zero polynomial vanishes everywhere")
    orders = set()
    for factor, _ in p.factor()[1]:
        d = int(fmpz_poly(factor.numer().coeffs()).is_cyclotomic())
        if d:
            orders.add(d)
    return orders


@dataclass(frozen=True)
class SymbolFactor:
    """An irreducible factor f(y, omega) of the characteristic polynomial of omega^s B(omega), monic in y."""

    coefficients: tuple[fmpq_poly, ...]  # coefficient of y^k as a polynomial in omega, k = 0..degree
    exponent: int

    @property
    def degree(self) -> int:
        """The degree of the factor in y."""
        return len(self.coefficients) - 1


def _monic_in_y(f: fmpq_mpoly) -> tuple[fmpq_poly, ...]:
    by_degree: dict[int, dict[int, fmpq]] = {}
    for (ey, ew), c in f.to_dict().items():
        by_degree.setdefault(ey, {})[ew] = fmpq(c)
    top = max(by_degree)
    lead = by_degree[top]
    if set(lead) != {0}:
        raise ValueError("characteristic polynomial factor is not monic in y")
    scale = fmpq(1) / lead[0]
    out = []
    for k in range(top + 1):
        terms = by_degree.get(k, {})
        deg = max(terms, default=-1)
        out.append(fmpq_poly([terms.get(e, fmpq(0)) * scale for e in range(deg + 1)]))
    return tuple(out)


def _to_mpoly(coefficients: tuple[fmpq_poly, ...]) -> fmpq_mpoly:
    terms: dict[tuple[int, ...], fmpq] = {}
    for k, c in enumerate(coefficients):
        for e, v in enumerate(c.coeffs()):
            if v != 0:
                terms[(k, e)] = v
    return _CTX.from_dict(terms)


class SymbolSpectrum:
    """The exact spectral structure of a Laurent matrix family B(omega), computed once.

    ``exceptional_orders`` is the finite set of orders d of omega at which the
    factor roots may collide or repeat; every other primitive d-th root of
    unity gets certified eigenvalues from ``eigenvalues_at``.
    """

    def __init__(self, matrix: LaurentMatrix) -> None:
        self.matrix = matrix
        self.shift = max(0, -matrix.min_exponent())
        entries = matrix.as_dict()
        collected: list[tuple[tuple[fmpq_poly, ...], int]] = []
        for component in matrix.components():
            dense = [[self._entry_poly(entries.get((i, j))) for j in component] for i in component]
            coeffs = berkowitz(dense, _CTX.from_dict({}), _CTX.from_dict({(0, 0): 1}))
            n = len(component)
            chi = sum((c * _Y ** (n - k) for k, c in enumerate(coeffs)), _CTX.from_dict({}))
            for f, e in chi.factor()[1]:
                key = _monic_in_y(f)
                for idx, (seen, mult) in enumerate(collected):
                    if seen == key:
                        collected[idx] = (seen, mult + int(e))
                        break
                else:
                    collected.append((key, int(e)))
        self.factors = tuple(SymbolFactor(c, e) for c, e in collected)
        self._balls: dict[int, list[list[acb_poly]]] = {}
        self._linear_roots = tuple(LinearRoot(f, self.shift) if f.degree == 1 else None for f in self.factors)
        self.exceptional_orders = frozenset(self._exceptional_orders())

    def _entry_poly(self, terms: Laurent | None) -> fmpq_mpoly:
        if not terms:
            return _CTX.from_dict({})
        return _CTX.from_dict(cast(dict[tuple[int, ...], fmpq], {(0, e + self.shift): c for e, c in terms.items()}))

    def _exceptional_orders(self) -> set[int]:
        orders: set[int] = set()
        polys = [_to_mpoly(f.coefficients) for f in self.factors]
        for f, p in zip(self.factors, polys, strict=True):
            if f.degree >= 2:
                orders |= cyclotomic_orders(_univariate_in_w(p.discriminant("y")))
        for a in range(len(polys)):
            for b in range(a + 1, len(polys)):
                orders |= cyclotomic_orders(_univariate_in_w(polys[a].resultant(polys[b], "y")))
        return orders

    def _coefficient_balls(self) -> list[list[acb_poly]]:
        """The factors' coefficient polynomials in omega as ball polynomials (cached per precision)."""
        prec = int(ctx.prec)
        cached = self._balls.get(prec)
        if cached is None:
            cached = [[acb_poly(list(c.coeffs())) for c in f.coefficients] for f in self.factors]
            self._balls[prec] = cached
        return cached

    def is_exceptional(self, order: int, power: int) -> bool:
        """Whether omega = zeta_order^power has an exceptional order (a cyclotomic factor of a discriminant or resultant
        of the factors), where roots may collide and the block needs the generic exact route."""
        return (order // gcd(order, power)) in self.exceptional_orders

    def eigenvalues_at(self, order: int, power: int) -> list[Eigenvalue]:
        """Certified eigenvalues of B(zeta_order^power) with exact multiplicities (working precision).

        Requires a non-exceptional order of omega = zeta_order^power. A linear factor's root is the Laurent
        polynomial ``LinearRoot`` in omega: exact at once, rational roots shared by every valence, and real
        ones (symmetric coefficients) enclosed by cosines with an exactly zero imaginary part.
        """
        if self.is_exceptional(order, power):
            raise ValueError("exceptional root of unity: use the generic exact route")
        prec = int(ctx.prec)
        out: list[Eigenvalue] = []
        omega: acb | None = None
        field: CyclotomicField | None = None
        ctx.prec = prec + GUARD_BITS
        try:
            for index, (factor, root) in enumerate(zip(self.factors, self._linear_roots, strict=True)):
                if root is not None:
                    out.append(root.eigenvalue(order, power, factor.exponent, prec))
                    continue
                field = field or CyclotomicField.of(order)
                omega = omega or acb(fmpq(2 * power, order)).exp_pi_i()
                unshift = acb(fmpq(-2 * power * self.shift, order)).exp_pi_i()
                ball_coeffs = [c(omega) if c.degree() >= 0 else acb(0) for c in self._coefficient_balls()[index]]
                for y in isolate_ball_roots(acb_poly(ball_coeffs), target_bits=prec):
                    z = y * unshift
                    out.append(Eigenvalue(z, factor.exponent, _ExactRoot(factor, field, power, self.shift, z)))
        finally:
            ctx.prec = prec
        return out


class LinearRoot:
    """The root z = -a_0(omega) omega^(-s) of a linear factor y + a_0(omega) of omega^s B(omega): the Laurent
    polynomial sum r_e omega^e in omega, exactly (the eigenvalue at every root of unity)."""

    def __init__(self, factor: SymbolFactor, shift: int) -> None:
        self.terms = {e - shift: -c for e, c in enumerate(factor.coefficients[0].coeffs()) if c != 0}
        self.symmetric = all(self.terms.get(-e) == c for e, c in self.terms.items())
        self.constant = self.terms.get(0, fmpq(0))
        self.cosines = tuple((e, 2 * c) for e, c in self.terms.items() if e > 0)
        self.rational: AlgebraicNumber | None = None
        if set(self.terms) <= {0}:
            self.rational = AlgebraicNumber.of_exact(self.constant)
        self._balls: dict[int, acb] = {}

    def eigenvalue(self, order: int, power: int, multiplicity: int, prec: int) -> Eigenvalue:
        """The eigenvalue at omega = zeta_order^power, enclosed at the current (guarded) precision for the working
        precision ``prec``."""
        if self.rational is not None:
            ball = self._balls.get(prec)
            if ball is None:
                ball = self._balls[prec] = acb(self.constant)
            return Eigenvalue(ball, multiplicity, self.rational)
        ball = self.ball(order, power)
        return Eigenvalue(ball, multiplicity, lambda: self.exact(order, power, ball))

    def ball(self, order: int, power: int) -> acb:
        """An enclosure of the root at omega = zeta_order^power at the current precision (real by cosines when the
        coefficients are symmetric: then the root equals its conjugate exactly)."""
        if self.symmetric:
            total = arb(self.constant)
            for e, c in self.cosines:
                total += c * arb.cos_pi_fmpq(fmpq(2 * power * e, order))
            return acb(total)
        value = acb(0)
        for e, c in self.terms.items():
            value += c * acb(fmpq(2 * power * e, order)).exp_pi_i()
        return value

    def exact(self, order: int, power: int, ball: acb) -> AlgebraicNumber:
        """The root at omega = zeta_order^power as an element of Q(zeta_order), with its enclosure ``ball``."""
        exponents: dict[int, fmpq] = {}
        for e, c in self.terms.items():  # omega^e and omega^e' coincide when power (e - e') = 0 mod order
            k = (power * e) % order
            exponents[k] = exponents.get(k, fmpq(0)) + c
        value = simplify(CyclotomicField.of(order).from_exponents(exponents))
        return AlgebraicNumber(FieldPoly([-value, fmpq(1)]), ball, value)


class _ExactRoot:
    """Builds the exact algebraic eigenvalue of a symbol factor on demand."""

    __slots__ = ("ball", "factor", "field", "power", "shift")

    def __init__(self, factor: SymbolFactor, field: CyclotomicField, power: int, shift: int, ball: acb) -> None:
        self.factor, self.field, self.power, self.shift, self.ball = factor, field, power, shift, ball

    def __call__(self) -> AlgebraicNumber:
        field, j, s = self.field, self.power, self.shift
        # z-polynomial f(omega^s z, omega) = sum_k a_k(omega) omega^(s k) z^k.
        coeffs = []
        for k, a in enumerate(self.factor.coefficients):
            coeffs.append(field.from_exponents({j * (e + s * k): c for e, c in enumerate(a.coeffs())}))
        if len(coeffs) == 2 and exact_is_zero(coeffs[0]):  # the factor z: the eigenvalue 0, no inversion needed
            return AlgebraicNumber.of_exact(coeffs[0])
        poly = FieldPoly(coeffs).monic()
        pieces = [poly]
        if poly.is_rational() and poly.degree > 1:  # the factor may split over Q at this root of unity
            pieces = [FieldPoly(f.coeffs()).monic() for f, _ in poly.rational_poly().factor()[1]]
        # The eigenvalue lies in self.ball and in one of the isolating balls of the pieces' roots, so when exactly
        # one of those balls meets self.ball it holds the eigenvalue. Refining the isolation beyond 4x the working
        # precision cannot help: then two roots lie within self.ball and the caller must raise the precision.
        prec = int(ctx.prec)
        for bits in (prec, 2 * prec, 4 * prec):
            with precision(bits):
                candidates = [
                    AlgebraicNumber.of_exact(-piece.coeffs[0]) if piece.degree == 1 else AlgebraicNumber(piece, ball)
                    for piece in pieces
                    for ball in isolate_roots(piece)
                    if ball.overlaps(self.ball)
                ]
            if len(candidates) == 1:
                return candidates[0]
        raise Undecided(
            f"symbol root not isolated by its exact polynomial ({len(candidates)} candidate roots); raise the precision"
        )


__all__ = ["Laurent", "LaurentMatrix", "SymbolFactor", "SymbolSpectrum", "berkowitz", "cyclotomic_orders"]
