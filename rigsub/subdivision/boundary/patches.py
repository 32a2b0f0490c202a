"""Bézier conversions of the regular pieces next to a boundary, derived from the regular rules (BGZ §4.2, §5.1).

Away from the centre every vertex of R_k is regular or regular-boundary, so the
limit on a lattice cell is a polynomial (quartic on triangles for Loop,
bicubic on squares for Catmull–Clark) whose Bézier coefficients are M times
the cell's template of control points: the 1-ring of the triangle, or the
4 x 4 grid around the square, clipped to the half plane y >= 0 for a cell
with a corner on the boundary line (BGZ: "the limit map behaves as if we
would extend the mesh by its mirror image"). M is not typed in: the regular
rules map the template of a cell to those of its four children (A_i), de
Casteljau maps the Bézier coefficients of the cell to those of the children
(D_i), and M_child A_i = D_i M_cell with rows summing to 1 is solved exactly
for every cell shape reachable from the seeds (as rigsub/subdivision/patches.py
does for interior patches). Soundness: if matrices satisfy these relations
and the scheme converges on the regular (half) plane (BGZ's standing
assumption, §4), the Bézier polynomial of M p on a cell has, on every
descendant cell at every level, the coefficients M p_child of that cell's
template; these tend to the limit values (rows sum to 1, the template shrinks
to a point), so the polynomial is the limit function on the cell.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

from flint import fmpq, fmpq_mat

from rigsub.exact.bernstein import TensorBezier, TriBezier, tri_indices
from rigsub.kernel.errors import SchemeError
from rigsub.subdivision.boundary.halfplane import HEX, Point, regular_stencil

Cell = tuple[Point, ...]
ShapeKey = tuple[bool, Cell]
"""(boundary, corners): translated so that the first corner has x = 0 (and y = 0 off the boundary)."""


def is_boundary_cell(cell: Sequence[Point]) -> bool:
    """A cell with a corner on the line y = 0: its full template reaches below the boundary."""
    return any(y == 0 for _, y in cell)


def full_template(triangular: bool, cell: Sequence[Point]) -> list[Point]:
    """The regular template: corners and their hexagonal neighbours (triangles), or the 4 x 4 grid (squares)."""
    if triangular:
        seen: set[Point] = set()
        for x, y in cell:
            seen.add((x, y))
            for dx, dy in HEX:
                seen.add((x + dx, y + dy))
        return sorted(seen, key=lambda p: (p[1], p[0]))
    x0, y0 = cell[0]
    return sorted(((x0 + i, y0 + j) for i in range(-1, 3) for j in range(-1, 3)), key=lambda p: (p[1], p[0]))


def template(triangular: bool, cell: Sequence[Point]) -> tuple[Point, ...]:
    """The control points the piece over ``cell`` depends on (clipped to y >= 0 for a boundary cell), sorted."""
    points = full_template(triangular, cell)
    if is_boundary_cell(cell):
        points = [p for p in points if p[1] >= 0]
    return tuple(points)


def children(cell: Cell) -> list[Cell]:
    """The four cells (doubled coordinates) covering ``cell``, in the order of ``split4``."""
    if len(cell) == 3:
        p0, p1, p2 = ((2 * x, 2 * y) for x, y in cell)
        m01 = ((p0[0] + p1[0]) // 2, (p0[1] + p1[1]) // 2)
        m12 = ((p1[0] + p2[0]) // 2, (p1[1] + p2[1]) // 2)
        m20 = ((p2[0] + p0[0]) // 2, (p2[1] + p0[1]) // 2)
        return [(p0, m01, m20), (m01, p1, m12), (m20, m12, p2), (m01, m12, m20)]
    x0, y0 = 2 * cell[0][0], 2 * cell[0][1]

    def square(x: int, y: int) -> Cell:
        return ((x, y), (x + 1, y), (x + 1, y + 1), (x, y + 1))

    return [square(x0, y0), square(x0 + 1, y0), square(x0 + 1, y0 + 1), square(x0, y0 + 1)]


def _translate(cell: Cell, boundary: bool) -> Cell:
    x0, y0 = cell[0]
    dy = 0 if boundary else y0
    return tuple((x - x0, y - dy) for x, y in cell)


def shape_key(cell: Cell) -> tuple[ShapeKey, int]:
    """(key, r): the canonical shape over cyclic relabellings of a triangle's corners, with cell[m] = canonical
    corner (m + r) mod 3; squares keep their one corner order (r = 0)."""
    boundary = is_boundary_cell(cell)
    if len(cell) != 3:
        return (boundary, _translate(cell, boundary)), 0
    options = [(_translate(tuple(cell[(m - r) % 3] for m in range(3)), boundary), r) for r in range(3)]
    best, r = min(options)
    return (boundary, best), r


def row_map(degree: int, shift: int) -> list[int]:
    """Row i of a relabelled triangle's M is row row_map[i] of the canonical M."""
    position = {idx: n for n, idx in enumerate(tri_indices(degree))}
    out = []
    for idx in tri_indices(degree):
        canon = [0, 0, 0]
        for m in range(3):
            canon[(m + shift) % 3] = idx[m]
        out.append(position[(canon[0], canon[1], canon[2])])
    return out


@dataclass(frozen=True)
class PatchBasis:
    """Exact conversions M for every cell shape reachable from the seeds, for one lattice kind."""

    triangular: bool
    conversions: dict[ShapeKey, tuple[tuple[fmpq, ...], ...]]

    @property
    def degree(self) -> int | tuple[int, int]:
        """4 (quartic triangles) or (3, 3) (bicubic squares)."""
        return 4 if self.triangular else (3, 3)

    def matrix(self, cell: Cell) -> tuple[tuple[fmpq, ...], ...]:
        """M of ``cell``: row r = Bézier coefficient r (``tri_indices`` order / row-major u, v), column = template
        point (``template`` order)."""
        key, shift = shape_key(cell)
        rows = self.conversions.get(key)
        if rows is None:
            raise KeyError(f"no Bézier conversion derived for the cell shape {key}")
        if not self.triangular or shift == 0:
            return rows
        return tuple(rows[i] for i in row_map(4, shift))


def _bezier_size(triangular: bool) -> int:
    return 15 if triangular else 16


def _unit_children(triangular: bool, k: int) -> tuple:
    if triangular:
        return TriBezier(4, [fmpq(int(i == k)) for i in range(15)]).split4()
    return TensorBezier(3, 3, [[fmpq(int(4 * i + j == k)) for j in range(4)] for i in range(4)]).split4()


def _coefficients(poly: TriBezier | TensorBezier) -> list[fmpq]:
    return list(poly.coeffs) if isinstance(poly, TriBezier) else poly.flat()


def derive_basis(triangular: bool, seeds: Sequence[Cell]) -> PatchBasis:
    """Solve M_child A_i = D_i M_cell (and affine invariance) exactly for all shapes reachable from ``seeds``.

    Cells with a corner on y = 0 refine with the half-plane rules, others
    with the plane rules. Raises SchemeError when a refined template leaves
    its parent's template or the system has no unique solution.
    """
    keys = sorted({shape_key(tuple(c))[0] for c in seeds})
    return _derive(triangular, tuple(keys))


@lru_cache(maxsize=8)
def _derive(triangular: bool, seed_keys: tuple[ShapeKey, ...]) -> PatchBasis:
    nb = _bezier_size(triangular)
    unit = [_unit_children(triangular, k) for k in range(nb)]
    shapes: list[ShapeKey] = []
    pending = list(seed_keys)
    relations = []
    while pending:
        key = pending.pop()
        if key in shapes:
            continue
        shapes.append(key)
        boundary, corners = key
        cell = corners if boundary else tuple((x + 5, y + 5) for x, y in corners)
        coarse = template(triangular, cell)
        coarse_index = {p: i for i, p in enumerate(coarse)}
        for i, kid in enumerate(children(cell)):
            rows = []
            for p in template(triangular, kid):
                row = [fmpq(0)] * len(coarse)
                for old, w in regular_stencil(triangular, boundary, p).items():
                    if old not in coarse_index:
                        raise SchemeError(f"the refined template of {kid} leaves the template of {cell}")
                    row[coarse_index[old]] += w
                rows.append(row)
            d = [[_coefficients(unit[k][i])[r] for k in range(nb)] for r in range(nb)]
            kid_key, shift = shape_key(kid)
            relations.append((kid_key, shift, rows, key, d))
            if kid_key not in shapes:
                pending.append(kid_key)
    return PatchBasis(triangular, _solve(triangular, shapes, relations))


def _solve(triangular: bool, shapes: list[ShapeKey], relations: list) -> dict[ShapeKey, tuple[tuple[fmpq, ...], ...]]:
    nb = _bezier_size(triangular)
    sizes = {s: len(template(triangular, s[1] if s[0] else tuple((x + 5, y + 5) for x, y in s[1]))) for s in shapes}
    base: dict[ShapeKey, int] = {}
    total = 0
    for s in shapes:
        base[s] = total
        total += nb * sizes[s]

    def var(s: ShapeKey, r: int, c: int) -> int:
        return base[s] + r * sizes[s] + c

    maps = {shift: (row_map(4, shift) if triangular else list(range(nb))) for shift in range(3)}
    equations: list[tuple[dict[int, fmpq], fmpq]] = []
    for kid_key, shift, a_rows, parent_key, d in relations:
        rows_of_child = maps[shift]
        for r in range(nb):
            for c in range(sizes[parent_key]):
                eq: dict[int, fmpq] = {}
                for k, a_row in enumerate(a_rows):
                    if a_row[c] != 0:
                        key = var(kid_key, rows_of_child[r], k)
                        eq[key] = eq.get(key, fmpq(0)) + a_row[c]
                for k in range(nb):
                    if d[r][k] != 0:
                        key = var(parent_key, k, c)
                        eq[key] = eq.get(key, fmpq(0)) - d[r][k]
                equations.append((eq, fmpq(0)))
    for s in shapes:
        for r in range(nb):
            equations.append(({var(s, r, c): fmpq(1) for c in range(sizes[s])}, fmpq(1)))
    system = fmpq_mat(len(equations), total + 1)
    for i, (eq, rhs) in enumerate(equations):
        for j, v in eq.items():
            system[i, j] = v
        system[i, total] = rhs
    reduced, rank = system.rref()
    if rank and all(reduced[rank - 1, j] == 0 for j in range(total)):
        raise SchemeError("the Bézier conversion equations are inconsistent")
    if rank != total:
        raise SchemeError(f"the Bézier conversion is not determined by the regular rules (rank {rank} < {total})")
    solution = [reduced[i, total] for i in range(total)]
    return {s: tuple(tuple(solution[var(s, r, c)] for c in range(sizes[s])) for r in range(nb)) for s in shapes}
