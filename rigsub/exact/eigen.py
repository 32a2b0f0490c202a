"""Certified eigenvalue enclosures of exact matrices, with exact multiplicities and Jordan information."""

from __future__ import annotations

from collections.abc import Callable

from flint import acb, acb_mat, ctx, fmpq, fmpq_poly

from rigsub.exact.algebraic import AlgebraicNumber, isolate_roots
from rigsub.exact.cyclotomic import Cyclo, Exact, exact_is_zero, simplify
from rigsub.exact.linalg import ExactMatrix
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.balls import MAX_PRECISION, precision
from rigsub.kernel.errors import Undecided


class Eigenvalue:
    """One eigenvalue of an exact matrix: an isolating ball, its exact algebraic multiplicity, and its exact definition.

    The exact definition (a root of an exact square-free polynomial over
    Q(zeta_N), or an exact field element) is produced on demand, because most
    decisions are taken by the ball alone.
    """

    __slots__ = ("_exact", "_make_exact", "ball", "multiplicity")

    def __init__(self, ball: acb, multiplicity: int, exact: AlgebraicNumber | Callable[[], AlgebraicNumber]) -> None:
        self.ball = ball
        self.multiplicity = multiplicity
        if isinstance(exact, AlgebraicNumber):
            self._exact: AlgebraicNumber | None = exact
            self._make_exact: Callable[[], AlgebraicNumber] | None = None
        else:
            self._exact = None
            self._make_exact = exact

    def exact(self) -> AlgebraicNumber:
        """The exact algebraic number (computed once)."""
        if self._exact is None:
            assert self._make_exact is not None
            self._exact = self._make_exact()
            self._make_exact = None
        return self._exact

    def field_value(self) -> Exact | None:
        """The exact value when it lies in the coefficient field."""
        return self.exact().exact

    def known_field_value(self) -> Exact | None:
        """The exact value when it has already been computed and lies in the coefficient field (no new work)."""
        return None if self._exact is None else self._exact.exact

    def with_multiplicity(self, multiplicity: int) -> Eigenvalue:
        """The same eigenvalue (ball and exact definition) with another multiplicity, e.g. summed over merged blocks."""
        return Eigenvalue(self.ball, multiplicity, self.exact())

    def __repr__(self) -> str:
        return f"Eigenvalue({self.ball}, x{self.multiplicity})"


def _component_eigenvalues(matrix: ExactMatrix, component: list[int], split_rational: bool) -> list[Eigenvalue]:
    """The eigenvalues of the diagonal block of ``matrix`` on ``component`` (a 1 x 1 block: its entry, exactly)."""
    if len(component) == 1:
        root = AlgebraicNumber.of_exact(matrix.entry(component[0], component[0]))
        return [Eigenvalue(root.ball, 1, root)]
    block = matrix.submatrix(component)
    out: list[Eigenvalue] = []
    poly = block.charpoly()
    factors = _split_rational(poly) if split_rational and not poly.is_rational() else _factor_charpoly(poly)
    for factor, multiplicity in factors:
        for root in AlgebraicNumber.roots_of(factor):
            out.append(Eigenvalue(root.ball, multiplicity, root))
    return out


def _deflate(poly: FieldPoly, root: Exact) -> tuple[FieldPoly, int]:
    """Divide out (z - root) as often as it divides, exactly: synthetic division, whose remainder is p(root)."""
    count = 0
    coeffs = list(poly.coeffs)
    while len(coeffs) >= 2:
        quotient, remainder = _synthetic_division(coeffs, root)
        if not exact_is_zero(simplify(remainder)):
            break
        coeffs = quotient
        count += 1
    return (FieldPoly(coeffs) if count else poly), count


def _synthetic_division(coeffs: list[Exact], root: Exact) -> tuple[list[Exact], Exact]:
    """(q, r) with p = (z - root) q + r exactly, for p given by its coefficients (low degree first): Horner's rule,
    b_(k-1) = a_k + root b_k."""
    if exact_is_zero(root):
        return coeffs[1:], coeffs[0]
    unit = root == 1
    quotient: list[Exact] = [fmpq(0)] * (len(coeffs) - 1)
    carry: Exact = coeffs[-1]
    for k in range(len(coeffs) - 2, -1, -1):
        quotient[k] = carry
        carry = coeffs[k] + (carry if unit else carry * root)
    return quotient, carry


def _factor_charpoly(poly: FieldPoly) -> list[tuple[FieldPoly, int]]:
    """Square-free factors with multiplicities; exact for 0, 1 and rational roots.

    The roots 0 and 1 are divided out exactly; a rational remainder is factored
    over Q by FLINT; otherwise a validated isolation of all remaining roots
    proves the remainder square-free (distinct roots in disjoint discs), and
    only when that fails is Yun's exact decomposition over Q(zeta_N) used.
    """
    factors: list[tuple[FieldPoly, int]] = []
    for root in (fmpq(0), fmpq(1)):
        poly, count = _deflate(poly, root)
        if count:
            factors.append((FieldPoly([-root, fmpq(1)]), count))
    if poly.degree <= 0:
        return factors
    if poly.degree == 1:  # square-free, its root exact
        return [*factors, (poly.monic(), 1)]
    if poly.is_rational():
        for f, e in poly.rational_poly().factor()[1]:
            factors.append((FieldPoly(f.coeffs()), int(e)))
        return factors
    try:
        isolate_roots(poly.monic())
        return [*factors, (poly.monic(), 1)]
    except Undecided:
        return factors + poly.squarefree_decomposition()


def rational_part(poly: FieldPoly) -> fmpq_poly:
    """The largest monic rational polynomial dividing p: g = gcd_e p_e for p = sum_e zeta^e p_e(z) in the power basis
    of Q(zeta_N) (f in Q[z] divides p iff it divides every p_e), so g holds every rational factor of p with its exact
    multiplicity."""
    if poly.is_rational():
        return poly.rational_poly()
    field = poly.field()
    assert field is not None
    parts = [[fmpq(0)] * len(poly.coeffs) for _ in range(field.degree)]
    for k, c in enumerate(poly.coeffs):
        if isinstance(c, Cyclo):
            for e, x in enumerate(c.poly.coeffs()):
                parts[e][k] = fmpq(x)
        else:
            parts[0][k] = fmpq(c)
    g = fmpq_poly([])
    for p in parts:
        g = g.gcd(fmpq_poly(p)) if not g.is_zero() else fmpq_poly(p)
    return g


def _split_rational(poly: FieldPoly) -> list[tuple[FieldPoly, int]]:
    """Square-free factors with multiplicities, every rational factor split off exactly first (``rational_part``,
    factored over Q by FLINT: exact values and exact multiplicities for rational eigenvalues such as a tie at 1/2);
    the rest as ``_factor_charpoly`` treats it."""
    g = rational_part(poly)
    factors: list[tuple[FieldPoly, int]] = []
    if g.degree() > 0:
        factors = [(FieldPoly(f.coeffs()), int(e)) for f, e in g.factor()[1]]
        poly = poly.divmod(FieldPoly(list(g.coeffs())))[0]
    if poly.degree <= 0:
        return factors
    rest = poly.monic()
    if not rest.is_rational() and _isolates_at_higher_precision(rest):
        return [*factors, (rest, 1)]
    return factors + _factor_charpoly(rest)


def _isolates_at_higher_precision(poly: FieldPoly) -> bool:
    """Whether a validated isolation of all roots of ``poly`` succeeds at the working precision or at 2 or 4 times it
    (disjoint discs, one root each: then ``poly`` is square-free), before Yun's decomposition over Q(zeta_N), which
    is far slower on the large cofactors of boundary rules; the roots themselves are isolated again at the working
    precision by the caller (which escalates when that fails)."""
    prec = int(ctx.prec)
    for bits in (prec, 2 * prec, 4 * prec):
        with precision(min(bits, MAX_PRECISION)):
            try:
                isolate_roots(poly)
                return True
            except Undecided:
                continue
    return False


def merge_equal(eigenvalues: list[Eigenvalue]) -> list[Eigenvalue]:
    """Merge exactly equal eigenvalues (adding multiplicities); balls that overlap are compared exactly."""
    merged: list[Eigenvalue] = []
    for ev in eigenvalues:
        for k, seen in enumerate(merged):
            if seen.ball.overlaps(ev.ball) and seen.exact().equals(ev.exact()):
                merged[k] = seen.with_multiplicity(seen.multiplicity + ev.multiplicity)
                break
        else:
            merged.append(ev)
    return merged


def certified_spectrum(matrix: ExactMatrix, split_rational: bool = False) -> list[Eigenvalue]:
    """Every eigenvalue of an exact matrix, each with an isolating ball and its exact algebraic multiplicity.

    Method: exact block-triangular structure (strongly connected components
    of the nonzero pattern), exact characteristic polynomial and square-free
    decomposition of each diagonal block over Q(zeta_N), validated isolation
    of the roots of each square-free factor (Arb), and exact merging of equal
    eigenvalues of different diagonal blocks. Singular blocks, repeated and
    exactly-zero eigenvalues and clusters need no special care: repeated
    roots are found exactly, never by proximity of balls. With ``split_rational`` every rational factor of an
    irrational characteristic polynomial is split off exactly first (``rational_part``), so rational eigenvalues
    carry their exact value.
    """
    eigenvalues: list[Eigenvalue] = []
    for component in matrix.block_triangular_components():
        eigenvalues.extend(_component_eigenvalues(matrix, component, split_rational))
    merged = merge_equal(eigenvalues)
    if sum(ev.multiplicity for ev in merged) != matrix.size:
        raise Undecided("eigenvalue count does not match the matrix size")
    return merged


def has_jordan_block(matrix: ExactMatrix, value: AlgebraicNumber, multiplicity: int) -> bool | None:
    """Whether ``value`` (an eigenvalue of algebraic multiplicity ``multiplicity``) is defective, exactly.

    For a field element x: defective iff dim ker (M - x) < multiplicity. For
    a root of a square-free p of higher degree: rank p(M) = rank p(M)^2 proves
    that no root of p is defective; otherwise the answer is unknown (None).
    """
    if multiplicity == 1:
        return False
    if value.exact is not None:
        shifted = matrix.shifted(value.exact)
        if shifted.rank_lower_bound() > matrix.size - multiplicity:
            return True
        geometric = matrix.size - shifted.rank()
        return geometric < multiplicity
    p_of_m = matrix.evaluate_poly(value.poly)
    if p_of_m.rank() == (p_of_m @ p_of_m).rank():
        return False
    return None


def eigenvector_enclosure(block: acb_mat, value: acb, index: int) -> list[acb] | None:
    """An enclosure of the eigenvector v with v[index] = 1 for an eigenvalue enclosed by ``value``, of every matrix
    the balls of ``block`` hold (the exact block among them).

    For every lambda in the ball, the system (B - lambda) v = 0 with one
    equation dropped and v[index] = 1 is solved in ball arithmetic; when Arb
    proves the reduced matrix nonsingular for the whole ball, then at the true
    eigenvalue every eigenvector has v[index] != 0 (else the reduced system
    would have a nonzero kernel), and the solution is the eigenvector scaled
    to v[index] = 1. Returns None when no dropped row gives a provably
    nonsingular system (try more precision or another index).
    """
    m = block.nrows()
    shifted = block - value * acb_mat(m, m, [acb(1) if i == j else acb(0) for i in range(m) for j in range(m)])
    others = [k for k in range(m) if k != index]
    for dropped in [index, *others]:
        rows = [r for r in range(m) if r != dropped]
        reduced = acb_mat([[shifted[r, c] for c in others] for r in rows])
        rhs = acb_mat([[-shifted[r, index]] for r in rows])
        try:
            solution = reduced.solve(rhs)
        except ZeroDivisionError:
            continue
        vector = [acb(1)] * m
        for k, c in enumerate(others):
            vector[c] = solution[k, 0]
        return vector
    return None


__all__ = ["Eigenvalue", "certified_spectrum", "eigenvector_enclosure", "has_jordan_block", "merge_equal"]
