"""The symmetries of a subdivision matrix, each telling the spectral and map stages which blocks S splits into.

A symmetry (``Symmetry``) knows its blocks (the exact matrices whose spectra make up S's), how often each block's
eigenvalues occur in S and which blocks hold an eigenvalue's partners; the shared spectral stage
(``analysis.blocks``) asks it for nothing else. Two implementations: the rotation group of an interior vertex
(``rotation``: Fourier blocks over Q(zeta_n)) and the reflection of a boundary vertex (``reflection``: the
symmetric and antisymmetric parts). A rotation group also knows (``RotationMaps``) which block is expected to hold
the subdominant eigenvalue and how an eigenvector of that block becomes the characteristic map's control net;
nothing outside it knows that these are blocks 1 and n - 1.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Protocol

from flint import acb

from rigsub.exact.cyclotomic import Exact
from rigsub.exact.linalg import ExactMatrix
from rigsub.exact.symbol import SymbolSpectrum
from rigsub.kernel.vocabulary import Symmetry as SymmetryKind
from rigsub.subdivision.lattice import Label

Point = tuple[int, int]


class Symmetry(Protocol):
    """The block structure of one subdivision matrix."""

    kind: SymmetryKind
    n: int
    """The valence n of an interior vertex, or the number k of faces at a boundary vertex."""
    unit_block: int
    """The block that holds the dominant eigenvalue 1 (its eigenvector, the constant vector, is invariant)."""
    split_rational: bool
    """Whether the spectral stage splits rational eigenvalues off exactly (rigsub.exact.eigen.certified_spectrum)."""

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

    def family(self) -> SymbolSpectrum | None:
        """The exact factorisation of the blocks' symbol, when the blocks are one family B(omega) (but where they
        ``depart``); else None."""
        ...

    def family_at(self, j: int) -> SymbolSpectrum | None:
        """The exact factorisation of a symbol B_j whose value at block j's root of unity is block j; else None."""
        ...


class RotationMaps(Symmetry, Protocol):
    """A symmetry whose one subdominant block's eigenvector makes the characteristic map (the rotation group)."""

    subdominant_block: int
    """The block whose eigenvalue of largest modulus must be the subdominant lambda."""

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
