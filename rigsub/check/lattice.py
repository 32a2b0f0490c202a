"""The checker's view of the sector charts: canonical labels, adjacent-chart coordinates, symmetries, norms."""

from __future__ import annotations

from rigsub.kernel.model import COORDINATE_UNIT

U = COORDINATE_UNIT
CENTRE = (-1, 0, 0)
Label = tuple[int, int, int]


class Grid:
    """Sector charts of the triangular or square lattice around a centre of valence n (coordinates in 1/6)."""

    def __init__(self, kind: str, valence: int) -> None:
        if kind not in ("triangle", "quad"):
            raise ValueError(f"unknown lattice {kind!r}")
        self.triangular = kind == "triangle"
        self.n = valence

    def previous_chart(self, x: int, y: int) -> tuple[int, int]:
        """The coordinates in chart s - 1 of the point (x, y) of chart s."""
        return (-y, x + y) if self.triangular else (-y, x)

    def next_chart(self, x: int, y: int) -> tuple[int, int]:
        """The coordinates in chart s + 1 of the point (x, y) of chart s."""
        return (x + y, -x) if self.triangular else (y, -x)

    def canon(self, s: int, x: int, y: int) -> Label:
        """The label of chart-s point (x, y): x > 0, y >= 0 in the sector that holds it."""
        steps = 0
        while not (x > 0 and y >= 0):
            if x == 0 and y == 0:
                return CENTRE
            if y < 0:
                x, y, s = *self.previous_chart(x, y), s - 1
            else:
                x, y, s = *self.next_chart(x, y), s + 1
            steps += 1
            if steps > 3:
                raise ValueError("point too far from its chart")
        return (s % self.n, x, y)

    def coordinates(self, label: Label, chart: int) -> tuple[int, int]:
        """The coordinates of a label in the chart of an adjacent (or the same) sector."""
        if label == CENTRE:
            return 0, 0
        s, x, y = label
        d = (s - chart) % self.n
        if d == 0:
            return x, y
        if d == 1:
            # chart s = chart + 1 -> chart: invert next_chart
            return (-y, x + y) if self.triangular else (-y, x)
        if d == self.n - 1:
            return (x + y, -x) if self.triangular else (y, -x)
        raise ValueError("labels are not in adjacent sectors")

    def regular_coordinates(self, label: Label) -> tuple[int, int]:
        """Chart-0 coordinates of any label of a regular lattice (the charts are then one linear system)."""
        if label == CENTRE:
            return 0, 0
        s, x, y = label
        for _ in range(s):
            x, y = self.previous_chart(x, y)
        return x, y

    def norm(self, label: Label) -> int:
        """The chart norm of a label: x + y on the triangular lattice, max(x, y) on the square lattice (0 at the
        centre); the neighbourhood of radius r holds the labels of norm <= r."""
        if label == CENTRE:
            return 0
        _, x, y = label
        return x + y if self.triangular else max(x, y)

    def rotate_by(self, label: Label, steps: int) -> Label:
        """The label rotated by ``steps`` sectors (the centre is fixed)."""
        return label if label == CENTRE else ((label[0] + steps) % self.n, label[1], label[2])

    def reflect(self, label: Label) -> Label:
        """The label's image under the reflection of the sector charts that maps sector s to sector -s - 1 (swapping x
        and y); the centre is fixed."""
        return label if label == CENTRE else self.canon(-label[0] - 1, label[2], label[1])
