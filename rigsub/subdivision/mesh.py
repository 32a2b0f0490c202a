"""Combinatorial meshes of a neighbourhood: faces as counter-clockwise label tuples, stars and edge wings."""

from __future__ import annotations

from collections.abc import Iterable

from rigsub.subdivision.lattice import CENTER, UNIT, CenterKind, Charts, Label, LatticeKind

Face = tuple[Label, ...]


class Mesh:
    """A finite oriented mesh around the centre; near its outer boundary stars and edges are incomplete."""

    __slots__ = ("_edge_face", "_position", "_vertex_face", "charts", "faces")

    def __init__(self, charts: Charts, faces: Iterable[Face]) -> None:
        self.charts = charts
        self.faces: list[Face] = list(faces)
        self._edge_face: dict[tuple[Label, Label], int] = {}
        self._vertex_face: dict[Label, int] = {}
        self._position: dict[tuple[int, Label], int] = {}
        edge_face = self._edge_face
        for index, face in enumerate(self.faces):
            k = len(face)
            for i in range(k):
                edge = (face[i], face[(i + 1) % k])
                if edge in edge_face:
                    raise ValueError(f"edge {edge} appears twice with the same orientation")
                edge_face[edge] = index
                self._vertex_face.setdefault(face[i], index)
                self._position[(index, face[i])] = i

    def vertices(self) -> set[Label]:
        """Every vertex of the mesh (labels of the points of some face)."""
        return set(self._vertex_face)

    def face_containing(self, u: Label, v: Label) -> int | None:
        """The face with the directed edge u -> v (on its counter-clockwise boundary)."""
        return self._edge_face.get((u, v))

    def star(self, vertex: Label) -> list[int] | None:
        """The faces around an interior vertex in counter-clockwise order, or None on the boundary."""
        first = self._vertex_face.get(vertex)
        if first is None:
            return None
        faces = [first]
        current = first
        while True:
            face = self.faces[current]
            i = self._position[(current, vertex)]
            previous = face[i - 1]
            following = self._edge_face.get((vertex, previous))
            if following is None:
                return None
            if following == first:
                return faces
            faces.append(following)
            current = following
            if len(faces) > len(self.faces):
                raise ValueError("star does not close")

    def ring(self, vertex: Label) -> tuple[list[Label], list[Label]] | None:
        """Edge neighbours and face-diagonal neighbours of an interior vertex (counter-clockwise)."""
        star = self.star(vertex)
        if star is None:
            return None
        edge_neighbours = []
        diagonals = []
        for index in star:
            face = self.faces[index]
            i = self._position[(index, vertex)]
            edge_neighbours.append(face[(i + 1) % len(face)])
            if len(face) == 4:
                diagonals.append(face[(i + 2) % 4])
        return edge_neighbours, diagonals

    def valence(self, vertex: Label) -> int | None:
        """The number of faces around an interior vertex, or None on the boundary."""
        star = self.star(vertex)
        return None if star is None else len(star)

    def interior_edges(self) -> list[tuple[Label, Label, int, int]]:
        """Each interior edge once: (u, v, face with u->v, face with v->u)."""
        out = []
        for (u, v), left in self._edge_face.items():
            right = self._edge_face.get((v, u))
            if right is not None and (u, v) < (v, u):
                out.append((u, v, left, right))
        return out

    def edges(self) -> list[tuple[Label, Label]]:
        """Each edge once (interior or boundary)."""
        seen = set()
        out = []
        for u, v in self._edge_face:
            key = (u, v) if (u, v) < (v, u) else (v, u)
            if key not in seen:
                seen.add(key)
                out.append(key)
        return out


def neighbourhood_mesh(kind: LatticeKind, center: CenterKind, valence: int, radius: int) -> Mesh:
    """The regular mesh of ``radius`` rings around one extraordinary vertex (or face) of the given valence."""
    charts = Charts(kind, valence)
    u = UNIT
    h = UNIT // 2
    faces: list[Face] = []
    for s in range(valence):
        canonical = charts.canonical
        if center is CenterKind.VERTEX and kind is LatticeKind.TRIANGLE:
            for a in range(0, radius * u, u):
                for b in range(0, radius * u - a, u):
                    faces.append((canonical(s, a, b), canonical(s, a + u, b), canonical(s, a, b + u)))
                    if a + b <= (radius - 2) * u:
                        faces.append((canonical(s, a + u, b), canonical(s, a + u, b + u), canonical(s, a, b + u)))
        elif center is CenterKind.VERTEX and kind is LatticeKind.QUAD:
            for a in range(0, radius * u, u):
                for b in range(0, radius * u, u):
                    faces.append(
                        (canonical(s, a, b), canonical(s, a + u, b), canonical(s, a + u, b + u), canonical(s, a, b + u))
                    )
        elif center is CenterKind.FACE and kind is LatticeKind.QUAD:
            for a in range(u, (radius + 1) * u, u):
                for b in range(0, (radius + 1) * u, u):
                    faces.append(
                        (
                            canonical(s, a - h, b - h),
                            canonical(s, a + h, b - h),
                            canonical(s, a + h, b + h),
                            canonical(s, a - h, b + h),
                        )
                    )
        else:
            raise ValueError(f"no neighbourhood for a {kind.value} lattice around a {center.value}")
    if center is CenterKind.FACE:
        faces.append(tuple(charts.canonical(s, h, h) for s in range(valence)))
    mesh = Mesh(charts, faces)
    if center is CenterKind.VERTEX and mesh.valence(CENTER) != valence:
        raise AssertionError("centre valence mismatch")
    return mesh


__all__ = ["Face", "Mesh", "neighbourhood_mesh"]
