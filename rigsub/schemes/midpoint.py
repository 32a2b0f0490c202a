"""The midpoint scheme of order 2 on triangular nets, from its definition (umlauf2003 §2)."""

from __future__ import annotations

from fractions import Fraction

from flint import fmpq

from rigsub.schemes.base import Scheme
from rigsub.subdivision.lattice import CenterKind, LatticeKind
from rigsub.subdivision.rules import DualCentroid, EdgeStencil, PrimalSplit, SchemeRules, VertexStencil

KEEP = VertexStencil(center=fmpq(1), edge=fmpq(0))
MIDPOINT = EdgeStencil(endpoint=fmpq(1, 2), wing=fmpq(0))


class Midpoint(Scheme):
    """Refine by edge midpoints, then take the net of face midpoints twice."""

    name = "midpoint"
    summary = "midpoint scheme of order 2 on triangular nets (refine, then face midpoints twice)"

    def rules(self, n: int) -> SchemeRules:
        refine = PrimalSplit(regular_vertex=KEEP, extraordinary_vertex=KEEP, edge=MIDPOINT)
        steps = (refine, DualCentroid(), DualCentroid())
        return SchemeRules(self.label(), LatticeKind.TRIANGLE, CenterKind.VERTEX, n, Fraction(3), steps)
