"""Tuning by replacing eigenvalues while keeping eigenvectors (umlauf2005 Procedure 6.4), exactly.

Let B = S^_j have characteristic polynomial chi = q Q with q (the roots to
replace) coprime to Q. With e = Q (Q^-1 mod q), E = e(B) is the spectral
projector onto the generalised eigenspace of the roots of q, and
B' = B + (r(B) - B) E = p(B), p = z + (r - z) e, has the same (generalised)
eigenvectors, each root x of q replaced by r(x). Block n-j receives the
conjugate change, so S stays real; the change of the sector coupling
S_m = (1/n) sum_j omega^(-jm) S^_j is (2/n) Re(omega^(-jm) (B' - B)) for every
offset m: the tuned stencils couple all sectors.
"""

from __future__ import annotations

from flint import acb, acb_poly, fmpq

from rigsub.exact.cyclotomic import Cyclo, Exact
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.errors import SchemeError
from rigsub.subdivision.fourier import fourier_block
from rigsub.subdivision.matrix import SubdivisionMatrix
from rigsub.subdivision.replacement import rebuilt
from rigsub.subdivision.rules import EigenvalueReplacement, Rules


def tuning_polynomial(chi: FieldPoly, replacement: EigenvalueReplacement) -> FieldPoly:
    """p with p(B) the tuned block, for a block with characteristic polynomial chi."""
    target = FieldPoly(list(replacement.target)).monic()
    rest, remainder = chi.divmod(target)
    if not remainder.is_zero():
        raise SchemeError(f"block {replacement.block}: the replaced roots are not eigenvalues")
    try:
        inverse = rest.inverse_mod(target)
    except ValueError:
        raise SchemeError(f"block {replacement.block}: the replaced eigenvalues are not simple") from None
    idempotent = (rest * inverse) % chi
    z = FieldPoly([fmpq(0), fmpq(1)])
    return (z + (FieldPoly(list(replacement.image)) - z) * idempotent) % chi


def tune(matrix: SubdivisionMatrix, replacement: EigenvalueReplacement) -> SubdivisionMatrix:
    """The subdivision matrix with the roots of one factor of a block (and its conjugate block) replaced: the sector
    couplings of sector 0's rows change by (2/n) Re(omega^(-jm) (B' - B)) at every offset m."""
    n = matrix.valence
    j = replacement.block % n
    if j == 0 or 2 * j == n:
        raise SchemeError("eigenvalue replacement is supported in blocks j with j != 0, n/2")
    block = fourier_block(matrix, j)
    return rebuilt(matrix, {j: block.evaluate_poly(tuning_polynomial(block.charpoly(), replacement))})


def introduced_eigenvalues(rules: Rules) -> list[acb] | None:
    """Enclosures of every eigenvalue that tuning put into blocks 1 and n-1 (the images r(x) of the replaced roots
    x), or None when the replaced roots cannot be isolated.

    If the subdominant eigenvalue lambda is none of these, its eigenvector is
    an eigenvector of the untuned S for the same lambda (p(B) acts as B off
    the replaced roots), so the characteristic map is the regular-part map of
    that eigenvector: the untuned rows around the ring refine it exactly.
    """
    n = rules.valence
    out: list[acb] = []
    for replacement in rules.tuning:
        j = replacement.block % n
        if j not in (1, n - 1):
            continue
        target = acb_poly([_ball(c) for c in replacement.target])
        try:
            roots = target.roots()
        except ValueError:
            return None
        for x in roots:
            image = sum((_ball(c) * x**k for k, c in enumerate(replacement.image)), acb(0))
            out += [image, image.conjugate()]
    return out


def _ball(x: Exact) -> acb:
    return x.ball() if isinstance(x, Cyclo) else acb(x)


__all__ = ["introduced_eigenvalues", "tune", "tuning_polynomial"]
