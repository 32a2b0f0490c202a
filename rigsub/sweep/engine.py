"""Run a sweep: the valences not yet stored, in parallel worker processes or on a Dask cluster, stored as they finish.

The coordinating process is the only writer of the store; workers return
plain data. A worker that dies breaks a local pool: the tasks that had not
started run in a fresh pool as if nothing happened, the ones that were
running are retried alone, so only a task that kills its worker is charged;
on Dask the scheduler reschedules the task. A task that still fails after
``retries`` is stored as an error saying how it failed, and the sweep goes
on. ``attempts`` in a row is the attempt on which the task finished.
Every local worker process ends with the coordinating process, however it
ends (``rigsub.sweep.lifeline``); interrupted, the coordinator ends its
workers at once and the rows already stored stay.
"""

from __future__ import annotations

import functools
import multiprocessing
import os
import signal
import socket
import time
import traceback
import uuid
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from multiprocessing.connection import Connection
from typing import Any

from rigsub.kernel.errors import RigsubError
from rigsub.sweep.lifeline import bind_to_coordinator, stop_pool, worker_binding
from rigsub.sweep.store import Store, canonical_params
from rigsub.sweep.tasks import Task, failure, make_row, run_task
from rigsub.version import __version__

Runner = Callable[[Task], dict[str, Any]]
Sink = Callable[[Task, dict[str, Any], int], None]

RETRIES = 2


@dataclass
class SweepSummary:
    """What a sweep did: results stored now, valences skipped (already stored), verdict counts of the new ones."""

    stored: int = 0
    skipped: int = 0
    counts: Counter[str] = field(default_factory=Counter)
    seconds: float = 0.0


def pending(store: Store, tasks: Sequence[Task]) -> list[Task]:
    """The tasks whose result is not in the store yet, largest valence first (the longest tasks start first)."""
    out = []
    done: dict[tuple[str, str], set[int]] = {}
    for task in tasks:
        key = (task.scheme, canonical_params(dict(task.params)))
        if key not in done:
            done[key] = store.done(key[0], key[1], __version__)
        if task.valence not in done[key]:
            out.append(task)
    return sorted(out, key=lambda t: -t.valence)


MAX_WORKERS = 256
"""Most local worker processes of one sweep (each holds its own exact fields and caches)."""


def workers_from(text: str) -> int:
    """'auto' (every core) or an integer in 1..MAX_WORKERS."""
    if text == "auto":
        return os.cpu_count() or 1
    try:
        count = int(text)
    except ValueError:
        count = 0
    if not 1 <= count <= MAX_WORKERS:
        raise RigsubError(f"--workers: '{text}' is not an integer in 1..{MAX_WORKERS} or 'auto'")
    return count


def run_local(tasks: Sequence[Task], workers: int, sink: Sink, run: Runner = run_task, retries: int = RETRIES) -> None:
    """Run tasks in a pool of worker processes; ``sink`` receives each outcome in the coordinating process.

    Every task goes to one pool, whose workers mark a task as running, then
    done (one byte in shared memory). A worker that dies breaks the pool for
    every unfinished task: those not running (not started, or done with their
    result lost in the broken pool) go to a fresh pool of ``workers``
    unchanged (still attempt 1); those that were running (at most
    ``workers``) are the suspects. Each suspect first runs alone in a process
    of its own (attempt 2, 3, ...), so a death there is its own: an innocent
    suspect finishes on attempt 2, and a task whose process dies on
    1 + ``retries`` attempts alone is stored as an error saying how it died.
    """
    todo = list(tasks)
    barren = 0
    while todo:
        unstarted, suspects = _pool_round(todo, workers, sink, run)
        if unstarted and len(unstarted) == len(todo):  # broken before any task started or finished
            barren += 1
            if barren == 3:
                raise RigsubError(f"the worker processes died before starting any task, {barren} pools in a row")
        else:
            barren = 0
        for task in suspects:
            _isolate(task, min(workers, len(todo)), sink, run, retries)
        todo = unstarted


_WORKER: tuple[Any, Runner] | None = None


def _init_worker(started: Any, run: Runner, binding: tuple[int, int | None]) -> None:
    global _WORKER
    bind_to_coordinator(*binding)
    _WORKER = (started, run)


def _run_marked(index: int, task: Task) -> dict[str, Any]:
    """In a pool worker: mark task ``index`` of the round as running (1), run it, mark it as done (2)."""
    assert _WORKER is not None
    started, run = _WORKER
    started[index] = 1
    outcome = run(task)
    started[index] = 2
    return outcome


def _pool_round(tasks: list[Task], workers: int, sink: Sink, run: Runner) -> tuple[list[Task], list[Task]]:
    """One pool for ``tasks`` (attempt 1); if it breaks: (the tasks that had not started, those that were running)."""
    started = multiprocessing.RawArray("b", len(tasks))
    broken: list[int] = []
    futures: dict[Future[dict[str, Any]], int] = {}
    with ProcessPoolExecutor(
        max_workers=min(workers, len(tasks)), initializer=_init_worker, initargs=(started, run, worker_binding())
    ) as pool:
        try:
            for index, task in enumerate(tasks):
                try:
                    futures[pool.submit(_run_marked, index, task)] = index
                except BrokenProcessPool:  # broke already: the rest never reached it
                    broken += range(index, len(tasks))
                    break
            for future in as_completed(futures):
                index = futures[future]
                try:
                    outcome = future.result()
                except BrokenProcessPool:
                    broken.append(index)
                    continue
                except Exception as err:  # the runner raised, or its result could not be sent back
                    outcome = failure(f"{type(err).__name__}: {err}", "".join(traceback.format_exception(err)))
                sink(tasks[index], outcome, 1)
        except BaseException:  # interrupted (Ctrl-C, SIGTERM), or the store failed: end the workers now
            stop_pool(pool)
            raise
    broken.sort()
    # a task done whose result the broken pool lost is not a suspect: it runs again like one not started
    return [tasks[i] for i in broken if started[i] != 1], [tasks[i] for i in broken if started[i] == 1]


def _isolate(task: Task, width: int, sink: Sink, run: Runner, retries: int) -> None:
    """Run a suspect alone until it finishes (attempt 2, 3, ...) or its process has died 1 + ``retries`` times."""
    deaths = [f"attempt 1: the pool of {width} worker processes it ran in broke (a worker died, not necessarily its)"]
    worker = "-"
    for attempt in range(2, retries + 3):
        outcome, pid, exitcode = _run_alone(task, run)
        if outcome is not None:
            sink(task, outcome, attempt)
            return
        worker = f"{socket.gethostname()}:{pid}"
        deaths.append(f"attempt {attempt}: alone, its process {pid} {_death(exitcode)}")
    trace = "\n".join([f"the worker process running {task.label()} died without a result or an exception:", *deaths])
    sink(task, failure(f"worker process died on each of {retries + 2} attempts", trace, worker=worker), retries + 2)


def _run_alone(task: Task, run: Runner) -> tuple[dict[str, Any] | None, int | None, int | None]:
    """Run one task in a process of its own: (its outcome, or None if the process died; its pid; its exit code)."""
    context = multiprocessing.get_context()
    reader, writer = context.Pipe(duplex=False)
    process = context.Process(
        target=_alone_main, args=(run, task, writer, worker_binding(context)), name=f"rigsub {task.label()}"
    )
    process.start()
    writer.close()
    try:
        try:
            outcome: dict[str, Any] | None = reader.recv()
        except EOFError:
            outcome = None
        process.join()
    except BaseException:
        process.terminate()
        process.join()
        raise
    finally:
        reader.close()
    return outcome, process.pid, process.exitcode


def _alone_main(run: Runner, task: Task, writer: Connection, binding: tuple[int, int | None]) -> None:
    bind_to_coordinator(*binding)
    try:
        outcome = run(task)
    except KeyboardInterrupt:  # Ctrl-C reaches the whole process group: the coordinating process stops the sweep
        return
    except Exception as err:  # an error row, as when a pool worker's runner raises
        outcome = failure(f"{type(err).__name__}: {err}", traceback.format_exc())
    try:
        writer.send(outcome)
    except OSError:  # the coordinating process is gone
        pass
    except Exception as err:  # the outcome could not be pickled
        writer.send(failure(f"the result could not be sent back: {type(err).__name__}: {err}", traceback.format_exc()))
    writer.close()


def _death(exitcode: int | None) -> str:
    """How a process ended, from its exit code."""
    if exitcode is None:
        return "ended without an exit status"
    if exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        hint = " (also what the out-of-memory killer sends)" if -exitcode == signal.SIGKILL else ""
        return f"was killed by {name}{hint}"
    return f"exited with status {exitcode}"


STARTS = "rigsub-starts"


def counted_run(run: Runner, task: Task) -> dict[str, Any]:
    """On a Dask worker: record this start in the scheduler's metadata of the running task, then run the task.

    The record is acknowledged before the task starts, so it outlives a
    worker process that dies running it; the scheduler drops it when the
    task is forgotten.
    """
    try:
        from distributed import get_client, get_worker

        get_client().set_metadata([get_worker().get_current_task(), STARTS, uuid.uuid4().hex], True)
    except Exception:  # bookkeeping only: the task runs regardless
        pass
    return run(task)


def run_dask(tasks: Sequence[Task], scheduler: str, sink: Sink, run: Runner = run_task, retries: int = RETRIES) -> None:
    """Run tasks on the Dask cluster at ``scheduler`` (requires the extra rigsub[dask]); results come back here.

    A task whose worker dies is rescheduled by the scheduler (up to its
    ``allowed-failures``, then it fails with KilledWorker). Every start is
    recorded in the scheduler's metadata of the task, so ``attempts`` is the
    number of times the task started (tasks merely queued on a worker that
    died are not counted, unlike the scheduler's own ``suspicious`` count).
    """
    try:
        from distributed import Client
        from distributed import as_completed as dask_completed
    except ImportError:
        raise RigsubError("--executor dask needs Dask's distributed scheduler: pip install 'rigsub[dask]'") from None
    try:
        client = Client(scheduler, timeout="30s")
    except (OSError, TimeoutError) as err:
        raise RigsubError(f"cannot reach the Dask scheduler at '{scheduler}': {err}") from None
    try:
        futures = client.map(functools.partial(counted_run, run), list(tasks), pure=False, retries=retries)
        by_key = {f.key: task for f, task in zip(futures, tasks, strict=True)}
        for future in dask_completed(futures):
            task = by_key[future.key]
            try:
                outcome = future.result()
            except Exception as err:  # KilledWorker after the scheduler's retries, or a lost connection
                detail = "".join(traceback.format_exception(err))
                outcome = failure(f"{type(err).__name__}: {err}", detail)
            try:
                starts = len(client.get_metadata([future.key, STARTS], {}))
            except Exception:  # the scheduler is gone: the outcome is still worth storing
                starts = 1
            sink(task, outcome, max(starts, 1))
    finally:
        client.close()


def sweep(
    store: Store,
    tasks: Iterable[Task],
    *,
    workers: int,
    executor: str = "local",
    scheduler: str | None = None,
    on_result: Callable[[Task, str, float], None] | None = None,
    run: Runner = run_task,
) -> SweepSummary:
    """Run every task whose result is not stored yet and store each result as it finishes; ``on_result`` gets each
    task, its verdict and the seconds it took."""
    start = time.perf_counter()
    all_tasks = list(tasks)
    for task in all_tasks:
        if task.source is not None:
            store.add_scheme(task.scheme, task.source)
    todo = pending(store, all_tasks)
    summary = SweepSummary(skipped=len(all_tasks) - len(todo))

    def sink(task: Task, outcome: dict[str, Any], attempts: int) -> None:
        if store.add(make_row(task, outcome, attempts)):
            summary.stored += 1
            summary.counts[outcome["verdict"]] += 1
        if on_result is not None:
            on_result(task, outcome["verdict"], float(outcome.get("seconds", 0.0)))

    if executor == "local":
        run_local(todo, workers, sink, run)
    elif executor == "dask":
        if not scheduler:
            raise RigsubError("--executor dask needs --scheduler ADDRESS (e.g. tcp://10.0.0.5:8786)")
        run_dask(todo, scheduler, sink, run)
    else:
        raise RigsubError(f"unknown executor '{executor}' (accepted: local, dask)")
    summary.seconds = time.perf_counter() - start
    return summary
