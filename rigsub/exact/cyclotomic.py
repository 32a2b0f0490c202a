"""Exact arithmetic in the cyclotomic field Q(zeta_N): the home of every valence-dependent weight."""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable
from typing import Any, Union

from flint import acb, acb_poly, ctx, fmpq, fmpq_poly, fmpz, fmpz_poly

from rigsub.kernel.balls import MAX_PRECISION, precision
from rigsub.kernel.errors import Undecided

Exact = Union[fmpq, "Cyclo"]

FIELDS_KEPT = 8
"""Fields shared by ``CyclotomicField.of``: one valence uses a few (Q(zeta_n), Q(zeta_4n), the symbol's orders), and
each field caches up to N powers of zeta, so a sweep over a long range must not keep the fields of every valence."""


HORNER_IN_ARB_BELOW = 1024
"""Below this precision Arb evaluates a polynomial at a ball by Horner's rule (acb_poly_evaluate) on coefficients
rounded as acb(c) rounds them: the same operations in the same order as the loop of ``Cyclo.ball``, so the same
enclosure, computed in C; at and above it Arb may switch to rectangular splitting (another valid enclosure, other last
bits), so the loop is kept there and every precision has one evaluation order (reproducible certificates)."""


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
        """The element p(zeta_N) of this field, p reduced modulo the N-th cyclotomic polynomial."""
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
        if exponent == 0:
            return Cyclo(self.field, fmpq_poly([1]))
        result: Cyclo | None = None
        base = self
        while True:
            if exponent & 1:
                result = base if result is None else result * base
            exponent >>= 1
            if not exponent:
                assert result is not None
                return result
            base = base * base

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
        """Whether the element is exactly zero (its reduced polynomial in zeta_N vanishes)."""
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
        """Whether the element is exactly real: equal to its complex conjugate in Q(zeta_N)."""
        return self == self.conjugate()

    def ball(self) -> acb:
        """An enclosure of the value at the working precision."""
        prec = int(ctx.prec)
        if self._ball is not None and self._ball[0] == prec:
            return self._ball[1]
        coeffs = self.poly.coeffs()
        if len(coeffs) <= 1:
            value = acb(coeffs[0]) if coeffs else acb(0)
        elif prec < HORNER_IN_ARB_BELOW:
            value = acb_poly(self.poly)(self.field.zeta_ball())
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


def exact_sum(values: Iterable[Exact]) -> Exact:
    """The exact sum, simplified: rationals added as rationals, and each cyclotomic element once times the number
    of times that same object occurs (rows of S repeat one weight object at many labels)."""
    rational = fmpq(0)
    repeated: dict[int, list[Any]] = {}
    for x in values:
        if isinstance(x, Cyclo):
            entry = repeated.setdefault(id(x), [x, 0])
            entry[1] += 1
        else:
            rational += x
    total: Exact = rational
    for x, count in repeated.values():
        total = total + x * count
    return simplify(total)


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
        raise Undecided("sign of a nonzero cyclotomic number not separated from 0")
    return _rational_sign(fmpq(x))


def _rational_sign(q: fmpq) -> int:
    return (q > 0) - (q < 0)


def exact_is_real(x: Exact) -> bool:
    """Is an exact value real? Decided exactly: a cyclotomic value is real iff it equals its conjugate."""
    return x.is_real() if isinstance(x, Cyclo) else True


def field_order(x: Exact) -> int:
    """The order N of the field Q(zeta_N) that ``x`` is represented in (1 for a rational)."""
    return x.field.order if isinstance(x, Cyclo) else 1


def embed(x: Exact, order: int) -> Cyclo:
    """``x`` in Q(zeta_m) as an element of Q(zeta_order) for m | order, exactly: zeta_m = zeta_order^(order/m).

    A rational embeds into every field; ``ValueError`` when m does not divide ``order``.
    """
    target = CyclotomicField.of(order)
    if not isinstance(x, Cyclo):
        return Cyclo(target, fmpq_poly([x]))
    m = x.field.order
    if order % m:
        raise ValueError(f"Q(zeta_{m}) is not a subfield of Q(zeta_{order})")
    if m == order:
        return x
    ratio = order // m
    spread = [fmpq(0)] * (ratio * max(x.poly.degree(), 0) + 1)
    for e, c in enumerate(x.poly.coeffs()):
        spread[ratio * e] = c
    return target.element(fmpq_poly(spread))


def descend(x: Cyclo, order: int) -> Cyclo | None:
    """``x`` in Q(zeta_m) as an element of the subfield Q(zeta_order), order | m, or None when it is not in it.

    Exact, one prime p of m/order at a time (Washington, Introduction to Cyclotomic Fields, ch. 2):
    - p^2 | m: Phi_m(X) = Phi_(m/p)(X^p), so {zeta_m^r : r < p} is a basis over Q(zeta_(m/p)) and x descends
      iff only exponents divisible by p occur;
    - p || m: x = sum_(t<p) zeta_p^t Y_t with Y_t in Q(zeta_(m/p)) (zeta_m = zeta_(m/p)^u zeta_p^v where
      u p + v m/p = 1); {zeta_p^t : 0 < t < p} is a basis, so x descends iff Y_1 = ... = Y_(p-1), to Y_0 - Y_1.
    """
    m = x.field.order
    if m % order:
        raise ValueError(f"Q(zeta_{order}) is not a subfield of Q(zeta_{m})")
    current: Cyclo | None = x
    while current is not None and m != order:
        p = _smallest_prime_factor(m // order)
        current = _descend_square(current, p) if (m // p) % p == 0 else _descend_coprime(current, p)
        m //= p
    return current


def in_field(x: Exact, order: int) -> Cyclo | None:
    """``x`` as an element of Q(zeta_order) when it lies in that field, else None; decided exactly.

    Q(zeta_m) ∩ Q(zeta_N) = Q(zeta_gcd(m, N)) (Washington, Introduction to Cyclotomic Fields, ch. 2): descend to
    the intersection, then embed.
    """
    if isinstance(x, Cyclo):
        common = math.gcd(x.field.order, order)
        lowered = x if common == x.field.order else descend(x, common)
        if lowered is None:
            return None
        x = lowered
    return embed(x, order)


def _smallest_prime_factor(k: int) -> int:
    p = 2
    while p * p <= k:
        if k % p == 0:
            return p
        p += 1
    return k


def _descend_square(x: Cyclo, p: int) -> Cyclo | None:
    coeffs = x.poly.coeffs()
    if any(c != 0 for e, c in enumerate(coeffs) if e % p):
        return None
    return CyclotomicField.of(x.field.order // p).element(fmpq_poly(coeffs[::p]))


def _descend_coprime(x: Cyclo, p: int) -> Cyclo | None:
    low = x.field.order // p
    field = CyclotomicField.of(low)
    u = pow(p, -1, low) if low > 1 else 0
    v = (1 - u * p) // low
    parts: list[dict[int, fmpq]] = [{} for _ in range(p)]
    for e, c in enumerate(x.poly.coeffs()):
        if c != 0:
            terms = parts[(v * e) % p]
            exponent = (u * e) % low
            terms[exponent] = terms.get(exponent, fmpq(0)) + c
    values = [field.from_exponents(terms) for terms in parts]
    if any(y != values[1] for y in values[2:]):
        return None
    return values[0] - values[1]


__all__ = [
    "FIELDS_KEPT",
    "Cyclo",
    "CyclotomicField",
    "Exact",
    "descend",
    "embed",
    "exact_ball",
    "exact_is_real",
    "exact_is_zero",
    "field_order",
    "in_field",
    "real_sign",
    "simplify",
]
