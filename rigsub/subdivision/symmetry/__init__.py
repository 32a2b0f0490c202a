"""The symmetries of a subdivision matrix, each telling the spectral and map stages which blocks S splits into.

A symmetry knows its blocks (the exact matrices whose spectra make up S's), how often each block's eigenvalues
occur in S, which block is expected to hold the subdominant eigenvalue and which blocks hold it with its partner,
and how an eigenvector of that block becomes the characteristic map's control net. Nothing outside a symmetry
knows that, for the rotation group, these are blocks 1 and n - 1.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Protocol

from flint import acb

from rigsub.exact.cyclotomic import Exact
from rigsub.exact.linalg import ExactMatrix
from rigsub.kernel.vocabulary import Symmetry as SymmetryKind
from rigsub.subdivision.lattice import Label

Point = tuple[int, int]


class Symmetry(Protocol):
    """The block structure of one subdivision matrix."""

    kind: SymmetryKind
    unit_block: int
    """The block that holds the dominant eigenvalue 1 (its eigenvector, the constant vector, is invariant)."""
    subdominant_block: int
    """The block whose eigenvalue of largest modulus must be the subdominant lambda."""

    def blocks(self) -> Sequence[int]:
        """The blocks whose spectra, with their copies, make up S's."""
        ...

    def copies(self, j: int) -> int:
        """How often block j's eigenvalues occur in S."""
        ...

    def orbit(self, j: int) -> tuple[int, ...]:
        """Block j and the blocks holding its eigenvalues' partners (conjugates), in increasing order."""
        ...

    def exact_block(self, j: int) -> ExactMatrix:
        """Block j exactly."""
        ...

    def exact_control(self, vector: Sequence[Exact], point: Point) -> Exact:
        """One control point from an exact eigenvector of the subdominant block."""
        ...

    def control_net(self, vector: Sequence[acb], points: Iterable[Point]) -> dict[Point, acb]:
        """The characteristic map's control points at chart-0 points, from an eigenvector of the subdominant block."""
        ...

    def label_of(self, point: Point) -> Label:
        """The canonical label of a chart-0 point."""
        ...


__all__ = ["Point", "Symmetry"]
