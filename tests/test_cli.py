"""The command line as a user runs it: tables, JSON lines, exit codes and one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from rigsub.cli import main, parse_valences
from rigsub.kernel.errors import RigsubError


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_table_and_exit_code_zero(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "spectrum", "loop", "--valence", "3..6")
    assert code == 0
    for header in ("λ", "μ", "curvature", "p*", "verdict"):
        assert header in out
    assert out.count("certified") == 4


def test_json_lines_have_the_documented_keys(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "spectrum", "catmull-clark", "-n", "3..5,7", "--json", "--full")
    assert code == 0
    lines = [json.loads(line) for line in out.splitlines()]
    assert [d["valence"] for d in lines] == [3, 4, 5, 7]
    for d in lines:
        for key in (
            "scheme",
            "params",
            "valence",
            "verdict",
            "reason",
            "lambda",
            "lambda_blocks",
            "mu",
            "mu_blocks",
            "curvature",
            "p_star",
            "matrix_size",
            "eigenvalues",
        ):
            assert key in d
        assert set(d["lambda"]) == {"mid", "rad"}
        assert d["curvature"] in ("flat", "bounded", "divergent", "undecided")
        assert sum(e["multiplicity"] for e in d["eigenvalues"]) == d["matrix_size"]
        assert {e["block"] for e in d["eigenvalues"]} == set(range(d["valence"]))


def test_refuted_gives_exit_one_and_reason(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "spectrum", "midpoint", "-n", "3,4", "--json")
    assert code == 1
    first, second = (json.loads(x) for x in out.splitlines())
    assert first["verdict"] == "refuted" and "multiplicity 3" in first["reason"]
    assert second["verdict"] == "certified"


def test_inconclusive_gives_exit_three(capsys: pytest.CaptureFixture[str]) -> None:
    # alpha 1e-12 inside (5.1) cannot be separated from the boundary with 32-bit balls
    alpha = "749999999999/1000000000000"  # (3 + cos(2 pi/4))/4 = 3/4 minus 1e-12
    code, out, _ = run(
        capsys, "spectrum", "loop", "-n", "4", "--param", f"alpha={alpha}", "--prec", "32", "--max-prec", "32", "--json"
    )
    assert code == 3
    assert json.loads(out)["verdict"] == "inconclusive"
    code, out, _ = run(capsys, "spectrum", "loop", "-n", "4", "--param", f"alpha={alpha}", "--json")
    assert code == 0


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["spectrum", "nosuch", "-n", "5"], "unknown scheme 'nosuch' (accepted:"),
        (["spectrum", "loop", "-n", "2"], "valence 2 is not allowed"),
        (["spectrum", "loop", "-n", "3..x"], "malformed valence range"),
        (["spectrum", "loop", "-n", "9..4"], "9 > 4"),
        (["spectrum", "loop", "-n", "3,,5"], "empty item"),
        (["spectrum", "loop", "-n", "5", "--param", "gamma=1/2"], "no parameter 'gamma' (accepted: alpha)"),
        (["spectrum", "loop", "-n", "5", "--param", "alpha=sqrt(2)"], "not an exact rational"),
        (["spectrum", "loop", "-n", "5", "--param", "alpha=1/0"], "not an exact rational"),
        (["spectrum", "loop", "-n", "5", "--param", "alpha"], "malformed parameter"),
        (["spectrum", "loop-warren", "-n", "5", "--param", "alpha=1/2"], "(accepted: none)"),
        (["spectrum", "loop", "-n", "5", "--prec", "8"], "out of range"),
        (["spectrum", "loop"], "required"),
        (["nonsense"], "invalid choice"),
    ],
)
def test_bad_input_is_one_line_exit_two(capsys: pytest.CaptureFixture[str], argv: list[str], fragment: str) -> None:
    code, _, err = run(capsys, *argv)
    assert code == 2
    assert fragment in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_parse_valences() -> None:
    assert parse_valences("3..10,12,20..25") == [3, 4, 5, 6, 7, 8, 9, 10, 12, 20, 21, 22, 23, 24, 25]
    assert parse_valences(" 7 ") == [7]
    with pytest.raises(RigsubError):
        parse_valences("3-5")


def test_module_help_runs() -> None:
    out = subprocess.run([sys.executable, "-m", "rigsub", "--help"], capture_output=True, text=True, check=True).stdout
    assert "spectrum" in out and "Exit codes" in out
    out = subprocess.run(
        [sys.executable, "-m", "rigsub", "spectrum", "--help"], capture_output=True, text=True, check=True
    ).stdout
    assert "--valence" in out and "--json" in out


def test_schemes_listing(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "schemes")
    assert code == 0 and "catmull-clark" in out and "alpha" in out


def test_progress_lines_in_logs() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "rigsub", "spectrum", "loop", "-n", "3..5", "--json", "--progress", "always"],
        capture_output=True,
        text=True,
        check=True,
    )
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 3 and lines[-1].startswith("[3/3]") and "certified 3" in lines[-1]
    assert ", eta 0:00:0" in lines[0] and "eta" not in lines[-1]
    assert len(done.stdout.strip().splitlines()) == 3


def test_plot_writes_a_png(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    target = tmp_path / "loop7.png"
    code, _, _ = run(capsys, "plot", "loop", "--valence", "7", "--out", str(target))
    assert code == 0 and target.stat().st_size > 10_000 and target.read_bytes()[:4] == b"\x89PNG"
    code, _, err = run(capsys, "plot", "midpoint", "--valence", "5", "--out", str(target))
    assert code == 2 and "no polynomial pieces" in err


def test_bad_output_and_option_combinations_are_usage_errors(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    a_file = tmp_path / "a-file"
    a_file.write_text("")
    cases = [
        (["certify", "loop", "-n", "5", "--out", str(a_file)], "is a file; give a directory"),
        (["plot", "loop", "-n", "5", "--out", str(tmp_path / "x.foo")], "unknown image format (accepted: .png"),
        (["plot", "loop", "-n", "5", "--out", str(tmp_path / "no" / "x.png")], "does not exist"),
        (["plot", "loop", "-n", "5", "--out", str(tmp_path / "x.png"), "--rings", "0"], "at least one ring"),
        (["report", str(tmp_path / "s.db"), "--out", str(a_file)], "is a file; give a directory"),
        (["spectrum", "loop", "-n", "5", "--full"], "use it with --json"),
        (["sweep", "loop", "-n", "5", "--store", str(tmp_path / "no" / "s.db")], "does not exist"),
        (
            ["sweep", "loop", "-n", "5", "--store", str(tmp_path / "s.db"), "--scheduler", "tcp://h:1"],
            "--executor dask",
        ),
    ]
    for argv, fragment in cases:
        code, _, err = run(capsys, *argv)
        assert code == 2, argv
        assert fragment in err and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "s.db").exists()


def test_check_reports_missing_and_unreadable_certificates(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:
    import sqlite3

    store = tmp_path / "s.db"
    assert main(["sweep", "loop", "-n", "3..6", "--store", str(store), "--workers", "1", "--progress", "never"]) == 0
    db = sqlite3.connect(store)
    db.execute("UPDATE results SET certificate = NULL WHERE valence = 5")
    db.commit()
    db.close()
    capsys.readouterr()
    code, out, _ = run(capsys, "check", "--store", str(store), "--json", "--progress", "never")
    assert code == 1
    failed = {r["file"]: r["reasons"] for r in map(json.loads, out.splitlines()) if not r["ok"]}
    assert failed == {"loop n=5 (0.1.0)": ["the store row says certified but holds no certificate"]}
    binary = tmp_path / "binary.json"
    binary.write_bytes(b"\xff\xfe\x00")
    code, out, _ = run(capsys, "check", "--json", str(binary))
    assert code == 1
    (report,) = map(json.loads, out.splitlines())
    assert report["ok"] is False and report["reasons"][0].startswith("malformed certificate: not JSON")


def test_report_shows_enclosure_changes_with_the_digits_that_differ() -> None:
    from rigsub.sweep.report import _show_pair

    before = {"mid": "0.62420970982345678901234567", "rad": "2e-23"}
    after = {"mid": "0.62420970982345678901239999", "rad": "2e-23"}
    shown = _show_pair(before, after)
    assert shown[0] != shown[1] and shown[0].startswith("0.6242097098234567890123")
    assert _show_pair("inf", before)[0] == "∞"
