"""The checker's own exact numbers: elements of Q(zeta_N) in canonical form, and their ball values."""

from __future__ import annotations

from math import gcd
from typing import Any

from rigsub.kernel.balls import acb, acb_poly, ctx, fmpq, fmpq_poly, fmpz_poly
from rigsub.kernel.schema import SchemaError, read_rational

_MODULI: dict[int, fmpq_poly] = {}


def _modulus(order: int) -> fmpq_poly:
    if order not in _MODULI:
        _MODULI[order] = fmpq_poly(fmpz_poly.cyclotomic(order).coeffs())
    return _MODULI[order]


class Num:
    """p(zeta_N) with p reduced modulo the N-th cyclotomic polynomial (rationals: N = 1)."""

    __slots__ = ("_ball", "order", "poly")

    def __init__(self, order: int, poly: fmpq_poly) -> None:
        self.order = order
        self.poly = poly % _modulus(order) if poly.degree() >= _modulus(order).degree() else poly
        self._ball: tuple[int, acb] | None = None

    @staticmethod
    def rational(q: fmpq) -> Num:
        return Num(1, fmpq_poly([q]))

    @staticmethod
    def read(data: Any) -> Num:
        """A weight of a scheme definition: 'p/q' or {'order': N, 'coeffs': [...]}."""
        if isinstance(data, str):
            return Num.rational(read_rational(data))
        if isinstance(data, dict) and set(data) == {"order", "coeffs"}:
            order = data["order"]
            if not isinstance(order, int) or order < 1 or not isinstance(data["coeffs"], list):
                raise SchemaError(f"malformed cyclotomic weight {data!r}")
            return Num(order, fmpq_poly([read_rational(c) for c in data["coeffs"]]))
        raise SchemaError(f"malformed weight {data!r}")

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
        order = self.order * other.order // gcd(self.order, other.order)
        return order, self.lifted(order), other.lifted(order)

    def __add__(self, other: Num) -> Num:
        order, a, b = self._common(other)
        return Num(order, a + b)

    def __sub__(self, other: Num) -> Num:
        order, a, b = self._common(other)
        return Num(order, a - b)

    def __mul__(self, other: Num) -> Num:
        order, a, b = self._common(other)
        return Num(order, a * b)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Num):
            return NotImplemented
        _, a, b = self._common(other)
        return bool(a == b)

    __hash__ = None  # type: ignore[assignment]

    def inverse(self) -> Num:
        """The exact inverse (ZeroDivisionError for 0)."""
        if self.poly.is_zero():
            raise ZeroDivisionError("inverse of zero")
        g, s, _ = self.poly.xgcd(_modulus(self.order))
        return Num(self.order, s / g)

    def is_zero(self) -> bool:
        return bool(self.poly.is_zero())

    def conjugate(self) -> Num:
        """zeta -> zeta^-1."""
        if self.poly.degree() <= 0:
            return self
        coeffs = self.poly.coeffs()
        dense = [fmpq(0)] * self.order
        for k, c in enumerate(coeffs):
            dense[(-k) % self.order] += c
        return Num(self.order, fmpq_poly(dense))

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


ZERO = Num.rational(fmpq(0))
ONE = Num.rational(fmpq(1))
