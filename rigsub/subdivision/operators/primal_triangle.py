"""Primal quadrisection of triangular nets (Loop type): vertex points and edge points by their stencils."""

from __future__ import annotations

from fractions import Fraction
from typing import ClassVar

from rigsub.subdivision.lattice import CENTER, CenterKind, Label, LatticeKind
from rigsub.subdivision.mesh import Mesh
from rigsub.subdivision.operators import Stencil, Table, checked_table
from rigsub.subdivision.operators.primal_split import primal_split


class PrimalTriangle:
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

    def refine(
        self, table: Table, mesh: Mesh, limit: int, with_faces: bool
    ) -> tuple[Mesh | None, dict[Label, Stencil]]:
        """One quadrisection step of a triangle mesh (Loop type): vertex and edge points by the regular stencils."""
        return primal_split(checked_table(table, self.layout, self.name), mesh, limit, with_faces)

    def extraordinary(self) -> list[Label]:
        """The centre: its rule reads its n neighbours, so a scheme states it at valences other than 6."""
        return [CENTER]


OPERATOR = PrimalTriangle()


__all__ = ["OPERATOR", "PrimalTriangle"]
