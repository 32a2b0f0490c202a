"""rigsub: rigorous verification of C1 smoothness of subdivision surfaces at extraordinary vertices."""

from rigsub.version import __version__

from rigsub.api import spectrum  # noqa: E402  (import after the version for `python -m rigsub --version`)

__all__ = ["__version__", "spectrum"]
