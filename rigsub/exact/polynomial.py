"""Exact univariate polynomials over Q or Q(zeta_N): Euclid, square-free decomposition, ball images."""

from __future__ import annotations

from collections.abc import Sequence
from typing import cast

from flint import acb, acb_poly, fmpq, fmpq_poly

from rigsub.exact.cyclotomic import Cyclo, CyclotomicField, Exact, exact_ball, exact_is_zero, simplify


def _inverse(x: Exact) -> Exact:
    if isinstance(x, Cyclo):
        return simplify(x.inverse())
    return fmpq(1) / x


class FieldPoly:
    """A polynomial sum_k c_k z^k with exact coefficients (rationals or elements of one Q(zeta_N)).

    Coefficients are stored low degree first, without trailing zeros; the
    zero polynomial has degree -1.

    >>> p = FieldPoly.from_roots([fmpq(1, 2), fmpq(1, 2), fmpq(3)])
    >>> [(str(f), m) for f, m in p.squarefree_decomposition()]
    [('z - 3', 1), ('z - 1/2', 2)]
    """

    __slots__ = ("coeffs",)

    def __init__(self, coeffs: Sequence[Exact]) -> None:
        trimmed = [simplify(c) for c in coeffs]
        while trimmed and exact_is_zero(trimmed[-1]):
            trimmed.pop()
        self.coeffs: tuple[Exact, ...] = tuple(trimmed)

    @staticmethod
    def linear(root: Exact) -> FieldPoly:
        """z - root, for a root in simplified form (``simplify``: a rational value as fmpq), without cleaning again."""
        poly = FieldPoly.__new__(FieldPoly)
        poly.coeffs = (-root, fmpq(1))
        return poly

    @staticmethod
    def from_roots(roots: Sequence[Exact]) -> FieldPoly:
        """The monic polynomial prod (z - r) over the given exact roots."""
        result = FieldPoly([fmpq(1)])
        for r in roots:
            result = result * FieldPoly([-r, fmpq(1)])
        return result

    @property
    def degree(self) -> int:
        """The degree (-1 for the zero polynomial)."""
        return len(self.coeffs) - 1

    def is_zero(self) -> bool:
        """Whether this is the zero polynomial (no coefficients are stored)."""
        return not self.coeffs

    def field(self) -> CyclotomicField | None:
        """The cyclotomic field of the coefficients, or None when every coefficient is rational."""
        for c in self.coeffs:
            if isinstance(c, Cyclo):
                return c.field
        return None

    def is_rational(self) -> bool:
        """Whether every coefficient is rational."""
        return all(not isinstance(c, Cyclo) for c in self.coeffs)

    def rational_poly(self) -> fmpq_poly:
        """The same polynomial as a FLINT fmpq_poly (only for rational coefficients)."""
        if not self.is_rational():
            raise ValueError("not a rational polynomial")
        return fmpq_poly(cast(list[fmpq], list(self.coeffs)))

    def leading(self) -> Exact:
        """The leading coefficient (exact, nonzero for a nonzero polynomial)."""
        return self.coeffs[-1]

    def __add__(self, other: FieldPoly) -> FieldPoly:
        n = max(len(self.coeffs), len(other.coeffs))
        a = list(self.coeffs) + [fmpq(0)] * (n - len(self.coeffs))
        b = list(other.coeffs) + [fmpq(0)] * (n - len(other.coeffs))
        return FieldPoly([x + y for x, y in zip(a, b, strict=True)])

    def __neg__(self) -> FieldPoly:
        return FieldPoly([-c for c in self.coeffs])

    def __sub__(self, other: FieldPoly) -> FieldPoly:
        return self + (-other)

    def __mul__(self, other: FieldPoly) -> FieldPoly:
        if self.is_zero() or other.is_zero():
            return FieldPoly([])
        if self.is_rational() and other.is_rational():
            product = self.rational_poly() * other.rational_poly()
            return FieldPoly(product.coeffs())
        out: list[Exact] = [fmpq(0)] * (len(self.coeffs) + len(other.coeffs) - 1)
        for i, x in enumerate(self.coeffs):
            if exact_is_zero(x):
                continue
            for j, y in enumerate(other.coeffs):
                out[i + j] = out[i + j] + x * y
        return FieldPoly(out)

    def scale(self, factor: Exact) -> FieldPoly:
        """factor times the polynomial, exactly."""
        return FieldPoly([c * factor for c in self.coeffs])

    def monic(self) -> FieldPoly:
        """The polynomial divided by its leading coefficient, exactly (the zero polynomial, and a monic one, stay as
        they are)."""
        if self.is_zero() or self.coeffs[-1] == 1:
            return self
        return self.scale(_inverse(self.leading()))

    def divmod(self, divisor: FieldPoly) -> tuple[FieldPoly, FieldPoly]:
        """Exact Euclidean division."""
        if divisor.is_zero():
            raise ZeroDivisionError("polynomial division by zero")
        if self.is_rational() and divisor.is_rational():
            q, r = divmod(self.rational_poly(), divisor.rational_poly())
            return FieldPoly(q.coeffs()), FieldPoly(r.coeffs())
        remainder = list(self.coeffs)
        inv_lead = _inverse(divisor.leading())
        dd = divisor.degree
        quotient: list[Exact] = [fmpq(0)] * max(len(remainder) - dd, 0)
        for k in range(len(remainder) - 1 - dd, -1, -1):
            c = simplify(remainder[k + dd] * inv_lead)
            if exact_is_zero(c):
                continue
            quotient[k] = c
            for i, d in enumerate(divisor.coeffs):
                remainder[k + i] = remainder[k + i] - c * d
        return FieldPoly(quotient), FieldPoly(remainder[:dd])

    def __mod__(self, divisor: FieldPoly) -> FieldPoly:
        return self.divmod(divisor)[1]

    def gcd(self, other: FieldPoly) -> FieldPoly:
        """The monic greatest common divisor (zero only if both are zero)."""
        if self.is_rational() and other.is_rational():
            g = self.rational_poly().gcd(other.rational_poly())
            return FieldPoly(g.coeffs()).monic()
        a, b = self, other
        while not b.is_zero():
            a, b = b, (a % b).monic()
        return a.monic()

    def inverse_mod(self, modulus: FieldPoly) -> FieldPoly:
        """The inverse of this polynomial modulo a coprime ``modulus`` (extended Euclid); ValueError if not coprime."""
        r0, r1 = modulus, self % modulus
        s0, s1 = FieldPoly([]), FieldPoly([fmpq(1)])
        while not r1.is_zero():
            q, r = r0.divmod(r1)
            r0, r1 = r1, r
            s0, s1 = s1, s0 - q * s1
        if r0.degree != 0:
            raise ValueError("not invertible: the polynomials have a common factor")
        return s0.scale(_inverse(r0.leading())) % modulus

    def derivative(self) -> FieldPoly:
        """The derivative, exactly."""
        return FieldPoly([c * k for k, c in enumerate(self.coeffs)][1:])

    def evaluate(self, x: Exact) -> Exact:
        """The value at an exact point, exactly (Horner's rule, simplified)."""
        result: Exact = fmpq(0)
        for c in reversed(self.coeffs):
            result = result * x + c
        return simplify(result)

    def compose_power(self, k: int) -> FieldPoly:
        """p(z^k)."""
        out: list[Exact] = [fmpq(0)] * (k * self.degree + 1) if self.coeffs else []
        for i, c in enumerate(self.coeffs):
            out[i * k] = c
        return FieldPoly(out)

    def substitute_scaled(self, factor: Exact) -> FieldPoly:
        """p(factor * z)."""
        out: list[Exact] = []
        power: Exact = fmpq(1)
        for c in self.coeffs:
            out.append(c * power)
            power = simplify(power * factor)
        return FieldPoly(out)

    def squarefree_decomposition(self) -> list[tuple[FieldPoly, int]]:
        """Yun's algorithm: monic square-free, pairwise coprime f_i with p = lc * prod f_i^i."""
        if self.degree <= 0:
            return []
        p = self.monic()
        dp = p.derivative()
        a = p.gcd(dp)
        b = p.divmod(a)[0]
        c = dp.divmod(a)[0]
        d = c - b.derivative()
        factors: list[tuple[FieldPoly, int]] = []
        i = 1
        while b.degree > 0:
            g = b.gcd(d)
            if g.degree > 0:
                factors.append((g, i))
            b = b.divmod(g)[0]
            c = d.divmod(g)[0]
            d = c - b.derivative()
            i += 1
        return factors

    def ball_poly(self) -> acb_poly:
        """An acb_poly whose coefficient balls contain the exact coefficients (working precision)."""
        return acb_poly([exact_ball(c) for c in self.coeffs])

    def ball_eval(self, z: acb) -> acb:
        """An enclosure of the value at a complex ball: the coefficients enclosed at the working precision and evaluated
        in ball arithmetic."""
        return self.ball_poly()(z)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, FieldPoly):
            return NotImplemented
        return (self - other).is_zero()

    __hash__ = None  # type: ignore[assignment]

    def __str__(self) -> str:
        if not self.coeffs:
            return "0"
        parts = []
        for k in range(self.degree, -1, -1):
            c = self.coeffs[k]
            if exact_is_zero(c):
                continue
            mono = "" if k == 0 else ("z" if k == 1 else f"z^{k}")
            if isinstance(c, Cyclo):
                parts.append(f"({c.poly})" + (f"*{mono}" if mono else ""))
            elif mono and c == 1:
                parts.append(mono)
            elif mono and c == -1:
                parts.append("-" + mono)
            else:
                parts.append(f"{c}" + (f"*{mono}" if mono else ""))
        text = " + ".join(parts)
        return text.replace("+ -", "- ")

    def __repr__(self) -> str:
        return f"FieldPoly({self})"


__all__ = ["FieldPoly"]
