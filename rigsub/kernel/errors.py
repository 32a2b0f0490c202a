"""Errors: a user's bad input (one line: what is wrong, what is accepted), undecided comparisons, bad certificates."""

import difflib
import reprlib
from collections.abc import Iterable


class RigsubError(Exception):
    """A problem with the input, stated in one line: what is wrong and what is accepted.

    The one exception type of rigsub's public API (exported as ``rigsub.RigsubError``): an unknown scheme or
    parameter, a parameter that is not an exact rational, a valence, precision, depth or method out of range, an
    unreadable certificate file, a scheme definition that violates an exact structural requirement (the subclass
    SchemeError), or an object that does not exist for the input (no characteristic map without certified spectral
    conditions). It is raised before any work where the input can be checked up front. The command line prints its
    message as ``rigsub: error: ...`` and exits with 2. A refuted or inconclusive verdict is a result, never this
    exception; a certificate that fails the check is a CheckReport with ok False.

    >>> import rigsub
    >>> try:
    ...     rigsub.spectrum("loop", 2)
    ... except rigsub.RigsubError as err:
    ...     print(err)
    valence 2 is not allowed for 'loop' (accepted: integers 3..100000)
    """


class SchemeError(RigsubError):
    """A scheme definition that violates an exact structural requirement."""


class Undecided(Exception):
    """A decision that the enclosures (or the method) did not make, with the reason. ``escalate`` says whether more
    precision or depth may decide it; the one protocol for "not decided" in producer and checker alike."""

    def __init__(self, reason: str, escalate: bool = True) -> None:
        super().__init__(reason)
        self.reason = reason
        self.escalate = escalate


class SchemaError(ValueError):
    """A certificate that is not well-formed (missing or unknown field, wrong type or version, size out of range);
    the message names the field's path."""


class _Brief(reprlib.Repr):
    def repr_int(self, x: int, level: int) -> str:
        bits = abs(x).bit_length()
        if bits > 256:  # str() of an integer beyond 4300 digits raises, and a long one says nothing
            return f"<an integer of about {int(bits * 0.30103) + 1} digits>"
        return super().repr_int(x, level)


_BRIEF = _Brief()
_BRIEF.maxlevel, _BRIEF.maxlist, _BRIEF.maxdict, _BRIEF.maxother = 3, 4, 4, 40


def brief(value: object, limit: int = 40) -> str:
    """The start of an input value for an error message: bounded work and length, safe for any JSON value (a huge
    integer, a deeply nested or long list); a string is shown as it is."""
    if isinstance(value, str):
        return value[:limit]
    return _BRIEF.repr(value)[:limit]


def did_you_mean(word: str, accepted: Iterable[str]) -> str:
    """': did you mean 'X'?' for the accepted name closest to a misspelt one (difflib's ratio >= 0.6, case ignored),
    or '' when none is close: the hint a one-line error puts after the unknown name.

    >>> did_you_mean("lop", ["loop", "midpoint"])
    ": did you mean 'loop'?"
    >>> did_you_mean("nosuch", ["loop", "midpoint"])
    ''
    """
    names = {name.lower(): name for name in accepted}
    close = difflib.get_close_matches(word.lower(), list(names), n=1)
    return f": did you mean '{names[close[0]]}'?" if close else ""


__all__ = ["RigsubError", "SchemaError", "SchemeError", "Undecided", "brief", "did_you_mean"]
