"""Run a sweep: the valences not yet stored, in parallel worker processes or on a Dask cluster, stored as they finish.

The coordinating process is the only writer of the store; workers return
plain data. A worker that dies takes its task back to the queue: locally the
pool is rebuilt and the unfinished tasks are run again a pool's width at a
time, then suspects alone; on Dask the scheduler reschedules it. A task that
still fails after ``retries`` is stored as an error with its traceback, and
the sweep goes on.
"""

from __future__ import annotations

import os
import time
import traceback
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any

from rigsub.core.errors import RigsubError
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


def workers_from(text: str) -> int:
    """'auto' (every core) or a positive integer."""
    if text == "auto":
        return os.cpu_count() or 1
    try:
        count = int(text)
    except ValueError:
        count = 0
    if count < 1:
        raise RigsubError(f"--workers: '{text}' is not a positive integer or 'auto'")
    return count


def run_local(tasks: Sequence[Task], workers: int, sink: Sink, run: Runner = run_task, retries: int = RETRIES) -> None:
    """Run tasks in a pool of worker processes; ``sink`` receives each outcome in the coordinating process.

    When a worker dies the pool breaks for every unfinished task. Those are
    run again in pools of ``workers`` tasks at a time, so a break narrows the
    suspects to one such group; suspects run alone, and a task whose worker
    dies ``retries`` more times is stored as an error.
    """
    if not tasks:
        return
    orphans = _pool_round(list(tasks), workers, sink, run)
    suspects = []
    for start in range(0, len(orphans), workers):
        suspects += _pool_round(orphans[start : start + workers], workers, sink, run, attempt=2)
    for task in suspects:
        for attempt in range(3, retries + 3):
            if not _pool_round([task], 1, sink, run, attempt):
                break
        else:
            trace = f"the worker process running this task died on each of {retries + 2} attempts"
            sink(task, failure("worker process died", trace), retries + 2)


def _pool_round(tasks: list[Task], workers: int, sink: Sink, run: Runner, attempt: int = 1) -> list[Task]:
    """One pool for ``tasks``; returns the tasks whose worker died (the pool breaks for all unfinished ones)."""
    orphans: list[Task] = []
    with ProcessPoolExecutor(max_workers=min(workers, len(tasks))) as pool:
        futures: dict[Future[dict[str, Any]], Task] = {pool.submit(run, task): task for task in tasks}
        try:
            for future in as_completed(futures):
                task = futures[future]
                try:
                    outcome = future.result()
                except BrokenProcessPool:
                    orphans.append(task)
                    continue
                sink(task, outcome, attempt)
        except BaseException:
            for future in futures:
                future.cancel()
            raise
    return orphans


def run_dask(tasks: Sequence[Task], scheduler: str, sink: Sink, run: Runner = run_task, retries: int = RETRIES) -> None:
    """Run tasks on the Dask cluster at ``scheduler`` (requires the extra rigsub[dask]); results come back here."""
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
        futures = client.map(run, list(tasks), pure=False, retries=retries)
        by_key = {f.key: task for f, task in zip(futures, tasks, strict=True)}
        for future in dask_completed(futures):
            task = by_key[future.key]
            try:
                outcome = future.result()
            except Exception as err:  # KilledWorker after the scheduler's retries, or a lost connection
                detail = "".join(traceback.format_exception(err))
                outcome = failure(f"{type(err).__name__}: {err}", detail)
            sink(task, outcome, 1)
    finally:
        client.close()


def sweep(
    store: Store,
    tasks: Iterable[Task],
    *,
    workers: int,
    executor: str = "local",
    scheduler: str | None = None,
    on_result: Callable[[Task, str], None] | None = None,
    run: Runner = run_task,
) -> SweepSummary:
    """Run every task whose result is not stored yet and store each result as it finishes."""
    start = time.perf_counter()
    all_tasks = list(tasks)
    todo = pending(store, all_tasks)
    summary = SweepSummary(skipped=len(all_tasks) - len(todo))

    def sink(task: Task, outcome: dict[str, Any], attempts: int) -> None:
        if store.add(make_row(task, outcome, attempts)):
            summary.stored += 1
            summary.counts[outcome["verdict"]] += 1
        if on_result is not None:
            on_result(task, outcome["verdict"])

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
