"""The verdict and the regularity and injectivity claims that follow from the proofs the checker re-derived.

A certificate states, besides its verdict, which method decided regularity
and which decided injectivity (``claim.checks``). These follow from the
recorded proofs once each is re-derived, as follows (Reif's criterion,
umlauf2000 Thm 3.1):

- regularity: the Jacobian has one strict sign ('bezier-jacobian'), or
  x_v > 0 componentwise (umlauf2000 Cor. 4.3, 'cor-4.3'), or the cone test
  ('cone-test', umlauf2003 Thm 1); refuted by a verified sign change of the
  Jacobian ('bezier-jacobian'); an exact zero of the Jacobian
  ('exact-jacobian') shows the map is not regular without refuting C1;
- injectivity: x_v > 0 ('bezier-x_v'), the winding number +-1 of the ring's
  boundary together with a proved Jacobian sign ('zorin-index', Zorin's index
  test; refuted when it is provably another integer), or the cone test;
- certified when both are certified, refuted when either is refuted,
  inconclusive otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass

from rigsub.check.rebuild import CheckFailure

CERTIFIED, REFUTED, INCONCLUSIVE, NOT_APPLICABLE = "certified", "refuted", "inconclusive", "not-applicable"
UNDECIDED = (INCONCLUSIVE, "-")


@dataclass(frozen=True)
class Outcome:
    """The re-derived verdict, the (verdict, method) of regularity and injectivity, and a refutation if any."""

    verdict: str
    regularity: tuple[str, str]
    injectivity: tuple[str, str]
    refutation: str | None = None


def derive_outcome(
    jacobian: str | None, derivative: str | None, winding: str | None, cones: str | None, exact_zero: bool
) -> Outcome:
    """The outcome of verified truths ('true', 'false', 'unknown'; None: not recorded) of the Jacobian's sign, of
    x_v > 0, of the winding number being +-1 and of the cone test, and of a verified exact zero of the Jacobian.

    Raises CheckFailure when verified proofs contradict each other (a defect of the producer).
    """
    methods: dict[str, tuple[str, str]] = {}
    if derivative is not None:
        verdict = {"true": CERTIFIED, "false": NOT_APPLICABLE, "unknown": INCONCLUSIVE}[derivative]
        methods["cor-4.3"] = (verdict, "bezier-x_v")
    if winding is not None and jacobian is not None:
        if jacobian == "true":
            verdict = {"true": CERTIFIED, "false": REFUTED, "unknown": INCONCLUSIVE}[winding]
        else:
            verdict = NOT_APPLICABLE if jacobian == "false" else INCONCLUSIVE
        methods["winding"] = (verdict, "zorin-index")
    if cones is not None:
        methods["cones"] = (CERTIFIED if cones == "true" else INCONCLUSIVE, "cone-test")
    refutation = None
    if exact_zero:
        refutation = ("exact-jacobian", "the Jacobian vanishes exactly")
    elif jacobian == "false":
        refutation = ("bezier-jacobian", "the Jacobian changes sign")
    refuted_by = [name for name, (verdict, _) in methods.items() if verdict == REFUTED]
    certified_by = [name for name, (verdict, _) in methods.items() if verdict == CERTIFIED]
    if refutation is not None and (cones == "true" or derivative == "true"):
        raise CheckFailure(f"the cone test or Cor. 4.3 certifies a map that is refuted ({refutation[1]})")
    if winding == "false" and (cones == "true" or derivative == "true"):
        raise CheckFailure("the cone test or Cor. 4.3 certifies a map whose boundary does not wind once around 0")
    if refutation is not None:
        regularity = (REFUTED, refutation[0])
        injectivity = (NOT_APPLICABLE, "-")
        verdict = INCONCLUSIVE if exact_zero else REFUTED
        return Outcome(verdict, regularity, injectivity, refutation[1])
    regular_by = [
        name
        for name, truth in (("bezier-jacobian", jacobian), ("cor-4.3", derivative), ("cone-test", cones))
        if truth == "true"
    ]
    regularity = (CERTIFIED, " + ".join(regular_by)) if regular_by else UNDECIDED
    if refuted_by:
        reason = "the ring's boundary does not wind once around 0"
        return Outcome(REFUTED, regularity, (REFUTED, methods[refuted_by[0]][1]), reason)
    injectivity = (CERTIFIED, " + ".join(methods[m][1] for m in certified_by)) if certified_by else UNDECIDED
    verdict = CERTIFIED if regularity[0] == injectivity[0] == CERTIFIED else INCONCLUSIVE
    return Outcome(verdict, regularity, injectivity)
