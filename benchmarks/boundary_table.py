"""Verdicts of BGZ's boundary/corner rules and of the production rules over k, and the time per k (rigsub.boundary).

Usage: python benchmarks/boundary_table.py [--table K] [--timing K]
"""

from __future__ import annotations

import argparse
import time

from rigsub.boundary import analyse
from rigsub.kernel.errors import RigsubError

RULES: list[tuple[str, str, dict[str, str]]] = [
    ("L Prop5.1", "loop-boundary", {}),
    ("L g=1/4", "loop-boundary", {"gamma": "1/4"}),
    ("L Hoppe", "loop-boundary", {"beta": "5/8", "gamma": "3/8"}),
    ("L prod", "loop-boundary", {"gamma": "3/8"}),
    ("Lc 90", "loop-corner", {"theta": "1/2"}),
    ("Lc 270 s", "loop-corner", {"theta": "3/2", "s": "1/2"}),
    ("Lc 270", "loop-corner", {"theta": "3/2"}),
    ("Lc prod", "loop-corner", {"gamma": "3/8"}),
    ("CC §5.2", "catmull-clark-boundary", {}),
    ("CC prod", "catmull-clark-boundary", {"gamma": "3/8"}),
    ("CCc 90", "catmull-clark-corner", {"theta": "1/2"}),
    ("CCc 270 s", "catmull-clark-corner", {"theta": "3/2", "s": "1/2"}),
    ("CCc 270", "catmull-clark-corner", {"theta": "3/2"}),
    ("CCc prod", "catmull-clark-corner", {"gamma": "3/8"}),
]
SHORT = {"certified": "C", "refuted": "R", "inconclusive": "I"}
OUTCOME = {"smooth": "s", "convex": "v", "concave": "^"}


def cell(kind: str, k: int, params: dict[str, str]) -> str:
    if params.get("beta") == "5/8" and k == 3:  # Hoppe et al.: beta_3 = 1/2 at the regular valence (BGZ §5.1)
        params = {**params, "beta": "1/2"}
    try:
        result = analyse(kind, k, params)
    except RigsubError:
        return "E"
    return SHORT[result.verdict] + (OUTCOME.get(result.outcome or "", ""))


def table(kmax: int) -> None:
    print("| k | " + " | ".join(name for name, _, _ in RULES) + " |")
    print("|---|" + "---|" * len(RULES))
    for k in range(1, kmax + 1):
        print(f"| {k} | " + " | ".join(cell(kind, k, dict(p)) for _, kind, p in RULES) + " |", flush=True)


def timing(kmax: int) -> None:
    print("| k | loop-boundary s | verdict | catmull-clark-boundary s | verdict |")
    print("|---|---|---|---|---|")
    analyse("loop-boundary", 3)
    analyse("catmull-clark-boundary", 3)
    for k in range(1, kmax + 1):
        row = [str(k)]
        for kind in ("loop-boundary", "catmull-clark-boundary"):
            start = time.perf_counter()
            result = analyse(kind, k)
            row += [f"{time.perf_counter() - start:.2f}", result.verdict]
        print("| " + " | ".join(row) + " |", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--table", type=int, default=20)
    parser.add_argument("--timing", type=int, default=50)
    args = parser.parse_args()
    if args.table:
        table(args.table)
    if args.timing:
        timing(args.timing)


if __name__ == "__main__":
    main()
