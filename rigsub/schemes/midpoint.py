"""The midpoint scheme of order 2 on triangular nets, from its definition (umlauf2003 §2)."""

from __future__ import annotations

from fractions import Fraction

from rigsub.schemes.base import Scheme
from rigsub.subdivision.lattice import CenterKind, LatticeKind
from rigsub.subdivision.rules import Rules


class Midpoint(Scheme):
    """Refine by edge midpoints, then take the net of face midpoints twice (the operator midpoint-triangle)."""

    name = "midpoint"
    summary = "midpoint scheme of order 2 on triangular nets (refine, then face midpoints twice)"

    def rules(self, n: int) -> Rules:
        return Rules(self.label(), "midpoint-triangle", LatticeKind.TRIANGLE, CenterKind.VERTEX, n, Fraction(3), ())


__all__ = ["Midpoint"]
