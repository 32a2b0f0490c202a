"""Certified eigenvalues of an exact reflection part, with exact multiplicities (the method of
rigsub.exact.eigen.certified_spectrum, arranged for the matrices of boundary rules).

Per strongly connected component of the exact nonzero pattern (the matrix is
block triangular in that order): the exact characteristic polynomial p over
Q(zeta_N); its largest factor with rational coefficients, g = gcd_e p_e where
p = sum_e zeta^e p_e(z) in the power basis of Q(zeta_N) (for f in Q[z], f | p
iff f | p_e for every e, so g carries every rational factor with its exact
multiplicity), is factored over Q by FLINT; the rest p / g is proved
square-free by a validated isolation of all its roots in disjoint balls
(precision raised when needed), and only then, if still needed, split by
Yun's algorithm over Q(zeta_N). Equal eigenvalues of different components
are merged exactly.

Boundary rules put their valence-dependent weights in a single cyclotomic
number c (gamma and eps1 are affine in cos(pi/k) or cos(theta/k)): then a
component is A0 + c A1 with rational A0, A1, and p(z) = det(z - A0 - t A1) at
t = c is computed exactly by interpolation in t of rational characteristic
polynomials (FLINT) at t = 0..d, d = number of nonzero rows of A1 (the
degree in t is at most the rank of A1) — avoiding the coefficient swell of
exact elimination over Q(zeta_N).
"""

from __future__ import annotations

from typing import cast

from flint import fmpq, fmpq_mat, fmpq_poly

from rigsub.exact.algebraic import AlgebraicNumber, isolate_roots
from rigsub.exact.cyclotomic import Cyclo, Exact, exact_ball, simplify
from rigsub.exact.eigen import Eigenvalue
from rigsub.exact.linalg import ExactMatrix
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.balls import MAX_PRECISION, precision, working_precision
from rigsub.kernel.errors import PrecisionExhausted


def affine_split(block: ExactMatrix) -> tuple[fmpq_mat, fmpq_mat, Cyclo] | None:
    """(A0, A1, c) with block = A0 + c A1 exactly, A0 and A1 rational, when all irrational entries are rational-affine
    in one cyclotomic number c; None otherwise."""
    n = block.size
    c: Cyclo | None = None
    a0 = fmpq_mat(n, n)
    a1 = fmpq_mat(n, n)
    for i, row in enumerate(block.rows):
        for j, v in row.items():
            if not isinstance(v, Cyclo):
                a0[i, j] = v
                continue
            if c is None:
                c = v
            coefficient = _affine_coefficient(v, c)
            if coefficient is None:
                return None
            slope, offset = coefficient
            a0[i, j] = offset
            a1[i, j] = slope
    if c is None:
        return None
    return a0, a1, c


def _affine_coefficient(v: Cyclo, c: Cyclo) -> tuple[fmpq, fmpq] | None:
    """(b, a) with v = a + b c exactly, or None."""
    vc, cc = v.poly.coeffs(), c.poly.coeffs()
    index = next((i for i in range(1, len(cc)) if cc[i] != 0), None)
    if index is None:
        return None
    b = (vc[index] if index < len(vc) else fmpq(0)) / cc[index]
    rest = simplify(v - c * b)
    if isinstance(rest, Cyclo):
        return None
    return fmpq(b), fmpq(rest)


def affine_charpoly(a0: fmpq_mat, a1: fmpq_mat, c: Cyclo) -> FieldPoly:
    """det(z I - A0 - c A1) exactly, by Newton interpolation in t of det(z I - A0 - t A1) at t = 0..d."""
    n = a0.nrows()
    d = sum(1 for i in range(n) if any(a1[i, j] != 0 for j in range(n)))
    samples = [(a0 + a1 * t).charpoly() for t in range(d + 1)]
    coefficients: list[Exact] = []
    for k in range(n + 1):
        values = [fmpq(s.coeffs()[k]) if k < len(s.coeffs()) else fmpq(0) for s in samples]
        differences = _divided_differences(values)
        acc: Exact = fmpq(0)
        for j in range(d, -1, -1):
            acc = simplify(acc * (c - j) + differences[j])
        coefficients.append(acc)
    return FieldPoly(coefficients)


def _divided_differences(values: list[fmpq]) -> list[fmpq]:
    """Newton coefficients of the interpolant through (j, values[j]), j = 0..d."""
    table = list(values)
    out = [table[0]]
    for order in range(1, len(values)):
        table = [(table[i + 1] - table[i]) / order for i in range(len(table) - 1)]
        out.append(table[0])
    return out


def component_charpoly(block: ExactMatrix) -> FieldPoly:
    """The exact characteristic polynomial (interpolation for one-scalar blocks, FLINT for rational ones, Hessenberg
    otherwise)."""
    split = affine_split(block) if not block.is_rational() else None
    if split is not None:
        return affine_charpoly(*split)
    return block.charpoly()


def rational_part(poly: FieldPoly) -> fmpq_poly:
    """gcd_e p_e for p = sum_e zeta^e p_e(z): the largest rational polynomial dividing p (monic)."""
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


def component_eigenvalues(block: ExactMatrix) -> list[Eigenvalue]:
    """Every eigenvalue of one component with its exact algebraic multiplicity."""
    if block.size == 1:
        value = block.entry(0, 0)
        return [Eigenvalue(exact_ball(value), 1, AlgebraicNumber.of_exact(value))]
    poly = component_charpoly(block).monic()
    out: list[Eigenvalue] = []
    g = rational_part(poly)
    if g.degree() > 0:
        for rational_factor, count in g.factor()[1]:
            for root in AlgebraicNumber.roots_of(FieldPoly(rational_factor.coeffs())):
                out.append(Eigenvalue(root.ball, int(count), root))
        poly = poly.divmod(FieldPoly(cast(list[Exact], g.coeffs())))[0].monic()
    if poly.degree <= 0:
        return out
    isolated = _isolated(poly)
    if isolated is not None:
        return out + [Eigenvalue(ball, 1, AlgebraicNumber(poly, ball)) for ball in isolated]
    for factor, multiplicity in poly.squarefree_decomposition():
        for root in AlgebraicNumber.roots_of(factor):
            out.append(Eigenvalue(root.ball, multiplicity, root))
    return out


def _isolated(poly: FieldPoly) -> list | None:
    """Disjoint balls, one per root, when a validated isolation (precision raised up to 8x) proves ``poly``
    square-free; None otherwise (then Yun's decomposition is used)."""
    bits = working_precision()
    while bits <= min(8 * working_precision(), MAX_PRECISION):
        with precision(bits):
            try:
                return isolate_roots(poly)
            except PrecisionExhausted:
                pass
        bits *= 2
    return None


def merge_equal(eigenvalues: list[Eigenvalue]) -> list[Eigenvalue]:
    """Merge exactly equal eigenvalues (balls that overlap are compared exactly)."""
    merged: list[Eigenvalue] = []
    for ev in eigenvalues:
        for k, seen in enumerate(merged):
            if seen.ball.overlaps(ev.ball) and seen.exact().equals(ev.exact()):
                merged[k] = seen.with_multiplicity(seen.multiplicity + ev.multiplicity)
                break
        else:
            merged.append(ev)
    return merged


def part_spectrum(matrix: ExactMatrix) -> list[Eigenvalue]:
    """Every eigenvalue of an exact part with an isolating ball and its exact algebraic multiplicity."""
    eigenvalues: list[Eigenvalue] = []
    for component in matrix.block_triangular_components():
        eigenvalues.extend(component_eigenvalues(matrix.submatrix(component)))
    merged = merge_equal(eigenvalues)
    if sum(ev.multiplicity for ev in merged) != matrix.size:
        raise PrecisionExhausted("eigenvalue count does not match the matrix size")
    return merged


