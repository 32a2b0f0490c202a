"""The checker's regular pieces are accepted only when the regular stencils reproduce them (refinement relation)."""

from __future__ import annotations

import copy
from itertools import permutations
from typing import Any

import pytest

from rigsub.check import check_certificate
from rigsub.check.pieces import RegularPieces, regular_pieces
from rigsub.check.report import CheckFailure
from rigsub.kernel.balls import fmpq
from rigsub.kernel.codec import Reader
from rigsub.kernel.model import Definition
from tests.conftest import derive_all, ring_cells
from tests.forging import Data, definition_of, genuine, rehash, rejected

NOT_POLYNOMIAL = "the regular stencils do not generate polynomial pieces of degree"


@pytest.fixture(scope="module")
def loop5() -> Data:
    return genuine("loop", 5)


@pytest.fixture(scope="module")
def cc5() -> Data:
    return genuine("catmull-clark", 5)


def with_regular(data: Data, **replaced: dict[str, str]) -> Definition:
    """The certificate's definition with some regular stencils replaced."""
    out = copy.deepcopy(data["scheme"]["definition"])
    out["regular"].update(replaced)
    return Reader().read(Definition, out, "scheme.definition")


@pytest.mark.parametrize("scheme", ["loop", "loop-warren", "catmull-clark"])
def test_genuine_box_spline_schemes_are_reproduced(scheme: str) -> None:
    data = genuine(scheme, 6)
    definition = definition_of(data)
    pieces = derive_all(definition)
    cells = ring_cells(definition)
    shapes = {tuple((x - c[0][0], y - c[0][1]) for x, y in c) for c in cells}
    assert shapes <= pieces._verified
    for cell in cells:
        basis = pieces.basis(cell)
        # partition of unity: the pieces reproduce constants
        total: dict[tuple[int, int], Any] = {}
        for poly in basis.values():
            for k, v in poly.items():
                total[k] = total.get(k, fmpq(0)) + v
        assert {k: v for k, v in total.items() if v != 0} == {(0, 0): fmpq(1)}
    report = check_certificate(data)
    assert report.ok, report.reasons


def test_every_corner_order_of_both_loop_triangles(loop5: Data) -> None:
    pieces = RegularPieces(definition_of(loop5))
    for triangle in (((6, 0), (12, 0), (6, 6)), ((6, 0), (6, 6), (0, 6))):
        for order in permutations(triangle):
            assert pieces.basis(tuple(order))


def test_non_box_spline_regular_vertex_is_rejected(loop5: Data) -> None:
    """Loop's lattice with the regular vertex weights 1/2 and 1/12 (affine, symmetric, not a box spline)."""
    definition = with_regular(loop5, vertex={"center": "1/2", "edge": "1/12"})
    pieces = regular_pieces(definition)
    cell = ring_cells(definition)[0]
    for _ in range(2):  # the rejection is cached, not forgotten
        with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL + " 4 over the ring cells"):
            pieces.basis(cell)
    with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL):
        pieces.basis(ring_cells(definition)[2])


def test_non_box_spline_edge_rule_is_rejected(loop5: Data) -> None:
    definition = with_regular(loop5, edge={"endpoint": "5/16", "wing": "3/16"})
    with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL + " 4"):
        derive_all(definition)


@pytest.mark.parametrize(
    "replaced",
    [
        {"vertex": {"center": "1/2", "edge": "1/8", "diagonal": "0"}},
        {"edge": {"endpoint": "1/2", "wing": "0"}},
    ],
)
def test_non_box_spline_quad_stencils_are_rejected(cc5: Data, replaced: dict[str, dict[str, str]]) -> None:
    definition = with_regular(cc5, **replaced)
    with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL + r" \(3, 3\)"):
        derive_all(definition)


def test_a_non_box_spline_scheme_certificate_is_rejected(loop5: Data) -> None:
    """The whole certificate, re-hashed, is rejected (its recorded spectrum is not that of the new rules)."""
    data = copy.deepcopy(loop5)
    data["scheme"]["definition"]["regular"]["vertex"] = {"center": "1/2", "edge": "1/12"}
    rejected(rehash(data))


def test_lower_degree_box_splines_are_limit_pieces_but_not_c1(loop5: Data, cc5: Data) -> None:
    """Linear (triangles) and bilinear (squares) interpolation: polynomials of lower degree satisfying the refinement
    relation (the limit surface), but only C0 across the edges, so never handed out as the pieces of a C1 regular
    part (Reif's criterion presumes one; tests/test_redteam_regular_c1.py)."""
    linear = {"vertex": {"center": "1", "edge": "0"}, "edge": {"endpoint": "1/2", "wing": "0"}}
    bilinear = {"vertex": {"center": "1", "edge": "0", "diagonal": "0"}, "edge": {"endpoint": "1/2", "wing": "0"}}
    for data, replaced in ((loop5, linear), (cc5, bilinear)):
        definition = with_regular(data, **replaced)
        pieces = RegularPieces(definition)
        for cell in ring_cells(definition):
            shape = tuple((x - cell[0][0], y - cell[0][1]) for x, y in cell)
            pieces._verify_refinement(shape)
            degrees = {sum(k) for poly in pieces._fitted(shape).values() for k in poly}
            assert max(degrees) <= 2
            with pytest.raises(CheckFailure, match="pieces are not C1"):
                pieces.basis(cell)


def test_a_wrong_fit_is_caught_by_the_refinement_relation(loop5: Data, cc5: Data) -> None:
    """Independently of the stencils: a fitted piece that is off by one coefficient never becomes a basis."""
    for data in (loop5, cc5):
        definition = definition_of(data)
        pieces = RegularPieces(definition)
        cell = ring_cells(definition)[0]
        shape = tuple((x - cell[0][0], y - cell[0][1]) for x, y in cell)
        fitted = pieces._fitted(shape)
        offset = sorted(fitted)[0]
        fitted[offset] = {**fitted[offset], (1, 1): fitted[offset].get((1, 1), fmpq(0)) + fmpq(1, 1000)}
        with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL):
            pieces.basis(cell)


def test_square_cells_must_be_unit_squares(cc5: Data) -> None:
    pieces = regular_pieces(definition_of(cc5))
    with pytest.raises(CheckFailure, match="unit square"):
        pieces.basis(((12, 0), (12, 6), (6, 6), (6, 0)))
    with pytest.raises(CheckFailure, match="unit square"):
        pieces.basis(((6, 0), (18, 0), (18, 12), (6, 12)))


def test_certificate_over_a_cell_that_is_not_a_piece_fails(loop5: Data) -> None:
    """A ring cell twice the lattice size is not a cell of Omega (and holds four limit pieces, not one quartic)."""
    data = copy.deepcopy(loop5)
    data["scheme"]["definition"]["patches"]["ring_cells"][0] = [[6, 0], [18, 0], [6, 12]]
    rejected(rehash(data), "scheme.definition.patches.ring_cells", "segment domain Omega")


def test_pieces_are_cached_per_definition(loop5: Data) -> None:
    definition = definition_of(loop5)
    pieces = regular_pieces(definition)
    assert regular_pieces(definition_of(copy.deepcopy(loop5))) is pieces
    cell = ring_cells(definition)[0]
    assert pieces.basis(cell) is pieces.basis(cell)


@pytest.mark.parametrize(
    ("scheme", "patches", "layout"),
    [
        ("loop", {"template": "bicubic"}, "box-222 of degree [4]"),
        ("loop", {"degree": [5]}, "box-222 of degree [4]"),
        ("loop", {"degree": [4, 4]}, "box-222 of degree [4]"),
        ("catmull-clark", {"template": "box-222"}, "bicubic of degree [3, 3]"),
        ("catmull-clark", {"degree": [3]}, "bicubic of degree [3, 3]"),
        ("catmull-clark", {"degree": [4, 3]}, "bicubic of degree [3, 3]"),
        ("doo-sabin", {"template": "bicubic", "degree": [3, 3]}, "biquadratic-dual of degree [2, 2]"),
    ],
)
def test_the_recorded_layout_is_the_operators(scheme: str, patches: dict[str, Any], layout: str) -> None:
    """The patch layout describes the pieces the operator's regular rules generate; another template or degree is a
    false description (and a degree of the wrong shape crashed the checker)."""
    data = genuine(scheme, 5)
    data["scheme"]["definition"]["patches"].update(patches)
    rejected(rehash(data), "scheme.definition.patches", f"has the layout {layout}")


@pytest.mark.parametrize(
    "patches",
    [
        {"template": "box-222", "degree": [4], "ring_cells": [[[6, 0], [12, 0], [6, 6]]], "unit": 6},
        {"template": "bicubic", "degree": [3, 3], "ring_cells": [], "unit": 6},
    ],
)
def test_an_operator_without_polynomial_pieces_records_no_layout(patches: dict[str, Any]) -> None:
    """Midpoint subdivision has no polynomial pieces: a layout recorded for it is false, even where no characteristic
    map uses it (a cone-test certificate)."""
    data = genuine("midpoint", 5)
    data["scheme"]["definition"]["patches"] = patches
    rejected(rehash(data), "scheme.definition.patches", "midpoint-triangle")
