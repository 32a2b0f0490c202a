"""Certified spectra contain the closed forms of the papers, evaluated independently with mpmath."""

from __future__ import annotations

import mpmath
import pytest

from rigsub import spectrum
from tests.conftest import assert_block_spectrum, cos2pi, in_interval

VALENCES = list(range(3, 61))


def loop_alpha_mp(n: int) -> mpmath.mpf:
    return mpmath.mpf(3) / 8 + (mpmath.mpf(3) / 8 + cos2pi(1, n) / 4) ** 2


@pytest.mark.parametrize("n", VALENCES)
def test_loop_spectrum_closed_form(n: int) -> None:
    # umlauf2000 §5: 1, alpha - 3/8, 3/8 + cos(2 pi j/n)/4 (j = 1..n-1), 1/8 and 1/16 n-fold, zeros
    data = spectrum("loop", n).to_json(full=True)
    listing = data["eigenvalues"]
    assert data["matrix_size"] == 6 * n + 1 == sum(e["multiplicity"] for e in listing)
    eighth, sixteenth = mpmath.mpf(1) / 8, mpmath.mpf(1) / 16
    assert_block_spectrum(
        listing, 0, [(1, 1), (loop_alpha_mp(n) - mpmath.mpf(3) / 8, 1), (eighth, 1), (sixteenth, 1), (0, 3)]
    )
    for j in range(1, n):
        assert_block_spectrum(
            listing, j, [(mpmath.mpf(3) / 8 + cos2pi(j, n) / 4, 1), (eighth, 1), (sixteenth, 1), (0, 3)]
        )
    assert in_interval(mpmath.mpf(3) / 8 + cos2pi(1, n) / 4, data["lambda"])
    assert data["verdict"] == "certified" and data["lambda_blocks"] == [1, n - 1]


@pytest.mark.parametrize("n", VALENCES)
def test_midpoint_spectrum_closed_form(n: int) -> None:
    # umlauf2003 §3: 1 and 5/18 simple, 1/9 and 1/18 n-fold, (7 + 4 cos(2 pi i/n))/18, zeros
    data = spectrum("midpoint", n).to_json(full=True)
    listing = data["eigenvalues"]
    ninth, eighteenth = mpmath.mpf(1) / 9, mpmath.mpf(1) / 18
    assert_block_spectrum(listing, 0, [(1, 1), (mpmath.mpf(5) / 18, 1), (ninth, 1), (eighteenth, 1), (0, 3)])
    for i in range(1, n):
        assert_block_spectrum(listing, i, [((7 + 4 * cos2pi(i, n)) / 18, 1), (ninth, 1), (eighteenth, 1), (0, 3)])
    if n >= 4:
        assert data["verdict"] == "certified"
        assert in_interval((7 + 4 * cos2pi(1, n)) / 18, data["lambda"])


def catmull_clark_lambda(n: int) -> mpmath.mpf:
    c = cos2pi(1, n)
    return (5 + c + mpmath.cos(mpmath.pi / n) * mpmath.sqrt(2 * (9 + c))) / 16


@pytest.mark.parametrize("n", VALENCES)
def test_catmull_clark_subdominant_closed_form(n: int) -> None:
    data = spectrum("catmull-clark", n).to_json()
    assert data["verdict"] == "certified"
    assert data["matrix_size"] == 12 * n + 1
    assert in_interval(catmull_clark_lambda(n), data["lambda"])
    assert data["lambda_blocks"] == [1, n - 1]


@pytest.mark.parametrize("name", ["loop", "loop-warren", "catmull-clark", "midpoint"])
def test_enclosures_are_tight_at_default_precision(name: str) -> None:
    for n in (4, 7, 13, 40):
        data = spectrum(name, n).to_json(full=True)
        for key in ("lambda", "mu"):
            assert mpmath.mpf(data[key]["rad"]) < mpmath.mpf("1e-25")
        for e in data["eigenvalues"]:
            assert mpmath.mpf(e["re"]["rad"]) < mpmath.mpf("1e-25")
            assert mpmath.mpf(e["im"]["rad"]) < mpmath.mpf("1e-25")


def test_loop_warren_closed_form() -> None:
    # Warren: beta = 3/(8n) -> alpha - 3/8 = 5/8 - 3/8 = 1/4 for n > 3; alpha(3) = 7/16
    for n in (3, 4, 5, 9, 30):
        data = spectrum("loop-warren", n).to_json(full=True)
        centre = mpmath.mpf(7) / 16 - mpmath.mpf(3) / 8 if n == 3 else mpmath.mpf(1) / 4
        assert any(e["block"] == 0 and in_interval(centre, e["re"]) for e in data["eigenvalues"])


def test_curvature_classes_and_p_star() -> None:
    # Loop's original alpha makes block 0 give exactly lambda^2 (umlauf2000 §5): bounded where it is mu
    assert spectrum("loop", 5).curvature == "bounded"
    assert spectrum("loop", 6).curvature == "bounded"
    r = spectrum("loop", 7)
    assert r.curvature == "divergent"
    lam = mpmath.mpf(3) / 8 + cos2pi(1, 7) / 4
    mu = mpmath.mpf(3) / 8 + cos2pi(2, 7) / 4
    p_star = 2 * mpmath.log(lam) / (2 * mpmath.log(lam) - mpmath.log(mu))
    assert in_interval(p_star, r.to_json()["p_star"])
    assert in_interval(mu, r.to_json()["mu"]) and r.mu_blocks == (2, 5)
    # reif-schroeder2001: p* > 2 always, tending to 2 as n grows
    assert 2 < float(spectrum("loop", 60).p_star.mid()) < 2.2  # type: ignore[union-attr]
    assert spectrum("catmull-clark", 3).curvature == "flat"
    assert spectrum("catmull-clark", 4).curvature == "bounded"
