"""Benchmark of `rigsub sweep loop --valence 3..1000`: total time with every core and with one worker, time per
valence against n with a linear and a power-law fit.

    python benchmarks/bench_sweep.py [--range 3..1000] [--scheme loop]

Each run starts from an empty store in a temporary directory (the command a nightly job runs) and prints
markdown tables.
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
from pathlib import Path

from timing import command_time

from rigsub.cli import parse_valences
from rigsub.sweep.store import Store


def timed_sweep(scheme: str, span: str, workers: str, store: Path) -> float:
    argv = ["sweep", scheme, "--valence", span, "--store", str(store), "--workers", workers, "--progress", "never"]
    return command_time(argv, accepted=(0, 1, 3))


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


def main_benchmark() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--range", default="3..1000")
    parser.add_argument("--scheme", default="loop")
    args = parser.parse_args()
    if sum(n >= 50 for n in parse_valences(args.range)) < 3:
        raise SystemExit("the power-law fit needs at least 3 valences >= 50 in --range (e.g. 3..1000)")
    cores = os.cpu_count() or 1
    with tempfile.TemporaryDirectory() as tmp:
        t_all = timed_sweep(args.scheme, args.range, "auto", Path(tmp) / "auto.db")
        with Store(Path(tmp) / "auto.db", create=False) as store:
            rows = list(store.rows())
        t_one = timed_sweep(args.scheme, args.range, "1", Path(tmp) / "one.db")
    counts: dict[str, int] = {}
    for row in rows:
        counts[row.verdict] = counts.get(row.verdict, 0) + 1
    print(f"## `rigsub sweep {args.scheme} --valence {args.range}` on {cores} cores\n")
    print("| workers | total | valences | verdicts |")
    print("|---:|---:|---:|---|")
    verdict_text = ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
    print(f"| auto ({cores}) | {t_all:.1f} s | {len(rows)} | {verdict_text} |")
    print(f"| 1 | {t_one:.1f} s | {len(rows)} | |")
    print(f"\nspeed-up of {cores} workers over 1: {t_one / t_all:.2f}\n")
    xs = [float(r.valence) for r in rows]
    ys = [r.seconds for r in rows]
    a, b, r2 = fit_line(xs, ys)
    big = [(x, y) for x, y in zip(xs, ys, strict=True) if x >= 50]
    _, k, r2_log = fit_line([math.log(x) for x, _ in big], [math.log(y) for _, y in big])
    print("| time per valence | value |")
    print("|---|---:|")
    for lo, hi in ((3, 10), (90, 110), (490, 510), (980, 1000)):
        sample = [y for x, y in zip(xs, ys, strict=True) if lo <= x <= hi]
        if sample:
            print(f"| mean over n = {lo}..{hi} | {1e3 * sum(sample) / len(sample):.1f} ms |")
    print(f"| linear fit t = a + b n | a = {1e3 * a:.1f} ms, b = {1e6 * b:.1f} µs per unit of n, R² = {r2:.3f} |")
    print(f"| power-law fit t ~ n^k (n >= 50) | k = {k:.2f}, R² = {r2_log:.3f} |")


if __name__ == "__main__":
    main_benchmark()
