"""The shipped schemes as scheme files (rigsub/schemes/files/*.toml): ``rigsub schemes export``.

Each file defines exactly the rules of the shipped module of the same name at every valence (a test compares their
certificate definitions); the modules stay the reference implementation.
"""

from __future__ import annotations

from collections.abc import Mapping
from importlib import resources

from rigsub.kernel.errors import RigsubError, did_you_mean
from rigsub.schemes.boundary_file import export_boundary_scheme
from rigsub.schemes.file import FileScheme, parse_toml, read_spec


def shipped_file(name: str) -> str:
    """The text of the scheme file of the shipped scheme ``name`` (case ignored)."""
    from rigsub.schemes import scheme_names

    if name.lower() not in scheme_names():
        raise RigsubError(
            f"unknown scheme '{name}'{did_you_mean(name, scheme_names())} (accepted: {', '.join(scheme_names())})"
        )
    return resources.files("rigsub.schemes").joinpath("files", f"{name.lower()}.toml").read_text(encoding="utf-8")


def export_scheme(name: str, params: Mapping[str, str] | None = None, new_name: str | None = None) -> str:
    """A scheme file for the shipped scheme ``name`` (case ignored): its own file when nothing changes; with
    ``params`` those parameters' defaults replaced (and the name ``new_name``, by default 'my-NAME': a file named like
    a shipped scheme must have its rules), in canonical form. The text is checked by reading it back. A boundary
    scheme becomes a boundary scheme file (rigsub.schemes.boundary_file)."""
    from rigsub.schemes.boundary import BOUNDARY_SCHEMES

    if name.lower() in {cls.name for cls in BOUNDARY_SCHEMES}:
        return export_boundary_scheme(name.lower(), params, new_name)
    text = shipped_file(name)
    name = name.lower()
    if not params and new_name is None:
        return text
    data = parse_toml(text, name)
    known = list(data.get("parameters", {}))
    for key, value in (params or {}).items():
        if key not in known:
            hint = did_you_mean(key, known)
            raise RigsubError(
                f"scheme '{name}' has no parameter '{key}'{hint} (accepted: {', '.join(known) or 'none'})"
            )
        data["parameters"][key] = value
    data["name"] = new_name if new_name is not None else (f"my-{name}" if params else name)
    import tomli_w

    spec = read_spec(tomli_w.dumps(data), f"the export of '{name}'")
    FileScheme(spec)
    return spec.text()


__all__ = ["export_scheme", "shipped_file"]
