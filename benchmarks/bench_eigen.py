"""Benchmark of the hot eigen loop: rigsub's certified block spectra against numpy.linalg.eig on the same blocks.

Prints a markdown table (medians over repeats, same process, same matrices):
per valence n and scheme, the number of blocks solved (j = 0..n/2), the
certified and float64 time per block and per valence, and their ratio. Then
the wall time of ``rigsub spectrum loop --valence 3..200``.

    python benchmarks/bench_eigen.py [--repeats 5]
"""

from __future__ import annotations

import argparse

import numpy as np
from timing import command_time, median_time

from rigsub.analysis.blocks import block_spectra
from rigsub.approx.float_blocks import float_blocks
from rigsub.kernel.balls import DEFAULT_PRECISION, precision
from rigsub.schemes import get_scheme
from rigsub.subdivision.matrix import SubdivisionMatrix, build_subdivision_matrix
from rigsub.subdivision.symmetry.rotation import RotationSymmetry


def eigen_rows(repeats: int) -> list[str]:
    rows = [
        "| scheme | n | blocks | certified / block | numpy / block | certified / valence | numpy / valence | ratio |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name in ("loop", "catmull-clark"):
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
            t_cert = median_time(certified, repeats)
            t_np = median_time(floating, repeats)
            k = len(blocks)
            rows.append(
                f"| {name} | {n} | {k} | {1e6 * t_cert / k:.0f} µs | {1e6 * t_np / k:.0f} µs | "
                f"{1e3 * t_cert:.2f} ms | {1e3 * t_np:.2f} ms | {t_cert / t_np:.1f} |"
            )
    return rows


def main_bench() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print("\n".join(eigen_rows(args.repeats)))
    print()
    t = command_time(["spectrum", "loop", "--valence", "3..200", "--json", "--progress", "never"])
    print(f"`rigsub spectrum loop --valence 3..200`: {t:.2f} s")


if __name__ == "__main__":
    main_bench()
