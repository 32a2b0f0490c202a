"""Benchmark of certify (each method) and check per valence (n = 5, 50, 500); `rigsub certify loop -n 3..100`.

Prints markdown tables with medians over repeats (same process, warm caches),
the spectrum-only time beside each, and the ratio check / certify.

    python benchmarks/bench_certify.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile

from timing import command_time, median_time

from rigsub import certify, check
from rigsub.analysis.spectrum import analyse_spectrum
from rigsub.schemes import get_scheme


def per_valence(repeats: int) -> list[str]:
    rows = [
        "| scheme | n | spectrum only | Bézier (Cor. 4.3) | cone test | certify (default: auto) | check | "
        "cones / Bézier |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name in ("loop", "catmull-clark", "doo-sabin", "midpoint"):
        scheme = get_scheme(name)
        for n in (5, 50, 500):
            result = certify(scheme, n)
            assert result.verdict == "certified", (name, n, result.reason)
            check(result.certificate)  # warm both sides' caches
            t_spec = median_time(lambda scheme=scheme, n=n: analyse_spectrum(scheme, n), repeats)
            t_cones = median_time(lambda scheme=scheme, n=n: certify(scheme, n, method="cones"), repeats)
            t_all = median_time(lambda scheme=scheme, n=n: certify(scheme, n), repeats)
            t_check = median_time(lambda r=result: check(r.certificate), repeats)
            if scheme.patch_layout is None:
                bezier, ratio = "-", "-"
            else:
                t_bezier = median_time(lambda scheme=scheme, n=n: certify(scheme, n, method="bezier"), repeats)
                bezier, ratio = f"{1e3 * t_bezier:.1f} ms", f"{t_cones / t_bezier:.2f}"
            rows.append(
                f"| {name} | {n} | {1e3 * t_spec:.1f} ms | {bezier} | {1e3 * t_cones:.1f} ms | {1e3 * t_all:.1f} ms | "
                f"{1e3 * t_check:.1f} ms | {ratio} |"
            )
    return rows


def whole_range(repeats: int) -> list[str]:
    spec, cert, chk = [], [], []
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as out:
            spec.append(command_time(["spectrum", "loop", "--valence", "3..100", "--json", "--progress", "never"]))
            cert.append(
                command_time(["certify", "loop", "--valence", "3..100", "--out", out, "--json", "--progress", "never"])
            )
            chk.append(command_time(["check", out, "--json", "--progress", "never"]))
    s, c, k = (statistics.median(v) for v in (spec, cert, chk))
    return [
        "| command | time |",
        "|---|---:|",
        f"| `rigsub spectrum loop --valence 3..100` | {s:.2f} s |",
        f"| `rigsub certify loop --valence 3..100` (98 certificates written) | {c:.2f} s |",
        f"| `rigsub check` on those 98 certificates | {k:.2f} s ({k / c:.2f} of certify) |",
    ]


def main_bench() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print("\n".join(per_valence(args.repeats)))
    print()
    print("\n".join(whole_range(args.repeats)))


if __name__ == "__main__":
    main_bench()
