"""Exact arithmetic in Q(zeta_N) against mpmath and exact identities."""

from __future__ import annotations

import random

import mpmath
from flint import acb, fmpq
from hypothesis import given, settings
from hypothesis import strategies as st

from rigsub.exact.cyclotomic import HORNER_IN_ARB_BELOW, Cyclo, CyclotomicField, real_sign, simplify
from rigsub.kernel.balls import precision
from tests.conftest import cos2pi


def contains_mp(ball, value) -> bool:
    re = mpmath.mpf(ball.real.mid().str(60, radius=False))
    im = mpmath.mpf(ball.imag.mid().str(60, radius=False))
    rad = mpmath.mpf(ball.real.rad().str(5, radius=False)) + mpmath.mpf(ball.imag.rad().str(5, radius=False))
    return abs(mpmath.mpc(re, im) - value) <= rad + mpmath.mpf(10) ** -55


def test_cosines_match_mpmath() -> None:
    with precision(200):
        for n in (3, 5, 7, 12, 60, 97):
            field = CyclotomicField.of(n)
            for k in range(n):
                ball = field.cos2pi(k).ball()
                assert contains_mp(ball, cos2pi(k, n))
                assert ball.real.rad() < 1e-50


def test_cosines_that_are_rational_simplify() -> None:
    assert simplify(CyclotomicField.of(6).cos2pi(1)) == fmpq(1, 2)
    assert simplify(CyclotomicField.of(4).cos2pi(1)) == 0
    assert simplify(CyclotomicField.of(3).cos2pi(1)) == fmpq(-1, 2)
    assert simplify(CyclotomicField.of(7).cos2pi(1)).__class__.__name__ == "Cyclo"


def test_sum_of_roots_of_unity_is_zero() -> None:
    for n in (5, 8, 30):
        field = CyclotomicField.of(n)
        total = field.zeta(0)
        for k in range(1, n):
            total = total + field.zeta(k)
        assert total.is_zero()


def test_conjugation_and_realness() -> None:
    field = CyclotomicField.of(9)
    z = field.zeta(2)
    assert (z * z.conjugate()) == 1
    assert field.cos2pi(4).is_real()
    assert not z.is_real()


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(min_value=3, max_value=40),
    coeffs=st.lists(st.tuples(st.integers(-5, 5), st.integers(1, 7)), min_size=1, max_size=5),
)
def test_inverse_and_ball_evaluation(n: int, coeffs: list[tuple[int, int]]) -> None:
    field = CyclotomicField.of(n)
    x = field.from_exponents({3 * k: fmpq(a, b) for k, (a, b) in enumerate(coeffs)})
    reference = sum(mpmath.mpf(a) / b * mpmath.expjpi(mpmath.mpf(2 * 3 * k) / n) for k, (a, b) in enumerate(coeffs))
    with precision(200):
        assert contains_mp(x.ball(), reference)
    if not x.is_zero():
        assert (x * x.inverse()) == 1
        assert x.is_zero() == (abs(reference) < mpmath.mpf(10) ** -50)


def test_real_sign_decides_tiny_differences() -> None:
    field = CyclotomicField.of(7)
    c = field.cos2pi(1)
    # cos(2 pi/7) is a root of 8x^3 + 4x^2 - 4x - 1: the value vanishes exactly, a nearby rational does not
    assert (8 * c * c * c + 4 * c * c - 4 * c - 1).is_zero()
    gap = c - fmpq(623489801858733, 10**15)
    assert real_sign(gap) == (1 if cos2pi(1, 7) > mpmath.mpf("0.623489801858733") else -1)


def test_ball_by_arb_is_the_horner_loop_bit_for_bit() -> None:
    """Below HORNER_IN_ARB_BELOW bits Cyclo.ball evaluates in Arb; its enclosure is the Horner loop's, midpoint and
    radius bit for bit (certificates stay reproducible), and it contains the value mpmath computes."""
    rng = random.Random(3)
    for order in (5, 12, 97, 1000):
        field = CyclotomicField.of(order)
        for _ in range(4):
            terms = {rng.randrange(order): fmpq(rng.randint(-9, 9), rng.randint(1, 9)) for _ in range(4)}
            x = field.from_exponents(terms)
            coeffs = x.poly.coeffs()
            for bits in (64, 128, 160, 512, HORNER_IN_ARB_BELOW - 1):
                with precision(bits):
                    loop = acb(0)
                    for c in reversed(coeffs):
                        loop = loop * field.zeta_ball() + acb(c)
                    fresh = Cyclo(field, x.poly).ball()
                    for a, b in ((fresh.real, loop.real), (fresh.imag, loop.imag)):
                        assert a.mid() == b.mid() and a.rad() == b.rad()
            with mpmath.workdps(60):
                reference = sum(
                    mpmath.mpf(int(c.p)) / int(c.q) * mpmath.expjpi(mpmath.mpf(2 * e) / order) for e, c in terms.items()
                )
                with precision(200):
                    assert contains_mp(Cyclo(field, x.poly).ball(), reference)
