"""Dual refinement of quadrilateral nets (Doo–Sabin type): one new point per (face, corner)."""

from __future__ import annotations

from fractions import Fraction
from typing import ClassVar

from rigsub.subdivision.lattice import UNIT, CenterKind, Label, LatticeKind
from rigsub.subdivision.mesh import Face, Mesh
from rigsub.subdivision.operators import Stencil, Table, add, checked_table

H = UNIT // 2


class DualQuad:
    """The new point of a quadrilateral face next to its corner i: corner * (corner i) + adjacent * (corners i +- 1)
    + opposite * (corner i + 2); new faces for old faces, edges and vertices. The central n-gon's points are
    stated by the scheme (an n-gon has no regular face rule)."""

    name: ClassVar[str] = "dual-quad"
    lattice: ClassVar[LatticeKind] = LatticeKind.QUAD
    center: ClassVar[CenterKind] = CenterKind.FACE
    regular_valence: ClassVar[int] = 4
    layout: ClassVar[dict[str, tuple[str, ...]]] = {"face": ("corner", "adjacent", "opposite")}
    refinement: ClassVar[str] = "dual"
    multiplicity: ClassVar[dict[str, dict[str, int]]] = {"face": {"corner": 1, "adjacent": 2, "opposite": 1}}
    default_radius: ClassVar[Fraction] = Fraction(5, 2)

    def refine(
        self, table: Table, mesh: Mesh, limit: int, with_faces: bool
    ) -> tuple[Mesh | None, dict[Label, Stencil]]:
        """One Doo–Sabin type step: a new point per corner of every face, the corner, adjacent and opposite weights on
        the old face's corners (the central n-gon's corners by the scheme's stated rule at other valences)."""
        face_rule = checked_table(table, self.layout, self.name)["face"]
        weights = (face_rule["corner"], face_rule["adjacent"], face_rule["opposite"], face_rule["adjacent"])
        ch = mesh.charts
        stencils: dict[Label, Stencil] = {}
        corner_point: dict[tuple[int, Label], Label] = {}
        for index, face in enumerate(mesh.faces):
            k = len(face)
            central = ch.spans_center(face)
            for i, corner in enumerate(face):
                if central:
                    position = ch.combination((corner,), (1,))
                else:
                    numerators = [1] * k
                    numerators[i] += k
                    position = ch.combination(face, numerators, k)
                corner_point[(index, corner)] = position
                if ch.norm(position) <= limit and k == 4:
                    st: Stencil = {}
                    for m, weight in enumerate(weights):
                        add(st, face[(i + m) % 4], weight)
                    stencils[position] = st
        if not with_faces:
            return None, stencils
        faces: list[Face] = [tuple(corner_point[(i, c)] for c in f) for i, f in enumerate(mesh.faces)]
        for u, v, left, right in mesh.interior_edges():
            faces.append(
                (corner_point[(right, v)], corner_point[(left, v)], corner_point[(left, u)], corner_point[(right, u)])
            )
        for v in mesh.vertices():
            star = mesh.star(v)
            if star is not None:
                faces.append(tuple(corner_point[(i, v)] for i in star))
        kept = [f for f in faces if all(p in stencils for p in f)]
        return Mesh(ch, kept), stencils

    def extraordinary(self) -> list[Label]:
        """The corner point next to the central n-gon: its rule reads the n-gon, so a scheme must state it."""
        return [(0, H, H)]


OPERATOR = DualQuad()


__all__ = ["OPERATOR", "DualQuad", "H"]
