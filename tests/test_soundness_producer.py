"""Producer soundness: block 1's largest eigenvalue proved, symbol roots matched uniquely, Bézier systems solved."""

from __future__ import annotations

import pytest
from flint import acb, arb, fmpq, fmpq_poly

from rigsub import certify, spectrum
from rigsub.analysis.spectrum import _largest_modulus, _Member
from rigsub.check import check_certificate
from rigsub.exact.algebraic import AlgebraicNumber
from rigsub.exact.cyclotomic import CyclotomicField, exact_ball
from rigsub.exact.eigen import Eigenvalue
from rigsub.exact.polynomial import FieldPoly
from rigsub.exact.symbol import SymbolFactor, _ExactRoot
from rigsub.kernel.balls import precision
from rigsub.kernel.errors import SchemeError, Undecided
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import SpectralCondition
from rigsub.schemes import get_scheme
from rigsub.schemes.tuned import ReplaceEigenvalue, Tuned
from rigsub.subdivision.patches import QUAD_RING, PatchLayout, Template, _solve, shape

HALF = fmpq(1, 2)


def loop6_block1(new: fmpq) -> Tuned:
    """Loop at valence 6 with block 1's eigenvalue 1/8 replaced by ``new`` (block 1 keeps 1/2 and 1/16)."""
    return Tuned(get_scheme("loop"), [ReplaceEigenvalue(1, fmpq(1, 8), new)])


# -- bug 1: the subdominant candidate of block 1 is proved, not picked by a float --------------------------------


@pytest.mark.parametrize("prec", [64, 128, 256])
@pytest.mark.parametrize("k", [60, 130, 300])
def test_near_tie_in_block_1_is_certified_with_lambda_one_half(k: int, prec: int) -> None:
    # block 1 holds 1/2 and -(1/2 - 2^-k): the balls overlap until the precision exceeds k bits
    r = spectrum(loop6_block1(-(HALF - fmpq(1, 2**k))), 6, prec=prec)
    assert r.verdict == "certified", r.reason
    assert r.reason.startswith("1 > lambda = 1/2 (blocks 1, 5) > mu = ")
    assert r.lambda_ball is not None and r.lambda_ball.contains(arb(HALF))
    assert r.mu_ball is not None and r.mu_ball < r.lambda_ball
    assert r.precision >= k
    truths = {c.name: c.truth for c in r.conditions}
    assert [truths[name] for name in ("real", "positive", "double", "gap")] == [Truth.TRUE] * 4


@pytest.mark.parametrize("prec", [64, 128])
def test_exact_tie_in_block_1_is_refuted_for_the_tie_with_a_checkable_witness(prec: int) -> None:
    r = certify(loop6_block1(-HALF), 6, prec=prec)
    assert r.verdict == "refuted"
    s = r.spectrum
    assert s.reason == (
        "no unique subdominant eigenvalue lambda: block 1's largest modulus 0.500000 is attained by 2 eigenvalues "
        "(-1/2, 1/2): 4 eigenvalues of S have it, not 2"
    )
    assert [(c.name, c.truth) for c in s.conditions] == [("dominant", Truth.TRUE), ("double", Truth.FALSE)]
    assert s.refutation is not None
    condition, shown = s.refutation
    assert condition is SpectralCondition.DOUBLE
    assert sorted(ev.exact().exact for _, ev in shown) == [-HALF, HALF]
    assert {j for j, _ in shown} == {1}
    report = check_certificate(r.certificate)
    assert report.ok, report.reasons
    assert report.verdict == "refuted"


def members(values: list[AlgebraicNumber]) -> list[_Member]:
    return [_Member(1, Eigenvalue(v.ball, 1, v), 2) for v in values]


def test_largest_modulus_proves_a_complex_conjugate_tie() -> None:
    with precision(128):
        pair = AlgebraicNumber.roots_of(FieldPoly([HALF, fmpq(-1), fmpq(1)]))  # (1 +- i)/2, irrational modulus
        block = members([AlgebraicNumber.of_exact(fmpq(1, 4)), *pair])
        assert _largest_modulus(block) == block[1:]


def test_largest_modulus_escalates_a_near_tie_and_then_decides_it() -> None:
    def block1(third: fmpq) -> list[_Member]:
        near = -(HALF - fmpq(1, 2**100))
        return members([AlgebraicNumber.of_exact(x) for x in (fmpq(1, 16), near, third)])

    with precision(64), pytest.raises(Undecided):
        _largest_modulus(block1(HALF))
    with precision(128):
        block = block1(HALF)
        assert _largest_modulus(block) == [block[2]]
        tie = block1(HALF - fmpq(1, 2**100))
        assert _largest_modulus(tie) == tie[1:]


# -- bug 2: the exact root of a symbol factor must be the only candidate in the symbol's ball ---------------------


def constant_factor(*coefficients: int | fmpq) -> SymbolFactor:
    """A factor that does not depend on omega: sum coefficients[k] y^k."""
    return SymbolFactor(tuple(fmpq_poly([c]) for c in coefficients), 1)


def test_exact_root_refuses_a_ball_holding_two_roots() -> None:
    field = CyclotomicField.of(4)
    with precision(128):
        for factor, wide in ((constant_factor(fmpq(-1, 4), 0, 1), 1), (constant_factor(-2, 0, 1), 2)):
            with pytest.raises(Undecided, match="2 candidate roots"):
                _ExactRoot(factor, field, 1, 0, acb(arb(0, wide)))()


def test_exact_root_returns_the_single_root_in_the_ball() -> None:
    field = CyclotomicField.of(4)
    with precision(128):
        assert _ExactRoot(constant_factor(fmpq(-1, 4), 0, 1), field, 1, 0, exact_ball(HALF))().exact == HALF
        sqrt2 = _ExactRoot(constant_factor(-2, 0, 1), field, 1, 0, acb(arb(fmpq(141, 100), fmpq(1, 100))))()
        assert sqrt2.exact is None and sqrt2.ball.real.contains(arb(2).sqrt()) and sqrt2.ball.real > 0


# -- bug 3: the Bézier conversion system must have full column rank and be consistent -----------------------------

LAYOUT = PatchLayout(Template.BICUBIC, (3, 3), QUAD_RING[:1])
CELL = shape(QUAD_RING[0])
SIZE = 16  # template points and Bézier coefficients of a bicubic cell


def diagonal(keep: set[int]) -> list[list[fmpq]]:
    return [[fmpq(1) if r == c and r in keep else fmpq(0) for c in range(SIZE)] for r in range(SIZE)]


def vanishing(rows: set[int], columns: set[int]) -> list[tuple]:
    """Relations M[r][c] = 0 for r in ``rows`` (all c) and for c in ``columns`` (all r); rows of M sum to 1."""
    zero = diagonal(set())
    return [(CELL, 0, zero, CELL, diagonal(rows)), (CELL, 0, diagonal(columns), CELL, zero)]


def test_solve_rejects_an_inconsistent_system_one_rank_short() -> None:
    # free: M[0][0], M[0][1] with M[0][0] + M[0][1] = 1, but rows 1.. are zero and must sum to 1:
    # coefficient rank = unknowns - 1, augmented rank = unknowns (the rank test alone passed it)
    with pytest.raises(SchemeError, match="inconsistent"):
        _solve(LAYOUT, [CELL], vanishing(set(range(1, SIZE)), set(range(2, SIZE))))


def test_solve_rejects_an_overdetermined_inconsistent_system() -> None:
    with pytest.raises(SchemeError, match="inconsistent"):
        _solve(LAYOUT, [CELL], vanishing(set(range(SIZE)), set()))


def test_solve_rejects_an_underdetermined_system() -> None:
    with pytest.raises(SchemeError, match="not determined"):
        _solve(LAYOUT, [CELL], vanishing(set(), set(range(2, SIZE))))


def test_solve_returns_the_unique_solution() -> None:
    solution = _solve(LAYOUT, [CELL], vanishing(set(), set(range(1, SIZE))))
    assert solution == {CELL: tuple((fmpq(1),) + (fmpq(0),) * (SIZE - 1) for _ in range(SIZE))}
