"""The report's figures: a quantity against the valence per scheme (verdicts as markers, enclosures, p* = ∞, warm-up
tasks) and the C1 map of a parameter sweep. Presentation only: floats here draw, they decide nothing."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rigsub.ui.ranges import ranges_text
from rigsub.ui.style import VERDICT_COLOURS, VERDICT_MARKERS, figures, save

WIDER_THAN_LINE = 0.003
"""An enclosure gets an error bar when its radius exceeds this fraction of the axis' height (about a line width)."""


@dataclass(frozen=True)
class Point:
    """One valence of a curve: its verdict, the enclosure's midpoint and radius (None: not computed), whether the
    value is infinite (p* of bounded curvature) and whether it is the first task of its worker (start-up included)."""

    valence: int
    verdict: str
    mid: float | None
    rad: float = 0.0
    infinite: bool = False
    warm_up: bool = False


@dataclass(frozen=True)
class Curve:
    """One scheme with its parameters (``label``) and its points, in increasing valence."""

    label: str
    points: tuple[Point, ...]


@dataclass(frozen=True)
class Quantity:
    """What a figure shows: file stem, title, y-axis label (with its unit), and whether its y-axis is logarithmic."""

    stem: str
    title: str
    ylabel: str
    log: bool = False


QUANTITIES = {
    "lambda": Quantity("lambda", "subdominant eigenvalue λ(n)", "λ (dimensionless)"),
    "mu": Quantity("mu", "next eigenvalue modulus μ(n) = |λ₃|", "μ (dimensionless)"),
    "gap": Quantity("gap", "spectral gap λ(n) − μ(n)", "λ − μ (dimensionless)"),
    "p_star": Quantity(
        "p_star", "curvature exponent p*(n): principal curvatures in Lᵖ for p < p*", "p* (dimensionless)"
    ),
    "seconds": Quantity("seconds", "time per valence", "wall-clock time per valence [s]", log=True),
}
"""The figures of a report, by the name of the quantity drawn."""


def plot_curves(curves: Sequence[Curve], quantity: Quantity, stem: Path, formats: Sequence[str]) -> list[Path]:
    """Draw ``quantity`` against the valence: one colour per curve, one marker per verdict (VERDICT_MARKERS), error
    bars where an enclosure is wider than the line (else the largest radius is stated under the axes), p* = ∞ as a
    triangle on a dashed line at the top labelled ∞ (hollow when not certified), the first task of each worker as a
    hollow circle off the line (its time includes the worker's start-up). A line joins consecutive valences only;
    each curve's markers are a little smaller than the one's before, so that equal values of two schemes both show.
    Every marker group carries an SVG id ``quantity:label:kind`` (kind a verdict, ``inf``, ``inf:VERDICT`` or
    ``warm-up``; error bars ``enclosure``). Returns the files written, one per format."""
    with figures() as plt:
        from matplotlib.ticker import MaxNLocator

        figure, axes = plt.subplots(figsize=(7.5, 4.2))
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        finite = [p.mid for c in curves for p in c.points if p.mid is not None and not p.infinite]
        low, high = (min(finite), max(finite)) if finite else (0.0, 1.0)
        span = (high - low) or abs(high) or 1.0
        has_infinite = any(p.infinite for c in curves for p in c.points)
        top = high + 0.15 * span
        largest_radius = 0.0
        shown_bars = False
        present: set[str] = set()
        for index, curve in enumerate(curves):
            colour = colours[index % len(colours)]
            drawn = [p for p in curve.points if p.mid is not None or p.infinite]
            if not drawn:
                continue
            line = [p for p in drawn if not p.infinite]
            joined = [p for p in line if not p.warm_up]
            axes.plot(*_polyline(joined), "-", color=colour, alpha=0.6, linewidth=0.8)
            for kind, members in _kinds(drawn):
                present.add(kind)
                xs = [p.valence for p in members]
                ys = [top if p.infinite else p.mid for p in members]
                style = {**_marker(kind, colour), "markersize": max(3.0, 6.5 - 1.5 * index)}  # overlaps stay seen
                (artist,) = axes.plot(xs, ys, linestyle="none", **style)
                artist.set_gid(f"{quantity.stem}:{curve.label}:{kind}")
            for p in line:
                largest_radius = max(largest_radius, p.rad)
            wide = [p for p in line if p.rad > WIDER_THAN_LINE * span]
            if wide:
                shown_bars = True
                bars = axes.errorbar(
                    [p.valence for p in wide],
                    [p.mid for p in wide],
                    yerr=[p.rad for p in wide],
                    fmt="none",
                    ecolor=colour,
                    elinewidth=0.8,
                )
                (collection,) = bars.lines[2]  # the vertical bars
                collection.set_gid(f"{quantity.stem}:{curve.label}:enclosure")
        if has_infinite:
            axes.axhline(top, color="#9e9e9e", linestyle="--", linewidth=0.7)
            axes.set_ylim(low - 0.08 * span, top + 0.08 * span)
            ticks = [t for t in axes.get_yticks() if finite and low - 0.08 * span <= t < top - 0.05 * span]
            axes.set_yticks([*ticks, top], [*(f"{t:g}" for t in ticks), "∞"])
        if quantity.log:
            axes.set_yscale("log")
        axes.xaxis.set_major_locator(MaxNLocator(integer=True))
        axes.set_xlabel("valence n")
        axes.set_ylabel(quantity.ylabel)
        axes.set_title(quantity.title)
        if quantity.stem != "seconds" and finite:
            note = _note(curves, largest_radius, shown_bars)
            axes.annotate(note, (0.0, -0.14), xycoords="axes fraction", fontsize=7, color="#616161", va="top")
        axes.legend(handles=_legend(curves, colours, present), loc="upper left", bbox_to_anchor=(1.01, 1.0))
        return save(figure, stem, formats)


def _note(curves: Sequence[Curve], largest_radius: float, shown_bars: bool) -> str:
    """The caption under the axes: how the enclosures show, and which valences have no value."""
    if shown_bars:
        note = "error bars: the enclosures wider than the line"
    elif largest_radius == 0.0:
        note = "every value exact (radius 0)"
    else:
        note = f"enclosures: radius ≤ {largest_radius:.1e}, narrower than the markers"
    absent = [
        f"{c.label} n = {ranges_text(p.valence for p in c.points if p.mid is None and not p.infinite)}"
        for c in curves
        if any(p.mid is None and not p.infinite for p in c.points)
    ]
    if absent:
        note += "\nno value (decided without it, or failed): " + "; ".join(absent)
    return note


def _legend(curves: Sequence[Curve], colours: Sequence[str], present: set[str]) -> list[Any]:
    """A line per scheme (up to 12 schemes), then a marker per kind drawn, in VERDICT_MARKERS order."""
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=colours[i % len(colours)], label=c.label) for i, c in enumerate(curves)]
    if len(handles) > 12:
        handles = []
    kinds = (*VERDICT_MARKERS, "inf", *(f"inf:{v}" for v in VERDICT_MARKERS), "warm-up")
    return handles + [
        Line2D([], [], linestyle="none", label=_legend_text(kind), **_marker(kind, "#424242"))
        for kind in kinds
        if kind in present
    ]


def _polyline(points: Sequence[Point]) -> tuple[list[float], list[float]]:
    """x and y of a line that joins consecutive valences only (a gap, a value not computed or infinite, breaks it)."""
    xs: list[float] = []
    ys: list[float] = []
    for p in points:
        if xs and p.valence != xs[-1] + 1:
            xs.append(float("nan"))
            ys.append(float("nan"))
        xs.append(p.valence)
        ys.append(p.mid if p.mid is not None else float("nan"))
    return xs, ys


def _kinds(points: Sequence[Point]) -> list[tuple[str, list[Point]]]:
    """The points grouped by how they are marked: ``inf``, ``warm-up``, else their verdict."""
    groups: dict[str, list[Point]] = {}
    for p in points:
        kind = p.verdict
        if p.infinite:
            kind = "inf" if p.verdict == "certified" else f"inf:{p.verdict}"
        elif p.warm_up:
            kind = "warm-up"
        groups.setdefault(kind, []).append(p)
    return sorted(groups.items())


def _marker(kind: str, colour: str) -> dict[str, Any]:
    if kind.startswith("inf"):
        return {"marker": "^", "color": colour, "markersize": 6, "fillstyle": "full" if kind == "inf" else "none"}
    if kind == "warm-up":
        return {"marker": "o", "fillstyle": "none", "color": colour, "markeredgewidth": 1.0, "markersize": 7}
    style = VERDICT_MARKERS.get(kind, VERDICT_MARKERS["error"])
    return {"color": colour, "markeredgewidth": 1.0, "markeredgecolor": colour, **style}


def _legend_text(kind: str) -> str:
    if kind.startswith("inf:"):
        return f"p* = ∞, {kind[4:]}"
    return {
        "inf": "p* = ∞ (bounded curvature)",
        "warm-up": "first task of a worker (start-up included)",
    }.get(kind, kind)


@dataclass(frozen=True)
class Grid:
    """A C1 map for drawing: the verdict and the midpoints of λ and μ (None: not computed) at every (valence,
    parameter value); ``values`` in increasing order, ``names`` their exact spelling."""

    label: str
    parameter: str
    values: tuple[float, ...]
    valences: tuple[int, ...]
    verdicts: dict[tuple[int, int], str]
    lam: dict[tuple[int, int], float | None]
    mu: dict[tuple[int, int], float | None]


def plot_c1_map(grid: Grid, stem: Path, formats: Sequence[str]) -> list[Path]:
    """The C1 map: the verdict of every (parameter value, valence) cell, and λ, μ against the parameter (one curve
    per valence, verdicts other than certified marked as in plot_curves, with their legend under the λ panel).
    Returns the files written."""
    with figures() as plt:
        from matplotlib.colors import BoundaryNorm, ListedColormap
        from matplotlib.patches import Patch

        kinds = list(VERDICT_COLOURS)
        xs = list(grid.values)
        step = (xs[1] - xs[0]) if len(xs) > 1 else 1.0
        last = (xs[-1] - xs[-2]) if len(xs) > 1 else 1.0
        edges = [xs[0] - step / 2, *((a + b) / 2 for a, b in itertools.pairwise(xs)), xs[-1] + last / 2]
        ns = list(grid.valences)
        row_edges = [n - 0.5 for n in ns] + [ns[-1] + 0.5]
        cells = [[kinds.index(grid.verdicts.get((n, i), "missing")) for i in range(len(xs))] for n in ns]
        figure, (heat, lam, mu) = plt.subplots(1, 3, figsize=(15, 4.8), gridspec_kw={"width_ratios": [1.3, 1, 1]})
        heat.pcolormesh(
            edges,
            row_edges,
            cells,
            cmap=ListedColormap([VERDICT_COLOURS[k] for k in kinds]),
            norm=BoundaryNorm(range(len(kinds) + 1), len(kinds)),
            edgecolors="#dddddd",
            linewidth=0.3,
        )
        heat.grid(False)
        heat.set_xlabel(f"parameter {grid.parameter}")
        heat.set_ylabel("valence n")
        heat.set_title(f"C1 map of {grid.label}")
        present = [k for k in kinds if k in grid.verdicts.values()]
        heat.legend(
            handles=[Patch(facecolor=VERDICT_COLOURS[k], edgecolor="#999999", label=k) for k in present],
            loc="upper left",
            bbox_to_anchor=(0, -0.12),
            ncol=len(present),
        )
        palette = plt.get_cmap("viridis")
        for axes, values, name in ((lam, grid.lam, "λ"), (mu, grid.mu, "μ")):
            for row, n in enumerate(ns):
                colour = palette(row / max(1, len(ns) - 1))
                points = [(xs[i], values.get((n, i)), grid.verdicts.get((n, i))) for i in range(len(xs))]
                drawn = [(x, y, v) for x, y, v in points if y is not None]
                axes.plot([x for x, _, _ in drawn], [y for _, y, _ in drawn], "-", color=colour, linewidth=0.8)
                for verdict in VERDICT_MARKERS:
                    marked = [(x, y) for x, y, v in drawn if v == verdict]
                    if marked:
                        style = {**_marker(verdict, colour), "markersize": 2.5 if verdict == "certified" else 3.5}
                        (artist,) = axes.plot([x for x, _ in marked], [y for _, y in marked], linestyle="none", **style)
                        artist.set_gid(f"{name}:n={n}:{verdict}")
            axes.set_xlabel(f"parameter {grid.parameter}")
            axes.set_ylabel(f"{name} (dimensionless)")
            axes.set_title(f"{name}(n, {grid.parameter}), one curve per valence")
        flagged = {v for v in VERDICT_MARKERS if v != "certified" and v in grid.verdicts.values()}
        if flagged:
            lam.legend(handles=_legend([], [], flagged), loc="upper left", bbox_to_anchor=(0, -0.12), ncol=3)
        bar = figure.colorbar(plt.cm.ScalarMappable(cmap=palette, norm=plt.Normalize(ns[0], ns[-1])), ax=mu)
        bar.set_label("valence n")
        return save(figure, stem, formats)
