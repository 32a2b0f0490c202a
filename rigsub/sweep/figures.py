"""The figures of a report, from a store's newest rows: λ, μ, λ − μ, p* and the time against the valence per
scheme, and the C1 map of each parameter sweep (drawn by rigsub.ui.report_plot)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from rigsub.sweep.report import C1Map, Report, groups, slug
from rigsub.sweep.store import Row
from rigsub.sweep.values import Key, as_float, gap, stored, warm_ups
from rigsub.ui.report_plot import QUANTITIES, Curve, Grid, Point, plot_c1_map, plot_curves


def curves(rows: dict[Key, Row], quantity: str) -> list[Curve]:
    """One curve per scheme label: every row's verdict and its value of ``quantity`` (``lambda``, ``mu``, ``gap``,
    ``p_star`` or ``seconds``) as floats for drawing, p* = ∞ flagged, the workers' first tasks flagged."""
    first = warm_ups(rows)
    out = []
    for label, members in groups(rows).items():
        points = []
        for r in members:
            mid: float | None
            if quantity == "seconds":
                mid, rad, infinite = r.seconds, 0.0, False
            else:
                mid, rad, infinite = as_float(gap(r) if quantity == "gap" else stored(r, quantity))
            warm = quantity == "seconds" and (r.scheme, r.params, r.valence) in first
            points.append(Point(r.valence, r.verdict, mid, rad, infinite, warm))
        out.append(Curve(label, tuple(points)))
    return out


def grid(c1: C1Map) -> Grid:
    """A C1 map as floats for drawing: verdicts and the midpoints of λ and μ per (valence, parameter index)."""
    verdicts, lam, mu = {}, {}, {}
    for (n, value), row in c1.cells.items():
        index = c1.values.index(value)
        verdicts[(n, index)] = row.verdict
        lam[(n, index)] = as_float(stored(row, "lambda"))[0]
        mu[(n, index)] = as_float(stored(row, "mu"))[0]
    return Grid(c1.label, c1.parameter, tuple(float(v) for v in c1.values), c1.valences, verdicts, lam, mu)


def write_figures(report: Report, out: Path, formats: Sequence[str]) -> list[str]:
    """Draw every figure of the report into ``out`` in each format (PNG, SVG, PDF); the paths written."""
    written: list[Path] = []
    for name, quantity in QUANTITIES.items():
        written += plot_curves(curves(report.rows, name), quantity, out / quantity.stem, formats)
    for c1 in report.maps:
        written += plot_c1_map(grid(c1), out / f"c1-map-{slug(c1.label)}", formats)
    return [str(p) for p in written]
