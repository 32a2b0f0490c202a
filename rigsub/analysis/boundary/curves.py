"""Strict sign of a Bézier curve on [0, 1], proved by its coefficients and de Casteljau halving (1-D prove_sign).

All coefficients of one strict sign prove that sign on the interval (the
Bernstein basis is a nonnegative partition of unity); an end coefficient is
the value at that end, so an end coefficient of the other strict sign is a
witness of the other sign. Undecided intervals are halved up to a depth; the
tree records the splits ('+' decided, '-' witness, '?' undecided, [left,
right] a split), so a checker can repeat the computation.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from flint import arb

from rigsub.exact.bernstein import BezierCurve
from rigsub.kernel.truth import Truth

Tree = str | list["Tree"]


@dataclass(frozen=True)
class CurveWitness:
    """A parameter of [0, 1] where the curve provably has the other sign, and the value there."""

    parameter: Fraction
    value: arb


@dataclass(frozen=True)
class CurveSignProof:
    """The outcome of ``prove_curve_sign``: TRUE (sign proved), FALSE (witness), UNKNOWN; with the halving tree."""

    truth: Truth
    sign: int
    tree: Tree
    witness: CurveWitness | None


def prove_curve_sign(curve: BezierCurve, sign: int, depth: int) -> CurveSignProof:
    """Prove sign * curve > 0 on [0, 1], or find a point where sign * curve < 0 provably."""

    def visit(c: BezierCurve, lo: Fraction, width: Fraction, level: int) -> tuple[Truth, Tree, CurveWitness | None]:
        coeffs = c.coeffs
        if all(x * sign > 0 for x in coeffs):
            return Truth.TRUE, "+", None
        for value, t in ((coeffs[0], lo), (coeffs[-1], lo + width)):
            if value * sign < 0:
                return Truth.FALSE, "-", CurveWitness(t, value)
        if level >= depth:
            return Truth.UNKNOWN, "?", None
        left, right = c.split()
        half = width / 2
        t1, tree1, w1 = visit(left, lo, half, level + 1)
        if t1 is Truth.FALSE:
            return t1, [tree1, "?"], w1
        t2, tree2, w2 = visit(right, lo + half, half, level + 1)
        return t1 & t2, [tree1, tree2], w2

    truth, tree, witness = visit(curve, Fraction(0), Fraction(1), 0)
    return CurveSignProof(truth, sign, tree, witness)


def reference_sign(curve: BezierCurve, depth: int = 3) -> int | None:
    """The strict sign of the curve at some end point of a sub-interval (a start for ``prove_curve_sign``)."""
    pieces = [curve]
    for _ in range(depth + 1):
        for piece in pieces:
            for value in (piece.coeffs[0], piece.coeffs[-1]):
                if value > 0:
                    return 1
                if value < 0:
                    return -1
        pieces = [half for piece in pieces for half in piece.split()]
    return None
