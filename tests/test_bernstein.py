"""Bernstein–Bézier layer against exact rational evaluation (conversion, derivatives, products, de Casteljau)."""

from __future__ import annotations

from math import factorial

from flint import arb, fmpq
from hypothesis import given, settings
from hypothesis import strategies as st

from rigsub.exact.bernstein import BezierCurve, TensorBezier, TriBezier, tri_indices
from rigsub.kernel.balls import precision

rationals = st.builds(fmpq, st.integers(-20, 20), st.integers(1, 9))
points = st.tuples(st.integers(0, 12), st.integers(0, 12)).filter(lambda p: p[0] + p[1] <= 12)


def direct_tri(coeffs, degree, t):
    """sum b_ijk d!/(i!j!k!) t0^i t1^j t2^k, straight from the definition."""
    total = fmpq(0)
    for b, (i, j, k) in zip(coeffs, tri_indices(degree), strict=True):
        total += (
            b * fmpq(factorial(degree), factorial(i) * factorial(j) * factorial(k)) * t[0] ** i * t[1] ** j * t[2] ** k
        )
    return total


def bary(p):
    a, b = fmpq(p[0], 12), fmpq(p[1], 12)
    return (1 - a - b, a, b)


@settings(max_examples=40, deadline=None)
@given(degree=st.integers(1, 5), data=st.data())
def test_triangle_evaluation_split_product_derivative(degree: int, data: st.DataObject) -> None:
    n = len(tri_indices(degree))
    coeffs = data.draw(st.lists(rationals, min_size=n, max_size=n))
    other = data.draw(st.lists(rationals, min_size=len(tri_indices(2)), max_size=len(tri_indices(2))))
    poly, q = TriBezier(degree, coeffs), TriBezier(2, other)
    t = bary(data.draw(points))
    assert poly.evaluate(t) == direct_tri(coeffs, degree, t)
    assert (poly * q).evaluate(t) == poly.evaluate(t) * q.evaluate(t)
    # children of the 4-split agree with the parent at corresponding points
    h = fmpq(1, 2)
    s = bary(data.draw(points))
    children = poly.split4()
    corners = [
        ((1, 0, 0), (h, h, 0), (h, 0, h)),
        ((h, h, 0), (0, 1, 0), (0, h, h)),
        ((h, 0, h), (0, h, h), (0, 0, 1)),
        ((h, h, 0), (0, h, h), (h, 0, h)),
    ]
    for child, (q0, q1, q2) in zip(children, corners, strict=True):
        mapped = tuple(s[0] * q0[m] + s[1] * q1[m] + s[2] * q2[m] for m in range(3))
        assert child.evaluate(s) == poly.evaluate(mapped)
    # derivative along t1 - t0: difference quotient of a polynomial is exact via a symbolic shift
    direction = (fmpq(-1), fmpq(1), fmpq(0))
    eps = fmpq(1, 1000)
    shifted = (t[0] - eps, t[1] + eps, t[2])
    numeric = (poly.evaluate(shifted) - poly.evaluate(t)) / eps
    exact = poly.derivative(direction).evaluate(t)
    assert abs(numeric - exact) <= 200 * eps * max(1, max(abs(c) for c in coeffs)) * 10**degree


@settings(max_examples=30, deadline=None)
@given(du=st.integers(1, 3), dv=st.integers(1, 3), data=st.data())
def test_tensor_and_curves(du: int, dv: int, data: st.DataObject) -> None:
    rows = [data.draw(st.lists(rationals, min_size=dv + 1, max_size=dv + 1)) for _ in range(du + 1)]
    poly = TensorBezier(du, dv, rows)
    u, v = fmpq(data.draw(st.integers(0, 8)), 8), fmpq(data.draw(st.integers(0, 8)), 8)
    direct = sum(
        rows[i][j]
        * fmpq(factorial(du), factorial(i) * factorial(du - i))
        * u**i
        * (1 - u) ** (du - i)
        * fmpq(factorial(dv), factorial(j) * factorial(dv - j))
        * v**j
        * (1 - v) ** (dv - j)
        for i in range(du + 1)
        for j in range(dv + 1)
    )
    assert poly.evaluate(u, v) == direct
    assert (poly * poly).evaluate(u, v) == direct * direct
    ll, _, rh, lh = poly.split4()
    assert ll.evaluate(u, v) == poly.evaluate(u / 2, v / 2)
    assert rh.evaluate(u, v) == poly.evaluate((1 + u) / 2, (1 + v) / 2)
    assert lh.evaluate(u, v) == poly.evaluate(u / 2, (1 + v) / 2)
    eps = fmpq(1, 10**6)
    assert abs((poly.evaluate(u + eps, v) - direct) / eps - poly.derivative_u().evaluate(u, v)) < fmpq(1, 1000)
    assert abs((poly.evaluate(u, v + eps) - direct) / eps - poly.derivative_v().evaluate(u, v)) < fmpq(1, 1000)
    curve = poly.edge_u(0)
    left, right = curve.split(fmpq(1, 3))
    assert left.evaluate(u) == curve.evaluate(u / 3)
    assert right.evaluate(u) == curve.evaluate(fmpq(1, 3) + 2 * u / 3)


@settings(max_examples=20, deadline=None)
@given(degree=st.integers(1, 5), data=st.data())
def test_ball_coefficients_enclose_exact_results(degree: int, data: st.DataObject) -> None:
    n = len(tri_indices(degree))
    coeffs = data.draw(st.lists(rationals, min_size=n, max_size=n))
    exact = TriBezier(degree, coeffs)
    with precision(80):
        balls = TriBezier(degree, [arb(c) + arb(0, fmpq(1, 10**12)) for c in coeffs])
        square = balls * balls
        children = square.split4()
        for child, exact_child in zip(children, (exact * exact).split4(), strict=True):
            for ball, value in zip(child.coeffs, exact_child.coeffs, strict=True):
                assert ball.contains(value)


def test_bezier_curve_derivative_and_reverse() -> None:
    curve = BezierCurve(3, [fmpq(0), fmpq(1), fmpq(3), fmpq(2)])
    assert curve.reversed().evaluate(fmpq(1, 4)) == curve.evaluate(fmpq(3, 4))
    assert curve.derivative().evaluate(fmpq(0)) == 3
