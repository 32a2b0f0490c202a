"""The producer writes a boundary certificate only where its checker can re-verify it: the checker's exact
characteristic polynomials of the reflection parts must stay within MAX_EXACT_WORK (kernel.limits.exact_work, the
one formula both sides use); beyond, the verdict is inconclusive at once. Found by a new-user trial: `certify
loop-boundary -n 200` wrote a certified certificate that `rigsub check` failed ("not decided")."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rigsub.analysis.boundary.certify import _beyond_the_checker, analyse
from rigsub.check import check_certificate
from rigsub.cli import main
from rigsub.schemes.boundary import boundary_rules
from rigsub.subdivision.boundary.matrix import NEIGHBOURHOOD, build_matrix
from rigsub.subdivision.symmetry.reflection import ReflectionSymmetry


def beyond(family: str, k: int) -> str | None:
    return _beyond_the_checker(ReflectionSymmetry(build_matrix(boundary_rules(family, k, None), NEIGHBOURHOOD)))


@pytest.mark.parametrize(
    ("family", "last", "first_refused", "size", "order"),
    [
        ("loop-boundary", 66, 67, 33, 134),  # phi(134) = 66: 33^4 * 66 * height units > 1e9
        ("catmull-clark-boundary", 36, 37, 37, 74),
        ("loop-corner", 60, 61, 30, 244),
        ("catmull-clark-corner", 33, 34, 34, 136),
    ],
)
def test_the_last_checkable_k_and_the_first_refused(
    family: str, last: int, first_refused: int, size: int, order: int
) -> None:
    assert beyond(family, last) is None
    reason = beyond(family, first_refused)
    assert reason is not None
    assert f"{size} x {size} part in Q(zeta_{order})" in reason
    assert "beyond its bound on exact work (1e+09)" in reason


def test_a_large_k_is_inconclusive_at_once_and_its_certificate_checks(tmp_path: Path) -> None:
    analysis = analyse("loop-boundary", 200)
    assert analysis.verdict == "inconclusive"
    assert analysis.reason.startswith("not attempted: its certificate could not be re-verified")
    assert "100 x 100 part in Q(zeta_400)" in analysis.reason
    assert analysis.seconds < 10
    assert main(["certify", "loop-boundary", "-n", "200", "--out", str(tmp_path), "-q"]) == 3
    (path,) = tmp_path.glob("*.json")
    report = check_certificate(path.read_text())
    assert report.ok, report.reasons
    assert report.verdict is not None and report.verdict.value == "inconclusive"
    assert json.loads(path.read_text())["claim"]["verdict"] == "inconclusive"


@pytest.mark.slow
def test_the_last_checkable_loop_boundary_k_certifies_and_checks(tmp_path: Path) -> None:
    assert main(["certify", "loop-boundary", "-n", "66", "--out", str(tmp_path), "-q"]) == 0
    (path,) = tmp_path.glob("*.json")
    report = check_certificate(path.read_text())
    assert report.ok, report.reasons
