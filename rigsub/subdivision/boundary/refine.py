"""One step of the boundary rules on a finite part of R_k: the exact stencil of every new point (BGZ Fig. 2, Fig. 5).

Rules (k faces at the boundary vertex c; q_i its neighbour on spoke i; BGZ
§5.1, §5.2):

* Loop (Fig. 2): c -> (1-2 alpha) c + alpha (q_0 + q_k); boundary edge c q
  -> (1-beta) c + beta q; interior edge c q_i -> (1-2 delta-gamma) c + gamma
  q_i + delta (q_(i-1) + q_(i+1)); everything else regular: boundary vertex
  3/4, 1/8, 1/8 (cubic B-spline), boundary edge 1/2, 1/2, interior vertex
  10/16 and 1/16 per neighbour, interior edge 3/8, 3/8, 1/8, 1/8.
* Catmull–Clark (Fig. 5): c and the boundary edges c q as for Loop; interior
  edge c q_i -> eps1 c + gamma q_i + delta1 (q_(i-1) + q_(i+1)) + delta2 (the
  two face-diagonal points next to q_i); face (c, q_i, d_i, q_(i+1)) -> eps2 c
  + eta2 (q_i + q_(i+1)) + eta1 d_i; everything else regular: boundary vertex
  3/4, 1/8, 1/8, boundary edge 1/2, 1/2, interior vertex 9/16, 3/32 per edge
  neighbour, 1/64 per diagonal, interior edge 3/8, 3/8 and 1/16 per wing, face 1/4.

A stencil is produced only from a complete local configuration (a whole star,
an interior edge with both faces), so truncating the mesh loses points near
its rim but never produces a wrong weight.
"""

from __future__ import annotations

from collections.abc import Sequence

from flint import fmpq

from rigsub.exact.cyclotomic import Exact, exact_is_zero, simplify
from rigsub.subdivision.boundary.complex import CENTER, BoundaryComplex, Label
from rigsub.subdivision.boundary.rules import BoundaryRules

Stencil = dict[Label, Exact]
Face = tuple[Label, ...]


def _add(stencil: Stencil, label: Label, weight: Exact) -> None:
    total = simplify(stencil.get(label, fmpq(0)) + weight)
    if exact_is_zero(total):
        stencil.pop(label, None)
    else:
        stencil[label] = total


class Mesh:
    """A finite set of faces of R_k with vertex and edge incidences."""

    __slots__ = ("complex", "edge_faces", "faces", "vertex_faces")

    def __init__(self, cx: BoundaryComplex, faces: Sequence[Face]) -> None:
        self.complex = cx
        self.faces = list(faces)
        self.vertex_faces: dict[Label, list[int]] = {}
        self.edge_faces: dict[tuple[Label, Label], list[int]] = {}
        for index, face in enumerate(self.faces):
            n = len(face)
            for i, v in enumerate(face):
                self.vertex_faces.setdefault(v, []).append(index)
                self.edge_faces.setdefault(_edge(v, face[(i + 1) % n]), []).append(index)

    def boundary_edge(self, u: Label, v: Label) -> bool:
        """An edge along spoke 0 or spoke k (a true boundary edge of R_k, not a truncation rim)."""
        cx = self.complex
        if not (cx.on_boundary(u) and cx.on_boundary(v)):
            return False
        common = {b for b in set(cx.spokes(u)) & set(cx.spokes(v)) if b in (0, cx.k)}
        return bool(common) and abs(cx.norm(u) - cx.norm(v)) == 1


def _edge(u: Label, v: Label) -> tuple[Label, Label]:
    return (u, v) if u <= v else (v, u)


def refine(rules: BoundaryRules, mesh: Mesh, limit: int) -> tuple[dict[Label, Stencil], Mesh]:
    """Apply one subdivision step; the stencils of the new points of norm <= ``limit`` and the refined mesh."""
    cx = mesh.complex
    triangular = cx.triangular
    stencils: dict[Label, Stencil] = {}
    vertex_point: dict[Label, Label] = {}
    for v in mesh.vertex_faces:
        position = v if v == CENTER else (v[0], 2 * v[1], 2 * v[2])
        vertex_point[v] = position
        if cx.norm(position) > limit:
            continue
        st = _vertex_stencil(rules, mesh, v)
        if st is not None:
            stencils[position] = st
    edge_point: dict[tuple[Label, Label], Label] = {}
    for (u, v), faces in mesh.edge_faces.items():
        position = cx.combination((u, v), (1, 1), 1)
        edge_point[(u, v)] = position
        if cx.norm(position) > limit:
            continue
        st = _edge_stencil(rules, mesh, u, v, faces)
        if st is not None:
            stencils[position] = st
    new_faces: list[Face] = []
    for face in mesh.faces:
        if triangular:
            a, b, c = (vertex_point[x] for x in face)
            ab, bc, ca = (edge_point[_edge(face[i], face[(i + 1) % 3])] for i in range(3))
            new_faces += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
            continue
        centre = cx.combination(face, (1, 1, 1, 1), 2)
        if cx.norm(centre) <= limit:
            st = {}
            central = CENTER in face
            for corner in face:
                if not central:
                    weight: Exact = fmpq(1, 4)
                elif corner == CENTER:
                    weight = rules.weight("eps2")
                elif _adjacent_in(face, corner, CENTER):
                    weight = rules.weight("eta2")
                else:
                    weight = rules.weight("eta1")
                _add(st, corner, weight)
            stencils[centre] = st
        for i in range(4):
            prev_edge = edge_point[_edge(face[i - 1], face[i])]
            next_edge = edge_point[_edge(face[i], face[(i + 1) % 4])]
            new_faces.append((vertex_point[face[i]], next_edge, centre, prev_edge))
    kept = [f for f in new_faces if all(x in stencils for x in f)]
    return stencils, Mesh(cx, kept)


def _adjacent_in(face: Face, a: Label, b: Label) -> bool:
    i, j = face.index(a), face.index(b)
    return (i - j) % len(face) in (1, len(face) - 1)


def _boundary_neighbours(cx: BoundaryComplex, v: Label) -> tuple[Label, Label]:
    spoke, x, _ = v
    return (CENTER if x == 1 else (spoke, x - 1, 0)), (spoke, x + 1, 0)


def _vertex_stencil(rules: BoundaryRules, mesh: Mesh, v: Label) -> Stencil | None:
    cx = mesh.complex
    st: Stencil = {}
    if v == CENTER:
        q0, qk = (0, 1, 0), (cx.k, 1, 0)
        if q0 not in mesh.vertex_faces or qk not in mesh.vertex_faces:
            return None
        _add(st, CENTER, 1 - 2 * rules.weight("alpha"))
        _add(st, q0, rules.weight("alpha"))
        _add(st, qk, rules.weight("alpha"))
        return st
    if cx.on_boundary(v):
        neighbours = _boundary_neighbours(cx, v)
        if any(n not in mesh.vertex_faces for n in neighbours):
            return None
        _add(st, v, fmpq(3, 4))
        for n in neighbours:
            _add(st, n, fmpq(1, 8))
        return st
    faces = mesh.vertex_faces[v]
    if len(faces) != (6 if cx.triangular else 4):
        return None
    edge_neighbours: set[Label] = set()
    diagonals: set[Label] = set()
    for index in faces:
        face = mesh.faces[index]
        for corner in face:
            if corner == v:
                continue
            (edge_neighbours if _adjacent_in(face, corner, v) else diagonals).add(corner)
    if cx.triangular:
        _add(st, v, fmpq(10, 16))
        for n in edge_neighbours:
            _add(st, n, fmpq(1, 16))
    else:
        _add(st, v, fmpq(9, 16))
        for n in edge_neighbours:
            _add(st, n, fmpq(3, 32))
        for n in diagonals:
            _add(st, n, fmpq(1, 64))
    return st


def _edge_stencil(rules: BoundaryRules, mesh: Mesh, u: Label, v: Label, faces: list[int]) -> Stencil | None:
    cx = mesh.complex
    st: Stencil = {}
    central = CENTER in (u, v)
    other = v if u == CENTER else u
    if mesh.boundary_edge(u, v):
        if central:
            _add(st, CENTER, 1 - rules.weight("beta"))
            _add(st, other, rules.weight("beta"))
        else:
            _add(st, u, fmpq(1, 2))
            _add(st, v, fmpq(1, 2))
        return st
    if len(faces) != 2:
        return None
    wings = [c for index in faces for c in mesh.faces[index] if c not in (u, v)]
    if cx.triangular:
        if central:
            _add(st, CENTER, 1 - 2 * rules.weight("delta") - rules.weight("gamma"))
            _add(st, other, rules.weight("gamma"))
            for c in wings:
                _add(st, c, rules.weight("delta"))
        else:
            for c in (u, v):
                _add(st, c, fmpq(3, 8))
            for c in wings:
                _add(st, c, fmpq(1, 8))
        return st
    if central:
        _add(st, CENTER, rules.weight("eps1"))
        _add(st, other, rules.weight("gamma"))
        for index in faces:
            face = mesh.faces[index]
            for c in face:
                if c in (u, v):
                    continue
                _add(st, c, rules.weight("delta1") if _adjacent_in(face, c, CENTER) else rules.weight("delta2"))
        return st
    for c in (u, v):
        _add(st, c, fmpq(3, 8))
    for c in wings:
        _add(st, c, fmpq(1, 16))
    return st
