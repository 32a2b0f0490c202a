"""One operator applied to a mesh: the refined mesh and the exact stencil of every new point it can complete."""

from __future__ import annotations

from flint import fmpq

from rigsub.exact.cyclotomic import Exact, exact_is_zero, simplify
from rigsub.subdivision.lattice import CENTER, Label
from rigsub.subdivision.mesh import Face, Mesh
from rigsub.subdivision.rules import DualCentroid, DualSplit, FaceCornerStencil, Operator, PrimalSplit

Stencil = dict[Label, Exact]
"""New point = sum of weight * old point, keyed by old labels."""


def _add(stencil: Stencil, label: Label, weight: Exact) -> None:
    old = stencil.get(label)
    total = weight if old is None else old + weight
    if type(total) is not fmpq:
        total = simplify(total)
    if exact_is_zero(total):
        stencil.pop(label, None)
    else:
        stencil[label] = total


def refine(
    operator: Operator, mesh: Mesh, limit: int, with_faces: bool = True
) -> tuple[Mesh | None, dict[Label, Stencil]]:
    """Apply one operator; return the new points of norm <= ``limit`` (units of 1/UNIT) with complete stencils.

    A stencil is computed only from a complete local configuration (an
    interior vertex star, an edge with both faces, a whole face), so
    truncating the mesh can lose points near its boundary but never produces
    a wrong weight. With ``with_faces`` the refined mesh (restricted to the
    kept points) is returned too.
    """
    if isinstance(operator, PrimalSplit):
        stencils, faces = _primal_split(operator, mesh, limit, with_faces)
    elif isinstance(operator, DualSplit):
        stencils, faces = _dual_split(operator, mesh, limit, with_faces)
    elif isinstance(operator, DualCentroid):
        stencils, faces = _dual_centroid(mesh, limit, with_faces)
    else:
        raise TypeError(f"unknown operator {operator!r}")
    if not with_faces:
        return None, stencils
    kept = [f for f in faces if all(v in stencils for v in f)]
    return Mesh(mesh.charts, kept), stencils


def _primal_split(op: PrimalSplit, mesh: Mesh, limit: int, with_faces: bool) -> tuple[dict[Label, Stencil], list[Face]]:
    ch = mesh.charts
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
        rule = op.extraordinary_vertex if v == CENTER else op.regular_vertex
        st: Stencil = {}
        _add(st, v, rule.center)
        for w in edge_neighbours:
            _add(st, w, rule.edge)
        for w in diagonals:
            _add(st, w, rule.diagonal)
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
        _add(st, u, op.edge.endpoint)
        _add(st, v, op.edge.endpoint)
        for index in (left, right):
            for w in mesh.faces[index]:
                if w != u and w != v:
                    _add(st, w, op.edge.wing)
        stencils[position] = st
    faces: list[Face] = []
    for face in mesh.faces:
        k = len(face)
        if k == 4:
            if op.face_corner is None:
                raise ValueError("a quadrisection of squares needs a face-point weight")
            centre = ch.combination(face, (1, 1, 1, 1), 2)
            if ch.norm(centre) <= limit:
                st = {}
                for w in face:
                    _add(st, w, op.face_corner)
                stencils[centre] = st
            if with_faces:
                for i in range(4):
                    prev_edge = edge_point[(face[i - 1], face[i])]
                    next_edge = edge_point[(face[i], face[(i + 1) % 4])]
                    faces.append((vertex_point[face[i]], next_edge, centre, prev_edge))
        elif k == 3:
            if with_faces:
                a, b, c = (vertex_point[x] for x in face)
                ab, bc, ca = (
                    edge_point[(face[0], face[1])],
                    edge_point[(face[1], face[2])],
                    edge_point[(face[2], face[0])],
                )
                faces += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        else:
            raise ValueError(f"quadrisection of a {k}-gon")
    return stencils, faces


def _corner_stencil(face: Face, corner: int, rule: FaceCornerStencil) -> Stencil:
    k = len(face)
    if len(rule.weights) != k:
        raise ValueError(f"face rule has {len(rule.weights)} weights for a {k}-gon")
    st: Stencil = {}
    for m, weight in enumerate(rule.weights):
        _add(st, face[(corner + m) % k], weight)
    return st


def _dual_split(op: DualSplit, mesh: Mesh, limit: int, with_faces: bool) -> tuple[dict[Label, Stencil], list[Face]]:
    ch = mesh.charts
    stencils: dict[Label, Stencil] = {}
    corner_point: dict[tuple[int, Label], Label] = {}
    for index, face in enumerate(mesh.faces):
        k = len(face)
        central = ch.spans_center(face)
        rule = op.extraordinary_face if central else op.regular_face
        for i, corner in enumerate(face):
            if central:
                position = ch.combination((corner,), (1,))
            else:
                weights = [1] * k
                weights[i] += k
                position = ch.combination(face, weights, k)
            corner_point[(index, corner)] = position
            if ch.norm(position) <= limit:
                stencils[position] = _corner_stencil(face, i, rule)
    faces: list[Face] = []
    if with_faces:
        faces = [tuple(corner_point[(i, c)] for c in f) for i, f in enumerate(mesh.faces)]
        for u, v, left, right in mesh.interior_edges():
            faces.append(
                (corner_point[(right, v)], corner_point[(left, v)], corner_point[(left, u)], corner_point[(right, u)])
            )
        for v in mesh.vertices():
            star = mesh.star(v)
            if star is not None:
                faces.append(tuple(corner_point[(i, v)] for i in star))
    return stencils, faces


def _dual_centroid(mesh: Mesh, limit: int, with_faces: bool) -> tuple[dict[Label, Stencil], list[Face]]:
    ch = mesh.charts
    stencils: dict[Label, Stencil] = {}
    centroid: dict[int, Label] = {}
    for index, face in enumerate(mesh.faces):
        k = len(face)
        position = ch.combination(face, (1,) * k, k)
        centroid[index] = position
        if ch.norm(position) <= limit:
            st: Stencil = {}
            for w in face:
                _add(st, w, fmpq(1, k))
            stencils[position] = st
    faces: list[Face] = []
    if with_faces:
        for v in mesh.vertices():
            star = mesh.star(v)
            if star is not None:
                faces.append(tuple(centroid[i] for i in star))
    return stencils, faces
