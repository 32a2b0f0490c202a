"""``rigsub check``: the independent checker on certificate files, directories, or every row of a sweep store."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from rigsub.check.report import CheckReport
from rigsub.cli.common import EXIT_OK, EXIT_REFUTED, add_progress_argument
from rigsub.kernel.errors import RigsubError
from rigsub.schemes.file import load_scheme, read_text
from rigsub.sweep.checking import SchemeFileSource, check_items, file_items, store_items
from rigsub.sweep.engine import workers_from
from rigsub.ui.progress import Reporter
from rigsub.ui.tables import CheckRow, check_table, console, printable


def add_parser(sub: Any) -> None:
    """Add ``check`` (the independent checker on certificate files, directories or a sweep store) to the subcommands."""
    p = sub.add_parser(
        "check",
        help="re-verify certificates with the independent checker",
        description=(
            "Re-derives every claim of each certificate from its exact scheme definition: rebuilds S, computes "
            "every eigenvalue of every block itself (the recorded ones must contain its enclosures), derives "
            "lambda, mu, the class and any refutation, encloses the eigenvector again (Krawczyk), recomputes the "
            "characteristic map with its own polynomial pieces, and re-proves every recorded sign, winding piece "
            "and cone. It never trusts a recorded verdict. Then it binds each certificate to rigsub's shipped "
            "rules: a user-defined scheme's rules are those recorded."
        ),
        epilog="Exit codes: 0 every file checks, 1 some file fails (the reason is printed), 2 usage error.",
    )
    p.add_argument("paths", nargs="*", metavar="FILE_OR_DIR", help="certificate files or directories of them")
    p.add_argument("--store", metavar="FILE", help="re-verify every certificate in a sweep store instead")
    p.add_argument("--all", action="store_true", help="with --store: list every certificate, not only failures")
    p.add_argument(
        "--scheme-file",
        metavar="S.toml",
        help="bind every certificate to this scheme file: it checks only if its rules are the file's (with the "
        "certificate's parameters, at its valence)",
    )
    p.add_argument(
        "--workers", default="auto", metavar="N|auto", help="parallel checker processes (default: every core)"
    )
    p.add_argument("--json", action="store_true", help="one JSON object per certificate per line")
    add_progress_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Check every certificate (in parallel), bind each to rigsub's shipped rules, print the table (or one JSON object
    per certificate); exit 0 when every certificate checks, 1 otherwise."""
    if bool(args.paths) == bool(args.store):
        raise RigsubError("check takes certificate files or directories, or --store FILE (one of the two)")
    source = None
    if args.scheme_file:
        scheme = load_scheme(Path(args.scheme_file))  # a bad file is a usage error before any work
        source = SchemeFileSource(read_text(Path(args.scheme_file)), scheme.spec.origin)
    items = store_items(args.store) if args.store else file_items(args.paths)
    workers = workers_from(args.workers)
    with Reporter(len(items), "check", args.progress) as reporter:

        def finished(name: str, report: CheckReport) -> None:
            reporter.finished(printable(name), "ok" if report.ok else "failed")
            if args.json:
                print(json.dumps({"file": name, **report.to_json()}), flush=True)

        reports = check_items(items, workers, finished, source)
    failed = sum(not r.ok for r in reports.values())
    if not args.json:
        rows = []
        for item in items:
            report = reports[item.name]
            if args.store and report.ok and not args.all:
                continue
            reason = "; ".join(report.reasons) if report.reasons else f"{len(report.verified)} claims re-derived"
            rows.append(
                CheckRow(
                    item.name,
                    report.scheme,
                    report.valence,
                    report.verdict,
                    report.ok,
                    report.bound,
                    report.binding,
                    reason,
                )
            )
        caption = f"{len(items) - failed} of {len(items)} certificates check" + (
            "" if not args.store or args.all else " (only failures listed; --all lists every one)"
        )
        title = "Independent check of certificates" + (f" in {args.store}" if args.store else "")
        console().print(check_table(rows, title, caption))
    return EXIT_OK if failed == 0 else EXIT_REFUTED
