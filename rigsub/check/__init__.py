"""The independent checker: re-derives every claim of a certificate from its exact scheme definition.

It imports only the kernel (``rigsub.kernel``) and python-flint. The package is callable:
``rigsub.check(certificate)`` is ``check_certificate(certificate)``.
"""

import sys
from types import ModuleType
from typing import Any

from rigsub.check.verify import CheckReport, check_certificate

__all__ = ["CheckReport", "check_certificate"]


class _CallableChecker(ModuleType):
    """This package, callable as the checker itself."""

    def __call__(self, certificate: Any) -> CheckReport:
        return check_certificate(certificate)


sys.modules[__name__].__class__ = _CallableChecker
