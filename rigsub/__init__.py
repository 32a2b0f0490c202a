"""rigsub: rigorous verification of C1 smoothness of subdivision surfaces at extraordinary vertices.

The names below load lazily (PEP 562): ``import rigsub.check`` loads the checker and the kernel only,
nothing of the producer. ``RigsubError`` is the one exception type the API raises for bad input (a one-line
message: what is wrong, what is accepted).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from rigsub.version import __version__

if TYPE_CHECKING:
    from rigsub.api import certify, check, shape, spectrum, tune
    from rigsub.kernel.errors import RigsubError
    from rigsub.schemes import Scheme, load_scheme

_LAZY = {
    "certify": "rigsub.api",
    "check": "rigsub.api",
    "spectrum": "rigsub.api",
    "shape": "rigsub.api",
    "tune": "rigsub.api",
    "RigsubError": "rigsub.kernel.errors",
    "Scheme": "rigsub.schemes",
    "load_scheme": "rigsub.schemes",
}

__all__ = ["RigsubError", "Scheme", "__version__", "certify", "check", "load_scheme", "shape", "spectrum", "tune"]


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'rigsub' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value
