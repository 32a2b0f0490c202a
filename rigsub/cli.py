"""Commands: parsing, readable tables, progress, JSON lines and exit codes. No mathematics here."""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import json
import math
import os
import signal
import stat
import sys
import tempfile
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from rich import box
from rich.console import Console, Group
from rich.table import Table

from rigsub.analysis.certify import DEFAULT_DEPTH, METHODS, CertifyResult, certify_valence
from rigsub.analysis.spectrum import CERTIFIED, INCONCLUSIVE, REFUTED, SpectrumResult, analyse_spectrum
from rigsub.certificate import build_certificate, write_certificate
from rigsub.check.report import CheckReport
from rigsub.kernel.balls import DEFAULT_PRECISION
from rigsub.kernel.errors import RigsubError
from rigsub.options import MAX_VALENCE, checked_depth, checked_precision, checked_valence
from rigsub.schemes import SCHEMES, Scheme, get_scheme, scheme_names
from rigsub.subdivision.differences import difference_schemes
from rigsub.sweep.checking import check_items, file_items, store_items
from rigsub.sweep.engine import pending, sweep, workers_from
from rigsub.sweep.report import Change, Summary, write_report
from rigsub.sweep.store import Store, canonical_params
from rigsub.sweep.tasks import Task
from rigsub.ui.progress import MODES, Reporter
from rigsub.ui.text import degrade_standard_streams, for_stream
from rigsub.version import __version__, versions

EXIT_OK = 0
EXIT_REFUTED = 1
EXIT_USAGE = 2
EXIT_INCONCLUSIVE = 3
EXIT_PIPE_CLOSED = 141
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread and handled like Ctrl-C: work stops, what was stored stays."""


def _console() -> Console:
    """A terminal's own width; piped into a file or a log, wide enough that no table cell is cut."""
    return Console() if sys.stdout.isatty() else Console(width=240)


def parse_valences(text: str) -> list[int]:
    """'7', '3..50' or '3..10,12,20..25' -> sorted distinct valences.

    >>> parse_valences("3..5,9,4")
    [3, 4, 5, 9]
    """
    accepted = "accepted: N, A..B or a comma-separated list such as 3..10,12,20..25"
    values: set[int] = set()
    parts = text.split(",")
    for part in parts:
        item = part.strip()
        if not item:
            raise RigsubError(f"malformed valence range '{text}': empty item ({accepted})")
        if ".." in item:
            lo_text, _, hi_text = item.partition("..")
            lo, hi = _valence(lo_text, text, accepted), _valence(hi_text, text, accepted)
            if lo > hi:
                raise RigsubError(f"malformed valence range '{item}': {lo} > {hi} ({accepted})")
            values.update(range(lo, hi + 1))
        else:
            values.add(_valence(item, text, accepted))
    return sorted(values)


def _valence(token: str, text: str, accepted: str) -> int:
    token = token.strip()
    if not token.isdigit():
        raise RigsubError(f"malformed valence range '{text}': '{token}' is not a positive integer ({accepted})")
    value = int(token)
    if value > MAX_VALENCE:
        raise RigsubError(f"valence {value} is too large (at most {MAX_VALENCE})")
    return value


def parse_params(items: Sequence[str] | None) -> dict[str, str]:
    """['alpha=3/8'] -> {'alpha': '3/8'} (values are checked by the scheme)."""
    params: dict[str, str] = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name.strip() or not value.strip():
            raise RigsubError(f"malformed parameter '{item}' (accepted: NAME=VALUE, e.g. alpha=3/8)")
        if name.strip() in params:
            raise RigsubError(f"parameter '{name.strip()}' given twice")
        params[name.strip()] = value.strip()
    return params


def scheme_from_args(args: argparse.Namespace) -> Scheme:
    return get_scheme(args.scheme, parse_params(args.param))


def precision_from_args(args: argparse.Namespace) -> tuple[int, int | None]:
    """(--prec, --max-prec), checked."""
    return checked_precision(args.prec, getattr(args, "max_prec", None), ("--prec", "--max-prec"))


def valences_from_args(args: argparse.Namespace, scheme: Scheme) -> list[int]:
    """--valence, every valence checked against the scheme."""
    return [checked_valence(scheme, n) for n in parse_valences(args.valence)]


def short(ball: Any, digits: int = 8) -> str:
    if ball is None:
        return "-"
    if isinstance(ball, str):
        return "∞" if ball == "inf" else ball
    return str(ball.mid().str(digits, radius=False))


def exit_code(verdicts: Sequence[str]) -> int:
    if REFUTED in verdicts:
        return EXIT_REFUTED
    if INCONCLUSIVE in verdicts:
        return EXIT_INCONCLUSIVE
    return EXIT_OK


@dataclass
class TableRows:
    """A results table kept as text while a command runs: per valence its cells, its verdict and, unless certified,
    a note with the reason. No result object (exact eigenvalues, proofs) outlives its valence, so the memory of a
    long range stays that of its largest valence."""

    cells: list[tuple[str, ...]] = field(default_factory=list)
    verdicts: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def add(self, valence: int, verdict: str, reason: str, cells: tuple[str, ...]) -> None:
        style = {CERTIFIED: "green", REFUTED: "red", INCONCLUSIVE: "yellow"}[verdict]
        self.cells.append((str(valence), *map(for_stream, cells), f"[{style}]{verdict}[/{style}]"))
        self.verdicts.append(verdict)
        if verdict != CERTIFIED:
            self.notes.append(f"n={valence}: {reason}")


def spectrum_cells(r: SpectrumResult) -> tuple[str, ...]:
    """λ, μ, gap, curvature and p* of one valence, as the spectrum table prints them."""
    return short(r.lambda_ball), short(r.mu_ball), short(r.gap, 4), r.curvature, short(r.p_star, 5)


def spectrum_table(rows: TableRows, title: str) -> Table:
    table = Table(title=title, show_lines=False)
    for name in ("n", "λ", "μ", "gap λ-μ", "curvature", "p*", "verdict"):
        table.add_column(for_stream(name), justify="right" if name == "n" else "left")
    for cells in rows.cells:
        table.add_row(*cells)
    if rows.notes:
        table.caption = "\n".join(rows.notes)
    return table


def command_spectrum(args: argparse.Namespace) -> int:
    if args.full and not args.json:
        raise RigsubError("--full lists the eigenvalues in the JSON output: use it with --json")
    scheme = scheme_from_args(args)
    valences = valences_from_args(args, scheme)
    bits, top = precision_from_args(args)
    rows = TableRows()
    with Reporter(len(valences), f"spectrum {scheme.label()}", args.progress) as reporter:
        for n in valences:
            result = analyse_spectrum(scheme, n, prec=bits, max_prec=top)
            rows.add(n, result.verdict, result.reason, spectrum_cells(result))
            reporter.finished(f"n={n}", result.verdict)
            if args.json:
                print(json.dumps(result.to_json(full=args.full)), flush=True)
    if not args.json:
        _console().print(spectrum_table(rows, f"Spectrum of {scheme.label()} (Reif's conditions)"))
    return exit_code(rows.verdicts)


MARK = {
    CERTIFIED: "[green]✓[/green]",
    REFUTED: "[red]✗[/red]",
    INCONCLUSIVE: "[yellow]?[/yellow]",
    "not-applicable": "n/a",
}


def certify_cells(r: CertifyResult) -> tuple[str, ...]:
    """λ, μ and the mark of every check and injectivity method of one valence, as the certify table prints them."""
    methods = r.injectivity_methods
    return (
        short(r.spectrum.lambda_ball, 6),
        short(r.spectrum.mu_ball, 6),
        MARK.get(r.checks["spectrum"].verdict, "-"),
        MARK.get(r.checks["regularity"].verdict, "-"),
        *(MARK.get(methods[m].verdict, "-") if m in methods else "-" for m in ("cor-4.3", "winding", "cones")),
    )


def certify_table(rows: TableRows, title: str, directory: Path | None) -> Table:
    table = Table(title=title, box=box.SIMPLE_HEAD)
    for name in ("n", "λ", "μ", "spec", "reg", "4.3", "wind", "cone", "verdict"):
        table.add_column(for_stream(name), justify="right" if name == "n" else "left", no_wrap=name == "verdict")
    for cells in rows.cells:
        table.add_row(*cells)
    notes = ([f"certificates: {directory}/"] if directory is not None else []) + rows.notes
    if notes:
        table.caption = "\n".join(notes)
    return table


def certify_options(args: argparse.Namespace) -> tuple[Scheme, list[int], int, int | None]:
    """(scheme, valences, --prec, --max-prec) of certify and sweep, every value checked."""
    scheme = scheme_from_args(args)
    valences = valences_from_args(args, scheme)
    bits, top = precision_from_args(args)
    checked_depth(args.depth, "--depth")
    return scheme, valences, bits, top


def output_directory(text: str, option: str = "--out") -> Path:
    """The directory an option names, created if missing; a file is written into it and removed before any work
    starts, so that no work is lost to an output that cannot be written (certificate names are bounded too)."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise RigsubError(f"{option} '{text}' is a file; give a directory (created if missing)")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise RigsubError(f"{option} '{text}': cannot create the directory ({err.strerror})") from None
    _writable(path, f"{option} '{text}'")
    return path


def _writable(folder: Path, what: str) -> None:
    """Write a file into ``folder`` and remove it: permissions, a read-only file system, a full disk (os.access
    misses some of them, and says yes to root)."""
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".rigsub-write-test-"):
            pass
    except OSError as err:
        raise RigsubError(f"{what}: cannot write into the directory '{folder}' ({err.strerror})") from None


def command_certify(args: argparse.Namespace) -> int:
    scheme, valences, bits, top = certify_options(args)
    out = None if args.no_certificates else output_directory(args.out)
    rows = TableRows()
    written: Path | None = None
    with Reporter(len(valences), f"certify {scheme.label()}", args.progress) as reporter:
        for n in valences:
            result = certify_valence(scheme, n, prec=bits, max_prec=top, depth=args.depth, method=args.method)
            if out is not None and result.proofs is not None:
                path = write_certificate(build_certificate(result, scheme.patch_layout), out)
                result = replace(result, certificate_path=str(path))
                written = path.parent
            rows.add(n, result.verdict, result.reason, certify_cells(result))
            reporter.finished(f"n={n}", result.verdict)
            if args.json:
                print(json.dumps(result.to_json()), flush=True)
    if not args.json:
        _console().print(certify_table(rows, f"C1 certificates for {scheme.label()}", written))
    return exit_code(rows.verdicts)


def printable(text: str) -> str:
    """Text with control and invisible characters escaped, so that no name can pose as another ('loop\\u200b')."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def _binding_mark(report: CheckReport) -> str:
    if report.bound is True:
        return "rigsub's rules"
    if report.bound is None and report.binding:
        return "[yellow]user-defined: rules as recorded[/yellow]"
    if report.bound is False:
        return "[red]rules differ[/red]"
    return "-"


def command_check(args: argparse.Namespace) -> int:
    if bool(args.paths) == bool(args.store):
        raise RigsubError("check takes certificate files or directories, or --store FILE (one of the two)")
    items = store_items(args.store) if args.store else file_items(args.paths)
    workers = workers_from(args.workers)
    with Reporter(len(items), "check", args.progress) as reporter:

        def finished(name: str, report: CheckReport) -> None:
            reporter.finished(printable(name), "ok" if report.ok else "failed")
            if args.json:
                print(json.dumps({"file": name, **report.to_json()}), flush=True)

        reports = check_items(items, workers, finished)
    failed = sum(not r.ok for r in reports.values())
    if not args.json:
        table = Table(title="Independent check of certificates" + (f" in {args.store}" if args.store else ""))
        for column in ("certificate", "scheme", "n", "claimed", "check", "binding", "reason"):
            table.add_column(column)
        for item in items:
            report = reports[item.name]
            if args.store and report.ok and not args.all:
                continue
            status = "[green]ok[/green]" if report.ok else "[red]FAILED[/red]"
            table.add_row(
                printable(item.name),
                repr(report.scheme) if report.scheme and not report.scheme.isprintable() else (report.scheme or "-"),
                str(report.valence or "-"),
                report.verdict or "-",
                status,
                _binding_mark(report),
                printable("; ".join(report.reasons)) if report.reasons else f"{len(report.verified)} claims re-derived",
            )
        table.caption = f"{len(items) - failed} of {len(items)} certificates check" + (
            "" if not args.store or args.all else " (only failures listed; --all lists every one)"
        )
        _console().print(table)
    return EXIT_OK if failed == 0 else EXIT_REFUTED


def command_sweep(args: argparse.Namespace) -> int:
    scheme, valences, bits, top = certify_options(args)
    if args.scheduler and args.executor != "dask":
        raise RigsubError("--scheduler names a Dask scheduler: use it with --executor dask")
    _store_directory(args.store)
    workers = workers_from(args.workers)
    params = tuple(sorted(scheme.canonical_params().items()))
    tasks = [Task(scheme.name, params, n, bits, top, args.depth, args.method) for n in valences]
    with Store(args.store) as store:
        todo = len(pending(store, tasks))
        with Reporter(todo, f"sweep {scheme.label()}", args.progress) as reporter:

            def finished(task: Task, verdict: str) -> None:
                reporter.finished(f"n={task.valence}", verdict)

            try:
                summary = sweep(
                    store, tasks, workers=workers, executor=args.executor, scheduler=args.scheduler, on_result=finished
                )
            except KeyboardInterrupt as stop:
                raise type(stop)(
                    f"every result stored so far is kept in {args.store} ({reporter.done} from this run); "
                    "run the same command to resume"
                ) from None
        key = canonical_params(dict(params))
        verdicts = {r.valence: r.verdict for r in store.rows(scheme.name) if r.params == key and r.valence in valences}
    counts = Counter(verdicts.values())
    line = ", ".join(f"{v} {counts[v]}" for v in ("certified", "refuted", "inconclusive", "error") if counts[v])
    print(
        f"{scheme.label()}: {len(valences)} valences, {summary.stored} computed now, {summary.skipped} already "
        f"stored, {summary.seconds:.1f} s ({_workers_text(workers, args.executor)}); {line}; store {args.store}"
    )
    return exit_code(["refuted" if v == "error" else v for v in verdicts.values()])


def _store_directory(text: str) -> None:
    """A store's directory must exist (the store itself is created) and take files (the store, its write-ahead
    log), checked before any work."""
    parent = Path(text).parent
    if not parent.is_dir():
        raise RigsubError(f"--store '{text}': the directory '{parent}' does not exist")
    _writable(parent, f"--store '{text}'")


def _workers_text(workers: int, executor: str) -> str:
    if executor == "dask":
        return "Dask cluster"
    return f"{workers} worker{'s' if workers != 1 else ''}, local"


def command_report(args: argparse.Namespace) -> int:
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
        _console().print(report_tables(summaries, changes))
        if out is not None:
            print(f"wrote {out / 'report.md'}")
    return EXIT_REFUTED if any(c.worse for c in changes or []) else EXIT_OK


def report_tables(summaries: Sequence[Summary], changes: Sequence[Change] | None) -> Group:
    table = Table(title="Summary per scheme", box=box.SIMPLE_HEAD)
    for column in ("scheme", "certified", "refuted", "inconclusive", "error", "gap λ-μ", "time per valence"):
        table.add_column(for_stream(column))
    for summary in summaries:
        table.add_row(*map(for_stream, summary.row()))
    parts: list[Any] = [table]
    if changes is not None:
        diff = Table(title=f"Changes against the previous store ({sum(c.worse for c in changes)} worse)")
        for column in ("scheme", "n", "before", "after", "detail"):
            diff.add_column(column)
        for c in changes:
            style = "red" if c.worse else ""
            after = for_stream(c.after)
            diff.add_row(
                c.label,
                str(c.valence),
                for_stream(c.before),
                f"[{style}]{after}[/{style}]" if style else after,
                for_stream(c.detail),
            )
        parts.append(diff if changes else "no verdict or enclosure changed")
    return Group(*parts)


def command_plot(args: argparse.Namespace) -> int:
    scheme = scheme_from_args(args)
    valences = valences_from_args(args, scheme)
    if len(valences) != 1:
        raise RigsubError("plot takes one valence (e.g. --valence 7)")
    n = valences[0]
    bits, _ = precision_from_args(args)
    if args.rings < 1:
        raise RigsubError(f"--rings {args.rings}: draw at least one ring (accepted: 1 or more)")
    image = _image_path(args.out)
    if scheme.patch_layout is None:
        raise RigsubError(f"'{scheme.name}' has no polynomial pieces to draw (accepted: {', '.join(_drawable())})")
    result = certify_valence(scheme, n, prec=bits)
    if result.proofs is None or result.proofs.cmap is None:
        raise RigsubError(f"no characteristic map at valence {n}: {result.reason}")
    from rigsub.ui.plot import plot_characteristic_map

    title = f"characteristic map of {scheme.label()}, n = {n} ({result.verdict})"
    path = plot_characteristic_map(result.proofs.cmap, scheme.patch_layout, image, title, rings=args.rings)
    print(f"wrote {path} ({result.verdict}: {result.reason})")
    return exit_code([result.verdict])


IMAGE_FORMATS = (".png", ".pdf", ".svg")


def _image_path(text: str) -> Path:
    """The plot's output file: a known image format in an existing, writable directory."""
    path = Path(text)
    if path.suffix.lower() not in IMAGE_FORMATS:
        raise RigsubError(f"--out '{text}': unknown image format (accepted: {', '.join(IMAGE_FORMATS)})")
    folder = path.parent
    if not folder.is_dir():
        raise RigsubError(f"--out '{text}': the directory '{folder}' does not exist")
    _writable(folder, f"--out '{text}'")
    if len(path.name.encode()) > os.pathconf(folder, "PC_NAME_MAX"):
        raise RigsubError(f"--out: the file name is too long ({len(path.name.encode())} bytes)")
    return path


def _drawable() -> list[str]:
    return [name for name in scheme_names() if SCHEMES[name].patch_layout is not None]


def command_schemes(args: argparse.Namespace) -> int:
    table = Table(title="Shipped schemes")
    table.add_column("name")
    table.add_column("parameters")
    table.add_column("description")
    for name in scheme_names():
        cls = SCHEMES[name]
        params = ", ".join(f"{p.name} (default {p.default})" for p in cls.parameters) or "-"
        table.add_row(name, for_stream(params), for_stream(cls.summary))
    _console().print(table)
    return EXIT_OK


def command_differences(args: argparse.Namespace) -> int:
    scheme = get_scheme(args.scheme, parse_params(args.param))
    analysis = difference_schemes(scheme.rules(max(scheme.minimum_valence, 3)))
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
    else:
        title = f"∇-difference schemes of {scheme.label()} (regular stencils; umlauf2005 Thm 2.3-2.5)"
        table = Table(title=for_stream(title))
        for column in ("direction", "scalar", "convex", "convergent", "stencils (new 2i+γ: weight@old offset)"):
            table.add_column(for_stream(column))
        for row in rows:
            marks = ["✓" if row[k] else "✗" for k in ("scalar", "convex", "convergent")]
            text = "\n".join(f"γ={g}: {t}" for g, t in row["stencils"].items()) or row["reason"]
            table.add_row(*map(for_stream, (f"∇{tuple(row['direction'])}", *marks, text)))
        _console().print(table)
    return EXIT_OK if all(r["usable"] for r in rows) else EXIT_INCONCLUSIVE


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(
            EXIT_USAGE,
            f"rigsub: error: {message} (see 'rigsub {self.prog.split()[-1]} --help')\n"
            if " " in self.prog
            else f"rigsub: error: {message} (see 'rigsub --help')\n",
        )


def _add_scheme_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scheme", help=f"scheme name ({', '.join(scheme_names())})")
    p.add_argument(
        "--valence",
        "-n",
        required=True,
        metavar="RANGE",
        help="valences: N, A..B, or a list like 3..10,12,20..25 (every valence is >= 3)",
    )
    p.add_argument(
        "--param",
        "-p",
        action="append",
        metavar="NAME=VALUE",
        help="exact rational parameter, e.g. alpha=3/8 (repeatable; see 'rigsub schemes')",
    )
    p.add_argument(
        "--prec",
        type=int,
        default=DEFAULT_PRECISION,
        metavar="BITS",
        help=f"starting precision in bits (default {DEFAULT_PRECISION}; raised automatically when undecided)",
    )
    p.add_argument(
        "--max-prec",
        type=int,
        default=None,
        metavar="BITS",
        help="largest precision tried before answering inconclusive (default max(4*prec, 1024))",
    )
    p.add_argument(
        "--progress",
        choices=MODES,
        default="auto",
        help="progress on stderr: auto (a bar on a terminal), always (a bar, or one line per item in logs), never",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="rigsub",
        description=(
            "Rigorous verification of C1 smoothness of subdivision surfaces at extraordinary vertices. "
            "Every decision is exact or made with Arb balls (python-flint); verdicts are certified, refuted "
            "(with a witness) or inconclusive (with the reason)."
        ),
        epilog="Exit codes: 0 all certified / ok, 1 some refuted or a check failed, 2 usage error, 3 inconclusive.",
    )
    parser.add_argument("--version", action="version", version=" ".join(f"{k} {v}" for k, v in versions().items()))
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sp = sub.add_parser(
        "spectrum",
        help="certify Reif's spectral conditions, mu and the curvature class for a range of valences",
        description=(
            "Exact subdivision matrix, its Fourier blocks, and certified enclosures of every eigenvalue. "
            "Certifies 1 = lambda_0 > lambda = lambda_1 = lambda_2 > |lambda_3| with lambda real, double, "
            "from blocks 1 and n-1 (umlauf2000 Thm 3.1, Lemma 3.2); reports mu = |lambda_3|, the curvature "
            "class (mu < lambda^2 flat, = bounded, > divergent; umlauf2005 Thm 5.2) and "
            "p* = 2 ln lambda / (2 ln lambda - ln mu) (reif-schroeder2001 Thm 2)."
        ),
        epilog="Exit codes: 0 all certified, 1 some refuted, 2 usage error, 3 some inconclusive.",
    )
    _add_scheme_arguments(sp)
    sp.add_argument(
        "--json", action="store_true", help="one JSON object per valence per line (balls as mid/rad decimals)"
    )
    sp.add_argument(
        "--full", action="store_true", help="with --json: list every eigenvalue with block and multiplicity"
    )
    sp.set_defaults(handler=command_spectrum)
    cp = sub.add_parser(
        "certify",
        help="prove (or refute) C1 at a range of valences and write certificates",
        description=(
            "The whole proof per valence: certified spectrum; the normalised characteristic map from a proved "
            "eigenvector enclosure; regularity (Jacobian's Bézier coefficients, subdivided where needed); "
            "injectivity by umlauf2000 Cor. 4.3 (x_v > 0) and by Zorin's index (winding number of the ring's "
            "boundary); and, for every scheme whose difference schemes are scalar and convex, the cone test on "
            "the control net (umlauf2003 Thm 1), the only method for schemes without polynomial pieces (midpoint). "
            "Precision and depth escalate automatically. One certificate file per valence."
        ),
        epilog="Exit codes: 0 all certified, 1 some refuted, 2 usage error, 3 some inconclusive.",
    )
    _add_scheme_arguments(cp)
    cp.add_argument(
        "--depth",
        type=int,
        default=DEFAULT_DEPTH,
        metavar="D",
        help=(
            f"largest subdivision depth of a Bézier patch or a difference net when a test is undecided "
            f"(default {DEFAULT_DEPTH})"
        ),
    )
    cp.add_argument(
        "--method",
        choices=METHODS,
        default="auto",
        help=(
            "'auto' (default: the Bézier methods where the scheme has polynomial pieces, the cone test where it "
            "has none or where they leave the map undecided), 'all' (every method, to cross-validate), 'bezier' "
            "(Cor. 4.3 on the Bézier pieces), 'winding' (Bézier Jacobian + Zorin's index) or 'cones' (the cone "
            "test on the ∇-differences of the control net). Certificates record which method proved what."
        ),
    )
    cp.add_argument(
        "--out", default="certificates", metavar="DIR", help="directory for certificates (default ./certificates)"
    )
    cp.add_argument("--no-certificates", action="store_true", help="do not write certificate files")
    cp.add_argument("--json", action="store_true", help="one JSON object per valence per line")
    cp.set_defaults(handler=command_certify)
    ck = sub.add_parser(
        "check",
        help="re-verify certificates with the independent checker",
        description=(
            "Re-derives every claim of each certificate from its exact scheme definition: rebuilds S, locates "
            "every eigenvalue (Pellet), encloses lambda and the eigenvector again (Krawczyk), recomputes the "
            "characteristic map with its own polynomial pieces, and re-proves every recorded sign and winding piece. "
            "It never trusts a recorded verdict."
        ),
        epilog="Exit codes: 0 every file checks, 1 some file fails (the reason is printed), 2 usage error.",
    )
    ck.add_argument("paths", nargs="*", metavar="FILE_OR_DIR", help="certificate files or directories of them")
    ck.add_argument("--store", metavar="FILE", help="re-verify every certificate in a sweep store instead")
    ck.add_argument("--all", action="store_true", help="with --store: list every certificate, not only failures")
    ck.add_argument(
        "--workers", default="auto", metavar="N|auto", help="parallel checker processes (default: every core)"
    )
    ck.add_argument("--json", action="store_true", help="one JSON object per certificate per line")
    ck.add_argument("--progress", choices=MODES, default="auto", help="progress on stderr")
    ck.set_defaults(handler=command_check)
    sw = sub.add_parser(
        "sweep",
        help="certify a valence range in parallel into a resumable store",
        description=(
            "Runs certify for every valence of the range that the store does not hold yet (for this scheme, "
            "parameters and rigsub version), in parallel worker processes or on a Dask cluster, and stores each "
            "result and certificate as it finishes (SQLite, WAL mode). Killed at any moment, the same command "
            "resumes where it stopped; two sweeps may share a store. A task that fails is stored as an error "
            "with its traceback and the sweep goes on."
        ),
        epilog="Exit codes: 0 all certified, 1 some refuted or failed, 2 usage error, 3 some inconclusive.",
    )
    _add_scheme_arguments(sw)
    sw.add_argument("--store", required=True, metavar="FILE", help="the result store (created if missing)")
    sw.add_argument("--workers", default="auto", metavar="N|auto", help="worker processes (default: every core)")
    sw.add_argument(
        "--executor", choices=("local", "dask"), default="local", help="local processes (default) or a Dask cluster"
    )
    sw.add_argument("--scheduler", metavar="ADDRESS", help="the Dask scheduler, e.g. tcp://10.0.0.5:8786")
    sw.add_argument("--depth", type=int, default=DEFAULT_DEPTH, metavar="D", help="as for certify")
    sw.add_argument("--method", choices=METHODS, default="auto", help="as for certify (default auto)")
    sw.set_defaults(handler=command_sweep)
    rp = sub.add_parser(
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
    rp.add_argument("store", metavar="STORE", help="the store of tonight's sweeps")
    rp.add_argument("--against", metavar="PREVIOUS", help="a previous store (last night's) to compare with")
    rp.add_argument("--out", metavar="DIR", help="write report.md, report.json and the plots here")
    rp.add_argument("--json", action="store_true", help="the report and the worse valences as one JSON object")
    rp.set_defaults(handler=command_report)
    pl = sub.add_parser(
        "plot",
        help="draw the characteristic map (control net and a few rings) as a PNG",
        description="Draws the control net of the normalised segment with its rotations and a few rings of the "
        "characteristic map (umlauf2000 Fig. 3.1). Needs matplotlib (pip install 'rigsub[plot]').",
    )
    pl.add_argument("scheme", help=f"scheme name ({', '.join(scheme_names())})")
    pl.add_argument("--valence", "-n", required=True, metavar="N", help="one valence")
    pl.add_argument("--param", "-p", action="append", metavar="NAME=VALUE", help="exact rational parameter")
    pl.add_argument("--out", required=True, metavar="FILE.png", help="output image (.png, .pdf or .svg)")
    pl.add_argument("--rings", type=int, default=4, help="number of rings drawn (default 4)")
    pl.add_argument("--prec", type=int, default=DEFAULT_PRECISION, metavar="BITS", help="precision in bits")
    pl.set_defaults(handler=command_plot)
    df = sub.add_parser(
        "differences",
        help="the ∇-difference schemes of a scheme's regular stencils (the cone test's condition 1)",
        description=(
            "For each lattice direction e: whether the ∇_e-differences obey a scalar scheme (1 + z^-e divides "
            "the symbol), its stencils (exact), whether the divided scheme uses convex combinations only and "
            "whether it converges (contractive second differences). Exit 0 when every direction is usable."
        ),
    )
    df.add_argument("scheme", help=f"scheme name ({', '.join(scheme_names())})")
    df.add_argument("--param", "-p", action="append", metavar="NAME=VALUE", help="exact rational parameter")
    df.add_argument("--json", action="store_true", help="one JSON object")
    df.set_defaults(handler=command_differences)
    sc = sub.add_parser("schemes", help="list the shipped schemes and their parameters")
    sc.set_defaults(handler=command_schemes)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; returns its exit code. Output degrades to ASCII on streams that are not UTF-8; a reader that
    goes away (``| head``) ends the command quietly with 141 (128 + SIGPIPE, what a shell reports for a pipe)."""
    degrade_standard_streams()
    previous = _terminate_like_interrupt()
    try:
        code = _run(argv)
        sys.stdout.flush()  # a closed pipe shows here, not in the interpreter's last flush
        return code
    except BrokenPipeError:
        if not _writes_to_pipe(sys.stdout):
            print("rigsub: error: broken pipe", file=sys.stderr)
            return EXIT_USAGE
        _discard_stdout()
        return EXIT_PIPE_CLOSED
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _run(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code) if isinstance(exc.code, int) else EXIT_USAGE
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    handler: Callable[[argparse.Namespace], int] = args.handler
    try:
        return handler(args)
    except RigsubError as err:
        print(f"rigsub: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:
        raise
    except OSError as err:
        print(f"rigsub: error: {err.strerror or err}: {err.filename or ''}".rstrip(": "), file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt as stop:
        what = "terminated (SIGTERM)" if isinstance(stop, Terminated) else "interrupted"
        print(f"rigsub: {what}" + (f": {stop}" if str(stop) else ""), file=sys.stderr)
        return EXIT_TERMINATED if isinstance(stop, Terminated) else EXIT_INTERRUPTED


def _writes_to_pipe(stream: Any) -> bool:
    try:
        mode = os.fstat(stream.fileno()).st_mode
    except (OSError, ValueError, AttributeError):  # no file descriptor (captured, replaced)
        return False
    return stat.S_ISFIFO(mode) or stat.S_ISSOCK(mode)


def _discard_stdout() -> None:
    """Point stdout at /dev/null, so that what is still buffered does not fail again when Python exits."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


def _terminate_like_interrupt() -> signal.Handlers | Callable[..., Any] | int | None:
    """Make SIGTERM raise ``Terminated`` in the main thread (as Ctrl-C raises KeyboardInterrupt); the previous
    handler, to restore, or None when not in the main thread (where no handler can be installed)."""

    def terminate(signum: int, frame: object) -> None:
        raise Terminated()

    try:
        return signal.signal(signal.SIGTERM, terminate)
    except ValueError:
        return None


__all__ = ["__version__", "main", "parse_params", "parse_valences"]
