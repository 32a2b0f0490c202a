"""Exact cosines of rational multiples of pi, all in one cyclotomic field Q(zeta_N) (the weights of one scheme)."""

from __future__ import annotations

from collections.abc import Iterable
from fractions import Fraction
from math import lcm

from flint import fmpq

from rigsub.exact.cyclotomic import CyclotomicField, Exact, simplify


class AngleField:
    """The field Q(zeta_N) with N the least order containing cos(pi a) for every given rational a.

    cos(pi p/q) = (zeta_2q^p + zeta_2q^-p) / 2 lies in Q(zeta_2q); all cosines
    of one scheme are built in the same field Q(zeta_N), N = lcm of the 2q,
    because elements of different cyclotomic fields do not mix in exact
    matrices. Rational values come out as ``fmpq``.

    >>> F = AngleField([Fraction(1, 3), Fraction(1, 4)])
    >>> F.order, F.cos_pi(Fraction(1, 3))
    (24, 1/2)
    >>> (F.cos_pi(Fraction(1, 4)) ** 2) == fmpq(1, 2)
    True
    """

    __slots__ = ("field", "order")

    def __init__(self, angles: Iterable[Fraction]) -> None:
        self.order = lcm(2, *(2 * Fraction(a).denominator for a in angles))
        self.field = CyclotomicField.of(self.order)

    def cos_pi(self, angle: Fraction) -> Exact:
        """cos(pi * angle), exactly; ``angle`` must be a multiple of 2/order."""
        a = Fraction(angle)
        exponent = a * self.order / 2
        if exponent.denominator != 1:
            raise ValueError(f"cos(pi*{a}) does not lie in Q(zeta_{self.order})")
        e = int(exponent)
        value = (self.field.zeta(e) + self.field.zeta(-e)) / 2
        return simplify(value)


def rational(value: object, name: str) -> Fraction:
    """A parameter value as an exact rational ('1/8', '0.125', 3, Fraction); ValueError with a one-line message."""
    if isinstance(value, Fraction):
        return value
    if isinstance(value, bool):
        raise ValueError(f"{name} must be a rational number, not {value!r}")
    if isinstance(value, int):
        return Fraction(value)
    if isinstance(value, fmpq):
        return Fraction(int(value.p), int(value.q))
    if isinstance(value, str):
        try:
            return Fraction(value.strip())
        except (ValueError, ZeroDivisionError):
            pass
    raise ValueError(f"{name} must be a rational number such as 1/8, got {value!r}")


def to_fmpq(x: Fraction) -> fmpq:
    """The same rational as a FLINT fmpq."""
    return fmpq(x.numerator, x.denominator)
