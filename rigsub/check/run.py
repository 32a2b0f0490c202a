"""How one check runs, for every kind of certificate: read, prove with escalating precision, report.

A check reads the certificate strictly, then proves its claims at the recorded precision plus guard bits, doubling
the precision while something is not decided, up to a cap; whatever ends the check becomes a failed report with its
reason (``failure_reason``), never an exception.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any, Protocol, TypeVar

from flint import ctx

from rigsub.check.report import UNBOUND, CheckFailure, CheckReport, failure_reason
from rigsub.kernel.codec import Reader
from rigsub.kernel.errors import Undecided
from rigsub.kernel.limits import MAX_CHECK_PRECISION, MAX_PROOF_STEPS, step_cost

GUARD_BITS = 64
"""Bits above the recorded precision the first attempt runs at."""


class Readable(Protocol):
    """What a check reports of a certificate it read."""

    @property
    def claim(self) -> Any:
        """The certificate's claim (its ``verdict`` is what the report names)."""
        ...

    @property
    def scheme(self) -> Any:
        """The certificate's scheme (its ``name`` is what the report names)."""
        ...


C = TypeVar("C", bound=Readable)


def run_check(
    source: str | bytes | dict[str, Any],
    read: Callable[[str | bytes | dict[str, Any], Reader], C],
    valence: Callable[[C], int],
    prove: Callable[[C, Reader], tuple[list[str], int]],
    valence_kind: str = "n",
) -> tuple[CheckReport, C | None]:
    """Read ``source`` with ``read``, prove it with ``prove`` (what it verified and the bits that decided); the report
    (its valence counted as ``valence_kind``, CheckReport) and the certificate as read (None when unreadable)."""
    start = time.perf_counter()
    certificate: C | None = None
    try:
        reader = Reader()
        certificate = read(source, reader)
        verified, bits = prove(certificate, reader)
        report = CheckReport(
            True,
            certificate.claim.verdict,
            certificate.scheme.name,
            valence(certificate),
            (),
            time.perf_counter() - start,
            tuple(verified),
            bits,
            binding=UNBOUND,
            valence_kind=valence_kind,
        )
        return report, certificate
    except Exception as err:  # SchemaError, CheckFailure, exhausted resources, or a defect of the checker
        reason = failure_reason(err)
    failed = CheckReport(
        False,
        None if certificate is None else certificate.claim.verdict,
        None if certificate is None else certificate.scheme.name,
        None if certificate is None else valence(certificate),
        (reason,),
        time.perf_counter() - start,
        binding=None if certificate is None else UNBOUND,
        valence_kind=valence_kind,
    )
    return failed, certificate


def escalating(
    attempt: Callable[[], list[str]],
    precision: int,
    exhausted: Callable[[Undecided, int], list[str] | None] = lambda _err, _bits: None,
    steps: int = 0,
) -> tuple[list[str], int]:
    """Run ``attempt`` at ``precision`` + GUARD_BITS bits, doubling while it raises Undecided, up to
    max(4 * precision, 1024) (at most MAX_CHECK_PRECISION); at the cap ``exhausted`` may accept what is not decided
    (its verified notes), else the check fails 'not decided'.

    Every attempt re-proves the certificate's ``steps`` recorded proof steps (weighted, kernel.limits) at its
    precision, so the budget bounds them over all precisions together: a further attempt runs only while the steps
    re-proved so far and its own stay within MAX_PROOF_STEPS (the first always runs: reading bounded it), else the
    check stops there as at the cap. Hostile input that forces escalation cannot multiply the budget."""
    bits = precision + GUARD_BITS
    cap = min(MAX_CHECK_PRECISION, max(4 * precision, 1024))
    spent = 0
    while True:
        saved = ctx.prec
        ctx.prec = bits
        try:
            return attempt(), bits
        except Undecided as err:
            spent += steps * step_cost(bits)
            beyond = spent + steps * step_cost(2 * bits) > MAX_PROOF_STEPS
            if 2 * bits > cap or beyond:
                accepted = exhausted(err, bits)
                if accepted is not None:
                    return accepted, bits
                why = (
                    f" (re-proving the certificate's {steps} proof steps at {2 * bits} bits too would exceed the "
                    f"budget of {MAX_PROOF_STEPS} proof steps over all precisions)"
                    if beyond and 2 * bits <= cap
                    else ""
                )
                raise CheckFailure(f"not decided at {bits} bits: {err}{why}") from None
        finally:
            ctx.prec = saved
        bits *= 2


__all__ = ["GUARD_BITS", "escalating", "run_check"]
