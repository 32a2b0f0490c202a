"""Certified spectra of boundary rules against BGZ's closed forms (mpmath, 60 digits) and the dominant pair."""

from __future__ import annotations

from typing import Any

import mpmath
import pytest
from flint import fmpq

from rigsub.analysis.boundary.spectrum import (
    CERTIFIED,
    DISTINCT,
    EQUAL,
    INCONCLUSIVE,
    REFUTED,
    PartEigenvalue,
    SpectralResult,
    analyse_spectrum,
)
from rigsub.kernel.balls import ball_to_json
from rigsub.kernel.vocabulary import Part
from rigsub.schemes.boundary import boundary_rules
from rigsub.subdivision.boundary.matrix import build_matrix
from rigsub.subdivision.symmetry.reflection import ReflectionSymmetry
from tests.conftest import in_interval, merge_expected

mp = mpmath.mpf


def spectrum(kind: str, k: int, params: dict[str, str] | None = None) -> SpectralResult:
    return analyse_spectrum(ReflectionSymmetry(build_matrix(boundary_rules(kind, k, params))))


_BALLS: dict[PartEigenvalue, tuple[dict, dict]] = {}


def contains(entry: PartEigenvalue, value: Any) -> bool:
    """Is the mpmath value (60 digits) in the certified ball?"""
    key = entry
    if key not in _BALLS:
        ball = entry.value.ball
        _BALLS[key] = (ball_to_json(ball.real, 50), ball_to_json(ball.imag, 50))
    re, im = _BALLS[key]
    return in_interval(mpmath.re(value), re) and in_interval(mpmath.im(value), im)


def count_at(result: SpectralResult, value: Any) -> int:
    return sum(e.multiplicity for e in result.eigenvalues if contains(e, value))


def assert_contains_all(result: SpectralResult, expected: list[tuple[Any, int]], exact_counts: bool = True) -> None:
    for value, multiplicity in merge_expected(expected):
        found = count_at(result, value)
        if exact_counts:
            assert found == multiplicity, (value, multiplicity, found)
        else:
            assert found >= multiplicity, (value, multiplicity, found)


def loop_closed_form(k: int, alpha: Any, beta: Any, gamma: Any, delta: Any, s: Any = 0) -> list[tuple[Any, int]]:
    # BGZ §5.1: 1, beta, beta - 2 alpha, 1/8 (k + 2 times), 1/16 (k - 1 times), 2 delta cos(j theta_k) + gamma;
    # the tension (5.2) multiplies every eigenvalue of the 1-ring block other than 1 and beta by 1 - s
    theta = mpmath.pi / k
    values = [(mp(1), 1), (beta, 1), (beta - 2 * alpha, 1), (mp(1) / 8, k + 2), (mp(1) / 16, k - 1)]
    values += [((1 - s) * (2 * delta * mpmath.cos(j * theta) + gamma), 1) for j in range(1, k)]
    return values


def cc_blocks(k: int, gamma: Any, d1: Any, d2: Any, e1: Any, e2: Any, s: Any = 0) -> list[tuple[Any, int]]:
    # BGZ §5.2: the eigenvalues of B(i) = [[gamma + 2 d1 cos(i pi/k), d2 (1 + cos(i pi/k))], [2 eta2, eta1]]
    out = []
    for i in range(1, k):
        c = mpmath.cos(i * mpmath.pi / k)
        a, b, cc, d = gamma + 2 * d1 * c, d2 * (1 + c), 2 * e2, e1
        tr, det = a + d, a * d - b * cc
        root = mpmath.sqrt(mpmath.mpc(tr * tr - 4 * det))
        out += [((1 - s) * (tr + root) / 2, 1), ((1 - s) * (tr - root) / 2, 1)]
    return out


@pytest.mark.parametrize("k", range(1, 41))
def test_loop_prop_5_1_closed_forms(k: int) -> None:
    result = spectrum("loop-boundary", k)
    gamma = mp(1) / 2 - mpmath.cos(mpmath.pi / k) / 4
    assert_contains_all(result, loop_closed_form(k, mp(1) / 8, mp(1) / 2, gamma, mp(1) / 8))
    assert sum(e.multiplicity for e in result.eigenvalues) == 3 * k + 3


@pytest.mark.parametrize("k", [2, 3, 5, 9, 16])
@pytest.mark.parametrize("params", [{"beta": "5/8", "gamma": "3/8"}, {"gamma": "3/8"}, {"gamma": "1/4"}])
def test_loop_other_rules_closed_forms(k: int, params: dict[str, str]) -> None:
    result = spectrum("loop-boundary", k, params)
    beta = mpmath.mpf(mpmath.fraction(*map(int, params.get("beta", "1/2").split("/"))))
    gamma = mpmath.mpf(mpmath.fraction(*map(int, params["gamma"].split("/"))))
    assert_contains_all(result, loop_closed_form(k, mp(1) / 8, beta, gamma, mp(1) / 8))


@pytest.mark.parametrize("k", [2, 3, 4, 6])
@pytest.mark.parametrize("theta", ["1/2", "3/2"])
def test_loop_corner_with_tension_closed_forms(k: int, theta: str) -> None:
    result = spectrum("loop-corner", k, {"theta": theta, "s": "1/3"})
    t = mpmath.mpf(mpmath.fraction(*map(int, theta.split("/"))))
    gamma = mp(1) / 2 - mpmath.cos(mpmath.pi * t / k) / 4
    assert_contains_all(result, loop_closed_form(k, mp(0), mp(1) / 2, gamma, mp(1) / 8, mp(1) / 3))


def _cc_check(result: SpectralResult, k: int, known: list[tuple[Any, int]]) -> None:
    eighth = mp(1) / 8
    assert_contains_all(result, [(v, m) for v, m in known if abs(v) > eighth + mp(10) ** -40])
    assert_contains_all(result, [(v, m) for v, m in known if abs(v) <= eighth + mp(10) ** -40], exact_counts=False)
    large = sum(m for v, m in known if abs(v) > eighth + mp(10) ** -40)
    above = sum(e.multiplicity for e in result.eigenvalues if not abs(e.value.ball) <= eighth)
    assert above == large  # the other 3k - 1 eigenvalues (of A22) have modulus <= 1/8 (BGZ §5.2)
    assert sum(e.multiplicity for e in result.eigenvalues) == 6 * k + 3


@pytest.mark.parametrize("k", range(1, 21))
def test_catmull_clark_defaults_closed_forms(k: int) -> None:
    result = spectrum("catmull-clark-boundary", k)
    gamma = mp(3) / 8 - mpmath.cos(mpmath.pi / k) / 4
    q = mp(1) / 4
    known = [(mp(1), 1), (mp(1) / 2, 1), (mp(1) / 4, 1), (q, 1), (mp(1) / 8, 2), (mp(1) / 64, k)]
    known += cc_blocks(k, gamma, mp(1) / 16, mp(1) / 16, q, q)
    _cc_check(result, k, known)


@pytest.mark.slow
@pytest.mark.parametrize("k", range(21, 41))
def test_catmull_clark_defaults_closed_forms_large(k: int) -> None:
    test_catmull_clark_defaults_closed_forms(k)


@pytest.mark.parametrize("k", [2, 3, 5])
def test_catmull_clark_generic_parameters_closed_forms(k: int) -> None:
    params = {
        "alpha": "1/9",
        "beta": "4/7",
        "gamma": "1/3",
        "delta1": "1/13",
        "delta2": "1/19",
        "eta1": "1/5",
        "eta2": "2/7",
    }
    result = spectrum("catmull-clark-boundary", k, params)
    f = mpmath.fraction
    known = [(mp(1), 1), (f(4, 7), 1), (f(4, 7) - 2 * f(1, 9), 1), (f(1, 5), 1), (mp(1) / 8, 2), (mp(1) / 64, k)]
    known += cc_blocks(k, f(1, 3), f(1, 13), f(1, 19), f(1, 5), f(2, 7))
    _cc_check(result, k, [(mpmath.mpf(v), m) if not isinstance(v, mpmath.mpc) else (v, m) for v, m in known])


@pytest.mark.parametrize("k", [2, 3, 4])
def test_catmull_clark_corner_tension_scales_the_ring_block(k: int) -> None:
    result = spectrum("catmull-clark-corner", k, {"theta": "3/2", "s": "1/2"})
    gamma = mp(3) / 8 - mpmath.cos(3 * mpmath.pi / (2 * k)) / 4
    half = mp(1) / 2
    known = [(mp(1), 1), (half, 2), (half * mp(1) / 4, 1), (mp(1) / 8, 2), (mp(1) / 64, k)]
    known += cc_blocks(k, gamma, mp(1) / 16, mp(1) / 16, mp(1) / 4, mp(1) / 4, half)
    _cc_check(result, k, known)


@pytest.mark.parametrize("k", range(2, 21))
def test_prop_5_1_dominant_pair_is_an_exact_double_one_half(k: int) -> None:
    result = spectrum("loop-boundary", k)
    assert result.verdict == CERTIFIED and result.pair is not None
    pair = result.pair
    assert pair.kind == EQUAL
    assert (
        pair.a.part == Part.ANTISYMMETRIC and pair.c.part == Part.SYMMETRIC
    )  # beta from A00 (antisymmetric), lambda_1 (j = 1, symmetric)
    assert pair.a.value.field_value() == fmpq(1, 2) and pair.c.value.field_value() == fmpq(1, 2)
    assert pair.bound < 0.5
    expected_next = max(mp(1) / 4, mpmath.cos(2 * mpmath.pi / k) / 4 + mp(1) / 2 - mpmath.cos(mpmath.pi / k) / 4)
    assert in_interval(expected_next, ball_to_json(pair.bound)) or expected_next <= mp(pair.bound.upper().str(30))


def test_k1_dominant_pair_is_beta_and_beta_minus_2alpha() -> None:
    # BGZ §5.1 "Case k = 1. The subdominant eigenvalues are 1/2 and 1/4."
    result = spectrum("loop-boundary", 1)
    assert result.pair is not None and result.pair.kind == DISTINCT
    assert result.pair.a.value.field_value() == fmpq(1, 2) and result.pair.c.value.field_value() == fmpq(1, 4)
    assert (result.pair.a.part, result.pair.c.part) == (Part.ANTISYMMETRIC, Part.SYMMETRIC)


@pytest.mark.parametrize("k", [2, 3, 5, 10])
def test_catmull_clark_defaults_have_the_double_one_half(k: int) -> None:
    # B(1) has the eigenvalue 1/2 exactly for gamma = 3/8 - cos(theta_k)/4 (BGZ §5.2): det(B(1) - 1/2) = 0
    result = spectrum("catmull-clark-boundary", k)
    assert result.pair is not None and result.pair.kind == EQUAL
    assert result.pair.c.value.field_value() == fmpq(1, 2)


def test_negative_control_exact_tie_at_lambda_c() -> None:
    # k = 2, gamma = 1/4: lambda_1 = gamma = 1/4 = beta - 2 alpha, both symmetric, semisimple: no dominant pair.
    # (BGZ §5.1 remarks that gamma = 1/4 "also results in a C1 surface" for k = 2; the sufficient condition fails.)
    result = spectrum("loop-boundary", 2, {"gamma": "1/4"})
    assert result.verdict == REFUTED and "exact tie" in result.reason
    assert result.witness["tie"] == ["1/4"] and result.witness["parts"] == [Part.SYMMETRIC]
    assert result.witness["multiplicities"] == [2]


def test_negative_control_beta_jordan_block() -> None:
    # k = 4, gamma = 1/2: lambda_2 = 2 delta cos(pi/2) + gamma = 1/2 = beta in the antisymmetric part; A10 u is not
    # orthogonal to v_2, so beta is defective (a Jordan block of size 2). Checked here by exact ranks, independently.
    result = spectrum("loop-boundary", 4, {"gamma": "1/2"})
    assert result.verdict == INCONCLUSIVE and "Jordan" in result.reason
    [entry] = result.witness["jordan"]
    assert entry["part"] == Part.ANTISYMMETRIC and entry["multiplicity"] == 2 and entry["defective"] is True
    anti = ReflectionSymmetry(build_matrix(boundary_rules("loop-boundary", 4, {"gamma": "1/2"}))).exact_block(1)
    shifted = anti.shifted(fmpq(1, 2))
    assert anti.size - shifted.rank() == 1  # geometric multiplicity 1 < algebraic multiplicity 2
    assert (shifted @ shifted).rank() == shifted.rank() - 1


def test_negative_control_dominant_pair_in_one_part() -> None:
    # alpha = -1/8, gamma = 1/2, k = 3: beta - 2 alpha = 3/4 and lambda_1 = 5/8 are both symmetric
    result = spectrum("loop-boundary", 3, {"alpha": "-1/8", "gamma": "1/2"})
    assert (
        result.verdict == REFUTED
        and "symmetric" in result.reason
        and result.witness["parts"] == [Part.SYMMETRIC, Part.SYMMETRIC]
    )


def test_negative_controls_convergence_and_realness() -> None:
    assert spectrum("loop-boundary", 3, {"beta": "3/2"}).verdict == REFUTED  # modulus > 1
    one = spectrum("loop-corner", 3, {"beta": "1"})
    assert one.verdict == REFUTED and one.witness["one_multiplicity"] >= 2
    minus_one = spectrum("loop-boundary", 3, {"beta": "-3/4"})  # beta - 2 alpha = -1 exactly
    assert minus_one.verdict == REFUTED and "modulus 1 exactly" in minus_one.reason
    negative = spectrum("loop-boundary", 3, {"beta": "-1/2"})  # beta - 2 alpha = -3/4 leads
    assert negative.verdict == REFUTED and "negative" in negative.reason and negative.witness["eigenvalue"] == "-3/4"


def test_concave_corner_without_tension_has_beta_below_lambda_1() -> None:
    # BGZ §5.1: beta double and subdominant iff gamma < beta - 2 delta cos(theta_k) (convexity condition)
    for k in (2, 3, 5):
        result = spectrum("loop-corner", k, {"theta": "3/2"})
        assert result.verdict == REFUTED and result.witness["tie"] == ["1/2", "1/2"]
        assert spectrum("loop-corner", k, {"theta": "3/2", "s": "1/2"}).verdict == CERTIFIED
