"""Worker processes end with their coordinator, whatever signal ends it; SIGTERM is handled like Ctrl-C and the
interrupted sweep resumes with the same command, without loss or duplicates."""

from __future__ import annotations

import contextlib
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rigsub.cli import main
from rigsub.kernel.errors import RigsubError
from rigsub.sweep.store import Store

pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads process states from /proc")

DRIVER = """
import functools, os, sys, time
from pathlib import Path
import rigsub.cli
from rigsub.sweep import engine
from rigsub.sweep.tasks import run_task

HANG = int(os.environ.get("RIGSUB_TEST_HANG", "0"))
MARK = Path(os.environ.get("RIGSUB_TEST_MARK", "unused"))

def slow(task):
    if task.valence == HANG:  # dies in the pool, then hangs when retried alone (its pid in MARK)
        if not MARK.exists():
            MARK.write_text("")
            os._exit(3)
        MARK.write_text(str(os.getpid()))
        time.sleep(120)
    time.sleep(0.3)
    return run_task(task)

rigsub.cli.sweep.sweep = functools.partial(engine.sweep, run=slow)
sys.exit(rigsub.cli.main(sys.argv[1:]))
"""

ORPHAN = """
import multiprocessing, sys, time
from rigsub.sweep import lifeline

lifeline._request_death_signal = lambda: None  # only the portable watch is left

def child(binding):
    lifeline.bind_to_coordinator(*binding)
    time.sleep(120)

context = multiprocessing.get_context("fork")
process = context.Process(target=child, args=(lifeline.worker_binding(context),))
process.start()
print(process.pid, flush=True)
time.sleep(120)
"""


def _children(pid: int) -> list[int]:
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry.name))
    return found


def _alive(pid: int) -> bool:
    """Running (a zombie has ended: only its exit status waits to be collected)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")


def _all_end(pids: list[int], seconds: float) -> bool:
    deadline = time.time() + seconds
    while time.time() < deadline and any(_alive(p) for p in pids):
        time.sleep(0.05)
    return not any(_alive(p) for p in pids)


def _stored(path: Path) -> int:
    try:
        with Store(path, create=False) as store:
            return store.count()
    except (RigsubError, sqlite3.OperationalError):
        return 0


def _start(argv: list[str], env: dict[str, str] | None = None) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-c", DRIVER, *argv],
        start_new_session=True,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, **(env or {})},
    )


def _end_group(process: subprocess.Popen[str]) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.killpg(process.pid, signal.SIGKILL)
    process.wait()


def _sweep_argv(store: Path) -> list[str]:
    return ["sweep", "loop", "--valence", "3..30", "--store", str(store), "--workers", "2", "--progress", "never"]


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL], ids=["SIGTERM", "SIGKILL"])
def test_pool_workers_end_with_their_coordinator_and_the_sweep_resumes(tmp_path: Path, sig: signal.Signals) -> None:
    store = tmp_path / "s.db"
    process = _start(_sweep_argv(store))
    try:
        deadline = time.time() + 60
        while time.time() < deadline and process.poll() is None and _stored(store) < 2:
            time.sleep(0.05)
        workers = _children(process.pid)
        assert process.poll() is None and len(workers) == 2, "the sweep ended before it could be killed"
        process.send_signal(sig)
        process.wait(timeout=30)
        assert _all_end(workers, 5), f"workers still running after their coordinator got {sig.name}"
    finally:
        _end_group(process)
    assert process.stderr is not None
    err = process.stderr.read()
    if sig == signal.SIGTERM:
        assert process.returncode == 143
        assert err.count("\n") == 1 and "Traceback" not in err
        assert err.startswith("rigsub: terminated (SIGTERM): every result stored so far is kept in")
        assert err.rstrip().endswith("run the same command to resume")
    else:
        assert process.returncode == -signal.SIGKILL
    partial = _stored(store)
    assert 2 <= partial < 28
    assert main(_sweep_argv(store)) == 0  # the same command, with the ordinary runner
    with Store(store, create=False) as resumed:
        rows = list(resumed.rows())
        assert resumed.integrity() == "ok"
    assert sorted(r.valence for r in rows) == list(range(3, 31))  # every valence once: nothing lost, no duplicate
    assert {r.verdict for r in rows} == {"certified"}


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL], ids=["SIGTERM", "SIGKILL"])
def test_a_task_retried_alone_ends_with_its_coordinator(tmp_path: Path, sig: signal.Signals) -> None:
    store, mark = tmp_path / "s.db", tmp_path / "isolated.pid"
    process = _start(_sweep_argv(store), {"RIGSUB_TEST_HANG": "30", "RIGSUB_TEST_MARK": str(mark)})
    try:
        deadline = time.time() + 60
        while time.time() < deadline and process.poll() is None and not (mark.exists() and mark.read_text()):
            time.sleep(0.05)
        assert process.poll() is None and mark.exists() and mark.read_text(), "no task was retried alone"
        isolated = int(mark.read_text())
        assert _alive(isolated)
        process.send_signal(sig)
        process.wait(timeout=30)
        assert _all_end([isolated], 5), f"the isolated retry still runs after its coordinator got {sig.name}"
    finally:
        _end_group(process)
    assert process.returncode == (143 if sig == signal.SIGTERM else -signal.SIGKILL)


def test_an_orphaned_worker_ends_by_the_portable_watch_alone() -> None:
    """Without the Linux death signal, the watching thread ends a worker whose parent died (within POLL_SECONDS)."""
    parent = subprocess.Popen([sys.executable, "-c", ORPHAN], stdout=subprocess.PIPE, text=True, start_new_session=True)
    try:
        assert parent.stdout is not None
        child = int(parent.stdout.readline())
        time.sleep(0.3)
        assert _alive(child)
        parent.kill()
        parent.wait()
        assert _all_end([child], 5)
    finally:
        _end_group(parent)  # type: ignore[arg-type]
