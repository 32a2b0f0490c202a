"""The checker's regular pieces are accepted only when the regular stencils reproduce them (refinement relation)."""

from __future__ import annotations

import copy
from itertools import permutations
from typing import Any

import pytest

from rigsub import certify
from rigsub.certificate import definition_hash
from rigsub.check import check_certificate
from rigsub.check.pieces import RegularPieces, regular_pieces
from rigsub.check.rebuild import CheckFailure
from rigsub.kernel.balls import fmpq
from tests.conftest import derive_all, ring_cells

NOT_POLYNOMIAL = "the regular stencils do not generate polynomial pieces of degree"


@pytest.fixture(scope="module")
def loop5() -> dict[str, Any]:
    return certify("loop", 5).certificate  # type: ignore[return-value]


@pytest.fixture(scope="module")
def cc5() -> dict[str, Any]:
    return certify("catmull-clark", 5).certificate  # type: ignore[return-value]


def with_stencils(definition: dict[str, Any], **replaced: Any) -> dict[str, Any]:
    out = copy.deepcopy(definition)
    out["steps"][0].update(replaced)
    return out


@pytest.mark.parametrize("scheme", ["loop", "loop-warren", "catmull-clark"])
def test_genuine_box_spline_schemes_are_reproduced(scheme: str) -> None:
    result = certify(scheme, 6)
    assert result.certificate is not None
    definition = result.certificate["scheme"]["definition"]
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
    report = check_certificate(result.certificate)
    assert report.ok, report.reasons


def test_every_corner_order_of_both_loop_triangles(loop5: dict[str, Any]) -> None:
    pieces = RegularPieces(loop5["scheme"]["definition"])
    for triangle in (((6, 0), (12, 0), (6, 6)), ((6, 0), (6, 6), (0, 6))):
        for order in permutations(triangle):
            assert pieces.basis(tuple(order))


def test_non_box_spline_regular_vertex_is_rejected(loop5: dict[str, Any]) -> None:
    """The reviewer's definition (/tmp/review/pieces_nonbox.py): Loop's lattice, regular weights 1/2 and 1/12."""
    definition = with_stencils(
        loop5["scheme"]["definition"], regular_vertex={"center": "1/2", "edge": "1/12", "diagonal": "0"}
    )
    pieces = regular_pieces(definition)
    cell = ring_cells(definition)[0]
    for _ in range(2):  # the rejection is cached, not forgotten
        with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL + " 4 over the ring cells"):
            pieces.basis(cell)
    with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL):
        pieces.basis(ring_cells(definition)[2])


def test_non_box_spline_edge_rule_is_rejected(loop5: dict[str, Any]) -> None:
    definition = with_stencils(loop5["scheme"]["definition"], edge={"endpoint": "5/16", "wing": "3/16"})
    with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL + " 4"):
        derive_all(definition)


@pytest.mark.parametrize(
    "replaced",
    [
        {"regular_vertex": {"center": "1/2", "edge": "1/8", "diagonal": "0"}},
        {"edge": {"endpoint": "1/2", "wing": "0"}},
    ],
)
def test_non_box_spline_quad_stencils_are_rejected(cc5: dict[str, Any], replaced: dict[str, Any]) -> None:
    definition = with_stencils(cc5["scheme"]["definition"], **replaced)
    with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL + r" \(3, 3\)"):
        derive_all(definition)


def test_lower_degree_box_splines_are_accepted(loop5: dict[str, Any], cc5: dict[str, Any]) -> None:
    """Linear (triangles) and bilinear (squares) interpolation: polynomial of lower degree, so genuine pieces."""
    linear = {"regular_vertex": {"center": "1", "edge": "0", "diagonal": "0"}, "edge": {"endpoint": "1/2", "wing": "0"}}
    for definition in (loop5["scheme"]["definition"], cc5["scheme"]["definition"]):
        pieces = derive_all(with_stencils(definition, **linear))
        for cell in ring_cells(definition):
            degrees = {sum(k) for poly in pieces.basis(cell).values() for k in poly}
            assert max(degrees) <= 2


def test_a_wrong_fit_is_caught_by_the_refinement_relation(loop5: dict[str, Any], cc5: dict[str, Any]) -> None:
    """Independently of the stencils: a fitted piece that is off by one coefficient never becomes a basis."""
    for definition in (loop5["scheme"]["definition"], cc5["scheme"]["definition"]):
        pieces = RegularPieces(definition)
        cell = ring_cells(definition)[0]
        shape = tuple((x - cell[0][0], y - cell[0][1]) for x, y in cell)
        fitted = pieces._fitted(shape)
        offset = sorted(fitted)[0]
        fitted[offset] = {**fitted[offset], (1, 1): fitted[offset].get((1, 1), fmpq(0)) + fmpq(1, 1000)}
        with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL):
            pieces.basis(cell)


def test_square_cells_must_be_unit_squares(cc5: dict[str, Any]) -> None:
    pieces = regular_pieces(cc5["scheme"]["definition"])
    with pytest.raises(CheckFailure, match="unit square"):
        pieces.basis(((12, 0), (12, 6), (6, 6), (6, 0)))
    with pytest.raises(CheckFailure, match="unit square"):
        pieces.basis(((6, 0), (18, 0), (18, 12), (6, 12)))


def test_certificate_over_a_cell_that_is_not_a_piece_fails(loop5: dict[str, Any]) -> None:
    """A ring cell twice the lattice size is not a cell of Omega (and holds four limit pieces, not one quartic)."""
    data = copy.deepcopy(loop5)
    data["scheme"]["definition"]["patches"]["ring_cells"][0] = [[6, 0], [18, 0], [6, 12]]
    data["scheme"]["sha256"] = definition_hash(data["scheme"]["definition"])
    report = check_certificate(data)
    assert not report.ok
    assert any("segment domain Omega" in r for r in report.reasons), report.reasons


def test_pieces_are_cached_per_definition(loop5: dict[str, Any]) -> None:
    definition = loop5["scheme"]["definition"]
    pieces = regular_pieces(definition)
    assert regular_pieces(copy.deepcopy(definition)) is pieces
    cell = ring_cells(definition)[0]
    assert pieces.basis(cell) is pieces.basis(cell)
