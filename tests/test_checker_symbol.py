"""The checker's symbol route (rigsub.check.symbol, Root.of_laurent): eigenvalues of 1 x 1 diagonal blocks as Laurent
polynomials in omega = zeta_n^j, and rational eigenvalues of larger diagonal blocks proved once for every omega.
References: mpmath closed forms and the producer's exact blocks; forgeries of the hints the certificate gives."""

from __future__ import annotations

import mpmath
import pytest
from flint import acb, fmpq

from rigsub.check.algebra import charpoly, evaluate
from rigsub.check.eigen import Root, isolated
from rigsub.check.numbers import Num
from rigsub.check.symbol import SharedEigenvalues
from rigsub.check.verify import _Checker
from rigsub.kernel.balls import precision
from rigsub.kernel.model import read_certificate
from tests.conftest import contains_exact
from tests.forging import accepted, genuine, rejected

LOOP_LAMBDA = ((-1, fmpq(1, 8)), (0, fmpq(3, 8)), (1, fmpq(1, 8)))
"""Loop's block-j eigenvalue 3/8 + cos(2 pi j/n)/4 as a Laurent polynomial in omega (umlauf2000 (5.1))."""


@pytest.mark.parametrize(("n", "j"), [(5, 1), (7, 3), (12, 5), (97, 40)])
def test_a_symmetric_laurent_root_is_real_and_exact(n: int, j: int) -> None:
    with precision(128):
        root = Root.of_laurent(LOOP_LAMBDA, n, j)
        assert root.ball.imag.is_zero() and root.is_real_laurent()
        mpmath.mp.dps = 50
        reference = mpmath.mpf(3) / 8 + mpmath.cos(2 * mpmath.pi * j / n) / 4
        assert abs(mpmath.mpf(root.ball.real.mid().str(50, radius=False)) - reference) < mpmath.mpf(10) ** -35
        direct = Num.rational(fmpq(3, 8)) + Num.rational(fmpq(1, 8)) * (Num.zeta(n, j) + Num.zeta(n, -j))
        assert root.value == direct and direct.is_real()
        assert root.value is not None and root.value.ball().overlaps(root.ball)


def test_a_laurent_root_that_is_not_symmetric_is_complex() -> None:
    with precision(128):
        root = Root.of_laurent(((1, fmpq(1, 2)),), 8, 1)  # zeta_8 / 2
        assert not root.is_real_laurent()
        assert root.ball.overlaps(acb(fmpq(1, 2)) * acb(fmpq(1, 4)).exp_pi_i())
        assert root.value is not None and not root.value.is_real()


def test_constant_laurent_roots_are_rationals_at_once() -> None:
    root = Root.of_laurent(((0, fmpq(1, 16)),), 9, 2)
    assert root._value is not None and root.value == Num.rational(fmpq(1, 16))
    zero = Root.of_laurent((), 9, 2)
    assert zero.value is not None and zero.value.is_zero()


def test_shared_rational_eigenvalues_match_the_exact_blocks() -> None:
    """Every rational x proved an eigenvalue of a larger diagonal block for all omega is a root of that diagonal
    block's exact characteristic polynomial (the checker's own Num arithmetic, no symbol) at several n and j; a
    rational that is not one at some (n, j) is never proved."""
    name = "catmull-clark"  # the shipped scheme whose blocks j != 0 have diagonal blocks larger than 1 x 1
    checkers = {n: _Checker(read_certificate(genuine(name, n)), n) for n in (5, 6, 9)}  # rational weights: Q(zeta_n)
    symbol = checkers[5].blocks.symbol()
    assert symbol is not None
    shared = SharedEigenvalues(symbol)
    parts = [part for part in checkers[5].parts[1] if len(part) > 1]
    candidates = [fmpq(1, 2**k) for k in range(1, 8)] + [fmpq(1, 3), fmpq(0), fmpq(1, 63)]
    proved = refused = 0
    for part in parts:
        for x in candidates:
            roots = [
                evaluate(charpoly(checker.blocks.exact(j, part, part)), Num.rational(x)).is_zero()
                for n, checker in checkers.items()
                for j in range(1, n // 2 + 1)
            ]
            if shared.everywhere(part, x):
                proved += 1
                assert all(roots), (name, part, x)
            else:
                refused += 1
    assert refused >= 1 and proved >= 1  # 1/64 lies in a 3 x 3 diagonal block of Catmull-Clark's blocks j != 0


def test_the_quadratic_formula_isolates_or_defers() -> None:
    with precision(128):
        from flint import acb_poly

        pair = isolated(acb_poly([2, -3, 1]))  # (z - 1)(z - 2)
        assert len(pair) == 2 and any(contains_exact(b, 1) for b in pair) and any(contains_exact(b, 2) for b in pair)
        with pytest.raises(ValueError):
            isolated(acb_poly([1, -2, 1]))  # (z - 1)^2: not isolated


def test_a_rational_hint_inside_an_irrational_roots_ball_is_not_taken_for_its_value() -> None:
    """A forger records the midpoint of an irrational eigenvalue's ball as its exact value: the hint is a rational
    inside the checker's ball, but not an eigenvalue for every omega, so it is compared exactly and rejected."""
    data = genuine("catmull-clark", 7)
    accepted(genuine("catmull-clark", 7), "certified")
    entries = data["spectrum"]["blocks"][2]["eigenvalues"]
    k = next(i for i, e in enumerate(entries) if e["exact"] is None)
    man, exp = entries[k]["value"]["re"]["mid"].split("*2^")
    mid = fmpq(int(man)) * fmpq(2) ** int(exp) if int(exp) >= 0 else fmpq(int(man), 2 ** (-int(exp)))
    entries[k]["exact"] = str(mid)
    rejected(data, "spectrum.blocks[2].eigenvalues", "exact")


def test_a_recorded_exact_point_that_is_not_the_eigenvalue_is_rejected() -> None:
    """1/64 of a 3 x 3 diagonal block of Catmull-Clark recorded as the point 1/63: no eigenvalue in it."""
    data = genuine("catmull-clark", 7)
    entries = data["spectrum"]["blocks"][2]["eigenvalues"]
    k = next(i for i, e in enumerate(entries) if e["exact"] == "1/64")
    entries[k]["exact"] = "1/63"
    rejected(data, "spectrum.blocks[2].eigenvalues")
