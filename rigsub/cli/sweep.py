"""``rigsub sweep``: certify a valence range in parallel into a resumable store."""

from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path
from typing import Any

from rigsub.cli.certify import add_method_arguments
from rigsub.cli.commands import SUMMARIES
from rigsub.cli.common import (
    MAX_GRID,
    add_scheme_arguments,
    exit_code,
    precision_from_args,
    schemes_from_args,
    valences_from_args,
    workers_option,
    writable,
)
from rigsub.kernel.errors import RigsubError
from rigsub.options import checked_depth
from rigsub.sweep.engine import pending, sweep
from rigsub.sweep.store import Store, canonical_params
from rigsub.sweep.tasks import Task, task_for
from rigsub.ui.progress import Reporter


def add_parser(sub: Any) -> None:
    """Add ``sweep`` (certify a valence range in parallel into a resumable store) to the subcommands."""
    p = sub.add_parser(
        "sweep",
        help=SUMMARIES["sweep"],
        description=(
            "Runs certify for every valence of the range that the store does not hold yet (for this scheme, "
            "parameters and rigsub version), in parallel worker processes or on a Dask cluster, and stores each "
            "result and certificate as it finishes (SQLite, WAL mode). Killed at any moment, the same command "
            "resumes where it stopped; two sweeps may share a store. A task that fails is stored as an error "
            "with its traceback and the sweep goes on."
        ),
        epilog="Exit codes: 0 all certified, 1 some refuted or failed, 2 usage error, 3 some inconclusive.",
    )
    add_scheme_arguments(
        p,
        "parameter (repeatable): an exact value, or A..B:K for K exact, evenly spaced rationals from A to B; several "
        "ranges sweep their product",
    )
    p.add_argument("--store", required=True, metavar="FILE", help="the result store (created if missing)")
    p.add_argument("--workers", default="auto", metavar="N|auto", help="worker processes, 1..256 (default: every core)")
    p.add_argument(
        "--executor", choices=("local", "dask"), default="local", help="local processes (default) or a Dask cluster"
    )
    p.add_argument("--scheduler", metavar="ADDRESS", help="the Dask scheduler, e.g. tcp://10.0.0.5:8786")
    add_method_arguments(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Certify every valence the store does not hold yet, in parallel, storing each result as it finishes; print one
    summary line; the exit code says the worst verdict (an error counts as refuted)."""
    schemes = schemes_from_args(args)
    scheme = schemes[0]
    valences = valences_from_args(args, scheme)
    bits, top = precision_from_args(args)
    checked_depth(args.depth, "--depth")
    if args.scheduler and args.executor != "dask":
        raise RigsubError("--scheduler names a Dask scheduler: use it with --executor dask")
    if len(schemes) * len(valences) > MAX_GRID:
        raise RigsubError(
            f"{len(valences)} valences times {len(schemes)} parameter points is {len(schemes) * len(valences)} tasks "
            f"(at most {MAX_GRID} in one sweep)"
        )
    _store_directory(args.store)
    workers = workers_option(args.workers)
    tasks = [task_for(s, n, bits, top, args.depth, args.method) for s in schemes for n in valences]
    title = scheme.name if len(schemes) > 1 else scheme.label()
    with Store(args.store) as store:
        todo = [task.valence for task in pending(store, tasks)]
        with Reporter(todo, f"sweep {title}", args.progress) as reporter:

            def finished(task: Task, verdict: str, seconds: float) -> None:
                reporter.finished(f"n={task.valence}", verdict, size=task.valence, seconds=seconds)

            try:
                summary = sweep(
                    store, tasks, workers=workers, executor=args.executor, scheduler=args.scheduler, on_result=finished
                )
            except KeyboardInterrupt as stop:
                raise type(stop)(
                    f"every result stored so far is kept in {args.store} ({reporter.done} from this run); "
                    "run the same command to resume"
                ) from None
        wanted = {(t.scheme, canonical_params(dict(t.params)), t.valence) for t in tasks}
        verdicts = [r.verdict for r in store.rows(tasks[0].scheme) if (r.scheme, r.params, r.valence) in wanted]
    counts = Counter(verdicts)
    line = ", ".join(f"{v} {counts[v]}" for v in ("certified", "refuted", "inconclusive", "error") if counts[v])
    points = f" x {len(schemes)} parameter points" if len(schemes) > 1 else ""
    print(
        f"{title}: {len(valences)} valences{points}, {summary.stored} computed now, {summary.skipped} already "
        f"stored, {summary.seconds:.1f} s ({_workers_text(workers, args.executor)}); {line}; store {args.store}"
    )
    return exit_code(["refuted" if v == "error" else v for v in verdicts])


def _store_directory(text: str) -> None:
    """A store's directory must exist (the store itself is created) and take files (the store, its write-ahead
    log), checked before any work."""
    parent = Path(text).parent
    if not parent.is_dir():
        raise RigsubError(f"--store '{text}': the directory '{parent}' does not exist")
    writable(parent, f"--store '{text}'")


def _workers_text(workers: int, executor: str) -> str:
    if executor == "dask":
        return "Dask cluster"
    return f"{workers} worker{'s' if workers != 1 else ''}, local"
