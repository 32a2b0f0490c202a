"""The rule that combines proved truths about the characteristic map into the verdict of a C1 certificate.

Written once and used by the producer (to state its claim) and by the checker (to derive the claim from the
proofs it re-derived). Reif's criterion (umlauf2000 Thm 3.1): with certified spectral conditions the limit
surface is C1 for almost all nets if the characteristic map is regular and injective.

- regularity: the Jacobian has one strict sign ('bezier-jacobian'), or x_v > 0 componentwise (umlauf2000
  Cor. 4.3, 'cor-4.3'), or the cone test ('cone-test', umlauf2003 Thm 1); refuted by a proved sign change of
  the Jacobian; an exact zero of the Jacobian ('exact-jacobian') shows the map is not regular without
  refuting C1 (a Jacobian without a sign change does not contradict C1), so the verdict is inconclusive;
- injectivity: x_v > 0 ('bezier-x_v'), the winding number +-1 of the ring's boundary together with a proved
  Jacobian sign ('zorin-index'; refuted when it is provably another integer), or the cone test;
- certified when both are certified, refuted when either is refuted, inconclusive otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass

from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import CheckVerdict, InjectivityRoute, Method, Verdict

UNDECIDED: tuple[CheckVerdict, tuple[Method, ...]] = (CheckVerdict.INCONCLUSIVE, ())


@dataclass(frozen=True)
class MapOutcome:
    """The verdict that proved truths give, the (verdict, methods) of regularity and injectivity, each injectivity
    route's own verdict, the refutation if any, and a contradiction between proofs (a producer defect) if any."""

    verdict: Verdict
    regularity: tuple[CheckVerdict, tuple[Method, ...]]
    injectivity: tuple[CheckVerdict, tuple[Method, ...]]
    routes: dict[InjectivityRoute, CheckVerdict]
    refutation: Method | None = None
    contradiction: str | None = None


def combine(
    jacobian: Truth | None,
    derivative: Truth | None,
    winding: Truth | None,
    cones: Truth | None,
    exact_zero: bool,
) -> MapOutcome:
    """The outcome of proved truths of: the Jacobian's strict sign, x_v > 0 (Cor. 4.3), the winding number being
    +-1, the cone test (None: not run), and of a proved exact zero of the Jacobian.

    >>> combine(Truth.TRUE, Truth.TRUE, Truth.TRUE, None, False).verdict
    <Verdict.CERTIFIED: 'certified'>
    >>> combine(Truth.FALSE, None, Truth.TRUE, None, False).verdict
    <Verdict.REFUTED: 'refuted'>
    >>> combine(Truth.UNKNOWN, None, None, None, True).verdict
    <Verdict.INCONCLUSIVE: 'inconclusive'>
    """
    routes: dict[InjectivityRoute, CheckVerdict] = {}
    if derivative is not None:
        routes[InjectivityRoute.COR_4_3] = {
            Truth.TRUE: CheckVerdict.CERTIFIED,
            Truth.FALSE: CheckVerdict.NOT_APPLICABLE,
            Truth.UNKNOWN: CheckVerdict.INCONCLUSIVE,
        }[derivative]
    if winding is not None and jacobian is not None:
        if jacobian is Truth.TRUE:
            routes[InjectivityRoute.WINDING] = {
                Truth.TRUE: CheckVerdict.CERTIFIED,
                Truth.FALSE: CheckVerdict.REFUTED,
                Truth.UNKNOWN: CheckVerdict.INCONCLUSIVE,
            }[winding]
        else:
            routes[InjectivityRoute.WINDING] = (
                CheckVerdict.NOT_APPLICABLE if jacobian is Truth.FALSE else CheckVerdict.INCONCLUSIVE
            )
    if cones is not None:
        routes[InjectivityRoute.CONES] = CheckVerdict.CERTIFIED if cones is Truth.TRUE else CheckVerdict.INCONCLUSIVE
    method_of = {
        InjectivityRoute.COR_4_3: Method.BEZIER_X_V,
        InjectivityRoute.WINDING: Method.ZORIN_INDEX,
        InjectivityRoute.CONES: Method.CONE_TEST,
    }
    refutation = Method.EXACT_JACOBIAN if exact_zero else (Method.BEZIER_JACOBIAN if jacobian is Truth.FALSE else None)
    certifying = cones is Truth.TRUE or derivative is Truth.TRUE
    if refutation is not None and certifying:
        return _contradiction(routes, "the cone test or Cor. 4.3 certifies a map that is proved not regular")
    if exact_zero and jacobian is Truth.TRUE:
        return _contradiction(routes, "the Jacobian is proved of one strict sign and to vanish exactly")
    if winding is Truth.FALSE and certifying:
        return _contradiction(routes, "the cone test or Cor. 4.3 certifies a map whose boundary does not wind once")
    if refutation is not None:
        verdict = Verdict.INCONCLUSIVE if exact_zero else Verdict.REFUTED
        return MapOutcome(
            verdict,
            (CheckVerdict.REFUTED, (refutation,)),
            (CheckVerdict.NOT_APPLICABLE, ()),
            routes,
            refutation,
        )
    proofs = ((Method.BEZIER_JACOBIAN, jacobian), (Method.COR_4_3, derivative), (Method.CONE_TEST, cones))
    regular_by = tuple(method for method, truth in proofs if truth is Truth.TRUE)
    regularity = (CheckVerdict.CERTIFIED, regular_by) if regular_by else UNDECIDED
    refuted_by = [route for route, verdict in routes.items() if verdict is CheckVerdict.REFUTED]
    injectivity: tuple[CheckVerdict, tuple[Method, ...]]
    if refuted_by:
        injectivity = (CheckVerdict.REFUTED, (method_of[refuted_by[0]],))
        return MapOutcome(Verdict.REFUTED, regularity, injectivity, routes, method_of[refuted_by[0]])
    certified_by = tuple(method_of[route] for route, verdict in routes.items() if verdict is CheckVerdict.CERTIFIED)
    injectivity = (CheckVerdict.CERTIFIED, certified_by) if certified_by else UNDECIDED
    both = regularity[0] is CheckVerdict.CERTIFIED and injectivity[0] is CheckVerdict.CERTIFIED
    return MapOutcome(Verdict.CERTIFIED if both else Verdict.INCONCLUSIVE, regularity, injectivity, routes)


def _contradiction(routes: dict[InjectivityRoute, CheckVerdict], why: str) -> MapOutcome:
    return MapOutcome(Verdict.INCONCLUSIVE, UNDECIDED, UNDECIDED, routes, None, why)


__all__ = ["UNDECIDED", "MapOutcome", "combine"]
