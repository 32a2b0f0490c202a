"""Outputs that can always be written: bounded certificate names, output directories tested before any work, long
parameters accepted up to a stated bound."""

from __future__ import annotations

import os
import tempfile
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

import rigsub
import rigsub.cli
import rigsub.sweep.store
from rigsub.certificate import MAX_FILENAME, certificate_filename
from rigsub.cli import main
from rigsub.schemes.base import MAX_PARAMETER_DIGITS

LONG = "1" + "3" * 299 + "/8" + "0" * 299  # alpha ~ 1/6: a 600-digit Loop centre weight that certifies


def test_short_names_stay_readable_and_long_ones_are_bounded_and_distinct() -> None:
    assert certificate_filename("loop", {}, 7) == "loop-n7.json"
    assert certificate_filename("loop", {"alpha": "1/2"}, 7) == "loop-alpha=1_2-n7.json"
    names = {certificate_filename("loop", {"alpha": LONG[:-1] + d}, 7) for d in "123456789"}
    assert len(names) == 9  # different parameters, different files
    assert all(len(name) <= MAX_FILENAME and name.startswith("loop-p") and name.endswith("-n7.json") for name in names)
    assert certificate_filename("loop", {"alpha": LONG}, 7) == certificate_filename("loop", {"alpha": LONG}, 7)
    assert certificate_filename("loop", {"alpha": LONG}, 7) != certificate_filename("loop", {"alpha": LONG}, 8)
    odd = certificate_filename("x/../" * 40, {}, 3)
    assert "/" not in odd and len(odd) <= MAX_FILENAME


def test_a_long_parameter_certifies_writes_its_certificate_and_checks(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "certificates"
    assert main(["certify", "loop", "-n", "5", "--param", f"alpha={LONG}", "--out", str(out)]) == 0
    files = list(out.glob("*.json"))
    assert len(files) == 1 and len(files[0].name) <= MAX_FILENAME
    capsys.readouterr()
    assert main(["check", str(out)]) == 0
    assert "1 of 1 certificate check" in capsys.readouterr().out


def test_too_many_digits_say_so(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["spectrum", "loop", "-n", "5", "--param", "alpha=" + "1" * 4400]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "has 4400 digits, too many" in err and f"at most {MAX_PARAMETER_DIGITS}" in err
    for value in (Fraction(10**5000, 3), 10**5000, "1e9999"):
        with pytest.raises(rigsub.RigsubError, match="too many"):
            rigsub.spectrum("loop", 5, alpha=value)
    assert rigsub.spectrum("loop", 5, alpha="1" * MAX_PARAMETER_DIGITS).verdict == "refuted"  # read, then decided


def _unwritable_directory(tmp_path: Path) -> Path:
    """A directory this process cannot write into: a chmod'ed one, or for root (who ignores modes) /sys."""
    if os.geteuid() != 0:
        folder = tmp_path / "read-only"
        folder.mkdir()
        folder.chmod(0o555)
        return folder
    for candidate in (Path("/sys"), Path("/proc")):
        try:
            tempfile.NamedTemporaryFile(dir=candidate).close()
        except OSError:
            return candidate
    pytest.skip("no directory here refuses writes from this process")


@pytest.mark.parametrize("command", ["certify", "report", "plot"])
def test_an_unwritable_output_is_refused_before_any_work(
    command: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = _unwritable_directory(tmp_path)

    def no_work(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("work started although its output cannot be written")

    monkeypatch.setattr(rigsub.cli.certify, "certify_valence", no_work)
    monkeypatch.setattr(rigsub.cli.plot, "certify_valence", no_work)
    monkeypatch.setattr(rigsub.cli.report, "write_report", no_work)
    store = tmp_path / "s.db"
    rigsub.sweep.store.Store(store).close()
    argv = {
        "certify": ["certify", "loop", "-n", "5", "--out", str(folder)],
        "report": ["report", str(store), "--out", str(folder)],
        "plot": ["plot", "loop", "-n", "5", "--out", str(folder / "map.png")],
    }[command]
    try:
        assert main(argv) == 2
    finally:
        if folder.is_relative_to(tmp_path):
            folder.chmod(0o755)
    err = capsys.readouterr().err
    assert f"cannot write into the directory '{folder}'" in err and err.count("\n") == 1
