"""Polynomials over Q(zeta_N) and algebraic numbers: square-free decomposition, gcd, exact equality."""

from __future__ import annotations

import mpmath
from flint import fmpq
from hypothesis import given, settings
from hypothesis import strategies as st

from rigsub.exact.algebraic import AlgebraicNumber
from rigsub.exact.cyclotomic import CyclotomicField
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.balls import precision


@settings(max_examples=40, deadline=None)
@given(
    roots=st.lists(st.tuples(st.integers(-6, 6), st.integers(1, 5)), min_size=1, max_size=5),
    repeats=st.lists(st.integers(1, 3), min_size=5, max_size=5),
)
def test_squarefree_decomposition_recovers_multiplicities(roots: list[tuple[int, int]], repeats: list[int]) -> None:
    distinct = {fmpq(a, b) for a, b in roots}
    expected = {r: repeats[i % 5] for i, r in enumerate(sorted(distinct))}
    poly = FieldPoly([fmpq(1)])
    for r, m in expected.items():
        for _ in range(m):
            poly = poly * FieldPoly([-r, fmpq(1)])
    found: dict[fmpq, int] = {}
    for factor, m in poly.squarefree_decomposition():
        for root in AlgebraicNumber.roots_of(factor):
            assert root.exact is not None or factor.degree > 1
        for r in expected:
            if factor.evaluate(r) == 0:
                found[r] = m
    assert found == expected


def test_squarefree_over_cyclotomic_field() -> None:
    field = CyclotomicField.of(11)
    c1, c2 = field.cos2pi(1), field.cos2pi(2)
    poly = FieldPoly.from_roots([c1, c1, c1, c2, fmpq(1, 3)])
    parts = poly.squarefree_decomposition()
    assert sorted((f.degree, m) for f, m in parts) == [(1, 3), (2, 1)]


def test_algebraic_equality_and_squares() -> None:
    # lambda = root of z^2 - z - 1 (golden ratio); lambda^2 = lambda + 1 exactly
    golden = max(AlgebraicNumber.roots_of(FieldPoly([fmpq(-1), fmpq(-1), fmpq(1)])), key=lambda a: a.ball.real.mid())
    square = golden.squared()
    other = max(AlgebraicNumber.roots_of(FieldPoly([fmpq(-1), fmpq(-3), fmpq(1)])), key=lambda a: a.ball.real.mid())
    assert square.is_root_of(FieldPoly([fmpq(1), fmpq(-3), fmpq(1)]))
    assert not square.equals(other)
    with precision(200):
        ref = ((1 + mpmath.sqrt(5)) / 2) ** 2
        assert abs(square.refined().ball.real.mid().str(50, radius=False).__len__()) > 0
        assert abs(mpmath.mpf(square.refined().ball.real.mid().str(55, radius=False)) - ref) < mpmath.mpf(10) ** -50


def test_cyclotomic_gcd_finds_common_root() -> None:
    field = CyclotomicField.of(9)
    c = field.cos2pi(1)
    p = FieldPoly.from_roots([c, fmpq(2)])
    q = FieldPoly.from_roots([c, fmpq(5), fmpq(7)])
    g = p.gcd(q)
    assert g.degree == 1 and g.evaluate(c) == 0
