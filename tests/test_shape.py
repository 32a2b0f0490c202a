"""Shape (issue 13; umlauf2005 §5-6): the paper's statements reproduced, and one small case per claim computed by hand.

References: umlauf2005 §5 quotes Karciauskas et al.: Loop has the triple subsubdominant eigenvalue of blocks 0, 2,
n-2 (Constraint 6.2) only at n = 6, Catmull-Clark only at n = 4. Loop's eigenvalues in closed form: block j's ring-1
eigenvalue 3/8 + cos(2 pi j/n)/4 (lambda at j = 1), block 0's alpha - 3/8 = lambda^2 (Loop's alpha), and 1/8, 1/16
from the outer rings; Catmull-Clark's ring-1 pair of block j: (5 + c + s sqrt((1 + c)(9 + c)))/16, c = cos(2 pi j/n),
s = +-1 (the 2 x 2 block of the edge and face points next to the vertex).
"""

from __future__ import annotations

import json

import mpmath
import pytest

import rigsub
from rigsub.analysis.shape import ShapeResult
from rigsub.cli import main
from rigsub.kernel.shapes import quadratic_blocks, shape_claims
from rigsub.kernel.vocabulary import PolarArtifact, Shapes
from tests.conftest import cos2pi, in_interval

VALENCES = range(3, 17)


def loop_ring(j: int, n: int) -> mpmath.mpf:
    return mpmath.mpf(3) / 8 + cos2pi(j, n) / 4


def cc_ring(j: int, n: int, sign: int = 1) -> mpmath.mpf:
    c = cos2pi(j, n)
    return (5 + c + sign * mpmath.sqrt((1 + c) * (9 + c))) / 16


def facts(name: str, n: int) -> ShapeResult:
    result = rigsub.shape(name, n)
    assert result.verdict == "certified" and result.shape is not None
    return result


# -- the paper's statements --------------------------------------------------------------------------------------


@pytest.mark.parametrize("name, only", [("loop", 6), ("catmull-clark", 4)])
def test_constraint_6_2_holds_only_at_the_known_valence(name: str, only: int) -> None:
    """Karciauskas et al. (umlauf2005 §5): Loop satisfies Constraint 6.2 only at n = 6, Catmull-Clark only at n = 4."""
    holding = [n for n in VALENCES if facts(name, n).shape.constraint_6_2]
    assert holding == [only]
    assert facts(name, only).shape.shapes is Shapes.CONVEX_AND_SADDLE


def test_loop_curvature_classes_and_constraint_6_1() -> None:
    """umlauf2005 Thm 5.2 for Loop: divergent at n = 3 (mu = 1/8 > lambda^2 = 1/16), bounded at n = 4, 5, 6 (mu =
    alpha - 3/8 = lambda^2 by Loop's alpha), divergent for n >= 7 (block 2's 3/8 + cos(4 pi/n)/4 > lambda^2);
    Constraint 6.1 is mu = lambda^2 exactly, so it holds where the class is bounded."""
    for n in VALENCES:
        r = facts("loop", n)
        expected = "bounded" if n in (4, 5, 6) else "divergent"
        assert r.spectrum.curvature == expected, n
        assert r.shape.constraint_6_1 is (expected == "bounded"), n
        if n >= 7:
            assert loop_ring(2, n) > loop_ring(1, n) ** 2
            assert in_interval(loop_ring(2, n), json.loads(json.dumps(r.to_json()))["mu"])


@pytest.mark.parametrize("name", ["loop", "catmull-clark"])
def test_from_n_7_mu_lies_in_blocks_2_and_n_2_only_so_no_point_is_convex(name: str) -> None:
    """Thm 5.6.1: mu not an eigenvalue of block 0 -- neither scheme can produce a convex point for data that excite
    mu at n >= 7 (for Catmull-Clark from n = 5), the polar artifact grows (2 lambda > 1)."""
    for n in range(5 if name == "catmull-clark" else 7, 17):
        f = facts(name, n).shape
        assert f.multiplicities == {2: 1} and f.shapes is Shapes.NOT_CONVEX, n
        assert f.polar is PolarArtifact.SLOWER and f.shrink_ratio > 1


# -- hand computations, one small case per claim ------------------------------------------------------------------


def test_loop_6_every_claim_by_hand() -> None:
    """n = 6: lambda = 3/8 + cos(pi/3)/4 = 1/2 exactly; block 0's alpha - 3/8 = 5/8 - 3/8 = 1/4 and block 2's
    3/8 + cos(2 pi/3)/4 = 1/4 = lambda^2, simple; block 3's 3/8 - 1/4 = 1/8 < 1/4: mu = 1/4 in blocks 0, 2, 4 only
    -- Constraints 6.1, 6.2, the C2 condition, convex points and saddles; lambda = 1/2: no polar artifact, 2 lambda
    = 1."""
    f = facts("loop", 6).shape
    assert f.constraint_6_1 and f.multiplicities == {0: 1, 2: 1} and f.others == ()
    assert f.constraint_6_2 and f.c2_necessary and f.shapes is Shapes.CONVEX_AND_SADDLE
    assert f.polar is PolarArtifact.NONE and f.shrink_ratio.contains(1) and f.mu_blocks_text() == "0, 2, 4"


def test_loop_5_is_convex_only() -> None:
    """n = 5: mu = alpha - 3/8 = lambda^2 from block 0 only (block 2's 3/8 + cos(4 pi/5)/4 = 0.1727 < lambda^2 =
    0.2045): 6.1 and the C2 condition hold, 6.2 fails, every point is convex (Thm 5.6.2); lambda < 1/2."""
    r = facts("loop", 5)
    f = r.shape
    assert loop_ring(2, 5) < loop_ring(1, 5) ** 2
    assert in_interval(loop_ring(1, 5) ** 2, json.loads(json.dumps(r.to_json()))["mu"])
    assert f.multiplicities == {0: 1} and f.constraint_6_1 and f.c2_necessary and not f.constraint_6_2
    assert f.shapes is Shapes.CONVEX_ONLY and f.polar is PolarArtifact.FASTER
    assert in_interval(2 * loop_ring(1, 5), json.loads(json.dumps(r.to_json()))["shrink_ratio"])


def test_loop_3_cannot_satisfy_constraint_6_2() -> None:
    """n = 3: mu = 1/8 (the outer rings) in blocks 0, 1 and 2 = n - 1; blocks 2 and n - 2 are blocks n - 1 and 1,
    which Constraint 6.2 excludes; mu = 1/8 != lambda^2 = 1/16, so the C2 condition fails; neither shape is
    guaranteed."""
    f = facts("loop", 3).shape
    assert f.multiplicities == {0: 1, 1: 1} and not f.constraint_6_1
    assert not f.constraint_6_2 and "cannot hold" in f.claims.why_6_2 and not f.c2_necessary
    assert f.shapes is Shapes.UNGUARANTEED


def test_catmull_clark_4_and_5_by_hand() -> None:
    """n = 4 (the regular bicubic lattice): mu = 1/4 = lambda^2 once in block 0 and twice in block 2 = n - 2 (x^2 -
    y^2 and xy): 6.2 holds in its n = 4 reading. n = 5: mu = (5 + c + sqrt((1 + c)(9 + c)))/16 with c = cos(4 pi/5),
    the ring-1 pair's larger root of block 2, above lambda^2: only blocks 2, 3 -- no convex point."""
    f4 = facts("catmull-clark", 4).shape
    assert f4.multiplicities == {0: 1, 2: 2} and f4.constraint_6_2 and f4.polar is PolarArtifact.NONE
    r5 = facts("catmull-clark", 5)
    data = json.loads(json.dumps(r5.to_json()))
    assert in_interval(cc_ring(2, 5), data["mu"]) and in_interval(cc_ring(1, 5), data["lambda"])
    assert cc_ring(2, 5) > cc_ring(1, 5) ** 2 and not r5.shape.constraint_6_1
    assert r5.shape.multiplicities == {2: 1} and r5.shape.shapes is Shapes.NOT_CONVEX


def test_the_quadratic_modes_and_the_rule() -> None:
    """The multiset {0, 2, n-2} mod n folded into blocks 0..n/2, and the rule on small inputs."""
    assert quadratic_blocks(3) == {0: 1, 1: 1}
    assert quadratic_blocks(4) == {0: 1, 2: 2}
    assert all(quadratic_blocks(n) == {0: 1, 2: 1} for n in range(5, 40))
    assert shape_claims(5, {0: 1}, (), True, False).shapes is Shapes.CONVEX_ONLY
    assert shape_claims(5, {0: 1, 2: 1}, (), True, True).constraint_6_2 is False  # a Jordan block
    mixed = shape_claims(7, {0: 1, 3: 1}, (), True, False)
    assert mixed.shapes is Shapes.UNGUARANTEED and not mixed.c2_necessary and "3" in mixed.why_c2
    assert shape_claims(5, {0: 1}, (2,), True, False).shapes is Shapes.NOT_APPLICABLE
    assert shape_claims(5, {}, (), False, False).shapes is Shapes.NOT_APPLICABLE


def test_a_refuted_spectrum_has_no_shape() -> None:
    r = rigsub.shape("midpoint", 3)
    assert r.verdict == "refuted" and r.shape is None and "shapes" not in r.to_json()


# -- the command ------------------------------------------------------------------------------------------------


def test_shape_command_table_and_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["shape", "loop", "--valence", "5..7", "--progress", "never"]) == 0
    out = capsys.readouterr().out
    for header in ("6.1", "μ in blocks", "6.2", "C2", "shapes", "2λ"):
        assert header in out
    assert "convex-and-saddle" in out and "not-convex" in out and "convex-only" in out
    assert main(["shape", "catmull-clark", "-n", "4", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["constraint_6_2"] is True and data["mu_multiplicities"] == {"0": 1, "2": 2}
    assert data["shapes"] == "convex-and-saddle" and data["polar_artifact"] == "none"
    for key in ("constraint_6_1", "c2_necessary", "quadratic_multiplicities", "mu_others", "shrink_ratio"):
        assert key in data
    assert main(["shape", "midpoint", "-n", "3"]) == 1
