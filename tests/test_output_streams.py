"""Output to pipes that close early and to streams that are not UTF-8: a quiet end, ASCII words, never a traceback."""

from __future__ import annotations

import io
import os
import subprocess
import sys

import pytest

from rigsub.ui.text import for_stream

PYTHON = [sys.executable, "-m", "rigsub"]


def test_a_reader_that_goes_away_ends_the_command_quietly() -> None:
    """`rigsub spectrum ... --json --full | head -1`: far more output than a pipe buffers, the reader closes after one
    line, the writer then gets EPIPE: exit 141 (128 + SIGPIPE), nothing on stderr."""
    process = subprocess.Popen(
        [*PYTHON, "spectrum", "loop", "-n", "3..60", "--json", "--full"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    assert process.stdout is not None and process.stderr is not None
    first = process.stdout.readline()
    process.stdout.close()
    err = process.stderr.read()
    assert process.wait(timeout=120) == 141
    assert first.startswith(b'{"scheme": "loop"') and err == b""


@pytest.mark.parametrize(
    ("argv", "code", "expected"),
    [
        (["spectrum", "loop", "-n", "3..5"], 0, ["lambda", "mu", "gap lambda-mu", "inf", "certified"]),
        (["certify", "loop", "-n", "4", "--no-certificates"], 0, ["lambda", " ok ", "certified"]),
        (["differences", "midpoint"], 0, ["nabla(1, 0)", "gamma=(0, 0)"]),
        (["schemes"], 0, ["loop"]),
        (["spectrum", "loop", "-n", "5", "--param", "λ=1"], 2, []),
        (["certify", "--help"], 0, ["nabla-differences", "Bézier"]),  # cp1252 has é, not ∇
    ],
)
def test_a_stream_without_the_characters_gets_ascii_words(argv: list[str], code: int, expected: list[str]) -> None:
    env = {**os.environ, "PYTHONIOENCODING": "cp1252"}
    done = subprocess.run([*PYTHON, *argv], capture_output=True, env=env, timeout=120)
    out, err = done.stdout.decode("cp1252"), done.stderr.decode("cp1252")
    assert done.returncode == code, err
    assert "Traceback" not in err and "UnicodeEncodeError" not in err
    for word in expected:
        assert word in out
    if code == 2:
        assert err.startswith("rigsub: error: scheme 'loop' has no parameter") and err.count("\n") == 1


def test_for_stream_keeps_what_the_encoding_has() -> None:
    latin = io.TextIOWrapper(io.BytesIO(), encoding="cp1252")
    assert for_stream("λ = 1/4 ✓, p* = ∞, ±, é", latin) == "lambda = 1/4 ok, p* = inf, ±, é"  # cp1252 has ± and é
    assert for_stream("λ ✓ ±", io.TextIOWrapper(io.BytesIO(), encoding="ascii")) == "lambda ok +-"
    assert for_stream("λ ✓", io.TextIOWrapper(io.BytesIO(), encoding="utf-8")) == "λ ✓"
    assert for_stream("ж", latin) == "?"


def test_an_ascii_locale_writes_tables_and_utf8_report_files(tmp_path: object) -> None:
    """A C locale without UTF-8 (stdout ascii/surrogateescape, files in ascii by default): tables in ASCII words,
    report.md in UTF-8 (it was lost to a UnicodeEncodeError at the very end)."""
    from pathlib import Path

    folder = Path(str(tmp_path))
    env = {**os.environ, "LC_ALL": "C", "PYTHONCOERCECLOCALE": "0", "PYTHONUTF8": "0"}
    env.pop("PYTHONIOENCODING", None)
    store = folder / "s.db"
    steps = [
        ["sweep", "loop", "-n", "3..5", "--store", str(store), "--workers", "1", "--progress", "never"],
        ["report", str(store), "--out", str(folder / "report")],
        ["spectrum", "loop", "-n", "3"],
    ]
    for argv in steps:
        done = subprocess.run([*PYTHON, *argv], capture_output=True, env=env, timeout=120)
        assert done.returncode == 0 and b"Traceback" not in done.stderr, done.stderr
        done.stdout.decode("ascii")
    assert "λ" in (folder / "report" / "report.md").read_text(encoding="utf-8")
    assert b"lambda" in done.stdout
