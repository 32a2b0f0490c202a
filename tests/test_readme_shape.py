"""The README's "Shape and tuning" section run from its own text: the shape tables, the tuning's output and its
commands, and the table of Loop's tuned stencils at n = 5 (goal shape) regenerated from the tuned file."""

from __future__ import annotations

import doctest
import re
from pathlib import Path

import pytest

from rigsub.cli import main
from tests.readme_tables import loop_5_shape_table

README = Path(__file__).resolve().parent.parent / "README.md"


def block(marker: str) -> str:
    text = README.read_text(encoding="utf-8")
    match = re.search(rf"<!-- {re.escape(marker)} -->\n```\w*\n(.*?)```", text, re.S)
    assert match is not None, f"README has no block after <!-- {marker} -->"
    return match.group(1)


def sessions(text: str) -> list[tuple[list[str], list[str]]]:
    """(argv, the output lines shown after it) for every '$ rigsub ...' line of a console block."""
    out: list[tuple[list[str], list[str]]] = []
    for line in text.splitlines():
        if line.startswith("$ rigsub "):
            out.append((line.split("#")[0].split()[2:], []))
        else:
            out[-1][1].append(line)
    return out


def normal(lines: list[str]) -> list[str]:
    return [line.rstrip() for line in lines if line.strip()]


def test_the_shape_tables_are_what_the_commands_print(capsys: pytest.CaptureFixture[str]) -> None:
    for argv, shown in sessions(block("shape-example")):
        assert main([*argv, "--progress", "never"]) == 0
        assert normal(capsys.readouterr().out.splitlines()) == normal(shown), argv


def test_the_tuning_example_runs_as_written(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    for argv, shown in sessions(block("tune-example")):
        progress = ["--progress", "never"] if argv[0] in ("shape", "certify") else []
        assert main([*argv, *progress]) == 0, argv
        out = capsys.readouterr().out
        if shown:
            assert normal(out.splitlines()) == normal(shown), argv
        if argv[0] == "shape":
            assert "convex-and-saddle" in out and "0, 2, 3" in out
        if argv[0] == "certify":
            assert "certified" in out
        if argv[0] == "check":
            assert "1 of 1 certificate check" in out
    assert sorted(p.name for p in tmp_path.glob("*.toml")) == [
        "cc-shape-n5.toml",
        "loop-set-n5.toml",
        "loop-shape-n5.toml",
    ]


def test_the_table_of_tuned_stencils_is_the_tuned_files() -> None:
    text = README.read_text(encoding="utf-8")
    match = re.search(r"<!-- loop-5-shape-stencils -->\n(.*?\n)\n", text, re.S)
    assert match is not None
    assert match.group(1) == loop_5_shape_table()


def test_the_library_example_runs_as_written() -> None:
    """The README's 'As a library' block, as a doctest."""
    text = README.read_text(encoding="utf-8")
    match = re.search(r"As a library:\n\n```python\n(.*?)```", text, re.S)
    assert match is not None
    test = doctest.DocTestParser().get_doctest(match.group(1), {}, "README", "README.md", 0)
    runner = doctest.DocTestRunner()
    runner.run(test)
    assert runner.failures == 0 and runner.tries >= 8
