"""What a scheme is: a name, exact parameters, and a rule set per valence (data, not code paths)."""

from __future__ import annotations

import abc
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction

from flint import fmpq, fmpz

from rigsub.kernel.balls import rational
from rigsub.kernel.errors import RigsubError, did_you_mean
from rigsub.subdivision.patches import PatchLayout
from rigsub.subdivision.rules import Rules


@dataclass(frozen=True)
class Parameter:
    """A scheme parameter: an exact rational overriding a valence-dependent default."""

    name: str
    meaning: str
    default: str


class Scheme(abc.ABC):
    """A stationary, symmetric subdivision scheme with exact stencils.

    Subclasses set ``name``, ``summary``, ``parameters`` and implement
    ``rules(n)``; ``params`` holds the user's overrides as exact rationals.
    """

    name: str = ""
    summary: str = ""
    parameters: tuple[Parameter, ...] = ()
    minimum_valence: int = 3
    valences: tuple[int, ...] | None = None
    """The only valences the rules hold at (a tuned scheme file's), or None: every valence >= minimum_valence."""
    patch_layout: PatchLayout | None = None
    """The polynomial pieces of the regular part, for schemes that generalise box splines."""

    def __init__(self, params: Mapping[str, fmpq] | None = None) -> None:
        params = dict(params or {})
        known = {p.name for p in self.parameters}
        for key in params:
            if key not in known:
                accepted = ", ".join(sorted(known)) if known else "none"
                hint = did_you_mean(key, known)
                raise RigsubError(f"scheme '{self.name}' has no parameter '{key}'{hint} (accepted: {accepted})")
        self.params: dict[str, fmpq] = params
        self.validate_params()

    def validate_params(self) -> None:
        """Reject parameter values that define no scheme (subclasses may override)."""

    def param(self, key: str) -> fmpq | None:
        """The exact value of parameter ``key`` (after defaults), or None when the scheme has no such parameter."""
        return self.params.get(key)

    def canonical_params(self) -> dict[str, str]:
        """The parameters in canonical exact form, for reports and certificates."""
        return {k: str(self.params[k]) for k in sorted(self.params)}

    def label(self) -> str:
        """The scheme's name with its parameters in canonical form, e.g. ``loop(alpha=1/2)``; the bare name when it has
        none."""
        if not self.params:
            return self.name
        return self.name + "(" + ", ".join(f"{k}={v}" for k, v in self.canonical_params().items()) + ")"

    def check_valence(self, n: int) -> None:
        """RigsubError (one line) when ``n`` is below the scheme's minimum valence."""
        if n < self.minimum_valence:
            raise RigsubError(
                f"valence {n} is not allowed for '{self.name}' (valences are integers >= {self.minimum_valence})"
            )
        if self.valences is not None and n not in self.valences:
            raise RigsubError(f"'{self.name}' holds rules at valence {_listed(self.valences)} only, not at {n}")

    @abc.abstractmethod
    def rules(self, n: int) -> Rules:
        """The exact rule set at valence n."""


def _listed(valences: tuple[int, ...]) -> str:
    return ", ".join(map(str, valences))


MAX_PARAMETER_DIGITS = 4000
"""Digits of a parameter (numerator and denominator, or a decimal's digits and exponent), below Python's 4300-digit
limit on converting integers from text, which this bound replaces with a message that says so."""

_RATIONAL = re.compile(r"[+-]?(?:[0-9]+/[0-9]+|(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)")


def parse_rational(text: str, what: str) -> fmpq:
    """An exact rational from 'P/Q', an integer or a finite decimal ('0.375' is exactly 3/8, '1e-3' is 1/1000), of
    at most ``MAX_PARAMETER_DIGITS`` digits."""
    raw = text.strip()
    accepted = "accepted: an integer, P/Q with Q != 0, or a finite decimal"
    if not _RATIONAL.fullmatch(raw):
        raise RigsubError(f"{what}: '{_shorten(text)}' is not an exact rational ({accepted})")
    mantissa, _, exponent = raw.lower().partition("e")
    digits = sum(c.isdigit() for c in mantissa)
    size = f"{digits + abs(int(exponent or 0))}" if len(exponent) <= 8 else "more than 10^8"
    if len(exponent) > 8 or digits + abs(int(exponent or 0)) > MAX_PARAMETER_DIGITS:
        raise RigsubError(f"{what}: '{_shorten(text)}' has {size} digits, {_too_many(accepted)}")
    try:
        value = Fraction(raw)
    except ZeroDivisionError:
        quoted = _shorten(text)
        raise RigsubError(f"{what}: '{quoted}' is not an exact rational: it divides by zero ({accepted})") from None
    return fmpq(value.numerator, value.denominator)


def exact_parameter(value: object, what: str) -> fmpq:
    """A parameter value as an exact rational: a string as ``parse_rational`` reads it; an int, fmpz, fmpq or
    Fraction as it is (not through its decimal text), of at most ``MAX_PARAMETER_DIGITS`` digits as well."""
    if isinstance(value, bool):
        raise RigsubError(f"{what}: {value!r} is not a number (accepted: an exact rational)")
    if isinstance(value, float):
        raise RigsubError(
            f"{what}: the float {value!r} is not exact (accepted: an exact rational such as the string '1/10', an int, "
            "a Fraction or an fmpq)"
        )
    if not isinstance(value, (str, int, fmpz, fmpq, Fraction)):
        raise RigsubError(
            f"{what}: a {type(value).__name__} is not a number (accepted: an exact rational: a string such as '1/10', "
            "an int, a Fraction or an fmpq)"
        )
    if isinstance(value, (int, fmpz, fmpq, Fraction)):
        exact = rational(value)
        digits = math.ceil((int(exact.p).bit_length() + int(exact.q).bit_length()) * math.log10(2))
        if digits > MAX_PARAMETER_DIGITS:
            raise RigsubError(f"{what}: a rational of about {digits} digits, {_too_many('accepted: a rational')}")
        return exact
    return parse_rational(str(value), what)


def _too_many(accepted: str) -> str:
    return f"too many ({accepted} of at most {MAX_PARAMETER_DIGITS} digits)"


def _shorten(text: str) -> str:
    """The text as a message quotes it: at most 40 characters."""
    return text if len(text) <= 40 else f"{text[:20]}...{text[-12:]}"


__all__ = ["MAX_PARAMETER_DIGITS", "Parameter", "Scheme", "exact_parameter", "parse_rational"]
