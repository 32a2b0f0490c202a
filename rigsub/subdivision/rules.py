"""The vocabulary of stencils: a scheme at one valence is exact data built from these operators."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from fractions import Fraction

from rigsub.exact.cyclotomic import Exact
from rigsub.kernel.balls import Rational
from rigsub.subdivision.lattice import CenterKind, LatticeKind


@dataclass(frozen=True)
class VertexStencil:
    """New position of an old vertex: weights of the vertex, of each edge neighbour, of each face-diagonal neighbour."""

    center: Exact
    edge: Exact
    diagonal: Exact = Rational(0)


@dataclass(frozen=True)
class EdgeStencil:
    """New point on an old edge: weight of each endpoint and of each other corner ("wing") of the two adjacent faces."""

    endpoint: Exact
    wing: Exact


@dataclass(frozen=True)
class FaceCornerStencil:
    """New point of a face next to corner i: ``weights[m]`` is the weight of corner i+m (counter-clockwise)."""

    weights: tuple[Exact, ...]


@dataclass(frozen=True)
class PrimalSplit:
    """Quadrisection: every face splits into four; vertex, edge (and, on squares, face) points by stencils.

    ``extraordinary_vertex`` applies at the centre, ``regular_vertex`` at every other vertex.
    """

    regular_vertex: VertexStencil
    extraordinary_vertex: VertexStencil
    edge: EdgeStencil
    face_corner: Exact | None = None


@dataclass(frozen=True)
class DualSplit:
    """Doo–Sabin refinement: one new point per (face, corner); new faces for old faces, edges and vertices.

    ``extraordinary_face`` applies to the central face, ``regular_face`` to every other face.
    """

    regular_face: FaceCornerStencil
    extraordinary_face: FaceCornerStencil


@dataclass(frozen=True)
class DualCentroid:
    """The net of face midpoints: one new point per face (the centroid of its corners), one new face per vertex."""


Operator = PrimalSplit | DualSplit | DualCentroid


@dataclass(frozen=True)
class EigenvalueReplacement:
    """In Fourier block ``block`` (and its conjugate), every root x of ``target`` becomes ``image``(x), keeping
    every eigenvector (umlauf2005 Procedure 6.4).

    ``target`` (monic, coefficients low to high) must divide the block's
    characteristic polynomial with simple roots that it shares with no other
    factor; ``image`` is a polynomial. Replacing one rational eigenvalue old by
    new is target (-old, 1), image (new,).
    """

    block: int
    target: tuple[Exact, ...]
    image: tuple[Exact, ...]


@dataclass(frozen=True)
class SchemeRules:
    """A scheme instantiated at one valence: lattice, central element, neighbourhood radius, and one step of operators.

    The subdivision matrix acts on the labels of norm at most ``radius`` (the
    neighbourhood whose regular part determines one ring of the
    characteristic map, umlauf2000 §2).
    """

    name: str
    lattice: LatticeKind
    center: CenterKind
    valence: int
    radius: Fraction
    steps: tuple[Operator, ...]
    tuning: tuple[EigenvalueReplacement, ...] = ()


def regular_version(rules: SchemeRules) -> SchemeRules:
    """The same stencils on the regular lattice: regular valence, the regular rule also at the centre."""
    steps: list[Operator] = []
    for op in rules.steps:
        if isinstance(op, PrimalSplit):
            steps.append(dataclasses.replace(op, extraordinary_vertex=op.regular_vertex))
        elif isinstance(op, DualSplit):
            steps.append(dataclasses.replace(op, extraordinary_face=op.regular_face))
        else:
            steps.append(op)
    valence = 6 if rules.lattice is LatticeKind.TRIANGLE else 4
    return dataclasses.replace(
        rules, valence=valence, radius=Fraction(8), steps=tuple(steps), name=rules.name + "/regular", tuning=()
    )
