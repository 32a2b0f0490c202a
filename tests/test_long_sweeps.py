"""Long sweeps (marked slow, skipped by default; run with ``pytest -m slow``): every shipped scheme over a long
valence range through the sweep engine, each certificate re-verified by the independent checker, and the
subdominant eigenvalue against its closed form at every valence."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import mpmath
import pytest

from rigsub.cli import main
from rigsub.sweep.store import Store
from tests.conftest import cos2pi, in_interval


def loop_lambda(n: int) -> mpmath.mpf:
    """umlauf2000 §5: 3/8 + cos(2 pi / n) / 4."""
    return mpmath.mpf(3) / 8 + cos2pi(1, n) / 4


def catmull_clark_lambda(n: int) -> mpmath.mpf:
    """reif-schroeder2001 §2: (5 + cos(2pi/n) + cos(pi/n) sqrt(2 (9 + cos(2pi/n)))) / 16."""
    c = cos2pi(1, n)
    return (5 + c + mpmath.cos(mpmath.pi / n) * mpmath.sqrt(2 * (9 + c))) / 16


ClosedForm = Callable[[int], mpmath.mpf] | None
CASES: list[tuple[str, range, ClosedForm]] = [
    ("loop", range(3, 301), loop_lambda),
    ("catmull-clark", range(3, 201), catmull_clark_lambda),
    ("doo-sabin", range(3, 61), lambda n: mpmath.mpf(1) / 2),
    ("midpoint", range(4, 121), None),
]


@pytest.mark.slow
@pytest.mark.parametrize(("scheme", "valences", "closed_form"), CASES, ids=[c[0] for c in CASES])
def test_long_sweep_is_certified_and_checks(
    scheme: str, valences: range, closed_form: ClosedForm, tmp_path: Path
) -> None:
    store = tmp_path / "s.db"
    spec = f"{valences.start}..{valences.stop - 1}"
    assert main(["sweep", scheme, "-n", spec, "--store", str(store), "--progress", "never"]) == 0
    assert main(["check", "--store", str(store), "--progress", "never"]) == 0
    with Store(store, create=False) as opened:
        rows = {r.valence: r for r in opened.rows()}
    assert sorted(rows) == list(valences)
    assert {r.verdict for r in rows.values()} == {"certified"}
    if closed_form is not None:
        for n, row in rows.items():
            assert row.lambda_ is not None and in_interval(closed_form(n), json.loads(row.lambda_)), n
