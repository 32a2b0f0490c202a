"""Every command's --quiet is one summary line on stdout (the file itself for 'schemes export' without --out) and its
--json is JSON only on stdout: one object, or one object per line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rigsub.cli import main
from rigsub.schemes import all_scheme_names

LOOP_FILE = str(Path(__file__).parent.parent / "rigsub" / "schemes" / "files" / "loop.toml")
NEVER = ("--progress", "never")


def _commands(tmp: Path) -> dict[str, list[str]]:
    """One cheap invocation of every command (and every action of 'schemes'); tmp holds its outputs."""
    store = str(tmp / "s.sqlite")
    return {
        "spectrum": ["spectrum", "loop", "-n", "3..4", *NEVER],
        "shape": ["shape", "loop", "-n", "5", *NEVER],
        "certify": ["certify", "loop", "-n", "4", "--out", str(tmp / "c"), *NEVER],
        "certify-boundary": ["certify", "loop-boundary", "-n", "2", "--no-certificates", *NEVER],
        "check": ["check", str(tmp / "c"), "--workers", "1", *NEVER],
        "sweep": ["sweep", "loop", "-n", "3..4", "--store", store, "--workers", "1", *NEVER],
        "report": ["report", store],
        "tune": ["tune", "loop", "-n", "5", "--goal", "flat"],
        "plot": ["plot", "loop", "-n", "5", "--out", str(tmp / "map.png")],
        "differences": ["differences", "loop"],
        "schemes": ["schemes"],
        "schemes-operators": ["schemes", "--operators"],
        "schemes-show": ["schemes", "show", LOOP_FILE],
        "schemes-export": ["schemes", "export", "loop", "--out", str(tmp / "loop.toml")],
    }


ORDER = list(_commands(Path("/")))
ONE_LINE = {"sweep", "plot", "schemes-export"}
"""The commands whose normal output is already one line."""
JSON = {"spectrum", "shape", "certify", "certify-boundary", "check", "report", "tune", "differences"}
JSON |= {"schemes", "schemes-operators", "schemes-show", "schemes-export"}


NEEDS = {"check": "certify", "report": "sweep"}


def _prepared(tmp: Path, name: str, capsys: pytest.CaptureFixture[str]) -> list[str]:
    """The invocation of ``name`` in a fresh folder, after the command whose output it reads."""
    commands = _commands(tmp)
    if name in NEEDS:
        assert main([*commands[NEEDS[name]], "-q"]) in (0, 3)
    capsys.readouterr()
    return commands[name]


@pytest.mark.parametrize("name", ORDER)
def test_quiet_is_one_summary_line(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = _prepared(tmp_path, name, capsys)
    code = main([*argv, "-q"])
    out, err = capsys.readouterr()
    assert code in (0, 3), err
    lines = out.splitlines()
    assert len(lines) == 1 and lines[0].strip(), out  # one line, not a table
    assert "┃" not in out and "━" not in out
    assert main(argv) == code
    assert len(capsys.readouterr().out.splitlines()) > 1 or name in ONE_LINE  # the table without --quiet


@pytest.mark.parametrize("name", sorted(JSON))
def test_json_is_only_json(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    commands = {name: _prepared(tmp_path, name, capsys)}
    code = main([*commands[name], "--json"])
    out, err = capsys.readouterr()
    assert code in (0, 3), err
    assert out.strip()
    try:
        values = [json.loads(out)]
    except json.JSONDecodeError:
        values = [json.loads(line) for line in out.splitlines()]  # one object per line
    assert all(isinstance(v, dict | list) for v in values)


def test_quiet_listing_names_every_scheme(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schemes", "-q"]) == 0
    out = capsys.readouterr().out
    assert out == f"{len(all_scheme_names())} shipped schemes: {', '.join(all_scheme_names())}\n"


def test_quiet_differences_counts_the_usable_directions(capsys: pytest.CaptureFixture[str]) -> None:
    """Loop's three ∇-difference schemes are scalar, convex and convergent (umlauf2005 Thm 2.3-2.5); as --json says."""
    assert main(["differences", "loop", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["directions"]
    assert main(["differences", "loop", "-q"]) == 0
    out = capsys.readouterr().out
    usable = sum(r["usable"] for r in rows)
    assert usable == 3 and out.endswith(f": {usable} of {len(rows)} directions usable by the cone test\n")


def test_export_without_out_writes_the_file_also_when_quiet(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schemes", "export", "loop"]) == 0
    text = capsys.readouterr().out
    assert main(["schemes", "export", "loop", "-q"]) == 0
    assert capsys.readouterr().out == text
    assert main(["schemes", "export", "loop", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["text"] == text
