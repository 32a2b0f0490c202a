"""A slow boundary vertex says so before its work starts (a note on stderr with the expected time), and
'rigsub certify --help' states the expected times: the exact work grows about as k^3."""

from __future__ import annotations

import pytest

import rigsub.cli.certify as certify_command
from rigsub.cli import main
from rigsub.subdivision.lattice import LatticeKind


def test_the_cost_model_grows_as_k_cubed() -> None:
    assert certify_command.expected_seconds(200) == pytest.approx(8 * certify_command.expected_seconds(100))
    assert "k = 200 about 24 s" in certify_command.BOUNDARY_TIME
    quad = certify_command.expected_seconds(100, LatticeKind.QUAD)
    assert quad == pytest.approx(5 * certify_command.expected_seconds(100))  # Catmull-Clark: S twice as large


def test_a_slow_k_gets_a_note_unless_quiet(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(certify_command, "SLOW_SECONDS", 0.0)  # every k counts as slow here
    argv = ["certify", "loop-boundary", "-n", "2", "--no-certificates"]
    assert main([*argv, "--progress", "auto"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("rigsub: note: k = 2 faces: expect about 0 s for this k alone")
    for quiet in (["-q"], ["--progress", "never"]):
        assert main([*argv, *quiet]) == 0
        assert capsys.readouterr().err == ""


def test_a_fast_k_gets_no_note(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["certify", "loop-boundary", "-n", "2", "--no-certificates", "--progress", "auto"]) == 0
    assert "note" not in capsys.readouterr().err
