"""The midpoint scheme of order 2 on triangular nets (umlauf2003 §2): refine by midpoints, then two nets of face
midpoints, evaluated as one step."""

from __future__ import annotations

from typing import ClassVar

from flint import fmpq

from rigsub.check.lattice import CENTRE, Grid, Label, U
from rigsub.check.numbers import Num
from rigsub.check.operators import Row, Stencils, add, stencils
from rigsub.check.operators.primal_triangle import keep_and_midpoints

HEXAGON = ((U, 0), (0, U), (-U, U), (-U, 0), (0, -U), (U, -U))


class MidpointTriangle:
    """Two consecutive nets of face midpoints of the midpoint-refined net average, for each vertex, the centroids of
    the faces around it: the new vertex is the mean over its triangles of the mean of their corners. It has no
    regular weights and no extraordinary rule (it is defined the same way at every valence)."""

    name = "midpoint-triangle"
    lattice = "triangle"
    centre = "vertex"
    regular_valence = 6
    split = 2
    LAYOUT: ClassVar[dict[str, tuple[str, ...]]] = {}

    def __init__(self, regular: Stencils, grid: Grid) -> None:
        stencils(regular, self.LAYOUT, self.name)
        self.grid = grid
        self.refine = keep_and_midpoints(grid)
        self._midpoint_rows: dict[Label, Row] = {}

    def extraordinary(self) -> list[Label]:
        """None: the midpoint operator is defined at every valence (umlauf2003 §2)."""
        return []

    def row(self, label: Label) -> Row:
        """The row of a new point: refine (keep the vertices, add the edge midpoints), then take face midpoints twice
        (umlauf2003 §2, order 2), composed as the average of the centroids of the refined triangles around the point;
        exactly."""
        g = self.grid
        if label == CENTRE:
            triangles = [(CENTRE, (k, U, 0), ((k + 1) % g.n, U, 0)) for k in range(g.n)]
        else:
            s, x, y = label
            corners = [g.canon(s, x + dx, y + dy) for dx, dy in HEXAGON]
            triangles = [(label, corners[k], corners[(k + 1) % 6]) for k in range(6)]
        row: Row = {}
        weight = Num.rational(fmpq(1, 3 * len(triangles)))
        for triangle in triangles:
            for corner in triangle:
                for old, w in self._midpoint_row(corner).items():
                    add(row, old, w * weight)
        return row

    def _midpoint_row(self, label: Label) -> Row:
        """The midpoint-refined net's row of ``label`` (read only; each computed once per check)."""
        row = self._midpoint_rows.get(label)
        if row is None:
            row = self._midpoint_rows[label] = self.refine.row(label)
        return row


OPERATOR = MidpointTriangle
