"""rigsub: rigorous verification of C1 smoothness of subdivision surfaces at extraordinary vertices."""

from rigsub.api import certify, check, spectrum
from rigsub.version import __version__

__all__ = ["__version__", "certify", "check", "spectrum"]
