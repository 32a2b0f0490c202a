"""The shipped schemes, by name, and the parsing of their exact parameters."""

from __future__ import annotations

from collections.abc import Mapping

from rigsub.kernel.errors import RigsubError
from rigsub.schemes.base import Parameter, Scheme, exact_parameter
from rigsub.schemes.catmull_clark import CatmullClark
from rigsub.schemes.doo_sabin import DooSabin
from rigsub.schemes.loop import Loop, LoopWarren
from rigsub.schemes.midpoint import Midpoint

SCHEMES: dict[str, type[Scheme]] = {cls.name: cls for cls in (Loop, LoopWarren, CatmullClark, DooSabin, Midpoint)}


def scheme_names() -> list[str]:
    """The names of the shipped schemes, sorted (what ``get_scheme`` and the command line accept)."""
    return sorted(SCHEMES)


def get_scheme(name: str, params: Mapping[str, object] | None = None) -> Scheme:
    """The scheme called ``name`` with exact parameters (strings like '3/8', ints, Fractions or fmpq)."""
    cls = SCHEMES.get(name)
    if cls is None:
        raise RigsubError(f"unknown scheme '{name}' (accepted: {', '.join(scheme_names())})")
    exact = {key: exact_parameter(value, f"parameter '{key}'") for key, value in (params or {}).items()}
    return cls(exact)


__all__ = ["SCHEMES", "Parameter", "Scheme", "get_scheme", "scheme_names"]
