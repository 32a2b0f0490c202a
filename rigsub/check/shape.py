"""The shape claims (umlauf2005 §5-6) re-derived by the checker from its own spectrum and compared field by field.

The facts, each proved here: the eigenvalues of modulus mu are those the checker's spectral facts attain mu with;
each is mu itself when it is provably real (a disc symmetric about R isolates it) and positive; mu against lambda^2
by balls, exactly where they overlap (check.eigen.modulus_is_square); the Jordan flag is the checker's own; lambda
against 1/2 by balls, exactly where they overlap. The claims follow from the shared rule rigsub.kernel.shapes; a
recorded ratio is accepted only when it contains the checker's 2 lambda.
"""

from __future__ import annotations

from flint import arb, fmpq

from rigsub.check.conditions import SpectralFacts
from rigsub.check.eigen import Root, is_root, modulus_is_square, provably_real
from rigsub.check.enclosures import inside
from rigsub.check.numbers import ONE, ZERO, Num
from rigsub.check.report import CheckFailure
from rigsub.kernel.errors import Undecided
from rigsub.kernel.model import Shape
from rigsub.kernel.shapes import shape_claims
from rigsub.kernel.vocabulary import PolarArtifact, Verdict


def verify_shape(recorded: Shape | None, facts: SpectralFacts, roots: dict[int, list[Root]], n: int) -> str | None:
    """Check the recorded shape claims (a note for the report), or None when none are recorded; CheckFailure naming
    the first claim that differs from the checker's."""
    if recorded is None:
        return None
    if facts.verdict is not Verdict.CERTIFIED or facts.lam is None:
        raise CheckFailure("shape is recorded, but only a certified spectrum has shape claims")
    if facts.mu_defective is None:
        raise CheckFailure("shape is recorded, but whether mu has a Jordan block is not decided")
    lam = facts.lam
    multiplicities: dict[int, int] = {}
    others: set[int] = set()
    for j, r in facts.attaining:
        if _positive_real(r, roots[j]):
            multiplicities[j] = multiplicities.get(j, 0) + r.multiplicity
        else:
            others.add(j)
    square = False
    if facts.attaining:
        j, top = facts.attaining[0]
        if abs(top.ball).overlaps(lam.ball.real * lam.ball.real):
            square = modulus_is_square(top, lam, roots[j])
    claims = shape_claims(n, multiplicities, others, square, facts.mu_defective)
    derived = {
        "constraint_6_1": square,
        "mu_multiplicities": sorted(multiplicities.items()),
        "mu_others": sorted(others),
        "constraint_6_2": claims.constraint_6_2,
        "c2_necessary": claims.c2_necessary,
        "shapes": claims.shapes,
        "polar_artifact": _polar(lam),
    }
    stated = {
        "constraint_6_1": recorded.constraint_6_1,
        "mu_multiplicities": [(m.block, m.multiplicity) for m in recorded.mu_multiplicities],
        "mu_others": list(recorded.mu_others),
        "constraint_6_2": recorded.constraint_6_2,
        "c2_necessary": recorded.c2_necessary,
        "shapes": recorded.shapes,
        "polar_artifact": recorded.polar_artifact,
    }
    for key, value in derived.items():
        if stated[key] != value:
            raise CheckFailure(f"shape.{key} records {_text(stated[key])}, the checker derives {_text(value)}")
    _ratio(recorded.shrink_ratio, lam)
    return (
        f"shape re-derived: Constraint 6.1 {_yes(square)}, 6.2 {_yes(claims.constraint_6_2)}, C2-necessary "
        f"{_yes(claims.c2_necessary)}, shapes {claims.shapes.value}, polar artifact {derived['polar_artifact']}"
    )


def _ratio(recorded: arb, lam: Root) -> None:
    """The recorded ratio holds the checker's 2 lambda; a recorded exact point (radius 0) claims 2 lambda exactly,
    checked exactly (lambda a root of z - point/2)."""
    try:
        inside(recorded, 2 * lam.ball.real, "shape.shrink_ratio")
    except Undecided:
        if not recorded.rad().is_zero():
            raise
        man, exp = recorded.mid().man_exp()
        half = Num.rational(fmpq(int(man)) * fmpq(2) ** int(exp) / 2)
        if not is_root(lam, [ZERO - half, ONE]):
            raise CheckFailure("shape.shrink_ratio records an exact value that is not 2 lambda") from None


def _positive_real(r: Root, block: list[Root]) -> bool:
    """Whether an eigenvalue of modulus mu is mu itself (provably real and positive)."""
    if not provably_real(r, block):
        return False
    if r.ball.real > 0:
        return True
    if r.ball.real < 0:
        return False
    raise Undecided("the sign of an eigenvalue of modulus mu is not decided")


def _polar(lam: Root) -> PolarArtifact:
    half = arb(fmpq(1, 2))
    if lam.ball.real > half:
        return PolarArtifact.SLOWER
    if lam.ball.real < half:
        return PolarArtifact.FASTER
    if is_root(lam, [Num.rational(fmpq(-1, 2)), ONE]):
        return PolarArtifact.NONE
    raise Undecided("lambda is not separated from 1/2")


def _text(value: object) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, list):
        return "[" + ", ".join(f"{v[0]}: {v[1]}" if isinstance(v, tuple) else str(v) for v in value) + "]"
    return str(getattr(value, "value", value))


def _yes(value: bool) -> str:
    return "holds" if value else "fails"
