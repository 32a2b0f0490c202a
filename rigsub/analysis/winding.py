"""Zorin's index test: the winding number of the characteristic ring's outer boundary around 0.

The outer boundary of the ring (u + v = 2 on triangles, max(u, v) = 2 on
squares) is n rotated copies of the boundary curve C_0 of the normalised
segment, so its winding number is n * (change of arg along C_0) / 2 pi, an
integer. C_0 is cut into Bézier pieces whose control points lie in an open
half-plane through 0 (then the piece avoids 0 and its change of argument is
the principal argument of end/start); a regular map whose boundary winds
once is injective.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from flint import arb, fmpq

from rigsub.analysis.budget import pay
from rigsub.analysis.characteristic import CharacteristicMap, Patch
from rigsub.exact.bernstein import BezierCurve, TensorBezier, TriBezier
from rigsub.kernel.limits import WINDING_PIECE_STEPS
from rigsub.kernel.truth import Truth
from rigsub.subdivision.patches import Point


@dataclass(frozen=True)
class BoundaryEdge:
    """An edge of a ring cell on the outer boundary, oriented from the ray E_0 towards the ray E_1."""

    patch: int
    start: Point
    end: Point


@dataclass(frozen=True)
class WindingProof:
    truth: Truth
    winding: arb | None
    pieces: tuple[tuple[int, Fraction, Fraction], ...]
    reason: str


def outer_edges(patches: tuple[Patch, ...]) -> list[BoundaryEdge]:
    """The cell edges on the outer boundary of the segment, chained from the ray E_0 to the ray E_1."""

    def norm(p: Point) -> int:
        return p[0] + p[1] if len(patches[0].cell) == 3 else max(p)

    outer = max(norm(c) for patch in patches for c in patch.cell)
    edges = []
    for k, patch in enumerate(patches):
        corners = patch.cell
        for a in range(len(corners)):
            b = (a + 1) % len(corners)
            if norm(corners[a]) == outer and norm(corners[b]) == outer:
                edges.append((k, corners[a], corners[b]))
    chain: list[BoundaryEdge] = []
    unused = list(edges)
    current = next(p for _, a, b in edges for p in (a, b) if p[1] == 0)
    while unused:
        for item in unused:
            index, first, second = item
            if current in (first, second):
                other = second if current == first else first
                chain.append(BoundaryEdge(index, current, other))
                unused.remove(item)
                current = other
                break
        else:
            raise ValueError("outer boundary is not a chain")
    return chain


def edge_curve(patch: Patch, start: Point, end: Point) -> BezierCurve:
    """The piece restricted to one edge of its cell, parametrised from ``start`` to ``end``."""
    a, b = patch.cell.index(start), patch.cell.index(end)
    bezier = patch.bezier
    if isinstance(bezier, TriBezier):
        return bezier.edge(a, b)
    assert isinstance(bezier, TensorBezier)
    curves = {(0, 1): bezier.edge_u(0), (3, 2): bezier.edge_u(1), (0, 3): bezier.edge_v(0), (1, 2): bezier.edge_v(1)}
    if (a, b) in curves:
        return curves[(a, b)]
    return curves[(b, a)].reversed()


def _in_half_plane(curve: BezierCurve) -> bool:
    direction = (curve.coeffs[0] + curve.coeffs[-1]).conjugate()
    return all((direction * c).real > 0 for c in curve.coeffs)


def prove_winding(cm: CharacteristicMap, depth: int) -> WindingProof:
    """Enclose the winding number of the outer boundary; certified when it is provably +1 or -1."""
    total = arb(0)
    pieces: list[tuple[int, Fraction, Fraction]] = []
    for e, edge in enumerate(outer_edges(cm.patches)):
        stack = [(edge_curve(cm.patches[edge.patch], edge.start, edge.end), Fraction(0), Fraction(1), 0)]
        while stack:
            curve, t0, t1, level = stack.pop()
            if _in_half_plane(curve):
                if not pay(WINDING_PIECE_STEPS):
                    return WindingProof(Truth.UNKNOWN, None, tuple(pieces), "the winding pieces exceed the budget")
                total += (curve.coeffs[-1] / curve.coeffs[0]).arg()
                pieces.append((e, t0, t1))
                continue
            if level >= depth:
                return WindingProof(
                    Truth.UNKNOWN,
                    None,
                    tuple(pieces),
                    f"boundary piece [{t0}, {t1}] of edge {e} not separated from 0 at depth {depth}",
                )
            left, right = curve.split(fmpq(1, 2))
            mid = (t0 + t1) / 2
            stack.append((right, mid, t1, level + 1))
            stack.append((left, t0, mid, level + 1))
    winding = total * cm.valence / (2 * arb.pi())
    for target in (1, -1):
        if abs(winding - target) < arb(1) / 2:
            return WindingProof(
                Truth.TRUE,
                winding,
                tuple(pieces),
                f"the outer boundary winds {target:+d} times around 0 ({len(pieces)} pieces)",
            )
    floor = winding.mid().floor().unique_fmpz() if winding.rad() < 0.25 else None
    if floor is not None:
        nearest = int(floor)
        for k in (nearest, nearest + 1):
            if abs(winding - k) < arb(1) / 2 and abs(k) != 1:
                return WindingProof(
                    Truth.FALSE,
                    winding,
                    tuple(pieces),
                    f"the outer boundary winds {k} times around 0, not once: not injective",
                )
    return WindingProof(Truth.UNKNOWN, winding, tuple(pieces), "winding number not pinned to an integer")


__all__ = ["BoundaryEdge", "WindingProof", "edge_curve", "outer_edges", "prove_winding"]
