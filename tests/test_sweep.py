"""Sweeps: the resumable store, interruption and concurrency, worker failures, the Dask backend, reports."""

from __future__ import annotations

import json
import os
import re
import signal
import sqlite3
import subprocess
import sys
import time
import zlib
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

from rigsub.cli import main
from rigsub.kernel.errors import RigsubError
from rigsub.sweep import engine
from rigsub.sweep.engine import sweep
from rigsub.sweep.store import Store
from rigsub.sweep.tasks import Task, run_task

PYTHON = [sys.executable, "-m", "rigsub"]


def tasks(scheme: str, valences: range) -> list[Task]:
    return [Task(scheme, (), n, 128, None, 6, "auto") for n in valences]


def verdicts(path: Path) -> dict[tuple[str, int], str]:
    with Store(path, create=False) as store:
        return {(r.scheme, r.valence): r.verdict for r in store.rows()}


def rows_per_key(path: Path) -> int:
    db = sqlite3.connect(path)
    top = db.execute(
        "SELECT MAX(c) FROM (SELECT COUNT(*) AS c FROM results GROUP BY scheme, params, valence, version)"
    ).fetchone()[0]
    db.close()
    return int(top)


def _execute(store: Path, statement: str) -> None:
    db = sqlite3.connect(store)
    db.execute(statement)
    db.commit()
    db.close()


def test_store_keeps_one_row_per_key_and_rejects_other_files(tmp_path: Path) -> None:
    path = tmp_path / "s.db"
    with Store(path) as store:
        summary = sweep(store, tasks("loop", range(3, 7)), workers=1)
        assert summary.stored == 4 and summary.counts["certified"] == 4
        again = sweep(store, tasks("loop", range(3, 9)), workers=2)
        assert again.stored == 2 and again.skipped == 4
        row = next(store.rows())
        assert not store.add(row)
        assert store.count() == 6 and store.integrity() == "ok"
        lam = json.loads(row.lambda_ or "{}")  # Loop n = 3: lambda = 1/4, and the ball is tight
        assert abs(Fraction(lam["mid"]) - Fraction(1, 4)) <= Fraction(lam["rad"]) < Fraction(1, 10**30)
        assert row.certificate is not None and json.loads(row.certificate)["valence"] == 3
    (tmp_path / "junk.db").write_text("not a database " * 100)
    with pytest.raises(RigsubError, match="not a rigsub store"):
        Store(tmp_path / "junk.db")
    with pytest.raises(RigsubError, match="no store"):
        Store(tmp_path / "missing.db", create=False)


def test_killed_sweep_resumes_without_loss_or_duplicates(tmp_path: Path) -> None:
    """kill -9 mid-sweep, then the same command: every row stored before the kill is kept as it was (not recomputed:
    same worker, time and certificate), the rest is computed once, and the verdicts are those of an uninterrupted
    sweep (exit 0: Loop is certified at every valence, umlauf2000 §6)."""
    interrupted = tmp_path / "interrupted.db"
    argv = ["sweep", "loop", "--valence", "3..160", "--workers", "2", "--progress", "never"]
    process = subprocess.Popen([*PYTHON, *argv, "--store", str(interrupted)], start_new_session=True)
    deadline = time.time() + 120
    stored = 0
    while time.time() < deadline and process.poll() is None:
        if interrupted.exists():
            try:
                with Store(interrupted, create=False) as store:
                    stored = store.count()
            except (RigsubError, sqlite3.OperationalError):
                stored = 0
            if stored >= 10:
                break
        time.sleep(0.02)
    assert process.poll() is None, "the sweep finished before it could be interrupted"
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()
    with Store(interrupted, create=False) as store:
        partial = store.count()
        assert store.integrity() == "ok"
        before = {row.key: row for row in store.rows()}
    assert 10 <= partial < 158
    assert main([*argv, "--store", str(interrupted)]) == 0
    with Store(interrupted, create=False) as store:
        after = {row.key: row for row in store.rows()}
    assert all(after[key] == row for key, row in before.items())
    assert sorted(row.valence for row in after.values()) == list(range(3, 161))
    assert {row.verdict for row in after.values()} == {"certified"} and rows_per_key(interrupted) == 1


def test_two_concurrent_sweeps_share_a_store(tmp_path: Path) -> None:
    path = tmp_path / "shared.db"
    runs = [
        subprocess.Popen(
            [*PYTHON, "sweep", "loop", "-n", span, "--store", str(path), "--workers", "1", "--progress", "never"]
        )
        for span in ("3..70", "40..100")
    ]
    assert [p.wait(timeout=300) for p in runs] == [0, 0]
    found = verdicts(path)
    assert sorted(n for _, n in found) == list(range(3, 101))
    assert set(found.values()) == {"certified"} and rows_per_key(path) == 1
    with Store(path, create=False) as store:
        assert store.integrity() == "ok"


def _dies_on(valence: int, marker: Path | None, *, kill: bool = False) -> Any:
    """A runner whose worker process dies at ``valence`` (every time, or only while ``marker`` does not exist):
    by ``os._exit(3)``, or with ``kill`` by SIGKILL as from ``kill -9`` or the out-of-memory killer."""
    return _Dying(valence, str(marker) if marker else None, kill)


class _Dying:
    def __init__(self, valence: int, marker: str | None, kill: bool = False) -> None:
        self.valence, self.marker, self.kill = valence, marker, kill

    def __call__(self, task: Task) -> dict[str, Any]:
        if task.valence == self.valence:
            if self.marker is None:
                self._die()
            if not os.path.exists(self.marker):
                Path(self.marker).write_text("died once")
                self._die()
        return run_task(task)

    def _die(self) -> None:
        if self.kill:
            os.kill(os.getpid(), signal.SIGKILL)
        os._exit(3)


def _die_at_start(*args: object) -> None:
    os._exit(4)


def test_dead_workers_are_retried_and_hopeless_tasks_recorded(tmp_path: Path) -> None:
    with Store(tmp_path / "s.db") as store:
        summary = sweep(store, tasks("loop", range(3, 12)), workers=2, run=_dies_on(7, tmp_path / "once"))
        assert summary.stored == 9 and summary.counts == {"certified": 9}
        rows = {r.valence: r for r in store.rows()}
        assert rows[7].attempts == 2 and rows[7].verdict == "certified"
    with Store(tmp_path / "t.db") as store:
        summary = sweep(store, tasks("loop", range(3, 12)), workers=2, run=_dies_on(5, None))
        rows = {r.valence: r for r in store.rows()}
        assert rows[5].verdict == "error" and "died" in (rows[5].traceback or "") and rows[5].attempts == 4
        assert re.search(r"attempt 4: alone, its process \d+ exited with status 3", rows[5].traceback or "")
        assert {r.verdict for n, r in rows.items() if n != 5} == {"certified"} and len(rows) == 9
        # only the killer is run alone more than once: the others finish on attempt 1, or 2 if running beside it
        assert all(r.attempts <= 2 for n, r in rows.items() if n != 5)
        assert sum(r.attempts > 1 for n, r in rows.items() if n != 5) <= 1


@pytest.mark.parametrize("workers", [2, 3])
def test_one_worker_death_charges_only_the_tasks_running_beside_it(tmp_path: Path, workers: int) -> None:
    reference, killed = tmp_path / "reference.db", tmp_path / "killed.db"
    work = tasks("loop", range(3, 33))
    with Store(reference) as store:
        sweep(store, work, workers=workers)
    with Store(killed) as store:
        summary = sweep(store, work, workers=workers, run=_dies_on(20, tmp_path / "once", kill=True))
        assert (tmp_path / "once").exists()
        assert summary.stored == 30 and summary.counts == {"certified": 30}
        rows = {r.valence: r for r in store.rows()}
    assert rows[20].attempts == 2
    # the tasks queued when the pool broke are not suspects: they run again in a full pool on attempt 1
    retried = sorted(n for n, r in rows.items() if r.attempts > 1)
    assert 20 in retried and len(retried) <= workers, retried
    assert max(r.attempts for r in rows.values()) == 2
    assert verdicts(killed) == verdicts(reference) and len(rows) == 30 and rows_per_key(killed) == 1
    with Store(reference, create=False) as store:
        assert {r.valence: (r.lambda_, r.mu) for r in store.rows()} == {n: (r.lambda_, r.mu) for n, r in rows.items()}


def test_a_task_that_always_kills_its_worker_is_an_error_row_and_the_rest_certified(tmp_path: Path) -> None:
    with Store(tmp_path / "s.db") as store:
        summary = sweep(store, tasks("loop", range(3, 33)), workers=2, run=_dies_on(20, None, kill=True))
        assert summary.stored == 30 and summary.counts == {"certified": 29, "error": 1}
        rows = {r.valence: r for r in store.rows()}
    killer = rows[20]
    assert killer.verdict == "error" and killer.attempts == 4 and "worker process died" in killer.reason
    trace = killer.traceback or ""
    assert "loop n=20" in trace and "attempt 1: the pool of 2 worker processes it ran in broke" in trace
    for attempt in (2, 3, 4):
        assert re.search(rf"attempt {attempt}: alone, its process \d+ was killed by SIGKILL", trace)
    assert killer.worker.endswith(trace.rsplit("its process ", 1)[1].split()[0])
    others = {n: r for n, r in rows.items() if n != 20}
    assert {r.verdict for r in others.values()} == {"certified"} and len(others) == 29
    # the killer's neighbour in the first pool is retried once; nobody else is charged
    assert sum(r.attempts > 1 for r in others.values()) <= 1 and max(r.attempts for r in others.values()) <= 2


def test_workers_that_die_before_any_task_starts_stop_the_sweep(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(engine, "_init_worker", _die_at_start)
    with Store(tmp_path / "s.db") as store, pytest.raises(RigsubError, match="before starting any task"):
        sweep(store, tasks("loop", range(3, 6)), workers=2)


def test_exceptions_become_error_rows_with_a_traceback(tmp_path: Path) -> None:
    with Store(tmp_path / "s.db") as store:
        sweep(store, [Task("loop", (("alpha", "not-a-number"),), 5, 128, None, 6, "auto")], workers=1)
        row = next(store.rows())
        assert row.verdict == "error" and "not an exact rational" in row.reason
        assert "Traceback" in (row.traceback or "")


def test_dask_backend_gives_the_local_verdicts(tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    dask = pytest.importorskip("dask")
    local, remote = tmp_path / "local.db", tmp_path / "dask.db"
    work = tasks("loop", range(3, 16)) + tasks("midpoint", range(3, 9))
    with Store(local) as store:
        sweep(store, work, workers=2)
    with (
        dask.config.set({"distributed.scheduler.allowed-failures": 1}),
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, host="127.0.0.1", processes=True, dashboard_address=None
        ) as cluster,
        Store(remote) as store,
    ):
        summary = sweep(store, work, workers=2, executor="dask", scheduler=cluster.scheduler_address)
        assert summary.stored == len(work)
        # a worker that dies mid-task: the nanny restarts it and the scheduler runs the task again
        retried = tasks("loop", range(20, 24))
        summary = sweep(
            store,
            retried,
            workers=2,
            executor="dask",
            scheduler=cluster.scheduler_address,
            run=_dies_on(21, tmp_path / "died"),
        )
        assert summary.counts == {"certified": 4} and (tmp_path / "died").exists()
        # ... and the row counts both starts (recorded in the scheduler's task metadata, which outlives the worker);
        # a neighbour may honestly have run twice too, if its result was lost with the worker before it was fetched
        attempts = {r.valence: r.attempts for r in store.rows() if r.valence >= 20}
        assert attempts[21] == 2 and max(attempts.values()) == 2, attempts
        # a task that kills every worker it starts on: KilledWorker after allowed-failures + 1 starts, all counted
        summary = sweep(
            store,
            tasks("loop", range(30, 31)),
            workers=2,
            executor="dask",
            scheduler=cluster.scheduler_address,
            run=_dies_on(30, None),
        )
        assert summary.counts == {"error": 1}
        row = next(r for r in store.rows() if r.valence == 30)
        assert row.verdict == "error" and "KilledWorker" in row.reason and row.attempts == 2
    assert {k: v for k, v in verdicts(remote).items() if k[1] < 20 or k[0] == "midpoint"} == verdicts(local)
    assert verdicts(local)[("midpoint", 3)] == "refuted"


def test_check_store_reports_a_corrupt_certificate(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "s.db"
    assert main(["sweep", "loop", "-n", "3..9", "--store", str(path), "--workers", "1", "--progress", "never"]) == 0
    assert main(["check", "--store", str(path), "--workers", "2", "--progress", "never"]) == 0
    db = sqlite3.connect(path)
    text = zlib.decompress(db.execute("SELECT certificate FROM results WHERE valence = 7").fetchone()[0]).decode()
    data = json.loads(text)
    data["spectrum"]["lambda"]["mid"] = "1*2^-1"
    db.execute("UPDATE results SET certificate = ? WHERE valence = 7", (json.dumps(data),))
    db.execute("UPDATE results SET certificate = ? WHERE valence = 8", (b"\x78\x9c" + b"garbage",))
    db.commit()
    db.close()
    capsys.readouterr()
    _execute(path, "UPDATE results SET verdict = 'refuted' WHERE valence = 4")  # the row no longer says what is proved
    assert main(["check", "--store", str(path), "--json", "--progress", "never"]) == 1
    reports = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    failed = {r["file"]: r["reasons"] for r in reports if not r["ok"]}
    assert set(failed) == {"loop n=4 (0.1.0)", "loop n=7 (0.1.0)", "loop n=8 (0.1.0)"}
    assert "the store row's verdict is 'refuted', its certificate says 'certified'" in failed["loop n=4 (0.1.0)"][0]


def test_report_flags_a_worse_verdict(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    before, after = tmp_path / "before.db", tmp_path / "after.db"
    for path in (before, after):
        assert main(["sweep", "loop", "-n", "3..8", "--store", str(path), "--workers", "1", "--progress", "never"]) == 0
    assert main(["report", str(after), "--against", str(before), "--out", str(tmp_path / "r")]) == 0
    _execute(after, "UPDATE results SET verdict = 'inconclusive', reason = 'undecided' WHERE valence = 5")
    capsys.readouterr()
    assert main(["report", str(after), "--against", str(before), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["worse"] == [{"scheme": "loop", "valence": 5}]
    assert main(["report", str(after), "--against", str(before), "--out", str(tmp_path / "r")]) == 1
    text = (tmp_path / "r" / "report.md").read_text()
    assert "| loop | 5 | certified | inconclusive | **worse** |" in text
    assert "| loop | 3..4, 6..8 | - | 5 | - |" in text
    # a refuted valence that is certified the next night contradicts one of them: also worse
    _execute(before, "UPDATE results SET verdict = 'refuted' WHERE valence = 6")
    capsys.readouterr()
    assert main(["report", str(after), "--against", str(before), "--json"]) == 1
    assert [w["valence"] for w in json.loads(capsys.readouterr().out)["worse"]] == [5, 6]


def test_sweep_usage_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    store = str(tmp_path / "s.db")
    assert main(["sweep", "loop", "-n", "3..5", "--store", store, "--workers", "0"]) == 2
    assert "--workers: '0' is not an integer in 1..256 or 'auto'" in capsys.readouterr().err
    assert main(["sweep", "loop", "-n", "3..5", "--store", store, "--workers", "100000"]) == 2
    assert "--workers: '100000' is not an integer in 1..256 or 'auto'" in capsys.readouterr().err
    assert main(["sweep", "loop", "-n", "3..5", "--store", store, "--executor", "dask"]) == 2
    assert "needs --scheduler" in capsys.readouterr().err
    assert main(["sweep", "nope", "-n", "3", "--store", store]) == 2
    assert main(["report", str(tmp_path / "missing.db")]) == 2
    assert "no store" in capsys.readouterr().err
    assert main(["check"]) == 2


@pytest.mark.parametrize(("scheme", "n"), [("loop", 5), ("catmull-clark", 6), ("doo-sabin", 5), ("midpoint", 3)])
def test_task_columns_are_those_its_stored_certificate_says(scheme: str, n: int) -> None:
    """The worker takes a row's columns from the certificate object it wrote; they must be what a reader of the
    stored text recomputes (the checked store binds every row to them)."""
    from rigsub.kernel.model import read_certificate
    from rigsub.sweep.columns import BOUND, certificate_columns

    outcome = run_task(Task(scheme, (), n, 128, None, 6, "auto"))
    assert outcome["certificate"] is not None, outcome["reason"]
    recomputed = certificate_columns(read_certificate(zlib.decompress(outcome["certificate"]).decode()))
    assert {k: outcome[k] for k in BOUND} == recomputed
    assert recomputed["lambda_"] is not None and json.loads(recomputed["lambda_"])
