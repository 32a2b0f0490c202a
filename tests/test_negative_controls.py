"""Schemes, parameters and valences known to fail must never be certified; the violated condition is named."""

from __future__ import annotations

import mpmath
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rigsub import spectrum
from tests.conftest import cos2pi


def test_midpoint_valence_3_has_a_triple_subdominant_eigenvalue() -> None:
    r = spectrum("midpoint", 3)
    assert r.verdict == "refuted"
    assert "5/18" in r.reason and "multiplicity 3" in r.reason
    assert {c.name: c.truth.value for c in r.conditions}["double"] == "false"


def upper_bound(n: int) -> mpmath.mpf:
    """umlauf2000 (5.1): alpha < (3 + cos(2 pi/n))/4."""
    return (3 + cos2pi(1, n)) / 4


def lower_bound(n: int) -> mpmath.mpf:
    """umlauf2000 (5.1): alpha > -cos(2 pi/n)/4."""
    return -cos2pi(1, n) / 4


@pytest.mark.parametrize("n", [3, 4, 5, 7, 10, 25])
def test_loop_alpha_outside_the_interval_is_refuted(n: int) -> None:
    above = mpmath.floor(upper_bound(n) * 1000 + 1) / 1000
    below = mpmath.ceil(lower_bound(n) * 1000 - 1) / 1000
    for alpha in (above, below):
        r = spectrum("loop", n, alpha=f"{int(alpha * 1000)}/1000")
        assert r.verdict == "refuted", r.reason
        assert "block 0" in r.reason
        failed = [c.name for c in r.conditions if c.truth.value == "false"]
        assert failed == ["blocks"], r.conditions


@pytest.mark.parametrize(
    ("n", "alpha", "condition"),
    [(3, "1/8", "gap"), (4, "3/4", "double"), (6, "-1/8", "gap"), (5, "3", "dominant"), (8, "-2", "dominant")],
)
def test_loop_alpha_on_the_boundary_or_far_out(n: int, alpha: str, condition: str) -> None:
    # on the boundary of (5.1) |alpha - 3/8| = lambda exactly (alpha - 3/8 = lambda: "double"; = -lambda: "gap")
    r = spectrum("loop", n, alpha=alpha)
    assert r.verdict == "refuted"
    assert [c.name for c in r.conditions if c.truth.value == "false"] == [condition]


@settings(max_examples=40, deadline=None)
@given(
    n=st.integers(3, 16), digits=st.integers(3, 14), offset=st.integers(-3, 3), side=st.sampled_from(["upper", "lower"])
)
def test_random_alpha_near_the_boundary(n: int, digits: int, offset: int, side: str) -> None:
    bound = upper_bound(n) if side == "upper" else lower_bound(n)
    scale = 10**digits
    numerator = int(mpmath.floor(bound * scale)) + offset
    alpha = mpmath.mpf(numerator) / scale
    margin = mpmath.mpf(10) ** -40  # the bounds are rational for n = 3, 4, 6: equality is "outside"
    inside = lower_bound(n) + margin < alpha < upper_bound(n) - margin
    r = spectrum("loop", n, alpha=f"{numerator}/{scale}")
    assert r.verdict == ("certified" if inside else "refuted"), (n, numerator, scale, r.reason)


def test_catmull_clark_bad_weights_are_refuted() -> None:
    assert spectrum("catmull-clark", 5, beta="1/2").verdict == "refuted"
    r = spectrum("catmull-clark", 6, beta="0", gamma="0")  # the centre never moves: eigenvalue 1 twice
    assert r.verdict == "refuted"


@pytest.mark.parametrize(("mu", "condition"), [("1/2", "double"), ("3/5", "blocks")])
def test_a_refutation_with_many_witnesses_writes_a_certificate_the_checker_reads(mu: str, condition: str) -> None:
    """Doo–Sabin with mu >= lambda = 1/2 at n = 50: blocks 2..25 all break the condition (24 eigenvalues show it);
    the certificate records MAX_WITNESSES of them (before, all of them, which the checker refused as malformed)."""
    from rigsub import certify, check
    from rigsub.kernel.limits import MAX_WITNESSES

    result = certify("doo-sabin", 50, mu=mu)
    assert result.verdict == "refuted" and result.certificate is not None
    refutation = result.certificate["spectrum"]["refutation"]
    assert refutation["condition"] == condition and len(refutation["witnesses"]) == MAX_WITNESSES
    report = check(result.certificate)
    assert report.ok and report.verdict == "refuted"
