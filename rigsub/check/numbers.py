"""The checker's own exact numbers: elements of Q(zeta_N) in canonical form, and their ball values."""

from __future__ import annotations

from math import gcd

from flint import acb, acb_poly, ctx, fmpq, fmpq_poly, fmpz_poly

from rigsub.kernel.encoding import ExactValue

_MODULI: dict[int, fmpq_poly] = {}
_MODULI_LIMIT = 64


def _modulus(order: int) -> fmpq_poly:
    modulus = _MODULI.get(order)
    if modulus is None:
        if len(_MODULI) >= _MODULI_LIMIT:
            _MODULI.clear()
        modulus = fmpq_poly(fmpz_poly.cyclotomic(order).coeffs())
        _MODULI[order] = modulus
    return modulus


def field_degree(order: int) -> int:
    """[Q(zeta_order) : Q] = phi(order)."""
    return int(_modulus(order).degree())


class Num:
    """p(zeta_N) with p reduced modulo the N-th cyclotomic polynomial (rationals: N = 1), immutable."""

    __slots__ = ("_ball", "order", "poly")

    def __init__(self, order: int, poly: fmpq_poly) -> None:
        self.order = order
        degree = poly.degree()
        if degree >= 1:  # a constant is reduced modulo every cyclotomic polynomial
            modulus = _modulus(order)
            if degree >= modulus.degree():
                poly = poly % modulus
        self.poly = poly
        self._ball: tuple[int, acb] | None = None

    @staticmethod
    def rational(q: fmpq | int) -> Num:
        """The rational q as an element of Q (order 1)."""
        return Num(1, fmpq_poly([q]))

    @staticmethod
    def of(value: ExactValue) -> Num:
        """The number a certificate records (its order was bounded when it was read)."""
        return Num(value.order, fmpq_poly(list(value.coeffs)))

    @staticmethod
    def zeta(order: int, exponent: int = 1) -> Num:
        """zeta_order^exponent."""
        exponent %= order
        return ONE if exponent == 0 else Num(order, fmpq_poly([1]).left_shift(exponent))

    def lifted(self, order: int) -> fmpq_poly:
        """The same number as a polynomial in zeta_order (order a multiple of self.order)."""
        if order == self.order:
            return self.poly
        step = order // self.order
        coeffs = self.poly.coeffs()
        dense = [fmpq(0)] * (step * max(len(coeffs) - 1, 0) + 1)
        for k, c in enumerate(coeffs):
            dense[k * step] = c
        return fmpq_poly(dense) % _modulus(order)

    def _common(self, other: Num) -> tuple[int, fmpq_poly, fmpq_poly]:
        if self.order == other.order:
            return self.order, self.poly, other.poly
        if other.poly.degree() <= 0:
            return self.order, self.poly, other.poly
        if self.poly.degree() <= 0:
            return other.order, self.poly, other.poly
        order = self.order * other.order // gcd(self.order, other.order)
        return order, self.lifted(order), other.lifted(order)

    @staticmethod
    def monomial_sum(terms: list[tuple[Num, int]], n: int) -> Num:
        """sum w zeta_n^e over ``terms`` (w, e) exactly: every product taken in Q[x] with zeta_L = x (L the lcm of n
        and the weights' orders) and the sum reduced modulo the L-th cyclotomic polynomial once, not after every
        product (reduction is a ring homomorphism Q[x] -> Q(zeta_L), so the value is the same)."""
        if not terms:
            return ZERO
        order = n
        for w, _ in terms:
            order = order * w.order // gcd(order, w.order)
        step = order // n
        total = fmpq_poly([])
        for w, e in terms:
            total += w.lifted(order).left_shift(e % n * step)
        return Num(order, total)

    def __add__(self, other: Num) -> Num:
        order, a, b = self._common(other)
        return Num(order, a + b)

    def __sub__(self, other: Num) -> Num:
        order, a, b = self._common(other)
        return Num(order, a - b)

    def __mul__(self, other: Num) -> Num:
        order, a, b = self._common(other)
        return Num(order, a * b)

    def __neg__(self) -> Num:
        return Num(self.order, -self.poly)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Num):
            return NotImplemented
        if other is self:
            return True
        _, a, b = self._common(other)
        return bool(a == b)

    __hash__ = None  # type: ignore[assignment]

    def inverse(self) -> Num:
        """The exact inverse (ZeroDivisionError for 0)."""
        if self.poly.is_zero():
            raise ZeroDivisionError("inverse of zero")
        if self.poly.degree() == 0:
            return Num(1, fmpq_poly([1 / self.poly[0]]))
        g, s, _ = self.poly.xgcd(_modulus(self.order))
        return Num(self.order, s / g)

    def is_zero(self) -> bool:
        """Whether the number is exactly zero (its reduced polynomial is zero)."""
        return bool(self.poly.is_zero())

    def conjugate(self) -> Num:
        """zeta -> zeta^-1."""
        if self.poly.degree() <= 0:
            return self
        dense = [fmpq(0)] * self.order
        for k, c in enumerate(self.poly.coeffs()):
            dense[(-k) % self.order] += c
        return Num(self.order, fmpq_poly(dense))

    def is_real(self) -> bool:
        """Whether the number is exactly real (equal to its complex conjugate in Q(zeta_N))."""
        return self == self.conjugate()

    def as_rational(self) -> fmpq | None:
        """The value when it is rational (a constant polynomial), else None."""
        degree = self.poly.degree()
        if degree <= 0:
            return self.poly[0] if degree == 0 else fmpq(0)
        return None

    def ball(self) -> acb:
        """p(zeta_N) with zeta_N = exp(2 pi i / N) enclosed by Arb (working precision; cached)."""
        prec = int(ctx.prec)
        if self._ball is None or self._ball[0] != prec:
            q = self.as_rational()
            value = acb(q) if q is not None else acb_poly(self.poly.coeffs())(acb(fmpq(2, self.order)).exp_pi_i())
            self._ball = (prec, value)
        return self._ball[1]

    def __repr__(self) -> str:
        q = self.as_rational()
        return str(q) if q is not None else f"Num({self.order}, {self.poly})"


ZERO = Num.rational(0)
ONE = Num.rational(1)
