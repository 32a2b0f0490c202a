"""Certified eigenvalues of every Fourier block of one valence, by the fastest exact route available."""

from __future__ import annotations

from dataclasses import dataclass

from rigsub.exact.eigen import Eigenvalue, certified_spectrum
from rigsub.exact.linalg import ExactMatrix
from rigsub.subdivision.fourier import fourier_block, sector_symbol, symbol_spectrum
from rigsub.subdivision.matrix import SubdivisionMatrix


@dataclass
class BlockSpectra:
    """Eigenvalues of the Fourier blocks j = 0..floor(n/2) (block n-j holds the conjugates of block j)."""

    matrix: SubdivisionMatrix
    spectra: dict[int, list[Eigenvalue]]
    routes: dict[int, str]
    _exact_blocks: dict[int, ExactMatrix]

    @property
    def valence(self) -> int:
        return self.matrix.valence

    def exact_block(self, j: int) -> ExactMatrix:
        """The exact block S^_j (built on demand)."""
        block = self._exact_blocks.get(j)
        if block is None:
            block = fourier_block(self.matrix, j)
            self._exact_blocks[j] = block
        return block

    def mirror(self, j: int) -> int:
        """The analysed block whose spectrum block j shares (conjugated)."""
        n = self.valence
        j %= n
        return j if 2 * j <= n else n - j


def block_spectra(matrix: SubdivisionMatrix) -> BlockSpectra:
    """All block spectra at the working precision.

    Block 0 and blocks at exceptional roots of unity go through the generic
    exact route (structure, exact characteristic polynomials, square-free
    factors, validated roots); the others specialise the exact factorisation
    of the sector symbol (when the sector stencils are rational).
    """
    n = matrix.valence
    symbol = sector_symbol(matrix)
    family = symbol_spectrum(symbol) if symbol is not None else None
    spectra: dict[int, list[Eigenvalue]] = {}
    routes: dict[int, str] = {}
    result = BlockSpectra(matrix, spectra, routes, {})
    for j in range(n // 2 + 1):
        if j and family is not None and not family.is_exceptional(n, j):
            spectra[j] = family.eigenvalues_at(n, j)
            routes[j] = "symbol"
        else:
            spectra[j] = certified_spectrum(result.exact_block(j))
            routes[j] = "exact"
    return result
