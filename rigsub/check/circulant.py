"""The checker's n-gon rules in frequency form (a stated row's ``circulant``): their weights and, in O(1) per Fourier
block, their exact transform, derived here from the definition.

A circulant states n w_m = n fixed [m = 0] + sum_e a_e zeta_n^(em) with a_0 = cosines[0] and a_k = a_-k =
cosines[k] (2 cos(2 pi k m/n) = zeta^km + zeta^-km). The Fourier block S^_j sums w_m zeta_n^(jm) over the sectors m
(umlauf2000 §3), and sum_m zeta_n^((e + j) m) is n when e + j = 0 mod n, else 0: so the block's entry is
fixed + sum of a_e over the exponents e = -j mod n, a rational. The exponents are folded modulo n once per valence
(at most 2 MAX_COSINES of them); a block then reads one table entry.
"""

from __future__ import annotations

from flint import fmpq, fmpq_poly

from rigsub.check.lattice import Label
from rigsub.check.numbers import Num
from rigsub.check.report import CheckFailure
from rigsub.kernel.model import Circulant


class NgonRule:
    """One circulant part of a stated row at valence n: the row of ``row`` has weight w_m at (m, *at), every m."""

    def __init__(self, part: Circulant, n: int, row: Label, where: str) -> None:
        if not part.cosines:
            raise CheckFailure(f"{where}.cosines lists no coefficient")
        self.n = n
        self.row = row
        self.at = part.at
        self.fixed = part.fixed
        self.exponents: list[tuple[int, fmpq]] = [(0, part.cosines[0])]
        for k, c in enumerate(part.cosines[1:], 1):
            self.exponents += [(k, c), (-k, c)]
        self._folded: dict[int, fmpq] = {}
        for e, a in self.exponents:
            residue = (-e) % n
            self._folded[residue] = self._folded.get(residue, fmpq(0)) + a

    def labels(self) -> list[Label]:
        """The points (m, *at) of every sector m."""
        return [(m, *self.at) for m in range(self.n)]

    def entry(self, j: int) -> fmpq:
        """sum_m w_m zeta_n^(jm): the part's entry of Fourier block j, exactly."""
        return self.fixed + self._folded.get(j % self.n, fmpq(0))

    def departs(self, j: int) -> bool:
        """Whether block j's entry may differ from ``fixed``, its value at every frequency the series does not meet."""
        return self._folded.get(j % self.n, fmpq(0)) != 0

    def total(self) -> fmpq:
        """sum_m w_m (the entry of block 0), for the row's affine invariance."""
        return self.entry(0)

    def weight(self, m: int) -> Num:
        """w_m exactly in Q(zeta_n), from the exponents (not the transform)."""
        n = self.n
        coefficients = [fmpq(0)] * n
        for e, a in self.exponents:
            coefficients[(e * m) % n] += a / n
        if m % n == 0:
            coefficients[0] += self.fixed
        return Num(n, fmpq_poly(coefficients))


__all__ = ["NgonRule"]
