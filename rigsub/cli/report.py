"""``rigsub report``: summarise a store, compare it with a previous one, write markdown, JSON and plots."""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
from typing import Any

from rigsub.cli.common import EXIT_OK, EXIT_REFUTED, output_directory
from rigsub.sweep.report import write_report
from rigsub.sweep.store import Store
from rigsub.ui.tables import console, report_tables


def add_parser(sub: Any) -> None:
    """Add ``report`` (a sweep store's summary, comparison with a previous one, markdown and plots) to the
    subcommands."""
    p = sub.add_parser(
        "report",
        help="summarise a store, compare it with a previous one, write markdown and plots",
        description=(
            "Per scheme: the valences certified / refuted / inconclusive / failed, the smallest and largest "
            "spectral gap lambda - mu, the time per valence; with --against, every valence whose verdict or "
            "enclosure changed. With --out, writes report.md, report.json and PNG plots of lambda(n), mu(n), "
            "p*(n) and the time per valence (plots need rigsub[plot])."
        ),
        epilog="Exit codes: 0 nothing got worse, 1 a verdict got worse against --against, 2 usage error.",
    )
    p.add_argument("store", metavar="STORE", help="the store of tonight's sweeps")
    p.add_argument("--against", metavar="PREVIOUS", help="a previous store (last night's) to compare with")
    p.add_argument("--out", metavar="DIR", help="write report.md, report.json and the plots here")
    p.add_argument("--json", action="store_true", help="the report and the worse valences as one JSON object")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Summarise a store (read-only), compare it with ``--against``, write report.md, report.json and plots with
    ``--out``; exit 1 when a verdict got worse."""
    out = output_directory(args.out) if args.out else None
    if out is not None and importlib.util.find_spec("matplotlib") is None:
        print(
            "rigsub: note: matplotlib is not installed, so the report has no plots (pip install 'rigsub[plot]')",
            file=sys.stderr,
        )
    with Store(args.store, read_only=True) as store:
        if args.against:
            with Store(args.against, read_only=True) as previous:
                text, summaries, changes = write_report(store, previous, out)
        else:
            text, summaries, changes = write_report(store, None, out)
    if args.json:
        print(json.dumps({"report": text, "worse": [c.valence for c in changes or [] if c.worse]}))
    else:
        console().print(report_tables(summaries, changes))
        if out is not None:
            print(f"wrote {out / 'report.md'}")
    return EXIT_REFUTED if any(c.worse for c in changes or []) else EXIT_OK
