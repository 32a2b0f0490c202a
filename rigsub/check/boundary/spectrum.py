"""The checker's own spectrum of a boundary vertex and its dominant pair (biermann-grundel-zorin2015 Thm 4.2,
Thm 4.3 (1)), re-derived from the exact parts of S (rigsub.check.boundary.reflection).

Every distinct eigenvalue of each part is isolated with its exact algebraic multiplicity (rigsub.check.eigen:
triangular components, exact characteristic polynomials, validated root isolation, exact equality where balls meet).
The dominant pair is then decided exactly, never by proximity of balls:

- 1 must be an eigenvalue of the symmetric part, simple in S, and every other eigenvalue must have modulus < 1;
- lambda_a is the eigenvalue of largest modulus after 1. When it has multiplicity 2 in S, lambda_c = lambda_a
  (the symmetric case, or a Jordan block of size 2 when both copies lie in one part with one eigenvector — decided
  by the exact rank of the part minus lambda); otherwise lambda_c is the next one, simple;
- every other eigenvalue has modulus strictly below lambda_c: a modulus that equals it exactly is a tie;
- the pair is usable for a boundary (Thm 4.3 (1)) when lambda_a, lambda_c are positive reals, and it yields a planar
  map only with one eigenvector in each part (both in one part give Phi(rho t) = +-Phi(t)).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import gcd

from flint import acb, acb_poly, arb, ctx, fmpq_poly

from rigsub.check.algebra import (
    Matrix,
    Poly,
    ball_poly,
    charpoly,
    divmod_poly,
    monic,
    rank,
    shifted,
    squarefree_factors,
)
from rigsub.check.eigen import Root, components, equal, isolated, merge, modulus_is, provably_real
from rigsub.check.numbers import ONE, ZERO, Num
from rigsub.kernel.errors import Undecided

SYMMETRIC, ANTISYMMETRIC = "symmetric", "antisymmetric"


@dataclass(frozen=True)
class Eigenvalue:
    """A distinct eigenvalue of one part, with its exact multiplicity there and (for exact values) the dimension of
    its eigenspace in that part."""

    part: str
    root: Root

    @property
    def multiplicity(self) -> int:
        """Its exact algebraic multiplicity in its part."""
        return self.root.multiplicity


def part_roots(matrix: Matrix) -> list[Root]:
    """Every distinct eigenvalue of an exact matrix over Q(zeta_N) with its exact algebraic multiplicity: per
    triangular component, the exact characteristic polynomial's roots (rational_split_roots), merged by exact
    equality (rigsub.check.eigen.merge)."""
    size = len(matrix)
    if size == 0:
        return []
    pattern = [{j for j, x in enumerate(row) if not x.is_zero()} for row in matrix]
    roots: list[Root] = []
    for part in components(pattern):
        if len(part) == 1:
            value = matrix[part[0]][part[0]]
            roots.append(Root(value.ball(), 1, value))
            continue
        roots.extend(polynomial_roots(charpoly([[matrix[r][c] for c in part] for r in part])))
    merged = merge(roots)
    if sum(r.multiplicity for r in merged) != size:
        raise Undecided("the eigenvalue count of a part does not match its size")
    return merged


def polynomial_roots(p: Poly) -> list[Root]:
    """The distinct roots of an exact polynomial over Q(zeta_N) with exact multiplicities. Its largest factor with
    rational coefficients g = gcd of the components p_e of p = sum_e zeta^e p_e(z) is factored over Q by FLINT
    (exact rational roots, e.g. the tie 1/2 of BGZ Prop. 5.1); the cofactor p / g is split square-free by Yun's
    algorithm. Each square-free factor's roots are isolated by Arb (each ball holds exactly one root)."""
    p = monic(p)
    order = 1
    for c in p:
        order = order * c.order // gcd(order, c.order)
    lifted = [c.lifted(order) for c in p]
    width = max((c.degree() + 1 for c in lifted), default=1)
    components_q = [fmpq_poly([c[e] for c in lifted]) for e in range(width)]
    g = fmpq_poly([0])
    for comp in components_q:
        g = g.gcd(comp) if not g.is_zero() else comp
    out: list[Root] = []
    if g.degree() >= 1:
        _, factors = g.factor()
        for rational_factor, multiplicity in factors:
            exact = [Num.rational(c) for c in rational_factor.coeffs()]
            if rational_factor.degree() == 1:
                value = Num.rational(-rational_factor[0] / rational_factor[1])
                out.append(Root(value.ball(), int(multiplicity), value))
                continue
            out.extend(Root(b, int(multiplicity), None, None, monic(exact)) for b in _isolate(ball_poly(exact)))
        rest = divmod_poly(p, [Num.rational(c) for c in g.coeffs()])[0]
    else:
        rest = p
    if len(rest) > 1:
        try:  # disjoint isolating balls, one per degree, prove the cofactor square-free without Yun's gcds
            balls = _isolate(ball_poly(rest)) if len(rest) > 2 else []
        except Undecided:
            balls = []
        if len(balls) == len(rest) - 1:
            return out + [Root(b, 1, None, None, rest) for b in balls]
        for factor, multiplicity in squarefree_factors(rest):
            if len(factor) == 2:
                value = ZERO - factor[0]
                out.append(Root(value.ball(), multiplicity, value))
                continue
            out.extend(Root(b, multiplicity, None, None, factor) for b in _isolate(ball_poly(factor)))
    return out


def _isolate(poly: acb_poly) -> list[acb]:
    """Isolating balls of the roots of a square-free polynomial (Arb's validated isolation; Undecided when it does
    not isolate them at this precision)."""
    try:
        return isolated(poly)
    except ValueError:
        pass
    bits = int(ctx.prec)
    for tol in (arb(2) ** (-(3 * bits // 4)), arb(2) ** (-(bits // 2)), arb(2) ** (-(bits // 4)), None):
        try:
            found = poly.roots(maxprec=4 * bits) if tol is None else poly.roots(tol=tol, maxprec=4 * bits)
        except ValueError:
            continue
        return list(found)
    raise Undecided("the roots of a square-free factor are not isolated at this precision")


@dataclass(frozen=True)
class Pair:
    """The spectral decision as the checker derives it: ``verdict`` ('certified', 'refuted', 'inconclusive'),
    ``condition`` (a BoundaryCondition value, None when certified), the dominant pair ``a``, ``c`` and ``kind``
    ('distinct' or 'equal') when certified, the eigenvalues that show a failure (``shown``, with whether each has
    a Jordan block in its part: None where not examined), and ``others`` (every eigenvalue but 1, a, c)."""

    verdict: str
    condition: str | None
    reason: str
    a: Eigenvalue | None = None
    c: Eigenvalue | None = None
    kind: str | None = None
    shown: tuple[Eigenvalue, ...] = ()
    defective: tuple[bool | None, ...] = ()
    others: tuple[Eigenvalue, ...] = ()


class BoundarySpectrum:
    """The checker's eigenvalues of the two parts and the decisions about them."""

    def __init__(self, s_sym: Matrix, s_anti: Matrix) -> None:
        self.matrices = {SYMMETRIC: s_sym, ANTISYMMETRIC: s_anti}
        self.roots = {SYMMETRIC: part_roots(s_sym), ANTISYMMETRIC: part_roots(s_anti)}

    def all(self) -> list[Eigenvalue]:
        """Every distinct eigenvalue of each part (symmetric part first)."""
        return [Eigenvalue(p, r) for p in (SYMMETRIC, ANTISYMMETRIC) for r in self.roots[p]]

    def jordan(self, value: Eigenvalue) -> bool:
        """Whether an eigenvalue of multiplicity >= 2 in its part has a Jordan block there: its eigenspace (exact
        rank of the part minus lambda) is smaller than its multiplicity. Undecided outside the field."""
        exact = value.root.value
        if exact is None:
            raise Undecided("the eigenspace of a multiple eigenvalue outside the field is not computed exactly")
        matrix = self.matrices[value.part]
        return len(matrix) - rank(shifted(matrix, exact)) < value.multiplicity

    def pair(self) -> Pair:
        """The dominant pair decided exactly (module docstring): classes of exactly equal modulus, from the top."""
        values = self.all()
        unit = Root(ONE.ball(), 1, ONE)
        ones = [e for e in values if equal(e.root, unit)]
        if sum(e.multiplicity for e in ones) != 1 or ones[0].part != SYMMETRIC:
            return Pair("refuted", "unit", "1 is not a simple eigenvalue of the symmetric part", shown=tuple(ones))
        rest = [e for e in values if e is not ones[0]]
        for e in rest:
            if _compare_modulus(e, unit, values) >= 0:
                return Pair("refuted", "unit", "an eigenvalue other than 1 has modulus >= 1", shown=(e,))
        if not rest:
            return Pair("refuted", "pair", "no eigenvalue besides 1")
        top = _largest(rest, values)
        remaining = [e for e in rest if all(e is not t for t in top)]
        classes = [top]
        if sum(e.multiplicity for e in top) < 2 and remaining:
            second = _largest(remaining, values)
            classes.append(second)
            remaining = [e for e in remaining if all(e is not t for t in second)]
        for cls in classes:
            for e in cls:
                if not _positive_real(e, values):
                    return Pair("refuted", "positive-real", "a dominant eigenvalue is not a positive real", shown=(e,))
        others = tuple(remaining)
        m1 = sum(e.multiplicity for e in top)
        if m1 >= 3:
            jordan = self._jordan_flags(top)
            if any(jordan):
                return Pair(
                    "inconclusive",
                    "jordan",
                    "a triple dominant eigenvalue with a Jordan block",
                    shown=tuple(top),
                    defective=jordan,
                )
            return Pair(
                "refuted", "tie", "the dominant eigenvalue has multiplicity >= 3", shown=tuple(top), defective=jordan
            )
        if m1 == 2:
            if len(top) == 2:
                a, c = (top[0], top[1]) if top[0].part == ANTISYMMETRIC else (top[1], top[0])
                return Pair("certified", None, "lambda_a = lambda_c, one in each part", a, c, "equal", others=others)
            (member,) = top
            j = self.jordan(member)
            condition = "jordan" if j else "same-part"
            return Pair(
                "refuted",
                condition,
                "the double dominant eigenvalue lies in one part",
                shown=tuple(top),
                defective=(j,),
            )
        a = top[0]
        if len(classes) < 2:
            return Pair("refuted", "pair", "only one eigenvalue besides 1", shown=(a,))
        second = classes[1]
        m2 = sum(e.multiplicity for e in second)
        if m2 >= 2:
            jordan = self._jordan_flags(second)
            if any(jordan):
                return Pair(
                    "inconclusive", "jordan", "lambda_c carries a Jordan block", shown=tuple(second), defective=jordan
                )
            return Pair(
                "refuted", "tie", "lambda_c ties with another eigenvalue", shown=tuple(second), defective=jordan
            )
        c = second[0]
        if a.part == c.part:
            return Pair("refuted", "same-part", "lambda_a and lambda_c lie in one part", shown=(a, c))
        return Pair("certified", None, "lambda_a > lambda_c > |others|", a, c, "distinct", others=others)

    def _jordan_flags(self, members: list[Eigenvalue]) -> tuple[bool | None, ...]:
        return tuple(self.jordan(e) if e.multiplicity >= 2 else False for e in members)


def _positive_real(e: Eigenvalue, values: list[Eigenvalue]) -> bool:
    same = [v.root for v in values if v.part == e.part]
    if not provably_real(e.root, same):
        return False
    real = e.root.ball.real
    if real > 0:
        return True
    if real < 0:
        return False
    q = None if e.root.value is None else e.root.value.as_rational()
    if q is not None:
        return bool(q > 0)
    raise Undecided("the sign of an eigenvalue is not decided at this precision")


def _compare_modulus(e: Eigenvalue, target: Root, values: list[Eigenvalue]) -> int:
    """The sign of |e| - target for a positive real target, exactly where the balls meet."""
    modulus = abs(e.root.ball)
    bound = target.ball.real
    if modulus < bound:
        return -1
    if modulus > bound:
        return 1
    same = [v.root for v in values if v.part == e.part]
    if modulus_is(e.root, target, same):
        return 0
    raise Undecided("an eigenvalue's modulus is not separated from the dominant value at this precision")


def _largest(candidates: list[Eigenvalue], values: list[Eigenvalue]) -> list[Eigenvalue]:
    """The candidates of largest modulus (all of them when several share it exactly, the proposed one first). A
    float only proposes the leader; every other candidate is then proved not larger (balls, or an exact tie)."""
    best = max(candidates, key=lambda e: _upper(abs(e.root.ball)))
    positive = best.root.ball.imag.contains(0) and best.root.ball.real > 0
    group = [best]
    for e in candidates:
        if e is best:
            continue
        if abs(e.root.ball) < abs(best.root.ball):
            continue
        if not positive or abs(e.root.ball) > abs(best.root.ball):
            raise Undecided("the eigenvalue of largest modulus is not decided at this precision")
        if _compare_modulus(e, best.root, values) != 0:
            raise Undecided("the eigenvalue of largest modulus is not decided at this precision")
        group.append(e)
    return group


def _upper(x: arb) -> float:
    return float(x.mid()) + float(x.rad())


__all__ = ["ANTISYMMETRIC", "SYMMETRIC", "BoundarySpectrum", "Eigenvalue", "Pair", "part_roots", "polynomial_roots"]
