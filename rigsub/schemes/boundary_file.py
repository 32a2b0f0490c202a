"""Boundary scheme files: one of biermann-grundel-zorin2015's rule families (Fig. 2, Fig. 5, with the tension (5.2))
and its exact weights, as TOML.

A boundary rule set is the paper's stencil structure with free weights, so its file names the family and gives the
weights (exact rationals); a weight left out takes the paper's default, which may depend on k (gamma):

    name = "my-loop-boundary"           # a label; certificates name the family and record every weight
    description = "Loop boundary rules with the interior edge rule"
    boundary = "loop-boundary"          # loop-boundary | loop-corner | catmull-clark-boundary | catmull-clark-corner

    [parameters]
    gamma = "3/8"

Loading one gives the shipped family with those parameters, so it certifies exactly like
``rigsub certify loop-boundary -p gamma=3/8``.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from rigsub.kernel.errors import RigsubError, SchemeError, did_you_mean
from rigsub.schemes.base import exact_parameter
from rigsub.schemes.boundary import BOUNDARY_SCHEMES, BoundaryScheme
from rigsub.schemes.file import looks_like_text, parse_toml, read_text

FAMILY_KEY = "boundary"
"""The key that makes a scheme file a boundary scheme file (its value: the rule family)."""
KEYS = ("name", "description", FAMILY_KEY, "parameters")


def _families() -> dict[str, type[BoundaryScheme]]:
    return {cls.name: cls for cls in BOUNDARY_SCHEMES}


def is_boundary_file(data: Mapping[str, Any]) -> bool:
    """Whether parsed scheme-file data describe a boundary rule set (they have the key ``boundary``)."""
    return FAMILY_KEY in data


def boundary_scheme_from_data(
    data: Mapping[str, Any], origin: str, params: Mapping[str, object] | None = None
) -> BoundaryScheme:
    """The boundary scheme of parsed file data, the file's parameters overridden by ``params``; SchemeError naming
    the file and the key for anything else."""
    for key in data:
        if key not in KEYS:
            raise SchemeError(
                f"{origin}: unknown key '{key}'{did_you_mean(key, KEYS)} in a boundary scheme file (accepted: "
                f"{', '.join(KEYS)})"
            )
    for key in ("name", "description"):
        if key in data and not isinstance(data[key], str):
            raise SchemeError(f"{origin}: {key} must be a string")
    families = _families()
    family = data[FAMILY_KEY]
    if not isinstance(family, str) or family not in families:
        raise SchemeError(
            f"{origin}: boundary: unknown rule family {family!r}{did_you_mean(str(family), families)} (accepted: "
            f"{', '.join(sorted(families))})"
        )
    given = data.get("parameters", {})
    if not isinstance(given, dict):
        raise SchemeError(f"{origin}: parameters must be a table of exact rationals")
    cls = families[family]
    accepted = [p.name for p in cls.parameters]
    merged: dict[str, object] = {**given, **(params or {})}
    values = {}
    for key, value in merged.items():
        if key not in accepted:
            raise SchemeError(
                f"{origin}: parameters: '{family}' has no parameter '{key}'{did_you_mean(key, accepted)} (accepted: "
                f"{', '.join(accepted)})"
            )
        if not isinstance(value, (str, int)) or isinstance(value, bool):
            raise SchemeError(f'{origin}: parameters.{key} must be an exact rational such as "3/8"')
        values[key] = exact_parameter(value, f"{origin}: parameters.{key}")
    try:
        return cls(values)
    except RigsubError as err:
        raise SchemeError(f"{origin}: {err}") from None


def load_boundary_scheme(source: str | Path, params: Mapping[str, object] | None = None) -> BoundaryScheme:
    """The boundary scheme of a boundary scheme file (a path or its TOML text), with ``params`` overriding the
    file's parameters."""
    if isinstance(source, Path) or not looks_like_text(source):
        path = Path(source)
        text, origin = read_text(path), str(path)
    else:
        text, origin = source, "<scheme text>"
    return boundary_scheme_from_data(parse_toml(text, origin), origin, params)


def export_boundary_scheme(family: str, params: Mapping[str, str] | None = None, new_name: str | None = None) -> str:
    """The boundary scheme file of the family ``family`` with ``params`` (exact rationals), checked by reading it
    back; the defaults it leaves to the paper are listed in comments."""
    import tomli_w

    cls = _families()[family]
    scheme = boundary_scheme_from_data(
        {FAMILY_KEY: family, "parameters": dict(params or {})}, f"the export of '{family}'"
    )
    data: dict[str, Any] = {
        "name": new_name if new_name is not None else (f"my-{family}" if params else family),
        "description": (cls.__doc__ or family).split("\n")[0],
        FAMILY_KEY: family,
        "parameters": dict(scheme.canonical_params()),
    }
    defaults = "\n".join(
        f"# {p.name} = {p.default}   ({p.meaning})" for p in cls.parameters if p.name not in scheme.params
    )
    text = tomli_w.dumps(data)
    if defaults:
        text += "# Parameters left to the paper's defaults (biermann-grundel-zorin2015):\n" + defaults + "\n"
    load_boundary_scheme(text)
    return text


__all__ = [
    "FAMILY_KEY",
    "boundary_scheme_from_data",
    "export_boundary_scheme",
    "is_boundary_file",
    "load_boundary_scheme",
]
