"""The independent checker: re-derives every claim of a certificate from its exact scheme definition.

It shares with the producer only the ball primitives (``rigsub.core.balls``),
the truth type and the certificate schema (``rigsub.core.schema``).
"""

from rigsub.check.verify import CheckReport, check_certificate

__all__ = ["CheckReport", "check_certificate"]
