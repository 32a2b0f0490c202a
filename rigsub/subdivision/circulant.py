"""An n-gon rule in frequency form: weights w_m on the points (m, p) of every sector that are a cosine series in m,
with rational coefficients independent of the valence, and their exact discrete Fourier transform in O(d).

The weights are w_m = fixed [m = 0] + (1/n) (c_0 + sum_{k=1..d} c_k 2 cos(2 pi k m / n)) (m mod n). Since
sum_m zeta_n^(jm) = n [j = 0 mod n], their transform is

    hat w_j = sum_m w_m zeta_n^(jm) = fixed + c_0 [j = 0] + sum_{k=1..d} c_k ([j = k] + [j = -k])   (mod n),

a rational number: ``fixed`` at every j but the frequencies 0, +-1, ..., +-d (umlauf2000 §3: the Fourier block
S^_j holds hat w_j where the row couples sector 0 to every sector). Doo–Sabin's n-gon rule is fixed = mu,
c_0 = 1 - mu, c_1 = lambda - mu: eigenvalues 1 (j = 0), lambda (j = +-1) and mu elsewhere (umlauf2005 §2, the
Fourier analysis of symmetric rules).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from flint import fmpq

from rigsub.exact.cyclotomic import CyclotomicField, Exact, simplify
from rigsub.kernel.errors import SchemeError
from rigsub.kernel.limits import MAX_COSINES
from rigsub.subdivision.lattice import Label


@dataclass(frozen=True)
class CirculantRule:
    """w_m = fixed [m = 0] + (1/n) (cosines[0] + sum_{k>=1} cosines[k] 2 cos(2 pi k m / n)), exactly, at every n."""

    fixed: fmpq
    cosines: tuple[fmpq, ...]

    def __post_init__(self) -> None:
        if not 1 <= len(self.cosines) <= MAX_COSINES:
            raise SchemeError(f"an n-gon rule in frequency form has 1 to {MAX_COSINES} cosine coefficients")

    @staticmethod
    def from_eigenvalues(generic: fmpq, eigenvalues: Mapping[int, fmpq]) -> CirculantRule:
        """The rule whose transform is ``eigenvalues[k]`` at j = +-k (k = 0..d) and ``generic`` at every other j, at
        every valence n > 2d (where the frequencies 0, +-1, ..., +-d are distinct modulo n)."""
        top = max(eigenvalues, default=0)
        if min(eigenvalues, default=0) < 0:
            raise SchemeError("n-gon eigenvalues are given at frequencies k >= 0")
        cosines = tuple(fmpq(eigenvalues.get(k, generic)) - generic for k in range(top + 1))
        return CirculantRule(fmpq(generic), cosines)

    @property
    def degree(self) -> int:
        """d: the highest frequency of the cosine series."""
        return len(self.cosines) - 1

    def transform(self, n: int, j: int) -> fmpq:
        """hat w_j = sum_m w_m zeta_n^(jm), exactly: frequency k of the series meets j when k = +-j modulo n."""
        j %= n
        total = self.fixed + (self.cosines[0] if j == 0 else 0)
        for k in range(1, len(self.cosines)):
            hits = (k % n == j) + ((-k) % n == j)
            if hits:
                total += hits * self.cosines[k]
        return total

    def weights(self, n: int) -> tuple[Exact, ...]:
        """w_0, ..., w_(n-1) exactly in Q(zeta_n) (rational where they are): 2 cos(2 pi k m/n) = zeta^km + zeta^-km."""
        field = CyclotomicField.of(n)
        out: list[Exact] = []
        for m in range(n):
            terms: dict[int, fmpq] = {0: self.cosines[0] / n + (self.fixed if m == 0 else 0)}
            for k in range(1, len(self.cosines)):
                c = self.cosines[k] / n
                for e in ((k * m) % n, (-k * m) % n):
                    terms[e] = terms.get(e, fmpq(0)) + c
            out.append(simplify(field.from_exponents(terms)))
        return tuple(out)


@dataclass(frozen=True)
class Circulant:
    """Part of the stated row of the sector-0 point ``point``: weight w_m of ``rule`` at the point (m, *at) of every
    sector m (the stated row itself lists no weight at those points)."""

    point: Label
    at: tuple[int, int]
    rule: CirculantRule

    def entries(self, n: int) -> dict[Label, Exact]:
        """The dense weights {(m, *at): w_m} at valence n (zero weights left out)."""
        x, y = self.at
        return {(m, x, y): w for m, w in enumerate(self.rule.weights(n)) if w != 0}


__all__ = ["Circulant", "CirculantRule"]
