"""The float64 Fourier blocks (starting guesses and benchmark baselines only) against the exact blocks."""

from __future__ import annotations

import numpy as np
import pytest

from rigsub import fourier_blocks
from rigsub.approx.float_blocks import FloatSectors, float_block
from rigsub.exact.cyclotomic import exact_ball
from rigsub.kernel.balls import precision
from rigsub.schemes import get_scheme
from rigsub.subdivision.matrix import build_subdivision_matrix


@pytest.mark.parametrize("name", ["loop", "catmull-clark", "doo-sabin", "midpoint"])
@pytest.mark.parametrize("n", [3, 5, 8])
def test_float_blocks_are_the_exact_blocks_rounded(name: str, n: int) -> None:
    matrix = build_subdivision_matrix(get_scheme(name).rules(n))
    sectors = FloatSectors(matrix)
    for j, exact in fourier_blocks(name, n).items():
        with precision(64):
            reference = np.array(
                [[complex(exact_ball(exact.entry(r, c)).mid()) for c in range(exact.size)] for r in range(exact.size)]
            )
        assert np.abs(float_block(matrix, j) - reference).max() < 1e-13, j
        assert np.abs(sectors.block(j) - reference).max() < 1e-13, j
    assert np.abs(float_block(matrix, n) - float_block(matrix, 0)).max() == 0  # j is taken mod n
