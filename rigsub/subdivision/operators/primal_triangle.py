"""Primal quadrisection of triangular nets (Loop type): vertex points and edge points by their stencils."""

from __future__ import annotations

from fractions import Fraction
from typing import ClassVar

from rigsub.subdivision.lattice import CenterKind, LatticeKind
from rigsub.subdivision.operators.primal_split import PrimalSplitOperator


class PrimalTriangle(PrimalSplitOperator):
    """New vertex point: center * v + edge * (each neighbour); new edge point: endpoint * (its ends) + wing * (the
    opposite corners of its two triangles). The extraordinary vertex's rule is stated by the scheme."""

    name: ClassVar[str] = "primal-triangle"
    lattice: ClassVar[LatticeKind] = LatticeKind.TRIANGLE
    center: ClassVar[CenterKind] = CenterKind.VERTEX
    regular_valence: ClassVar[int] = 6
    layout: ClassVar[dict[str, tuple[str, ...]]] = {"vertex": ("center", "edge"), "edge": ("endpoint", "wing")}
    refinement: ClassVar[str] = "primal"
    multiplicity: ClassVar[dict[str, dict[str, int]]] = {
        "vertex": {"center": 1, "edge": 6},
        "edge": {"endpoint": 2, "wing": 2},
    }
    default_radius: ClassVar[Fraction] = Fraction(3)


OPERATOR = PrimalTriangle()


__all__ = ["OPERATOR", "PrimalTriangle"]
