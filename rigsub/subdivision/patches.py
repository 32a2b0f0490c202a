"""Polynomial pieces of box-spline schemes: ring cells, templates, Bézier conversions derived by subdivision.

A scheme generalising box splines (Loop: quartic three-direction box spline;
Catmull–Clark: bicubic B-spline) has, on the regular part of a net, a
polynomial piece over each lattice cell that depends on a fixed template of
control points. Its Bézier coefficients are M · (template values) for a
matrix M per cell shape. M is derived from the regular stencils alone: the
regular refinement maps the template of a cell to the templates of its four
children (matrices A_i), and de Casteljau maps the Bézier coefficients of the
cell to those of the children (D_i), so M_child A_i = D_i M_cell; with
affine invariance (rows of M sum to 1) this linear system has one solution.

The pieces over a ring are the characteristic map only where every refinement of their templates uses regular
rows. Stated rows next to the extraordinary element break that on Omega; the ring 2^k Omega (``scaled_ring``,
``ring_scale``) lies farther out and is an equally good domain: x(u/2) = lambda x(u) (umlauf2000 §2-3), so the map
on 2^k Omega is lambda^-k times the map on Omega.
"""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

from flint import fmpq, fmpq_mat

from rigsub.exact.bernstein import TensorBezier, TriBezier, tri_indices
from rigsub.kernel.errors import SchemeError
from rigsub.kernel.limits import MAX_RING_SCALE
from rigsub.subdivision.lattice import UNIT, Charts, Label
from rigsub.subdivision.matrix import build_subdivision_matrix, regular_version
from rigsub.subdivision.rules import Rules

Point = tuple[int, int]
"""A point of a sector chart in units of 1/UNIT."""


class Template(enum.Enum):
    """Which control points determine the piece over a cell."""

    BOX_222 = "box-222"  # quartic three-direction box spline: the cell's corners and their six neighbours
    BICUBIC = "bicubic"  # bicubic B-spline: the 4 x 4 grid around a unit square
    BIQUADRATIC_DUAL = "biquadratic-dual"  # biquadratic B-spline on the dual grid: 3 x 3 face centres


@dataclass(frozen=True)
class PatchLayout:
    """The polynomial structure of a scheme's regular part, and the cells of one segment of the ring: Omega, or
    2^scale Omega (``at_scale``)."""

    template: Template
    degree: int | tuple[int, int]
    ring_cells: tuple[tuple[Point, ...], ...]
    scale: int = 0

    @property
    def triangular(self) -> bool:
        """Whether the pieces are triangular Bézier patches (box splines on the triangular lattice) rather than tensor-
        product ones."""
        return self.template is Template.BOX_222

    def at_scale(self, scale: int) -> PatchLayout:
        """The same pieces over the ring 2^scale Omega (this layout's ring being Omega)."""
        if self.scale:
            raise ValueError("at_scale scales the ring Omega, not an already scaled ring")
        return dataclasses.replace(self, ring_cells=scaled_ring(self.ring_cells, scale), scale=scale)

    @property
    def bisector_corner(self) -> Point:
        """The ring's corner (2^scale, 2^scale) on the bisector, where the segment is normalised (umlauf2000 §3)."""
        return (2**self.scale * U, 2**self.scale * U)


U = UNIT
HEX_NEIGHBOURS = ((U, 0), (-U, 0), (0, U), (0, -U), (U, -U), (-U, U))

LOOP_RING = (
    ((U, 0), (2 * U, 0), (U, U)),
    ((0, U), (U, U), (0, 2 * U)),
    ((U, 0), (U, U), (0, U)),
)
"""Omega^Delta = {u, v >= 0, 1 <= u + v <= 2}: two triangles up, one down (umlauf2000 §2)."""

QUAD_RING = (
    ((U, 0), (2 * U, 0), (2 * U, U), (U, U)),
    ((U, U), (2 * U, U), (2 * U, 2 * U), (U, 2 * U)),
    ((0, U), (U, U), (U, 2 * U), (0, 2 * U)),
)
"""Omega^Square = {u, v >= 0, 1 <= max(u, v) <= 2}: three unit squares (umlauf2000 §2)."""


def template_points(template: Template, cell: Sequence[Point]) -> tuple[Point, ...]:
    """The control points of the piece over ``cell`` (chart units), in a fixed order."""
    if template is Template.BOX_222:
        seen: list[Point] = []
        for x, y in cell:
            for dx, dy in ((0, 0), *HEX_NEIGHBOURS):
                p = (x + dx, y + dy)
                if p not in seen:
                    seen.append(p)
        return tuple(sorted(seen, key=lambda p: (p[1], p[0])))
    x0, y0 = cell[0]
    if template is Template.BICUBIC:
        return tuple((x0 + i * U, y0 + j * U) for i in range(-1, 3) for j in range(-1, 3))
    h = U // 2
    return tuple((x0 + i * U - h, y0 + j * U - h) for i in range(3) for j in range(3))


def shape(cell: Sequence[Point]) -> tuple[Point, ...]:
    """The cell translated so that its first corner is the origin (pieces depend only on this)."""
    x0, y0 = cell[0]
    return tuple((x - x0, y - y0) for x, y in cell)


def canonical_shape(cell: Sequence[Point]) -> tuple[tuple[Point, ...], int]:
    """(shape, r): the smallest shape among the cyclic relabellings of a triangle's corners, and the shift r
    with cell[m] = canonical corner (m + r) mod 3. Squares are always given in their one corner order."""
    if len(cell) != 3:
        return shape(cell), 0
    options = [(shape(tuple(cell[(m - r) % 3] for m in range(3))), r) for r in range(3)]
    return min(options)


def children(cell: Sequence[Point]) -> list[tuple[Point, ...]]:
    """The four cells of the refined lattice (doubled coordinates) covering ``cell``, in split4 order."""
    if len(cell) == 3:
        p0, p1, p2 = cell
        d = [(2 * x, 2 * y) for x, y in cell]

        def mid(a: Point, b: Point) -> Point:
            return (a[0] + b[0], a[1] + b[1])

        m01, m12, m20 = mid(p0, p1), mid(p1, p2), mid(p2, p0)
        return [(d[0], m01, m20), (m01, d[1], m12), (m20, m12, d[2]), (m01, m12, m20)]
    x0, y0 = 2 * cell[0][0], 2 * cell[0][1]

    def square(x: int, y: int) -> tuple[Point, ...]:
        return ((x, y), (x + U, y), (x + U, y + U), (x, y + U))

    return [square(x0, y0), square(x0 + U, y0), square(x0 + U, y0 + U), square(x0, y0 + U)]


def _unit_bezier(template: Template, degree: int | tuple[int, int], k: int) -> TriBezier | TensorBezier:
    if template is Template.BOX_222:
        assert isinstance(degree, int)
        n = len(tri_indices(degree))
        return TriBezier(degree, [fmpq(int(i == k)) for i in range(n)])
    assert isinstance(degree, tuple)
    du, dv = degree
    return TensorBezier(du, dv, [[fmpq(int(i * (dv + 1) + j == k)) for j in range(dv + 1)] for i in range(du + 1)])


def _coefficient_vector(poly: TriBezier | TensorBezier) -> list[fmpq]:
    return list(poly.coeffs) if isinstance(poly, TriBezier) else poly.flat()


def _bezier_size(template: Template, degree: int | tuple[int, int]) -> int:
    if isinstance(degree, int):
        return len(tri_indices(degree))
    return (degree[0] + 1) * (degree[1] + 1)


@dataclass(frozen=True)
class PatchBasis:
    """Exact Bézier conversions for every cell shape of a scheme's regular part."""

    layout: PatchLayout
    conversions: dict[tuple[Point, ...], tuple[tuple[fmpq, ...], ...]]

    def matrix(self, cell: Sequence[Point]) -> tuple[tuple[fmpq, ...], ...]:
        """The exact conversion M for ``cell``: row k gives Bézier coefficient k as a combination of the cell's template
        points (derived from the regular stencils by subdivision; umlauf2000 §6 uses the Bézier form of Loop's
        pieces)."""
        key, shift = canonical_shape(cell)
        rows = self.conversions[key]
        return tuple(rows[k] for k in _row_map(self.layout, shift))

    def bezier_weights(self, cell: Sequence[Point]) -> list[list[tuple[Point, fmpq]]]:
        """For each Bézier coefficient of the piece over ``cell``: (control point, weight) pairs."""
        points = template_points(self.layout.template, cell)
        return [[(p, w) for p, w in zip(points, row, strict=True) if w != 0] for row in self.matrix(cell)]


def scaled_ring(cells: Sequence[Sequence[Point]], scale: int) -> tuple[tuple[Point, ...], ...]:
    """The cells of 2^scale Omega from the cells of Omega: each split ``scale`` times in split4 order, coordinates
    doubled at each split, so the result is unit cells of the same lattice covering the ring scaled by 2^scale."""
    if not 0 <= scale <= MAX_RING_SCALE:
        raise ValueError(f"ring scale {scale} is not in 0..{MAX_RING_SCALE}")
    out = [tuple(cell) for cell in cells]
    for _ in range(scale):
        out = [child for cell in out for child in children(cell)]
    return tuple(out)


def ring_is_regular(rules: Rules, layout: PatchLayout) -> bool:
    """Whether, one level down, every control point of every sub-cell of the layout's ring lies beyond the scheme's
    stated rows (and the centre): then the refined eigenvector (lambda times itself) is also the regularly refined
    one there, and the pieces over the ring are the characteristic map (umlauf2000 §2's regular part).

    Deeper levels need no check: a template's nearest point has the norm of the cell's anchor minus one step
    (half a step on the dual grid), and refining at least doubles the anchors' norms."""
    charts = Charts(rules.lattice, rules.valence)
    reach = max((charts.norm(label) for label, _ in rules.stated), default=0)
    for cell in layout.ring_cells:
        for child in children(cell):
            for point in template_points(layout.template, child):
                label = charts.canonical(0, *point)
                if label[0] < 0 or charts.norm(label) <= reach:
                    return False
    return True


def ring_scale(rules: Rules, layout: PatchLayout) -> int | None:
    """The smallest k <= MAX_RING_SCALE whose ring 2^k Omega (``layout.ring_cells`` being Omega) refines by regular
    rows only (``ring_is_regular``), or None. k = 0 unless a stated row lies next to the extraordinary element."""
    for scale in range(MAX_RING_SCALE + 1):
        if ring_is_regular(rules, layout.at_scale(scale)):
            return scale
    return None


def derive_patch_basis(rules: Rules, layout: PatchLayout) -> PatchBasis:
    """Solve M_child A_i = D_i M_cell (plus affine invariance) exactly for every cell shape.

    Raises SchemeError when the regular stencils do not refine templates into
    templates (the layout does not describe this scheme) or the solution is
    not unique.
    """
    return _derive(dataclasses.replace(regular_version(rules), name="regular"), layout)  # one cache entry per stencils


@lru_cache(maxsize=16)
def _derive(regular: Rules, layout: PatchLayout) -> PatchBasis:
    matrix = build_subdivision_matrix(regular)
    charts = Charts(regular.lattice, regular.valence)
    offset = (U, U)  # any cell works: the lattice is regular everywhere

    def label(p: Point) -> Label:
        return charts.canonical(0, p[0], p[1])

    shapes: list[tuple[Point, ...]] = []
    pending = [canonical_shape(c)[0] for c in layout.ring_cells]
    relations = []
    while pending:
        s = pending.pop()
        if s in shapes:
            continue
        shapes.append(s)
        cell = tuple((x + offset[0], y + offset[1]) for x, y in s)
        coarse = template_points(layout.template, cell)
        coarse_index = {label(p): k for k, p in enumerate(coarse)}
        bezier_size = _bezier_size(layout.template, layout.degree)
        kids = children(cell)
        unit_children = [_unit_bezier(layout.template, layout.degree, k).split4() for k in range(bezier_size)]
        for i, kid in enumerate(kids):
            fine = template_points(layout.template, kid)
            a_rows = []
            for p in fine:
                row = [fmpq(0)] * len(coarse)
                for old, w in matrix.row(label(p)).items():
                    if old not in coarse_index:
                        raise SchemeError(f"{regular.name}: refined template leaves the template of its cell")
                    if not isinstance(w, fmpq):
                        raise SchemeError(f"{regular.name}: regular stencils must be rational")
                    row[coarse_index[old]] += w
                a_rows.append(row)
            d_cols = [_coefficient_vector(unit_children[k][i]) for k in range(bezier_size)]
            d_rows = [[d_cols[k][r] for k in range(bezier_size)] for r in range(bezier_size)]
            kid_shape, shift = canonical_shape(kid)
            relations.append((kid_shape, shift, a_rows, s, d_rows))
            if kid_shape not in shapes:
                pending.append(kid_shape)
    return PatchBasis(layout, _solve(layout, shapes, relations))


def _row_map(layout: PatchLayout, shift: int) -> list[int]:
    """Row r of a relabelled cell's M is row _row_map[r] of the canonical M."""
    if not isinstance(layout.degree, int) or shift == 0:
        return list(range(_bezier_size(layout.template, layout.degree)))
    position = {idx: k for k, idx in enumerate(tri_indices(layout.degree))}
    out = []
    for idx in tri_indices(layout.degree):
        canon = [0, 0, 0]
        for m in range(3):
            canon[(m + shift) % 3] = idx[m]
        out.append(position[(canon[0], canon[1], canon[2])])
    return out


def _solve(layout: PatchLayout, shapes: list[tuple[Point, ...]], relations: list) -> dict:
    nb = _bezier_size(layout.template, layout.degree)
    nt = len(template_points(layout.template, shapes[0]))
    base = {s: k * nb * nt for k, s in enumerate(shapes)}
    unknowns = len(shapes) * nb * nt

    def var(s: tuple[Point, ...], r: int, c: int) -> int:
        return base[s] + r * nt + c

    equations: list[dict[int, fmpq]] = []
    rhs: list[fmpq] = []
    row_maps = {shift: _row_map(layout, shift) for shift in range(3)}
    for child_shape, shift, a_rows, parent_shape, d_rows in relations:
        rows_of_child = row_maps[shift]
        for r in range(nb):
            for c in range(nt):
                eq: dict[int, fmpq] = {}
                for k in range(nt):
                    if a_rows[k][c] != 0:
                        key = var(child_shape, rows_of_child[r], k)
                        eq[key] = eq.get(key, fmpq(0)) + a_rows[k][c]
                for k in range(nb):
                    if d_rows[r][k] != 0:
                        key = var(parent_shape, k, c)
                        eq[key] = eq.get(key, fmpq(0)) - d_rows[r][k]
                equations.append(eq)
                rhs.append(fmpq(0))
    for s in shapes:
        for r in range(nb):
            equations.append({var(s, r, c): fmpq(1) for c in range(nt)})
            rhs.append(fmpq(1))
    system = fmpq_mat(len(equations), unknowns + 1)
    for i, eq in enumerate(equations):
        for j, v in eq.items():
            system[i, j] = v
        system[i, unknowns] = rhs[i]
    reduced, rank = system.rref()
    # A pivot in the right-hand side column can only sit in the last nonzero row of the reduced echelon form.
    if rank and all(reduced[rank - 1, j] == 0 for j in range(unknowns)):
        raise SchemeError("the Bézier conversion equations are inconsistent: the regular stencils admit no solution")
    if rank != unknowns:
        raise SchemeError(f"the Bézier conversion is not determined by the regular stencils (rank {rank} < {unknowns})")
    solution = [reduced[i, unknowns] for i in range(unknowns)]
    return {s: tuple(tuple(solution[var(s, r, c)] for c in range(nt)) for r in range(nb)) for s in shapes}


__all__ = [
    "HEX_NEIGHBOURS",
    "LOOP_RING",
    "QUAD_RING",
    "PatchBasis",
    "PatchLayout",
    "Point",
    "Template",
    "U",
    "canonical_shape",
    "children",
    "derive_patch_basis",
    "ring_is_regular",
    "shape",
    "template_points",
]
