"""Bézier conversions next to the boundary: derived from the rules, checked against independent constructions.

References: the interior conversions of rigsub.subdivision.patches (another code path, other lattice charts),
the ghost-point ("mirror") extension of the half plane written out by hand, the cubic B-spline segment's
Bézier points (c0 + 4c1 + c2)/6, (2c1 + c2)/3, ... and the limit masks (1/6, 2/3, 1/6) and Loop's (1/2, 1/12).
"""

from __future__ import annotations

import pytest
from flint import fmpq

from rigsub.analysis.boundary.charmap import basis_for
from rigsub.exact.bernstein import tri_indices
from rigsub.schemes import get_scheme
from rigsub.schemes.boundary import boundary_rules
from rigsub.subdivision.boundary.complex import BoundaryComplex
from rigsub.subdivision.boundary.halfplane import regular_stencil
from rigsub.subdivision.boundary.matrix import build_matrix
from rigsub.subdivision.boundary.patches import full_template, template
from rigsub.subdivision.boundary.refine import Mesh, refine
from rigsub.subdivision.lattice import UNIT
from rigsub.subdivision.patches import LOOP_RING, QUAD_RING, derive_patch_basis

Q = fmpq
Z = Q(0)
CUBIC = [
    [Q(1, 6), Q(2, 3), Q(1, 6), Z],
    [Z, Q(2, 3), Q(1, 3), Z],
    [Z, Q(1, 3), Q(2, 3), Z],
    [Z, Q(1, 6), Q(2, 3), Q(1, 6)],
]
"""Bézier points of the uniform cubic B-spline segment over [1, 2] in terms of c0..c3 (hand-known)."""


def _interior(cell: tuple) -> tuple:
    return tuple((x, y + 10) for x, y in cell)


@pytest.mark.parametrize("name", ["loop", "catmull-clark"])
def test_interior_conversions_equal_rigsub_subdivision_patches(name: str) -> None:
    scheme = get_scheme(name)
    theirs = derive_patch_basis(scheme.rules(5), scheme.patch_layout)
    mine = basis_for(name == "loop")
    for cell in LOOP_RING if name == "loop" else QUAD_RING:
        small = _interior(tuple((x // UNIT, y // UNIT) for x, y in cell))
        their_points = [(x // UNIT, y // UNIT + 10) for x, y in theirs_template(theirs, cell)]
        for mine_row, their_row in zip(mine.matrix(small), theirs.matrix(cell), strict=True):
            assert dict(zip(template(name == "loop", small), mine_row, strict=True)) == dict(
                zip(their_points, their_row, strict=True)
            )


def theirs_template(basis: object, cell: tuple) -> tuple:
    from rigsub.subdivision.patches import template_points

    return template_points(basis.layout.template, cell)  # type: ignore[attr-defined]


def _ghost(triangular: bool, point: tuple[int, int]) -> dict[tuple[int, int], fmpq]:
    """The mirror extension below y = 0, by hand: Loop g(a, -1) = p(a-1, 0) + p(a, 0) - p(a-1, 1) (the parallelogram
    on the boundary edge), Catmull–Clark g(x, -1) = 2 p(x, 0) - p(x, 1)."""
    a, y = point
    if y >= 0:
        return {point: Q(1)}
    assert y == -1
    if triangular:
        return {(a - 1, 0): Q(1), (a, 0): Q(1), (a - 1, 1): Q(-1)}
    return {(a, 0): Q(2), (a, 1): Q(-1)}


@pytest.mark.parametrize("triangular", [True, False])
def test_ghost_extension_reproduces_the_boundary_rules(triangular: bool) -> None:
    # regular plane rules applied to the ghost-extended net = half-plane rules, for every new point near y = 0
    for nx in range(-4, 5):
        for ny in range(0, 4):
            plane = regular_stencil(triangular, False, (nx, ny))
            combined: dict[tuple[int, int], fmpq] = {}
            for p, w in plane.items():
                for q, g in _ghost(triangular, p).items():
                    combined[q] = combined.get(q, Q(0)) + w * g
            combined = {p: w for p, w in combined.items() if w != 0}
            assert combined == regular_stencil(triangular, True, (nx, ny)), (nx, ny)


@pytest.mark.parametrize("triangular", [True, False])
def test_boundary_conversions_equal_interior_conversion_of_the_ghost_extension(triangular: bool) -> None:
    basis = basis_for(triangular)
    cells = (
        [((2, 0), (3, 0), (2, 1)), ((3, 0), (3, 1), (2, 1)), ((5, 0), (6, 0), (5, 1))]
        if triangular
        else [((2, 0), (3, 0), (3, 1), (2, 1)), ((7, 0), (8, 0), (8, 1), (7, 1))]
    )
    for cell in cells:
        boundary = basis.matrix(cell)
        clipped = template(triangular, cell)
        interior = basis.matrix(_interior(cell))
        full = [(x, y - 10) for x, y in template(triangular, _interior(cell))]
        assert full == full_template(triangular, cell)
        for r, row in enumerate(interior):
            expected = dict.fromkeys(clipped, Q(0))
            for p, w in zip(full, row, strict=True):
                for q, g in _ghost(triangular, p).items():
                    expected[q] += w * g
            assert list(boundary[r]) == [expected[p] for p in clipped], (cell, r)


def test_loop_boundary_edge_is_the_cubic_b_spline() -> None:
    # on the boundary edge the quartic patch is the cubic B-spline of the boundary points, degree-elevated
    basis = basis_for(True)
    cell = ((2, 0), (3, 0), (2, 1))
    points = template(True, cell)
    rows = basis.matrix(cell)
    position = {idx: n for n, idx in enumerate(tri_indices(4))}
    boundary_points = [(1, 0), (2, 0), (3, 0), (4, 0)]
    for m in range(5):
        elevated = [
            (CUBIC[m - 1][c] * m if m >= 1 else Z) / 4 + (CUBIC[m][c] * (4 - m) if m <= 3 else Z) / 4 for c in range(4)
        ]
        row = rows[position[(4 - m, m, 0)]]
        got = {p: w for p, w in zip(points, row, strict=True) if w != 0}
        assert got == {p: w for p, w in zip(boundary_points, elevated, strict=True) if w != 0}, m


def test_catmull_clark_boundary_square_is_the_tensor_with_the_reflected_cubic() -> None:
    # x: cubic B-spline; y: the cubic B-spline of rows (-1, 0, 1, 2) with row -1 = 2 row0 - row1
    basis = basis_for(False)
    cell = ((2, 0), (3, 0), (3, 1), (2, 1))
    points = template(False, cell)
    rows = basis.matrix(cell)
    reflected = [[CUBIC[j][1] + 2 * CUBIC[j][0], CUBIC[j][2] - CUBIC[j][0], CUBIC[j][3]] for j in range(4)]
    for i in range(4):
        for j in range(4):
            expected = {(1 + a, b): CUBIC[i][a] * reflected[j][b] for a in range(4) for b in range(3)}
            got = dict(zip(points, rows[4 * i + j], strict=True))
            assert got == expected, (i, j)


def test_corner_coefficients_are_the_limit_masks() -> None:
    basis = basis_for(True)
    cell = ((2, 0), (3, 0), (2, 1))
    row = dict(zip(template(True, cell), basis.matrix(cell)[0], strict=True))
    assert {p: w for p, w in row.items() if w != 0} == {(1, 0): Q(1, 6), (2, 0): Q(2, 3), (3, 0): Q(1, 6)}
    up = basis.matrix(cell)[position_of((0, 0, 4))]
    interior = {p: w for p, w in zip(template(True, cell), up, strict=True) if w != 0}
    assert interior[(2, 1)] == Q(1, 2) and sorted(w for p, w in interior.items() if p != (2, 1)) == [Q(1, 12)] * 6


def position_of(idx: tuple[int, int, int]) -> int:
    return list(tri_indices(4)).index(idx)


@pytest.mark.parametrize("kind", ["loop-boundary", "catmull-clark-boundary"])
def test_complex_refines_like_the_half_plane_away_from_the_centre(kind: str) -> None:
    # the mesh refinement of R_k (``refine``) and the lattice stencils (``lattice``) are independent codes
    rules = boundary_rules(kind, 5, {"gamma": "1/5"})
    cx = BoundaryComplex(rules.lattice, 5)
    stencils, _ = refine(rules, Mesh(cx, cx.faces_within(9)), 12)
    triangular = cx.triangular
    checked = 0
    for nx in range(0, 13):
        for ny in range(0, 5):
            if cx.chart_norm(nx, ny) < 3 or cx.chart_norm(nx, ny) > 12:
                continue
            label = cx.canonical(0, nx, ny)
            expected = {cx.canonical(0, *p): w for p, w in regular_stencil(triangular, True, (nx, ny)).items()}
            assert stencils[label] == expected, (nx, ny)
            checked += 1
    assert checked > 30


def test_extension_rows_only_reach_inwards() -> None:
    # the eigenvector extension x(v) = lambda^-1 (S x)(v) needs |w| < |v| for every |v| >= 3
    for kind in ("loop-boundary", "catmull-clark-boundary"):
        m = build_matrix(boundary_rules(kind, 4), 5)
        cx = m.complex
        for lab in m.labels:
            if cx.norm(lab) >= 3:
                assert all(cx.norm(m.labels[j]) < cx.norm(lab) for j in m.rows[m.index[lab]])
