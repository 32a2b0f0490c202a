"""Timing helpers shared by the benchmark scripts (run as ``python benchmarks/bench_*.py``)."""

from __future__ import annotations

import contextlib
import io
import statistics
import time
from collections.abc import Callable, Collection
from typing import Any

from rigsub.cli import main


def median_time(fn: Callable[[], Any], repeats: int) -> float:
    """The median wall time of ``repeats`` calls of ``fn``, in seconds."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def command_time(argv: list[str], accepted: Collection[int] = (0,)) -> float:
    """The wall time of one ``rigsub`` command run in this process (its output discarded), in seconds; stops the
    benchmark when the command exits with a code not in ``accepted``."""
    start = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        code = main(argv)
    elapsed = time.perf_counter() - start
    if code not in accepted:
        raise SystemExit(f"rigsub {' '.join(argv)} exited with {code}")
    return elapsed
