"""Version numbers recorded in every result: rigsub, python-flint and FLINT."""

from __future__ import annotations

__version__ = "0.1.0"


def versions() -> dict[str, str]:
    """The versions of rigsub, python-flint and FLINT in this process."""
    import flint  # here, not at the top: ``rigsub --help`` and ``import rigsub`` need no FLINT

    return {"rigsub": __version__, "python-flint": str(flint.__version__), "flint": str(flint.__FLINT_VERSION__)}
