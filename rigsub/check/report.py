"""The checker's answer for one certificate, and the exceptions that end a check."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from rigsub.kernel.errors import SchemaError
from rigsub.kernel.model import CheckClaim
from rigsub.kernel.vocabulary import CheckVerdict, Method, Verdict


class CheckFailure(Exception):
    """A claim that is provably false, or that the recorded data does not prove; the message names the field."""


def compare_claim(recorded: CheckClaim, verdict: CheckVerdict, methods: tuple[Method, ...], where: str) -> None:
    """A recorded per-check claim must be the re-derived one: the same verdict by the same methods, none twice
    (CheckFailure naming ``where`` otherwise)."""
    if (
        recorded.verdict is not verdict
        or set(recorded.methods) != set(methods)
        or len(recorded.methods) != len(set(recorded.methods))
    ):
        shown = " + ".join(m.value for m in methods) or "-"
        mine = " + ".join(m.value for m in recorded.methods) or "-"
        raise CheckFailure(
            f"{where} records '{recorded.verdict.value}' by '{mine}', but the re-derived proofs give "
            f"'{verdict.value}' by '{shown}'"
        )


def failure_reason(err: Exception) -> str:
    """The reason a check ended on ``err``: a malformed certificate (SchemaError), a claim not proved
    (CheckFailure), exhausted resources, or else a defect of the checker itself, never a verdict about the
    certificate."""
    if isinstance(err, SchemaError):
        return f"malformed certificate: {err}"
    if isinstance(err, CheckFailure):
        return f"check failed: {err}"
    if isinstance(err, (RecursionError, MemoryError)):
        return f"check failed: the certificate exhausts the checker's resources ({type(err).__name__})"
    return f"checker error (a defect in rigsub's checker; please report it): {type(err).__name__}: {err}"


UNBOUND = (
    "not bound: scheme.name and scheme.params, and at a corner the exact angle scheme.definition.theta (of which only "
    "the corner's kind, convex or concave, is proved), are labels this checker does not verify (it proves the rules "
    "the definition states; rigsub check binds them to the named scheme)"
)
"""The binding note of every report of the standalone checker (check_certificate, python -m rigsub.check)."""


@dataclass(frozen=True)
class CheckReport:
    """ok, the verdict that was re-derived (when ok), the scheme and valence, the reasons of a failure, and what was
    verified; ``seconds`` the time taken and ``precision`` the bits that decided.

    ``bound`` and ``binding`` are filled by the producer's binding (rigsub.api.check): whether the recorded rules are
    rigsub's own for the shipped scheme they name (True), differ (False; then ok is False), or belong to a
    user-defined scheme (None), and the note that says so. The checker alone cannot know the scheme library: its
    reports leave ``bound`` None and say in ``binding`` that scheme.name and scheme.params are labels it does not
    verify (UNBOUND)."""

    ok: bool
    verdict: Verdict | None
    scheme: str | None
    valence: int | None
    reasons: tuple[str, ...]
    seconds: float = 0.0
    verified: tuple[str, ...] = field(default=())
    precision: int | None = None
    bound: bool | None = None
    binding: str | None = None
    valence_kind: str = "n"
    """What ``valence`` counts: "n", the faces around an interior vertex, or "k", the faces at a boundary vertex."""

    def to_json(self) -> dict[str, Any]:
        """The report as the JSON object of ``rigsub check --json``: ok, verdict, scheme, valence and what it counts
        (valence_kind), reasons, verified, precision, bound, binding and seconds."""
        return {
            "ok": self.ok,
            "verdict": self.verdict,
            "scheme": self.scheme,
            "valence": self.valence,
            "valence_kind": self.valence_kind,
            "reasons": list(self.reasons),
            "verified": list(self.verified),
            "precision": self.precision,
            "bound": self.bound,
            "binding": self.binding,
            "seconds": round(self.seconds, 4),
        }
