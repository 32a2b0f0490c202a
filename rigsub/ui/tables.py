"""The tables the commands print: results kept as text while a command runs, rendered with rich."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rich import box
from rich.console import Group
from rich.table import Table

from rigsub.ui.output import console, quiet, verbose
from rigsub.ui.text import for_stream

STYLE = {"certified": "green", "refuted": "red", "inconclusive": "yellow"}
MARK = {
    "certified": "[green]✓[/green]",
    "refuted": "[red]✗[/red]",
    "inconclusive": "[yellow]?[/yellow]",
    "not-applicable": "n/a",
}


def printable(text: str) -> str:
    """Text with control and invisible characters escaped, so that no name can pose as another ('loop\\u200b')."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def short(ball: Any, digits: int = 8) -> str:
    """A ball's midpoint in a few digits (for reading, never for deciding); '∞' for p* = inf, '-' for none."""
    if ball is None:
        return "-"
    if isinstance(ball, str):
        return "∞" if ball == "inf" else ball
    return str(ball.mid().str(digits, radius=False))


@dataclass
class TableRows:
    """A results table kept as text while a command runs: per valence its cells, its verdict and, unless certified,
    a note with the reason. No result object (exact eigenvalues, proofs) outlives its valence, so the memory of a
    long range stays that of its largest valence."""

    cells: list[tuple[str, ...]] = field(default_factory=list)
    verdicts: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def add(
        self,
        valence: int,
        verdict: str,
        reason: str,
        cells: tuple[str, ...],
        details: Sequence[str] = (),
        key: str = "n",
    ) -> None:
        """Add one valence's row: its cells (with characters the stream lacks replaced), the verdict coloured, and a
        note under the table with the reason when it is not certified (with --verbose: always, and the ``details``
        of every check); ``key`` is the valence's name in the note (k for the faces of a boundary vertex)."""
        style = STYLE[verdict]
        self.cells.append((str(valence), *map(for_stream, cells), f"[{style}]{verdict}[/{style}]"))
        self.verdicts.append(verdict)
        if verdict != "certified" or verbose():
            self.notes.append(f"{key}={valence}: {reason}")
        if verbose():
            self.notes.extend(f"    {detail}" for detail in details)


def results_table(rows: TableRows, title: str, columns: Sequence[str]) -> Table:
    """A table of per-valence results (the first column the valence, the last the verdict)."""
    table = Table(title=for_stream(title), box=box.SIMPLE_HEAD)
    for name in columns:
        table.add_column(for_stream(name), justify="right" if name == "n" else "left", no_wrap=name == "verdict")
    for cells in rows.cells:
        table.add_row(*cells)
    return table


def verdict_line(title: str, verdicts: Sequence[str]) -> str:
    """The one line of ``--quiet``: 'C1 certificates for loop: 98 valences, certified 97, inconclusive 1'."""
    counts = Counter(verdicts)
    shown = ", ".join(f"{v} {counts[v]}" for v in ("certified", "refuted", "inconclusive") if counts[v])
    return f"{title}: {len(verdicts)} valence{'s' if len(verdicts) != 1 else ''}, {shown}"


def show_results(
    rows: TableRows, title: str, columns: Sequence[str], notes: Sequence[str] = (), legend: Sequence[str] = ()
) -> None:
    """Print a results table on stdout, below it the ``notes``, each valence's reason (unless certified; every one
    with --verbose) and the ``legend`` of its columns and marks, as wide as the terminal, not the table; or with
    --quiet its verdict line only."""
    if quiet():
        print(for_stream(verdict_line(title, rows.verdicts)))
        return
    out = console()
    out.print(results_table(rows, title, columns))
    for line in (*notes, *rows.notes):
        out.print(for_stream(line), highlight=False, markup=False)
    for line in legend:
        out.print(for_stream(line), style="dim", highlight=False, markup=False)


SPECTRUM_COLUMNS = ("n", "λ", "μ", "gap λ-μ", "curvature", "p*", "verdict")
SHAPE_COLUMNS = ("n", "λ", "μ", "6.1", "μ in blocks", "6.2", "C2", "shapes", "2λ", "verdict")
CERTIFY_COLUMNS = ("n", "λ", "μ", "spec", "reg", "4.3", "wind", "cone", "verdict")
CERTIFY_LEGEND = (
    "λ, μ: the subdominant eigenvalue and |λ₃| (midpoints; enclosures in --json) · spec: Reif's spectral conditions "
    "(umlauf2000 Thm 3.1) · reg: the map is regular (Jacobian of one sign)",
    "4.3: injective by umlauf2000 Cor. 4.3 (x_v > 0) · wind: injective by Zorin's index (winding number) · cone: "
    "regular and injective by the cone test on the ∇-differences (umlauf2003 Thm 1)",
    "✓ proved · ✗ disproved (with a witness) · ? undecided · n/a does not apply · - not tried",
)
"""What the columns and marks of the certify table mean: under the table and in ``rigsub certify --help``."""


@dataclass(frozen=True)
class CheckRow:
    """One certificate's line in the check table."""

    name: str
    scheme: str | None
    valence: int | None
    claimed: str | None
    ok: bool
    bound: bool | None
    binding: str | None
    reason: str
    valence_kind: str = "n"
    """"n" (an interior vertex's faces) or "k" (a boundary vertex's faces)."""


def binding_mark(bound: bool | None, binding: str | None) -> str:
    """The binding column of the check table: rigsub's rules, a user-defined scheme's rules as recorded, rules that
    differ, or - (not bound)."""
    if bound is True:
        return "the scheme file's rules" if binding and "scheme file" in binding else "rigsub's rules"
    if bound is None and binding:
        return "[yellow]user-defined: the rules proved are those recorded[/yellow]"
    if bound is False:
        return "[red]rules differ[/red]"
    return "-"


def check_table(rows: Sequence[CheckRow], title: str, caption: str) -> Table:
    """The table of ``rigsub check``: one row per certificate with its scheme, valence (headed n for interior vertices,
    k for boundary vertices, both when the certificates mix them), claimed verdict, check result, binding and
    reason."""
    table = Table(title=title)
    kinds = sorted({row.valence_kind for row in rows}, reverse=True)
    for column in ("certificate", "scheme", " / ".join(kinds) or "n", "claimed", "check", "binding", "reason"):
        table.add_column(column)
    for row in rows:
        scheme = row.scheme or "-"
        valence = str(row.valence or "-")
        table.add_row(
            printable(row.name),
            repr(scheme) if not scheme.isprintable() else scheme,
            f"{row.valence_kind} = {valence}" if len(kinds) > 1 else valence,
            row.claimed or "-",
            "[green]ok[/green]" if row.ok else "[red]FAILED[/red]",
            binding_mark(row.bound, row.binding),
            printable(row.reason),
        )
    table.caption = caption
    return table


def report_tables(report: Any) -> Group:
    """A report (rigsub.sweep.report.Report) for the terminal: the summary per scheme and, against a previous store,
    the changes in ranges with their kind (alerts in red)."""
    table = Table(title="Summary per scheme", box=box.SIMPLE_HEAD)
    for column in ("scheme", "certified", "refuted", "inconclusive", "error", "gap λ-μ", "time per valence"):
        table.add_column(for_stream(column))
    for summary in report.summaries:
        table.add_row(*map(for_stream, summary.row()))
    parts: list[Any] = [table]
    changes = report.changes
    if changes is not None:
        diff = Table(title=for_stream(f"Changes against the previous store ({report.changes_heading()})"))
        for column in ("scheme", "n", "before", "after", "kind", "detail"):
            diff.add_column(column)
        for c in changes:
            kind = f"[red]{c.kind}[/red]" if c.alert else c.kind
            diff.add_row(c.label, c.span, for_stream(c.before), for_stream(c.after), kind, for_stream(c.detail))
        parts.append(diff if changes else "no verdict or enclosure changed")
    return Group(*parts)


def plain_table(title: str, columns: Sequence[str], rows: Sequence[Sequence[str]]) -> Table:
    """A titled table of text cells."""
    table = Table(title=for_stream(title))
    for column in columns:
        table.add_column(for_stream(column))
    for row in rows:
        table.add_row(*map(for_stream, row))
    return table


def directory_note(directory: Path | None) -> list[str]:
    """The note naming the directory certificates were written to (none when nothing was written)."""
    return [f"certificates: {directory}/"] if directory is not None else []
