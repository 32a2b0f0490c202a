"""The nightly report of a store: a summary per scheme, the changes against a previous store, C1 maps, figures.

Against a previous store every valence whose verdict or enclosure changed is
listed, in ranges of consecutive valences that changed alike. A verdict gets
worse when a valence that was certified or refuted is not any more (a certified
valence now refuted, or the reverse, means one of the two nights is wrong) or
when a result turns into an error; a valence stored before and missing now is
counted apart. Both are what a nightly job alerts on.
"""

from __future__ import annotations

import json
import re
import statistics
from dataclasses import dataclass, field, replace
from decimal import Decimal
from fractions import Fraction
from pathlib import Path
from typing import Any

from rigsub.kernel.errors import RigsubError
from rigsub.sweep.store import Row, Store, params_order
from rigsub.sweep.tasks import ERROR
from rigsub.sweep.values import Ball, Key, Value, gap, readable, stored, warm_ups
from rigsub.ui.ranges import ranges, ranges_text

VERDICTS = ("certified", "refuted", "inconclusive", ERROR)

KINDS = ("worse", "missing", "better", "enclosure", "new")
"""How a valence changed: its verdict got worse, it is missing now, its verdict got better (an inconclusive or
failed valence decided), only its enclosures changed, it is new."""

ALERTS = ("worse", "missing")
"""The kinds of change a nightly job alerts on (``report`` exits 1)."""


def latest(store: Store) -> dict[Key, Row]:
    """The newest row of each (scheme, parameters, valence), whatever the rigsub version that wrote it."""
    out: dict[Key, Row] = {}
    for row in store.rows():
        _well_formed(row)
        key = (row.scheme, row.params, row.valence)
        if key not in out or row.created >= out[key].created:
            out[key] = row
    return out


ROW_VERDICTS = frozenset({"certified", "refuted", "inconclusive", "error"})
"""The verdicts a sweep stores."""


def _well_formed(row: Row) -> None:
    """RigsubError naming the row when the store holds a verdict or valence no sweep writes (a damaged store)."""
    if row.verdict not in ROW_VERDICTS or type(row.valence) is not int or row.valence < 1:
        raise RigsubError(
            f"the store's row {row.scheme} n={row.valence!r} holds verdict {row.verdict!r} (accepted: "
            f"{', '.join(sorted(ROW_VERDICTS))}, at a valence >= 1): the store is damaged"
        )


@dataclass(frozen=True)
class Summary:
    """One scheme with its parameters: valences per verdict, the smallest and largest spectral gap λ − μ (decimal
    balls, values.gap), the median and largest time per valence without the first task of each worker (whose time
    includes the worker's start-up; all rows when every row is one)."""

    label: str
    valences: dict[str, list[int]]
    smallest_gap: tuple[int, Ball] | None
    largest_gap: tuple[int, Ball] | None
    median_seconds: float
    slowest: tuple[int, float]
    warm_up: list[int]

    def row(self) -> list[str]:
        """The summary as one row of the report's table: label, valences per verdict (as ranges), the spectral gap
        range, time per valence."""
        gap_text = "-"
        if self.smallest_gap is not None and self.largest_gap is not None:
            (n0, g0), (n1, g1) = self.smallest_gap, self.largest_gap
            gap_text = f"{float(Decimal(g0['mid'])):.4g} (n={n0}) .. {float(Decimal(g1['mid'])):.4g} (n={n1})"
        return [
            self.label,
            *(ranges_text(self.valences.get(v, [])) for v in VERDICTS),
            gap_text,
            f"{self.median_seconds:.3f} s (max {self.slowest[1]:.2f} s at n={self.slowest[0]})",
        ]

    def to_json(self) -> dict[str, Any]:
        """The summary as JSON: valences per verdict as [first, last] runs, gaps as decimal balls."""

        def extreme(value: tuple[int, Ball] | None) -> dict[str, Any] | None:
            return None if value is None else {"valence": value[0], "gap": readable(value[1])}

        return {
            "scheme": self.label,
            "counts": {v: len(self.valences.get(v, [])) for v in VERDICTS},
            "valences": {v: [list(r) for r in ranges(self.valences.get(v, []))] for v in VERDICTS},
            "smallest_gap": extreme(self.smallest_gap),
            "largest_gap": extreme(self.largest_gap),
            "seconds": {
                "median": self.median_seconds,
                "slowest": {"valence": self.slowest[0], "seconds": self.slowest[1]},
                "first_tasks_excluded": self.warm_up,
            },
        }


def groups(rows: dict[Key, Row]) -> dict[str, list[Row]]:
    """The rows per scheme label, each in increasing valence, labels in scheme order with their parameters as exact
    rationals (rigsub.sweep.store.params_order: alpha=1/10 before alpha=1/3)."""
    out: dict[str, list[Row]] = {}
    for row in sorted(rows.values(), key=Row.order):
        out.setdefault(row.label(), []).append(row)
    return out


def summarise(rows: dict[Key, Row]) -> list[Summary]:
    """One summary per scheme and parameters: valences per verdict, the smallest and largest spectral gap λ − μ
    (compared by the enclosures' midpoints, reported as exact decimal balls), the median and largest time per valence
    without the workers' first tasks."""
    first = warm_ups(rows)
    out = []
    for label, members in groups(rows).items():
        valences: dict[str, list[int]] = {}
        gaps = []
        for row in members:
            valences.setdefault(row.verdict, []).append(row.valence)
            g = gap(row)
            if g is not None:
                gaps.append((row.valence, g))
        warm = [r for r in members if (r.scheme, r.params, r.valence) in first]
        timed = [r for r in members if r not in warm] or members
        slowest = max(timed, key=lambda r: r.seconds)
        out.append(
            Summary(
                label,
                valences,
                min(gaps, key=lambda g: Fraction(g[1]["mid"])) if gaps else None,
                max(gaps, key=lambda g: Fraction(g[1]["mid"])) if gaps else None,
                statistics.median(r.seconds for r in timed),
                (slowest.valence, slowest.seconds),
                [r.valence for r in warm] if timed is not members else [],
            )
        )
    return out


@dataclass(frozen=True)
class Change:
    """Consecutive valences of one scheme that changed alike: from verdict ``before`` to ``after`` (``new`` before a
    valence first stored, ``missing`` after one no longer stored), with the same detail, of one of KINDS."""

    label: str
    valences: tuple[int, ...]
    before: str
    after: str
    detail: str
    kind: str

    @property
    def alert(self) -> bool:
        """A verdict got worse or a stored valence is missing."""
        return self.kind in ALERTS

    @property
    def span(self) -> str:
        """The valences as a range, e.g. '3..100'."""
        return ranges_text(list(self.valences))

    def to_json(self) -> dict[str, Any]:
        """The change as JSON (valences as [first, last] runs)."""
        return {
            "scheme": self.label,
            "valences": [list(r) for r in ranges(list(self.valences))],
            "before": self.before,
            "after": self.after,
            "kind": self.kind,
            "detail": self.detail,
        }


def kind_of(before: str, after: str) -> str:
    """The kind of a verdict change (KINDS): lost certificates and refutations (a refuted valence certified or
    undecided now means one of the two nights is wrong or a negative control stopped working) and new errors are
    worse; a valence no longer stored is missing; an undecided or failed valence decided is better."""
    if before == "new":
        return "new"
    if after == "missing":
        return "missing"
    if before == after:
        return "enclosure"
    if before in ("certified", "refuted") or after == ERROR:
        return "worse"
    return "better"


def compare(now: dict[Key, Row], previous: dict[Key, Row]) -> list[Change]:
    """Every valence whose verdict or enclosure (λ, μ, p*) differs between two stores' rows (by key), or that is in
    only one of them, with the kind of its change; consecutive valences of a scheme that changed alike (same verdicts
    and detail) make one Change."""
    single = []
    keys = {key: (now.get(key) or previous[key]).label() for key in set(now) | set(previous)}
    for key, label in sorted(keys.items(), key=lambda item: (item[0][0], params_order(item[0][1]), item[0][2])):
        new, old = now.get(key), previous.get(key)
        if new is None:
            assert old is not None
            single.append(Change(label, (key[2],), old.verdict, "missing", "not in this store", "missing"))
            continue
        if old is None:
            single.append(Change(label, (key[2],), "new", new.verdict, "not in the previous store", "new"))
            continue
        details = []
        for name, title in (("lambda", "λ"), ("mu", "μ"), ("p_star", "p*")):
            before, after = stored(old, name), stored(new, name)
            if before != after and (after is not None or new.verdict == old.verdict):  # else the verdict says it
                details.append(f"{title} {' -> '.join(_show_pair(before, after))}")
        if new.verdict != old.verdict or details:
            if new.verdict != old.verdict:
                details.insert(0, new.reason)
            single.append(
                Change(
                    label, (key[2],), old.verdict, new.verdict, "; ".join(details), kind_of(old.verdict, new.verdict)
                )
            )
    merged: list[Change] = []
    for change in single:
        last = merged[-1] if merged else None
        alike = last is not None and (last.label, last.before, last.after, last.detail) == (
            change.label,
            change.before,
            change.after,
            change.detail,
        )
        if last is not None and alike and last.valences[-1] == change.valences[0] - 1:
            merged[-1] = replace(last, valences=last.valences + change.valences)
        else:
            merged.append(change)
    return merged


def _show_pair(before: Value, after: Value) -> tuple[str, str]:
    """The two enclosures with as many digits as it takes to see that they differ (up to 40)."""
    for digits in (10, 20, 30, 40):
        shown = _show(before, digits), _show(after, digits)
        if shown[0] != shown[1]:
            break
    return shown


def _show(value: Value, digits: int) -> str:
    if value is None:
        return "-"
    if isinstance(value, str):
        return "∞" if value == "inf" else value
    return f"{Decimal(value['mid']):.{digits}g}±{float(Decimal(value['rad'])):.2e}"


@dataclass(frozen=True)
class C1Map:
    """The verdicts of a sweep over valence x one parameter: ``cells[(n, value)]`` is the stored row (``values``
    sorted, exact; the scheme's other parameters are the same in every row)."""

    scheme: str
    fixed: dict[str, str]
    parameter: str
    values: tuple[Fraction, ...]
    valences: tuple[int, ...]
    cells: dict[tuple[int, Fraction], Row]

    @property
    def label(self) -> str:
        """The scheme with its fixed parameters, e.g. ``my-loop(b=1/4)``."""
        inner = ", ".join(f"{k}={v}" for k, v in self.fixed.items())
        return f"{self.scheme}({inner})" if inner else self.scheme

    def verdict(self, n: int, value: Fraction) -> str:
        """The stored verdict at valence n and parameter value ``value``, or ``missing``."""
        row = self.cells.get((n, value))
        return "missing" if row is None else row.verdict

    def certified(self, n: int) -> list[Fraction]:
        """The parameter values at which valence n is certified, in increasing order."""
        return [v for v in self.values if self.verdict(n, v) == "certified"]

    def band(self, n: int) -> str:
        """Where valence n is certified, in words: 'a in [1/8, 5/8] (9 of 21 values)', or where not contiguous."""
        certified = self.certified(n)
        if not certified:
            return f"no value of {self.parameter} certified"
        first, last = self.values.index(certified[0]), self.values.index(certified[-1])
        contiguous = last - first + 1 == len(certified)
        shape = "" if contiguous else ", not contiguous"
        return (
            f"{self.parameter} in [{certified[0]}, {certified[-1]}] ({len(certified)} of {len(self.values)} "
            f"values{shape})"
        )

    def to_json(self) -> dict[str, Any]:
        """The map as JSON: exact parameter values, one verdict per value for every valence."""
        return {
            "scheme": self.scheme,
            "fixed": self.fixed,
            "parameter": self.parameter,
            "values": [str(v) for v in self.values],
            "valences": list(self.valences),
            "verdicts": {str(n): [self.verdict(n, v) for v in self.values] for n in self.valences},
        }


def c1_maps(rows: dict[Key, Row]) -> list[C1Map]:
    """The C1 maps of a store: for each scheme whose rows vary exactly one parameter over at least two exact
    rational values (the others fixed), the grid of verdicts over valence x that parameter."""
    by_scheme: dict[str, list[Row]] = {}
    for row in rows.values():
        by_scheme.setdefault(row.scheme, []).append(row)
    maps = []
    for scheme, members in sorted(by_scheme.items()):
        params = [json.loads(r.params) for r in members]
        names = sorted({k for p in params for k in p})
        varying = [k for k in names if len({p.get(k) for p in params}) > 1]
        if len(varying) != 1 or any(set(p) != set(names) for p in params):
            continue
        name = varying[0]
        try:
            values = {r: Fraction(p[name]) for r, p in zip(members, params, strict=True)}
        except (ValueError, ZeroDivisionError):
            continue  # a parameter given as an expression: no axis
        fixed = {k: v for k, v in params[0].items() if k != name}
        cells = {(r.valence, values[r]): r for r in members}
        maps.append(
            C1Map(
                scheme,
                fixed,
                name,
                tuple(sorted(set(values.values()))),
                tuple(sorted({r.valence for r in members})),
                cells,
            )
        )
    return maps


def valence_rows(rows: dict[Key, Row]) -> list[dict[str, Any]]:
    """Every newest row as JSON: scheme, valence, verdict, reason, the enclosures of λ, μ, λ − μ and p* (decimal
    balls, rounded outward to READABLE_DIGITS significant digits where the store holds more: each contains the
    stored ball; p* "inf" for bounded curvature, null where not computed), the time and whether it was the first
    task of its worker."""
    first = warm_ups(rows)
    return [
        {
            "scheme": label,
            "valence": r.valence,
            "verdict": r.verdict,
            "reason": r.reason,
            "lambda": readable(stored(r, "lambda")),
            "mu": readable(stored(r, "mu")),
            "gap": readable(gap(r)),
            "p_star": readable(stored(r, "p_star")),
            "curvature": r.curvature,
            "seconds": r.seconds,
            "first_task": (r.scheme, r.params, r.valence) in first,
        }
        for label, members in groups(rows).items()
        for r in members
    ]


@dataclass(frozen=True)
class Report:
    """A store's report: summaries, the changes against a previous store (None when not compared), its C1 maps, its
    rows, and the figures written (paths, empty until written)."""

    source: str
    against: str | None
    rows: dict[Key, Row]
    summaries: list[Summary]
    changes: list[Change] | None
    maps: list[C1Map]
    figures: list[str] = field(default_factory=list)

    def counts(self) -> dict[str, int]:
        """The number of valences per kind of change (KINDS)."""
        out = dict.fromkeys(KINDS, 0)
        for c in self.changes or []:
            out[c.kind] += len(c.valences)
        return out

    def alerts(self) -> list[Change]:
        """The changes a nightly job alerts on: worse verdicts and missing valences."""
        return [c for c in self.changes or [] if c.alert]

    def changes_heading(self) -> str:
        """'5 valences changed: 1 worse, 2 missing, 2 new' (the kinds that occur, in KINDS order)."""
        counts = self.counts()
        total = sum(counts.values())
        parts = [f"{counts[k]} {k}" for k in KINDS if counts[k]] or ["none"]
        return f"{total} valence{'s' if total != 1 else ''} changed: {', '.join(parts)}"

    def to_json(self) -> dict[str, Any]:
        """The whole report as one JSON object (report.json, ``report --json``): exact values as decimal balls."""

        def listed(kind: str) -> list[dict[str, Any]]:
            return [{"scheme": c.label, "valence": n} for c in self.changes or [] if c.kind == kind for n in c.valences]

        return {
            "store": self.source,
            "against": self.against,
            "summaries": [s.to_json() for s in self.summaries],
            "changes": None
            if self.changes is None
            else {"counts": self.counts(), "groups": [c.to_json() for c in self.changes]},
            "worse": listed("worse"),
            "missing": listed("missing"),
            "c1_maps": [c1.to_json() for c1 in self.maps],
            "valences": valence_rows(self.rows),
            "figures": [Path(p).name for p in self.figures],
        }


def build_report(store: Store, previous: Store | None) -> Report:
    """The report of a store's newest rows, compared with a previous store's when given."""
    now = latest(store)
    changes = compare(now, latest(previous)) if previous is not None else None
    against = None if previous is None else str(previous.path)
    return Report(str(store.path), against, now, summarise(now), changes, c1_maps(now))


def markdown(report: Report) -> str:
    """The report as markdown: the summary table, the changes against the previous store (when compared), in
    ranges, the C1 maps of parameter sweeps and the figures."""
    lines = [f"# rigsub report: {report.source}", "", "## Summary", ""]
    header = ["scheme", *VERDICTS, "gap λ-μ (smallest .. largest)", "time per valence (median)"]
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(s.row()) + " |" for s in report.summaries]
    excluded = [s for s in report.summaries if s.warm_up]
    if excluded:
        lines += ["", "Times leave out the first task of each worker (its time includes the worker's start-up): "]
        lines[-1] += "; ".join(f"{s.label} n = {ranges_text(s.warm_up)}" for s in excluded) + "."
    if report.changes is not None:
        lines += ["", f"## Changes against {report.against}", "", report.changes_heading() + ".", ""]
        if report.changes:
            lines += ["| scheme | n | before | after | kind | detail |", "|---|---:|---|---|---|---|"]
            lines += [
                f"| {c.label} | {c.span} | {c.before} | {c.after} | {f'**{c.kind}**' if c.alert else c.kind} "
                f"| {c.detail} |"
                for c in report.changes
            ]
    for c1 in report.maps:
        lines += ["", f"## C1 map of {c1.label} over {c1.parameter} x valence", ""]
        lines += [f"{len(c1.values)} values of {c1.parameter} from {c1.values[0]} to {c1.values[-1]}.", ""]
        lines += ["| n | certified |", "|---:|---|"]
        lines += [f"| {n} | {c1.band(n)} |" for n in c1.valences]
    embedded: dict[str, str] = {}
    for path in map(Path, report.figures):  # one picture per figure: the first format asked that is not PDF
        if path.stem not in embedded or (embedded[path.stem].endswith(".pdf") and path.suffix != ".pdf"):
            embedded[path.stem] = path.name
    if embedded:
        lines += ["", "## Figures"]
        for stem, name in embedded.items():
            lines += ["", f"[{stem} (PDF)]({name})" if name.endswith(".pdf") else f"![{stem}]({name})"]
    return "\n".join(lines) + "\n"


def slug(label: str) -> str:
    """A label as a file name part: runs of other characters than [0-9A-Za-z.+-] become '_' (at most 80)."""
    return re.sub(r"[^0-9A-Za-z.+-]+", "_", label)[:80]
