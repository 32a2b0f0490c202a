"""Timing helpers shared by the benchmark scripts (run as ``python benchmarks/bench_*.py``).

Times are CPU seconds of this process (``time.process_time``) unless a helper says otherwise: on a shared machine
CPU time is far less disturbed by other load than wall time, and every ratio is taken between two CPU times
measured in the same run. Sweeps with several worker processes are timed by the wall clock (their point is the
speed-up), and a fresh process by the CPU time of the child (``resource.RUSAGE_CHILDREN``).
"""

from __future__ import annotations

import contextlib
import io
import resource
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Collection
from typing import Any

from rigsub.cli import main


def samples(fn: Callable[[], Any], repeats: int) -> list[float]:
    """The CPU times of ``repeats`` calls of ``fn``, in seconds."""
    times = []
    for _ in range(repeats):
        start = time.process_time()
        fn()
        times.append(time.process_time() - start)
    return times


def median_time(fn: Callable[[], Any], repeats: int) -> float:
    """The median CPU time of ``repeats`` calls of ``fn``, in seconds."""
    return statistics.median(samples(fn, repeats))


def command_time(argv: list[str], accepted: Collection[int] = (0,), wall: bool = False) -> float:
    """The CPU time (the wall time with ``wall``: for commands with worker processes) of one ``rigsub`` command run
    in this process (its output discarded), in seconds; stops the benchmark when the command exits with a code not
    in ``accepted``."""
    clock = time.perf_counter if wall else time.process_time
    start = clock()
    with contextlib.redirect_stdout(io.StringIO()):
        code = main(argv)
    elapsed = clock() - start
    if code not in accepted:
        raise SystemExit(f"rigsub {' '.join(argv)} exited with {code}")
    return elapsed


def fresh_process_time(argv: list[str]) -> tuple[float, float]:
    """(CPU time, wall time) in seconds of ``python -m rigsub argv`` in a fresh process: imports included."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "rigsub", *argv], check=True, capture_output=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), wall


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


def fit_line(xs: list[float], ys: list[float]) -> tuple[float, float, float]:
    """Least squares y = a + b x; returns (a, b, R^2)."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True))
    b = sxy / sxx
    a = my - b * mx
    residual = sum((y - a - b * x) ** 2 for x, y in zip(xs, ys, strict=True))
    total = sum((y - my) ** 2 for y in ys)
    return a, b, 1 - residual / total if total else 1.0
