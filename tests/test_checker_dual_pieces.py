"""The checker's dual (Doo-Sabin type) pieces: limit at the knots, biquadratic fit, refinement relation."""

from __future__ import annotations

import copy
import dataclasses
import re
from fractions import Fraction
from math import comb

import pytest

from rigsub.check import check_certificate
from rigsub.check.pieces import Poly, RegularPieces, regular_pieces, square_bernstein
from rigsub.check.report import CheckFailure
from rigsub.kernel.balls import fmpq
from rigsub.kernel.codec import Reader
from rigsub.kernel.errors import SchemeError
from rigsub.kernel.model import Definition
from rigsub.schemes.doo_sabin import REGULAR, DooSabin
from rigsub.subdivision.patches import derive_patch_basis
from rigsub.subdivision.rules import stencils
from tests.conftest import Cell, contains_exact, derive_all, ring_cells
from tests.forging import Data, definition_of, genuine

NOT_POLYNOMIAL = "the regular stencils do not generate polynomial pieces of degree"
H = 3  # half a lattice step in units of 1/6
U = 6


@pytest.fixture(scope="module")
def ds5() -> Data:
    return genuine("doo-sabin", 5)


def with_face(data: Data, weights: list[str]) -> Definition:
    """The definition with the regular face rule (corner, adjacent, opposite, adjacent) replaced."""
    out = copy.deepcopy(data["scheme"]["definition"])
    corner, adjacent, opposite, other = weights
    assert other == adjacent
    out["regular"]["face"] = {"corner": corner, "adjacent": adjacent, "opposite": opposite}
    return Reader().read(Definition, out, "scheme.definition")


def with_patches(data: Data, **patches: object) -> Definition:
    out = copy.deepcopy(data["scheme"]["definition"])
    out["patches"].update(patches)
    return Reader().read(Definition, out, "scheme.definition")


def exact_bernstein(poly: Poly) -> list[fmpq]:
    """Biquadratic Bernstein coefficients on the unit square, row-major in (u, v), exactly."""
    assert all(i <= 2 and j <= 2 for i, j in poly)
    return [
        sum(
            (
                poly.get((k, m), fmpq(0)) * fmpq(comb(i, k) * comb(j, m), comb(2, k) * comb(2, m))
                for k in range(i + 1)
                for m in range(j + 1)
            ),
            fmpq(0),
        )
        for i in range(3)
        for j in range(3)
    ]


REGULAR_FACE = tuple(dict(dict(REGULAR)["face"])[k] for k in ("corner", "adjacent", "opposite", "adjacent"))
"""Doo-Sabin's regular face rule as (corner, adjacent, opposite, other adjacent) weights."""


def producer_bezier(weights: tuple[fmpq, ...], n: int, cell: Cell) -> dict[tuple[int, int], list[fmpq]]:
    """The producer's exact Bézier conversion for the regular face rule (corner, adjacent, opposite, adjacent):
    control point offset (from cell[0]) -> its 9 Bézier coefficients."""
    corner, adjacent, opposite, other = weights
    assert other == adjacent
    regular = stencils({"face": {"corner": corner, "adjacent": adjacent, "opposite": opposite}})
    basis = derive_patch_basis(dataclasses.replace(DooSabin().rules(n), regular=regular), DooSabin.patch_layout)
    out: dict[tuple[int, int], list[fmpq]] = {}
    rows = basis.bezier_weights(cell)
    for r, row in enumerate(rows):
        for (x, y), w in row:
            out.setdefault((x - cell[0][0], y - cell[0][1]), [fmpq(0)] * len(rows))[r] = w
    return out


def tensor(left: list[Poly], right: list[Poly]) -> dict[tuple[int, int], Poly]:
    """Offset (-H + i U, -H + j U) -> left[i](s) right[j](t), left/right given as polynomials in s only."""
    out = {}
    for i, a in enumerate(left):
        for j, b in enumerate(right):
            product = {(k, m): x * y for (k, _), x in a.items() for (m, _), y in b.items()}
            out[(-H + i * U, -H + j * U)] = {key: v for key, v in product.items() if v != 0}
    return out


QUADRATIC_B_SPLINE = [  # on [0, 1], control points at -1/2, 1/2, 3/2
    {(0, 0): fmpq(1, 2), (1, 0): fmpq(-1), (2, 0): fmpq(1, 2)},
    {(0, 0): fmpq(1, 2), (1, 0): fmpq(1), (2, 0): fmpq(-1)},
    {(2, 0): fmpq(1, 2)},
]


@pytest.mark.parametrize("n", [3, 5, 8])
def test_doo_sabin_certificate_passes_the_checker(n: int) -> None:
    data = genuine("doo-sabin", n)
    assert data["claim"]["verdict"] == "certified"
    assert data["scheme"]["definition"]["patches"]["template"] == "biquadratic-dual"
    report = check_certificate(data)
    assert report.ok, report.reasons
    assert report.verdict == "certified"
    assert "characteristic map recomputed from the checker's own pieces (3 patches)" in report.verified


def test_limit_at_a_knot_is_the_face_centroid(ds5: Data) -> None:
    """The left eigenvector of eigenvalue 1 of the regular face rule (9, 3, 1, 3)/16: weight 1/4 per corner."""
    pieces = RegularPieces(definition_of(ds5))
    assert pieces.dual
    assert pieces.mask == {(dx, dy): fmpq(1, 4) for dx in (-H, H) for dy in (-H, H)}


def test_dual_pieces_are_the_biquadratic_b_spline(ds5: Data) -> None:
    definition = definition_of(ds5)
    pieces = derive_all(definition)
    assert pieces._verified == {((0, 0), (U, 0), (U, U), (0, U))}
    expected = tensor(QUADRATIC_B_SPLINE, QUADRATIC_B_SPLINE)
    for cell in ring_cells(definition):
        assert pieces.basis(cell) == expected


@pytest.mark.parametrize("n", [3, 5, 8])
def test_dual_basis_equals_the_producers_bezier_conversion(n: int) -> None:
    definition = definition_of(genuine("doo-sabin", n))
    pieces = regular_pieces(definition)
    for cell in ring_cells(definition):
        mine = {p: exact_bernstein(phi) for p, phi in pieces.basis(cell).items()}
        theirs = producer_bezier(REGULAR_FACE, n, cell)
        assert len(mine) == 9
        assert mine == theirs
        # the ball conversion used by the checker's map verification encloses the exact coefficients
        for p, phi in pieces.basis(cell).items():
            balls = square_bernstein(phi, 2, 2, (Fraction(0), Fraction(0)), (Fraction(1), Fraction(1)))
            assert all(contains_exact(ball, exact) for ball, exact in zip(balls, theirs[p], strict=True))


@pytest.mark.parametrize(
    ("weights", "why"),
    [
        # the tensor square of the two-point rule (2/3, 1/3): only Chaikin's (3/4, 1/4) reproduces quadratics
        (("4/9", "2/9", "1/9", "2/9"), "not a spline"),
        # symbol (1 + x)(1 + y)(x + y)(1 + xy)/4: the four-direction (Zwart-Powell) box spline, piecewise
        # quadratic over the triangles cut by the diagonals, not one biquadratic per unit square
        (("1/2", "1/4", "0", "1/4"), "Zwart-Powell"),
    ],
)
def test_non_biquadratic_face_rules_are_rejected(ds5: Data, weights: tuple[str, ...], why: str) -> None:
    definition = with_face(ds5, list(weights))
    with pytest.raises(SchemeError, match="inconsistent"):  # the producer agrees: no biquadratic conversion exists
        producer_bezier(tuple(fmpq(w) for w in weights), 5, ring_cells(definition)[0])
    pieces = regular_pieces(definition)
    assert pieces is not regular_pieces(definition_of(ds5))
    for cell in ring_cells(definition):
        for _ in range(2):  # the rejection is cached, not forgotten
            with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL + r" \(2, 2\) over the ring cells"):
                pieces.basis(cell)


def test_centroid_face_rule_gives_bilinear_pieces_that_are_not_c1(ds5: Data) -> None:
    """Every new point at its face's centroid: the limit interpolates the centroids bilinearly (lower degree), the
    producer's pieces agree, and they are only C0, so the checker never hands them out as a C1 regular part."""
    definition = with_face(ds5, ["1/4"] * 4)
    pieces = RegularPieces(definition)
    linear = [{(0, 0): fmpq(1, 2), (1, 0): fmpq(-1, 2)}, {(0, 0): fmpq(1, 2)}, {(1, 0): fmpq(1, 2)}]
    expected = tensor(linear, linear)
    square = ((0, 0), (U, 0), (U, U), (0, U))
    pieces._verify_refinement(square)
    fitted = pieces._fitted(square)
    assert fitted == expected
    for cell in ring_cells(definition):
        theirs = producer_bezier((fmpq(1, 4),) * 4, 5, cell)
        assert {p: exact_bernstein(phi) for p, phi in fitted.items()} == theirs
        with pytest.raises(CheckFailure, match="pieces are not C1"):
            pieces.basis(cell)


def test_a_face_rule_without_a_unique_limit_is_rejected(ds5: Data) -> None:
    """Each new point copies its corner: the knot's face never contracts (eigenvalue 1 four times)."""
    definition = with_face(ds5, ["1", "0", "0", "0"])
    with pytest.raises(CheckFailure, match="no unique limit mask"):
        RegularPieces(definition)


def test_a_wrong_dual_fit_is_caught_by_the_refinement_relation(ds5: Data) -> None:
    pieces = RegularPieces(definition_of(ds5))
    cell = ring_cells(definition_of(ds5))[0]
    fitted = pieces._fitted(((0, 0), (U, 0), (U, U), (0, U)))
    offset = (H, H)
    fitted[offset] = {**fitted[offset], (1, 1): fitted[offset].get((1, 1), fmpq(0)) + fmpq(1, 1000)}
    with pytest.raises(CheckFailure, match=NOT_POLYNOMIAL + r" \(2, 2\)"):
        pieces.basis(cell)


def test_dual_cells_must_be_unit_squares(ds5: Data) -> None:
    pieces = regular_pieces(definition_of(ds5))
    with pytest.raises(CheckFailure, match="unit squares"):
        pieces.basis(((6, 0), (12, 0), (6, 6)))
    with pytest.raises(CheckFailure, match="unit square"):
        pieces.basis(((6, 0), (18, 0), (18, 12), (6, 12)))


@pytest.mark.parametrize("patches", [{"template": "bicubic"}, {"degree": [3, 3]}, {"degree": [2]}])
def test_a_dual_definition_with_another_layout_is_refused(ds5: Data, patches: dict[str, object]) -> None:
    definition = with_patches(ds5, **patches)
    with pytest.raises(
        CheckFailure, match=re.escape("a dual-quad scheme has the layout biquadratic-dual of degree [2, 2]")
    ):
        regular_pieces(definition)


def test_dual_pieces_depend_only_on_the_regular_rule(ds5: Data) -> None:
    pieces = regular_pieces(definition_of(ds5))
    assert regular_pieces(definition_of(genuine("doo-sabin", 7))) is pieces
    cell = ring_cells(definition_of(ds5))[0]
    assert pieces.basis(cell) is pieces.basis(cell)
