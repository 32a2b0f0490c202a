"""The ring 2^k Omega: where stated rows next to the extraordinary element reach Omega's refined templates, the map
is proved on the smallest ring 2^k Omega (k <= 2) that avoids them, with the eigenvector beyond the neighbourhood
from its eigen-equation; the checker derives k itself and rejects any other ring."""

from __future__ import annotations

import copy
import dataclasses
from fractions import Fraction
from typing import Any

import numpy as np
import pytest
from flint import acb, arb, fmpq

import rigsub
import rigsub.analysis.certify
import rigsub.analysis.cones
import rigsub.certificate.definition
from rigsub.check import check_certificate
from rigsub.check.geometry import RING
from rigsub.check.ring import ring
from rigsub.exact.bernstein import TensorBezier, TriBezier
from rigsub.exact.cyclotomic import exact_ball
from rigsub.kernel.balls import precision
from rigsub.schemes import get_scheme, scheme_names
from rigsub.schemes.base import Scheme
from rigsub.subdivision.lattice import CENTER, UNIT
from rigsub.subdivision.matrix import build_subdivision_matrix
from rigsub.subdivision.patches import LOOP_RING, QUAD_RING, ring_scale, scaled_ring
from rigsub.subdivision.rules import Rules, stated
from tests.forging import rehash, rejected

U = UNIT
NO_SHIFT = fmpq(0)


class _Stated(Scheme):
    """A shipped scheme with the rows of ``points`` (sector 0) stated: their own regular rows, with ``shift`` of
    weight moved from the old point (1, 0) to the centre in the row of the first point (on the axis, so the rules
    stay symmetric). Stating a row, even the regular one, puts it within the reach that the ring must avoid."""

    def __init__(self, base: str, points: tuple[tuple[int, int, int], ...], shift: fmpq = NO_SHIFT) -> None:
        super().__init__()
        self.base = get_scheme(base)
        self.points = points
        self.shift = shift
        self.name = f"{base}-stated-test"
        self.patch_layout = self.base.patch_layout

    def rules(self, n: int) -> Rules:
        base = self.base.rules(n)
        matrix = build_subdivision_matrix(base)
        rows = {}
        for point in self.points:
            rows[point] = dict(matrix.row(point))
        if self.shift:
            row = rows[self.points[0]]
            row[(0, U, 0)] = row[(0, U, 0)] - self.shift
            row[CENTER] = row.get(CENTER, fmpq(0)) + self.shift
        return dataclasses.replace(base, name=self.name, stated=(*base.stated, *stated(rows)))


# -- geometry ---------------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("cells, lattice", [(LOOP_RING, "triangle"), (QUAD_RING, "quad")])
@pytest.mark.parametrize("k", [0, 1, 2])
def test_the_scaled_ring_covers_2k_omega_and_the_checker_builds_the_same(cells: Any, lattice: str, k: int) -> None:
    scaled = scaled_ring(cells, k)
    assert len(scaled) == 3 * 4**k
    assert list(scaled) == list(ring(lattice, k))  # the checker's own construction, cell by cell, corner by corner
    norm = (lambda p: p[0] + p[1]) if lattice == "triangle" else max
    corners = [norm(p) for cell in scaled for p in cell]
    assert min(corners) == 2**k * U and max(corners) == 2 ** (k + 1) * U
    area = sum(Fraction(1, 2) if len(cell) == 3 else Fraction(1) for cell in scaled)
    # the area of {u, v >= 0, 2^k <= norm <= 2^(k+1)} in lattice units: (3/2) 4^k triangles' worth, 3 * 4^k squares
    assert area == (Fraction(3, 2) if lattice == "triangle" else 3) * 4**k


@pytest.mark.parametrize("name", scheme_names())
def test_every_shipped_scheme_keeps_the_ring_omega(name: str) -> None:
    scheme = get_scheme(name)
    if scheme.patch_layout is None:
        return
    for n in range(3, 9):
        assert ring_scale(scheme.rules(n), scheme.patch_layout) == 0
    certificate = rigsub.certify(name, 5).certificate
    assert certificate is not None
    recorded = [[tuple(p) for p in cell] for cell in certificate["scheme"]["definition"]["patches"]["ring_cells"]]
    assert recorded == [list(cell) for cell in RING[scheme.rules(5).lattice.value]]


def test_the_scale_is_the_smallest_that_avoids_the_stated_rows() -> None:
    layout = get_scheme("catmull-clark").patch_layout
    assert layout is not None
    for points, k in [(((0, U, 0),), 1), (((0, U, U),), 1), (((0, 2 * U, U),), 1), (((0, 3 * U, 0),), 2)]:
        assert ring_scale(_Stated("catmull-clark", points).rules(5), layout) == k, points
    loop = get_scheme("loop").patch_layout
    assert loop is not None
    assert ring_scale(_Stated("loop", ((0, U, 0),)).rules(5), loop) == 1
    assert ring_scale(_Stated("loop", ((0, 3 * U, 0),)).rules(5), loop) == 2


# -- the eigenvector beyond the neighbourhood -------------------------------------------------------------------------


def _float(z: acb) -> complex:
    return complex(float(z.real.mid()), float(z.imag.mid()))


@pytest.mark.parametrize(
    "base, point, shift",
    [("catmull-clark", (0, U, 0), fmpq(1, 32)), ("loop", (0, U, 0), fmpq(1, 32)), ("doo-sabin", (0, 9, 3), NO_SHIFT)],
)
def test_the_outward_eigenvector_is_the_eigenvector_of_a_larger_matrix(
    base: str, point: tuple[int, int, int], shift: fmpq
) -> None:
    """Independent reference: numpy's eigenvector of block 1 of S on a neighbourhood of radius 6, normalised like
    rigsub's, agrees with the entries rigsub derives beyond its neighbourhood from the eigen-equation."""
    from rigsub.analysis.characteristic import beyond_neighbourhood

    n = 5
    result = rigsub.certify(_Stated(base, (point,), shift), n, method="all")
    assert result.verdict == "certified", result.reason
    assert all(check.verdict == "certified" for check in result.injectivity_methods.values())
    assert result.proofs is not None and result.proofs.cmap is not None and result.proofs.cones is not None
    assert len(result.proofs.cmap.patches) == 12  # any stated row within reach moves the Bézier ring
    # the cone test compares the rows themselves: Doo-Sabin's stated row is its regular row, so Omega serves
    assert len(result.proofs.cones.trees) == (12 if shift else 3)
    assert check_certificate(result.certificate).ok  # type: ignore[arg-type]
    cmap, matrix = result.proofs.cmap, result.proofs.matrix
    big = build_subdivision_matrix(dataclasses.replace(matrix.rules, radius=Fraction(6)))
    position = {p: i for i, p in enumerate(big.sector_labels)}
    omega = np.exp(2j * np.pi / n)
    block = np.zeros((len(position), len(position)), complex)
    for i, row in enumerate(big.sector_rows):
        for label, w in row.items():
            if label != CENTER:
                block[i, position[(label[1], label[2])]] += _float(exact_ball(w)) * omega ** label[0]
    values, vectors = np.linalg.eig(block)
    lam = float(result.spectrum.lambda_ball.mid())  # type: ignore[union-attr]
    k = int(np.argmin(abs(values - lam)))
    assert abs(values[k] - lam) < 1e-12
    inner = list(matrix.sector_labels)
    vector = vectors[:, k] / vectors[position[inner[cmap.normalised_index]], k]
    outer = [p for p in big.sector_labels if p not in set(inner)]
    with precision(result.precision):
        beyond = beyond_neighbourhood(matrix, cmap.eigenvector, acb(cmap.eigenvalue), outer)
    assert set(beyond) == set(outer) and len(outer) > 10
    assert max(abs(_float(beyond[p]) - vector[position[p]]) for p in outer) < 1e-10
    assert max(abs(_float(cmap.eigenvector[i]) - vector[position[p]]) for i, p in enumerate(inner)) < 1e-10


@pytest.mark.parametrize(
    "base, points, k",
    [("catmull-clark", ((0, U, 0), (0, U, U)), 1), ("catmull-clark", ((0, 3 * U, 0),), 2), ("loop", ((0, U, 0),), 1)],
)
@pytest.mark.parametrize("n", [3, 4, 6])
def test_the_map_on_2k_omega_is_lambda_to_the_minus_2k_times_the_map_on_omega(
    base: str, points: tuple[tuple[int, int, int], ...], k: int, n: int
) -> None:
    """x(u/2) = lambda x(u): a shipped scheme with its own regular rows stated has the characteristic map of the
    shipped scheme, proved on 2^k Omega; normalised at (2^k, 2^k) its piece over the cell 2^k c' (c' a level-k
    sub-cell of a cell c of Omega) is lambda^-2k times the shipped scheme's piece over c restricted to c' (the
    normalisations differ by lambda^-2k: both make the value at the bisector corner real, x(2^k b) = lambda^-k x(b)).
    """
    plain = rigsub.certify(base, n, prec=256)
    moved = rigsub.certify(_Stated(base, points), n, prec=256)
    assert plain.verdict == moved.verdict == "certified"
    assert plain.proofs is not None and moved.proofs is not None
    omega, outer = plain.proofs.cmap, moved.proofs.cmap
    assert omega is not None and outer is not None
    assert len(omega.patches) == 3 and len(outer.patches) == 3 * 4**k
    with precision(256):
        worst = _largest_difference(omega, outer, k)
    assert worst < arb(10) ** -60


def _largest_difference(omega: Any, outer: Any, k: int) -> arb:
    """The largest |lambda^-2k (piece over c, restricted to c') - (piece over 2^k c')| over all coefficients; every
    difference must be a ball around 0."""
    scale = 1 / omega.eigenvalue ** (2 * k)
    worst = arb(0)
    for i, patch in enumerate(omega.patches):
        pieces = [patch.bezier]
        for _ in range(k):
            pieces = [child for piece in pieces for child in piece.split4()]
        for m, piece in enumerate(pieces):
            theirs = outer.patches[len(pieces) * i + m]
            assert theirs.cell == scaled_ring((patch.cell,), k)[m]
            for a, b in zip(_coefficients(piece), _coefficients(theirs.bezier), strict=True):
                difference = a * scale - b
                assert difference.overlaps(acb(0)), (i, m)
                worst = worst.max(abs(difference).upper())
    return worst


def _coefficients(poly: TriBezier | TensorBezier) -> list[Any]:
    return poly.flat() if isinstance(poly, TensorBezier) else list(poly.coeffs)


# -- verdicts, checks and forgeries -------------------------------------------------------------------------------


def test_a_stated_row_that_no_ring_avoids_leaves_the_map_unproved() -> None:
    """Loop with its own row stated at (7, 0) on a neighbourhood of radius 7: even 4 Omega's refined templates
    (norms >= 7) reach it, so the Bézier methods are refused."""

    class Far(_Stated):
        def rules(self, n: int) -> Rules:
            base = dataclasses.replace(get_scheme("loop").rules(n), radius=Fraction(7))
            row = dict(build_subdivision_matrix(base).row((0, 7 * U, 0)))
            return dataclasses.replace(base, name=self.name, stated=(*base.stated, *stated({(0, 7 * U, 0): row})))

    scheme = Far("loop", ())
    assert ring_scale(scheme.rules(5), scheme.patch_layout) is None  # type: ignore[arg-type]
    result = rigsub.certify(scheme, 5, method="bezier")
    assert result.verdict == "inconclusive"
    assert "on every ring 2^k Omega, k <= 2" in result.reason


@pytest.fixture(scope="module")
def edge_rule_cc() -> _Stated:
    return _Stated("catmull-clark", ((0, U, 0),), fmpq(1, 32))


def _forged(monkeypatch: pytest.MonkeyPatch, scheme: Scheme, n: int, scale: int, method: str) -> dict[str, Any]:
    """A producer that records the ring 2^scale Omega whatever the stated rows (both where it proves and where it
    writes the definition)."""
    monkeypatch.setattr(rigsub.analysis.certify, "ring_scale", lambda *_: scale)
    monkeypatch.setattr(rigsub.certificate.definition, "ring_scale", lambda *_: scale)
    result = rigsub.certify(scheme, n, method=method)
    assert result.certificate is not None
    return copy.deepcopy(result.certificate)


def test_the_checker_accepts_2_omega_and_rejects_omega_or_4_omega(
    monkeypatch: pytest.MonkeyPatch, edge_rule_cc: _Stated
) -> None:
    genuine = rigsub.certify(edge_rule_cc, 5, method="bezier")
    assert genuine.verdict == "certified"
    assert len(genuine.certificate["scheme"]["definition"]["patches"]["ring_cells"]) == 12  # type: ignore[index]
    report = check_certificate(genuine.certificate)  # type: ignore[arg-type]
    assert report.ok, report.reasons
    on_omega = _forged(monkeypatch, edge_rule_cc, 5, 0, "bezier")
    rejected(
        on_omega,
        "scheme.definition.patches.ring_cells is Omega",
        "a control point of the ring refined once, (4, 6, 6), is not beyond the stated rows",
        "the smallest ring that avoids them is 2 Omega",
    )
    on_four = _forged(monkeypatch, edge_rule_cc, 5, 2, "bezier")
    assert len(on_four["scheme"]["definition"]["patches"]["ring_cells"]) == 48
    rejected(on_four, "ring_cells is 4 Omega, but the smallest ring whose refined control points have regular rows is")
    # the genuine certificate's ring replaced by another set of cells (a dropped cell)
    data = copy.deepcopy(genuine.certificate)
    assert data is not None
    del data["scheme"]["definition"]["patches"]["ring_cells"][5]
    data["characteristic_map"]["patches"].pop(5)
    rejected(rehash(data), "not the segment domain Omega nor a ring 2^k Omega")


def test_the_checker_rejects_a_cone_test_over_omega_where_2_omega_is_needed(
    monkeypatch: pytest.MonkeyPatch, edge_rule_cc: _Stated
) -> None:
    genuine = rigsub.certify(edge_rule_cc, 5, method="cones")
    assert genuine.verdict == "certified" and len(genuine.certificate["cones"]["trees"]) == 12  # type: ignore[index]
    assert check_certificate(genuine.certificate).ok  # type: ignore[arg-type]
    monkeypatch.setattr(rigsub.analysis.cones, "regular_ring", lambda *_: (0, None))
    forged = rigsub.certify(edge_rule_cc, 5, method="cones")
    assert len(forged.certificate["cones"]["trees"]) == 3  # type: ignore[index]
    rejected(
        forged.certificate,  # type: ignore[arg-type]
        "3 cone trees recorded (cones.trees) (those of the ring Omega, where cones.nets: the refined net point",
        "is not refined by the regular stencils), but the smallest ring whose refined nets have regular rows is "
        "2 Omega, of 12 cells",
    )


def test_an_exact_zero_of_the_jacobian_on_2_omega_is_found_and_verified() -> None:
    """The eigenvalue 1/16 of Loop's block 1 at n = 6 has an eigenvector whose map's Jacobian vanishes exactly at
    (1, 0) of Omega (the exact-zero forgery tests' case). With Loop's own edge row stated the ring is 2 Omega: the
    producer extends that exact eigenvector outwards and finds the zero at (2, 0); the checker's own exact
    extension verifies it."""
    from types import SimpleNamespace

    from rigsub.analysis.blocks import BlockSpectra
    from rigsub.analysis.exact_map import exact_jacobian_zero
    from rigsub.certificate.definition import exact_value, scheme_definition
    from rigsub.check.eigen import Root
    from rigsub.check.exact_zero import verify_exact_zero
    from rigsub.check.neighbourhood import Neighbourhood
    from rigsub.check.numbers import Num
    from rigsub.check.ring import Outward
    from rigsub.check.rotation import RotationBlocks
    from rigsub.kernel.model import ExactZero
    from rigsub.subdivision.patches import derive_patch_basis
    from rigsub.subdivision.symmetry.rotation import RotationSymmetry

    scheme = _Stated("loop", ((0, U, 0),))
    rules = scheme.rules(6)
    layout = scheme.patch_layout
    assert layout is not None and ring_scale(rules, layout) == 1
    matrix = build_subdivision_matrix(rules)
    spectra = BlockSpectra(RotationSymmetry(matrix), {}, {})
    value = fmpq(1, 16)
    eigenvalue = SimpleNamespace(exact=lambda: SimpleNamespace(exact=value))
    on_omega = exact_jacobian_zero(matrix, spectra, eigenvalue, derive_patch_basis(rules, layout))  # type: ignore[arg-type]
    basis = derive_patch_basis(rules, layout.at_scale(1))
    zero = exact_jacobian_zero(matrix, spectra, eigenvalue, basis)  # type: ignore[arg-type]
    assert on_omega is not None and zero is not None
    assert on_omega.point == (U, 0) and zero.point == (2 * U, 0)
    definition = scheme_definition(rules, layout)
    space = Neighbourhood(definition)
    order = space.sector_order()
    record = ExactZero(
        zero.patch,
        zero.point,
        zero.index,
        exact_value(zero.eigenvalue),
        tuple(exact_value(v) for v in zero.eigenvector),
    )
    cells = [tuple(cell) for cell in definition.patches.ring_cells]  # type: ignore[union-attr]
    assert len(cells) == 12
    block1 = RotationBlocks(space.rows(), 6, order).exact(1)
    labels = list(matrix.sector_labels)
    root = Root(Num.rational(value).ball(), 1, Num.rational(value))
    note = verify_exact_zero(record, space, block1, root, labels, order, cells, Outward(space))  # type: ignore[arg-type]
    assert "the Jacobian vanishes exactly at [12, 0]" in note
