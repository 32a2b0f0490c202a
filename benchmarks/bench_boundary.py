"""Benchmark of ``certify`` for boundary schemes: time per k, its growth in k, and a float64 eigenvalue baseline.

For loop-boundary and catmull-clark-boundary (defaults, BGZ Prop. 5.1 / §5.2) at k = 1..K: the time of the whole
certified analysis (rigsub.analysis.boundary.certify.analyse_rules: exact S, certified spectrum, map, Thm 4.3, Thm
4.4; the same call ``rigsub certify`` makes), the time of numpy.linalg.eigvals on the same S in float64 (a baseline
that proves nothing), and their ratio. The growth exponent p is the least-squares slope of log(time) against log(k)
over k >= 10 (time ~ k^p). Run in one process after a warm-up (the Bézier conversions are derived once per process).
Times are CPU times of this process (time.process_time, numpy restricted to one thread), so that a machine shared
with other work changes them less than wall-clock times.

    python benchmarks/bench_boundary.py [--kmax 50] [--repeats 3]
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

from rigsub.analysis.boundary.certify import analyse_rules
from rigsub.exact.cyclotomic import exact_ball
from rigsub.schemes.boundary import boundary_scheme
from rigsub.subdivision.boundary.matrix import build_matrix

SCHEMES = ("loop-boundary", "catmull-clark-boundary")
SHOWN = (1, 2, 3, 5, 10, 20, 30, 40, 50)


def float_matrix(kind: str, k: int) -> np.ndarray:
    """S of ``kind`` at k faces in float64 (entries rounded from their exact values)."""
    m = build_matrix(boundary_scheme(kind).boundary_rules(k))
    out = np.zeros((m.size, m.size))
    for i, row in enumerate(m.rows):
        for j, w in row.items():
            out[i, j] = float(exact_ball(w).real.mid())
    return out


def eig_time(matrix: np.ndarray, repeats: int) -> float:
    """Median time of numpy.linalg.eigvals (each sample repeated until it lasts about 50 ms of CPU)."""
    loops = 1
    while True:
        start = time.process_time()
        for _ in range(loops):
            np.linalg.eigvals(matrix)
        if time.process_time() - start > 0.05:
            break
        loops *= 4
    samples = []
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(loops):
            np.linalg.eigvals(matrix)
        samples.append((time.process_time() - start) / loops)
    return statistics.median(samples)


def growth(ks: list[int], times: list[float]) -> float:
    """Least-squares slope of log(time) over log(k) for k >= 10."""
    pairs = [(math.log(k), math.log(t)) for k, t in zip(ks, times, strict=True) if k >= 10]
    if len(pairs) < 2:
        return float("nan")
    mx = statistics.fmean(x for x, _ in pairs)
    my = statistics.fmean(y for _, y in pairs)
    return sum((x - mx) * (y - my) for x, y in pairs) / sum((x - mx) ** 2 for x, _ in pairs)


def main() -> None:
    """Print the markdown tables."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--kmax", type=int, default=50)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    for kind in SCHEMES:
        analyse_rules(boundary_scheme(kind).boundary_rules(3))  # warm-up
    print("| scheme | k | size of S | verdict | certify | numpy eigvals (float64) | ratio |")
    print("|---|---:|---:|---|---:|---:|---:|")
    summary = []
    for kind in SCHEMES:
        ks, times, total = [], [], 0.0
        verdicts: dict[str, int] = {}
        for k in range(1, args.kmax + 1):
            start = time.process_time()
            result = analyse_rules(boundary_scheme(kind).boundary_rules(k))
            elapsed = time.process_time() - start
            ks.append(k)
            times.append(elapsed)
            total += elapsed
            verdicts[result.verdict] = verdicts.get(result.verdict, 0) + 1
            if k in SHOWN or k == args.kmax:
                matrix = float_matrix(kind, k)
                baseline = eig_time(matrix, args.repeats)
                print(
                    f"| {kind} | {k} | {matrix.shape[0]} | {result.verdict} | {elapsed:.3f} s | "
                    f"{1e6 * baseline:.0f} µs | {elapsed / baseline:,.0f} |",
                    flush=True,
                )
        counts = ", ".join(f"{v} {n}" for n, v in sorted(verdicts.items()))
        summary.append(f"| {kind} | 1..{args.kmax} | {total:.1f} s | {growth(ks, times):.2f} | {counts} |")
    print()
    print("| scheme | k | total | growth exponent p (time ~ k^p, k >= 10) | verdicts |")
    print("|---|---|---:|---:|---|")
    print("\n".join(summary))


if __name__ == "__main__":
    main()
