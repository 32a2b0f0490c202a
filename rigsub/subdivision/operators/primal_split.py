"""The mesh step shared by the primal quadrisections: vertex points, edge points and (on squares) face points."""

from __future__ import annotations

from typing import ClassVar

from rigsub.subdivision.lattice import CENTER, Label
from rigsub.subdivision.mesh import Face, Mesh
from rigsub.subdivision.operators import Stencil, Table, add, checked_table


def primal_split(table: Table, mesh: Mesh, limit: int, with_faces: bool) -> tuple[Mesh | None, dict[Label, Stencil]]:
    """Quadrisection: the new vertex point of v is center * v + edge * (edge neighbours) + diagonal * (face-diagonal
    neighbours); the new edge point of uv is endpoint * (u, v) + wing * (the other corners of its two faces); on
    squares the new face point is corner * (each corner). New points are labelled by doubled coordinates."""
    ch = mesh.charts
    vertex, edge = table["vertex"], table["edge"]
    diagonal = vertex.get("diagonal")
    face_corner = table["face"]["corner"] if "face" in table else None
    stencils: dict[Label, Stencil] = {}
    vertex_point: dict[Label, Label] = {}
    for v in mesh.vertices():
        position = ch.combination((v,), (2,))
        vertex_point[v] = position
        if ch.norm(position) > limit:
            continue
        ring = mesh.ring(v)
        if ring is None:
            continue
        edge_neighbours, diagonals = ring
        st: Stencil = {}
        add(st, v, vertex["center"])
        for w in edge_neighbours:
            add(st, w, vertex["edge"])
        if diagonal is not None:
            for w in diagonals:
                add(st, w, diagonal)
        stencils[position] = st
    edge_point: dict[tuple[Label, Label], Label] = {}
    for u, v in mesh.edges():
        position = ch.combination((u, v), (1, 1))
        edge_point[(u, v)] = edge_point[(v, u)] = position
    for u, v, left, right in mesh.interior_edges():
        position = edge_point[(u, v)]
        if ch.norm(position) > limit:
            continue
        st = {}
        add(st, u, edge["endpoint"])
        add(st, v, edge["endpoint"])
        for index in (left, right):
            for w in mesh.faces[index]:
                if w != u and w != v:
                    add(st, w, edge["wing"])
        stencils[position] = st
    faces: list[Face] = []
    for face in mesh.faces:
        if len(face) == 4:
            assert face_corner is not None
            centre = ch.combination(face, (1, 1, 1, 1), 2)
            if ch.norm(centre) <= limit:
                st = {}
                for w in face:
                    add(st, w, face_corner)
                stencils[centre] = st
            if with_faces:
                for i in range(4):
                    prev_edge = edge_point[(face[i - 1], face[i])]
                    next_edge = edge_point[(face[i], face[(i + 1) % 4])]
                    faces.append((vertex_point[face[i]], next_edge, centre, prev_edge))
        elif with_faces:
            a, b, c = (vertex_point[x] for x in face)
            ab, bc, ca = (
                edge_point[(face[0], face[1])],
                edge_point[(face[1], face[2])],
                edge_point[(face[2], face[0])],
            )
            faces += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    if not with_faces:
        return None, stencils
    kept = [f for f in faces if all(v in stencils for v in f)]
    return Mesh(ch, kept), stencils


class PrimalSplitOperator:
    """The refinement and the extraordinary points shared by the primal operators (their stencil layouts differ):
    one primal split by the regular stencils; the extraordinary vertex's rule is stated by the scheme."""

    name: ClassVar[str]
    layout: ClassVar[dict[str, tuple[str, ...]]]

    def refine(
        self, table: Table, mesh: Mesh, limit: int, with_faces: bool
    ) -> tuple[Mesh | None, dict[Label, Stencil]]:
        """One primal split (quadrisection) of the mesh: every new point by the regular stencils."""
        return primal_split(checked_table(table, self.layout, self.name), mesh, limit, with_faces)

    def extraordinary(self) -> list[Label]:
        """The centre: its rule reads all its neighbours, so a scheme states it at valences other than the regular
        one."""
        return [CENTER]


__all__ = ["PrimalSplitOperator", "primal_split"]
