"""The exact subdivision matrices of boundary rules against hand-derived entries (BGZ §5.1, §5.2, (5.2))."""

from __future__ import annotations

from fractions import Fraction

import mpmath
import pytest
from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, exact_ball
from rigsub.kernel.balls import precision
from rigsub.kernel.errors import RigsubError, SchemeError
from rigsub.schemes.boundary import boundary_rules
from rigsub.subdivision.boundary.complex import CENTER, BoundaryComplex
from rigsub.subdivision.boundary.matrix import BoundaryMatrix, build_matrix, check_structure, spectral_projector
from rigsub.subdivision.symmetry.reflection import ReflectionSymmetry
from tests.conftest import contains_exact

KINDS = ["loop-boundary", "loop-corner", "catmull-clark-boundary", "catmull-clark-corner"]
Q = fmpq


def _value(x: object) -> mpmath.mpf:
    with precision(256):
        ball = exact_ball(x).real  # type: ignore[arg-type]
        assert ball.rad() < 1e-60
        return mpmath.mpf(ball.mid().str(60, radius=False))


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("k", range(1, 13))
def test_sizes_match_bgz_figures(kind: str, k: int) -> None:
    # BGZ Fig. 3: 3k + 3 points for Loop (N_2); Fig. 6 / §5.2 block sizes: 6k + 3 for Catmull–Clark
    m = build_matrix(boundary_rules(kind, k))
    assert m.size == (3 * k + 3 if kind.startswith("loop") else 6 * k + 3)
    parts = ReflectionSymmetry(m)
    assert parts.exact_block(0).size + parts.exact_block(1).size == m.size


def test_loop_k1_matrix_is_the_hand_derived_one() -> None:
    # k = 1: c, q0 = (0,1,0), q1 = (1,1,0); ring 2: (0,2,0), (0,1,1), (1,2,0).
    alpha, beta = Q(3, 17), Q(5, 11)
    m = build_matrix(boundary_rules("loop-boundary", 1, {"alpha": "3/17", "beta": "5/11"}))
    c, q0, q1, a, f, b = CENTER, (0, 1, 0), (1, 1, 0), (0, 2, 0), (0, 1, 1), (1, 2, 0)
    expected = {
        c: {c: 1 - 2 * alpha, q0: alpha, q1: alpha},
        q0: {c: 1 - beta, q0: beta},
        q1: {c: 1 - beta, q1: beta},
        a: {c: Q(1, 8), q0: Q(3, 4), a: Q(1, 8)},  # B-spline vertex rule at q0
        f: {q0: Q(3, 8), q1: Q(3, 8), c: Q(1, 8), f: Q(1, 8)},  # interior edge q0 q1
        b: {c: Q(1, 8), q1: Q(3, 4), b: Q(1, 8)},
    }
    assert set(m.labels) == set(expected)
    for row, entries in expected.items():
        for col in m.labels:
            assert m.entry(row, col) == entries.get(col, 0), (row, col)


@pytest.mark.parametrize("k", [2, 3, 5, 8])
def test_loop_blocks_a00_a11(k: int) -> None:
    # BGZ §5.1: A00 = [[1-2a, a, a], [1-b, b, 0], [1-b, 0, b]]; A11 tridiagonal (gamma, delta), first column 1-2d-g
    params = {"alpha": "1/7", "beta": "3/5", "gamma": "2/9", "delta": "1/11"}
    alpha, beta, gamma, delta = Q(1, 7), Q(3, 5), Q(2, 9), Q(1, 11)
    m = build_matrix(boundary_rules("loop-boundary", k, params))
    q0, qk = (0, 1, 0), (k, 1, 0)
    assert [m.entry(CENTER, x) for x in (CENTER, q0, qk)] == [1 - 2 * alpha, alpha, alpha]
    assert [m.entry(q0, x) for x in (CENTER, q0, qk)] == [1 - beta, beta, 0]
    assert [m.entry(qk, x) for x in (CENTER, q0, qk)] == [1 - beta, 0, beta]
    for lab in (CENTER, q0, qk):
        assert sum(1 for j in m.rows[m.index[lab]]) <= 3  # A00 has nothing to its right
    spoke = [q0] + [(s, 1, 0) for s in range(1, k)] + [qk]
    for i in range(1, k):
        row = spoke[i]
        assert m.entry(row, CENTER) == 1 - 2 * delta - gamma
        assert m.entry(row, row) == gamma
        assert m.entry(row, spoke[i - 1]) == delta and m.entry(row, spoke[i + 1]) == delta
        assert len(m.rows[m.index[row]]) == 4  # no column in ring 2
    for s in range(k):
        assert m.entry((s, 1, 1), (s, 1, 1)) == Q(1, 8)  # the 1/8 I_k block (face-opposite points)
    assert m.entry((0, 2, 0), (0, 2, 0)) == Q(1, 8) and m.entry((k, 2, 0), (k, 2, 0)) == Q(1, 8)
    for s in range(1, k):
        assert m.entry((s, 2, 0), (s, 2, 0)) == Q(1, 16)  # the 1/16 I_(k-1) block


@pytest.mark.parametrize("k", [2, 3, 6])
def test_catmull_clark_a00_rows(k: int) -> None:
    # BGZ §5.2: edge rows eps1 d1 gamma d1 d2 d2, face rows eps2 eta2 eta2 eta1
    params = {"gamma": "1/3", "delta1": "1/13", "delta2": "1/19", "eta1": "1/5", "eta2": "2/7"}
    gamma, d1, d2, e1, e2 = Q(1, 3), Q(1, 13), Q(1, 19), Q(1, 5), Q(2, 7)
    m = build_matrix(boundary_rules("catmull-clark-boundary", k, params))
    q = [(s, 1, 0) for s in range(k + 1)]
    d = [(s, 1, 1) for s in range(k)]
    for s in range(k):
        assert m.entry(d[s], CENTER) == 1 - e1 - 2 * e2
        assert m.entry(d[s], q[s]) == e2 and m.entry(d[s], q[s + 1]) == e2 and m.entry(d[s], d[s]) == e1
        assert len(m.rows[m.index[d[s]]]) == 4
    for s in range(1, k):
        row = m.rows[m.index[q[s]]]
        assert m.entry(q[s], CENTER) == 1 - gamma - 2 * d1 - 2 * d2
        assert m.entry(q[s], q[s]) == gamma
        assert m.entry(q[s], q[s - 1]) == d1 and m.entry(q[s], q[s + 1]) == d1
        assert m.entry(q[s], d[s - 1]) == d2 and m.entry(q[s], d[s]) == d2
        assert len(row) == 6


def test_default_weights_live_in_the_cyclotomic_field() -> None:
    # gamma = 1/2 - cos(pi/k)/4 (Prop. 5.1): exact in Q(zeta_2k), its ball matches mpmath
    for k in (4, 5, 7, 12):
        rules = boundary_rules("loop-boundary", k)
        gamma = rules.weights["gamma"]
        assert abs(_value(gamma) - (mpmath.mpf(1) / 2 - mpmath.cos(mpmath.pi / k) / 4)) < mpmath.mpf(10) ** -50
        assert isinstance(gamma, Cyclo) and gamma.field.order % (2 * k) == 0
    assert boundary_rules("loop-boundary", 3).weights["gamma"] == Q(3, 8)  # the regular value at k = 3
    corner = boundary_rules("catmull-clark-corner", 4, {"theta": "3/2"})
    expected = mpmath.mpf(3) / 8 - mpmath.cos(3 * mpmath.pi / 8) / 4
    assert abs(_value(corner.weights["gamma"]) - expected) < mpmath.mpf(10) ** -50


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("k", [1, 2, 3, 4, 7])
def test_rows_sum_to_one_and_reflection_commutes(kind: str, k: int) -> None:
    params = {"theta": "3/2", "s": "1/3"} if "corner" in kind else {}
    m = build_matrix(boundary_rules(kind, k, params))
    cx = m.complex
    for i, row in enumerate(m.rows):
        total = sum((exact_ball(w) for w in row.values()), exact_ball(Q(0)))
        assert total.contains(1), m.labels[i]
    for a in m.labels:
        for b in m.labels:
            x, y = m.entry(a, b), m.entry(cx.reflect(a), cx.reflect(b))
            assert exact_ball(x).overlaps(exact_ball(y)) and x == y


def test_a_tampered_matrix_is_rejected() -> None:
    m = build_matrix(boundary_rules("loop-boundary", 4))
    rows = list(m.rows)
    row = dict(rows[m.index[(0, 1, 0)]])
    key = m.index[CENTER]
    row[key] = row[key] + Q(1, 64)
    row[m.index[(0, 1, 0)]] = row[m.index[(0, 1, 0)]] - Q(1, 64)  # still sums to 1, no longer symmetric
    rows[m.index[(0, 1, 0)]] = row
    tampered = BoundaryMatrix(m.rules, m.complex, m.radius, m.labels, tuple(rows), m.index)
    with pytest.raises(SchemeError, match="reflection"):
        check_structure(tampered)
    rows[m.index[(0, 1, 0)]] = {**row, key: row[key] + 1}
    with pytest.raises(SchemeError, match="sum to 1"):
        check_structure(BoundaryMatrix(m.rules, m.complex, m.radius, m.labels, tuple(rows), m.index))


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("k", [1, 2, 3, 5])
def test_split_is_an_exact_change_of_basis(kind: str, k: int) -> None:
    # det(z - S) = det(z - S_sym) det(z - S_anti), exactly
    m = build_matrix(boundary_rules(kind, k))
    parts = ReflectionSymmetry(m)
    assert m.exact().charpoly() == parts.exact_block(0).charpoly() * parts.exact_block(1).charpoly()


def test_reflection_of_labels() -> None:
    cx = BoundaryComplex("triangle", 5)
    assert cx.reflect((0, 3, 0)) == (5, 3, 0) and cx.reflect((5, 2, 0)) == (0, 2, 0)
    assert cx.reflect((1, 2, 1)) == (3, 1, 2) and cx.reflect((2, 1, 1)) == (2, 1, 1)
    assert cx.reflect((0, 1, 2)) == (4, 2, 1)
    assert cx.canonical(0, 1, -1) is None and cx.canonical(4, -1, 2) is None
    assert cx.canonical(4, 0, 3) == (5, 3, 0)
    squares = BoundaryComplex("quad", 2)
    assert squares.reflect((0, 2, 1)) == (1, 1, 2) and squares.reflect((0, 1, 1)) == (1, 1, 1)


@pytest.mark.parametrize("k", [2, 3, 4])
def test_tension_projector_is_bgz_x_l(k: int) -> None:
    # BGZ §5.1: x_beta = [0, 0, 1, sin(i th)/sin(k th)] on (c, q_k, q_0, q_i), x'_beta likewise with sin((k-i) th),
    # l = [-1, 0, 1, 0...], l' = [-1, 1, 0, ...], l_0 = [1, 0, ...], x_0 = 1; P = x_0 l_0 + x_beta l + x'_beta l'
    theta = Fraction(3, 2)
    rules = boundary_rules("loop-corner", k, {"theta": str(theta), "s": "1/2"})
    raw = build_matrix(boundary_rules("loop-corner", k, {"theta": str(theta)}))
    ring, projector = spectral_projector(raw)
    phi = mpmath.pi * theta / k
    q0, qk = (0, 1, 0), (k, 1, 0)

    def x_beta(lab: tuple[int, int, int], first: bool) -> mpmath.mpf:
        if lab == CENTER:
            return mpmath.mpf(0)
        i = lab[0]
        return mpmath.sin((i if first else k - i) * phi) / mpmath.sin(k * phi)

    for r, row_label in enumerate(ring):
        for c, col_label in enumerate(ring):
            expected = mpmath.mpf(0)
            if col_label == CENTER:
                expected += 1 - x_beta(row_label, True) - x_beta(row_label, False)
            if col_label == q0:
                expected += x_beta(row_label, False)
            if col_label == qk:
                expected += x_beta(row_label, True)
            assert abs(_value(projector[r][c]) - expected) < mpmath.mpf(10) ** -50, (row_label, col_label)
    assert rules.tension == Q(1, 2)


def test_bad_input_is_one_line() -> None:
    for kind, k, params, text in [
        ("loop", 3, {}, "unknown boundary scheme"),
        ("loop-boundary", 0, {}, "k"),
        ("loop-corner", 3, {"theta": "1"}, "theta"),
        ("loop-corner", 3, {"theta": "5/2"}, "theta"),
        ("loop-corner", 3, {"s": "1"}, "tension"),
        ("loop-boundary", 3, {"theta": "1/2"}, "has no parameter"),
        ("catmull-clark-boundary", 3, {"delta": "1/8"}, "has no parameter"),
        ("loop-boundary", 3, {"gamma": "0.3.1"}, "rational"),
    ]:
        with pytest.raises(RigsubError, match=text) as info:
            boundary_rules(kind, k, params)
        assert "\n" not in str(info.value)


def test_parameters_are_exact() -> None:
    rules = boundary_rules("loop-boundary", 5, {"beta": "0.625", "gamma": Fraction(3, 8)})
    assert rules.weights["beta"] == Q(5, 8) and rules.weights["gamma"] == Q(3, 8)
    assert contains_exact(exact_ball(rules.weights["alpha"]).real, Q(1, 8))
