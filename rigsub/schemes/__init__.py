"""The shipped schemes by name, scheme files, and the building blocks of a scheme defined in Python.

A scheme is a ``Scheme`` whose ``rules(n)`` returns exact ``Rules``: a refinement operator (``OPERATORS``) with
its regular stencils (``stencils``) and the stated rows of S near the extraordinary element (``stated``,
``vertex_row``, ``ngon_row``, or an n-gon rule in frequency form: ``Circulant`` of a ``CirculantRule``; labels
(sector, x, y) in chart units of 1/``UNIT``, the centre ``CENTER``), and
optionally its polynomial pieces (``PatchLayout``). ``load_scheme`` reads a scheme file into such a Scheme.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from rigsub.exact.cyclotomic import CyclotomicField, Exact
from rigsub.kernel.errors import RigsubError, did_you_mean
from rigsub.schemes.base import Parameter, Scheme, exact_parameter
from rigsub.schemes.boundary import BOUNDARY_SCHEMES, BoundaryScheme
from rigsub.schemes.boundary_file import boundary_scheme_from_data, is_boundary_file
from rigsub.schemes.catmull_clark import CatmullClark
from rigsub.schemes.doo_sabin import DooSabin
from rigsub.schemes.export import export_scheme, shipped_file
from rigsub.schemes.file import FileScheme, load_scheme, looks_like_text, parse_toml, read_spec, read_text
from rigsub.schemes.loop import Loop, LoopWarren
from rigsub.schemes.midpoint import Midpoint
from rigsub.subdivision.circulant import Circulant, CirculantRule
from rigsub.subdivision.lattice import CENTER, UNIT, CenterKind, Label, LatticeKind
from rigsub.subdivision.operators import OPERATORS
from rigsub.subdivision.patches import LOOP_RING, QUAD_RING, PatchLayout, Template
from rigsub.subdivision.rules import Row, Rules, ngon_row, stated, stencils, vertex_row

SCHEMES: dict[str, type[Scheme]] = {cls.name: cls for cls in (Loop, LoopWarren, CatmullClark, DooSabin, Midpoint)}
"""The shipped schemes of interior extraordinary vertices."""
BOUNDARY: dict[str, type[Scheme]] = {cls.name: cls for cls in BOUNDARY_SCHEMES}
"""The shipped boundary and corner schemes (biermann-grundel-zorin2015; ``BoundaryScheme``)."""


def scheme_names() -> list[str]:
    """The names of the shipped interior schemes, sorted."""
    return sorted(SCHEMES)


def all_scheme_names() -> list[str]:
    """The names of every shipped scheme, interior and boundary, sorted (what ``get_scheme`` accepts)."""
    return sorted({**SCHEMES, **BOUNDARY})


def get_scheme(name: str, params: Mapping[str, object] | None = None) -> Scheme:
    """The scheme called ``name`` (interior or boundary; case ignored) with exact parameters (strings like '3/8',
    ints, Fractions or fmpq); an unknown name is a RigsubError naming the closest shipped one."""
    cls = SCHEMES.get(name.lower()) or BOUNDARY.get(name.lower())
    if cls is None:
        raise RigsubError(
            f"unknown scheme '{name}'{did_you_mean(name, [*SCHEMES, *BOUNDARY])} (accepted: "
            f"{', '.join(all_scheme_names())}, or a scheme file: a path ending in .toml)"
        )
    exact = {key: exact_parameter(value, f"parameter '{key}'") for key, value in (params or {}).items()}
    return cls(exact)


def is_scheme_file(text: str) -> bool:
    """Whether a scheme argument names a scheme file (or is one's text) rather than a shipped scheme."""
    return (
        text.lower() not in SCHEMES
        and text.lower() not in BOUNDARY
        and (looks_like_text(text) or text.endswith(".toml") or Path(text).is_file())
    )


def load_scheme_file(source: str | Path, params: Mapping[str, object] | None = None) -> Scheme:
    """The scheme of a scheme file of either kind (a path or its TOML text), with parameters: a boundary scheme file
    (a BGZ rule family and its weights, rigsub.schemes.boundary_file) gives that boundary scheme, any other file a
    ``FileScheme`` (``load_scheme``)."""
    if isinstance(source, Path) or not looks_like_text(source):
        path = Path(source)
        text, origin = read_text(path), str(path)
    else:
        text, origin = source, "<scheme text>"
    data = parse_toml(text, origin)
    if is_boundary_file(data):
        return boundary_scheme_from_data(data, origin, params)
    return FileScheme(read_spec(text, origin), params)


def scheme_by_name_or_file(text: str | Path, params: Mapping[str, object] | None = None) -> Scheme:
    """A shipped scheme by name, or the scheme of a file of either kind (path or text), with parameters."""
    if isinstance(text, Path) or is_scheme_file(text):
        return load_scheme_file(text, params)
    return get_scheme(text, params)


__all__ = [
    "BOUNDARY",
    "CENTER",
    "LOOP_RING",
    "OPERATORS",
    "QUAD_RING",
    "SCHEMES",
    "UNIT",
    "BoundaryScheme",
    "CenterKind",
    "Circulant",
    "CirculantRule",
    "CyclotomicField",
    "Exact",
    "FileScheme",
    "Label",
    "LatticeKind",
    "Parameter",
    "PatchLayout",
    "Row",
    "Rules",
    "Scheme",
    "Template",
    "all_scheme_names",
    "export_scheme",
    "get_scheme",
    "is_scheme_file",
    "load_scheme",
    "load_scheme_file",
    "ngon_row",
    "scheme_by_name_or_file",
    "scheme_names",
    "shipped_file",
    "stated",
    "stencils",
    "vertex_row",
]
