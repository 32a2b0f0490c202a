"""The normalised characteristic map of one segment: a proved eigenvector enclosure and its Bézier pieces.

The characteristic map is the planar ring defined by the control net
[Re v, Im v] of the subdominant eigenvector v of block 1 (umlauf2000 §3;
reif-schroeder2001 §3.3). With v_(k,p) = omega^k v^_p, the control point at
a label of sector k is omega^k times the block-1 eigenvector entry. The
segment over sector 0 is normalised (umlauf2000 §3) by a complex factor
making its value at the bisector point (1, 1) real and positive; by the exact
reflection symmetry of S the normalised segment is then symmetric about the
1-axis.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from flint import acb, arb, fmpq

from rigsub.analysis.blocks import BlockSpectra
from rigsub.approx.float_blocks import float_hint_index
from rigsub.exact.bernstein import TensorBezier, TriBezier
from rigsub.exact.eigen import Eigenvalue, eigenvector_enclosure
from rigsub.kernel.errors import SchemeError, Undecided
from rigsub.subdivision.extension import extension
from rigsub.subdivision.lattice import CENTER, UNIT
from rigsub.subdivision.matrix import SubdivisionMatrix
from rigsub.subdivision.patches import PatchBasis, Point, template_points

Bezier = TriBezier | TensorBezier


@dataclass(frozen=True)
class Patch:
    """One polynomial piece of the normalised segment: its cell (chart units) and complex Bézier coefficients."""

    cell: tuple[Point, ...]
    bezier: Bezier

    def components(self) -> tuple[Bezier, Bezier]:
        """(X, Y) = (Re x, Im x) as real Bézier polynomials."""
        return self.bezier.map(lambda c: c.real), self.bezier.map(lambda c: c.imag)

    def partials(self, poly: Bezier) -> tuple[Bezier, Bezier]:
        """Derivatives of ``poly`` (a piece over this cell) along the chart directions e_1 and e_2."""
        if isinstance(poly, TensorBezier):
            return poly.derivative_u(), poly.derivative_v()
        return poly.derivative(chart_direction(self.cell, (UNIT, 0))), poly.derivative(
            chart_direction(self.cell, (0, UNIT))
        )


def chart_direction(cell: tuple[Point, ...], step: Point) -> tuple[fmpq, fmpq, fmpq]:
    """The barycentric coordinates (w.r.t. the triangle) of a chart direction."""
    (x0, y0), (x1, y1), (x2, y2) = cell
    ax, ay, bx, by = x1 - x0, y1 - y0, x2 - x0, y2 - y0
    det = Fraction(ax * by - ay * bx)
    d1 = (step[0] * by - step[1] * bx) / det
    d2 = (ax * step[1] - ay * step[0]) / det
    return (
        fmpq(-(d1 + d2).numerator, (d1 + d2).denominator),
        fmpq(d1.numerator, d1.denominator),
        fmpq(d2.numerator, d2.denominator),
    )


@dataclass(frozen=True)
class CharacteristicMap:
    """The proved data of one normalised segment."""

    valence: int
    eigenvalue: arb
    eigenvector: tuple[acb, ...]
    normalised_index: int
    normalisation: acb
    control: dict[Point, acb]
    patches: tuple[Patch, ...]


def subdominant_eigenvector(matrix: SubdivisionMatrix, spectra: BlockSpectra, lam: Eigenvalue) -> tuple[list[acb], int]:
    """A proved enclosure of the eigenvector of lambda in the symmetry's subdominant block (one coordinate fixed to
    1) and that coordinate; Undecided when no reduced system is provably nonsingular at this precision."""
    j = spectra.symmetry.subdominant_block
    block = spectra.symmetry.ball_block(j)
    hint = float_hint_index(matrix, j, complex(float(lam.ball.real.mid()), float(lam.ball.imag.mid())))
    for index in [hint, *[k for k in range(block.nrows()) if k != hint]]:
        vector = eigenvector_enclosure(block, lam.ball, index)
        if vector is not None:
            return list(vector), index
    raise Undecided("the eigenvector of lambda could not be enclosed (reduced systems not provably nonsingular)")


def beyond_neighbourhood(
    matrix: SubdivisionMatrix, vector: Sequence[acb], lam: acb, points: Iterable[Point]
) -> dict[Point, acb]:
    """Enclosures of the block-1 eigenvector at the sector-0 copies of those chart-0 ``points`` that lie beyond the
    neighbourhood, by the eigen-equation solved outwards (rigsub.subdivision.extension: the eigenvector of the whole
    net, whose map on 2^k Omega is lambda^-k times the map on Omega)."""
    charts = matrix.charts
    positions = set()
    for point in points:
        label = charts.canonical(0, *point)
        if label != CENTER and not matrix.contains(label):
            positions.add((label[1], label[2]))
    if not positions:
        return {}
    try:
        plan = extension(matrix, positions)
    except SchemeError as err:
        raise Undecided(str(err), escalate=False) from None
    return plan.balls(dict(zip(matrix.sector_labels, vector, strict=True)), lam)


def characteristic_map(
    matrix: SubdivisionMatrix, spectra: BlockSpectra, lam: Eigenvalue, basis: PatchBasis
) -> CharacteristicMap:
    """The normalised segment of the characteristic map over the layout's ring (Omega, or 2^k Omega when stated
    rows reach Omega's refined templates; umlauf2000 §2-3), normalised at the ring's bisector corner (Undecided,
    with the reason, when it cannot be enclosed and normalised at this precision)."""
    n = matrix.valence
    vector, used = subdominant_eigenvector(matrix, spectra, lam)
    layout = basis.layout
    templates = {cell: template_points(layout.template, cell) for cell in layout.ring_cells}
    beyond = beyond_neighbourhood(matrix, vector, lam.ball, (p for points in templates.values() for p in points))
    raw: list[tuple[tuple[Point, ...], list[acb]]] = []
    control: dict[Point, acb] = {}
    for cell in layout.ring_cells:
        control.update(spectra.symmetry.control_net(vector, templates[cell], beyond))
        coeffs = [sum((control[p] * w for p, w in row), acb(0)) for row in basis.bezier_weights(cell)]
        raw.append((cell, coeffs))
    anchor = bisector_value(basis, raw)
    if anchor.contains(0):
        x, y = (c // UNIT for c in layout.bisector_corner)
        raise Undecided(
            f"the characteristic map at the bisector point ({x},{y}) is not provably nonzero; cannot normalise"
        )
    factor = anchor.conjugate()
    patches = []
    for cell, coeffs in raw:
        scaled = [c * factor for c in coeffs]
        if basis.layout.triangular:
            assert isinstance(basis.layout.degree, int)
            patches.append(Patch(cell, TriBezier(basis.layout.degree, scaled)))
        else:
            assert isinstance(basis.layout.degree, tuple)
            du, dv = basis.layout.degree
            rows = [scaled[i * (dv + 1) : (i + 1) * (dv + 1)] for i in range(du + 1)]
            patches.append(Patch(cell, TensorBezier(du, dv, rows)))
    normalised = {p: v * factor for p, v in control.items()}
    return CharacteristicMap(n, lam.ball.real, tuple(vector), used, factor, normalised, tuple(patches))


def bisector_value(basis: PatchBasis, raw: Sequence[tuple[tuple[Point, ...], Sequence[Any]]]) -> Any:
    """The value of the (unnormalised) map at the ring's bisector corner (2^k, 2^k): a corner coefficient of the
    first ring cell that has it (the point (1, 1) of Omega: k = 0); an acb ball, or an exact value for exact
    coefficients."""
    target = basis.layout.bisector_corner
    for cell, coeffs in raw:
        if target in cell:
            corner = cell.index(target)
            if basis.layout.triangular:
                assert isinstance(basis.layout.degree, int)
                d = basis.layout.degree
                idx = [0, 0, 0]
                idx[corner] = d
                return TriBezier(d, coeffs).coefficient((idx[0], idx[1], idx[2]))
            assert isinstance(basis.layout.degree, tuple)
            du, dv = basis.layout.degree
            i = du if corner in (1, 2) else 0
            j = dv if corner in (2, 3) else 0
            return coeffs[i * (dv + 1) + j]
    raise ValueError(f"no ring cell has the bisector point {target} as a corner")


__all__ = [
    "Bezier",
    "CharacteristicMap",
    "Patch",
    "bisector_value",
    "characteristic_map",
    "chart_direction",
    "subdominant_eigenvector",
]
