"""The Fourier blocks of a subdivision matrix in float64 (for baselines and starting guesses only)."""

from __future__ import annotations

import cmath

import numpy as np

from rigsub.core.balls import precision
from rigsub.core.cyclotomic import exact_ball
from rigsub.subdivision.lattice import CENTER
from rigsub.subdivision.matrix import SubdivisionMatrix


def _float(x: object) -> float:
    with precision(64):
        return float(exact_ball(x).real.mid())  # type: ignore[arg-type]


def float_blocks(matrix: SubdivisionMatrix) -> list[np.ndarray]:
    """Blocks j = 0..floor(n/2) as complex128 arrays (block 0 carries the centre first, like the exact blocks)."""
    n = matrix.valence
    m = len(matrix.sector_labels)
    position = {p: i for i, p in enumerate(matrix.sector_labels)}
    by_sector = np.zeros((n, m, m))
    centre_col = np.zeros(m)
    for i, (x, y) in enumerate(matrix.sector_labels):
        for col, w in matrix.rows[matrix.index[(0, x, y)]].items():
            label = matrix.labels[col]
            if label == CENTER:
                centre_col[i] = _float(w)
            else:
                by_sector[label[0], i, position[(label[1], label[2])]] += _float(w)
    blocks = []
    for j in range(n // 2 + 1):
        phases = np.array([cmath.exp(2j * cmath.pi * j * k / n) for k in range(n)])
        block = np.tensordot(phases, by_sector, axes=1)
        if j == 0 and matrix.has_center:
            full = np.zeros((m + 1, m + 1), dtype=complex)
            c = matrix.index[CENTER]
            full[1:, 1:] = block
            full[1:, 0] = centre_col
            for col, w in matrix.rows[c].items():
                label = matrix.labels[col]
                if label == CENTER:
                    full[0, 0] += _float(w)
                else:
                    full[0, 1 + position[(label[1], label[2])]] += _float(w)
            block = full
        blocks.append(block)
    return blocks
