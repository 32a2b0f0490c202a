"""Primal quadrisection of quadrilateral nets (Catmull–Clark type): vertex, edge and face points by stencils."""

from __future__ import annotations

from typing import ClassVar

from rigsub.check.lattice import CENTRE, Grid, Label, U
from rigsub.check.operators import Row, Stencils, add, stencils

H = U // 2
EDGE_NEIGHBOURS = ((U, 0), (-U, 0), (0, U), (0, -U))
DIAGONALS = ((U, U), (U, -U), (-U, U), (-U, -U))


class PrimalQuad:
    """New vertex point: center * v + edge * (edge neighbours) + diagonal * (face-diagonal neighbours); new edge
    point: endpoint * (its two ends) + wing * (the four other corners of its two faces); new face point: corner *
    (each corner of the face). Points are labelled in doubled coordinates."""

    name = "primal-quad"
    lattice = "quad"
    centre = "vertex"
    regular_valence = 4
    split = 2
    LAYOUT: ClassVar[dict[str, tuple[str, ...]]] = {
        "vertex": ("center", "edge", "diagonal"),
        "edge": ("endpoint", "wing"),
        "face": ("corner",),
    }

    def __init__(self, regular: Stencils, grid: Grid) -> None:
        rules = stencils(regular, self.LAYOUT, self.name)
        self.grid = grid
        self.vertex, self.edge, self.face = rules["vertex"], rules["edge"], rules["face"]

    def extraordinary(self) -> list[Label]:
        """The centre: its rule reads the n edge and n diagonal neighbours, so a scheme states it at valences other than
        4."""
        return [CENTRE]

    def row(self, label: Label) -> Row:
        """The row of a new vertex, edge or face point of quadrisection (Catmull–Clark type) by the regular stencils,
        read from the lattice around the point; the centre's row from the vertex stencil at valence n."""
        g = self.grid
        row: Row = {}
        if label == CENTRE:
            add(row, CENTRE, self.vertex["center"])
            for k in range(g.n):
                add(row, (k, U, 0), self.vertex["edge"])
                add(row, (k, U, U), self.vertex["diagonal"])
            return row
        s, x, y = label
        odd_x, odd_y = (x // U) % 2, (y // U) % 2
        mx, my = x // 2, y // 2

        def at(dx: int, dy: int) -> Label:
            return g.canon(s, mx + dx, my + dy)

        if not odd_x and not odd_y:
            add(row, at(0, 0), self.vertex["center"])
            for d in EDGE_NEIGHBOURS:
                add(row, at(*d), self.vertex["edge"])
            for d in DIAGONALS:
                add(row, at(*d), self.vertex["diagonal"])
            return row
        if odd_x and odd_y:
            for d in ((-H, -H), (H, -H), (H, H), (-H, H)):
                add(row, at(*d), self.face["corner"])
            return row
        if odd_x:
            ends, wings = [(-H, 0), (H, 0)], [(-H, U), (H, U), (-H, -U), (H, -U)]
        else:
            ends, wings = [(0, -H), (0, H)], [(U, -H), (U, H), (-U, -H), (-U, H)]
        for d in ends:
            add(row, at(*d), self.edge["endpoint"])
        for d in wings:
            add(row, at(*d), self.edge["wing"])
        return row


OPERATOR = PrimalQuad
