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
    return statistics.median(samples(fn, repeats))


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


def machine() -> str:
    """The machine and library versions, for the header of every benchmark table."""
    import os
    import platform

    import flint
    import numpy

    model = platform.processor() or platform.machine()
    with contextlib.suppress(OSError), open("/proc/cpuinfo", encoding="utf-8") as info:
        for line in info:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    load = ""
    with contextlib.suppress(OSError):
        load = f", load average {os.getloadavg()[0]:.1f}"
    return (
        f"{model}, {os.cpu_count()} cores{load}; Python {platform.python_version()}, python-flint {flint.__version__}, "
        f"numpy {numpy.__version__}"
    )


def spread(times: list[float], scale: float = 1.0, unit: str = "s", digits: int = 2) -> str:
    """'median (min–max)' of a list of times, multiplied by ``scale``."""
    lo, mid, hi = min(times) * scale, statistics.median(times) * scale, max(times) * scale
    return f"{mid:.{digits}f} {unit} ({lo:.{digits}f}–{hi:.{digits}f})"


def samples(fn: Callable[[], Any], repeats: int) -> list[float]:
    """The wall times of ``repeats`` calls of ``fn``, in seconds."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return times
