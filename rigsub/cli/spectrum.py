"""``rigsub spectrum``: Reif's spectral conditions, mu and the curvature class for a range of valences."""

from __future__ import annotations

import argparse
import json
from typing import Any

from rigsub.analysis.spectrum import SpectrumResult, analyse_spectrum
from rigsub.cli.commands import SUMMARIES
from rigsub.cli.common import (
    EXIT_CODES,
    add_scheme_arguments,
    exit_code,
    precision_from_args,
    scheme_from_args,
    valences_from_args,
)
from rigsub.kernel.errors import RigsubError
from rigsub.ui.progress import Reporter
from rigsub.ui.tables import SPECTRUM_COLUMNS, TableRows, short, show_results


def add_parser(sub: Any) -> None:
    """Add ``spectrum`` (Reif's spectral conditions, mu, the curvature class and p* per valence) to the subcommands."""
    p = sub.add_parser(
        "spectrum",
        help=SUMMARIES["spectrum"],
        description=(
            "Exact subdivision matrix, its Fourier blocks, and certified enclosures of every eigenvalue. "
            "Certifies 1 = lambda_0 > lambda = lambda_1 = lambda_2 > |lambda_3| with lambda real, double, "
            "from blocks 1 and n-1 (umlauf2000 Thm 3.1, Lemma 3.2); reports mu = |lambda_3|, the curvature "
            "class (mu < lambda^2 flat, = bounded, > divergent; umlauf2005 Thm 5.2) and "
            "p* = 2 ln lambda / (2 ln lambda - ln mu) (reif-schroeder2001 Thm 2)."
        ),
        epilog=EXIT_CODES,
    )
    add_scheme_arguments(p)
    p.add_argument("--json", action="store_true", help="one JSON object per valence per line (balls as mid/rad)")
    p.add_argument("--full", action="store_true", help="with --json: list every eigenvalue with block and multiplicity")
    p.set_defaults(handler=run)


def cells(r: SpectrumResult) -> tuple[str, ...]:
    """λ, μ, gap, curvature and p* of one valence, as the spectrum table prints them."""
    return short(r.lambda_ball), short(r.mu_ball), short(r.gap, 4), r.curvature, short(r.p_star, 5)


def run(args: argparse.Namespace) -> int:
    """Analyse the spectrum of every valence of the range and print the table (or one JSON object per valence); the exit
    code says the worst verdict."""
    if args.full and not args.json:
        raise RigsubError("--full lists the eigenvalues in the JSON output: use it with --json")
    scheme = scheme_from_args(args)
    valences = valences_from_args(args, scheme)
    bits, top = precision_from_args(args)
    rows = TableRows()
    with Reporter(valences, f"spectrum {scheme.label()}", args.progress) as reporter:
        for n in valences:
            result = analyse_spectrum(scheme, n, prec=bits, max_prec=top)
            rows.add(n, result.verdict, result.reason, cells(result))
            reporter.finished(f"n={n}", result.verdict, size=n)
            if args.json:
                print(json.dumps(result.to_json(full=args.full)), flush=True)
    if not args.json:
        title = f"Spectrum of {scheme.label()} (Reif's conditions)"
        show_results(rows, title, SPECTRUM_COLUMNS)
    return exit_code(rows.verdicts)
