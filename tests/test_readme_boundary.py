"""The README's table of boundary verdicts is what the tool says: its rows k = 1, 2 are recomputed here, column by
column, with the rules of benchmarks/boundary_table.py (which generated the table by running ``rigsub certify``)."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path
from types import ModuleType

import pytest

from rigsub.analysis.boundary.certify import analyse_rules
from rigsub.schemes.boundary import boundary_scheme

ROOT = Path(__file__).resolve().parents[1]


def _table_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location("boundary_table", ROOT / "benchmarks" / "boundary_table.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _readme_rows() -> dict[int, list[str]]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("### Results for the paper's rules and the production rules, k = 1..20", 1)[1]
    rows: dict[int, list[str]] = {}
    for line in section.splitlines():
        match = re.fullmatch(r"\| (\d+) \| (.*) \|", line.strip())
        if match:
            rows[int(match.group(1))] = [c.strip() for c in match.group(2).split("|")]
        elif rows:
            break
    return rows


TABLE = _table_module()
ROWS = _readme_rows()


def test_the_readme_table_has_every_k_and_column() -> None:
    assert sorted(ROWS) == list(range(1, 21)) and all(len(r) == len(TABLE.RULES) for r in ROWS.values())


@pytest.mark.parametrize("k", [1, 2])
@pytest.mark.parametrize("column", range(len(TABLE.RULES)), ids=[name for name, _, _ in TABLE.RULES])
def test_readme_cell_is_recomputed(k: int, column: int) -> None:
    _, kind, params = TABLE.RULES[column]
    result = analyse_rules(boundary_scheme(kind, params).boundary_rules(k))
    cell = TABLE.SHORT[result.verdict] + TABLE.OUTCOME.get(result.outcome or "", "")
    assert ROWS[k][column] == cell
