"""``rigsub report``: summarise a store, compare it with a previous one, write markdown, JSON and figures."""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
from typing import Any

from rigsub.cli.commands import SUMMARIES
from rigsub.cli.common import EXIT_OK, EXIT_REFUTED, output_directory
from rigsub.sweep.report import build_report
from rigsub.sweep.report_files import write_report
from rigsub.sweep.store import Store
from rigsub.ui.output import quiet
from rigsub.ui.style import FORMATS, formats_from
from rigsub.ui.tables import console, report_tables


def add_parser(sub: Any) -> None:
    """Add ``report`` (summary of a sweep store, comparison with a previous one, markdown, JSON and figures) to the
    subcommands."""
    p = sub.add_parser(
        "report",
        help=SUMMARIES["report"],
        description=(
            "Per scheme: the valences certified / refuted / inconclusive / failed, the smallest and largest "
            "spectral gap lambda - mu, the time per valence (without each worker's first task, which includes its "
            "start-up); with --against, the valences whose verdict or enclosure changed, in ranges, by kind "
            "(worse, missing, better, enclosure, new). With --out, writes report.md, report.json and figures of "
            "lambda(n), mu(n), lambda - mu, p*(n) and the time per valence, and the C1 map of a parameter sweep "
            "(figures need rigsub[plot])."
        ),
        epilog="Exit codes: 0 nothing got worse, 1 a verdict got worse or a stored valence is missing against "
        "--against, 2 usage error.",
    )
    p.add_argument("store", metavar="STORE", help="the store of tonight's sweeps")
    p.add_argument("--against", metavar="PREVIOUS", help="a previous store (last night's) to compare with")
    p.add_argument("--out", metavar="DIR", help="write report.md, report.json and the figures here")
    p.add_argument(
        "--format",
        default="png",
        metavar="LIST",
        help=f"figure formats with --out, comma-separated: {', '.join(FORMATS)} (default png; svg and pdf are "
        "vector, for papers)",
    )
    p.add_argument("--json", action="store_true", help="print the report as one JSON object (as report.json)")
    p.set_defaults(handler=run)


def _summary_line(store: str, report: Any) -> str:
    """--quiet: one line, the valences per verdict over every scheme and, against a previous store, the changes."""
    totals: dict[str, int] = {}
    for summary in report.summaries:
        for verdict, valences in summary.valences.items():
            totals[verdict] = totals.get(verdict, 0) + len(valences)
    counted = ", ".join(f"{verdict} {count}" for verdict, count in sorted(totals.items()) if count) or "no valences"
    changes = "" if report.changes is None else f"; {report.changes_heading()}"
    return f"report of {store}: {counted}{changes}"


def run(args: argparse.Namespace) -> int:
    """Summarise a store (read-only), compare it with ``--against``, write report.md, report.json and figures with
    ``--out``; exit 1 when a verdict got worse or a stored valence is missing."""
    formats = formats_from(args.format)
    out = output_directory(args.out) if args.out else None
    if out is not None and importlib.util.find_spec("matplotlib") is None:
        print(
            "rigsub: note: matplotlib is not installed, so the report has no figures (pip install 'rigsub[plot]')",
            file=sys.stderr,
        )
    with Store(args.store, read_only=True) as store:
        if args.against:
            with Store(args.against, read_only=True) as previous:
                report = build_report(store, previous)
        else:
            report = build_report(store, None)
    if out is not None:
        report = write_report(report, out, formats)
    if args.json:
        print(json.dumps(report.to_json()))
    elif quiet():
        print(_summary_line(args.store, report))
    else:
        console().print(report_tables(report))
        if out is not None:
            print(f"wrote {out / 'report.md'}, report.json and {len(report.figures)} figure files")
    return EXIT_REFUTED if report.alerts() else EXIT_OK
