"""Exact arithmetic in the cyclotomic field Q(zeta_N): the home of every valence-dependent weight."""

from __future__ import annotations

import functools
from typing import Union

from flint import acb, ctx, fmpq, fmpq_poly, fmpz, fmpz_poly

from rigsub.kernel.balls import MAX_PRECISION, precision
from rigsub.kernel.errors import PrecisionExhausted

Exact = Union[fmpq, "Cyclo"]

FIELDS_KEPT = 8
"""Fields shared by ``CyclotomicField.of``: one valence uses a few (Q(zeta_n), Q(zeta_4n), the symbol's orders), and
each field caches up to N powers of zeta, so a sweep over a long range must not keep the fields of every valence."""


class CyclotomicField:
    """The field Q(zeta_N) with zeta_N = exp(2 pi i / N).

    Elements are polynomials in zeta of degree < phi(N), reduced modulo the
    cyclotomic polynomial Phi_N: a canonical form, so equality is exact
    polynomial equality.

    >>> F = CyclotomicField.of(5)
    >>> c1, c2 = F.cos2pi(1), F.cos2pi(2)
    >>> c1 + c2 == fmpq(-1, 2)      # cos(2pi/5) + cos(4pi/5) = -1/2
    True
    >>> (4 * c1 * c1 + 2 * c1 - 1).is_zero()
    True
    """

    __slots__ = ("_powers", "_zeta_balls", "degree", "modulus", "order")

    def __init__(self, order: int) -> None:
        if order < 1:
            raise ValueError("the order of a root of unity is a positive integer")
        self.order = order
        self.modulus = fmpq_poly(fmpz_poly.cyclotomic(order).coeffs())
        self.degree = self.modulus.degree()
        self._powers: dict[int, fmpq_poly] = {}
        self._zeta_balls: dict[int, acb] = {}

    @staticmethod
    @functools.lru_cache(maxsize=FIELDS_KEPT)
    def of(order: int) -> CyclotomicField:
        """The (shared) field Q(zeta_order); the ``FIELDS_KEPT`` most recently used fields are kept."""
        return CyclotomicField(order)

    def __repr__(self) -> str:
        return f"CyclotomicField({self.order})"

    def reduce(self, poly: fmpq_poly) -> fmpq_poly:
        """The canonical representative of ``poly(zeta)``."""
        if poly.degree() < self.degree:
            return poly
        return poly % self.modulus

    def power_poly(self, exponent: int) -> fmpq_poly:
        """zeta^exponent as a reduced polynomial (exponent taken modulo N)."""
        e = exponent % self.order
        cached = self._powers.get(e)
        if cached is None:
            cached = self.reduce(fmpq_poly([1]).left_shift(e))
            self._powers[e] = cached
        return cached

    def element(self, poly: fmpq_poly) -> Cyclo:
        return Cyclo(self, self.reduce(poly))

    def zeta(self, exponent: int = 1) -> Cyclo:
        """zeta_N^exponent, exactly."""
        return Cyclo(self, self.power_poly(exponent))

    def cos2pi(self, k: int) -> Cyclo:
        """cos(2 pi k / N) = (zeta^k + zeta^-k) / 2, exactly."""
        return Cyclo(self, (self.power_poly(k) + self.power_poly(-k)) / 2)

    def from_exponents(self, terms: dict[int, fmpq]) -> Cyclo:
        """sum c_e zeta^e for a sparse map exponent -> coefficient."""
        total = fmpq_poly([])
        for e, c in terms.items():
            if c != 0:
                total += self.power_poly(e) * c
        return Cyclo(self, total)

    def zeta_ball(self) -> acb:
        """An enclosure of zeta_N at the working precision."""
        prec = int(ctx.prec)
        ball = self._zeta_balls.get(prec)
        if ball is None:
            ball = acb(fmpq(2, self.order)).exp_pi_i()
            self._zeta_balls[prec] = ball
        return ball


class Cyclo:
    """An exact element of Q(zeta_N), immutable.

    Arithmetic with ``fmpq`` and ``int`` operands is exact; elements of
    different fields do not mix.
    """

    __slots__ = ("_ball", "field", "poly")

    def __init__(self, field: CyclotomicField, poly: fmpq_poly) -> None:
        self.field = field
        self.poly = poly
        self._ball: tuple[int, acb] | None = None

    def _coerce(self, other: object) -> fmpq_poly | None:
        if isinstance(other, Cyclo):
            if other.field is not self.field and other.field.order != self.field.order:
                raise ValueError(f"cannot mix Q(zeta_{self.field.order}) and Q(zeta_{other.field.order})")
            return other.poly
        if isinstance(other, (fmpq, int, fmpz)):
            return fmpq_poly([other])
        return None

    def __add__(self, other: object) -> Cyclo:
        p = self._coerce(other)
        if p is None:
            return NotImplemented
        return Cyclo(self.field, self.poly + p)

    __radd__ = __add__

    def __sub__(self, other: object) -> Cyclo:
        p = self._coerce(other)
        if p is None:
            return NotImplemented
        return Cyclo(self.field, self.poly - p)

    def __rsub__(self, other: object) -> Cyclo:
        p = self._coerce(other)
        if p is None:
            return NotImplemented
        return Cyclo(self.field, p - self.poly)

    def __mul__(self, other: object) -> Cyclo:
        if isinstance(other, (fmpq, int, fmpz)):
            return Cyclo(self.field, self.poly * other)
        p = self._coerce(other)
        if p is None:
            return NotImplemented
        return Cyclo(self.field, self.field.reduce(self.poly * p))

    __rmul__ = __mul__

    def __neg__(self) -> Cyclo:
        return Cyclo(self.field, -self.poly)

    def __pow__(self, exponent: int) -> Cyclo:
        if exponent < 0:
            return self.inverse() ** (-exponent)
        result = Cyclo(self.field, fmpq_poly([1]))
        base = self
        while exponent:
            if exponent & 1:
                result = result * base
            base = base * base
            exponent >>= 1
        return result

    def inverse(self) -> Cyclo:
        """The exact inverse; raises ZeroDivisionError for 0."""
        if self.poly.is_zero():
            raise ZeroDivisionError("inverse of zero in a cyclotomic field")
        g, s, _ = self.poly.xgcd(self.field.modulus)
        return Cyclo(self.field, self.field.reduce(s / g))

    def __truediv__(self, other: object) -> Cyclo:
        if isinstance(other, (fmpq, int, fmpz)):
            if other == 0:
                raise ZeroDivisionError("division by zero")
            return Cyclo(self.field, self.poly / fmpq(other))
        if isinstance(other, Cyclo):
            return self * other.inverse()
        return NotImplemented

    def __rtruediv__(self, other: object) -> Cyclo:
        if isinstance(other, (fmpq, int, fmpz)):
            return self.inverse() * other
        return NotImplemented

    def __eq__(self, other: object) -> bool:
        p = self._coerce(other)
        if p is None:
            return NotImplemented
        return bool(self.poly == p)

    def __ne__(self, other: object) -> bool:
        result = self.__eq__(other)
        if result is NotImplemented:
            return result
        return not result

    __hash__ = None  # type: ignore[assignment]

    def is_zero(self) -> bool:
        return bool(self.poly.is_zero())

    def rational(self) -> fmpq | None:
        """The value as a rational when it is one, else None."""
        if self.poly.degree() <= 0:
            return fmpq(self.poly[0]) if self.poly.degree() == 0 else fmpq(0)
        return None

    def conjugate(self) -> Cyclo:
        """The complex conjugate (zeta -> zeta^-1), exactly."""
        n = self.field.order
        coeffs = self.poly.coeffs()
        if not coeffs:
            return self
        dense = [fmpq(0)] * n
        for e, c in enumerate(coeffs):
            dense[(-e) % n] += c
        return Cyclo(self.field, self.field.reduce(fmpq_poly(dense)))

    def is_real(self) -> bool:
        return self == self.conjugate()

    def ball(self) -> acb:
        """An enclosure of the value at the working precision."""
        prec = int(ctx.prec)
        if self._ball is not None and self._ball[0] == prec:
            return self._ball[1]
        coeffs = self.poly.coeffs()
        if len(coeffs) <= 1:
            value = acb(coeffs[0]) if coeffs else acb(0)
        else:
            zeta = self.field.zeta_ball()
            value = acb(0)
            for c in reversed(coeffs):
                value = value * zeta + acb(c)
        self._ball = (prec, value)
        return value

    def __repr__(self) -> str:
        return f"Cyclo({self.field.order}, {self.poly})"


def exact_ball(x: Exact) -> acb:
    """An enclosure of an exact value (rational or cyclotomic) at the working precision."""
    if isinstance(x, Cyclo):
        return x.ball()
    return acb(x)


def exact_is_zero(x: Exact) -> bool:
    """Exact zero test."""
    if isinstance(x, Cyclo):
        return x.is_zero()
    return bool(x == 0)


def simplify(x: Exact) -> Exact:
    """A cyclotomic value that is rational becomes a ``fmpq``."""
    if isinstance(x, Cyclo):
        q = x.rational()
        if q is not None:
            return q
    return x


def real_sign(x: Exact, start_bits: int = 64) -> int:
    """The sign (-1, 0, 1) of an exact real value, decided exactly.

    Zero is decided by the canonical form; a nonzero value is separated from
    zero by raising the precision (it always separates, and the loop stops at
    ``MAX_PRECISION``).
    """
    if isinstance(x, Cyclo):
        if not x.is_real():
            raise ValueError("sign of a non-real cyclotomic number")
        q = x.rational()
        if q is not None:
            return _rational_sign(q)
        bits = start_bits
        while bits <= MAX_PRECISION:
            with precision(bits):
                re = x.ball().real
                if re > 0:
                    return 1
                if re < 0:
                    return -1
            bits *= 2
        raise PrecisionExhausted("sign of a nonzero cyclotomic number not separated from 0")
    return _rational_sign(fmpq(x))


def _rational_sign(q: fmpq) -> int:
    return (q > 0) - (q < 0)
