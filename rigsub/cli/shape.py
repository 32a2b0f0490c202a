"""``rigsub shape``: umlauf2005 §5-6 for a range of valences -- Constraints 6.1 and 6.2, the C2 condition, Thm 5.6's
shapes and the polar-artifact ratio."""

from __future__ import annotations

import argparse
import json
from typing import Any

from rigsub.analysis.shape import ShapeResult, analyse_shape
from rigsub.cli.commands import SUMMARIES
from rigsub.cli.common import (
    EXIT_CODES,
    add_scheme_arguments,
    exit_code,
    precision_from_args,
    scheme_from_args,
    valences_from_args,
)
from rigsub.ui.progress import Reporter
from rigsub.ui.tables import SHAPE_COLUMNS, TableRows, short, show_results

NOTES = ("6.1: μ = λ²; 6.2: μ simple in blocks 0, 2, n-2 only; C2: Thm 5.3; 2λ > 1: polar artifacts",)


def add_parser(sub: Any) -> None:
    """Add ``shape`` (umlauf2005 §5-6: Constraints 6.1 and 6.2, the C2 condition, Thm 5.6's shapes, polar
    artifacts per valence) to the subcommands."""
    p = sub.add_parser(
        "shape",
        help=SUMMARIES["shape"],
        description=(
            "From the certified spectrum, decided exactly or with balls: Constraint 6.1 (mu = lambda^2), Constraint "
            "6.2 (mu a simple eigenvalue of blocks 0, 2 and n-2 and of no other block), the necessary condition for "
            "C2 (Thm 5.3, Remark 5.4), the shapes Thm 5.6 allows (convex points and saddles, convex only, no convex "
            "points), and lambda against the regular lattice's 1/2 (polar artifacts)."
        ),
        epilog=EXIT_CODES,
    )
    add_scheme_arguments(p)
    p.add_argument("--json", action="store_true", help="one JSON object per valence per line (balls as mid/rad)")
    p.set_defaults(handler=run)


def mark(value: bool) -> str:
    """A table cell for a proved fact: a tick when it holds, a cross when it fails."""
    return "✓" if value else "✗"


def cells(r: ShapeResult) -> tuple[str, ...]:
    """λ, μ, 6.1, μ's blocks, 6.2, C2, shapes, 2λ of one valence, as the shape table prints them."""
    s, f = r.spectrum, r.shape
    if f is None:
        return short(s.lambda_ball), short(s.mu_ball), "-", "-", "-", "-", "-", "-"
    return (
        short(s.lambda_ball),
        short(s.mu_ball),
        mark(f.constraint_6_1),
        f.mu_blocks_text(),
        mark(f.constraint_6_2),
        mark(f.c2_necessary),
        f.shapes.value,
        short(f.shrink_ratio, 5),
    )


def run(args: argparse.Namespace) -> int:
    """Analyse the shape of every valence of the range and print the table (or one JSON object per valence); the exit
    code says the worst verdict of the spectra (0 certified, 1 refuted, 3 inconclusive)."""
    scheme = scheme_from_args(args)
    valences = valences_from_args(args, scheme)
    bits, top = precision_from_args(args)
    rows = TableRows()
    with Reporter(valences, f"shape {scheme.label()}", args.progress) as reporter:
        for n in valences:
            result = analyse_shape(scheme, n, prec=bits, max_prec=top)
            rows.add(n, result.verdict, result.reason, cells(result))
            reporter.finished(f"n={n}", result.verdict, size=n)
            if args.json:
                print(json.dumps(result.to_json()), flush=True)
    if not args.json:
        title = f"Shape of {scheme.label()} (umlauf2005 §5-6)"
        show_results(rows, title, SHAPE_COLUMNS, legend=NOTES)
    return exit_code(rows.verdicts)
