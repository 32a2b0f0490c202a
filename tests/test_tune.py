"""Tuning (issue 13; umlauf2005 Procedure 6.4): one small case per goal computed by hand, exactly; the tuned scheme
files through shape, certify and the checker; refusals; the command. The sweep over Loop and Catmull-Clark at
n = 3..12 for every goal is slow.

Hand references: B' = B + (new - x) v u^T / (u^T v) for a simple eigenvalue x of block B with right and left
eigenvectors v, u (Procedure 6.4 with every eigenvector kept); Catmull-Clark's lambda and its conjugate lambda' are
the roots of block 1's 2 x 2 ring-1 factor z^2 - t z + d, so lambda^2 and lambda'^2 are the roots of
z^2 - (t^2 - 2d) z + d^2.
"""

from __future__ import annotations

import json
import random
from pathlib import Path

import mpmath
import pytest
from flint import fmpq

import rigsub
from rigsub.analysis.tune import simplest_between
from rigsub.api import check as api_check
from rigsub.cli import main
from rigsub.exact.algebraic import AlgebraicNumber
from rigsub.exact.cyclotomic import CyclotomicField, Exact, simplify
from rigsub.exact.linalg import ExactMatrix
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.balls import precision
from rigsub.kernel.errors import RigsubError
from rigsub.subdivision.fourier import fourier_block
from rigsub.subdivision.matrix import build_subdivision_matrix


def blocks(scheme: rigsub.Scheme, n: int, j: int) -> tuple[ExactMatrix, ExactMatrix]:
    """Block j of the tuned rules and of the rules they keep, exactly."""
    rules = scheme.rules(n)
    assert rules.keeps is not None
    return fourier_block(build_subdivision_matrix(rules), j), fourier_block(build_subdivision_matrix(rules.keeps), j)


def transpose(m: ExactMatrix) -> ExactMatrix:
    return ExactMatrix.from_dense([[m.entry(k, i) for k in range(m.size)] for i in range(m.size)])


def kept_by_hand(block: ExactMatrix, x: Exact, new: Exact) -> ExactMatrix:
    """B + (new - x) v u^T / (u^T v) for the simple eigenvalue x."""
    shifted = block.shifted(x)
    v = next(w for k in range(block.size) if (w := shifted.kernel_vector(k)) is not None)
    u = next(w for k in range(block.size) if (w := transpose(shifted).kernel_vector(k)) is not None)
    scale = simplify((new - x) / simplify(sum((a * b for a, b in zip(u, v, strict=True)), fmpq(0))))
    rows = [{c: simplify(scale * v[r] * u[c]) for c in range(block.size)} for r in range(block.size)]
    return block + ExactMatrix(block.size, rows)


def cc_ring(j: int, n: int, sign: int) -> mpmath.mpf:
    c = mpmath.cos(2 * mpmath.pi * j / n)
    return (5 + c + sign * mpmath.sqrt((1 + c) * (9 + c))) / 16


def lambda_(n: int) -> Exact:
    return simplify(fmpq(3, 8) + CyclotomicField.of(n).cos2pi(1) / 4)


# -- one small case per goal, by hand -------------------------------------------------------------------------------


def test_shape_loop_5_replaces_block_2s_ring_eigenvalue_by_lambda_squared_exactly() -> None:
    """Loop n = 5: block 2's x = 3/8 + cos(4 pi/5)/4 becomes lambda^2 with every eigenvector kept; block 0's alpha -
    3/8 is lambda^2 already; so mu = lambda^2 in blocks 0, 2, 3 (Constraints 6.1, 6.2)."""
    r = rigsub.tune("loop", 5, goal="shape")
    assert [b.block for b in r.blocks] == [2] and r.blocks[0].replaced == ("0.172746 -> lambda^2",)
    tuned, base = blocks(r.scheme, 5, 2)
    x = simplify(fmpq(3, 8) + CyclotomicField.of(5).cos2pi(2) / 4)
    square = simplify(lambda_(5) * lambda_(5))
    assert (tuned - kept_by_hand(base, x, square)).is_zero()
    for j in (0, 1):
        assert (fourier_block(build_subdivision_matrix(r.scheme.rules(5)), j) - blocks(r.scheme, 5, j)[1]).is_zero()
    f = r.shape.shape
    assert f is not None and f.constraint_6_1 and f.constraint_6_2 and f.mu_blocks_text() == "0, 2, 3"


def test_flat_loop_4_lowers_lambda_squared_to_the_simplest_rational_below_half_of_it() -> None:
    """Loop n = 4: lambda = 3/8, block 0's alpha - 3/8 = 9/64 = lambda^2 is mu; it becomes the simplest rational in
    [lambda^2/4, lambda^2/2] = [9/256, 9/128], 1/15 (1/14 > 9/128), every eigenvector kept: mu = 1/8 < lambda^2."""
    assert simplest_between(fmpq(9, 256), fmpq(9, 128)) == fmpq(1, 15)
    r = rigsub.tune("loop", 4, goal="flat")
    assert r.blocks[0].block == 0 and r.blocks[0].replaced == ("9/64 -> 1/15",)
    tuned, base = blocks(r.scheme, 4, 0)
    assert (tuned - kept_by_hand(base, fmpq(9, 64), fmpq(1, 15))).is_zero()
    assert r.shape.spectrum.curvature == "flat" and r.shape.spectrum.mu_ball.contains(fmpq(1, 8))


def test_bounded_loop_7_raises_nothing_and_lowers_block_2_to_lambda_squared() -> None:
    """Loop n = 7: block 2's 3/8 + cos(4 pi/7)/4 = 0.3194 > lambda^2 = 0.2818 becomes lambda^2 (eigenvectors kept):
    mu = lambda^2, bounded (Constraint 6.1), and here also 6.2 (block 0 holds lambda^2 by Loop's alpha)."""
    r = rigsub.tune("loop", 7, goal="bounded")
    tuned, base = blocks(r.scheme, 7, 2)
    x = simplify(fmpq(3, 8) + CyclotomicField.of(7).cos2pi(2) / 4)
    assert (tuned - kept_by_hand(base, x, simplify(lambda_(7) * lambda_(7)))).is_zero()
    assert r.shape.spectrum.curvature == "bounded" and r.shape.shape is not None and r.shape.shape.constraint_6_1


def ring_factor(block: ExactMatrix, offset: int) -> FieldPoly:
    """The characteristic polynomial of the diagonal block (component) of the ring-1 edge point, sector label 0 after
    the centre (block 0: with the centre, the eigenvalue 1 divided out)."""
    component = next(c for c in block.block_triangular_components() if offset in c)
    chi = block.submatrix(component).charpoly()
    return chi.divmod(FieldPoly([fmpq(-1), fmpq(1)]))[0] if offset else chi


def test_shape_catmull_clark_5_puts_lambda_squared_outside_the_field_by_its_minimal_polynomial() -> None:
    """Catmull-Clark n = 5: lambda^2 is not in Q(zeta_5); blocks 0 and 2 each get the characteristic polynomial
    z^2 - (t^2 - 2d) z + d^2 (roots lambda^2, lambda'^2) in place of their ring-1 pair's, exactly (t, d: trace and
    determinant of block 1's ring-1 factor), the rest of each block unchanged; block 2's pair is the hand formula's
    (5 + c +- sqrt((1 + c)(9 + c)))/16, c = cos(4 pi/5)."""
    r = rigsub.tune("catmull-clark", 5, goal="shape")
    _, block1 = blocks(r.scheme, 5, 1)
    pair = ring_factor(block1, 0)
    d, minus_t = pair.coeffs[0], pair.coeffs[1]
    squares = FieldPoly([simplify(d * d), simplify(-(minus_t * minus_t - 2 * d)), fmpq(1)])
    for j, offset in ((0, 1), (2, 0)):
        tuned, base = blocks(r.scheme, 5, j)
        replaced = ring_factor(base, offset)
        assert replaced.degree == 2
        assert tuned.charpoly() == base.charpoly().divmod(replaced)[0] * squares, j
    with precision(256):
        pair2 = ring_factor(blocks(r.scheme, 5, 2)[1], 0)
        roots = sorted(mpmath.mpf(a.ball.real.mid().str(60, radius=False)) for a in AlgebraicNumber.roots_of(pair2))
    for root, sign in zip(roots, (-1, 1), strict=True):
        assert abs(root - cc_ring(2, 5, sign)) < mpmath.mpf(10) ** -40
    f = r.shape.shape
    assert f is not None and f.constraint_6_1 and f.constraint_6_2 and f.multiplicities == {0: 1, 2: 1}


def test_explicit_setting_loop_5_makes_one_eigenvalue_double_and_semisimple() -> None:
    """--set 2:1/8=1/16 at Loop n = 5: block 2 holds 1/16 twice, without a Jordan block (rank of B - 1/16 drops by
    2), every eigenvector kept; lambda and mu unchanged."""
    r = rigsub.tune("loop", 5, settings=["2:1/8=1/16"])
    tuned, base = blocks(r.scheme, 5, 2)
    assert (tuned - kept_by_hand(base, fmpq(1, 8), fmpq(1, 16))).is_zero()
    assert tuned.size - tuned.shifted(fmpq(1, 16)).rank() == 2
    assert r.goal == "set" and r.scheme.name == "loop-tuned-n5"


# -- the tuned files through shape, certify and the checker -----------------------------------------------------


@pytest.mark.parametrize("name, n, goal", [("loop", 5, "shape"), ("catmull-clark", 5, "shape"), ("loop", 3, "flat")])
def test_a_tuned_file_certifies_with_the_base_map_and_the_checker_agrees(name: str, n: int, goal: str) -> None:
    r = rigsub.tune(name, n, goal=goal)
    result = rigsub.certify(r.scheme, n)
    assert result.verdict == "certified", result.reason
    certificate = result.certificate
    assert certificate is not None and certificate["eigenvector"]["kept"] is True
    assert certificate["scheme"]["definition"]["keeps"]["name"] == name
    report = api_check(certificate)
    assert report.ok, report.reasons
    assert any("exactly that of the kept rules" in v for v in report.verified)
    assert api_check(certificate, scheme=r.text).bound is True


def test_a_file_whose_kept_rules_differ_on_lambdas_eigenvector_is_certified_from_scratch_or_not_at_all() -> None:
    """[keeps] naming rules with another edge rule: block 1 differs on lambda's eigenvector, so the map is not the
    kept rules'; it is proved from scratch on the tuned rules' own ring (4 Omega: their stated rows reach Omega and
    2 Omega), never certified by a map that is not its own, and the checker agrees."""
    text = rigsub.tune("loop", 5, goal="shape").text
    text += (
        '\n[keeps.edge]\ncenter = "7/16"\nedge = { default = "0", "j=0" = "7/16", "j=1" = "1/16", "j=-1" = "1/16" }\n'
    )
    scheme = rigsub.load_scheme(text)
    result = rigsub.certify(scheme, 5)
    assert result.verdict == "certified" and "4 Omega" in result.checks["injectivity"].reason
    assert result.certificate is not None
    assert result.certificate["eigenvector"]["kept"] is False
    report = api_check(result.certificate)
    assert report.ok and not any("kept rules" in v for v in report.verified)


# -- refusals -------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "scheme, n, kwargs, fragment",
    [
        ("loop", 3, {"goal": "shape"}, "Constraint 6.2 cannot hold at valence 3"),
        ("loop", 5, {"goal": "round"}, "unknown goal 'round'"),
        ("loop", 5, {}, "give a goal"),
        ("loop", 5, {"goal": "flat", "settings": ["2:1/8=0"]}, "not both"),
        ("loop", 5, {"settings": ["1:3/8+cos(2*pi/5)/4=1/3"]}, "which tuning keeps"),
        ("loop", 5, {"settings": ["2:1/8=1/2"]}, "refused: the tuned rules' spectrum is refuted"),
        ("loop", 5, {"settings": ["2:1/7=1/16"]}, "1/7 is not an eigenvalue of block 2"),
        ("loop", 5, {"settings": ["9:1/8=0"]}, "block 9 is not a block at n = 5"),
        ("loop", 5, {"settings": ["2:~0.1=0"]}, "eigenvalues of block 2 lie within"),
        ("loop", 5, {"settings": ["two:1/8=0"]}, "is not a replacement"),
        ("catmull-clark", 5, {"settings": ["2:1/8=lambda^2"]}, "lambda^2 is not in Q(zeta_5)"),
        ("loop", 5, {"goal": "flat", "name": "bad name"}, "is not a scheme name"),
    ],
)
def test_what_cannot_be_tuned_is_refused_with_the_reason(scheme: str, n: int, kwargs: dict, fragment: str) -> None:
    with pytest.raises(RigsubError, match=None) as err:
        rigsub.tune(scheme, n, **kwargs)
    assert fragment in str(err.value) and "\n" not in str(err.value)


def test_a_tuned_file_holds_its_valence_only() -> None:
    scheme = rigsub.tune("loop", 5, goal="shape").scheme
    with pytest.raises(RigsubError, match="holds rules at valence 5 only"):
        rigsub.spectrum(scheme, 6)
    with pytest.raises(RigsubError, match="tuned already"):
        rigsub.tune(scheme, 5, goal="flat")


# -- the command ----------------------------------------------------------------------------------------------------


def test_tune_command_writes_the_file_and_reports(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out_file = tmp_path / "loop-shape-n5.toml"
    assert main(["tune", "loop", "--valence", "5", "--goal", "shape", "--out", str(out_file)]) == 0
    out = capsys.readouterr().out
    for fragment in ("0.172746 -> lambda^2", "Changed stencils", "negative", "6.2 holds", f"wrote {out_file}"):
        assert fragment in out
    assert main(["shape", str(out_file), "--valence", "5", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["constraint_6_2"] is True
    assert main(["tune", "loop", "-n", "5", "--set", "2:1/8=1/16", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["goal"] == "set" and data["blocks"][0]["replaced"] == ["1/8 -> 1/16"] and data["file"] is None
    assert data["text"].startswith('name = "loop-tuned-n5"')
    assert main(["tune", "loop", "-n", "3..5", "--goal", "flat"]) == 2
    assert "one valence at a time" in capsys.readouterr().err
    assert main(["tune", "loop", "-n", "3", "--goal", "shape"]) == 2
    assert "cannot hold at valence 3" in capsys.readouterr().err
    assert main(["tune", "loop", "-n", "5", "--goal", "shape", "--out", str(tmp_path)]) == 2


# -- every goal for Loop and Catmull-Clark, n = 3..12 ----------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("goal", ["flat", "bounded", "shape"])
@pytest.mark.parametrize("name", ["loop", "catmull-clark"])
def test_every_goal_for_valences_3_to_12_is_reached_and_certified(name: str, goal: str) -> None:
    """For every valence: shape on the tuned file shows the goal (flat: mu < lambda^2; bounded: Constraint 6.1 with
    bounded curvature; shape: Constraints 6.1 and 6.2; refused at n = 3, where 6.2 cannot hold), lambda kept
    exactly, and the tuned file certifies C1 with the base's map, which the checker re-derives."""
    for n in range(3, 13):
        if goal == "shape" and n == 3:
            with pytest.raises(RigsubError, match="cannot hold at valence 3"):
                rigsub.tune(name, n, goal=goal)
            continue
        r = rigsub.tune(name, n, goal=goal)
        shape = rigsub.shape(r.scheme, n)
        f = shape.shape
        assert f is not None, (n, shape.reason)
        if goal == "flat":
            assert shape.spectrum.curvature == "flat" and not f.constraint_6_1, n
        elif goal == "bounded":
            assert shape.spectrum.curvature == "bounded" and f.constraint_6_1, n
        else:
            assert f.constraint_6_1 and f.constraint_6_2 and f.shapes.value == "convex-and-saddle", n
        base = rigsub.spectrum(name, n)
        assert shape.spectrum.lambda_ball.overlaps(base.lambda_ball)
        result = rigsub.certify(r.scheme, n)
        assert result.verdict == "certified", (n, result.reason)
        assert result.certificate is not None and result.certificate["eigenvector"]["kept"] is True
        assert api_check(result.certificate).ok, n


# -- the scheme-file keys valence and [keeps] -----------------------------------------------------------------------

BASE_FILE = """name = "t"
lattice = "triangle"
refinement = "primal"
TOP
[regular]
vertex = { center = "5/8", edge = "1/16" }
edge = { endpoint = "3/8", wing = "1/8" }
[extraordinary.vertex]
center = "1/2"
edge = "1/(2*n)"
"""


@pytest.mark.parametrize(
    "extra, fragment",
    [
        ("valence = 2\n", "valence: '2' is not a valence (accepted: an integer 3..100000)"),
        ("valence = 5.0\n", "valence: 5.0 is a TOML float"),
        ('valence = "five"\n', "valence: 'five' is not a valence"),
        ('[keeps]\n[keeps.vertex]\ncenter = "1/2"\n', "keeps: 'name' is missing"),
        ('[keeps]\nname = "b"\nface = {}\n', "keeps: unknown key 'face'"),
        ('[keeps]\nname = "b"\n', "keeps.vertex is missing"),
        ('[keeps]\nname = "b"\n[keeps.vertex]\ncenter = "1/2"\nedge = "1/n"\n', "keeps.vertex: the weights sum to"),
        ('[keeps]\nname = "b"\n[[keeps.rows]]\npoint = "9, 9"\nweights = { center = "1" }\n', "keeps.rows[0].point"),
    ],
)
def test_malformed_valence_and_keeps_are_one_line_errors(extra: str, fragment: str) -> None:
    text = BASE_FILE.replace("TOP", extra) if extra.startswith("valence") else BASE_FILE.replace("TOP", "") + extra
    with pytest.raises(RigsubError) as err:
        rigsub.load_scheme(text)
    assert fragment in str(err.value) and "\n" not in str(err.value), str(err.value)


def test_valence_and_keeps_round_trip_in_canonical_form() -> None:
    keeps = '[keeps]\nname = "loopish"\n[keeps.vertex]\ncenter = "5/8"\nedge = "3/(8*n)"\n'
    text = BASE_FILE.replace("TOP", "valence = 5") + keeps
    scheme = rigsub.load_scheme(text)
    assert scheme.valences == (5,) and rigsub.load_scheme(scheme.source).source == scheme.source
    rules = scheme.rules(5)
    assert rules.keeps is not None and rules.keeps.name == "loopish"
    assert rules.keeps.stated_rows()[(-1, 0, 0)][(-1, 0, 0)] == fmpq(5, 8)
    with pytest.raises(RigsubError, match="holds rules at valence 5 only, not at 4"):
        scheme.rules(4)


def test_the_simplest_rational_between_two_bounds_against_brute_force() -> None:
    """simplest_between gives a rational of least denominator in [a, b] (a search over denominators)."""
    rng = random.Random(13)
    for _ in range(300):
        a, b = sorted(fmpq(rng.randint(1, 10**6), rng.randint(1, 10**6)) for _ in range(2))
        if a == b:
            continue
        found = simplest_between(a, b)
        assert a <= found <= b
        q = 1
        while not any(a <= fmpq(p, q) <= b for p in range(int(a * q), int(b * q) + 2)):
            q += 1
        assert found.q == q, (a, b, found)
