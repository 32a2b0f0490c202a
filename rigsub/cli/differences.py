"""``rigsub differences``: the ∇-difference schemes of a scheme's regular stencils (the cone test's condition 1)."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from rigsub.cli.commands import SUMMARIES
from rigsub.cli.common import EXIT_INCONCLUSIVE, EXIT_OK, add_scheme_choice, scheme_from_args
from rigsub.subdivision.differences import difference_schemes
from rigsub.ui.output import quiet
from rigsub.ui.tables import console, plain_table
from rigsub.ui.text import for_stream


def add_parser(sub: Any) -> None:
    """Add ``differences`` (the ∇-difference schemes of a scheme's regular stencils) to the subcommands."""
    p = sub.add_parser(
        "differences",
        help=SUMMARIES["differences"],
        description=(
            "For each lattice direction e: whether the ∇_e-differences obey a scalar scheme (1 + z^-e divides "
            "the symbol), its stencils (exact), whether the divided scheme uses convex combinations only and "
            "whether it converges (contractive second differences). Exit 0 when every direction is usable."
        ),
    )
    add_scheme_choice(p)
    p.add_argument("--json", action="store_true", help="one JSON object")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Derive the ∇_e-difference scheme of each lattice direction (umlauf2005 Thm 2.3–2.5) and print its exact stencils,
    convexity and convergence; exit 0 when every direction is usable by the cone test, 3 otherwise."""
    scheme = scheme_from_args(args)
    analysis = difference_schemes(
        scheme.rules(scheme.valences[0] if scheme.valences else max(scheme.minimum_valence, 3))
    )
    rows: list[dict[str, Any]] = []
    for e, difference in analysis.schemes.items():
        stencils: dict[str, str] = {}
        if difference.mask is not None:
            for gamma, weights in sorted(difference.stencils().items()):
                denominator = math.lcm(*(int(w.q) for w in weights.values()))
                terms = ", ".join(f"{int(w * denominator)}@{k}" for k, w in sorted(weights.items()))
                stencils[f"{gamma}"] = f"({terms})/{denominator}"
        rows.append(
            {
                "direction": list(e),
                "scalar": difference.mask is not None,
                "convex": difference.convex,
                "convergent": difference.convergent() is not None,
                "usable": difference.usable,
                "reason": difference.reason(),
                "stencils": stencils,
            }
        )
    if args.json:
        print(json.dumps({"scheme": scheme.label(), "directions": rows}))
    elif quiet():
        usable = sum(bool(r["usable"]) for r in rows)
        line = f"∇-difference schemes of {scheme.label()}: {usable} of {len(rows)} directions usable by the cone test"
        print(for_stream(line))
    else:
        cells = []
        for row in rows:
            marks = ["✓" if row[k] else "✗" for k in ("scalar", "convex", "convergent")]
            text = "\n".join(f"γ={g}: {t}" for g, t in row["stencils"].items()) or row["reason"]
            cells.append((f"∇{tuple(row['direction'])}", *marks, text))
        title = f"∇-difference schemes of {scheme.label()} (regular stencils; umlauf2005 Thm 2.3-2.5)"
        columns = ("direction", "scalar", "convex", "convergent", "stencils (new 2i+γ: weight@old offset)")
        console().print(plain_table(title, columns, cells))
    return EXIT_OK if all(r["usable"] for r in rows) else EXIT_INCONCLUSIVE
