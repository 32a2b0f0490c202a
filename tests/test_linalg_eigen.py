"""Exact matrices: characteristic polynomials, block-triangular structure, certified spectra and Jordan blocks."""

from __future__ import annotations

import random

import mpmath
from flint import acb, fmpq, fmpq_mat
from hypothesis import given, settings
from hypothesis import strategies as st

from rigsub.exact.cyclotomic import CyclotomicField, exact_ball
from rigsub.exact.eigen import _deflate, _factor_charpoly, certified_spectrum, has_jordan_block
from rigsub.exact.linalg import ExactMatrix
from rigsub.exact.polynomial import FieldPoly
from rigsub.exact.symbol import LaurentMatrix
from rigsub.kernel.balls import precision


def random_cyclo_matrix(rng: random.Random, size: int, order: int, density: float) -> ExactMatrix:
    field = CyclotomicField.of(order)
    rows = []
    for _ in range(size):
        row = {}
        for j in range(size):
            if rng.random() < density:
                row[j] = fmpq(rng.randint(-4, 4), rng.randint(1, 5)) + field.zeta(
                    rng.randint(0, order - 1)
                ) * rng.randint(-1, 1)
        rows.append(row)
    return ExactMatrix(size, rows)


def test_cayley_hamilton_over_cyclotomic_fields() -> None:
    rng = random.Random(7)
    for trial in range(12):
        m = random_cyclo_matrix(rng, 5, 7 + trial, 0.6)
        p = m.charpoly()
        assert p.degree == 5
        assert all(not row for row in m.evaluate_poly(p).rows)


def test_rational_charpoly_agrees_with_flint() -> None:
    rng = random.Random(3)
    for _ in range(10):
        entries = [[fmpq(rng.randint(-5, 5), rng.randint(1, 4)) for _ in range(4)] for _ in range(4)]
        m = ExactMatrix.from_dense(entries)
        reference = fmpq_mat(4, 4, [x for row in entries for x in row]).charpoly()
        from rigsub.exact.linalg import _hessenberg_charpoly

        assert [str(c) for c in _hessenberg_charpoly(m.dense()).coeffs] == [str(c) for c in reference.coeffs()]


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10**6), size=st.integers(2, 9), density=st.floats(0.1, 0.6))
def test_components_make_the_matrix_block_triangular(seed: int, size: int, density: float) -> None:
    rng = random.Random(seed)
    m = random_cyclo_matrix(rng, size, 5, density)
    order = m.block_triangular_components()
    block_of = {i: k for k, comp in enumerate(order) for i in comp}
    assert sorted(block_of) == list(range(size))
    for i, row in enumerate(m.rows):
        for j in row:
            assert block_of[i] <= block_of[j]


def test_spectrum_with_clusters_zero_columns_and_repeats() -> None:
    # a singular matrix with a triple eigenvalue 1/2 (one Jordan block of size 2), a double 0, and 1
    half = fmpq(1, 2)
    m = ExactMatrix.from_dense(
        [
            [half, 1, 0, 0, 0, 0],
            [0, half, 0, 0, 0, 0],
            [0, 0, half, 0, 0, 0],
            [1, 0, 3, 0, 0, 0],
            [0, 2, 0, 1, 0, 0],
            [0, 0, 0, 0, 0, 1],
        ]
    )
    with precision(128):
        spec = certified_spectrum(m)
    as_dict = {str(ev.exact().exact): ev.multiplicity for ev in spec}
    assert as_dict == {"1/2": 3, "0": 2, "1": 1}
    halves = next(ev for ev in spec if str(ev.exact().exact) == "1/2")
    assert has_jordan_block(m, halves.exact(), 3) is True
    zero = next(ev for ev in spec if str(ev.exact().exact) == "0")
    assert has_jordan_block(m, zero.exact(), 2) is True


def test_spectrum_of_irrational_block_against_mpmath() -> None:
    field = CyclotomicField.of(7)
    c = field.cos2pi(1)
    m = ExactMatrix.from_dense([[c, fmpq(1, 3)], [fmpq(1, 2), fmpq(1, 4)]])
    with precision(160):
        spec = certified_spectrum(m)
    cm = mpmath.cos(2 * mpmath.pi / 7)
    a, b, d = cm, mpmath.mpf(1) / 3, mpmath.mpf(1) / 4
    tr, det = a + d, a * d - b / 2
    ref = sorted([(tr + s * mpmath.sqrt(tr * tr - 4 * det)) / 2 for s in (-1, 1)])
    got = sorted(spec, key=lambda ev: ev.ball.real.mid())
    for ev, r in zip(got, ref, strict=True):
        assert ev.multiplicity == 1
        assert abs(mpmath.mpf(ev.ball.real.mid().str(50, radius=False)) - r) < mpmath.mpf(10) ** -40
        assert ev.ball.real.rad() < 1e-35


def test_small_charpoly_satisfies_cayley_hamilton_and_matches_mpmath() -> None:
    """Orders 1..3 over Q(zeta_N) take the principal-minor formula: M satisfies it exactly (Cayley-Hamilton), and
    its roots are mpmath's eigenvalues of M; a changed entry changes the polynomial (negative control)."""
    rng = random.Random(11)
    for trial in range(30):
        size = 1 + trial % 3
        m = random_cyclo_matrix(rng, size, 5 + trial % 4, 0.8)
        p = m.charpoly()
        assert p.degree == size and p.leading() == 1
        assert all(not row for row in m.evaluate_poly(p).rows)
        with precision(128):
            dense = mpmath.matrix([[complex(exact_ball(m.entry(i, j))) for j in range(size)] for i in range(size)])
            for z in mpmath.eig(dense)[0]:
                assert abs(complex(p.ball_eval(acb(z.real, z.imag)))) < 1e-9
        changed = ExactMatrix(size, [dict(row) for row in m.rows])
        changed.rows[0][0] = m.entry(0, 0) + 1
        assert changed.charpoly() != p


def test_deflation_divides_out_each_copy_of_zero_and_one() -> None:
    """(z - 1)^2 z^3 (z - a) over Q(zeta_7): three zeros and two ones come out exactly, (z - a) stays; a polynomial
    without those roots comes back unchanged."""
    a = CyclotomicField.of(7).zeta(1) + fmpq(1, 3)
    poly = FieldPoly.from_roots([fmpq(1), fmpq(1), fmpq(0), fmpq(0), fmpq(0), a])
    factors = dict((str(f), m) for f, m in _factor_charpoly(poly))
    assert factors.pop("z") == 3 and factors.pop("z - 1") == 2
    ((rest, multiplicity),) = [(f, m) for f, m in _factor_charpoly(poly) if f.degree == 1 and f.coeffs[0] == -a]
    assert multiplicity == 1 and rest == FieldPoly.linear(a)
    plain = FieldPoly.from_roots([a, fmpq(2)])
    assert _deflate(plain, fmpq(1)) == (plain, 0)


def test_cached_structure_is_not_shared_with_the_caller() -> None:
    """Components (kept per pattern) and the rows of B(+-1) (kept per symbol) come back as fresh lists: changing
    what one call returned does not change the next answer."""
    m = ExactMatrix.from_dense([[fmpq(1), fmpq(2)], [fmpq(0), fmpq(3)]])
    first = m.block_triangular_components()
    first[0].append(99)
    assert m.block_triangular_components() == [[0], [1]]
    symbol = LaurentMatrix.build(2, {(0, 0): {-1: fmpq(1, 4), 1: fmpq(1, 4)}, (1, 0): {0: fmpq(1, 2)}})
    rows = symbol.rows_at(5, 0)
    assert rows == [{0: fmpq(1, 2)}, {0: fmpq(1, 2)}]
    rows[0][0] = fmpq(7)
    assert symbol.rows_at(8, 4) == [{0: fmpq(-1, 2)}, {0: fmpq(1, 2)}]  # omega = -1
    assert symbol.rows_at(3, 0) == [{0: fmpq(1, 2)}, {0: fmpq(1, 2)}]


def test_affine_charpoly_agrees_with_hessenberg_over_the_field() -> None:
    """det(zI - A0 - c A1) by interpolation in c (rank(A1) + 1 rational characteristic polynomials, combined by exact
    rational matrix products) equals the Hessenberg reduction over Q(zeta_N), also for A1 of low rank with many
    nonzero rows (the degree bound in t is the rank)."""
    from rigsub.exact.linalg import _hessenberg_charpoly, affine_charpoly

    rng = random.Random(11)
    for trial in range(8):
        field = CyclotomicField.of(5 + 2 * trial)
        c = field.cos2pi(1) + field.zeta(2) * fmpq(1, 3)
        size = 6
        a0 = fmpq_mat(size, size, [fmpq(rng.randint(-4, 4), rng.randint(1, 3)) for _ in range(size * size)])
        u = [fmpq(rng.randint(-2, 2)) for _ in range(size)]
        v = [fmpq(rng.randint(-2, 2), rng.randint(1, 2)) for _ in range(size)]
        if trial % 2:  # rank 1: every row nonzero, degree 1 in t
            a1 = fmpq_mat(size, size, [u[i] * v[j] for i in range(size) for j in range(size)])
        else:
            a1 = fmpq_mat(size, size, [fmpq(rng.randint(-1, 1)) for _ in range(size * size)])
        dense = [[a0[i, j] + c * a1[i, j] for j in range(size)] for i in range(size)]
        expected = _hessenberg_charpoly(dense)
        got = affine_charpoly(a0, a1, c)
        assert [str(x) for x in got.coeffs] == [str(x) for x in expected.coeffs]
