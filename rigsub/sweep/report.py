"""The nightly report of a store: a summary per scheme, the changes against a previous store, plots.

A verdict gets worse when a valence that was certified or refuted is not any
more (a certified valence now refuted, or the reverse, means one of the two
nights is wrong), when a result turns into an error, or when a stored valence
is missing; those are what a nightly job alerts on.
"""

from __future__ import annotations

import itertools
import json
import re
import statistics
from dataclasses import dataclass
from decimal import Decimal, localcontext
from fractions import Fraction
from pathlib import Path
from typing import Any

from rigsub.sweep.store import Row, Store
from rigsub.sweep.tasks import ERROR

VERDICTS = ("certified", "refuted", "inconclusive", ERROR)


def latest(store: Store) -> dict[tuple[str, str, int], Row]:
    """The newest row of each (scheme, parameters, valence), whatever the rigsub version that wrote it."""
    out: dict[tuple[str, str, int], Row] = {}
    for row in store.rows():
        key = (row.scheme, row.params, row.valence)
        if key not in out or row.created >= out[key].created:
            out[key] = row
    return out


def _mid(ball: dict[str, str] | None) -> Fraction | None:
    return None if ball is None else Fraction(ball["mid"])


def _ranges(valences: list[int]) -> str:
    """'3..7, 9, 12..13'."""
    parts: list[str] = []
    for n in sorted(valences):
        if parts and parts[-1].split("..")[-1] == str(n - 1):
            parts[-1] = f"{parts[-1].split('..')[0]}..{n}"
        else:
            parts.append(str(n))
    return ", ".join(parts) if parts else "-"


@dataclass(frozen=True)
class Summary:
    """One scheme with its parameters: valences per verdict, the spectral gap lambda - mu, time per valence."""

    label: str
    valences: dict[str, list[int]]
    smallest_gap: tuple[int, Fraction] | None
    largest_gap: tuple[int, Fraction] | None
    median_seconds: float
    slowest: tuple[int, float]

    def row(self) -> list[str]:
        """The summary as one row of the report's table: label, valences per verdict (as ranges), the spectral gap
        range, time per valence."""
        gap = "-"
        if self.smallest_gap is not None and self.largest_gap is not None:
            (n0, g0), (n1, g1) = self.smallest_gap, self.largest_gap
            gap = f"{float(g0):.4g} (n={n0}) .. {float(g1):.4g} (n={n1})"
        return [
            self.label,
            *(_ranges(self.valences.get(v, [])) for v in VERDICTS),
            gap,
            f"{self.median_seconds:.3f} s (max {self.slowest[1]:.2f} s at n={self.slowest[0]})",
        ]


def summarise(rows: dict[tuple[str, str, int], Row]) -> list[Summary]:
    """One summary per scheme and parameters: valences per verdict, the smallest and largest spectral gap lambda - mu
    (from the enclosures' midpoints, for reporting only), the median and largest time per valence."""
    groups: dict[str, list[Row]] = {}
    for row in rows.values():
        groups.setdefault(row.label(), []).append(row)
    out = []
    for label, members in sorted(groups.items()):
        valences: dict[str, list[int]] = {}
        gaps = []
        for row in members:
            valences.setdefault(row.verdict, []).append(row.valence)
            lam, mu = _mid(row.ball("lambda")), _mid(row.ball("mu"))
            if lam is not None and mu is not None:
                gaps.append((row.valence, lam - mu))
        slowest = max(members, key=lambda r: r.seconds)
        out.append(
            Summary(
                label,
                valences,
                min(gaps, key=lambda g: g[1]) if gaps else None,
                max(gaps, key=lambda g: g[1]) if gaps else None,
                statistics.median(r.seconds for r in members),
                (slowest.valence, slowest.seconds),
            )
        )
    return out


@dataclass(frozen=True)
class Change:
    """A valence whose verdict or enclosure differs from the previous store's."""

    label: str
    valence: int
    before: str
    after: str
    detail: str
    worse: bool


def _worse(before: str, after: str) -> bool:
    """Lost certificates, lost refutations (a refuted valence certified or undecided now means one of the two
    nights is wrong or a negative control stopped working), new errors and missing valences."""
    if before == after:
        return False
    return before in ("certified", "refuted") or after in (ERROR, "missing")


def compare(now: dict[tuple[str, str, int], Row], previous: dict[tuple[str, str, int], Row]) -> list[Change]:
    """Every valence whose verdict or enclosure (lambda, mu, p*) differs between two stores' rows (by key), or that is
    in only one of them, with whether it got worse (a lost certificate or refutation, a new error, a missing
    valence)."""
    changes = []
    for key in sorted(set(now) | set(previous)):
        new, old = now.get(key), previous.get(key)
        label = (new or old).label()  # type: ignore[union-attr]
        if new is None:
            assert old is not None
            changes.append(Change(label, key[2], old.verdict, "missing", "not in this store", True))
            continue
        if old is None:
            changes.append(Change(label, key[2], "new", new.verdict, "not in the previous store", False))
            continue
        details = []
        for name, title in (("lambda", "λ"), ("mu", "μ"), ("p_star", "p*")):
            before, after = _value(old, name), _value(new, name)
            if before != after:
                details.append(f"{title} {' -> '.join(_show_pair(before, after))}")
        if new.verdict != old.verdict or details:
            if new.verdict != old.verdict:
                details.insert(0, new.reason)
            changes.append(
                Change(label, key[2], old.verdict, new.verdict, "; ".join(details), _worse(old.verdict, new.verdict))
            )
    return changes


Value = dict[str, str] | str | None
"""A stored enclosure: a ball {"mid", "rad"}, "inf" (p* of flat curvature) or None (not computed)."""


def _value(row: Row, name: str) -> Value:
    text = {"lambda": row.lambda_, "mu": row.mu, "p_star": row.p_star}[name]
    data = None if text is None else json.loads(text)
    return data if isinstance(data, dict | str) else None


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
    exact = Fraction(value["mid"])
    with localcontext() as context:
        context.prec = 60
        mid = Decimal(exact.numerator) / Decimal(exact.denominator)
    return f"{mid:.{digits}g}±{float(Fraction(value['rad'])):.2e}"


@dataclass(frozen=True)
class C1Map:
    """The verdicts of a sweep over valence x one parameter: ``cells[(n, value)]`` is the stored row's verdict
    (``values`` sorted, exact; the scheme's other parameters are the same in every row)."""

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


def c1_maps(rows: dict[tuple[str, str, int], Row]) -> list[C1Map]:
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


COLOURS = {
    "certified": "#2e7d32",
    "refuted": "#c62828",
    "inconclusive": "#f9a825",
    ERROR: "#616161",
    "missing": "#ffffff",
}


def plot_c1_map(c1: C1Map, path: Path) -> str:
    """The C1 map as a PNG: the verdict of every (parameter, valence) cell, and lambda, mu against the parameter
    (one curve per valence; the balls' midpoints, their radii far below the line width)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    kinds = list(COLOURS)
    xs = [float(v) for v in c1.values]
    edges = [
        xs[0] - (xs[1] - xs[0]) / 2,
        *((a + b) / 2 for a, b in itertools.pairwise(xs)),
        xs[-1] + (xs[-1] - xs[-2]) / 2,
    ]
    ns = list(c1.valences)
    rows_edges = [n - 0.5 for n in ns] + [ns[-1] + 0.5]
    grid = [[kinds.index(c1.verdict(n, v)) for v in c1.values] for n in ns]
    figure, (heat, lam, mu) = plt.subplots(1, 3, figsize=(16, 5), gridspec_kw={"width_ratios": [1.3, 1, 1]})
    colours = ListedColormap([COLOURS[k] for k in kinds])
    heat.pcolormesh(
        edges,
        rows_edges,
        grid,
        cmap=colours,
        norm=BoundaryNorm(range(len(kinds) + 1), len(kinds)),
        edgecolors="#dddddd",
        linewidth=0.3,
    )
    heat.set_xlabel(c1.parameter)
    heat.set_ylabel("valence n")
    heat.set_title(f"C1 map of {c1.label}")
    present = [k for k in kinds if any(c1.verdict(n, v) == k for n in ns for v in c1.values)]
    heat.legend(
        handles=[Patch(facecolor=COLOURS[k], edgecolor="#999999", label=k) for k in present],
        loc="upper left",
        bbox_to_anchor=(0, -0.12),
        ncol=len(present),
        fontsize="small",
        frameon=False,
    )
    cmap = plt.get_cmap("viridis")
    for axes, name, title in ((lam, "lambda", "λ(n, {p})"), (mu, "mu", "μ(n, {p})")):
        for i, n in enumerate(ns):
            mids = [(float(v), _mid(c1.cells[(n, v)].ball(name))) for v in c1.values if (n, v) in c1.cells]
            points = [(x, float(y)) for x, y in mids if y is not None]
            if points:
                axes.plot(
                    [x for x, _ in points],
                    [y for _, y in points],
                    ".-",
                    markersize=3,
                    linewidth=0.8,
                    color=cmap(i / max(1, len(ns) - 1)),
                    label=f"n={n}",
                )
        axes.set_xlabel(c1.parameter)
        axes.set_title(title.format(p=c1.parameter))
    if len(ns) <= 12:
        mu.legend(fontsize="x-small", ncol=2)
    else:
        bar = figure.colorbar(plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(ns[0], ns[-1])), ax=mu)
        bar.set_label("valence n")
    figure.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(figure)
    return str(path)


def markdown(
    summaries: list[Summary],
    changes: list[Change] | None,
    plots: list[str],
    source: str,
    maps: list[C1Map] | None = None,
) -> str:
    """The report as markdown: the summary table, the changes against the previous store (when compared), the C1
    maps of parameter sweeps and the plots."""
    lines = [f"# rigsub report: {source}", "", "## Summary", ""]
    header = ["scheme", *VERDICTS, "gap λ-μ (smallest .. largest)", "time per valence (median)"]
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(s.row()) + " |" for s in summaries]
    if changes is not None:
        worse = [c for c in changes if c.worse]
        lines += ["", f"## Changes against the previous store ({len(changes)}, {len(worse)} worse)", ""]
        if changes:
            lines += ["| scheme | n | before | after | worse | detail |", "|---|---:|---|---|---|---|"]
            lines += [
                f"| {c.label} | {c.valence} | {c.before} | {c.after} | {'**yes**' if c.worse else ''} | {c.detail} |"
                for c in changes
            ]
        else:
            lines.append("No verdict or enclosure changed.")
    for c1 in maps or []:
        lines += ["", f"## C1 map of {c1.label} over {c1.parameter} x valence", ""]
        lines += [f"{len(c1.values)} values of {c1.parameter} from {c1.values[0]} to {c1.values[-1]}.", ""]
        lines += ["| n | certified |", "|---:|---|"]
        lines += [f"| {n} | {c1.band(n)} |" for n in c1.valences]
    if plots:
        lines += ["", "## Plots", ""] + [f"![{Path(p).stem}]({Path(p).name})" for p in plots]
    return "\n".join(lines) + "\n"


def plot(rows: dict[tuple[str, str, int], Row], out: Path) -> list[str]:
    """PNG plots of lambda(n), mu(n), p*(n) (error bars: the enclosures) and time per valence; [] without
    matplotlib (the extra rigsub[plot])."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    groups: dict[str, list[Row]] = {}
    for row in rows.values():
        groups.setdefault(row.label(), []).append(row)
    written = []
    for name, title in (("lambda", "λ(n)"), ("mu", "μ(n)"), ("p_star", "p*(n)"), ("seconds", "time per valence (s)")):
        figure, axes = plt.subplots(figsize=(7, 4))
        for label, members in sorted(groups.items()):
            members.sort(key=lambda r: r.valence)
            if name == "seconds":
                axes.plot([r.valence for r in members], [r.seconds for r in members], ".", label=label)
                continue
            points = [(r.valence, r.ball(name)) for r in members if r.ball(name) is not None]
            if points:
                xs = [n for n, _ in points]
                ys = [float(Fraction(b["mid"])) for _, b in points]  # type: ignore[index]
                errors = [float(Fraction(b["rad"])) for _, b in points]  # type: ignore[index]
                axes.errorbar(xs, ys, yerr=errors, fmt=".", label=label)
        axes.set_xlabel("valence n")
        axes.set_title(title)
        if len(groups) <= 12:
            axes.legend(fontsize="small")
        path = out / f"{name}.png"
        figure.savefig(path, dpi=110, bbox_inches="tight")
        plt.close(figure)
        written.append(str(path))
    return written


def write_report(
    store: Store, previous: Store | None, out: Path | None
) -> tuple[str, list[Summary], list[Change] | None]:
    """The markdown report (written with its plots into ``out`` when given), the summaries and the changes."""
    now = latest(store)
    summaries = summarise(now)
    maps = c1_maps(now)
    changes = compare(now, latest(previous)) if previous is not None else None
    plots: list[str] = []
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        plots = plot(now, out)
        if plots:  # matplotlib is there
            plots += [plot_c1_map(c1, out / f"c1-map-{_slug(c1.label)}.png") for c1 in maps]
    text = markdown(summaries, changes, plots, str(store.path), maps)
    if out is not None:
        (out / "report.md").write_text(text, encoding="utf-8")  # whatever the locale's encoding
        data = {**_as_json(summaries, changes), "c1_maps": [_map_json(c1) for c1 in maps]}
        (out / "report.json").write_text(json.dumps(data, indent=1), encoding="utf-8")
    return text, summaries, changes


def _as_json(summaries: list[Summary], changes: list[Change] | None) -> dict[str, Any]:
    return {
        "summaries": [
            {
                "scheme": s.label,
                "valences": s.valences,
                "smallest_gap": None if s.smallest_gap is None else [s.smallest_gap[0], str(s.smallest_gap[1])],
                "largest_gap": None if s.largest_gap is None else [s.largest_gap[0], str(s.largest_gap[1])],
                "median_seconds": s.median_seconds,
            }
            for s in summaries
        ],
        "changes": None
        if changes is None
        else [
            {
                "scheme": c.label,
                "valence": c.valence,
                "before": c.before,
                "after": c.after,
                "worse": c.worse,
                "detail": c.detail,
            }
            for c in changes
        ],
    }


def _slug(label: str) -> str:
    return re.sub(r"[^0-9A-Za-z.+-]+", "_", label)[:80]


def _map_json(c1: C1Map) -> dict[str, Any]:
    return {
        "scheme": c1.scheme,
        "fixed": c1.fixed,
        "parameter": c1.parameter,
        "values": [str(v) for v in c1.values],
        "valences": list(c1.valences),
        "verdicts": {str(n): [c1.verdict(n, v) for v in c1.values] for n in c1.valences},
    }
