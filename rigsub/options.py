"""The options of a run (valence, precision, depth, method), validated in one place for the library and the CLI."""

from __future__ import annotations

import operator
from typing import TYPE_CHECKING

from rigsub.kernel.balls import MAX_PRECISION
from rigsub.kernel.errors import RigsubError

if TYPE_CHECKING:
    from rigsub.schemes.base import Scheme

MAX_VALENCE = 100_000
"""The largest valence accepted: the exact matrix and its blocks grow with n (n = 100000 takes minutes)."""
MIN_PRECISION = 32
METHODS = ("auto", "all", "bezier", "winding", "cones")
"""auto: the Bézier methods where the scheme has polynomial pieces, the cone test where it has none or where they
leave the map undecided; all: every method (cross-validation); or one method alone."""
DEFAULT_DEPTH = 6
MAX_DEPTH = 16
"""Subdivision depth of a Bézier patch or a difference net: 4^16 pieces is already far beyond any proof's need."""


def integer(value: object, name: str) -> int:
    """``value`` as an int when it is an integer (int, numpy integer; not a bool, a float or a string)."""
    if isinstance(value, bool):
        raise RigsubError(f"{name} must be an integer, not a boolean ({value!r})")
    try:
        return operator.index(value)  # type: ignore[arg-type]
    except TypeError:
        raise RigsubError(f"{name} must be an integer, not {type(value).__name__} ({value!r})") from None


def checked_valence(scheme: Scheme, n: object, name: str = "valence") -> int:
    """The valence ``n`` of ``scheme``: an integer in ``scheme.minimum_valence..MAX_VALENCE`` (and one of
    ``scheme.valences`` when the scheme holds rules at some valences only)."""
    value = integer(n, name)
    low = scheme.minimum_valence
    if not low <= value <= MAX_VALENCE:
        raise RigsubError(
            f"{name} {value} is not allowed for '{scheme.name}' (accepted: integers {low}..{MAX_VALENCE})"
        )
    scheme.check_valence(value)
    return value


def checked_precision(
    prec: object, max_prec: object | None, names: tuple[str, str] = ("prec", "max_prec")
) -> tuple[int, int | None]:
    """(starting precision, largest precision or None for the default): bits in 32..2048, the largest >= the first."""
    bits = integer(prec, names[0])
    if not MIN_PRECISION <= bits <= MAX_PRECISION:
        raise RigsubError(f"{names[0]} {bits} is out of range (accepted: {MIN_PRECISION}..{MAX_PRECISION} bits)")
    if max_prec is None:
        return bits, None
    top = integer(max_prec, names[1])
    if not bits <= top <= MAX_PRECISION:
        raise RigsubError(f"{names[1]} {top} is out of range (accepted: {names[0]}..{MAX_PRECISION} bits)")
    return bits, top


def checked_depth(depth: object, name: str = "depth") -> int:
    """The largest subdivision depth: an integer in 0..MAX_DEPTH."""
    value = integer(depth, name)
    if not 0 <= value <= MAX_DEPTH:
        raise RigsubError(f"{name} {value} is out of range (accepted: 0..{MAX_DEPTH})")
    return value


def checked_method(method: object, name: str = "method") -> str:
    """The map method: one of ``METHODS``."""
    if not isinstance(method, str) or method not in METHODS:
        raise RigsubError(f"unknown {name} {method!r} (accepted: {', '.join(METHODS)})")
    return method
