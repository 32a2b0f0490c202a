"""The cone test (umlauf2003 Thm 1): midpoint scheme, cross-validation with the Bézier methods, negative controls."""

from __future__ import annotations

import dataclasses
from fractions import Fraction

import mpmath
import pytest
from flint import acb, arb, fmpq

from rigsub import certify
from rigsub.analysis.cones import Cone, cone_conditions
from rigsub.api import check
from rigsub.kernel.balls import precision
from rigsub.kernel.errors import Undecided
from rigsub.kernel.truth import Truth
from rigsub.schemes import get_scheme
from rigsub.schemes.base import Scheme
from rigsub.schemes.midpoint import Midpoint
from rigsub.subdivision.lattice import CENTER, UNIT, CenterKind, LatticeKind
from rigsub.subdivision.matrix import build_subdivision_matrix
from rigsub.subdivision.rules import Rules, stated, stencils


def cone(direction: tuple[int, int], *angles_deg: float) -> Cone:
    values = tuple(acb(arb(mpmath.cos(mpmath.radians(a))), arb(mpmath.sin(mpmath.radians(a)))) for a in angles_deg)
    return Cone(direction, tuple((6 * k, 0) for k in range(len(values))), values)


def test_constructed_nets_fail_with_the_condition_named() -> None:
    truth, condition, reason = cone_conditions(cone((1, 0), -40, -10), cone((0, 1), 10, 40))
    assert truth is Truth.TRUE and condition == ""
    assert "spans 80.00° < 180°" in reason and "20.00° apart" in reason
    # crossing cones: a ∇(0,1)-difference below the axis
    truth, condition, reason = cone_conditions(cone((1, 0), -40, -10), cone((0, 1), -5, 40))
    assert truth is Truth.FALSE and condition == "(5)"
    assert "below the axis of symmetry (B3 reaches -5.00°)" in reason
    truth, condition, reason = cone_conditions(cone((1, 0), -40, 3), cone((0, 1), 10, 40))
    assert truth is Truth.FALSE and condition == "(5)" and "B1 reaches 3.00°" in reason
    # not in a half-plane: B1 ∪ B3 spans 200 degrees
    truth, condition, reason = cone_conditions(cone((1, 0), -100, -10), cone((0, 1), 10, 100))
    assert truth is Truth.FALSE and condition == "(4)" and "spans 200.00°" in reason
    # a difference that may vanish
    zero = Cone((1, 0), ((6, 0),), (acb(arb(0, 1e-30), arb(0, 1e-30)),))
    truth, condition, reason = cone_conditions(zero, cone((0, 1), 10))
    assert truth is Truth.UNKNOWN and condition == "2" and "not provably nonzero" in reason


@pytest.mark.parametrize("n", range(4, 61))
def test_midpoint_scheme_is_certified_by_the_cone_test(n: int) -> None:
    r = certify("midpoint", n, method="cones")
    assert r.verdict == "certified", r.reason
    assert r.checks["regularity"].method == "cone-test"
    assert r.checks["injectivity"].method == "cone-test"
    assert abs(r.spectrum.lambda_ball - (7 + 4 * mpmath.cos(2 * mpmath.pi / n)) / 18) < 1e-30  # umlauf2003 §3
    if n in (4, 5, 12, 60):
        report = check(r.certificate)
        assert report.ok and report.verdict == "certified", report.reasons


def test_midpoint_valence_3_is_refuted_by_the_spectrum() -> None:
    r = certify("midpoint", 3)
    assert r.verdict == "refuted"
    assert "5/18" in r.reason and "multiplicity 3" in r.reason  # triple subdominant eigenvalue (umlauf2003 §3)
    assert check(r.certificate).ok


@pytest.mark.parametrize(("name", "n", "angle"), [("midpoint", 6, 30), ("loop", 6, 30), ("catmull-clark", 4, 45)])
def test_regular_valence_has_one_direction_per_cone(name: str, n: int, angle: int) -> None:
    # at the regular valence the characteristic map is affine: every ∇(1,0)-difference has the direction of E_0,
    # at -pi/n after normalisation, every ∇(0,1)-difference that of E_1, at +pi/n
    r = certify(name, n, method="cones")
    below, above = r.proofs.cones.cones  # type: ignore[union-attr]
    with precision(r.precision):
        reference = arb.pi() * angle / 180
        assert all(abs(w.arg() + reference) < 1e-30 for w in below.values)
        assert all(abs(w.arg() - reference) < 1e-30 for w in above.values)


def test_normalised_cones_are_mirror_images() -> None:
    r = certify("midpoint", 7, method="cones")
    below, above = r.proofs.cones.cones  # type: ignore[union-attr]
    mirrored = dict(zip(below.bases, below.values, strict=True))
    for (x, y), w in zip(above.bases, above.values, strict=True):
        assert mirrored[(y, x)].conjugate().overlaps(w)


@pytest.mark.parametrize("name", ["loop", "loop-warren", "catmull-clark"])
def test_cone_test_agrees_with_the_bezier_methods(name: str) -> None:
    # umlauf2003 §4: the cone test applies to Loop and Catmull-Clark. Where it decides it must agree with the
    # Bézier verdict; where it does not it says which condition failed. Loop at n = 3: the v-derivative is
    # horizontal on the edge v = 0 (Y_v = 0 there, as for Cor. 4.3), so the mirror-image cones touch.
    scheme = get_scheme(name)
    undecided = []
    for n in range(3, 41):
        both = certify(scheme, n, method="all")
        assert both.verdict == "certified"
        cones = both.injectivity_methods["cones"]
        assert cones.verdict in ("certified", "inconclusive")
        if cones.verdict == "inconclusive":
            undecided.append((n, both.proofs.cones.condition))  # type: ignore[union-attr]
    assert undecided == ([] if name == "catmull-clark" else [(3, "(5)")])


@pytest.mark.parametrize("n", [3, 4, 5, 8, 13, 40])
def test_doo_sabin_is_certified_by_both_methods(n: int) -> None:
    for method in ("bezier", "winding", "cones"):
        r = certify("doo-sabin", n, method=method)
        assert r.verdict == "certified", (method, r.reason)
        assert abs(r.spectrum.lambda_ball - fmpq(1, 2)) < 1e-40
    assert check(certify("doo-sabin", n).certificate).ok


class _Interpolating(Scheme):
    """Edge points 9/16, 9/16, -1/16, -1/16; old points kept: negative weights, no convex difference scheme."""

    name = "interpolating-test"

    def rules(self, n: int) -> Rules:
        regular = stencils(
            {"vertex": {"center": fmpq(1), "edge": fmpq(0)}, "edge": {"endpoint": fmpq(9, 16), "wing": fmpq(-1, 16)}}
        )
        keep = stated({CENTER: {CENTER: fmpq(1)}})
        return Rules(
            self.name, "primal-triangle", LatticeKind.TRIANGLE, CenterKind.VERTEX, n, Fraction(3), regular, keep
        )


class _CentreWeightedMidpoint(Scheme):
    """The midpoint scheme with the row of the point (0, 6, 0) next to the centre moved by 1/8 towards the centre:
    convex difference schemes and a spectrum that certifies, but (0, 6, 0) no longer refines by the regular mask,
    so the cone test's model does not describe the scheme over Omega; over 2 Omega it does."""

    name = "centre-weighted-midpoint-test"

    def rules(self, n: int) -> Rules:
        base = Midpoint().rules(n)
        point = (0, UNIT, 0)
        row = dict(build_subdivision_matrix(base).row(point))
        row[CENTER] = row.get(CENTER, fmpq(0)) + fmpq(1, 8)
        row[point] = row[point] - fmpq(1, 8)
        return dataclasses.replace(base, name=self.name, stated=stated({point: row}))


@pytest.mark.parametrize("n", [4, 5, 7])
def test_an_irregularly_refined_net_moves_the_cone_test_to_2_omega(n: int) -> None:
    from rigsub.analysis.cones import SEGMENT_CELLS, regular_refinement, segment_nets
    from rigsub.subdivision.differences import difference_schemes

    scheme = _CentreWeightedMidpoint()
    matrix = build_subdivision_matrix(scheme.rules(n))
    analysis = difference_schemes(matrix.rules)
    nets = segment_nets(analysis, matrix.rules.lattice)
    with pytest.raises(Undecided, match=r"the refined net point \(0, 6, 0\) is not refined by the regular stencils"):
        regular_refinement(matrix, analysis, nets, SEGMENT_CELLS[matrix.rules.lattice])
    r = certify(scheme, n, method="cones")
    assert r.verdict == "certified", r.reason
    assert r.proofs is not None and r.proofs.cones is not None
    assert len(r.proofs.cones.trees) == 12 and "on the ring 2 Omega" in r.proofs.cones.reason
    assert check(r.certificate).ok


def test_without_a_ring_whose_net_refines_regularly_the_cone_test_is_inconclusive(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import rigsub.analysis.cones

    monkeypatch.setattr(rigsub.analysis.cones, "MAX_RING_SCALE", 0)  # a producer that tries Omega only
    for n in (4, 5, 7):
        r = certify(_CentreWeightedMidpoint(), n, method="cones")
        assert r.verdict == "inconclusive"
        assert r.proofs.cones.condition == "net"  # type: ignore[union-attr]
        assert "the refined net point (0, 6, 0) is not refined by the regular stencils" in r.reason
        report = check(r.certificate)  # the checker finds the ring 2 Omega itself: the recorded condition is false
        assert not report.ok and "cones.condition is 'net'" in report.reasons[0]


def test_checker_rejects_a_cone_proof_whose_net_is_not_refined_regularly(monkeypatch: pytest.MonkeyPatch) -> None:
    import rigsub.analysis.cones

    monkeypatch.setattr(rigsub.analysis.cones, "regular_ring", lambda *_: (0, None))  # a producer that skips it
    forged = certify(_CentreWeightedMidpoint(), 5, method="cones")
    assert forged.verdict == "certified"
    report = check(forged.certificate)
    assert not report.ok
    assert "the refined net point (0, 6, 0) is not refined by the regular stencils" in report.reasons[0]
    assert "the smallest ring whose refined nets have regular rows is 2 Omega" in report.reasons[0]


@pytest.mark.parametrize("n", [4, 5, 7])
def test_scheme_without_convex_difference_schemes_is_never_certified_by_cones(n: int) -> None:
    r = certify(_Interpolating(), n, method="cones")
    assert r.verdict != "certified"
    if r.proofs is not None and r.proofs.cones is not None:
        assert r.proofs.cones.truth is Truth.UNKNOWN and r.proofs.cones.condition == "1"
        assert "condition 1 fails" in r.proofs.cones.reason


def test_doo_sabin_with_a_folding_map_is_never_certified_by_cones() -> None:
    for lam in ("9/10", "19/20"):
        r = certify("doo-sabin", 3, method="cones", **{"lambda": lam})
        assert r.verdict == "inconclusive"
        assert r.proofs.cones.condition in ("(4)", "(5)")  # type: ignore[union-attr]


@pytest.mark.parametrize("name", ["loop", "catmull-clark", "doo-sabin", "midpoint"])
def test_far_cells_refine_by_the_regular_mask(name: str) -> None:
    """The bound beyond which the cone test stops comparing rows with S (analysis.cones.far_norm) is sound:
    every net point of every descendant cell (to level 4) whose anchor lies beyond it has exactly the regular
    row in a larger exact S; the checker derives the same bound from the certificate by its own code."""
    from rigsub.analysis.cones import _cell_norm, _faithful, _net_points, far_norm, segment_nets
    from rigsub.check.cones import RING, Nets, derive_difference_scheme, far_bound
    from rigsub.check.masks import AXES, regular_mask
    from rigsub.kernel.model import read_certificate
    from rigsub.subdivision.differences import difference_schemes
    from rigsub.subdivision.lattice import UNIT
    from rigsub.subdivision.matrix import build_subdivision_matrix
    from rigsub.subdivision.patches import children

    for n in (3, 5):
        rules = get_scheme(name).rules(n)
        analysis = difference_schemes(rules)
        nets = segment_nets(analysis, rules.lattice)
        reach = Fraction(0) if rules.center is CenterKind.VERTEX else Fraction(UNIT // 2)
        far = far_norm(rules.lattice, analysis, nets, reach)
        level = [c for cell in RING[rules.lattice.value] for c in children(cell)]
        beyond: set[tuple[int, int]] = set()
        for _ in range(4):
            for cell in level:
                if far <= _cell_norm(rules.lattice, cell) < far + 3 * UNIT:
                    beyond |= {p for e in AXES for p in _net_points(cell, e, nets)}
            level = [c for cell in level for c in children(cell)]
        assert beyond
        charts = build_subdivision_matrix(rules).charts
        reach = max(charts.norm(charts.canonical(0, *p)) for p in beyond)
        extended = build_subdivision_matrix(dataclasses.replace(rules, radius=Fraction(reach, UNIT)))
        assert all(_faithful(extended, analysis, p) for p in beyond)

    certificate = read_certificate(certify(name, 5, method="cones").certificate)
    data = certificate.cones
    assert data is not None
    a, offset = regular_mask(certificate.scheme.definition)
    divided = {d.direction: derive_difference_scheme(a, d, "cones", True)[0] for d in data.difference_schemes}
    recorded = Nets(data.nets, {e: m for e, m in divided.items() if m is not None}, offset, RING[rules.lattice.value])
    reach = Fraction(0) if rules.center.value == "vertex" else Fraction(UNIT // 2)
    assert far_bound(rules.lattice is LatticeKind.TRIANGLE, a, offset, recorded, reach) >= far
