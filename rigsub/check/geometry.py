"""The checker's geometry of the segment domain: its cells, sub-cells, local coordinates and membership."""

from __future__ import annotations

from fractions import Fraction

from rigsub.check.lattice import U

Point = tuple[int, int]
Cell = tuple[Point, ...]

RING: dict[str, tuple[Cell, ...]] = {
    "triangle": (((U, 0), (2 * U, 0), (U, U)), ((0, U), (U, U), (0, 2 * U)), ((U, 0), (U, U), (0, U))),
    "quad": (
        ((U, 0), (2 * U, 0), (2 * U, U), (U, U)),
        ((U, U), (2 * U, U), (2 * U, 2 * U), (U, 2 * U)),
        ((0, U), (U, U), (U, 2 * U), (0, 2 * U)),
    ),
}
"""The segment domain Omega (umlauf2000 §2) as chart cells, the checker's own copy."""


def local_coordinates(cell: Cell, point: tuple[Fraction, Fraction]) -> tuple[Fraction, Fraction]:
    """Local affine coordinates (s, t) of a chart point in a cell (corner 0 + s a + t b)."""
    (x0, y0), a, b = cell[0], cell[1], cell[-1]
    px, py = point[0] - x0, point[1] - y0
    if len(cell) == 4:
        return px / U, py / U
    ax, ay, bx, by = a[0] - x0, a[1] - y0, b[0] - x0, b[1] - y0
    det = Fraction(ax * by - ay * bx)
    return (px * by - py * bx) / det, (ax * py - ay * px) / det


def in_cell(cell: Cell, x: Fraction, y: Fraction) -> bool:
    """Whether the chart point (x, y) lies in the (closed) cell."""
    if len(cell) == 4:
        return cell[0][0] <= x <= cell[2][0] and cell[0][1] <= y <= cell[2][1]
    crosses = [
        (cell[(i + 1) % 3][0] - cell[i][0]) * (y - cell[i][1]) - (cell[(i + 1) % 3][1] - cell[i][1]) * (x - cell[i][0])
        for i in range(3)
    ]
    return all(c >= 0 for c in crosses) or all(c <= 0 for c in crosses)


def split(cell: Cell) -> list[Cell]:
    """The four cells of the refined lattice (doubled coordinates) covering ``cell``, in split4 order."""
    if len(cell) == 3:
        a, b, c = cell

        def mid(p: Point, q: Point) -> Point:
            return (p[0] + q[0], p[1] + q[1])

        ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
        a2, b2, c2 = (2 * a[0], 2 * a[1]), (2 * b[0], 2 * b[1]), (2 * c[0], 2 * c[1])
        return [(a2, ab, ca), (ab, b2, bc), (ca, bc, c2), (ab, bc, ca)]
    x, y = 2 * cell[0][0], 2 * cell[0][1]
    return [
        tuple((x + dx + i, y + dy + j) for i, j in ((0, 0), (U, 0), (U, U), (0, U)))
        for dx, dy in ((0, 0), (U, 0), (U, U), (0, U))
    ]


def key_of(cell: Cell) -> tuple[tuple[Point, ...], Point]:
    """A cell's shape (its corners relative to its lower-left anchor, sorted) and that anchor."""
    anchor = (min(p[0] for p in cell), min(p[1] for p in cell))
    return tuple(sorted((x - anchor[0], y - anchor[1]) for x, y in cell)), anchor
