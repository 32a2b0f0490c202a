"""Primal quadrisection of quadrilateral nets (Catmull–Clark type): vertex, edge and face points by stencils."""

from __future__ import annotations

from fractions import Fraction
from typing import ClassVar

from rigsub.subdivision.lattice import CENTER, CenterKind, Label, LatticeKind
from rigsub.subdivision.mesh import Mesh
from rigsub.subdivision.operators import Stencil, Table, checked_table
from rigsub.subdivision.operators.primal_split import primal_split


class PrimalQuad:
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

    def refine(
        self, table: Table, mesh: Mesh, limit: int, with_faces: bool
    ) -> tuple[Mesh | None, dict[Label, Stencil]]:
        """One quadrisection step of a quad mesh (Catmull–Clark type): vertex, edge and face points by the regular
        stencils."""
        return primal_split(checked_table(table, self.layout, self.name), mesh, limit, with_faces)

    def extraordinary(self) -> list[Label]:
        """The centre: its rule reads its n edge and diagonal neighbours, so a scheme states it at valences other than
        4."""
        return [CENTER]


OPERATOR = PrimalQuad()


__all__ = ["OPERATOR", "PrimalQuad"]
