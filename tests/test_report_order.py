"""Report tables sort parameter values as exact rationals (1/10 < 1/8 < 1/3, not as text) and valences as integers:
the summary per scheme, the changes against a previous store, the JSON rows and 'check --store'."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import pytest

from rigsub.cli import main
from rigsub.sweep.store import params_order

VALUES = ["1/3", "1/10", "1/2", "1/8"]
"""As text: 1/10 < 1/2 < 1/3 < 1/8; as rationals: 1/10 < 1/8 < 1/3 < 1/2."""
EXACT = sorted(VALUES, key=Fraction)


def _sweep(store: Path, values: list[str], valences: str) -> None:
    for value in values:
        argv = ["sweep", "loop", "-n", valences, "-p", f"alpha={value}", "--store", str(store), "--workers", "1"]
        assert main([*argv, "--progress", "never", "-q"]) == 0


def test_params_order_is_exact() -> None:
    keys = [json.dumps({"alpha": v}) for v in VALUES]
    assert [json.loads(k)["alpha"] for k in sorted(keys, key=params_order)] == EXACT == ["1/10", "1/8", "1/3", "1/2"]
    assert sorted(keys) != sorted(keys, key=params_order)  # the text order differs: the test can fail


def test_every_report_table_sorts_values_exactly(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    previous, store = tmp_path / "before.sqlite", tmp_path / "now.sqlite"
    _sweep(previous, VALUES[:1], "4")
    _sweep(store, VALUES, "4,10")
    capsys.readouterr()
    assert main(["report", str(store), "--against", str(previous), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    labels = [f"loop(alpha={v})" for v in EXACT]
    assert [s["scheme"] for s in report["summaries"]] == labels
    rows = [(r["scheme"], r["valence"]) for r in report["valences"]]
    assert rows == [(label, n) for label in labels for n in (4, 10)]  # 4 before 10: integers
    new = [(c["scheme"], c["valences"][0][0]) for c in report["changes"]["groups"]]
    assert new == [(label, n) for label in labels for n in (4, 10) if (label, n) != ("loop(alpha=1/3)", 4)]
    assert main(["check", "--store", str(store), "--all", "--workers", "1", "--progress", "never"]) == 0
    table = capsys.readouterr().out
    positions = [table.index(f"loop(alpha={v}) n=4 ") for v in EXACT]
    assert positions == sorted(positions)
    assert table.index("loop(alpha=1/10) n=4 ") < table.index("loop(alpha=1/10) n=10 ")
