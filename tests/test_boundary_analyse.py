"""End-to-end verdicts for boundary and corner rules: BGZ Prop. 5.1, Prop. 5.2, §5.2 and their negative controls."""

from __future__ import annotations

import mpmath
import pytest

from rigsub.analysis.boundary.certify import analyse
from rigsub.analysis.boundary.spectrum import CERTIFIED, EQUAL, INCONCLUSIVE, REFUTED
from rigsub.kernel.balls import precision
from rigsub.kernel.errors import RigsubError
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import BoundaryType, Part
from rigsub.subdivision.boundary.complex import CENTER


def _mid(x: object) -> mpmath.mpf:
    return mpmath.mpf(x.mid().str(30, radius=False))  # type: ignore[attr-defined]


@pytest.mark.parametrize("k", range(1, 21))
def test_prop_5_1_loop_smooth_boundary_certified(k: int) -> None:
    result = analyse("loop-boundary", k)
    assert result.verdict == CERTIFIED, result.reason
    assert result.outcome == BoundaryType.SMOOTH
    for name in ("spectrum", "regularity", "boundary", "preimage of 0", "image not the plane", "claim"):
        assert result.conditions[name][0] == CERTIFIED, name


@pytest.mark.parametrize("k", [2, 3, 5, 8])
def test_prop_5_1_eigenvectors_are_bgz_closed_forms(k: int) -> None:
    # BGZ §5.1: "the expressions for the subdominant eigenvectors are v^1_j = sin j theta_k and
    # v^beta_j = cos j theta_k"
    result = analyse("loop-boundary", k)
    cm = result.characteristic_map
    assert cm is not None and result.pair is not None and result.pair.kind == EQUAL
    beta, lam1 = cm.components  # a = beta (antisymmetric), c = lambda_1 (symmetric)
    assert beta.pair_member.part == Part.ANTISYMMETRIC and lam1.pair_member.part == Part.SYMMETRIC
    theta = mpmath.pi / k
    ring = [(0, 1, 0)] + [(s, 1, 0) for s in range(1, k)] + [(k, 1, 0)]
    with precision(128):
        scale_b = _mid(beta.values[ring[0]])
        scale_1 = _mid(lam1.values[ring[1]]) / mpmath.sin(theta)
        for j, lab in enumerate(ring):
            assert abs(_mid(beta.values[lab]) - scale_b * mpmath.cos(j * theta)) < mpmath.mpf(10) ** -25
            assert abs(_mid(lam1.values[lab]) - scale_1 * mpmath.sin(j * theta)) < mpmath.mpf(10) ** -25
        assert beta.values[CENTER] == 0 and lam1.values[CENTER] == 0  # exact zeros (structure)


@pytest.mark.parametrize("k", range(2, 13))
def test_catmull_clark_boundary_defaults_certified(k: int) -> None:
    result = analyse("catmull-clark-boundary", k)
    assert result.verdict == CERTIFIED and result.outcome == BoundaryType.SMOOTH, result.reason


def test_catmull_clark_k1_is_not_certified() -> None:
    # beta - 2 alpha = eta1 = 1/4, both symmetric, with a Jordan block: outside Thm 4.2's simple configurations
    result = analyse("catmull-clark-boundary", 1)
    assert result.verdict == INCONCLUSIVE and "Jordan" in result.reason
    assert result.spectrum.witness["jordan"][0]["defective"] is True


CONVEX_ANGLES = ["1/3", "1/2", "3/4"]
CONCAVE_ANGLES = ["5/4", "3/2", "7/4"]


@pytest.mark.parametrize("kind", ["loop-corner", "catmull-clark-corner"])
@pytest.mark.parametrize("theta", CONVEX_ANGLES)
@pytest.mark.parametrize("k", [1, 2, 3, 5, 8])
def test_prop_5_2_convex_corners_certified(kind: str, theta: str, k: int) -> None:
    result = analyse(kind, k, {"theta": theta})
    assert result.verdict == CERTIFIED and result.outcome == BoundaryType.CONVEX, result.reason


@pytest.mark.parametrize("kind", ["loop-corner", "catmull-clark-corner"])
@pytest.mark.parametrize("theta", CONCAVE_ANGLES)
@pytest.mark.parametrize("k", [2, 3, 5, 8])
def test_prop_5_2_concave_corners_with_tension_certified(kind: str, theta: str, k: int) -> None:
    result = analyse(kind, k, {"theta": theta, "s": "1/2"})
    assert result.verdict == CERTIFIED and result.outcome == BoundaryType.CONCAVE, result.reason


@pytest.mark.parametrize("kind", ["loop-corner", "catmull-clark-corner"])
def test_no_concave_corner_at_k1(kind: str) -> None:
    # BGZ §5.1: "It is impossible to have stationary subdivision rules ... producing a concave corner for k = 1"
    result = analyse(kind, 1, {"theta": "3/2", "s": "1/2"})
    assert result.verdict == REFUTED and result.outcome == BoundaryType.CONVEX
    assert result.tangents is not None and result.tangents.truth is Truth.TRUE


@pytest.mark.parametrize("kind", ["loop-corner", "catmull-clark-corner"])
@pytest.mark.parametrize("k", range(1, 9))
def test_one_unmodified_rule_is_never_certified_convex_and_concave(kind: str, k: int) -> None:
    # BGZ Cor. 3.3: one rule cannot generate convex and concave corners; the same weights (gamma fixed, s = 0)
    # analysed with both claims are certified for at most one of them
    gammas = ["3/8", "1/4", "5/16"] if kind == "loop-corner" else ["1/4", "1/8", "3/16"]
    for gamma in gammas:
        convex = analyse(kind, k, {"theta": "1/2", "gamma": gamma})
        concave = analyse(kind, k, {"theta": "3/2", "gamma": gamma})
        assert not (convex.verdict == CERTIFIED and concave.verdict == CERTIFIED), (gamma, k)
        if convex.outcome is not None and concave.outcome is not None:
            assert convex.outcome == concave.outcome


@pytest.mark.parametrize("kind", ["catmull-clark-corner", "loop-corner"])
@pytest.mark.parametrize("k", range(1, 7))
def test_no_smooth_concave_corner_without_tension(kind: str, k: int) -> None:
    # BGZ §5.1 / §5.2: without the tension construction, no rule of this class gives smooth concave corners
    variations = (
        [{}, {"delta": "1/16"}, {"beta": "5/8"}]
        if kind == "loop-corner"
        else [{}, {"delta1": "1/32", "delta2": "1/32"}, {"eta1": "1/8", "eta2": "3/8"}, {"beta": "5/8"}]
    )
    for theta in CONCAVE_ANGLES:
        for extra in variations:
            result = analyse(kind, k, {"theta": theta, **extra})
            assert result.verdict in (REFUTED, INCONCLUSIVE), (theta, extra, result.reason)


def test_literal_prop_5_2_formula_fails_for_k_above_1() -> None:
    # BGZ Prop. 5.2 prints gamma = 1/2 - cos(theta)/4 with 0 < theta < pi convex: with theta per corner, not per
    # face, beta stops being subdominant once theta > pi/k, so the literal reading is refuted for k >= 2
    literal = analyse("loop-corner", 3, {"theta": "1/2", "face_angle": "1/2"})
    assert literal.verdict == REFUTED and "exact tie" in literal.reason
    # with enough tension it is a corner of angle 3 pi / 2: concave, though claimed convex
    tensed = analyse("loop-corner", 3, {"theta": "1/2", "face_angle": "1/2", "s": "1/2"})
    assert tensed.verdict == REFUTED and tensed.outcome == BoundaryType.CONCAVE
    assert analyse("loop-corner", 1, {"theta": "1/2", "face_angle": "1/2"}).verdict == CERTIFIED


def test_negative_control_positive_r_never_certified_beyond_k2() -> None:
    # r = (gamma - beta)/delta > 0 (BGZ §5.1: "of little interest"): without tension beta is not subdominant, with
    # tension the corner type alternates with k and the map wraps (never certified for k >= 3)
    for k in (3, 4, 5, 6):
        plain = analyse("loop-corner", k, {"gamma": "3/4"})
        assert plain.verdict == REFUTED and plain.outcome is None
        for theta in ("1/2", "3/2"):
            tensed = analyse("loop-corner", k, {"gamma": "3/4", "s": "3/4", "theta": theta})
            assert tensed.verdict in (REFUTED, INCONCLUSIVE)
            if tensed.verdict == REFUTED:
                assert tensed.outcome is not None and tensed.outcome != tensed.claim
                assert tensed.tangents is not None and tensed.regularity is not None
    # at k = 2 (one interior spoke) r > 0 puts that spoke's point behind the corner: a concave corner
    assert analyse("loop-corner", 2, {"gamma": "3/4", "s": "3/4", "theta": "3/2"}).verdict == CERTIFIED


def test_negative_control_production_loop_rule_fails_for_large_k() -> None:
    # gamma = 3/8 next to a B-spline boundary: lambda_2 > 1/2 from k = 7 on, the dominant pair (lambda_1, lambda_2)
    # comes from A11 and vanishes on the boundary exactly
    for k in (7, 10, 16):
        result = analyse("loop-boundary", k, {"gamma": "3/8"})
        assert result.verdict == REFUTED and "vanishes on the whole boundary" in result.reason
        assert result.facts is not None and result.facts.zero == (True, True)
    six = analyse("loop-boundary", 6, {"gamma": "3/8"})  # lambda_2 = 1/2 = beta: a Jordan block
    assert six.verdict == INCONCLUSIVE and "Jordan" in six.reason
    for k in range(1, 6):
        assert analyse("loop-boundary", k, {"gamma": "3/8"}).verdict == CERTIFIED


def test_negative_control_jordan_block_and_ties_never_certified() -> None:
    jordan = analyse("loop-boundary", 4, {"gamma": "1/2"})
    assert jordan.verdict == INCONCLUSIVE and jordan.spectrum.witness["jordan"][0]["defective"] is True
    tie = analyse("loop-boundary", 2, {"gamma": "1/4"})
    assert tie.verdict == REFUTED and tie.spectrum.witness["tie"] == ["1/4"]
    hoppe = analyse("loop-boundary", 2, {"beta": "5/8", "gamma": "3/8"})  # beta - 2 alpha = lambda_1 = 3/8
    assert hoppe.verdict == REFUTED and hoppe.spectrum.witness["multiplicities"] == [2]


def test_negative_control_cusp_is_refuted() -> None:
    # the tangent component symmetric: both boundary curves leave 0 along the same ray (a cusp, BGZ Thm 4.3)
    result = analyse("loop-boundary", 1, {"alpha": "-1/4", "beta": "1/4"})  # beta - 2 alpha = 3/4 > beta
    assert result.spectrum.pair is not None and result.spectrum.pair.a.part == Part.SYMMETRIC
    assert result.verdict == REFUTED and "cusp" in result.reason


@pytest.mark.parametrize(
    "kind, params", [("loop-boundary", {}), ("catmull-clark-corner", {"theta": "3/2", "s": "1/2"})]
)
def test_proof_objects_are_complete(kind: str, params: dict[str, str]) -> None:
    result = analyse(kind, 4, params)
    assert result.verdict == CERTIFIED
    cm = result.characteristic_map
    assert cm is not None and result.regularity is not None and result.tangents is not None
    assert len(result.regularity.proofs) == len(cm.patches)
    assert all(p.truth is Truth.TRUE for p in result.regularity.proofs)
    assert result.nonvanishing is not None and len(result.nonvanishing.nonvanishing) == len(cm.patches)
    image = result.image
    assert image is not None and image.truth is Truth.TRUE and image.point is not None and image.orbit
    pieces = {(m, k, flip) for m, k, flip, _, _ in image.separations}
    assert pieces == {(m, k, f) for m in image.orbit for k in range(len(cm.patches)) for f in (0, 1)}
    assert all(p.truth is Truth.TRUE for s in result.tangents.statuses for p in s.proofs)
    assert result.facts is not None


def test_jacobian_sign_matches_the_control_net_orientation() -> None:
    # a float-level sanity check in the test only: the oriented area of the ring's control triangles has the sign
    # that the Bézier proof certified (Loop, smooth boundary, k = 5)
    result = analyse("loop-boundary", 5)
    cm = result.characteristic_map
    assert cm is not None and result.regularity is not None
    fa, fc = cm.components[0].values, cm.components[1].values
    cx_points = [((0, 3, 0), (0, 4, 0), (0, 3, 1)), ((1, 3, 0), (1, 4, 0), (1, 3, 1))]
    for tri in cx_points:
        (a0, c0), (a1, c1), (a2, c2) = [(float(fa[p].mid()), float(fc[p].mid())) for p in tri]
        area = (a1 - a0) * (c2 - c0) - (a2 - a0) * (c1 - c0)
        assert (area > 0) == (result.regularity.sign > 0)


def test_bad_input_raises_one_line_errors() -> None:
    with pytest.raises(RigsubError):
        analyse("loop-boundary", 0)
    with pytest.raises(RigsubError):
        analyse("loop-corner", 3, {"theta": "2"})
    with pytest.raises(RigsubError, match="semisimple"):
        analyse("loop-corner", 3, {"gamma": "5/8", "s": "1/2"})  # beta triple with a Jordan block: (5.2) undefined
