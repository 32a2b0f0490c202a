"""Benchmark of `rigsub sweep loop --valence 3..1000` against the float64 baseline over the same valences (one core),
with 1 worker, every core, and (--dask) a local Dask cluster of as many workers; time per valence against n with
a linear and a power-law fit.

    python benchmarks/bench_sweep.py [--range 3..1000] [--scheme loop] [--dask]

Issue 14's target: with 2 workers at most 5x the float64 baseline over the same valences (one core). Each run
starts from an empty store in a temporary directory (the command a nightly job runs) and prints markdown tables.
Sweeps are timed by the wall clock and by the CPU time of all their processes (the worker processes included),
the baseline by its CPU time: on a loaded machine the CPU ratio is the one an idle core would give, and the wall
ratio and the speed-ups are only meaningful on an otherwise idle machine (the header prints the load average).
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from baseline import FloatProgram
from timing import command_time, fit_line, machine

from rigsub.cli import parse_valences
from rigsub.sweep.store import Store


@dataclass(frozen=True)
class Timed:
    """A sweep's wall time and the CPU time of every process that ran it (this one and its reaped children: the
    local pool's workers; a Dask cluster's workers are not counted)."""

    wall: float
    cpu: float


def timed_sweep(scheme: str, span: str, store: Path, *extra: str) -> Timed:
    argv = ["sweep", scheme, "--valence", span, "--store", str(store), "--progress", "never", *extra]
    before, children = time.process_time(), resource.getrusage(resource.RUSAGE_CHILDREN)
    wall = command_time(argv, accepted=(0, 1, 3), wall=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = time.process_time() - before + (after.ru_utime - children.ru_utime) + (after.ru_stime - children.ru_stime)
    return Timed(wall, cpu)


def dask_sweep(scheme: str, span: str, store: Path, workers: int) -> Timed | None:
    """The same sweep on a local Dask cluster of ``workers`` single-threaded processes (None without distributed)."""
    try:
        from distributed import LocalCluster
    except ImportError:
        return None
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        return timed_sweep(scheme, span, store, "--executor", "dask", "--scheduler", cluster.scheduler_address)


def main_benchmark() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--range", default="3..1000")
    parser.add_argument("--scheme", default="loop")
    parser.add_argument("--dask", action="store_true", help="also sweep on a local Dask cluster")
    args = parser.parse_args()
    valences = parse_valences(args.range)
    if sum(n >= 50 for n in valences) < 3:
        raise SystemExit("the power-law fit needs at least 3 valences >= 50 in --range (e.g. 3..1000)")
    cores = os.cpu_count() or 1
    print(f"machine: {machine()}\n")
    baseline = FloatProgram(args.scheme, valences).seconds()
    with tempfile.TemporaryDirectory() as tmp:
        t_one = timed_sweep(args.scheme, args.range, Path(tmp) / "one.db", "--workers", "1")
        t_all = timed_sweep(args.scheme, args.range, Path(tmp) / "all.db", "--workers", str(cores))
        t_dask = dask_sweep(args.scheme, args.range, Path(tmp) / "dask.db", cores) if args.dask else None
        with Store(Path(tmp) / "one.db", create=False) as store:
            rows = list(store.rows())
    counts: dict[str, int] = {}
    for row in rows:
        counts[row.verdict] = counts.get(row.verdict, 0) + 1
    verdicts = ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
    print(f"## `rigsub sweep {args.scheme} --valence {args.range}` ({len(rows)} valences: {verdicts})\n")
    print(
        "| CPU ratio to the float64 baseline | wall ratio | run | wall time | CPU time (all its processes) | "
        "speed-up over 1 worker (wall) |"
    )
    print("|---:|---:|---|---:|---:|---:|")
    print(f"| 1 | 1 | float64 baseline (benchmarks/baseline.py, spectra only, one core) | | {baseline:.1f} s | |")
    runs = [("1 worker", t_one), (f"{cores} workers (local processes)", t_all)]
    if t_dask is not None:
        runs.append((f"{cores} Dask workers (LocalCluster; workers' CPU not counted)", t_dask))
    for label, t in runs:
        print(
            f"| **{t.cpu / baseline:.2f}** | {t.wall / baseline:.2f} | {label} | {t.wall:.1f} s | {t.cpu:.1f} s | "
            f"{t_one.wall / t.wall:.2f} |"
        )
    print()
    xs = [float(r.valence) for r in rows]
    ys = [r.seconds for r in rows]
    a, b, r2 = fit_line(xs, ys)
    big = [(x, y) for x, y in zip(xs, ys, strict=True) if x >= 50]
    _, k, r2_log = fit_line([math.log(x) for x, _ in big], [math.log(y) for _, y in big])
    print("| time per valence (1 worker; wall time, as the store records it) | value |")
    print("|---|---:|")
    for lo, hi in ((3, 10), (90, 110), (490, 510), (980, 1000)):
        sample = [y for x, y in zip(xs, ys, strict=True) if lo <= x <= hi]
        if sample:
            print(f"| mean over n = {lo}..{hi} | {1e3 * sum(sample) / len(sample):.1f} ms |")
    print(f"| linear fit t = a + b n | a = {1e3 * a:.1f} ms, b = {1e6 * b:.1f} µs per unit of n, R² = {r2:.3f} |")
    print(f"| power-law fit t ~ n^k (n >= 50) | k = {k:.2f}, R² = {r2_log:.3f} |")


if __name__ == "__main__":
    main_benchmark()
