"""The independent checker on boundary certificates (biermann-grundel-zorin2015): the producer's certificates are
re-verified; tampering with every field of the boundary contract is rejected with a reason naming it; forged
refutations of certified rules and certified verdicts for rules that must fail (r = (gamma - beta)/delta > 0, the
untensioned concave corner s = 0, a Jordan block, a tie) are rejected."""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction
from functools import cache
from typing import Any

import pytest
from flint import acb, arb, fmpq

from rigsub.analysis.boundary.certify import analyse_rules
from rigsub.api import check as api_check
from rigsub.certificate.boundary import build_boundary_certificate
from rigsub.check import check_certificate
from rigsub.kernel.boundary_model import BoundaryCertificate, dumps
from rigsub.kernel.codec import Tree
from rigsub.kernel.encoding import ExactValue
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import (
    BoundaryCondition,
    BoundaryDerivative,
    BoundaryStep,
    BoundaryType,
    CheckVerdict,
    PairKind,
    Part,
    Verdict,
)
from rigsub.schemes.boundary import boundary_scheme


@cache
def produced(kind: str, k: int, **params: str) -> BoundaryCertificate:
    scheme = boundary_scheme(kind, params)
    return build_boundary_certificate(analyse_rules(scheme.boundary_rules(k)), scheme)


def smooth() -> BoundaryCertificate:
    return produced("loop-boundary", 3)  # BGZ Prop. 5.1 at k = 3: lambda_a = lambda_c = 1/2


def distinct() -> BoundaryCertificate:
    return produced("loop-boundary", 5, gamma="3/8")  # lambda_a irrational > lambda_c = 1/2 (production rules)


def convex() -> BoundaryCertificate:
    return produced("loop-corner", 4, theta="1/2")  # BGZ Prop. 5.2, convex


def concave() -> BoundaryCertificate:
    return produced("catmull-clark-corner", 3, theta="3/2", s="1/2")  # §5.2 with the tension of (5.2)


def verify(certificate: BoundaryCertificate) -> Any:
    return check_certificate(certificate.to_json())


def rejected(certificate: BoundaryCertificate, *words: str) -> str:
    report = verify(certificate)
    assert not report.ok, "a tampered certificate passed the check"
    reason = report.reasons[0]
    for word in words:
        assert word in reason, reason
    return reason


# -- the producer's certificates re-verified ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kind", "k", "params", "verdict", "outcome"),
    [
        ("loop-boundary", 1, {}, Verdict.CERTIFIED, BoundaryType.SMOOTH),
        ("loop-boundary", 3, {}, Verdict.CERTIFIED, BoundaryType.SMOOTH),
        ("loop-boundary", 5, {"gamma": "3/8"}, Verdict.CERTIFIED, BoundaryType.SMOOTH),
        ("loop-corner", 4, {"theta": "1/2"}, Verdict.CERTIFIED, BoundaryType.CONVEX),
        ("catmull-clark-boundary", 2, {}, Verdict.CERTIFIED, BoundaryType.SMOOTH),
        ("catmull-clark-corner", 3, {"theta": "3/2", "s": "1/2"}, Verdict.CERTIFIED, BoundaryType.CONCAVE),
        ("loop-boundary", 2, {"gamma": "1/4"}, Verdict.REFUTED, None),
        ("loop-corner", 4, {"theta": "3/2"}, Verdict.REFUTED, None),
        ("loop-boundary", 4, {"gamma": "3/4"}, Verdict.REFUTED, None),
        ("catmull-clark-boundary", 1, {}, Verdict.INCONCLUSIVE, None),
    ],
)
def test_producer_certificates_are_re_verified(
    kind: str, k: int, params: dict[str, str], verdict: Verdict, outcome: BoundaryType | None
) -> None:
    certificate = produced(kind, k, **params)
    assert certificate.claim.verdict is verdict and certificate.claim.outcome is outcome
    report = verify(certificate)
    assert report.ok, report.reasons
    assert report.verdict is verdict
    text = dumps(certificate.to_json())
    assert check_certificate(text).ok  # the JSON text takes the same route
    bound = api_check(text)
    assert bound.ok and bound.bound is True, bound.binding


def test_negative_controls_are_refuted_with_their_witnesses() -> None:
    """BGZ §5.1: r = (gamma - beta)/delta > 0 (gamma = 3/4, k = 4) gives eigenvectors whose boundary data vanish
    (Phi = 0 on the boundary); the untensioned concave corner (s = 0) has beta = 1/2 below lambda_1: an exact tie of
    the two copies of 1/2; gamma = 1/4 at k = 2 an exact tie 1/4 = beta - 2 alpha = lambda_1."""
    r_positive = produced("loop-boundary", 4, gamma="3/4")
    assert r_positive.claim.refuted_by is BoundaryStep.BOUNDARY_DATA
    assert r_positive.boundary_data is not None and tuple(r_positive.boundary_data.zero) == (True, True)
    untensioned = produced("loop-corner", 4, theta="3/2")
    assert untensioned.claim.refuted_by is BoundaryStep.SPECTRUM
    assert untensioned.spectrum.refutation is not None
    assert untensioned.spectrum.refutation.condition is BoundaryCondition.TIE
    tie = produced("loop-boundary", 2, gamma="1/4")
    assert tie.spectrum.refutation is not None
    (witness,) = tie.spectrum.refutation.witnesses
    assert (witness.exact, witness.multiplicity, witness.defective) == (ExactValue(1, (fmpq(1, 4),)), 2, False)
    for certificate in (r_positive, untensioned, tie):
        assert verify(certificate).ok


# -- tampering: every field of the contract ----------------------------------------------------------------------


def _spectrum(c: BoundaryCertificate, **changes: Any) -> BoundaryCertificate:
    return replace(c, spectrum=replace(c.spectrum, **changes))


def _part_eigen(c: BoundaryCertificate, part: int, index: int, **changes: Any) -> BoundaryCertificate:
    parts = list(c.spectrum.parts)
    values = list(parts[part].eigenvalues)
    values[index] = replace(values[index], **changes)
    parts[part] = replace(parts[part], eigenvalues=tuple(values))
    return _spectrum(c, parts=tuple(parts))


def _pair(cert: BoundaryCertificate, **changes: Any) -> BoundaryCertificate:
    assert cert.spectrum.pair is not None
    return _spectrum(cert, pair=replace(cert.spectrum.pair, **changes))


def _map(c: BoundaryCertificate, **changes: Any) -> BoundaryCertificate:
    assert c.characteristic_map is not None
    return replace(c, characteristic_map=replace(c.characteristic_map, **changes))


def _claim(c: BoundaryCertificate, **changes: Any) -> BoundaryCertificate:
    return replace(c, claim=replace(c.claim, **changes))


def test_tampered_spectrum_is_rejected() -> None:
    c = smooth()
    rejected(_part_eigen(c, 0, 0, value=acb(arb("0.07"))), "spectrum.parts[0].eigenvalues[0].value")
    rejected(_part_eigen(c, 0, 1, multiplicity=2), "spectrum.parts[0].eigenvalues[1].multiplicity")
    rejected(_part_eigen(c, 0, 0, exact=ExactValue(1, (fmpq(1, 15),))), "exact")
    rejected(_pair(c, kind=PairKind.DISTINCT), "spectrum.pair.kind")
    assert c.spectrum.pair is not None
    rejected(_pair(c, a=replace(c.spectrum.pair.a, part=Part.SYMMETRIC)), "spectrum.pair.a.part")
    rejected(_pair(c, c=replace(c.spectrum.pair.c, value=arb("0.6"))), "spectrum.pair.c.value")
    rejected(_pair(c, bound=arb("0.2")), "spectrum.pair.bound")
    rejected(_pair(c, bound=arb("0.3", "0.25")), "spectrum.pair.bound")  # encloses 1/4 but reaches above 1/2
    d = distinct()
    assert d.spectrum.pair is not None
    rejected(_pair(d, kind=PairKind.EQUAL), "spectrum.pair.kind")
    rejected(_pair(d, a=replace(d.spectrum.pair.a, exact=ExactValue(1, (fmpq(4, 7),)))), "spectrum.pair.a.exact")


def test_tampered_ties_and_jordan_flags_are_rejected() -> None:
    tie = produced("loop-boundary", 2, gamma="1/4")
    refutation = tie.spectrum.refutation
    assert refutation is not None
    (w,) = refutation.witnesses
    swap = replace(refutation, condition=BoundaryCondition.SAME_PART)
    rejected(_spectrum(tie, refutation=swap), "spectrum.refutation.condition")
    rejected(_spectrum(tie, refutation=replace(refutation, witnesses=(replace(w, multiplicity=1),))), "multiplicity")
    rejected(_spectrum(tie, refutation=replace(refutation, witnesses=(replace(w, defective=True),))), "defective")
    moved = replace(w, value=acb(arb("0.5")), exact=ExactValue(1, (fmpq(1, 2),)))
    rejected(_spectrum(tie, refutation=replace(refutation, witnesses=(moved,))), "witnesses[0]")
    jordan = produced("catmull-clark-boundary", 1)
    refutation = jordan.spectrum.refutation
    assert refutation is not None and refutation.witnesses[0].defective is True
    flipped = replace(refutation, witnesses=(replace(refutation.witnesses[0], defective=False),))
    rejected(_spectrum(jordan, refutation=flipped), "defective")
    # a Jordan block claimed away: the spectrum claimed certified with a pair
    forged = _claim(
        _spectrum(jordan, verdict=Verdict.CERTIFIED, refutation=None),
        verdict=Verdict.CERTIFIED,
    )
    rejected(forged, "spectrum.verdict")


def test_tampered_boundary_data_is_rejected() -> None:
    c = smooth()
    data = c.boundary_data
    assert data is not None
    rejected(replace(c, boundary_data=replace(data, zero=(True, True))), "boundary_data.zero")
    rejected(replace(c, boundary_data=replace(data, rank_one=not data.rank_one)), "boundary_data.rank_one")
    rejected(replace(c, boundary_data=replace(data, half_line_invariant=True)), "boundary_data.half_line_invariant")
    rejected(replace(c, boundary_data=replace(data, boundary_invariant=False)), "boundary_data.boundary_invariant")


def test_tampered_eigenvectors_and_pieces_are_rejected() -> None:
    for c in (smooth(), distinct()):
        cm = c.characteristic_map
        assert cm is not None
        vector = cm.eigenvectors[0]
        entries = list(vector.entries)
        entries[9] = entries[9] + arb("0.01")
        bad = replace(vector, entries=tuple(entries))
        rejected(_map(c, eigenvectors=(bad, cm.eigenvectors[1])), "characteristic_map.eigenvectors[0].entries")
        wrong_part = replace(vector, part=Part.SYMMETRIC if vector.part is Part.ANTISYMMETRIC else Part.ANTISYMMETRIC)
        rejected(_map(c, eigenvectors=(wrong_part, cm.eigenvectors[1])), "characteristic_map.eigenvectors[0].part")
        patch = cm.patches[0]
        coefficients = list(patch.f_a)
        coefficients[4] = coefficients[4] + arb("0.001")
        patches = (replace(patch, f_a=tuple(coefficients)), *cm.patches[1:])
        rejected(_map(c, patches=patches), "characteristic_map.patches[0].f_a[4]")
        patches = (replace(patch, boundary=not patch.boundary), *cm.patches[1:])
        rejected(_map(c, patches=patches), "characteristic_map.patches[0].boundary")
        rejected(_map(c, patches=cm.patches[:-1]), "characteristic_map.patches")
    c = smooth()
    cm = c.characteristic_map
    assert cm is not None
    moved = replace(cm.eigenvectors[1], normalised=(0, 1, 1))
    reason = rejected(_map(c, eigenvectors=(cm.eigenvectors[0], moved)), "characteristic_map.eigenvectors[1]")
    assert "entries" in reason or "normalised" in reason


def test_tampered_regularity_is_rejected() -> None:
    c = smooth()
    cm = c.characteristic_map
    assert cm is not None and cm.regularity is not None
    reg = cm.regularity
    rejected(_map(c, regularity=replace(reg, sign=-reg.sign)), "characteristic_map.regularity")
    trees = ("?", *reg.trees[1:])
    rejected(_map(c, regularity=replace(reg, trees=trees)), "characteristic_map.regularity.trees[0]")
    split = (Tree(("+", "+", "+", "+")), *reg.trees[1:])
    assert verify(_map(c, regularity=replace(reg, trees=split))).ok  # a finer proof is a proof
    rejected(_map(c, regularity=replace(reg, truth=Truth.UNKNOWN)), "Jacobian")


def test_tampered_tangents_are_rejected() -> None:
    for c in (smooth(), convex()):
        cm = c.characteristic_map
        assert cm is not None and cm.tangents is not None
        t = cm.tangents
        other = BoundaryType.CONCAVE if t.outcome is not BoundaryType.CONCAVE else BoundaryType.CONVEX
        rejected(_map(c, tangents=replace(t, outcome=other)), "characteristic_map.tangents.outcome")
        rejected(_map(c, tangents=replace(t, truth=Truth.FALSE)), "characteristic_map.tangents.truth")
        rejected(_map(c, tangents=replace(t, signs=(-t.signs[0], t.signs[1]))), "characteristic_map.tangents.signs")
        first = t.components[0]
        flipped = (
            BoundaryDerivative.NEGATIVE
            if first.derivative is BoundaryDerivative.POSITIVE
            else BoundaryDerivative.POSITIVE
        )
        components = (replace(first, derivative=flipped), t.components[1])
        rejected(_map(c, tangents=replace(t, components=components)), "characteristic_map.tangents.components[0]")
        components = (replace(first, derivative=BoundaryDerivative.ZERO, trees=()), t.components[1])
        rejected(_map(c, tangents=replace(t, components=components)), "components[0].derivative")
    c = convex()
    cm = c.characteristic_map
    assert cm is not None and cm.tangents is not None and cm.tangents.ball is not None
    ball = (cm.tangents.ball[0] + arb("0.1"), cm.tangents.ball[1])
    rejected(_map(c, tangents=replace(cm.tangents, ball=ball)), "characteristic_map.tangents.ball[0]")
    # the smooth certificate's zero component claimed nonzero
    s = smooth()
    sm = s.characteristic_map
    assert sm is not None and sm.tangents is not None
    components = (sm.tangents.components[0], replace(sm.tangents.components[1], derivative=BoundaryDerivative.POSITIVE))
    rejected(_map(s, tangents=replace(sm.tangents, components=components)), "components[1].derivative")


def test_tampered_injectivity_is_rejected() -> None:
    c = smooth()
    cm = c.characteristic_map
    assert cm is not None and cm.injectivity is not None
    inj = cm.injectivity
    where = "characteristic_map.injectivity"
    rejected(_map(c, injectivity=replace(inj, nonvanishing=("?", *inj.nonvanishing[1:]))), f"{where}.nonvanishing[0]")
    rejected(_map(c, injectivity=replace(inj, nonvanishing=inj.nonvanishing[1:])), f"{where}.nonvanishing")
    assert inj.r0_squared is not None and inj.point is not None and inj.radii is not None
    rejected(_map(c, injectivity=replace(inj, r0_squared=arb(1000))), "r0_squared")
    rejected(_map(c, injectivity=replace(inj, point=(Fraction(0), Fraction(0)))), f"{where}.point")
    rejected(_map(c, injectivity=replace(inj, point=(Fraction(0), Fraction(1)))), f"{where}")
    rejected(_map(c, injectivity=replace(inj, orbit=inj.orbit[1:])), f"{where}")
    rejected(_map(c, injectivity=replace(inj, separations=inj.separations[1:])), f"{where}.separations")
    first = inj.separations[0]
    flipped = replace(first, normal=(-first.normal[0], -first.normal[1]))
    rejected(_map(c, injectivity=replace(inj, separations=(flipped, *inj.separations[1:]))), f"{where}.separations[0]")
    rejected(_map(c, injectivity=replace(inj, radii=(arb(10), inj.radii[1]))), f"{where}.radii[0]")
    rejected(_map(c, injectivity=replace(inj, radii=(inj.radii[0], arb("0.5")))), f"{where}.radii[1]")


def test_tampered_claim_and_definition_are_rejected() -> None:
    c = smooth()
    rejected(_claim(c, verdict=Verdict.INCONCLUSIVE), "claim.verdict")
    rejected(_claim(c, outcome=BoundaryType.CONVEX), "claim.outcome")
    checks = dict(c.claim.checks)
    checks[BoundaryStep.IMAGE.value] = CheckVerdict.INCONCLUSIVE
    rejected(_claim(c, checks=checks), "claim.checks")
    rejected(_claim(c, refuted_by=BoundaryStep.REGULARITY), "claim.refuted_by")
    d = c.scheme.definition
    weights = dict(d.weights)
    weights["gamma"] = ExactValue(1, (fmpq(3, 8) + fmpq(1, 1000),))
    changed = replace(d, weights=weights)
    rejected(replace(c, scheme=replace(c.scheme, definition=changed)), "scheme.sha256")
    rehashed = replace(c, scheme=replace(c.scheme, definition=changed, sha256=changed.sha256()))
    rejected(rehashed, "spectrum")
    claimed = replace(d, claim=BoundaryType.CONVEX)
    rejected(
        replace(c, scheme=replace(c.scheme, definition=claimed, sha256=claimed.sha256())), "scheme.definition.claim"
    )


# -- forged verdicts -----------------------------------------------------------------------------------------------


def test_forged_refutations_of_certified_rules_are_rejected() -> None:
    c = smooth()
    cm = c.characteristic_map
    assert cm is not None and cm.regularity is not None
    # a Jacobian 'sign change' without the data that proves it
    checks = {k: v for k, v in c.claim.checks.items() if k in ("spectrum", "boundary-data", "map", "regularity")}
    checks["regularity"] = CheckVerdict.REFUTED
    forged = _claim(
        _map(c, regularity=replace(cm.regularity, truth=Truth.FALSE), tangents=None, injectivity=None),
        verdict=Verdict.REFUTED,
        outcome=None,
        checks=checks,
        refuted_by=BoundaryStep.REGULARITY,
    )
    rejected(forged, "regularity")
    # a spectral 'tie' at the certified double eigenvalue 1/2
    assert c.spectrum.pair is not None
    half = c.spectrum.pair.a
    from rigsub.kernel.boundary_model import BoundaryRefutation, PartWitness

    witness = PartWitness(half.part, acb(half.value), half.exact, 1, False)
    forged = _claim(
        replace(
            _spectrum(
                c, verdict=Verdict.REFUTED, pair=None, refutation=BoundaryRefutation(BoundaryCondition.TIE, (witness,))
            ),
            boundary_data=None,
            characteristic_map=None,
        ),
        verdict=Verdict.REFUTED,
        outcome=None,
        checks={"spectrum": CheckVerdict.REFUTED},
        refuted_by=BoundaryStep.SPECTRUM,
    )
    rejected(forged, "spectrum.verdict")
    # the claimed corner type contradicted although it holds
    v = convex()
    forged = _claim(v, verdict=Verdict.REFUTED, refuted_by=BoundaryStep.CLAIM)
    rejected(forged, "claim")


def test_certified_verdicts_for_failing_rules_are_rejected() -> None:
    # r > 0 (gamma = 3/4 at k = 4): Phi vanishes on the boundary; claimed certified with the steps of a success
    r_positive = produced("loop-boundary", 4, gamma="3/4")
    all_certified = {step.value: CheckVerdict.CERTIFIED for step in BoundaryStep}
    forged = _claim(
        r_positive, verdict=Verdict.CERTIFIED, outcome=BoundaryType.SMOOTH, checks=all_certified, refuted_by=None
    )
    rejected(forged, "claim.checks")
    assert r_positive.boundary_data is not None
    hidden = replace(r_positive, boundary_data=replace(r_positive.boundary_data, zero=(False, False)))
    rejected(hidden, "boundary_data.zero")
    # the untensioned concave corner (s = 0) dressed in the tensioned rule's proofs: the definition decides
    tensed = produced("loop-corner", 4, theta="3/2", s="1/2")
    assert tensed.claim.verdict is Verdict.CERTIFIED
    untensioned = produced("loop-corner", 4, theta="3/2")
    spliced = replace(tensed, scheme=untensioned.scheme)
    rejected(spliced, "spectrum")
    d = tensed.scheme.definition
    dropped = replace(d, tension=Fraction(0))
    rejected(replace(tensed, scheme=replace(tensed.scheme, definition=dropped, sha256=dropped.sha256())), "spectrum")
    # the untensioned corner's own certificate claimed certified
    forged = _claim(untensioned, verdict=Verdict.CERTIFIED, refuted_by=None)
    rejected(forged, "claim")


def test_tampered_layout_fields_are_rejected() -> None:
    """The remaining fields: part sizes, eigenvector labels, patch sectors and cells, f_c, separation mirrors,
    paths and patches, the recorded truths of Thm 4.4 (1) and (4), and the depth the trees stand on."""
    c = smooth()
    parts = list(c.spectrum.parts)
    parts[1] = replace(parts[1], size=parts[1].size + 1)
    rejected(_spectrum(c, parts=tuple(parts)), "spectrum.parts[1].size")
    cm = c.characteristic_map
    assert cm is not None and cm.injectivity is not None
    vector = cm.eigenvectors[1]
    relabelled = replace(vector, labels=(*vector.labels[:-1], (0, 9, 9)))
    rejected(_map(c, eigenvectors=(cm.eigenvectors[0], relabelled)), "characteristic_map.eigenvectors[1].labels")
    patch = cm.patches[2]
    moved = (*cm.patches[:2], replace(patch, sector=patch.sector + 1), *cm.patches[3:])
    rejected(_map(c, patches=moved), "characteristic_map.patches[2]")
    swapped = (*cm.patches[:2], cm.patches[3], cm.patches[2], *cm.patches[4:])
    rejected(_map(c, patches=swapped), "characteristic_map.patches[2]")
    f_c = list(patch.f_c)
    f_c[-1] = f_c[-1] - arb("0.01")
    rejected(_map(c, patches=(*cm.patches[:2], replace(patch, f_c=tuple(f_c)), *cm.patches[3:])), "patches[2].f_c[14]")
    inj = cm.injectivity
    where = "characteristic_map.injectivity"
    first = inj.separations[0]
    for changed in (
        replace(first, mirror=not first.mirror),
        replace(first, path=(0,)),
        replace(first, patch=len(cm.patches)),
        replace(first, exponent=99),
    ):
        rejected(_map(c, injectivity=replace(inj, separations=(changed, *inj.separations[1:]))), where)
    rejected(_map(c, injectivity=replace(inj, image=Truth.UNKNOWN)), "claim.checks")
    rejected(_map(c, injectivity=replace(inj, preimage=Truth.UNKNOWN)), where)
    d = distinct()
    dm = d.characteristic_map
    assert dm is not None and dm.regularity is not None
    split = (Tree(("+", "+", "+", "+")), *dm.regularity.trees[1:])
    shallow = replace(_map(d, regularity=replace(dm.regularity, trees=split)), depth=0)
    rejected(shallow, "depth")
