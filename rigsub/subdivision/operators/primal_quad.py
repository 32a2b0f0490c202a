"""Primal quadrisection of quadrilateral nets (Catmull–Clark type): vertex, edge and face points by stencils."""

from __future__ import annotations

from fractions import Fraction
from typing import ClassVar

from rigsub.subdivision.lattice import CenterKind, LatticeKind
from rigsub.subdivision.operators.primal_split import PrimalSplitOperator


class PrimalQuad(PrimalSplitOperator):
    """New vertex point: center * v + edge * (edge neighbours) + diagonal * (face-diagonal neighbours); new edge
    point: endpoint * (its ends) + wing * (the four other corners of its two faces); new face point: corner * (each
    corner). The extraordinary vertex's rule is stated by the scheme."""

    name: ClassVar[str] = "primal-quad"
    lattice: ClassVar[LatticeKind] = LatticeKind.QUAD
    center: ClassVar[CenterKind] = CenterKind.VERTEX
    regular_valence: ClassVar[int] = 4
    layout: ClassVar[dict[str, tuple[str, ...]]] = {
        "vertex": ("center", "edge", "diagonal"),
        "edge": ("endpoint", "wing"),
        "face": ("corner",),
    }
    refinement: ClassVar[str] = "primal"
    multiplicity: ClassVar[dict[str, dict[str, int]]] = {
        "vertex": {"center": 1, "edge": 4, "diagonal": 4},
        "edge": {"endpoint": 2, "wing": 4},
        "face": {"corner": 4},
    }
    default_radius: ClassVar[Fraction] = Fraction(3)


OPERATOR = PrimalQuad()


__all__ = ["OPERATOR", "PrimalQuad"]
