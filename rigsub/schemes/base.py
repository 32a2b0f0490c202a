"""What a scheme is: a name, exact parameters, and a rule set per valence (data, not code paths)."""

from __future__ import annotations

import abc
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction

from flint import fmpq

from rigsub.kernel.errors import RigsubError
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
    patch_layout: PatchLayout | None = None
    """The polynomial pieces of the regular part, for schemes that generalise box splines."""

    def __init__(self, params: Mapping[str, fmpq] | None = None) -> None:
        params = dict(params or {})
        known = {p.name for p in self.parameters}
        for key in params:
            if key not in known:
                accepted = ", ".join(sorted(known)) if known else "none"
                raise RigsubError(f"scheme '{self.name}' has no parameter '{key}' (accepted: {accepted})")
        self.params: dict[str, fmpq] = params
        self.validate_params()

    def validate_params(self) -> None:
        """Reject parameter values that define no scheme (subclasses may override)."""

    def param(self, key: str) -> fmpq | None:
        return self.params.get(key)

    def canonical_params(self) -> dict[str, str]:
        """The parameters in canonical exact form, for reports and certificates."""
        return {k: str(self.params[k]) for k in sorted(self.params)}

    def label(self) -> str:
        if not self.params:
            return self.name
        return self.name + "(" + ", ".join(f"{k}={v}" for k, v in self.canonical_params().items()) + ")"

    def check_valence(self, n: int) -> None:
        if n < self.minimum_valence:
            raise RigsubError(
                f"valence {n} is not allowed for '{self.name}' (valences are integers >= {self.minimum_valence})"
            )

    @abc.abstractmethod
    def rules(self, n: int) -> Rules:
        """The exact rule set at valence n."""


def parse_rational(text: str, what: str) -> fmpq:
    """An exact rational from 'P/Q', an integer or a finite decimal ('0.375' is exactly 3/8)."""
    raw = text.strip()
    try:
        value = Fraction(raw)
    except (ValueError, ZeroDivisionError):
        raise RigsubError(
            f"{what}: '{text}' is not an exact rational (accepted: an integer, P/Q with Q != 0, or a finite decimal)"
        ) from None
    return fmpq(value.numerator, value.denominator)
