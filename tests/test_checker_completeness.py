"""The checker accepts genuine certificates (issue 9 §3): near-ties decided by escalating precision, the refutations
the producer records, and every shipped scheme over a range of valences, methods and parameters."""

from __future__ import annotations

import mpmath
import pytest

from rigsub import certify
from rigsub.check import check_certificate
from tests.conftest import in_interval
from tests.forging import accepted, genuine, producer_verdict

SCHEMES = ("loop", "loop-warren", "catmull-clark", "doo-sabin", "midpoint")
METHODS = ("auto", "all", "bezier", "winding", "cones")


def test_a_truly_flat_loop_with_mu_a_hair_below_lambda_squared_checks() -> None:
    """Loop alpha = 0.515624999999 at n = 4: lambda = 3/8, mu = 9/64 - 10^-12 < lambda^2 (flat)."""
    data = genuine("loop", 4, alpha="0.515624999999")
    report = accepted(data, "certified")
    spectrum = data["spectrum"]
    assert spectrum["curvature"] == "flat" and spectrum["p_star"] == "inf"
    assert in_interval(mpmath.mpf(3) / 8, spectrum["lambda"])
    assert in_interval(mpmath.mpf(9) / 64 - mpmath.mpf(10) ** -12, spectrum["mu"])
    assert not in_interval(mpmath.mpf(9) / 64, spectrum["mu"])
    assert report.precision is not None


def test_tuned_lambda_a_hair_above_3_8_checks() -> None:
    """Tuned Loop n = 4, lambda = 3/8 replaced by 3/8 + 2^-60 (so mu = lambda^2 - a hair): its certificate checks."""
    data = genuine("loop-3/8-to-3/8+2^-60", 4)
    accepted(data, producer_verdict("loop-3/8-to-3/8+2^-60", 4))
    lam = mpmath.mpf(3) / 8 + mpmath.mpf(2) ** -60
    assert in_interval(lam, data["spectrum"]["lambda"])
    assert not in_interval(mpmath.mpf(3) / 8, data["spectrum"]["lambda"])


def test_a_tuned_double_lambda_is_refuted_and_its_certificate_checks() -> None:
    """Tuned Loop n = 4, block-1 eigenvalue 1/8 -> 3/8: lambda = 3/8 is double in block 1 (condition 'double')."""
    data = genuine("loop-1/8-to-3/8", 4)
    assert data["claim"]["verdict"] == "refuted"
    accepted(data, "refuted")
    refutation = data["spectrum"]["refutation"]
    assert refutation["condition"] == "double"
    assert all(w["block"] == 1 for w in refutation["witnesses"])


def test_balls_cached_at_one_precision_do_not_serve_another() -> None:
    """A certificate recorded at 512 bits checks after certificates checked at the default precision (the checker's
    cached Bernstein matrices are per precision: a tighter certificate needs tighter matrices)."""
    for name in ("catmull-clark", "loop"):
        accepted(genuine(name, 4), "certified")
    for name in ("catmull-clark", "loop"):
        data = certify(name, 4, prec=512).certificate
        assert data is not None and data["precision"] == 512
        accepted(data, "certified")


# -- every genuine certificate checks ---------------------------------------------------------------------------------


def check_range(name: str, valences: range, method: str, **params: str) -> None:
    for n in valences:
        report = check_certificate(genuine(name, n, method, **params))
        assert report.ok, (name, n, method, params, report.reasons)
        assert report.verdict == producer_verdict(name, n, method, **params), (name, n, method, params)


@pytest.mark.parametrize("method", ["auto", "all"])
@pytest.mark.parametrize("name", SCHEMES)
def test_every_shipped_scheme_checks_for_valences_3_to_12(name: str, method: str) -> None:
    check_range(name, range(3, 13), method)


@pytest.mark.parametrize("method", ["bezier", "winding", "cones"])
@pytest.mark.parametrize("name", SCHEMES)
def test_every_shipped_scheme_checks_with_each_method(name: str, method: str) -> None:
    low = 4 if method == "bezier" and name in ("loop", "loop-warren") else 3  # n = 3 below: slow, see the slow test
    check_range(name, range(low, 7), method)


@pytest.mark.parametrize(
    ("name", "params"),
    [
        ("loop", {"alpha": "3/8"}),
        ("loop", {"alpha": "1/2"}),
        ("loop", {"alpha": "0.515624999999"}),
        ("doo-sabin", {"lambda": "9/10"}),
        ("doo-sabin", {"lambda": "1/4"}),
        ("doo-sabin", {"lambda": "19/20"}),
    ],
)
def test_shipped_schemes_check_with_parameters(name: str, params: dict[str, str]) -> None:
    check_range(name, range(3, 9), "auto", **params)


TUNED_CASES = [
    *(("loop-1/8-to-1/10", n) for n in range(3, 9)),
    *(("loop-1/8-to-3/8", n) for n in range(3, 9)),
    *(("loop-1/8-to-7/10", n) for n in (3, 6)),
    ("loop-3/8-to-3/8+2^-60", 4),
    *(("loop-1/16-to-1/2-2^-60", n) for n in (3, 6, 8)),
    *(("catmull-clark-swap", n) for n in (3, 5, 6)),
]


@pytest.mark.parametrize(("name", "n"), TUNED_CASES)
def test_tuned_schemes_check(name: str, n: int) -> None:
    accepted(genuine(name, n), producer_verdict(name, n))


@pytest.mark.slow
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", SCHEMES)
def test_every_shipped_scheme_and_method_checks_for_valences_3_to_24(name: str, method: str) -> None:
    for n in range(3, 25):
        result = certify(name, n, method=method)  # not kept: these are many
        assert result.certificate is not None
        report = check_certificate(result.certificate)
        assert report.ok and report.verdict == result.verdict, (name, n, method, report.reasons)


@pytest.mark.slow
@pytest.mark.parametrize("name", SCHEMES)
def test_large_valences_check(name: str) -> None:
    for n in range(40, 201, 40):
        result = certify(name, n)
        assert result.certificate is not None
        report = check_certificate(result.certificate)
        assert report.ok and report.verdict == result.verdict, (name, n, report.reasons)
