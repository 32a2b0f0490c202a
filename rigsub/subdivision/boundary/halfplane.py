"""The regular rules on the plane and on the half plane y >= 0 in chart coordinates (a second implementation).

Points are integer chart coordinates (x, y) (x E_0 + y E_1); a new point
(nx, ny) of the refined lattice (doubled coordinates) gets its stencil over the
old lattice. Triangles (Loop, BGZ Fig. 2 "interior vertex"/"boundary vertex"):
neighbours (+-1, 0), (0, +-1), (1, -1), (-1, 1); vertex 10/16 + 1/16 each,
edge 3/8, 3/8, 1/8 on the two common neighbours. Squares (Catmull–Clark, BGZ
Fig. 5): vertex 9/16, 3/32 per edge neighbour, 1/64 per diagonal; edge 3/8,
3/8, 1/16 per wing; face 1/4. On the half plane the line y = 0 is the
boundary: vertex 3/4, 1/8, 1/8 along it and edge 1/2, 1/2 (the cubic
B-spline); every other rule is the plane rule (its support stays in y >= 0).
Used to derive the Bézier conversions and to check that R_k refines like the
regular (half) plane away from its centre.
"""

from __future__ import annotations

from flint import fmpq

Point = tuple[int, int]
LatticeStencil = dict[Point, fmpq]

HEX = ((1, 0), (-1, 0), (0, 1), (0, -1), (1, -1), (-1, 1))
SQUARE_EDGE = ((1, 0), (-1, 0), (0, 1), (0, -1))
SQUARE_DIAGONAL = ((1, 1), (-1, 1), (1, -1), (-1, -1))


def _plus(a: Point, d: Point) -> Point:
    return (a[0] + d[0], a[1] + d[1])


def regular_stencil(triangular: bool, half_plane: bool, new: Point) -> LatticeStencil:
    """The stencil of the refined point ``new`` (doubled coordinates) over the old lattice points."""
    nx, ny = new
    if half_plane and ny < 0:
        raise ValueError(f"{new} is outside the half plane")
    out: LatticeStencil = {}

    def add(p: Point, w: fmpq) -> None:
        out[p] = out.get(p, fmpq(0)) + w

    if nx % 2 == 0 and ny % 2 == 0:
        v = (nx // 2, ny // 2)
        if half_plane and v[1] == 0:
            add(v, fmpq(3, 4))
            add(_plus(v, (1, 0)), fmpq(1, 8))
            add(_plus(v, (-1, 0)), fmpq(1, 8))
        elif triangular:
            add(v, fmpq(10, 16))
            for d in HEX:
                add(_plus(v, d), fmpq(1, 16))
        else:
            add(v, fmpq(9, 16))
            for d in SQUARE_EDGE:
                add(_plus(v, d), fmpq(3, 32))
            for d in SQUARE_DIAGONAL:
                add(_plus(v, d), fmpq(1, 64))
        return out
    if not triangular and nx % 2 == 1 and ny % 2 == 1:
        a = ((nx - 1) // 2, (ny - 1) // 2)
        for d in ((0, 0), (1, 0), (1, 1), (0, 1)):
            add(_plus(a, d), fmpq(1, 4))
        return out
    if triangular:
        direction = (1, 0) if ny % 2 == 0 else ((0, 1) if nx % 2 == 0 else (1, -1))
    else:
        direction = (1, 0) if ny % 2 == 0 else (0, 1)
    a = ((nx - direction[0]) // 2, (ny - direction[1]) // 2)
    b = _plus(a, direction)
    if half_plane and a[1] == 0 and b[1] == 0:
        add(a, fmpq(1, 2))
        add(b, fmpq(1, 2))
        return out
    add(a, fmpq(3, 8))
    add(b, fmpq(3, 8))
    if triangular:
        wings = [c for c in (_plus(a, d) for d in HEX) if (c[0] - b[0], c[1] - b[1]) in HEX]
        for c in wings:
            add(c, fmpq(1, 8))
    else:
        normal = (0, 1) if direction == (1, 0) else (1, 0)
        for side in (1, -1):
            offset = (side * normal[0], side * normal[1])
            add(_plus(a, offset), fmpq(1, 16))
            add(_plus(b, offset), fmpq(1, 16))
    if half_plane and any(p[1] < 0 for p in out):
        raise AssertionError("a half-plane rule left the half plane")
    return out
