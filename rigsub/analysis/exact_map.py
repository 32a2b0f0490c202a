"""An exact look at the characteristic map when lambda lies in Q(zeta_n): exact zeros of the Jacobian and of x_v.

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
from rigsub.analysis.characteristic import Patch, bisector_value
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


def _exact_pieces(
    matrix: SubdivisionMatrix, spectra: BlockSpectra, lam: Eigenvalue, basis: PatchBasis
) -> tuple[Exact, tuple[Exact, ...], int, list[Patch]] | None:
    """lambda, an exact eigenvector of its block (and its index) and the exact Bézier pieces of the (unnormalised)
    segment over the ring, when lambda is an element of Q(zeta_n); None otherwise."""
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

    patches = []
    for cell in basis.layout.ring_cells:
        coeffs = [simplify(sum((control(p) * w for p, w in row), fmpq(0))) for row in basis.bezier_weights(cell)]
        if basis.layout.triangular:
            assert isinstance(basis.layout.degree, int)
            piece: TriBezier | TensorBezier = TriBezier(basis.layout.degree, coeffs)
        else:
            assert isinstance(basis.layout.degree, tuple)
            du, dv = basis.layout.degree
            piece = TensorBezier(du, dv, [coeffs[i * (dv + 1) : (i + 1) * (dv + 1)] for i in range(du + 1)])
        patches.append(Patch(cell, piece))
    return value, tuple(vector), index, patches


def exact_jacobian_zero(
    matrix: SubdivisionMatrix, spectra: BlockSpectra, lam: Eigenvalue, basis: PatchBasis
) -> ExactZero | None:
    """A corner of a ring piece where the Jacobian is exactly zero, if lambda is a field element and one exists."""
    exact = _exact_pieces(matrix, spectra, lam, basis)
    if exact is None:
        return None
    value, vector, index, patches = exact
    for k, patch in enumerate(patches):
        xu, xv = patch.partials(patch.bezier)
        k_poly = xu.map(_conj) * xv - xu * xv.map(_conj)  # type: ignore[operator]
        for corner, c in enumerate(k_poly.corner_values()):
            if exact_is_zero(simplify(c)):
                return ExactZero(k, patch.cell[corner], value, vector, index)
    return None


def exact_derivative_zero(
    matrix: SubdivisionMatrix, spectra: BlockSpectra, lam: Eigenvalue, basis: PatchBasis
) -> tuple[int, Point, str] | None:
    """(piece, corner, 'X_v' or 'Y_v'): a corner of a ring piece where a component of the normalised map's
    derivative x_v is exactly 0, if lambda is a field element and one exists. There umlauf2000 Cor. 4.3 (x_v > 0
    componentwise) cannot hold, at any precision or depth: it is a structural limit of the method, not a refutation.

    The normalised map is x · conj(x(b)) with b the ring's bisector corner (rigsub.analysis.characteristic), for
    any eigenvector x of lambda (another one changes it by a positive factor), so X_v = Re(x_v conj(a)) and
    Y_v = Im(x_v conj(a)) with a = x(b), decided exactly."""
    exact = _exact_pieces(matrix, spectra, lam, basis)
    if exact is None:
        return None
    patches = exact[3]
    anchor = bisector_value(basis, [(patch.cell, _coefficients(patch.bezier)) for patch in patches])
    for k, patch in enumerate(patches):
        derivative = patch.partials(patch.bezier)[1]
        for corner, c in enumerate(derivative.corner_values()):
            scaled = simplify(c * _conj(anchor))
            for name, part in (("X_v", scaled + _conj(scaled)), ("Y_v", scaled - _conj(scaled))):
                if exact_is_zero(simplify(part)):
                    return k, patch.cell[corner], name
    return None


def _coefficients(piece: TriBezier | TensorBezier) -> list[Exact]:
    """A piece's Bézier coefficients in the order of ``PatchBasis.bezier_weights`` (row by row for a tensor)."""
    return list(piece.coeffs) if isinstance(piece, TriBezier) else piece.flat()


__all__ = ["ExactZero", "exact_derivative_zero", "exact_jacobian_zero"]
