"""Primal quadrisection of triangular nets (Loop type): vertex points and edge points by their stencils."""

from __future__ import annotations

from typing import ClassVar

from flint import fmpq

from rigsub.check.lattice import CENTRE, Grid, Label, U
from rigsub.check.numbers import Num
from rigsub.check.operators import Row, Stencils, add, stencils

H = U // 2
NEIGHBOURS = ((U, 0), (-U, 0), (0, U), (0, -U), (U, -U), (-U, U))


class PrimalTriangle:
    """New vertex point 2v: center * v + edge * (each neighbour); new edge point u + v: endpoint * (u, v) + wing *
    (the opposite corners of the two triangles at the edge). Points are labelled in doubled coordinates."""

    name = "primal-triangle"
    lattice = "triangle"
    centre = "vertex"
    regular_valence = 6
    split = 2
    LAYOUT: ClassVar[dict[str, tuple[str, ...]]] = {"vertex": ("center", "edge"), "edge": ("endpoint", "wing")}

    def __init__(self, regular: Stencils, grid: Grid) -> None:
        rules = stencils(regular, self.LAYOUT, self.name)
        self.grid = grid
        self.vertex = rules["vertex"]
        self.edge = rules["edge"]

    def extraordinary(self) -> list[Label]:
        """The centre: its rule reads the n neighbours, so a scheme states it at valences other than 6."""
        return [CENTRE]

    def row(self, label: Label) -> Row:
        """The row of a new vertex or edge point of triangle quadrisection (Loop type) by the regular stencils, read
        from the lattice around the point; the centre's row from the vertex stencil at valence n."""
        g = self.grid
        row: Row = {}
        if label == CENTRE:
            add(row, CENTRE, self.vertex["center"])
            for k in range(g.n):
                add(row, (k, U, 0), self.vertex["edge"])
            return row
        s, x, y = label
        odd_x, odd_y = (x // U) % 2, (y // U) % 2
        mx, my = x // 2, y // 2

        def at(dx: int, dy: int) -> Label:
            return g.canon(s, mx + dx, my + dy)

        if not odd_x and not odd_y:
            add(row, at(0, 0), self.vertex["center"])
            for d in NEIGHBOURS:
                add(row, at(*d), self.vertex["edge"])
            return row
        if odd_x and not odd_y:
            ends, wings = [(-H, 0), (H, 0)], [(-H, U), (H, -U)]
        elif odd_y and not odd_x:
            ends, wings = [(0, -H), (0, H)], [(U, -H), (-U, H)]
        else:
            ends, wings = [(-H, H), (H, -H)], [(-H, -H), (H, H)]
        for d in ends:
            add(row, at(*d), self.edge["endpoint"])
        for d in wings:
            add(row, at(*d), self.edge["wing"])
        return row


def keep_and_midpoints(grid: Grid) -> PrimalTriangle:
    """The split that keeps every vertex and puts each new edge point at its edge's midpoint."""
    zero, one, half = Num.rational(0), Num.rational(1), Num.rational(fmpq(1, 2))
    return PrimalTriangle({"vertex": {"center": one, "edge": zero}, "edge": {"endpoint": half, "wing": zero}}, grid)


OPERATOR = PrimalTriangle
