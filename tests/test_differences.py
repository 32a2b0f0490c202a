"""∇-difference schemes against umlauf2003 §2 and against box-spline factors derived by hand."""

from __future__ import annotations

from fractions import Fraction

import pytest
from flint import fmpq

from rigsub.schemes import get_scheme
from rigsub.subdivision.differences import (
    analyse_direction,
    difference_schemes,
    divide,
    power_norm,
    regular_mask,
    times_factor,
)
from rigsub.subdivision.lattice import LatticeKind

Poly = dict[tuple[int, int], Fraction]


def product(*factors: Poly) -> Poly:
    """Laurent polynomials in (z1, z2) multiplied by hand (an independent reference)."""
    out: Poly = {(0, 0): Fraction(1)}
    for factor in factors:
        new: Poly = {}
        for (a, b), u in out.items():
            for (c, d), v in factor.items():
                new[(a + c, b + d)] = new.get((a + c, b + d), Fraction(0)) + u * v
        out = {k: w for k, w in new.items() if w}
    return out


def one_plus(x: int, y: int) -> Poly:
    return {(0, 0): Fraction(1), (x, y): Fraction(1)}


def scaled_shifted(poly: Poly, scale: Fraction, shift: tuple[int, int]) -> dict[tuple[int, int], fmpq]:
    return {
        (a + shift[0], b + shift[1]): fmpq(w.numerator * scale.numerator, w.denominator * scale.denominator)
        for (a, b), w in poly.items()
    }


def aligned(poly: Poly, scale: Fraction, like: dict[tuple[int, int], fmpq]) -> dict[tuple[int, int], fmpq]:
    """``scale * poly`` translated so that its support starts where ``like``'s does (the index origin is a
    labelling convention; the shape and the weights are what the hand derivation fixes)."""
    shift = (min(k[0] for k in like) - min(k[0] for k in poly), min(k[1] for k in like) - min(k[1] for k in poly))
    return scaled_shifted(poly, scale, shift)


def test_midpoint_difference_stencils_are_umlauf2003s() -> None:
    # umlauf2003 §2 in its own grid e1 = (1,0), e2 = (0,1), e3 = e1 + e2; our chart axes are e1 -> (1,0),
    # e2 -> (-1,1), e3 -> (0,1). The paper's two stencils (over 18) for the ∇_1-differences:
    #   (6 ∇c_(i-v) + ∇c_(i+v-e1) + ∇c_(i+e2) + ∇c_(i-e3)) / 18 at 2i + v, v in {0, e1} (read with the coset
    #   representative -e1 for v = e1: at 2i - e1 the weight 6 sits on the old difference i - e1, whose second
    #   half the new one is; printed literally as 2i + e1 the 6 would fall on a difference that does not contain it),
    #   (5 ∇c_(i+v) + 2 ∇c_i + 2 ∇c_(i-e1)) / 18 at 2i + v, v in {e2, -e3}.
    def ours(u: tuple[int, int]) -> tuple[int, int]:
        return (u[0] - u[1], u[1])  # paper coordinates (a, b) = a e1 + b e2 -> chart (a - b, b)

    e1, e2, e3 = (1, 0), (0, 1), (1, 1)

    def add(*vs: tuple[int, int], k: int = 1) -> tuple[int, int]:
        return (sum(v[0] for v in vs), sum(v[1] for v in vs))

    def neg(v: tuple[int, int]) -> tuple[int, int]:
        return (-v[0], -v[1])

    expected: dict[tuple[int, int], dict[tuple[int, int], fmpq]] = {}
    printed = [
        ((0, 0), {(0, 0): 6, neg(e1): 1, e2: 1, neg(e3): 1}),
        (neg(e1), {neg(e1): 6, (0, 0): 1, e2: 1, neg(e3): 1}),
        (e2, {e2: 5, (0, 0): 2, neg(e1): 2}),
        (neg(e3), {neg(e3): 5, (0, 0): 2, neg(e1): 2}),
    ]
    for new, stencil in printed:
        # the new difference at 2i + new (paper), i = 0: weights on old differences at the given offsets
        target = ours(new)
        expected[target] = {ours(old): fmpq(w, 18) for old, w in stencil.items()}
    scheme = difference_schemes(get_scheme("midpoint").rules(5)).schemes[(1, 0)]
    assert scheme.mask is not None
    for target, stencil in expected.items():
        # (∇c')_target = sum_j b_(target - 2j) (∇c)_j
        got = {j: scheme.mask[(target[0] - 2 * j[0], target[1] - 2 * j[1])] for j in stencil}
        assert got == stencil, target
        total = sum(w for k, w in scheme.mask.items() if (k[0] - target[0]) % 2 == 0 and (k[1] - target[1]) % 2 == 0)
        assert total == fmpq(1, 2)  # nothing else in the stencil: 9/18
    assert scheme.convex and scheme.usable
    assert {c.direction: c.norm for c in scheme.contractions if c.contractive} == {
        (0, 1): fmpq(5, 9),
        (-1, 1): fmpq(5, 9),
    }


@pytest.mark.parametrize(
    ("name", "factors", "scale", "direction", "remaining"),
    [
        # Loop: quartic box spline with directions (1,0), (0,1), (1,-1), each twice; mask 4 B / 16
        (
            "loop",
            [(1, 0), (1, 0), (0, 1), (0, 1), (1, -1), (1, -1)],
            Fraction(1, 16),
            (1, 0),
            [(0, 1), (0, 1), (1, -1), (1, -1), (1, 0)],
        ),
        (
            "loop",
            [(1, 0), (1, 0), (0, 1), (0, 1), (1, -1), (1, -1)],
            Fraction(1, 16),
            (-1, 1),
            [(1, 0), (1, 0), (0, 1), (0, 1), (1, -1)],
        ),
        # Catmull-Clark: bicubic B-spline, (1+z1)^4 (1+z2)^4 / 64
        ("catmull-clark", [(1, 0)] * 4 + [(0, 1)] * 4, Fraction(1, 64), (0, 1), [(1, 0)] * 4 + [(0, 1)] * 3),
        # Doo-Sabin: biquadratic B-spline, (1+z1)^3 (1+z2)^3 / 16
        ("doo-sabin", [(1, 0)] * 3 + [(0, 1)] * 3, Fraction(1, 16), (1, 0), [(1, 0)] * 2 + [(0, 1)] * 3),
    ],
)
def test_box_spline_difference_scheme_removes_one_factor(
    name: str,
    factors: list[tuple[int, int]],
    scale: Fraction,
    direction: tuple[int, int],
    remaining: list[tuple[int, int]],
) -> None:
    a = regular_mask(get_scheme(name).rules(5))
    box = product(*(one_plus(*f) for f in factors))
    assert a == aligned(box, scale, a)
    b = divide(a, direction)
    assert b is not None and times_factor(b, direction) == a
    # b = a / (1 + z^-e) = z^e a / (1 + z^e): the same box spline with one factor of direction e fewer
    assert b == aligned(product(*(one_plus(*f) for f in remaining)), scale, b)
    scheme = analyse_direction(a, direction, ((1, 0), (0, 1)))
    assert scheme.usable and scheme.convex


def test_schemes_without_a_factor_and_non_convex_schemes_are_detected() -> None:
    # the four-point-like interpolating rule on triangles: new edge point 9/16, 9/16, -1/16, -1/16
    from rigsub.subdivision.lattice import CENTER, CenterKind
    from rigsub.subdivision.rules import Rules, stated, stencils

    regular = stencils(
        {"vertex": {"center": fmpq(1), "edge": fmpq(0)}, "edge": {"endpoint": fmpq(9, 16), "wing": fmpq(-1, 16)}}
    )
    keep = stated({CENTER: {CENTER: fmpq(1)}})
    rules = Rules(
        "interpolating", "primal-triangle", LatticeKind.TRIANGLE, CenterKind.VERTEX, 5, Fraction(3), regular, keep
    )
    analysis = difference_schemes(rules)
    for scheme in analysis.schemes.values():
        assert not scheme.usable
        assert scheme.mask is None or not scheme.convex
        assert "convex" in scheme.reason() or "no scalar scheme" in scheme.reason()
    # the difference along e of a mask without the factor 1 + z^-e does not exist
    assert divide({(0, 0): fmpq(1)}, (1, 0)) is None
    assert divide({(0, 0): fmpq(1), (-1, 0): fmpq(1)}, (1, 0)) == {(0, 0): fmpq(1)}


def test_contraction_norms() -> None:
    q = {(0, 0): fmpq(1, 4), (1, 0): fmpq(1, 4), (0, 1): fmpq(1, 4), (1, 1): fmpq(1, 4)}
    assert power_norm(q, 1) == fmpq(1, 4)
    assert power_norm(q, 2) == fmpq(1, 16)
    stationary = {(0, 0): fmpq(1), (1, 0): fmpq(1), (0, 1): fmpq(1), (1, 1): fmpq(1)}
    assert power_norm(stationary, 3) == 1


def test_differences_command(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from rigsub.cli import main

    assert main(["differences", "midpoint", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    first = data["directions"][0]
    assert first["direction"] == [1, 0] and first["convex"] and first["convergent"]
    assert first["stencils"]["(0, 1)"] == "(2@(-1, 1), 5@(0, 0), 2@(0, 1))/18"
    assert main(["differences", "doo-sabin"]) == 0
    assert main(["differences", "nope"]) == 2
