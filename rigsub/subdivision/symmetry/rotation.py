"""The rotation group of sectors with the reflection (dihedral symmetry): Fourier blocks over Q(zeta_n).

With the labelling sector after sector, S commutes with the rotation of sectors, and the mode-j vectors
x_(k,p) = omega^(jk) y_p (omega = zeta_n) are invariant: S acts on them by the block
S^_j[p, q] = sum_k S[(0,p), (k,q)] omega^(jk) (umlauf2000 §3). The centre is fixed by the rotation and appears in
block 0 only. Since S is real, S^_(n-j) = conj(S^_j), so blocks 0..n/2 carry the spectrum: blocks 0 and n/2 once,
the others twice. The subdominant eigenvalue must come from blocks 1 and n - 1 (umlauf2000 Lemma 3.2); an
eigenvector v^ of block 1 gives the control net x_(k,p) = omega^k v^_p of the characteristic map.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

from flint import acb, acb_mat, fmpq

from rigsub.exact.cyclotomic import CyclotomicField, Exact, simplify
from rigsub.exact.linalg import ExactMatrix
from rigsub.exact.symbol import SymbolSpectrum
from rigsub.kernel.vocabulary import Symmetry as SymmetryKind
from rigsub.subdivision.fourier import SectorFamily, fourier_block, sector_family, symbol_spectrum
from rigsub.subdivision.lattice import CENTER, Label
from rigsub.subdivision.matrix import SubdivisionMatrix

Point = tuple[int, int]


def representative_block(n: int, j: int) -> int:
    """The block among 0..n/2 whose spectrum block j of valence n shares (conjugated when j mod n > n/2)."""
    j %= n
    return j if 2 * j <= n else n - j


class RotationSymmetry:
    """The Fourier blocks of one subdivision matrix (exact blocks built on demand, the sector symbol once)."""

    kind = SymmetryKind.ROTATION
    unit_block = 0
    subdominant_block = 1
    split_rational = False

    def __init__(self, matrix: SubdivisionMatrix) -> None:
        self.matrix = matrix
        self.n = matrix.valence
        self._exact: dict[int, ExactMatrix] = {}
        self._family: tuple[SectorFamily | None] | None = None

    def blocks(self) -> Sequence[int]:
        """The Fourier blocks 0..n/2, whose spectra (blocks 1..(n-1)/2 counted twice) make up the spectrum of S."""
        return range(self.n // 2 + 1)

    def copies(self, j: int) -> int:
        """How often block j's eigenvalues occur in S: once for j = 0 and j = n/2, else twice (blocks j and n - j are
        conjugate)."""
        return 1 if j == 0 or 2 * j == self.n else 2

    def orbit(self, j: int) -> tuple[int, ...]:
        """Block j and its conjugate block n - j (one block when they coincide)."""
        return tuple(sorted({j % self.n, (self.n - j) % self.n}))

    def representative(self, j: int) -> int:
        """The analysed block whose spectrum block j shares (conjugated for j > n/2)."""
        return representative_block(self.n, j)

    def exact_block(self, j: int) -> ExactMatrix:
        """The Fourier block S^_j over Q(zeta_n) exactly (umlauf2000 §3), built once and kept."""
        block = self._exact.get(j)
        if block is None:
            block = fourier_block(self.matrix, j, self._sector_family())
            self._exact[j] = block
        return block

    def ball_block(self, j: int) -> acb_mat:
        """S^_j in balls at the working precision: from the Laurent symbol B_j at zeta_n^j, O(1) per entry, where
        the sector family gives the block (S^_j = B_j(zeta_n^j) exactly); else the exact block's balls."""
        family = self._sector_family()
        if family is None or (j % self.n == 0 and self.matrix.has_center):
            return self.exact_block(j).ball_matrix()
        return family.symbol_at(self.n, j).ball_at(self.n, j)

    def _sector_family(self) -> SectorFamily | None:
        if self._family is None:
            self._family = (sector_family(self.matrix),)
        return self._family[0]

    def family(self) -> SymbolSpectrum | None:
        """The exact factorisation of the sector symbol B(omega), S^_j = B(zeta_n^j) at every j != 0 that does not
        ``depart``, when the sector weights outside circulant parts are rational; shared by every valence with the
        same sector rows."""
        family = self._sector_family()
        return None if family is None else symbol_spectrum(family.symbol)

    def family_at(self, j: int) -> SymbolSpectrum | None:
        """The exact factorisation of a symbol B_j with S^_j = B_j(zeta_n^j): ``family``'s, or at a frequency where a
        circulant part departs from it, that of the symbol with the rule's transform there
        (rigsub.subdivision.fourier.SectorFamily.symbol_at); each factorised once per process and shared by every
        valence with the same symbol. None for block 0 of a matrix with a centre (its row and column are not B's)."""
        family = self._sector_family()
        if family is None or (j % self.n == 0 and self.matrix.has_center):
            return None
        return symbol_spectrum(family.symbol_at(self.n, j))

    def label_of(self, point: Point) -> Label:
        """The canonical label of a point given in chart-0 coordinates."""
        return self.matrix.charts.canonical(0, point[0], point[1])

    def exact_control(
        self, vector: Sequence[Exact], point: Point, beyond: Mapping[Point, Exact] | None = None
    ) -> Exact:
        """The control point at a chart-0 point from an exact eigenvector of block 1: zeta_n^s v^_p, exactly
        (``beyond``: its entries at sector-0 points outside the neighbourhood, rigsub.subdivision.extension)."""
        label = self.label_of(point)
        if label == CENTER:
            return fmpq(0)
        s, x, y = label
        position = (x, y)
        entry = beyond[position] if beyond and position in beyond else vector[self.matrix.sector_labels.index(position)]
        return simplify(entry * CyclotomicField.of(self.n).zeta(s)) if s else entry

    def control_net(
        self, vector: Sequence[acb], points: Iterable[Point], beyond: Mapping[Point, acb] | None = None
    ) -> dict[Point, acb]:
        """omega^s times the block-1 entry of the label's sector-0 copy (umlauf2000 (3.1)); 0 at the centre.
        ``beyond`` holds the entries at sector-0 points outside the neighbourhood (rigsub.subdivision.extension)."""
        position = {p: i for i, p in enumerate(self.matrix.sector_labels)}
        omega = acb(fmpq(2, self.n)).exp_pi_i()
        out: dict[Point, acb] = {}
        for point in points:
            label = self.label_of(point)
            if label == CENTER:
                out[point] = acb(0)
            else:
                s, x, y = label
                entry = vector[position[(x, y)]] if (x, y) in position or not beyond else beyond[(x, y)]
                out[point] = entry * omega**s
        return out


__all__ = ["Point", "RotationSymmetry"]
