"""Algebraic numbers over Q(zeta_N): a root of an exact square-free polynomial plus an isolating ball."""

from __future__ import annotations

from flint import acb, acb_poly, arb, ctx

from rigsub.exact.cyclotomic import Cyclo, Exact, exact_ball, exact_is_zero, simplify
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.balls import MAX_PRECISION, precision
from rigsub.kernel.errors import Undecided
from rigsub.kernel.truth import Truth

GUARD_BITS = 32
"""Extra bits used to evaluate exact coefficients, so roots can be refined to about the working precision."""


def isolate_ball_roots(poly: acb_poly, target_bits: int | None = None) -> list[acb]:
    """Balls, each containing exactly one root of every polynomial in the ball polynomial ``poly``.

    Arb's validated isolation (``acb_poly_find_roots``); the enclosures are
    refined towards ``target_bits`` (default: the working precision) as far
    as the coefficient balls allow. Raises ``Undecided`` when the
    roots cannot be isolated (a square-full input or too little precision).
    """
    prec = int(ctx.prec)
    if poly.degree() == 2:
        pair = _quadratic_roots(poly)
        if pair is not None:
            return pair
    goal = target_bits if target_bits is not None else prec - 8
    last: Exception | None = None
    for tol_bits in (goal, goal - 16, goal // 2, None):
        try:
            if tol_bits is None:
                return list(poly.roots(maxprec=4 * prec))
            return list(poly.roots(tol=arb(2) ** (-tol_bits), maxprec=4 * prec))
        except ValueError as err:
            last = err
    raise Undecided(f"root isolation failed at {prec} bits: {last}")


def _quadratic_roots(poly: acb_poly) -> list[acb] | None:
    """Both roots of a quadratic by the formula, when the two enclosures come out disjoint.

    (-b + S)/(2a) and (-b - S)/(2a) with S enclosing a square root of the
    discriminant enclose the two roots; disjoint enclosures therefore
    contain exactly one root each. Otherwise None (use the general method).
    """
    c, b, a = poly.coeffs()
    root = (b * b - 4 * a * c).sqrt()
    first, second = (-b + root) / (2 * a), (-b - root) / (2 * a)
    if first.is_finite() and second.is_finite() and not first.overlaps(second):
        return [first, second]
    return None


def isolate_roots(poly: FieldPoly) -> list[acb]:
    """Isolating balls of all roots of the exact square-free ``poly``, refined to about the working precision."""
    if poly.degree <= 0:
        return []
    if poly.degree == 1:
        c0, c1 = poly.coeffs
        return [exact_ball(simplify(-c0 / c1) if not isinstance(c1, Cyclo) else simplify(-c0 * c1.inverse()))]
    prec = int(ctx.prec)
    with precision(prec + GUARD_BITS):
        balls = isolate_ball_roots(poly.ball_poly(), target_bits=prec)
    return [+b for b in balls]


class AlgebraicNumber:
    """A root of an exact, monic, square-free polynomial, told apart from the other roots by a ball.

    When the polynomial is linear the number lies in the coefficient field and
    ``exact`` holds its exact value.

    >>> from flint import fmpq
    >>> p = FieldPoly([fmpq(-2), fmpq(0), fmpq(1)])                 # z^2 - 2
    >>> sqrt2 = max(AlgebraicNumber.roots_of(p), key=lambda a: a.ball.real.mid())
    >>> sqrt2.is_root_of(FieldPoly([fmpq(2), fmpq(0), fmpq(1)]))     # z^2 + 2
    False
    >>> sqrt2.squared().equals(AlgebraicNumber.of_exact(fmpq(2)))
    True
    """

    __slots__ = ("ball", "exact", "poly")

    def __init__(self, poly: FieldPoly, ball: acb, exact: Exact | None = None) -> None:
        self.poly = poly
        self.ball = ball
        self.exact = exact

    @staticmethod
    def of_exact(x: Exact) -> AlgebraicNumber:
        """The number x of the coefficient field itself."""
        x = simplify(x)
        return AlgebraicNumber(FieldPoly.linear(x), exact_ball(x), x)

    @staticmethod
    def roots_of(poly: FieldPoly) -> list[AlgebraicNumber]:
        """All roots of a square-free polynomial, each with an isolating ball at the working precision."""
        monic = poly.monic()
        if monic.degree == 1:
            return [AlgebraicNumber.of_exact(-monic.coeffs[0])]
        return [AlgebraicNumber(monic, ball) for ball in isolate_roots(monic)]

    def refined(self) -> AlgebraicNumber:
        """The same number with its ball recomputed at the working precision."""
        if self.exact is not None:
            return AlgebraicNumber(self.poly, exact_ball(self.exact), self.exact)
        candidates = [b for b in isolate_roots(self.poly) if b.overlaps(self.ball)]
        inside = [b for b in candidates if self.ball.contains(b)]
        if len(candidates) == 1:
            return AlgebraicNumber(self.poly, candidates[0])
        if len(inside) == 1:
            return AlgebraicNumber(self.poly, inside[0])
        # The old ball isolates the root: keep it when the new balls are not finer.
        return self

    def isolation_disc(self) -> tuple[acb, arb]:
        """An open disc (centre, radius) that contains this root and no other root of ``poly``."""
        centre = acb(self.ball.real.mid(), self.ball.imag.mid())
        own = abs(self.ball - centre).abs_upper()
        if self.poly.degree == 1:
            return centre, arb(own) + 1
        others = [b for b in isolate_roots(self.poly) if not b.overlaps(self.ball)]
        if len(others) != self.poly.degree - 1:
            raise Undecided("root balls overlap; raise the precision")
        if not others:
            return centre, arb(own) + 1
        gap = min((abs(b - centre).abs_lower() for b in others), key=lambda v: arb(v).mid())
        radius = arb(gap) / 2
        if not radius > arb(own):
            raise Undecided("isolating disc not separated; raise the precision")
        return centre, radius

    def _decide(self, test: str, other: AlgebraicNumber | FieldPoly) -> bool:
        bits = max(int(ctx.prec), 64)
        while bits <= MAX_PRECISION:
            with precision(bits):
                try:
                    verdict = self._attempt(test, other)
                except Undecided:
                    verdict = Truth.UNKNOWN
                if verdict.decided:
                    return verdict.is_true
            bits *= 2
        raise Undecided(f"could not decide '{test}' up to {MAX_PRECISION} bits")

    def _attempt(self, test: str, other: AlgebraicNumber | FieldPoly) -> Truth:
        me = self.refined()
        if test == "root":
            assert isinstance(other, FieldPoly)
            common = me.poly.gcd(other)
            if common.degree <= 0:
                return Truth.FALSE
            if common.degree == me.poly.degree:
                return Truth.TRUE
            centre, radius = me.isolation_disc()
            balls = isolate_roots(common)
            if any(abs(b - centre) < radius for b in balls):
                return Truth.TRUE
            if all(abs(b - centre) > radius for b in balls):
                return Truth.FALSE
            return Truth.UNKNOWN
        assert isinstance(other, AlgebraicNumber)
        them = other.refined()
        if not me.ball.overlaps(them.ball):
            return Truth.FALSE
        if not me.is_root_of(them.poly):
            return Truth.FALSE
        centre, radius = them.isolation_disc()
        if abs(me.ball - centre) < radius:
            return Truth.TRUE
        if abs(me.ball - centre) > radius:
            return Truth.FALSE
        return Truth.UNKNOWN

    def is_root_of(self, q: FieldPoly) -> bool:
        """Exactly: is this number a root of ``q``?"""
        if self.exact is not None:
            return exact_is_zero(q.evaluate(self.exact))
        return self._decide("root", q)

    def equals(self, other: AlgebraicNumber) -> bool:
        """Exact equality of two algebraic numbers."""
        if self.exact is not None and other.exact is not None:
            return exact_is_zero(simplify(self.exact - other.exact))
        if not self.ball.overlaps(other.ball):
            return False
        if self.exact is not None:
            return other.is_root_of(self.poly) and other._decide("equal", self)
        return self._decide("equal", other)

    def squared(self) -> AlgebraicNumber:
        """This number squared, as an algebraic number."""
        if self.exact is not None:
            return AlgebraicNumber.of_exact(simplify(self.exact * self.exact))
        # Graeffe: prod (z - r_i^2) = (-1)^d p(sqrt z) p(-sqrt z); use p(w)p(-w) in w^2.
        p = self.poly
        minus = FieldPoly([c if k % 2 == 0 else -c for k, c in enumerate(p.coeffs)])
        product = p * minus
        graeffe = FieldPoly(list(product.coeffs[0::2]))
        square_free = graeffe.divmod(graeffe.gcd(graeffe.derivative()))[0].monic()
        target = self.ball * self.ball
        overlapping = [b for b in isolate_roots(square_free) if b.overlaps(target)]
        if len(overlapping) == 1:
            return AlgebraicNumber(square_free, overlapping[0])
        bits = int(ctx.prec) * 2
        if bits > MAX_PRECISION:
            raise Undecided("square of an algebraic number not isolated")
        with precision(bits):
            return self.refined().squared()

    def __repr__(self) -> str:
        return f"AlgebraicNumber({self.poly}, {self.ball})"


__all__ = ["GUARD_BITS", "AlgebraicNumber", "isolate_ball_roots", "isolate_roots"]
