"""Benchmark of the spectral stage against the float64 baseline (benchmarks/baseline.py) in the same run.

1. Per block: rigsub's certified block spectra (all blocks j = 0..n/2 of one valence) against
   ``numpy.linalg.eig`` on the same blocks, for n = 5, 50, 500.
2. End to end: ``rigsub spectrum loop --valence 3..200`` (in this process, caches warm after a first run; and
   once in a fresh process) against the float program over the same valences, repeats interleaved.

    python benchmarks/bench_eigen.py [--repeats 5] [--range 3..200]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

import numpy as np
from baseline import FloatProgram
from timing import command_time, machine, samples, spread

from rigsub.analysis.blocks import block_spectra
from rigsub.approx.float_blocks import float_blocks
from rigsub.cli import parse_valences
from rigsub.kernel.balls import DEFAULT_PRECISION, precision
from rigsub.schemes import get_scheme
from rigsub.subdivision.matrix import SubdivisionMatrix, build_subdivision_matrix
from rigsub.subdivision.symmetry.rotation import RotationSymmetry


def eigen_rows(repeats: int) -> list[str]:
    rows = [
        "| scheme | n | blocks | certified / block | numpy / block | ratio |",
        "|---|---:|---:|---:|---:|---:|",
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
                t_np += samples(floating, 1)
            k = len(blocks)
            ratio = statistics.median(t_cert) / statistics.median(t_np)
            rows.append(
                f"| {name} | {n} | {k} | {spread(t_cert, 1e6 / k, 'µs', 0)} | {spread(t_np, 1e6 / k, 'µs', 0)} | "
                f"{ratio:.1f} |"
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
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "rigsub", *argv], check=True, capture_output=True)
    cold = time.perf_counter() - start
    ratio = statistics.median(t_rigsub) / statistics.median(t_float)
    return [
        f"| `rigsub spectrum loop --valence {span}` | time | ratio to float64 |",
        "|---|---:|---:|",
        f"| rigsub, warm (in process) | {spread(t_rigsub)} | **{ratio:.2f}** |",
        f"| rigsub, fresh process (imports, factorisation) | {cold:.2f} s | {cold / statistics.median(t_float):.2f} |",
        f"| float64 program (baseline.py), one eig per block | {spread(t_float)} | 1 |",
        f"| float64 program, one stacked eig per valence | {spread(t_batched)} | "
        f"{statistics.median(t_batched) / statistics.median(t_float):.2f} |",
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
