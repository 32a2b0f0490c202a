"""Bézier conversions of the regular pieces: two independent derivations agree, and the regular spline is reproduced."""

from __future__ import annotations

import random
from fractions import Fraction

import pytest
from flint import fmpq

from rigsub.certificate import scheme_definition
from rigsub.check.pieces import RegularPieces, square_bernstein, triangle_bernstein
from rigsub.exact.bernstein import TensorBezier, TriBezier, tri_indices
from rigsub.kernel.balls import precision
from rigsub.schemes import get_scheme
from rigsub.subdivision.lattice import UNIT
from rigsub.subdivision.patches import LOOP_RING, QUAD_RING, derive_patch_basis, template_points
from tests.conftest import contains_exact

F = Fraction


def basis_of(name: str):
    scheme = get_scheme(name)
    return derive_patch_basis(scheme.rules(5), scheme.patch_layout), scheme


@pytest.mark.parametrize("name", ["loop", "catmull-clark"])
def test_subdivision_derivation_equals_limit_interpolation(name: str) -> None:
    # producer: M_child A_i = D_i M_cell; checker: limit values at (i/4, j/4) interpolated. Both exact.
    basis, scheme = basis_of(name)
    pieces = RegularPieces(scheme_definition(scheme.rules(5), scheme.patch_layout))
    with precision(256):
        _compare(basis, scheme, pieces)


def _compare(basis, scheme, pieces) -> None:
    for cell in scheme.patch_layout.ring_cells:
        polys = pieces.basis(cell)
        x0, y0 = cell[0]
        for c, p in enumerate(template_points(scheme.patch_layout.template, cell)):
            poly = polys.get((p[0] - x0, p[1] - y0), {})
            if len(cell) == 3:
                mine = triangle_bernstein(poly, 4, [(F(0), F(0)), (F(1), F(0)), (F(0), F(1))]) if poly else [0] * 15
            else:
                mine = square_bernstein(poly, 3, 3, (F(0), F(0)), (F(1), F(1))) if poly else [0] * 16
            column = [row[c] for row in basis.matrix(cell)]
            for a, b in zip(mine, column, strict=True):
                assert contains_exact(a, b)
                assert not hasattr(a, "real") or a.real.rad() < 1e-30


def test_corner_coefficients_are_the_limit_masks() -> None:
    basis, _ = basis_of("loop")
    corner = basis.matrix(LOOP_RING[0])[0]  # the coefficient at the cell's first corner (1, 0)
    points = template_points(basis.layout.template, LOOP_RING[0])
    weights = {p: w for p, w in zip(points, corner, strict=True) if w != 0}
    assert weights[(UNIT, 0)] == fmpq(1, 2)  # Loop's regular limit mask: 1/2 and 1/12 for each neighbour
    assert sorted(w for p, w in weights.items() if p != (UNIT, 0)) == [fmpq(1, 12)] * 6
    basis, _ = basis_of("catmull-clark")
    corner = basis.matrix(QUAD_RING[0])[0]
    assert sorted(w for w in corner if w != 0) == [fmpq(1, 36)] * 4 + [fmpq(1, 9)] * 4 + [fmpq(4, 9)]


def test_bicubic_conversion_is_the_tensor_of_the_cubic_b_spline_one() -> None:
    # hand-known: Bézier points of a uniform cubic B-spline segment (c0 + 4c1 + c2)/6, (2c1 + c2)/3, ...
    cubic = [
        [fmpq(1, 6), fmpq(2, 3), fmpq(1, 6), 0],
        [0, fmpq(2, 3), fmpq(1, 3), 0],
        [0, fmpq(1, 3), fmpq(2, 3), 0],
        [0, fmpq(1, 6), fmpq(2, 3), fmpq(1, 6)],
    ]
    basis, _ = basis_of("catmull-clark")
    matrix = basis.matrix(QUAD_RING[1])
    for i in range(4):
        for j in range(4):
            row = matrix[i * 4 + j]
            for a in range(4):
                for b in range(4):
                    assert row[a * 4 + b] == cubic[i][a] * cubic[j][b]


def test_linear_data_is_reproduced() -> None:
    for name in ("loop", "catmull-clark"):
        basis, scheme = basis_of(name)
        for cell in scheme.patch_layout.ring_cells:
            for f in (lambda x, y: fmpq(x, UNIT), lambda x, y: fmpq(3 * y - 2 * x, UNIT) + 5):
                values = {p: f(*p) for p in template_points(scheme.patch_layout.template, cell)}
                coeffs = [sum((values[p] * w for p, w in row), fmpq(0)) for row in basis.bezier_weights(cell)]
                if len(cell) == 3:
                    d = 4
                    for (i, j, k), c in zip(tri_indices(d), coeffs, strict=True):
                        x = (i * cell[0][0] + j * cell[1][0] + k * cell[2][0]) / fmpq(d)
                        y = (i * cell[0][1] + j * cell[1][1] + k * cell[2][1]) / fmpq(d)
                        assert c == f(x, y)
                else:
                    for i in range(4):
                        for j in range(4):
                            x = cell[0][0] + fmpq(i * UNIT, 3)
                            y = cell[0][1] + fmpq(j * UNIT, 3)
                            assert coeffs[i * 4 + j] == f(x, y)


def test_adjacent_loop_pieces_join_with_c2_continuity() -> None:
    # quartic box splines are C2: on a regular net the two pieces sharing an edge agree to second order there
    basis, scheme = basis_of("loop")
    rng = random.Random(11)
    up, down = LOOP_RING[0], LOOP_RING[2]  # share the edge (1,0)-(1,1)
    points = set(template_points(scheme.patch_layout.template, up)) | set(
        template_points(scheme.patch_layout.template, down)
    )
    values = {p: fmpq(rng.randint(-50, 50), rng.randint(1, 7)) for p in points}

    def piece(cell):
        coeffs = [sum((values[p] * w for p, w in row), fmpq(0)) for row in basis.bezier_weights(cell)]
        return TriBezier(4, coeffs)

    def bary(cell, x, y):
        (x0, y0), (x1, y1), (x2, y2) = cell
        det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        b1 = ((x - x0) * (y2 - y0) - (x2 - x0) * (y - y0)) / fmpq(det)
        b2 = ((x1 - x0) * (y - y0) - (x - x0) * (y1 - y0)) / fmpq(det)
        return (1 - b1 - b2, b1, b2)

    p_up, p_down = piece(up), piece(down)
    for t in (fmpq(1, 5), fmpq(1, 2), fmpq(3, 4)):
        x, y = fmpq(UNIT), t * UNIT  # on the shared edge x = 1
        assert p_up.evaluate(bary(up, x, y)) == p_down.evaluate(bary(down, x, y))
        for direction in ((fmpq(UNIT), fmpq(0)), (fmpq(0), fmpq(UNIT))):
            du = _directional(up, direction)
            dd = _directional(down, direction)
            assert p_up.derivative(du).evaluate(bary(up, x, y)) == p_down.derivative(dd).evaluate(bary(down, x, y))
            assert p_up.derivative(du).derivative(du).evaluate(bary(up, x, y)) == p_down.derivative(dd).derivative(
                dd
            ).evaluate(bary(down, x, y))


def _directional(cell, direction):
    (x0, y0), (x1, y1), (x2, y2) = cell
    ax, ay, bx, by = x1 - x0, y1 - y0, x2 - x0, y2 - y0
    det = fmpq(ax * by - ay * bx)
    d1 = (direction[0] * by - direction[1] * bx) / det
    d2 = (ax * direction[1] - ay * direction[0]) / det
    return (-(d1 + d2), d1, d2)


def test_adjacent_bicubic_pieces_join_with_c2_continuity() -> None:
    basis, scheme = basis_of("catmull-clark")
    rng = random.Random(5)
    a, b = QUAD_RING[0], QUAD_RING[1]  # [1,2]x[0,1] below [1,2]x[1,2]
    points = set(template_points(scheme.patch_layout.template, a)) | set(
        template_points(scheme.patch_layout.template, b)
    )
    values = {p: fmpq(rng.randint(-50, 50), rng.randint(1, 7)) for p in points}

    def piece(cell):
        coeffs = [sum((values[p] * w for p, w in row), fmpq(0)) for row in basis.bezier_weights(cell)]
        return TensorBezier(3, 3, [coeffs[i * 4 : (i + 1) * 4] for i in range(4)])

    lower, upper = piece(a), piece(b)
    for u in (fmpq(1, 7), fmpq(1, 2)):
        assert lower.evaluate(u, fmpq(1)) == upper.evaluate(u, fmpq(0))
        assert lower.derivative_v().evaluate(u, fmpq(1)) == upper.derivative_v().evaluate(u, fmpq(0))
        assert lower.derivative_v().derivative_v().evaluate(u, fmpq(1)) == upper.derivative_v().derivative_v().evaluate(
            u, fmpq(0)
        )
