"""Dual refinement of quadrilateral nets (Doo–Sabin type): one new point per (face, corner)."""

from __future__ import annotations

from typing import ClassVar

from rigsub.check.lattice import Grid, Label, U
from rigsub.check.operators import Row, Stencils, add, stencils
from rigsub.kernel.errors import SchemaError

H = U // 2
RING = ((-H, -H), (H, -H), (H, H), (-H, H))
"""The corners of a face around its centre, counter-clockwise."""


class DualQuad:
    """The new point of face c next to its corner i: corner * (corner i) + adjacent * (corners i +- 1) + opposite *
    (corner i + 2). Old points are the half-integer face corners; the new point of corner c + sigma H of the face
    with centre c has the doubled coordinates 2c + sigma H. The central n-gon's points are the extraordinary ones."""

    name = "dual-quad"
    lattice = "quad"
    centre = "face"
    regular_valence = 4
    split = 2
    LAYOUT: ClassVar[dict[str, tuple[str, ...]]] = {"face": ("corner", "adjacent", "opposite")}

    def __init__(self, regular: Stencils, grid: Grid) -> None:
        face = stencils(regular, self.LAYOUT, self.name)["face"]
        self.grid = grid
        self.weights = (face["corner"], face["adjacent"], face["opposite"], face["adjacent"])

    def extraordinary(self) -> list[Label]:
        """The corner point next to the central n-gon: its rule reads the n-gon, so a scheme must state it."""
        return [(0, H, H)]

    def row(self, label: Label) -> Row:
        """The row of a new corner point (Doo–Sabin type): the corner, adjacent and opposite weights on the old face's
        corners, read from the lattice; the central n-gon's corners only at the regular valence (elsewhere
        SchemaError: they need stated rows)."""
        g = self.grid
        s, x, y = label
        sx = 1 if ((x - H) // U) % 2 == 0 else -1
        sy = 1 if ((y - H) // U) % 2 == 0 else -1
        cx, cy = (x - sx * H) // 2, (y - sy * H) // 2
        row: Row = {}
        i = RING.index((sx * H, sy * H))
        if (cx, cy) == (0, 0):
            if g.n != self.regular_valence:
                raise SchemaError(f"operator {self.name}: the central {g.n}-gon's points need stated rows")
            corner = g.canon(s, sx * H, sy * H)
            for m, w in enumerate(self.weights):
                add(row, ((corner[0] + m) % g.n, H, H), w)
            return row
        for m, w in enumerate(self.weights):
            dx, dy = RING[(i + m) % 4]
            add(row, g.canon(s, cx + dx, cy + dy), w)
        return row


OPERATOR = DualQuad
