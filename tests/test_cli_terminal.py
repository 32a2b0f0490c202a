"""The command line as a terminal user meets it (issue 15): the certify legend, "did you mean", --quiet/--verbose,
--color, shell completion, JSON errors, schemes --json, the check summary line, progress in logs, advice that fits
and a --help that loads none of the proof machinery."""

from __future__ import annotations

import json
import os
import pty
import re
import subprocess
import sys
from pathlib import Path

import pytest

import rigsub.ui.progress
from rigsub.cli import main
from rigsub.cli.common import complete_scheme
from rigsub.schemes import BOUNDARY, SCHEMES, all_scheme_names, scheme_names
from rigsub.ui.progress import CostModel, Reporter
from rigsub.ui.tables import CERTIFY_COLUMNS, CERTIFY_LEGEND, verdict_line


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def shell(*argv: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "rigsub", *argv], capture_output=True, text=True, env={**os.environ, **(env or {})}
    )


# -- the legend ---------------------------------------------------------------------------------------------------


def _legend_ok(text: str) -> None:
    for column in CERTIFY_COLUMNS[3:-1]:  # spec reg 4.3 wind cone
        assert f"{column}: " in text, column
    for mark in ("✓ proved", "✗ disproved", "? undecided", "n/a does not apply", "- not tried"):
        assert mark in text, mark


def test_the_certify_table_and_help_explain_columns_and_marks(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "certify", "loop", "-n", "4", "--no-certificates", "--progress", "never")
    assert code == 0
    table, _, footer = out.partition("certified")
    assert "spec" in table and "spec: " not in table  # the legend is below the table
    _legend_ok(footer)
    help_text = shell("certify", "--help").stdout
    _legend_ok(" ".join(help_text.split()))
    assert "The table's columns and marks:\n" in help_text  # the epilog keeps its line breaks
    code, out, _ = run(capsys, "spectrum", "loop", "-n", "4", "--progress", "never")
    assert code == 0 and "spec: " not in out  # negative control: only the certify table has these columns


# -- names: case, "did you mean" -------------------------------------------------------------------------------------


def test_scheme_names_ignore_case(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "spectrum", "Catmull-Clark", "-n", "4", "--json")
    assert code == 0 and json.loads(out)["scheme"] == "catmull-clark" and json.loads(out)["verdict"] == "certified"


@pytest.mark.parametrize(
    ("argv", "hint"),
    [
        (["spectrum", "lop", "-n", "5"], "unknown scheme 'lop': did you mean 'loop'? (accepted: catmull-clark"),
        (["spectrum", "catmul-clark", "-n", "5"], "did you mean 'catmull-clark'?"),
        (["spectrum", "loop", "-n", "5", "-p", "alpah=1/2"], "no parameter 'alpah': did you mean 'alpha'?"),
        (["schemes", "export", "dosabin"], "unknown scheme 'dosabin': did you mean 'doo-sabin'?"),
        (["certfy", "loop", "-n", "5"], "invalid choice: 'certfy': did you mean 'certify'?"),
        (["certify", "loop", "-n", "5", "--method", "bezeir"], "'bezeir': did you mean 'bezier'?"),
    ],
)
def test_a_misspelt_name_gets_the_closest_one(capsys: pytest.CaptureFixture[str], argv: list[str], hint: str) -> None:
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    assert hint in err and err.count("\n") == 1 and "Traceback" not in err


def test_a_name_close_to_nothing_gets_no_guess(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "spectrum", "nosuch", "-n", "5")
    assert code == 2 and "unknown scheme 'nosuch' (accepted:" in err and "did you mean" not in err


# -- --quiet, --verbose ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("where", ["before", "after"])
def test_quiet_prints_the_verdict_line_only(capsys: pytest.CaptureFixture[str], where: str) -> None:
    argv = ["certify", "loop", "-n", "3..5", "--method", "bezier", "--no-certificates", "--progress", "always"]
    code, out, err = run(capsys, *(["-q", *argv] if where == "before" else [*argv, "--quiet"]))
    assert code == 3
    assert out == "C1 certificates for loop: 3 valences, certified 2, inconclusive 1\n"
    assert err == ""  # no progress either


def test_verbose_prints_every_reason_and_check(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["certify", "loop", "-n", "4", "--method", "all", "--no-certificates", "--progress", "never"]
    _, normal, _ = run(capsys, *argv)
    code, out, _ = run(capsys, "--verbose", *argv)
    assert code == 0
    assert "n=4: C1: 1 > lambda = 3/8" in out and "n=4: C1" not in normal  # a certified valence's reason
    for check in ("spectrum: certified (certified-eigenvalues)", "regularity: certified", "injectivity by winding"):
        assert check in out and check not in normal


def test_quiet_and_verbose_exclude_each_other(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "-q", "-v", "schemes")
    assert code == 2 and "not allowed with argument" in err


# -- --color ---------------------------------------------------------------------------------------------------------


def _on_a_terminal(*argv: str, env: dict[str, str], stream: str = "stdout") -> bytes:
    """stdout (or stderr) of ``rigsub argv`` when it is a terminal (a pseudo-terminal)."""
    leader, follower = pty.openpty()
    environment = {k: v for k, v in os.environ.items() if k != "NO_COLOR"} | env
    streams = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL} | {stream: follower}
    done = subprocess.run([sys.executable, "-m", "rigsub", *argv], **streams, env=environment)  # type: ignore[call-overload]
    os.close(follower)
    chunks = []
    while True:
        try:
            chunk = os.read(leader, 65536)
        except OSError:
            break
        if not chunk:
            break
        chunks.append(chunk)
    os.close(leader)
    assert done.returncode == 0
    return b"".join(chunks)


def test_color_never_emits_no_escape_even_on_a_terminal() -> None:
    argv = ("spectrum", "loop", "-n", "3", "--progress", "never")
    assert b"\x1b[" in _on_a_terminal(*argv, env={"TERM": "xterm-256color"})  # positive control: auto on a tty
    assert b"\x1b[" not in _on_a_terminal(*argv, "--color", "never", env={"TERM": "xterm-256color"})
    assert b"\x1b[" not in _on_a_terminal(*argv, env={"TERM": "xterm-256color", "NO_COLOR": "1"})
    piped = shell(*argv)
    assert piped.returncode == 0 and "\x1b[" not in piped.stdout and "certified" in piped.stdout
    assert "\x1b[" in shell(*argv, "--color", "always").stdout


def test_color_never_turns_the_live_bar_into_plain_lines() -> None:
    argv = ("spectrum", "loop", "-n", "3..5", "--progress", "always")
    assert b"\x1b[" in _on_a_terminal(*argv, env={"TERM": "xterm"}, stream="stderr")  # the bar moves the cursor
    plain = _on_a_terminal(*argv, "--color", "never", env={"TERM": "xterm"}, stream="stderr")
    assert b"\x1b" not in plain and plain.count(b"[3/3] spectrum loop n=5: certified") == 1


# -- completion --------------------------------------------------------------------------------------------------------


def test_scheme_names_and_files_complete(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    assert complete_scheme("lo") == ["loop", "loop-boundary", "loop-corner", "loop-warren"]
    assert complete_scheme("C") == ["catmull-clark", "catmull-clark-boundary", "catmull-clark-corner"]
    monkeypatch.chdir(tmp_path)
    (tmp_path / "my-loop.toml").write_text("")
    (tmp_path / "my-notes.txt").write_text("")
    assert complete_scheme("my") == ["my-loop.toml"]


def test_the_shell_completes_commands_options_and_schemes() -> None:
    """What bash gets from ``eval "$(register-python-argcomplete rigsub)"``: the script run with _ARGCOMPLETE set,
    the completions on file descriptor 8."""
    pytest.importorskip("argcomplete")
    script = Path(sys.executable).parent / "rigsub"
    if not script.is_file():
        pytest.skip("the rigsub script is not installed beside this interpreter")

    def complete(line: str) -> set[str]:
        env = {**os.environ, "_ARGCOMPLETE": "1", "_ARGCOMPLETE_IFS": "\n", "COMP_LINE": line}
        env["COMP_POINT"] = str(len(line))
        done = subprocess.run(
            ["bash", "-c", f"'{script}' 8>&1 9>/dev/null"], capture_output=True, text=True, env=env, timeout=60
        )
        return {word.strip() for word in done.stdout.split("\n") if word.strip()}

    assert complete("rigsub cer") == {"certify"}
    assert complete("rigsub certify lo") == {"loop", "loop-boundary", "loop-corner", "loop-warren"}
    assert "--method" in complete("rigsub certify loop --me")
    assert complete("rigsub schemes export mid") == {"midpoint"}


def test_without_argcomplete_completion_changes_nothing(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "argcomplete", None)  # import argcomplete raises ImportError
    monkeypatch.setenv("_ARGCOMPLETE", "1")
    code, out, _ = run(capsys, "schemes")
    assert code == 0 and "catmull-clark" in out


# -- JSON errors -------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["spectrum", "loop", "--json"], "the following arguments are required: --valence"),  # argparse's own
        (["spectrum", "lop", "-n", "5", "--json"], "did you mean 'loop'?"),  # rigsub's
        (["spectrum", "loop", "-n", "5", "--js", "--prec", "8"], "--prec 8 is out of range"),  # a prefix of --json
        (["certify", "loop", "-n", "5", "--json", "--bogus"], "unrecognized arguments: --bogus"),
    ],
)
def test_json_errors_are_one_object_on_stderr(
    capsys: pytest.CaptureFixture[str], argv: list[str], fragment: str
) -> None:
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == ""
    (line,) = err.splitlines()
    error = json.loads(line)
    assert set(error) == {"error", "exit_code"} and error["exit_code"] == 2 and fragment in error["error"]


def test_without_json_errors_stay_text(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "spectrum", "loop")
    assert code == 2 and err.startswith("rigsub: error: the following arguments are required: --valence")


# -- schemes --json ----------------------------------------------------------------------------------------------------


def test_schemes_json_lists_every_scheme_with_its_parameters(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "schemes", "--json")
    assert code == 0
    listed = json.loads(out)
    assert [s["name"] for s in listed] == all_scheme_names()  # the boundary schemes too, as in the table
    by_name = {s["name"]: s for s in listed}
    assert {s["name"] for s in listed if s["kind"] == "interior"} == set(scheme_names())
    assert by_name["loop-boundary"]["valences"] == {"counts": "k", "minimum": 1, "maximum": 1000, "only": None}
    assert [p["name"] for p in by_name["loop"]["parameters"]] == ["alpha"]
    assert [p["name"] for p in by_name["catmull-clark"]["parameters"]] == ["beta", "gamma"]
    assert by_name["loop-warren"]["parameters"] == []
    assert by_name["loop"]["valences"] == {"counts": "n", "minimum": 3, "maximum": 100000, "only": None}
    assert by_name["midpoint"]["patches"] is None and by_name["loop"]["patches"] is not None
    root = Path(sys.modules["rigsub"].__file__ or "").parent.parent
    for scheme in listed:
        assert scheme["summary"] == {**SCHEMES, **BOUNDARY}[scheme["name"]].summary
        if scheme["kind"] == "interior":
            assert (root / scheme["source"]["file"]).is_file(), scheme["source"]
        else:
            assert scheme["source"]["file"] is None


# -- check --store summary ------------------------------------------------------------------------------------------


def test_check_store_says_how_many_checked(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    store = tmp_path / "s.db"
    assert main(["sweep", "loop", "-n", "3..4", "--store", str(store), "--workers", "1", "--progress", "never"]) == 0
    capsys.readouterr()
    code, out, _ = run(capsys, "check", "--store", str(store), "--workers", "1", "--progress", "never")
    assert code == 0 and out.splitlines() == ["checked 2 certificates: 2 ok"]  # nothing failed: no table
    code, out, _ = run(capsys, "check", "--store", str(store), "--workers", "1", "--all", "--progress", "never")
    assert code == 0 and "loop n=3" in out and out.splitlines()[-1] == "checked 2 certificates: 2 ok"


def test_check_table_names_what_the_valence_counts(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A boundary certificate's valence is k (faces at the boundary vertex), an interior one's n: the column says
    which, per row when a directory mixes them, and --json says it as valence_kind."""
    quiet = ["--progress", "never", "--quiet"]
    assert main(["certify", "loop-boundary", "-n", "2", "--out", str(tmp_path / "b"), *quiet]) == 0
    assert main(["certify", "loop", "-n", "4", "--out", str(tmp_path / "m"), *quiet]) == 0
    assert main(["certify", "loop-boundary", "-n", "3", "--out", str(tmp_path / "m"), *quiet]) == 0
    capsys.readouterr()
    code, out, _ = run(capsys, "check", str(tmp_path / "b"), "--all", "--workers", "1", "--progress", "never")
    header = next(line for line in out.splitlines() if "claimed" in line)
    assert code == 0 and " k " in header and " n " not in header
    code, out, _ = run(capsys, "check", str(tmp_path / "m"), "--all", "--workers", "1", "--progress", "never")
    assert code == 0 and "n / k" in out and "k = 3" in out and "n = 4" in out
    code, out, _ = run(capsys, "check", str(tmp_path / "m"), "--json", "--workers", "1", "--progress", "never")
    kinds = {json.loads(line)["valence"]: json.loads(line)["valence_kind"] for line in out.splitlines()}
    assert code == 0 and kinds == {3: "k", 4: "n"}


# -- progress ----------------------------------------------------------------------------------------------------------


def test_the_cost_model_recovers_a_linear_cost() -> None:
    model = CostModel()
    assert model.coefficients() == (0.0, 1.0)  # nothing known: weight by n
    for n in (10, 20, 40):
        model.add(n, 0.5 + 0.25 * n)
    a, b = model.coefficients()
    assert a == pytest.approx(0.5) and b == pytest.approx(0.25)
    flat = CostModel()
    for n, t in ((10, 2.0), (20, 1.0)):
        flat.add(n, t)
    assert flat.coefficients() == (1.0, 0.0)  # cost that does not grow with n: uniform


def test_the_time_left_weights_the_remaining_valences() -> None:
    """A sweep doing its largest valences first: 100/598-style, the small ones left must not be charged as large."""
    now = [0.0]
    reporter = Reporter([100, 90, 10, 10], "sweep", mode="never", clock=lambda: now[0])
    for n in (100, 90):
        now[0] += n / 10  # cost 0.1 s per unit of n
        reporter.finished(f"n={n}", "certified", size=n)
    left = reporter.seconds_left()
    assert left is not None and left == pytest.approx(2.0)  # 10 + 10 units at 0.1 s, not 2 x the mean 9.5 s
    now[0] += 1
    reporter.finished("n=10", "certified", size=10)
    now[0] += 1
    reporter.finished("n=10", "certified", size=10)
    assert reporter.seconds_left() == 0.0


def test_progress_auto_prints_periodic_lines_in_logs(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    code, _, err = run(capsys, "spectrum", "loop", "-n", "3..6")
    assert code == 0 and err == ""  # shorter than the interval: quiet logs
    monkeypatch.setattr(rigsub.ui.progress, "INTERVAL", 0.0)
    code, _, err = run(capsys, "spectrum", "loop", "-n", "3..6")
    lines = err.splitlines()
    assert code == 0 and lines[0].startswith("spectrum loop: 1/4 valences, ") and " elapsed" in lines[0]
    assert "left (certified 1)" in lines[0]
    assert lines[-1].startswith("spectrum loop: 4/4 valences") and "left" not in lines[-1]
    code, _, err = run(capsys, "-q", "spectrum", "loop", "-n", "3..6")
    assert code == 0 and err == ""


def test_more_workers_than_cores_get_a_warning(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "c"
    assert main(["certify", "loop", "-n", "4", "--out", str(out), "--progress", "never"]) == 0
    capsys.readouterr()
    cores = os.cpu_count() or 1
    code, _, err = run(capsys, "check", str(out), "--workers", str(cores + 1))
    assert code == 0 and f"warning: --workers {cores + 1} is more than the {cores} cores here" in err
    code, _, err = run(capsys, "check", str(out), "--workers", str(cores))
    assert code == 0 and "warning" not in err


# -- advice that fits --------------------------------------------------------------------------------------------------


def test_no_precision_advice_for_a_structural_inconclusive(capsys: pytest.CaptureFixture[str]) -> None:
    """Loop n = 3: Y_v vanishes exactly at the corner (1, 0) of the segment, so Cor. 4.3 (x_v > 0) cannot be proved
    at any precision: inconclusive at once, with that reason and without 'try a larger'."""
    argv = ["certify", "loop", "-n", "3", "--method", "bezier", "--no-certificates", "--json"]
    code, out, _ = run(capsys, *argv)
    result = json.loads(out)
    assert code == 3 and result["verdict"] == "inconclusive" and result["precision"] == 128
    assert "Y_v = 0 exactly at (1, 0)" in result["reason"] and "try a larger" not in result["reason"]


def test_precision_advice_where_precision_can_help(capsys: pytest.CaptureFixture[str]) -> None:
    """Positive control: a centre weight 1e-12 inside (5.1) is undecided at 32 bits and decided at 128."""
    alpha = "alpha=749999999999/1000000000000"
    base = ["certify", "loop", "-n", "4", "-p", alpha, "--no-certificates", "--json"]
    code, out, _ = run(capsys, *base, "--prec", "32", "--max-prec", "32")
    assert code == 3 and "try a larger --max-prec or --depth" in json.loads(out)["reason"]
    code, out, _ = run(capsys, *base)
    assert code == 0 and json.loads(out)["verdict"] == "certified"
    code, out, _ = run(capsys, "spectrum", *base[1:4], "-p", alpha, "--json", "--prec", "32", "--max-prec", "32")
    assert code == 3 and json.loads(out)["reason"].endswith("; try a larger --max-prec")  # --prec alone is capped


def test_the_limits_are_in_the_help() -> None:
    text = " ".join(shell("certify", "--help").stdout.split())
    for limit in ("32..2048", "up to 2048", "0..16", "n = 3..100000", "k = 1..1000"):
        assert limit in text, limit


# -- lazy imports ---------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("argv", [["--help"], ["schemes"], ["schemes", "--json"]])
def test_help_and_schemes_load_no_proof_machinery(argv: list[str]) -> None:
    probe = (
        "import sys, contextlib, io\n"
        "from rigsub.cli import main\n"
        f"with contextlib.redirect_stdout(io.StringIO()): main({argv!r})\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('rigsub', 'numpy', 'mpmath', 'flint')))\n"
    )
    loaded = json.loads(
        subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout.replace(
            "'", '"'
        )
    )
    heavy = ("rigsub.analysis", "rigsub.check", "rigsub.certificate", "rigsub.sweep", "rigsub.api", "numpy", "mpmath")
    assert not [m for m in loaded if m.startswith(heavy)], loaded
    assert ("flint" in loaded) == (argv != ["--help"])  # --help needs no FLINT; the schemes are exact data
    assert "rigsub.cli" in loaded  # negative control: the probe sees what was loaded


# -- the README says what the commands print ---------------------------------------------------------------------------

README = (Path(__file__).resolve().parent.parent / "README.md").read_text(encoding="utf-8")


def test_the_readme_shows_the_legend_and_lines_as_printed(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    for line in CERTIFY_LEGEND:
        assert f"\n{line}\n" in README, line
    assert f"`{verdict_line('C1 certificates for loop', ['certified'] * 98)}`" in README
    _, _, err = run(capsys, "spectrum", "lop", "-n", "5", "--json")
    shown = re.search(r"`(\{\"error\": \"unknown scheme 'lop'.*?)\(\.\.\.\)\", \"exit_code\": 2\}`", README)
    assert shown is not None and err.startswith(shown.group(1))
    example = re.search(r"`(sweep loop: 120/598 valences, .*?)`", README)
    assert example is not None
    now = [0.0]
    monkeypatch.setattr(rigsub.ui.progress, "INTERVAL", 10.0)
    monkeypatch.setattr(rigsub.ui.progress, "is_terminal", lambda stream: False)
    reporter = Reporter([10] * 598, "sweep loop", clock=lambda: now[0])
    for _ in range(80):
        now[0] += 0.5  # exact in binary: a line at 10, 20, 30 and 40 s
        reporter.finished("n=10", "certified", size=10)
    lines = capsys.readouterr().err.splitlines()
    assert lines[-1] == "sweep loop: 80/598 valences, 40 s elapsed, ~4 min 19 s left (certified 80)" and len(lines) == 4
    assert re.fullmatch(re.sub(r"\d+", r"\\d+", re.escape(example.group(1))), lines[-1]), example.group(1)


def test_the_readme_spectrum_table_is_what_the_command_prints(capsys: pytest.CaptureFixture[str]) -> None:
    shown = README.split("$ rigsub spectrum loop --valence 3..8\n", 1)[1].split("\n$ ", 1)[0]
    code, out, _ = run(capsys, "spectrum", "loop", "--valence", "3..8", "--progress", "never")
    assert code == 0
    assert [line.rstrip() for line in out.splitlines() if line.strip()] == shown.splitlines()
