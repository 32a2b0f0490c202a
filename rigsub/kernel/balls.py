"""Ball arithmetic helpers over Arb: working precision, three-valued comparisons, sound decimal output."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import Any

from flint import acb, acb_mat, acb_poly, arb, arf, ctx, fmpq, fmpq_mat, fmpq_poly, fmpz, fmpz_poly

Rational = fmpq

FLINT_TYPES = (acb, acb_mat, acb_poly, arb, arf, fmpq, fmpq_mat, fmpq_poly, fmpz, fmpz_poly)
"""The Arb/FLINT types the independent checker builds on (re-exported so that only core imports flint)."""

DEFAULT_PRECISION = 128
MAX_PRECISION = 2048


@contextlib.contextmanager
def precision(bits: int) -> Iterator[int]:
    """Run a block at ``bits`` of working precision (restored afterwards)."""
    saved = ctx.prec
    ctx.prec = bits
    try:
        yield bits
    finally:
        ctx.prec = saved


def working_precision() -> int:
    """The current working precision in bits."""
    return int(ctx.prec)


def rational(value: Any) -> fmpq:
    """An exact rational from an int, a fmpq or a ``fractions.Fraction``."""
    if isinstance(value, fmpq):
        return value
    if isinstance(value, (int, fmpz)):
        return fmpq(value)
    numerator = getattr(value, "numerator", None)
    denominator = getattr(value, "denominator", None)
    if numerator is not None and denominator is not None:
        return fmpq(int(numerator), int(denominator))
    raise TypeError(f"not an exact rational: {value!r}")


def decimal_digits(bits: int) -> int:
    """Decimal digits that represent ``bits`` of binary precision (plus guard digits)."""
    return max(6, int(bits * 0.30103) + 3)


def exact_decimal(digits: int, exponent: int) -> str:
    """The exact decimal string of digits * 10^exponent (no rounding).

    >>> exact_decimal(-12345, -3), exact_decimal(7, 2), exact_decimal(5, -4)
    ('-12.345', '700', '0.0005')
    """
    sign = "-" if digits < 0 else ""
    if digits == 0:
        return "0"
    while digits % 10 == 0 and exponent < 0:
        digits //= 10
        exponent += 1
    text = str(abs(digits))
    if exponent >= 0:
        return sign + text + "0" * exponent
    point = len(text) + exponent
    if point > 0:
        return sign + text[:point] + "." + text[point:]
    return sign + "0." + "0" * (-point) + text


def ball_to_json(x: arb, digits: int | None = None) -> dict[str, str]:
    """A real ball as ``{"mid": decimal, "rad": decimal}`` such that the true value lies in [mid-rad, mid+rad].

    The decimal interval contains the binary ball (outward rounding by Arb's
    ``mid_rad_10exp``; the strings are exact, never rounded again), so reading
    it back never loses the enclosed value.

    >>> with precision(64):
    ...     ball_to_json(arb(1) / 3, digits=8)
    {'mid': '0.3333333333333', 'rad': '2e-13'}
    """
    if not x.is_finite():
        raise ValueError("cannot serialise a non-finite ball")
    n = digits if digits is not None else decimal_digits(working_precision())
    mid, rad, exp = x.mid_rad_10exp(n)
    return {"mid": exact_decimal(int(mid), int(exp)), "rad": _scientific(int(rad), int(exp))}


def _scientific(digits: int, exponent: int) -> str:
    """digits * 10^exponent written exactly in scientific notation (e.g. '1.4693681e-39')."""
    if digits == 0:
        return "0"
    text = str(digits).rstrip("0")
    exponent += len(str(digits)) - len(text)
    point_exponent = exponent + len(text) - 1
    mantissa = text[0] + ("." + text[1:] if len(text) > 1 else "")
    return f"{mantissa}e{point_exponent}"


def complex_to_json(z: acb, digits: int | None = None) -> dict[str, dict[str, str]]:
    """A complex ball as a pair of real balls ``{"re": ..., "im": ...}``."""
    return {"re": ball_to_json(z.real, digits), "im": ball_to_json(z.imag, digits)}


__all__ = [
    "DEFAULT_PRECISION",
    "FLINT_TYPES",
    "MAX_PRECISION",
    "Rational",
    "ball_to_json",
    "complex_to_json",
    "decimal_digits",
    "exact_decimal",
    "precision",
    "rational",
    "working_precision",
]
