"""Lossless JSON encodings of the numbers a certificate holds: dyadic balls, rationals, elements of Q(zeta_N).

A real ball is {"mid": "M*2^E", "rad": "M*2^E"} with integers M, E: the binary midpoint and radius exactly,
so a reader gets back precisely the ball that was written. A rational is "p/q" (or "p"); an element of
Q(zeta_N) is {"order": N, "coeffs": ["p/q", ...]}, the coefficients of a polynomial in zeta_N = exp(2 pi i/N).
Every reader bounds the sizes it accepts (rigsub.kernel.limits) before converting.
"""

from __future__ import annotations

import re
import typing
from dataclasses import dataclass
from typing import Any

from flint import acb, arb, arf, fmpq, fmpz

from rigsub.kernel.errors import SchemaError, brief
from rigsub.kernel.limits import MAX_DIGITS, MAX_DYADIC_EXPONENT, MAX_ORDER

_INTEGER = re.compile(r"-?[0-9]+")
_RATIONAL = re.compile(r"(-?[0-9]+)(?:/([0-9]+))?")


def read_integer_text(text: str, where: str) -> fmpz:
    """An integer written in decimal, at most MAX_DIGITS digits."""
    if len(text) - text.startswith("-") > MAX_DIGITS:
        raise SchemaError(f"{where}: an integer of more than {MAX_DIGITS} digits")
    if not _INTEGER.fullmatch(text):
        raise SchemaError(f"{where}: expected an integer, got {text[:40]!r}")
    return fmpz(text)


def dyadic(x: arf | arb) -> str:
    """An exact binary number as 'M*2^E'."""
    man, exp = x.man_exp()
    return f"{man}*2^{exp}"  # FLINT's decimal conversion: quasi-linear, where Python's int -> str is quadratic


_ZERO = "0*2^0"
"""dyadic(0): the midpoint of a zero ball and the radius of every exact one."""


_DYADICS: dict[str, arf] = {}
_DYADICS_LIMIT = 4096
"""Recently read dyadic texts (certificates repeat 0, 1/16, ... in every block); bounded."""


_DYADIC = re.compile(r"(-?[0-9]+)\*2\^(-?[0-9]+)")


def read_dyadic(text: Any, where: str, suffix: str = "") -> arf:
    """The exact binary number M*2^E (each part a decimal integer of at most MAX_DIGITS digits); an error names
    ``where + suffix`` (joined only when there is an error)."""
    if type(text) is str:
        known = _DYADICS.get(text)
        if known is not None:
            return known
    where = f"{where}{suffix}"
    if not isinstance(text, str):
        raise SchemaError(f"{where}: expected a dyadic number 'M*2^E', got {brief(text)}")
    if len(text) > 2 * MAX_DIGITS + 8:
        raise SchemaError(f"{where}: an integer of more than {MAX_DIGITS} digits")
    match = _DYADIC.fullmatch(text)
    if match is None:
        raise SchemaError(f"{where}: malformed dyadic number {text[:40]!r} (expected 'M*2^E')")
    man_text, exp_text = match.groups()
    if len(man_text.lstrip("-")) > MAX_DIGITS or len(exp_text.lstrip("-")) > MAX_DIGITS:
        raise SchemaError(f"{where}: an integer of more than {MAX_DIGITS} digits")
    exp = int(exp_text)
    if abs(exp) > MAX_DYADIC_EXPONENT:
        raise SchemaError(f"{where}: dyadic exponent {exp} out of range (|E| <= {MAX_DYADIC_EXPONENT})")
    value = arf((int(man_text), exp))
    if len(_DYADICS) >= _DYADICS_LIMIT:
        _DYADICS.clear()
    _DYADICS[text] = value
    return value


def real_ball(x: arb) -> dict[str, str]:
    """A real ball, losslessly."""
    if x.is_exact():  # most recorded balls: exact eigenvalues, zero imaginary parts
        if x.is_zero():
            return {"mid": _ZERO, "rad": _ZERO}
        if x.is_finite():
            return {"mid": dyadic(x), "rad": _ZERO}
    if not x.is_finite():
        raise ValueError("cannot record a non-finite ball")
    return {"mid": dyadic(x.mid()), "rad": dyadic(x.rad())}


def read_real_ball(data: Any, where: str, suffix: str = "") -> arb:
    """The ball [mid - rad, mid + rad]: the midpoint exactly as written, the radius rounded up to Arb's radius
    precision (never rounded at the working precision); an error names ``where + suffix``."""
    if not isinstance(data, dict) or len(data) != 2 or "mid" not in data or "rad" not in data:
        raise SchemaError(f"{where}{suffix}: expected a ball {{'mid', 'rad'}}, got {brief(data, 60)}")
    mid, rad = read_dyadic(data["mid"], where, f"{suffix}.mid"), read_dyadic(data["rad"], where, f"{suffix}.rad")
    if rad < 0:
        raise SchemaError(f"{where}{suffix}: negative ball radius")
    return arb(mid, rad)


def complex_ball(z: acb) -> dict[str, dict[str, str]]:
    """A complex ball as two real balls, losslessly."""
    return {"re": real_ball(z.real), "im": real_ball(z.imag)}


_COMPLEX: dict[tuple[str, str, str, str], acb] = {}
_COMPLEX_LIMIT = 4096
"""Recently read complex balls by their four dyadic texts (every block repeats 0, 1/16, ...); bounded."""


def read_complex_ball(data: Any, where: str) -> acb:
    """A complex ball {"re": ball, "im": ball} read losslessly from a certificate; SchemaError naming ``where``
    otherwise."""
    if not isinstance(data, dict) or len(data) != 2 or "re" not in data or "im" not in data:
        raise SchemaError(f"{where}: expected a complex ball {{'re', 'im'}}, got {brief(data, 60)}")
    re, im = data["re"], data["im"]
    key = None
    if type(re) is dict and type(im) is dict and len(re) == 2 and len(im) == 2:
        parts = (re.get("mid"), re.get("rad"), im.get("mid"), im.get("rad"))
        if all(type(p) is str for p in parts):
            key = typing.cast(tuple[str, str, str, str], parts)
            known = _COMPLEX.get(key)
            if known is not None:
                return known
    value = acb(read_real_ball(re, where, ".re"), read_real_ball(im, where, ".im"))
    if key is not None:  # only a ball read in full is remembered
        if len(_COMPLEX) >= _COMPLEX_LIMIT:
            _COMPLEX.clear()
        _COMPLEX[key] = value
    return value


def rational(q: fmpq) -> str:
    """'p/q', or 'p' for an integer (FLINT's canonical form, converted to decimal in quasi-linear time: a definition's
    SHA-256 writes every weight again, and Python's int -> str is quadratic in the digits)."""
    return str(q)


_RATIONALS: dict[str, fmpq] = {}
_RATIONALS_LIMIT = 4096
"""Recently read rational texts; bounded."""


def read_rational(text: Any, where: str) -> fmpq:
    """An exact rational 'p/q' or 'p' (q > 0, at most MAX_DIGITS digits each)."""
    if type(text) is str:
        known = _RATIONALS.get(text)
        if known is not None:
            return known
    if not isinstance(text, str):
        raise SchemaError(f"{where}: expected an exact rational 'p/q', got {brief(text)}")
    if len(text) > 2 * MAX_DIGITS + 2:
        raise SchemaError(f"{where}: a rational of more than {MAX_DIGITS} digits")
    match = _RATIONAL.fullmatch(text)
    if match is None:
        raise SchemaError(f"{where}: expected an exact rational 'p/q', got {text[:40]!r}")
    numerator = read_integer_text(match.group(1), where)
    denominator = read_integer_text(match.group(2), where) if match.group(2) is not None else fmpz(1)
    if denominator == 0:
        raise SchemaError(f"{where}: zero denominator")
    value = fmpq(numerator, denominator)
    if len(_RATIONALS) >= _RATIONALS_LIMIT:
        _RATIONALS.clear()
    _RATIONALS[text] = value
    return value


@dataclass(frozen=True)
class ExactValue:
    """An element of Q(zeta_order) as the coefficients (low degree first) of a polynomial in zeta_order.

    A neutral exchange form: the producer converts from its field elements, the checker into its own.
    ``order`` 1 with one coefficient is a rational.
    """

    order: int
    coeffs: tuple[fmpq, ...]

    @staticmethod
    def of_rational(q: fmpq) -> ExactValue:
        """The rational q as an exact value (order 1, one coefficient)."""
        return ExactValue(1, (q,))

    def rational_value(self) -> fmpq | None:
        """The value when it is written as a rational (a constant polynomial), else None."""
        if len(self.coeffs) > 1 and any(c != 0 for c in self.coeffs[1:]):
            return None
        return self.coeffs[0] if self.coeffs else fmpq(0)

    def to_json(self) -> str | dict[str, Any]:
        """The certificate form: a rational as its string ("3/8"), anything else as {"order": N, "coeffs": [rational
        strings, low degree first]}."""
        coeffs = self.coeffs
        if len(coeffs) == 1:
            return rational(coeffs[0])
        q = self.rational_value()
        if q is not None:
            return rational(q)
        return {"order": self.order, "coeffs": [rational(c) if c else "0" for c in coeffs]}

    @staticmethod
    def read(data: Any, where: str) -> ExactValue:
        """A weight: 'p/q' or {'order': N, 'coeffs': [...]} with 1 <= N <= MAX_ORDER and at most N coefficients."""
        if isinstance(data, str):
            return ExactValue.of_rational(read_rational(data, where))
        if not isinstance(data, dict) or set(data) != {"order", "coeffs"}:
            raise SchemaError(f"{where}: expected 'p/q' or {{'order': N, 'coeffs': [...]}}, got {brief(data, 60)}")
        order, coeffs = data["order"], data["coeffs"]
        if type(order) is not int or not 1 <= order <= MAX_ORDER:
            raise SchemaError(f"{where}.order must be an integer in 1..{MAX_ORDER}, got {brief(order, 20)}")
        if not isinstance(coeffs, list) or len(coeffs) > order:
            raise SchemaError(f"{where}.coeffs must be a list of at most {order} rationals")
        return ExactValue(order, tuple(read_rational(c, f"{where}.coeffs[{i}]") for i, c in enumerate(coeffs)))


__all__ = [
    "ExactValue",
    "complex_ball",
    "dyadic",
    "rational",
    "read_complex_ball",
    "read_dyadic",
    "read_integer_text",
    "read_rational",
    "read_real_ball",
    "real_ball",
]
