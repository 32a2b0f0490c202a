"""rigsub: rigorous verification of C1 smoothness of subdivision surfaces at extraordinary vertices.

The names below load lazily (PEP 562): ``import rigsub.check`` loads the checker and the kernel only,
nothing of the producer.

* ``spectrum``, ``certify`` and ``check``: the spectral conditions, the C1 proof with its certificate, and the
  independent checker (``rigsub.api``).
* ``subdivision_matrix``, ``fourier_blocks``, ``block_spectra`` and ``characteristic_map``: the intermediate
  objects of a proof (the exact matrix, its exact Fourier blocks, certified eigenvalue enclosures, the Bézier
  pieces of the characteristic map).
* ``Verdict``: the verdict of a result (``certified``, ``refuted``, ``inconclusive``; a StrEnum, so
  ``r.verdict == "certified"`` holds); ``SpectrumResult``, ``CertifyResult`` and ``CheckReport``: the result types.
* ``Scheme`` and ``load_scheme``: a scheme object, and a scheme read from a scheme file (TOML).
* ``RigsubError``: the one exception type the API raises for bad input (a one-line message: what is wrong, what
  is accepted), also when a requested object does not exist (no characteristic map without certified spectral
  conditions) or stays undecided up to the largest precision.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from rigsub.version import __version__

if TYPE_CHECKING:
    from rigsub.analysis.certify import CertifyResult
    from rigsub.analysis.spectrum import SpectrumResult
    from rigsub.api import (
        block_spectra,
        certify,
        characteristic_map,
        check,
        fourier_blocks,
        shape,
        spectrum,
        subdivision_matrix,
        tune,
    )
    from rigsub.check.report import CheckReport
    from rigsub.kernel.errors import RigsubError
    from rigsub.kernel.vocabulary import Verdict
    from rigsub.schemes import Scheme, load_scheme

_LAZY = {
    "block_spectra": "rigsub.api",
    "certify": "rigsub.api",
    "characteristic_map": "rigsub.api",
    "check": "rigsub.api",
    "fourier_blocks": "rigsub.api",
    "spectrum": "rigsub.api",
    "shape": "rigsub.api",
    "tune": "rigsub.api",
    "subdivision_matrix": "rigsub.api",
    "CertifyResult": "rigsub.analysis.certify",
    "SpectrumResult": "rigsub.analysis.spectrum",
    "CheckReport": "rigsub.check.report",
    "RigsubError": "rigsub.kernel.errors",
    "Verdict": "rigsub.kernel.vocabulary",
    "Scheme": "rigsub.schemes",
    "load_scheme": "rigsub.schemes",
}

__all__ = [
    "CertifyResult",
    "CheckReport",
    "RigsubError",
    "Scheme",
    "SpectrumResult",
    "Verdict",
    "__version__",
    "block_spectra",
    "certify",
    "characteristic_map",
    "check",
    "fourier_blocks",
    "load_scheme",
    "shape",
    "spectrum",
    "subdivision_matrix",
    "tune",
]


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'rigsub' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
