"""Strict sign of a Bézier polynomial on its cell, proved by its coefficients and de Casteljau subdivision.

A polynomial whose Bernstein coefficients are all positive is positive on the cell (the basis is a nonnegative
partition of unity); a corner coefficient is the value at that corner. Undecided cells are split in four, up to a
depth and within the certificate's proof-step budget (rigsub.analysis.budget); the recorded tree says which cells
were split and how each leaf was decided, so a checker can repeat exactly the same computation.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from flint import arb

from rigsub.analysis.budget import pay
from rigsub.exact.bernstein import TensorBezier, TriBezier
from rigsub.kernel.truth import Truth

Bezier = TriBezier | TensorBezier
Tree = str | list["Tree"]
"""'+' a leaf whose coefficients all have the sign; '-' a leaf with a corner of the other sign; '?' undecided;
a list of four subtrees for a split cell (order of ``split4``)."""

Point = tuple[Fraction, Fraction]


@dataclass(frozen=True)
class Witness:
    """A point of the cell (chart units) where the polynomial provably has the other sign, and its value."""

    path: tuple[int, ...]
    corner: int
    point: Point
    value: arb


@dataclass(frozen=True)
class SignProof:
    truth: Truth
    tree: Tree
    witness: Witness | None
    undecided_path: tuple[int, ...] | None
    leaves: int


def _coefficients(poly: Bezier) -> list[arb]:
    return list(poly.coeffs) if isinstance(poly, TriBezier) else poly.flat()


def subcell(cell: tuple[tuple[int, int], ...], path: tuple[int, ...]) -> list[Point]:
    """The corners (chart units, exact) of the sub-cell reached by ``path`` of split4 indices."""
    corners = [(Fraction(x), Fraction(y)) for x, y in cell]
    for step in path:
        if len(corners) == 3:
            p0, p1, p2 = corners
            m01, m12, m20 = _mid(p0, p1), _mid(p1, p2), _mid(p2, p0)
            corners = [[p0, m01, m20], [m01, p1, m12], [m20, m12, p2], [m01, m12, m20]][step]
        else:
            (x0, y0), _, (x1, y1), _ = corners
            xm, ym = (x0 + x1) / 2, (y0 + y1) / 2
            lo_x, lo_y = (x0, xm)[step in (1, 2)], (y0, ym)[step in (2, 3)]
            w, h = (x1 - x0) / 2, (y1 - y0) / 2
            corners = [(lo_x, lo_y), (lo_x + w, lo_y), (lo_x + w, lo_y + h), (lo_x, lo_y + h)]
    return corners


def _mid(a: Point, b: Point) -> Point:
    return ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)


def prove_sign(poly: Bezier, sign: int, depth: int, cell: tuple[tuple[int, int], ...]) -> SignProof:
    """Prove sign * poly > 0 on the cell, or find a corner of a sub-cell where sign * poly < 0 provably."""
    leaves = 0

    def visit(p: Bezier, path: tuple[int, ...]) -> tuple[Truth, Tree, Witness | None, tuple[int, ...] | None]:
        nonlocal leaves
        coeffs = _coefficients(p)
        if all(c * sign > 0 for c in coeffs):
            leaves += 1
            return Truth.TRUE, "+", None, None
        for k, value in enumerate(p.corner_values()):
            if value * sign < 0:
                leaves += 1
                corner = subcell(cell, path)[k]
                return Truth.FALSE, "-", Witness(path, k, corner, value), None
        if len(path) >= depth or not pay(4):
            leaves += 1
            return Truth.UNKNOWN, "?", None, path
        subtrees: list[Tree] = []
        outcome = Truth.TRUE
        undecided = None
        children: tuple[Bezier, ...] = p.split4()
        for k, child in enumerate(children):
            truth, tree, witness, pending = visit(child, (*path, k))
            subtrees.append(tree)
            if truth is Truth.FALSE:
                return Truth.FALSE, subtrees, witness, None
            if truth is Truth.UNKNOWN and undecided is None:
                undecided = pending
            outcome = outcome & truth
        return outcome, subtrees, None, undecided

    truth, tree, witness, pending = visit(poly, ())
    return SignProof(truth, tree, witness, pending, leaves)


__all__ = ["Bezier", "Point", "SignProof", "Tree", "Witness", "prove_sign", "subcell"]
