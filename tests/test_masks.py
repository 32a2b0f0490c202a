"""The checker's regular masks and their difference schemes (rigsub.check.masks; umlauf2005 Thm 2.3), against masks
multiplied out by hand from the box-spline factors, with negative controls that must not be proved convergent."""

from __future__ import annotations

from fractions import Fraction

import pytest
from flint import fmpq

from rigsub import certify, check
from rigsub.check.masks import AXES, Mask, convergence, divided, impulse_norm, regular_mask, times_factor
from rigsub.check.report import CheckFailure
from rigsub.kernel.codec import Reader
from rigsub.kernel.model import read_certificate
from rigsub.schemes import get_scheme

Poly = dict[tuple[int, int], Fraction]


def product(*factors: Poly) -> Poly:
    out: Poly = {(0, 0): Fraction(1)}
    for f in factors:
        nxt: Poly = {}
        for (a, b), u in out.items():
            for (c, d), v in f.items():
                nxt[(a + c, b + d)] = nxt.get((a + c, b + d), Fraction(0)) + u * v
        out = {k: v for k, v in nxt.items() if v}
    return out


def normalised(mask: Mask | Poly) -> Poly:
    """The mask translated so its smallest x and y are 0 (masks are compared up to translation)."""
    x0, y0 = min(k[0] for k in mask), min(k[1] for k in mask)
    return {(x - x0, y - y0): Fraction(int(w.p), int(w.q)) if isinstance(w, fmpq) else w for (x, y), w in mask.items()}


def as_mask(poly: Poly) -> Mask:
    return {k: fmpq(v.numerator, v.denominator) for k, v in poly.items()}


def one_plus(dx: int, dy: int) -> Poly:
    return {(0, 0): Fraction(1), (dx, dy): Fraction(1)}


def mask_of(name: str) -> Mask:
    certificate = read_certificate(certify(get_scheme(name), 5).certificate, Reader())
    return regular_mask(certificate.scheme.definition)[0]


# The three-direction box spline of Loop's regular rules: edge directions (1,0), (0,1), (1,-1) of the checker's
# triangular charts, each twice, over 16; Catmull–Clark's bicubic and Doo–Sabin's biquadratic tensor B-splines.
LOOP = product(*[one_plus(1, 0), one_plus(0, 1), one_plus(1, -1)] * 2, {(0, 0): Fraction(1, 16)})
CATMULL_CLARK = product(*[one_plus(1, 0), one_plus(0, 1)] * 4, {(0, 0): Fraction(1, 64)})
DOO_SABIN = product(*[one_plus(1, 0), one_plus(0, 1)] * 3, {(0, 0): Fraction(1, 16)})


@pytest.mark.parametrize(
    ("name", "expected"), [("loop", LOOP), ("catmull-clark", CATMULL_CLARK), ("doo-sabin", DOO_SABIN)]
)
def test_the_regular_mask_is_the_box_spline_mask(name: str, expected: Poly) -> None:
    assert normalised(mask_of(name)) == normalised(expected)


@pytest.mark.parametrize("expected", [LOOP, CATMULL_CLARK, DOO_SABIN])
@pytest.mark.parametrize("e", AXES)
def test_division_removes_one_factor(expected: Poly, e: tuple[int, int]) -> None:
    quotient = divided(as_mask(expected), e)
    assert quotient is not None
    assert times_factor(quotient, e) == as_mask(expected)
    # the quotient is the box spline with one factor 1 + z^e fewer: its coefficients sum to half
    assert sum(quotient.values()) == sum(as_mask(expected).values()) / 2
    # nonnegative, with every coset summing to 1/2: the infinity norm of S_b is 1/2
    assert all(w > 0 for w in quotient.values())
    assert impulse_norm(quotient, 1) == fmpq(1, 2)


def test_a_mask_without_the_factor_is_not_divided() -> None:
    lopsided = {(0, 0): fmpq(3, 4), (1, 0): fmpq(1, 4), (0, 1): fmpq(1, 4), (1, 1): fmpq(3, 4)}
    assert divided(lopsided, (1, 0)) is None
    assert divided({(0, 0): fmpq(1)}, (0, 1)) is None


def test_the_impulse_norm_of_a_power_is_computed_on_every_coset() -> None:
    # 1D Chaikin (1/4, 3/4, 3/4, 1/4) as a tensor with the identity along y: its ∇-scheme (1/4, 1/2, 1/4) has norm
    # 1/2 and its square 1/4 (coefficients of b(z) b(z^2), nonnegative, each of the 4 cosets summing to 1/4).
    b = {(0, 0): fmpq(1, 4), (1, 0): fmpq(1, 2), (2, 0): fmpq(1, 4)}
    assert impulse_norm(b, 1) == fmpq(1, 2)
    assert impulse_norm(b, 2) == fmpq(1, 4)


@pytest.mark.parametrize("name", ["loop", "catmull-clark", "doo-sabin", "loop-warren", "midpoint"])
def test_shipped_regular_schemes_converge(name: str) -> None:
    note = convergence(mask_of(name))
    assert "||S_∇(1,0)^1|| = 1/2" in note and "||S_∇(0,1)^1|| = 1/2" in note


def four_point(w: Fraction) -> Poly:
    """The tensor product of the 4-point scheme (-w, 0, 1/2 + w, 1, 1/2 + w, 0, -w) with itself (Dyn: C0 for small
    |w|, divergent for large)."""
    line = [-w, Fraction(0), Fraction(1, 2) + w, Fraction(1), Fraction(1, 2) + w, Fraction(0), -w]
    return {(i, j): u * v for i, u in enumerate(line) for j, v in enumerate(line) if u and v}


def test_the_four_point_tensor_scheme_converges_for_w_1_16() -> None:
    note = convergence(as_mask(four_point(Fraction(1, 16))))
    assert "converges uniformly" in note


@pytest.mark.parametrize("w", [Fraction(1, 2), Fraction(1)])
def test_a_divergent_four_point_scheme_is_not_proved_convergent(w: Fraction) -> None:
    with pytest.raises(CheckFailure, match="not proved convergent"):
        convergence(as_mask(four_point(w)))


def test_stencils_that_do_not_reproduce_constants_are_refused() -> None:
    scaled = {k: 2 * v for k, v in as_mask(CATMULL_CLARK).items()}
    with pytest.raises(CheckFailure, match="reproduce constants"):
        convergence(scaled)


def test_a_bezier_certificate_check_proves_the_premise() -> None:
    report = check(certify(get_scheme("loop"), 5).certificate)
    assert report.ok
    assert any("regular scheme converges uniformly" in note for note in report.verified)
