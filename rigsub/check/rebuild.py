"""The checker's own construction of the subdivision matrix from a scheme definition, point by point.

Each new point is located by its chart coordinates (even coordinates: a
vertex point; mixed: an edge point; odd: a face point; for dual schemes the
face and corner it comes from) and its stencil is read from the lattice
around it. Composite steps are evaluated as a whole: two consecutive nets of
face midpoints on a triangular net average, for each vertex, the centroids of
the faces around it.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from rigsub.check.lattice import CENTRE, Grid, Label, U
from rigsub.check.numbers import ONE, ZERO, Num
from rigsub.kernel.balls import fmpq
from rigsub.kernel.schema import SchemaError, field

Row = dict[Label, Num]

H = U // 2


class CheckFailure(Exception):
    """A claim that does not verify, with the reason."""


def _add(row: Row, label: Label, weight: Num) -> None:
    if weight.is_zero():
        return
    total = row[label] + weight if label in row else weight
    if total.is_zero():
        row.pop(label, None)
    else:
        row[label] = total


def _scale(row: Row, weight: Num) -> Row:
    return {k: v * weight for k, v in row.items()}


@dataclass
class PrimalRule:
    centre: tuple[Num, Num, Num]
    regular: tuple[Num, Num, Num]
    endpoint: Num
    wing: Num
    face: Num | None


def _vertex_rule(data: Any) -> tuple[Num, Num, Num]:
    return (Num.read(field(data, "center")), Num.read(field(data, "edge")), Num.read(field(data, "diagonal")))


class Rebuild:
    """Rows of S for every label of the neighbourhood, from the exact definition."""

    def __init__(self, definition: dict[str, Any]) -> None:
        self.kind = field(definition, "lattice")
        self.centre_kind = field(definition, "center")
        self.n = int(field(definition, "valence"))
        if self.n < 3:
            raise SchemaError("valence below 3")
        self.grid = Grid(self.kind, self.n)
        self.radius = int(Fraction(field(definition, "radius")) * U)
        ops = [field(step, "op") for step in field(definition, "steps")]
        steps = field(definition, "steps")
        self.mode = "+".join(ops)
        if self.mode == "primal-split" or self.mode == "primal-split+dual-centroid+dual-centroid":
            step = steps[0]
            face = field(step, "face_corner")
            self.primal = PrimalRule(
                _vertex_rule(field(step, "extraordinary_vertex")),
                _vertex_rule(field(step, "regular_vertex")),
                Num.read(field(step, "edge", "endpoint")),
                Num.read(field(step, "edge", "wing")),
                None if face is None else Num.read(face),
            )
        elif self.mode == "dual-split":
            self.regular_face = [Num.read(w) for w in field(steps[0], "regular_face")]
            self.central_face = [Num.read(w) for w in field(steps[0], "extraordinary_face")]
            if len(self.regular_face) != 4 or len(self.central_face) != self.n:
                raise SchemaError("dual face rules have the wrong number of weights")
        else:
            raise SchemaError(f"the checker does not know the operator sequence {self.mode}")
        if self.mode.endswith("dual-centroid") and not self.grid.triangular:
            raise SchemaError("midpoint steps are checked on triangular nets only")

    # -- the neighbourhood ---------------------------------------------------------------------------------
    def sector_labels(self) -> list[Label]:
        """The points of sector 0 in the neighbourhood (norm <= radius), plus the centre for primal schemes."""
        out: list[Label] = [CENTRE] if self.centre_kind == "vertex" else []
        first = U if self.centre_kind == "vertex" else H
        low_y = 0 if self.centre_kind == "vertex" else H
        for x in range(first, self.radius + U, U):
            for y in range(low_y, self.radius + U, U):
                if self.grid.norm((0, x, y)) <= self.radius:
                    out.append((0, x, y))
        return out

    def rows(self) -> dict[Label, Row]:
        """The rows of the centre and of sector 0: the whole block-circulant matrix.

        The point rules never use the sector index except through chart
        coordinates relative to the point and canonical labels, and
        canonicalisation commutes with the rotation of sectors; so the row of a
        point of sector s is the row of its sector-0 copy rotated by s.
        """
        return {label: self.row(label) for label in self.sector_labels()}

    def in_neighbourhood(self, label: Label) -> bool:
        return (
            label == CENTRE
            if self.centre_kind == "vertex" and label == CENTRE
            else (label != CENTRE and self.grid.norm(label) <= self.radius)
        )

    def rotated(self, row: Row, steps: int) -> Row:
        return {self.grid.rotate_by(k, steps): w for k, w in row.items()}

    def row(self, label: Label) -> Row:
        if self.mode == "primal-split":
            return self.primal_point(label)
        if self.mode == "dual-split":
            return self.dual_point(label)
        return self.midpoint_point(label)

    # -- primal quadrisection -------------------------------------------------------------------------------
    def primal_point(self, label: Label) -> Row:
        g, rule = self.grid, self.primal
        row: Row = {}
        if label == CENTRE:
            centre, edge, diagonal = rule.centre
            _add(row, CENTRE, centre)
            for k in range(self.n):
                _add(row, (k, U, 0), edge)
                if not g.triangular:
                    _add(row, (k, U, U), diagonal)
            return row
        s, x, y = label
        odd_x, odd_y = (x // U) % 2, (y // U) % 2
        mx, my = x // 2, y // 2

        def at(dx: int, dy: int) -> Label:
            return g.canon(s, mx + dx, my + dy)

        if not odd_x and not odd_y:
            centre, edge, diagonal = rule.regular
            _add(row, at(0, 0), centre)
            if g.triangular:
                offsets = [(U, 0), (-U, 0), (0, U), (0, -U), (U, -U), (-U, U)]
            else:
                offsets = [(U, 0), (-U, 0), (0, U), (0, -U)]
                for d in ((U, U), (U, -U), (-U, U), (-U, -U)):
                    _add(row, at(*d), diagonal)
            for d in offsets:
                _add(row, at(*d), edge)
            return row
        if g.triangular:
            if odd_x and not odd_y:
                ends, wings = [(-H, 0), (H, 0)], [(-H, U), (H, -U)]
            elif odd_y and not odd_x:
                ends, wings = [(0, -H), (0, H)], [(U, -H), (-U, H)]
            else:
                ends, wings = [(-H, H), (H, -H)], [(-H, -H), (H, H)]
        else:
            if odd_x and odd_y:
                if rule.face is None:
                    raise SchemaError("a quadrisection of squares needs a face weight")
                for d in ((-H, -H), (H, -H), (H, H), (-H, H)):
                    _add(row, at(*d), rule.face)
                return row
            if odd_x:
                ends, wings = [(-H, 0), (H, 0)], [(-H, U), (H, U), (-H, -U), (H, -U)]
            else:
                ends, wings = [(0, -H), (0, H)], [(U, -H), (U, H), (-U, -H), (-U, H)]
        for d in ends:
            _add(row, at(*d), rule.endpoint)
        for d in wings:
            _add(row, at(*d), rule.wing)
        return row

    # -- Doo-Sabin type -----------------------------------------------------------------------------------
    def dual_point(self, label: Label) -> Row:
        g = self.grid
        s, x, y = label
        # x = 2 c + sigma h with c the face centre (multiple of U), sigma = +-1
        sx = 1 if ((x - H) // U) % 2 == 0 else -1
        sy = 1 if ((y - H) // U) % 2 == 0 else -1
        cx, cy = (x - sx * H) // 2, (y - sy * H) // 2
        row: Row = {}
        if (cx, cy) == (0, 0):
            corner = g.canon(s, sx * H, sy * H)
            i = corner[0]
            for m, w in enumerate(self.central_face):
                _add(row, ((i + m) % self.n, H, H), w)
            return row
        ring = [(-H, -H), (H, -H), (H, H), (-H, H)]
        i = ring.index((sx * H, sy * H))
        for m, w in enumerate(self.regular_face):
            dx, dy = ring[(i + m) % 4]
            _add(row, g.canon(s, cx + dx, cy + dy), w)
        return row

    # -- refine, then two nets of face midpoints (triangles) ----------------------------------------------------
    def midpoint_point(self, label: Label) -> Row:
        g = self.grid
        if label == CENTRE:
            triangles = [(CENTRE, (k, U, 0), ((k + 1) % self.n, U, 0)) for k in range(self.n)]
        else:
            s, x, y = label
            ring = [(U, 0), (0, U), (-U, U), (-U, 0), (0, -U), (U, -U)]
            corners = [g.canon(s, x + dx, y + dy) for dx, dy in ring]
            triangles = [(label, corners[k], corners[(k + 1) % 6]) for k in range(6)]
        row: Row = {}
        weight = Num.rational(fmpq(1, 3 * len(triangles)))
        for triangle in triangles:
            for corner in triangle:
                for old, w in self.primal_point(corner).items():
                    _add(row, old, w * weight)
        return row


def check_structure(rebuild: Rebuild, rows: dict[Label, Row]) -> None:
    """Exactly: invariance of the neighbourhood, rows summing to 1, real weights, rotation and reflection symmetry.

    ``rows`` holds the centre and sector 0; rows of other sectors are their
    rotations, so S commutes with the rotation exactly when the centre's row
    is rotation invariant, and with the reflection when the reflection of each
    of these rows is the row of the reflected point.
    """
    g = rebuild.grid
    seen: set[int] = set()
    for label, row in rows.items():
        total = ZERO
        rational_total = fmpq(0)
        for old, w in row.items():
            if not rebuild.in_neighbourhood(old):
                raise CheckFailure(f"the neighbourhood is not invariant: point {label} depends on {old}")
            q = w.as_rational()
            if q is not None:
                rational_total += q
                continue
            if id(w) not in seen:
                if w.conjugate() != w:
                    raise CheckFailure(f"a weight of point {label} is not real")
                seen.add(id(w))
            total = total + w
        if total + Num.rational(rational_total) != ONE:
            raise CheckFailure(f"the row of point {label} does not sum to 1")

    def row_of(label: Label) -> Row:
        if label == CENTRE:
            return rows[CENTRE]
        return rebuild.rotated(rows[(0, label[1], label[2])], label[0])

    if CENTRE in rows:
        centre = rows[CENTRE]
        if rebuild.rotated(centre, 1) != centre:
            raise CheckFailure("S does not commute with the rotation at the centre")
    for label, row in rows.items():
        image = row_of(g.reflect(label))
        reflected = {g.reflect(k): w for k, w in row.items()}
        if image != reflected:
            raise CheckFailure(f"S does not commute with the reflection at point {label}")
