"""The midpoint scheme of order 2 on triangular nets (umlauf2003 §2): refine by edge midpoints, then take the net
of face midpoints twice; the three mesh steps make one step of the scheme."""

from __future__ import annotations

from fractions import Fraction
from typing import ClassVar

from flint import fmpq

from rigsub.exact.cyclotomic import exact_is_zero, simplify
from rigsub.subdivision.lattice import CenterKind, Label, LatticeKind, in_units
from rigsub.subdivision.mesh import Face, Mesh
from rigsub.subdivision.operators import Stencil, Table, add, checked_table
from rigsub.subdivision.operators.primal_split import primal_split

KEEP_AND_MIDPOINTS: Table = {
    "vertex": {"center": fmpq(1), "edge": fmpq(0)},
    "edge": {"endpoint": fmpq(1, 2), "wing": fmpq(0)},
}


class MidpointTriangle:
    """One step: the midpoint split, then two nets of face midpoints (the centroid of each face's corners, one new
    face per vertex). It has no regular weights and no extraordinary rule: it is defined at every valence."""

    name: ClassVar[str] = "midpoint-triangle"
    lattice: ClassVar[LatticeKind] = LatticeKind.TRIANGLE
    center: ClassVar[CenterKind] = CenterKind.VERTEX
    regular_valence: ClassVar[int] = 6
    layout: ClassVar[dict[str, tuple[str, ...]]] = {}
    refinement: ClassVar[str] = "midpoint"
    multiplicity: ClassVar[dict[str, dict[str, int]]] = {}
    default_radius: ClassVar[Fraction] = Fraction(3)

    def refine(
        self, table: Table, mesh: Mesh, limit: int, with_faces: bool
    ) -> tuple[Mesh | None, dict[Label, Stencil]]:
        """One step of the midpoint scheme of order 2 (umlauf2003 §2): refine (keep the vertices, add the edge
        midpoints), then take the net of face midpoints twice; the stencils are the composition of the three steps."""
        checked_table(table, self.layout, self.name)
        levels: list[dict[Label, Stencil]] = []
        current: Mesh | None = mesh
        for k in range(3):
            assert current is not None
            reach = limit + in_units(2 * (2 - k) + 1) if k < 2 else limit
            last = k == 2
            if k == 0:
                current, found = primal_split(KEEP_AND_MIDPOINTS, current, reach, True)
            else:
                current, found = _centroids(current, reach, with_faces or not last)
            levels.append(found)
        return current, _composed(levels)

    def extraordinary(self) -> list[Label]:
        """None: the midpoint scheme is defined at every valence by its construction."""
        return []


def _centroids(mesh: Mesh, limit: int, with_faces: bool) -> tuple[Mesh | None, dict[Label, Stencil]]:
    """The net of face midpoints: one new point per face (the centroid of its corners), one new face per vertex."""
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
                add(st, w, fmpq(1, k))
            stencils[position] = st
    if not with_faces:
        return None, stencils
    faces: list[Face] = []
    for v in mesh.vertices():
        star = mesh.star(v)
        if star is not None:
            faces.append(tuple(centroid[i] for i in star))
    kept = [f for f in faces if all(p in stencils for p in f)]
    return Mesh(ch, kept), stencils


def _composed(levels: list[dict[Label, Stencil]]) -> dict[Label, Stencil]:
    """The stencils of the last level in terms of the first level's old points (points whose chain is incomplete are
    left out)."""
    out: dict[Label, Stencil] = {}
    for target in levels[-1]:
        current: Stencil = {target: fmpq(1)}
        complete = True
        for level in reversed(levels):
            expanded: Stencil = {}
            for label, weight in current.items():
                inner = level.get(label)
                if inner is None:
                    complete = False
                    break
                for old, w in inner.items():
                    expanded[old] = simplify(expanded.get(old, fmpq(0)) + weight * w)
            if not complete:
                break
            current = {k: v for k, v in expanded.items() if not exact_is_zero(v)}
        if complete:
            out[target] = current
    return out


OPERATOR = MidpointTriangle()


__all__ = ["KEEP_AND_MIDPOINTS", "OPERATOR", "MidpointTriangle"]
