"""A tuned scheme file loads again, whatever the valence tune accepts: its exact weights in Q(zeta_n) are sums of
phi(n) cosine terms with long rationals, so the reader's bounds on one expression (length, digits of a literal) and
on the file must hold what the writer writes. Before, `tune loop -n 31 --goal flat` failed with "the expression has
2363 characters (at most 2000 are accepted)" and n = 47 with "107 significant digits (at most 100 are accepted)"."""

from __future__ import annotations

from pathlib import Path

import pytest

from rigsub.cli import main
from rigsub.schemes.expressions import MAX_DIGITS, MAX_LENGTH
from rigsub.schemes.file import MAX_FILE_BYTES, load_scheme


def test_a_tuned_loop_file_at_n_31_loads(tmp_path: Path) -> None:
    path = tmp_path / "tuned.toml"
    assert main(["tune", "loop", "-n", "31", "--goal", "flat", "--out", str(path), "-q"]) == 0
    text = path.read_text()
    assert len(text) < MAX_FILE_BYTES
    scheme = load_scheme(path)
    assert scheme.name == "loop-flat-n31"
    longest = max(len(line) for line in text.splitlines())
    assert 2000 < longest < MAX_LENGTH  # a weight longer than the old bound


@pytest.mark.slow
def test_a_tuned_loop_file_at_n_47_certifies_and_checks(tmp_path: Path) -> None:
    path = tmp_path / "tuned.toml"
    assert main(["tune", "loop", "-n", "47", "--goal", "flat", "--out", str(path), "-q"]) == 0
    assert any(len(word) > 100 for word in path.read_text().replace("/", " ").replace("*", " ").split())
    assert MAX_DIGITS >= 1000
    out = tmp_path / "certificates"
    assert main(["certify", str(path), "-n", "47", "--out", str(out), "-q"]) == 0
    assert main(["check", str(out), "-q"]) == 0
