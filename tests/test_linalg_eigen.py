"""Exact matrices: characteristic polynomials, block-triangular structure, certified spectra and Jordan blocks."""

from __future__ import annotations

import random

import mpmath
from flint import fmpq, fmpq_mat
from hypothesis import given, settings
from hypothesis import strategies as st

from rigsub.exact.cyclotomic import CyclotomicField
from rigsub.exact.eigen import certified_spectrum, has_jordan_block
from rigsub.exact.linalg import ExactMatrix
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
