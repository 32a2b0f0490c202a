"""The float64 baseline every benchmark ratio is measured against: a program that forms the Fourier blocks of a
scheme's subdivision matrix from its sector symbol and calls ``numpy.linalg.eig`` on each, block by block.

What the float program is given before the clock starts (what it would hard-code): the coefficient matrices C_e of
the symbol B(omega) = sum_e C_e omega^e (sector stencils, one per scheme) and, per valence, block 0 with the
centre's row and column. Timed: forming B(zeta_n^j) for j = 1..n/2 (one complex matrix sum per block) and one
``numpy.linalg.eig`` per block j = 0..n/2 — no validation, no multiplicities, no decisions. Schemes whose sector
weights are irrational (Doo-Sabin) get every block precomputed, so only the eig calls are timed.
"""

from __future__ import annotations

import cmath
import time
from collections.abc import Iterable

import numpy as np

from rigsub.approx.float_blocks import FloatSectors
from rigsub.schemes import get_scheme
from rigsub.subdivision.fourier import sector_symbol
from rigsub.subdivision.matrix import build_subdivision_matrix


class FloatProgram:
    """The float64 spectra of one scheme's blocks over a list of valences (see the module docstring)."""

    def __init__(self, scheme: str, valences: Iterable[int]) -> None:
        self.valences = list(valences)
        self.block0: dict[int, np.ndarray] = {}
        self.blocks: dict[int, list[np.ndarray]] = {}
        self.coefficients: list[tuple[int, np.ndarray]] | None = None
        rules = get_scheme(scheme)
        for n in self.valences:
            matrix = build_subdivision_matrix(rules.rules(n))
            sectors = FloatSectors(matrix)
            self.block0[n] = sectors.block(0)
            symbol = sector_symbol(matrix)
            if symbol is None:
                self.blocks[n] = [sectors.block(j) for j in range(1, n // 2 + 1)]
            elif self.coefficients is None:
                by_exponent: dict[int, np.ndarray] = {}
                for (i, k), terms in symbol.entries:
                    for e, c in terms:
                        by_exponent.setdefault(e, np.zeros((symbol.size, symbol.size)))[i, k] = float(c)
                self.coefficients = sorted(by_exponent.items())

    def run_batched(self) -> int:
        """The same eigenvalues with one stacked ``numpy.linalg.eig`` call per valence (blocks formed by one
        tensor contraction): the float limit of this work in numpy."""
        count = 0
        for n in self.valences:
            np.linalg.eig(self.block0[n])
            if n in self.blocks:
                stack = np.array(self.blocks[n])
            else:
                assert self.coefficients is not None
                exponents = np.array([e for e, _ in self.coefficients])
                tensor = np.array([c for _, c in self.coefficients])
                phases = np.exp(2j * np.pi * np.outer(np.arange(1, n // 2 + 1), exponents) / n)
                stack = np.einsum("je,eab->jab", phases, tensor)
            if len(stack):
                np.linalg.eig(stack)
            count += 1 + len(stack)
        return count

    def run(self) -> int:
        """Every block's float eigenvalues (returns the number of blocks solved)."""
        count = 0
        for n in self.valences:
            np.linalg.eig(self.block0[n])
            count += 1
            if n in self.blocks:
                for block in self.blocks[n]:
                    np.linalg.eig(block)
                count += len(self.blocks[n])
                continue
            assert self.coefficients is not None
            for j in range(1, n // 2 + 1):
                np.linalg.eig(sum(c * cmath.exp(2j * cmath.pi * j * e / n) for e, c in self.coefficients))
                count += 1
        return count

    def seconds(self, batched: bool = False) -> float:
        """The CPU time of one run (``run_batched`` with ``batched``), in seconds."""
        start = time.process_time()
        if batched:
            self.run_batched()
        else:
            self.run()
        return time.process_time() - start
