"""Benchmark of peak memory against the length of a valence range: a range must stay within ~1.5x of its largest
valence alone (caches bounded, nothing kept per valence).

    python benchmarks/bench_memory.py [--command certify] [--scheme loop] [--pairs 3..300:300,3..600:600]

Each run is a fresh Python process (``rigsub COMMAND SCHEME --valence RANGE --no-certificates``, output
discarded) whose peak resident set size is read from ``resource.getrusage(RUSAGE_CHILDREN).ru_maxrss``;
prints a markdown table with the ratio range / largest valence (issue 14's target: at most 1.5).
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import time

from timing import machine

PROBE = """
import contextlib, io, resource, sys
from rigsub.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    code = main(sys.argv[1:])
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
sys.exit(0 if code in (0, 1, 3) else code)
"""


def peak_rss(argv: list[str]) -> tuple[float, float]:
    """(peak resident set size in MB, wall time in s) of ``rigsub argv`` run in a fresh Python process."""
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", PROBE, *argv], capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"rigsub {' '.join(argv)} exited with {done.returncode}: {done.stderr.strip()[-400:]}")
    kilobytes = int(done.stdout.split()[-1])  # ru_maxrss is in kB on Linux
    return kilobytes / 1024, elapsed


def main_benchmark() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--command", default="certify", choices=("certify", "spectrum"))
    parser.add_argument("--scheme", default="loop")
    parser.add_argument("--pairs", default="3..300:300,3..600:600", help="RANGE:VALENCE pairs to compare")
    args = parser.parse_args()
    extra = ["--no-certificates"] if args.command == "certify" else []
    print(f"machine: {machine()}\n")
    print(f"## peak memory of `rigsub {args.command} {args.scheme} --valence RANGE {' '.join(extra)}`\n")
    print("| range / largest valence | range | peak RSS | wall time | largest valence alone | peak RSS | wall time |")
    print("|---:|---|---:|---:|---:|---:|---:|")
    resource.getrusage(resource.RUSAGE_CHILDREN)
    for pair in args.pairs.split(","):
        span, _, single = pair.partition(":")
        base = [args.command, args.scheme, "--progress", "never", *extra, "--valence"]
        range_mb, range_s = peak_rss([*base, span])
        single_mb, single_s = peak_rss([*base, single])
        print(
            f"| **{range_mb / single_mb:.2f}** | {span} | {range_mb:.0f} MB | {range_s:.1f} s | {single} | "
            f"{single_mb:.0f} MB | {single_s:.1f} s |"
        )


if __name__ == "__main__":
    main_benchmark()
