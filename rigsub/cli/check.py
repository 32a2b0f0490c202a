"""``rigsub check``: the independent checker on certificate files, directories, or every row of a sweep store."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from rigsub.check.report import CheckReport
from rigsub.cli.commands import SUMMARIES
from rigsub.cli.common import EXIT_OK, EXIT_REFUTED, add_progress_argument, workers_option
from rigsub.kernel.errors import RigsubError
from rigsub.schemes.boundary_file import is_boundary_file
from rigsub.schemes.file import load_scheme, parse_toml, read_text
from rigsub.sweep.checking import SchemeFileSource, check_items, file_items, store_items
from rigsub.ui.output import quiet, verbose
from rigsub.ui.progress import Reporter
from rigsub.ui.tables import CheckRow, check_table, console, printable


def add_parser(sub: Any) -> None:
    """Add ``check`` (the independent checker on certificate files, directories or a sweep store) to the subcommands."""
    p = sub.add_parser(
        "check",
        help=SUMMARIES["check"],
        description=(
            "Re-derives every claim of each certificate from its exact scheme definition: rebuilds S, computes "
            "every eigenvalue of every block itself (the recorded ones must contain its enclosures), derives "
            "lambda, mu, the class and any refutation, encloses the eigenvector again (Krawczyk), recomputes the "
            "characteristic map with its own polynomial pieces (once it has proved the regular scheme converges to "
            "them), and re-proves every recorded sign, winding piece "
            "and cone. It never trusts a recorded verdict. Then it binds each certificate to rigsub's shipped "
            "rules: a user-defined scheme's rules are those recorded."
        ),
        epilog=(
            "Exit codes: 0 every file checks, 1 some file fails (the reason is printed), 2 usage error. The last "
            "line says how many checked: 'checked 98 certificates: 98 ok'."
        ),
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
        "--workers", default="auto", metavar="N|auto", help="parallel checker processes, 1..256 (default: every core)"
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
        if is_boundary_file(parse_toml(read_text(Path(args.scheme_file)), args.scheme_file)):
            raise RigsubError(
                f"--scheme-file {args.scheme_file}: a boundary scheme file names one of rigsub's boundary rule "
                "families, and a boundary certificate is bound to that family without --scheme-file"
            )
        scheme = load_scheme(Path(args.scheme_file))  # a bad file is a usage error before any work
        source = SchemeFileSource(read_text(Path(args.scheme_file)), scheme.spec.origin)
    items = store_items(args.store) if args.store else file_items(args.paths)
    workers = workers_option(args.workers)
    in_store = all(item.row is not None for item in items)
    sizes = {item.name: item.row.valence if item.row is not None and in_store else 1 for item in items}
    with Reporter(list(sizes.values()), "check", args.progress, unit="certificates") as reporter:

        def finished(name: str, report: CheckReport) -> None:
            reporter.finished(printable(name), "ok" if report.ok else "failed", size=sizes[name])
            if args.json:
                print(json.dumps({"file": name, **report.to_json()}), flush=True)

        reports = check_items(items, workers, finished, source)
    failed = sum(not r.ok for r in reports.values())
    noun = "certificate" if len(items) == 1 else "certificates"
    summary = f"checked {len(items)} {noun}: {len(items) - failed} ok" + (f", {failed} failed" if failed else "")
    if args.json:
        return EXIT_OK if failed == 0 else EXIT_REFUTED
    if quiet():
        for item in items:
            if not reports[item.name].ok:
                print(f"FAILED {printable(item.name)}: {printable('; '.join(reports[item.name].reasons))}")
        print(summary)
        return EXIT_OK if failed == 0 else EXIT_REFUTED
    every = args.all or verbose() or not args.store
    rows = [_row(item.name, reports[item.name]) for item in items if every or not reports[item.name].ok]
    if rows:
        caption = f"{len(items) - failed} of {len(items)} {noun} check" + (
            "" if every else " (only failures listed; --all lists every one)"
        )
        title = "Independent check of certificates" + (f" in {args.store}" if args.store else "")
        console().print(check_table(rows, title, caption))
    print(summary)
    return EXIT_OK if failed == 0 else EXIT_REFUTED


def _row(name: str, report: CheckReport) -> CheckRow:
    """One certificate's row: its reasons when it fails; the claims re-derived (each, with --verbose) when it checks."""
    if report.reasons:
        reason = "; ".join(report.reasons)
    elif verbose():
        reason = "re-derived: " + "; ".join(report.verified)
    else:
        reason = f"{len(report.verified)} claims re-derived"
    return CheckRow(
        name,
        report.scheme,
        report.valence,
        report.verdict,
        report.ok,
        report.bound,
        report.binding,
        reason,
        report.valence_kind,
    )
