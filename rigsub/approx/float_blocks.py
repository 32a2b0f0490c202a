"""The Fourier blocks of a subdivision matrix in float64 (for baselines and starting guesses only)."""

from __future__ import annotations

import cmath

import numpy as np
from flint import fmpq

from rigsub.exact.cyclotomic import Exact, exact_ball
from rigsub.kernel.balls import precision
from rigsub.subdivision.lattice import CENTER
from rigsub.subdivision.matrix import SubdivisionMatrix


def _float(x: Exact) -> float:
    if isinstance(x, fmpq):
        return float(x)
    with precision(64):
        return float(exact_ball(x).real.mid())


class FloatSectors:
    """The sector couplings S[(0,p),(k,q)] of one matrix as a float array (n, m, m), plus the centre couplings."""

    def __init__(self, matrix: SubdivisionMatrix) -> None:
        n = matrix.valence
        m = len(matrix.sector_labels)
        position = {p: i for i, p in enumerate(matrix.sector_labels)}
        self.matrix = matrix
        self.by_sector = np.zeros((n, m, m))
        self.to_centre = np.zeros(m)
        for i, row in enumerate(matrix.sector_rows):
            for label, w in row.items():
                if label == CENTER:
                    self.to_centre[i] = _float(w)
                else:
                    self.by_sector[label[0], i, position[(label[1], label[2])]] += _float(w)
        self.centre_row = np.zeros(m + 1)
        if matrix.centre_row is not None:
            for label, w in matrix.centre_row.items():
                k = 0 if label == CENTER else 1 + position[(label[1], label[2])]
                self.centre_row[k] += _float(w)

    def block(self, j: int) -> np.ndarray:
        """Block j in float64 (numpy), the centre as first row and column of block 0: a hint for starting guesses and
        baselines only, never a decision."""
        n = self.matrix.valence
        phases = np.array([cmath.exp(2j * cmath.pi * j * k / n) for k in range(n)])
        block = np.tensordot(phases, self.by_sector, axes=1)
        if j % n or not self.matrix.has_center:
            return block
        m = block.shape[0]
        full = np.zeros((m + 1, m + 1), dtype=complex)
        full[1:, 1:] = block
        full[1:, 0] = self.to_centre
        full[0, :] = self.centre_row
        return full


def float_block(matrix: SubdivisionMatrix, j: int) -> np.ndarray:
    """Block j as a complex128 array (block 0 carries the centre first, like the exact blocks), from the entries of
    the sector rows alone: O(entries) work, not the O(n) sector array of FloatSectors; a circulant part's couplings
    from its rule's rational transform, not its n weights."""
    n = matrix.valence
    m = len(matrix.sector_labels)
    position = {p: i for i, p in enumerate(matrix.sector_labels)}
    centre = j % n == 0 and matrix.has_center
    shift = 1 if centre else 0
    block = np.zeros((m + shift, m + shift), dtype=complex)
    circulant = {(p, q) for p, q, _ in matrix.circulant}
    for p, q, rule in matrix.circulant:
        block[p + shift, q + shift] += float(rule.transform(n, j))
    for i, row in enumerate(matrix.sector_rows):
        for label, w in row.items():
            if label == CENTER:
                if centre:
                    block[i + 1, 0] = _float(w)
                continue
            q = position[(label[1], label[2])]
            if (i, q) not in circulant:
                phase = cmath.exp(2j * cmath.pi * (j * label[0] % n) / n)
                block[i + shift, shift + q] += _float(w) * phase
    if centre and matrix.centre_row is not None:
        for label, w in matrix.centre_row.items():
            block[0, 0 if label == CENTER else 1 + position[(label[1], label[2])]] += _float(w)
    return block


def float_blocks(matrix: SubdivisionMatrix) -> list[np.ndarray]:
    """Blocks j = 0..floor(n/2) as complex128 arrays."""
    sectors = FloatSectors(matrix)
    return [sectors.block(j) for j in range(matrix.valence // 2 + 1)]


def float_hint_index(matrix: SubdivisionMatrix, j: int, value: complex) -> int:
    """The coordinate of largest modulus of a float eigenvector of block j for the eigenvalue nearest ``value`` (a
    hint: any choice is then proved or rejected)."""
    block = float_block(matrix, j)
    values, vectors = np.linalg.eig(block)
    k = int(np.argmin(np.abs(values - value)))
    return int(np.argmax(np.abs(vectors[:, k])))
