"""Benchmark of check against certify per valence (n = 5, 50, 500, every shipped scheme), and of
`rigsub certify loop -n 3..100` then `rigsub check` on its certificates.

Issue 14's target: check at most half of certify at every n. Per valence: CPU time of ``rigsub.certify`` (the
proof and its certificate as JSON data) and of the checker on that certificate (``rigsub.check``: parse, rebuild,
re-derive), caches warm, medians over ``--repeats`` (one run where a single certify takes over 2 s), with the
spectrum alone beside them; ``--methods`` adds certify with ``--method bezier`` and ``--method cones``. The whole
range is timed by the wall clock (``rigsub check`` runs its checks in worker processes).

    python benchmarks/bench_certify.py [--repeats 3] [--methods]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from collections.abc import Callable
from typing import Any

from timing import command_time, machine, samples

from rigsub import certify, check
from rigsub.analysis.spectrum import analyse_spectrum
from rigsub.schemes import get_scheme


def per_valence(repeats: int, methods: bool) -> list[str]:
    extra = " Bézier (Cor. 4.3) | cone test |" if methods else ""
    rows = [
        f"| check / certify | scheme | n | certify (auto) | check | spectrum only |{extra}",
        "|---:|---|---:|---:|---:|---:|" + ("---:|---:|" if methods else ""),
    ]
    for name in ("loop", "catmull-clark", "doo-sabin", "midpoint"):
        scheme = get_scheme(name)
        for n in (5, 50, 500):
            first = samples(lambda scheme=scheme, n=n: certify(scheme, n), 1)[0]
            result = certify(scheme, n)
            assert result.verdict == "certified", (name, n, result.reason)
            report = check(result.certificate)  # warm both sides' caches
            assert report.ok, (name, n, report.reasons)
            k = repeats if first < 2.0 else 1

            def median(fn: Callable[[], Any], k: int = k) -> float:
                return statistics.median(samples(fn, k))

            t_all = median(lambda scheme=scheme, n=n: certify(scheme, n))
            t_check = median(lambda r=result: check(r.certificate))
            t_spec = median(lambda scheme=scheme, n=n: analyse_spectrum(scheme, n))
            cells = ""
            if methods:
                t_cones = median(lambda scheme=scheme, n=n: certify(scheme, n, method="cones"))
                bezier = "-"
                if scheme.patch_layout is not None:
                    bezier = f"{1e3 * median(lambda scheme=scheme, n=n: certify(scheme, n, method='bezier')):.1f} ms"
                cells = f" {bezier} | {1e3 * t_cones:.1f} ms |"
            rows.append(
                f"| **{t_check / t_all:.2f}** | {name} | {n} | {1e3 * t_all:.1f} ms | {1e3 * t_check:.1f} ms | "
                f"{1e3 * t_spec:.1f} ms |{cells}"
            )
    return rows


def whole_range(repeats: int) -> list[str]:
    cert, chk = [], []
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as out:
            argv = ["certify", "loop", "--valence", "3..100", "--out", out, "--json", "--progress", "never"]
            cert.append(command_time(argv, wall=True))
            chk.append(command_time(["check", out, "--json", "--progress", "never"], wall=True))
    c, k = statistics.median(cert), statistics.median(chk)
    return [
        "| check / certify | command | wall time |",
        "|---:|---|---:|",
        f"| | `rigsub certify loop --valence 3..100` (98 certificates written) | {c:.2f} s |",
        f"| **{k / c:.2f}** | `rigsub check` on those 98 certificates (worker processes) | {k:.2f} s |",
    ]


def main_bench() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--methods", action="store_true", help="also time --method bezier and --method cones")
    args = parser.parse_args()
    print(f"machine: {machine()}\n")
    print("\n".join(per_valence(args.repeats, args.methods)))
    print()
    print("\n".join(whole_range(args.repeats)))


if __name__ == "__main__":
    main_bench()
