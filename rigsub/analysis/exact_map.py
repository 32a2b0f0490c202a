"""An exact look at the characteristic map when lambda lies in Q(zeta_n): exact zeros of the Jacobian.

Balls cannot prove that the Jacobian vanishes. When the subdominant
eigenvalue is an element of Q(zeta_n), the eigenvector, the control net and
the Bézier pieces are exact too, and so is K = conj(x_u) x_v - x_u conj(x_v)
= 2i J. A corner of a piece where K is exactly 0 is a point where the
characteristic map is not regular (reif-schroeder2001 §3.3: regular means the
Jacobian has no zeros).
"""

from __future__ import annotations

from dataclasses import dataclass

from flint import fmpq

from rigsub.analysis.blocks import BlockSpectra
from rigsub.analysis.characteristic import Patch
from rigsub.exact.bernstein import TensorBezier, TriBezier
from rigsub.exact.cyclotomic import Cyclo, Exact, exact_is_zero, simplify
from rigsub.exact.eigen import Eigenvalue
from rigsub.subdivision.extension import extension
from rigsub.subdivision.lattice import CENTER
from rigsub.subdivision.matrix import SubdivisionMatrix
from rigsub.subdivision.patches import PatchBasis, Point, template_points


@dataclass(frozen=True)
class ExactZero:
    """The Jacobian vanishes exactly at ``point`` (chart units), a corner of piece ``patch``."""

    patch: int
    point: Point
    eigenvalue: Exact
    eigenvector: tuple[Exact, ...]
    index: int


def _conj(x: Exact) -> Exact:
    return x.conjugate() if isinstance(x, Cyclo) else x


def exact_jacobian_zero(
    matrix: SubdivisionMatrix, spectra: BlockSpectra, lam: Eigenvalue, basis: PatchBasis
) -> ExactZero | None:
    """A corner of a ring piece where the Jacobian is exactly zero, if lambda is a field element and one exists."""
    value = lam.exact().exact
    if value is None:
        return None
    symmetry = spectra.symmetry
    block = spectra.exact_block(symmetry.subdominant_block)
    shifted = block.shifted(value)
    vector = None
    index = -1
    for k in range(block.size):
        vector = shifted.kernel_vector(k)
        if vector is not None:
            index = k
            break
    if vector is None:
        return None
    exact_vector = vector
    charts = matrix.charts
    labels = [
        charts.canonical(0, *p)
        for cell in basis.layout.ring_cells
        for p in template_points(basis.layout.template, cell)
    ]
    outside = {(label[1], label[2]) for label in labels if label != CENTER and not matrix.contains(label)}
    beyond = extension(matrix, outside).exact(dict(zip(matrix.sector_labels, exact_vector, strict=True)), value)

    def control(point: Point) -> Exact:
        return symmetry.exact_control(exact_vector, point, beyond)

    for k, cell in enumerate(basis.layout.ring_cells):
        coeffs = [simplify(sum((control(p) * w for p, w in row), fmpq(0))) for row in basis.bezier_weights(cell)]
        if basis.layout.triangular:
            assert isinstance(basis.layout.degree, int)
            piece: TriBezier | TensorBezier = TriBezier(basis.layout.degree, coeffs)
        else:
            assert isinstance(basis.layout.degree, tuple)
            du, dv = basis.layout.degree
            piece = TensorBezier(du, dv, [coeffs[i * (dv + 1) : (i + 1) * (dv + 1)] for i in range(du + 1)])
        patch = Patch(cell, piece)
        xu, xv = patch.partials(piece)
        k_poly = xu.map(_conj) * xv - xu * xv.map(_conj)  # type: ignore[operator]
        for corner, c in enumerate(k_poly.corner_values()):
            if exact_is_zero(simplify(c)):
                return ExactZero(k, cell[corner], value, tuple(vector), index)
    return None


__all__ = ["ExactZero", "exact_jacobian_zero"]
