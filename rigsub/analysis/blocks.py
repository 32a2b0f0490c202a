"""Certified eigenvalues of every block of a symmetry at one valence, by the fastest exact route available."""

from __future__ import annotations

from dataclasses import dataclass

from rigsub.exact.eigen import Eigenvalue, certified_spectrum
from rigsub.exact.linalg import ExactMatrix
from rigsub.subdivision.matrix import SubdivisionMatrix
from rigsub.subdivision.symmetry.rotation import RotationSymmetry


@dataclass
class BlockSpectra:
    """The eigenvalues of the blocks of a symmetry (for the rotation group: blocks 0..n/2), and the route of each."""

    symmetry: RotationSymmetry
    spectra: dict[int, list[Eigenvalue]]
    routes: dict[int, str]

    @property
    def matrix(self) -> SubdivisionMatrix:
        """The subdivision matrix whose blocks these are."""
        return self.symmetry.matrix

    def exact_block(self, j: int) -> ExactMatrix:
        """Block j exactly (over Q(zeta_n) for the rotation group), built once by the symmetry."""
        return self.symmetry.exact_block(j)


def block_spectra(symmetry: RotationSymmetry) -> BlockSpectra:
    """All block spectra at the working precision.

    Blocks whose eigenvalues the symmetry's symbol gives at a non-exceptional root of unity specialise its exact
    factorisation (at the frequencies where a circulant part departs from the sector symbol, the factorisation of the
    symbol corrected there; block 0 too when there is no centre); the others (block 0 with a centre, exceptional
    orders, irrational sector weights) go through the generic exact route (structure, exact characteristic
    polynomials, square-free factors, validated roots).
    """
    n = symmetry.n
    spectra: dict[int, list[Eigenvalue]] = {}
    routes: dict[int, str] = {}
    for j in symmetry.blocks():
        family = symmetry.family_at(j)
        if family is not None and not family.is_exceptional(n, j):
            spectra[j] = family.eigenvalues_at(n, j)
            routes[j] = "symbol"
        else:
            spectra[j] = certified_spectrum(symmetry.exact_block(j))
            routes[j] = "exact"
    return BlockSpectra(symmetry, spectra, routes)


__all__ = ["BlockSpectra", "block_spectra"]
