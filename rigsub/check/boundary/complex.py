"""The checker's own chart arithmetic on the k-regular complex with boundary R_k (biermann-grundel-zorin2015 §3.1).

R_k is k sectors of the regular triangular (Loop) or square (Catmull–Clark) lattice around the boundary vertex.
Sector s (0 <= s < k) is the cone spanned by the edge directions E_s and E_(s+1); spokes 0 and k are the boundary
rays. A vertex is labelled (s, x, y) for x E_s + y E_(s+1) with x >= 1, y >= 0 and 0 <= s < k, or (k, x, 0) on
spoke k; the boundary vertex is CENTRE. Adjacent charts are related by the lattice's integer maps: on triangles
E_(s+2) = E_(s+1) - E_s, on squares E_(s+2) = -E_s. The reflection across the bisector of the boundary sector maps
E_i to E_(k-i).
"""

from __future__ import annotations

Label = tuple[int, int, int]
Point = tuple[int, int]
CENTRE: Label = (-1, 0, 0)

TRIANGLE_STEPS: tuple[Point, ...] = ((1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1))
"""The six edge directions of the triangular lattice in a sector chart (counter-clockwise)."""
SQUARE_STEPS: tuple[Point, ...] = ((1, 0), (0, 1), (-1, 0), (0, -1))
SQUARE_DIAGONALS: tuple[Point, ...] = ((1, 1), (-1, 1), (-1, -1), (1, -1))


class Complex:
    """R_k for one lattice ('triangle' or 'quad') and k >= 1 faces at the boundary vertex."""

    __slots__ = ("k", "triangular")

    def __init__(self, triangular: bool, k: int) -> None:
        if k < 1:
            raise ValueError("a boundary vertex has at least one face")
        self.triangular = triangular
        self.k = k

    def up(self, x: int, y: int) -> Point:
        """Chart s coordinates of a point -> its chart s+1 coordinates."""
        return (x + y, -x) if self.triangular else (y, -x)

    def down(self, x: int, y: int) -> Point:
        """Chart s coordinates of a point -> its chart s-1 coordinates."""
        return (-y, x + y) if self.triangular else (-y, x)

    def label(self, sector: int, x: int, y: int) -> Label | None:
        """The label of the chart-``sector`` point (x, y) (a chart of sectors 0..k-1), None outside R_k."""
        s = sector
        for _ in range(4 * self.k + 8):
            if x == 0 and y == 0:
                return CENTRE
            if y < 0:
                if s == 0:
                    return None
                x, y = self.down(x, y)
                s -= 1
            elif x <= 0:
                if s == self.k - 1:
                    return (self.k, y, 0) if x == 0 else None
                x, y = self.up(x, y)
                s += 1
            else:
                return (s, x, y)
        raise ValueError(f"the point ({x}, {y}) of chart {sector} winds around the boundary vertex")

    def chart(self, label: Label, sector: int) -> Point:
        """The coordinates of a label in the chart of ``sector``."""
        if label == CENTRE:
            return (0, 0)
        s, x, y = label
        while s < sector:
            x, y = self.up(x, y)
            s += 1
        while s > sector:
            x, y = self.down(x, y)
            s -= 1
        return (x, y)

    def home(self, label: Label) -> int:
        """A chart in which the label has coordinates x >= 0, y >= 0 (spoke k lives in chart k-1)."""
        return 0 if label == CENTRE else min(label[0], self.k - 1)

    def norm(self, label: Label) -> int:
        """Ring distance from the boundary vertex: x + y on triangles, max(x, y) on squares."""
        if label == CENTRE:
            return 0
        _, x, y = label
        return x + y if self.triangular else max(x, y)

    def ring(self, radius: int) -> list[Label]:
        """The vertices of norm <= radius: the centre, then each ring from spoke 0 to spoke k."""
        out = [CENTRE]
        for r in range(1, radius + 1):
            for s in range(self.k):
                if self.triangular:
                    out.extend((s, r - y, y) for y in range(r))
                else:
                    out.extend((s, r, y) for y in range(r + 1))
                    out.extend((s, x, r) for x in range(r - 1, 0, -1))
            out.append((self.k, r, 0))
        return out

    def on_boundary(self, label: Label) -> bool:
        """The boundary vertex and the vertices of spokes 0 and k."""
        return label == CENTRE or (label[2] == 0 and label[0] in (0, self.k))

    def reflect(self, label: Label) -> Label:
        """The reflection across the bisector of the boundary sector: E_i -> E_(k-i)."""
        if label == CENTRE:
            return label
        s, x, y = label
        if s == self.k:
            return (0, x, 0)
        image = self.label(self.k - 1 - s, y, x)
        assert image is not None
        return image

    def neighbours(self, label: Label) -> list[Label | None]:
        """The lattice neighbours of a vertex in counter-clockwise order (None where R_k ends), from its home chart."""
        s = self.home(label)
        x, y = self.chart(label, s)
        return [self.label(s, x + dx, y + dy) for dx, dy in (TRIANGLE_STEPS if self.triangular else SQUARE_STEPS)]
