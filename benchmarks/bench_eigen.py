"""Benchmark of the spectral stage against the float64 baseline (benchmarks/baseline.py) in the same run.

1. End to end: ``rigsub spectrum loop --valence 3..200`` (in this process, caches warm after a first run; and
   once in a fresh process, imports included) against the float program over the same valences, repeats
   interleaved. Issue 14's target: at most 3x the float program (moonshot 2x).
2. Per block: rigsub's certified block spectra (all blocks j = 0..n/2 of one valence) against
   ``numpy.linalg.eig`` on the same blocks, for n = 5, 50, 500. Target: at most 4x at n = 5, 2x at n >= 50.

Times are CPU seconds (benchmarks/timing.py); tables give the median (min–max) and the ratio of the medians.

    python benchmarks/bench_eigen.py [--repeats 5] [--range 3..200]
"""

from __future__ import annotations

import argparse
import statistics

import numpy as np
from baseline import FloatProgram
from timing import command_time, fresh_process_time, machine, samples, spread

from rigsub.analysis.blocks import block_spectra
from rigsub.approx.float_blocks import float_blocks
from rigsub.cli import parse_valences
from rigsub.kernel.balls import DEFAULT_PRECISION, precision
from rigsub.schemes import get_scheme
from rigsub.subdivision.matrix import SubdivisionMatrix, build_subdivision_matrix
from rigsub.subdivision.symmetry.rotation import RotationSymmetry


def eigen_rows(repeats: int) -> list[str]:
    rows = [
        "| ratio to numpy | scheme | n | blocks | certified / block | numpy / block |",
        "|---:|---|---:|---:|---:|---:|",
    ]
    for name in ("loop", "catmull-clark", "doo-sabin", "midpoint"):
        for n in (5, 50, 500):
            matrix = build_subdivision_matrix(get_scheme(name).rules(n))
            blocks = float_blocks(matrix)

            def certified(matrix: SubdivisionMatrix = matrix) -> None:
                with precision(DEFAULT_PRECISION):
                    block_spectra(RotationSymmetry(matrix))

            def floating(blocks: list[np.ndarray] = blocks) -> None:
                for b in blocks:
                    np.linalg.eig(b)

            certified()  # warm the per-scheme symbol factorisation (done once per process)
            t_cert, t_np = [], []
            for _ in range(repeats):
                t_cert += samples(certified, 1)
                t_np += samples(floating, 3)  # more samples of the short float call
            k = len(blocks)
            ratio = statistics.median(t_cert) / statistics.median(t_np)
            rows.append(
                f"| **{ratio:.1f}** | {name} | {n} | {k} | {spread(t_cert, 1e6 / k, 'µs', 0)} | "
                f"{spread(t_np, 1e6 / k, 'µs', 0)} |"
            )
    return rows


def end_to_end(span: str, repeats: int) -> list[str]:
    argv = ["spectrum", "loop", "--valence", span, "--json", "--progress", "never"]
    program = FloatProgram("loop", parse_valences(span))
    command_time(argv)  # warm-up: the symbol's factorisation, done once per process
    t_rigsub, t_float, t_batched = [], [], []
    for _ in range(repeats):
        t_rigsub.append(command_time(argv))
        t_float.append(program.seconds())
        t_batched.append(program.seconds(batched=True))
    cold_cpu, cold_wall = fresh_process_time(argv)
    base = statistics.median(t_float)
    return [
        f"| ratio to float64 | `rigsub spectrum loop --valence {span}` | CPU time |",
        "|---:|---|---:|",
        f"| **{statistics.median(t_rigsub) / base:.2f}** | rigsub, warm (in process) | {spread(t_rigsub)} |",
        f"| {cold_cpu / base:.2f} | rigsub, fresh process (imports, factorisation; wall {cold_wall:.2f} s) | "
        f"{cold_cpu:.2f} s |",
        f"| 1 | float64 program (baseline.py), one eig per block | {spread(t_float)} |",
        f"| {statistics.median(t_batched) / base:.2f} | float64 program, one stacked eig per valence | "
        f"{spread(t_batched)} |",
    ]


def main_bench() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--range", default="3..200")
    args = parser.parse_args()
    print(f"machine: {machine()}\n")
    print("\n".join(end_to_end(args.range, args.repeats)))
    print()
    print("\n".join(eigen_rows(args.repeats)))


if __name__ == "__main__":
    main_bench()
