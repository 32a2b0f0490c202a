"""Worker processes that end when their coordinating process ends, however it ends (SIGTERM, SIGKILL, a crash).

A worker forked by a pool outlives its parent by default: killed coordinators
left workers reparented to PID 1 for minutes, still computing rows nobody
would store. Every worker rigsub starts calls ``bind_to_coordinator`` first:

* on Linux, ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` makes the kernel kill the
  worker the moment the thread that started it exits (rigsub starts its
  workers from the main thread, which exits with the process);
* everywhere, a daemon thread polls ``os.getppid()`` and ends the worker
  within ``POLL_SECONDS`` once it has been reparented (the portable fallback,
  and the guard for a death between fork and prctl).

Workers return plain data and never write the store, so ending them abruptly
loses nothing that was stored; the coordinator's successor recomputes what
they were running.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import multiprocessing
import multiprocessing.context
import os
import signal
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor

PR_SET_PDEATHSIG = 1
"""From <linux/prctl.h>."""
POLL_SECONDS = 0.25
ORPHAN_EXIT = 70
"""The exit status of a worker that ends because its coordinator is gone."""


def worker_binding(context: multiprocessing.context.BaseContext | None = None) -> tuple[int, int | None]:
    """In the coordinator: the arguments of ``bind_to_coordinator`` for workers started by ``context``.

    (this process's pid, the parent a worker must see: this process when it
    forks or spawns its workers itself, unknown (None) behind a fork server).
    """
    method = (context or multiprocessing.get_context()).get_start_method()
    return os.getpid(), (os.getpid() if method in ("fork", "spawn") else None)


def bind_to_coordinator(coordinator: int, parent: int | None) -> None:
    """In a worker, first thing: end this process when its parent (the coordinator, or the fork server between
    them) ends. SIGTERM gets its default action back (the coordinator's handler is inherited by fork)."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        _request_death_signal()
    seen = os.getppid()
    if (parent is not None and seen != parent) or not _exists(coordinator):
        os._exit(ORPHAN_EXIT)  # the coordinator died before the death signal was armed
    threading.Thread(target=_watch, args=(seen,), name="rigsub-lifeline", daemon=True).start()


def _request_death_signal() -> None:
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):  # no prctl: the watching thread alone ends the worker
        pass


def _watch(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(POLL_SECONDS)
    os._exit(ORPHAN_EXIT)


def _exists(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def stop_pool(pool: ProcessPoolExecutor) -> None:
    """In the coordinator, when it stops early (Ctrl-C, SIGTERM, a failure): cancel what has not started and end the
    running workers now, instead of waiting for results that would not be stored."""
    processes = list((getattr(pool, "_processes", None) or {}).values())  # shutdown forgets them
    manager = getattr(pool, "_executor_manager_thread", None)  # and its management thread
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.kill()
    if manager is not None:
        # let the management thread see the dead workers and close its wake-up pipe before the interpreter exits:
        # else Python 3.11's exit hook may write to that pipe while the thread closes it (OSError: Bad file descriptor)
        manager.join(timeout=10)
