"""The checker's exact Fourier blocks: each entry, summed with one reduction (Num.monomial_sum), equals the sum of
its terms w zeta_n^(j s) reduced after every operation, for every shipped scheme; and monomial_sum against hand
values."""

from __future__ import annotations

import pytest
from flint import fmpq, fmpq_poly

from rigsub import certify
from rigsub.check.neighbourhood import Neighbourhood
from rigsub.check.numbers import ZERO, Num
from rigsub.check.rotation import RotationBlocks
from rigsub.kernel.model import read_certificate


@pytest.mark.parametrize("name", ["loop", "catmull-clark", "doo-sabin", "midpoint"])
@pytest.mark.parametrize("n", [3, 5, 8])
def test_exact_blocks_are_the_term_by_term_sums(name: str, n: int) -> None:
    certificate = read_certificate(certify(name, n).certificate)  # type: ignore[arg-type]
    space = Neighbourhood(certificate.scheme.definition)
    blocks = RotationBlocks(space.rows(), n, space.sector_order())
    for j in range(n // 2 + 1):
        exact, offset, size = blocks.exact(j), blocks.offset(j), blocks.size(j)
        for r in range(offset, size):
            reference = [ZERO] * size
            for q, s, w in blocks.terms[r - offset]:
                reference[q + offset] = reference[q + offset] + w * Num.zeta(n, j * s)
            if offset:
                reference[0] = blocks.to_centre[r - offset]
            assert all(a == b for a, b in zip(exact[r], reference, strict=True)), (j, r)


def test_monomial_sum_hand_values() -> None:
    # zeta_4 = i: 1 + i^2 = 0; 2 i^3 + i = -i; (1/2)(zeta_3 + zeta_3^2) = -1/2
    assert Num.monomial_sum([(Num.rational(1), 0), (Num.rational(1), 2)], 4).is_zero()
    assert Num.monomial_sum([(Num.rational(2), 3), (Num.rational(1), 1)], 4) == Num(4, fmpq_poly([0, -1]))
    half = Num.rational(fmpq(1, 2))
    assert Num.monomial_sum([(half, 1), (half, 2)], 3) == Num.rational(fmpq(-1, 2))
    # a weight in Q(zeta_3) times zeta_6: lifted to Q(zeta_6); zeta_3 * zeta_6 = zeta_6^3 = -1
    assert Num.monomial_sum([(Num.zeta(3), 1)], 6) == Num.rational(-1)
    assert Num.monomial_sum([], 5).is_zero()
    assert Num.monomial_sum([(Num.rational(3), -1)], 5) == Num.zeta(5, 4) * Num.rational(3)
