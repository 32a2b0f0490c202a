"""The checker's Jordan test of mu (check.conditions._defective): a ball lower bound on rank(B - x) proves a Jordan
block without exact elimination in Q(zeta_N) and never claims more rank than the exact matrix has; the exact rank
decides the rest."""

from __future__ import annotations

import random

from flint import acb, acb_mat, fmpq, fmpq_mat

from rigsub import certify, check
from rigsub.check.algebra import rank_at_least


def test_the_ball_rank_never_exceeds_the_exact_rank() -> None:
    """Random rational matrices of known exact rank (products of random factors, FLINT's exact rank as reference):
    the ball bound is at most the exact rank, and equals it for these well-separated pivots."""
    rng = random.Random(14)
    for _ in range(200):
        size, inner = rng.randint(2, 7), rng.randint(1, 7)
        left = fmpq_mat(size, inner, [fmpq(rng.randint(-9, 9), rng.randint(1, 9)) for _ in range(size * inner)])
        right = fmpq_mat(inner, size, [fmpq(rng.randint(-9, 9), rng.randint(1, 9)) for _ in range(inner * size)])
        product = left * right
        exact = product.rank()
        balls = acb_mat([[acb(product[i, j]) for j in range(size)] for i in range(size)])
        bound = rank_at_least(balls)
        assert bound == exact  # never above it (the pivots are nonzero), and not below for these entries


def test_singular_and_jordan_shapes() -> None:
    third = acb(fmpq(1, 3))
    assert rank_at_least(acb_mat([[third, 1], [1, 3]])) == 1  # det = 0 exactly, though 1/3 is not dyadic
    assert rank_at_least(acb_mat([[0, 1], [0, 0]])) == 1  # a Jordan block minus its eigenvalue
    assert rank_at_least(acb_mat([[0, 0], [0, 0]])) == 0


def test_doo_sabin_mu_has_a_jordan_block_and_the_checker_agrees() -> None:
    """Doo–Sabin's mu = 1/4 = lambda^2 is defective (a Jordan block: curvature diverges, p* = infinity); the checker
    re-derives it, now from the ball bound."""
    for n in (5, 6, 9):
        result = certify("doo-sabin", n)
        assert result.certificate is not None
        spectrum = result.certificate["spectrum"]
        assert spectrum["mu_defective"] is True and spectrum["curvature"] == "divergent"
        assert check(result.certificate).ok
