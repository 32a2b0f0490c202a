"""Verdicts of BGZ's boundary and corner rules and of the unmodified (production) rules over k, by the tool itself.

Each column is one run of ``rigsub certify SCHEME --valence 1..K --json --no-certificates`` (a subprocess, as a user
runs it); the cell is the verdict (C certified, R refuted, I inconclusive) and the boundary type found (s smooth,
v convex, ^ concave). Prints a markdown table.

    python benchmarks/boundary_table.py [--kmax 20]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

RIGSUB = str(Path(sys.executable).with_name("rigsub"))
RULES: list[tuple[str, str, dict[str, str]]] = [
    ("Loop Prop. 5.1", "loop-boundary", {}),
    ("Loop γ=1/4", "loop-boundary", {"gamma": "1/4"}),
    ("Loop Hoppe", "loop-boundary", {"beta": "5/8", "gamma": "3/8"}),
    ("Loop prod.", "loop-boundary", {"gamma": "3/8"}),
    ("Loop corner 90°", "loop-corner", {"theta": "1/2"}),
    ("Loop corner 270° s=1/2", "loop-corner", {"theta": "3/2", "s": "1/2"}),
    ("Loop corner 270° s=0", "loop-corner", {"theta": "3/2"}),
    ("Loop corner prod.", "loop-corner", {"gamma": "3/8"}),
    ("CC §5.2", "catmull-clark-boundary", {}),
    ("CC prod.", "catmull-clark-boundary", {"gamma": "3/8"}),
    ("CC corner 90°", "catmull-clark-corner", {"theta": "1/2"}),
    ("CC corner 270° s=1/2", "catmull-clark-corner", {"theta": "3/2", "s": "1/2"}),
    ("CC corner 270° s=0", "catmull-clark-corner", {"theta": "3/2"}),
    ("CC corner prod.", "catmull-clark-corner", {"gamma": "3/8"}),
]
"""(column, scheme, parameters). Production rules: Loop's (gamma = 3/8, delta = 1/8) or Catmull-Clark's (gamma = 3/8,
delta1 = delta2 = 1/16, eta1 = eta2 = 1/4) interior edge and face rules next to a cubic B-spline boundary (alpha = 1/8,
beta = 1/2; corners interpolated, alpha = 0), as production libraries do. Hoppe et al. (BGZ §5.1): beta = 5/8 except
beta = 1/2 at k = 3."""
SHORT = {"certified": "C", "refuted": "R", "inconclusive": "I"}
OUTCOME = {"smooth": "s", "convex": "v", "concave": "^"}


def run(scheme: str, params: dict[str, str], valences: str) -> dict[int, str]:
    """One ``rigsub certify`` run: k -> cell."""
    command = [RIGSUB, "certify", scheme, "--valence", valences, "--json", "--no-certificates", "--progress", "never"]
    for key, value in params.items():
        command += ["-p", f"{key}={value}"]
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    if done.returncode not in (0, 1, 3):
        raise SystemExit(f"{' '.join(command)} failed ({done.returncode}): {done.stderr.strip()}")
    cells = {}
    for line in done.stdout.splitlines():
        result = json.loads(line)
        cells[result["faces"]] = SHORT[result["verdict"]] + OUTCOME.get(result["outcome"] or "", "")
    return cells


def column(scheme: str, params: dict[str, str], kmax: int) -> dict[int, str]:
    """The cells of one rule for k = 1..kmax (Hoppe et al.'s beta = 1/2 at k = 3 in a run of its own)."""
    if params.get("beta") != "5/8" or kmax < 3:
        return run(scheme, params, f"1..{kmax}")
    cells = run(scheme, params, ",".join(str(k) for k in range(1, kmax + 1) if k != 3))
    cells.update(run(scheme, {**params, "beta": "1/2"}, "3"))
    return cells


def main() -> None:
    """Print the markdown table."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--kmax", type=int, default=20)
    args = parser.parse_args()
    columns = [column(scheme, params, args.kmax) for _, scheme, params in RULES]
    print("| k | " + " | ".join(name for name, _, _ in RULES) + " |")
    print("|---:|" + ":---:|" * len(RULES))
    for k in range(1, args.kmax + 1):
        print(f"| {k} | " + " | ".join(c.get(k, "-") for c in columns) + " |", flush=True)


if __name__ == "__main__":
    main()
