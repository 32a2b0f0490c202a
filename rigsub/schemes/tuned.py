"""Tuned schemes: a base scheme with eigenvalues replaced and eigenvectors kept (umlauf2005 Procedure 6.4)."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

from flint import fmpq

from rigsub.kernel.errors import SchemeError
from rigsub.schemes.base import Scheme
from rigsub.subdivision.fourier import fourier_block
from rigsub.subdivision.matrix import build_subdivision_matrix
from rigsub.subdivision.rules import EigenvalueReplacement, Rules


@dataclass(frozen=True)
class ReplaceEigenvalue:
    """In block ``block``: the simple rational eigenvalue ``old`` becomes ``new``."""

    block: int
    old: fmpq
    new: fmpq

    def at(self, rules: Rules) -> EigenvalueReplacement:
        """The replacement at one valence: in block ``block``, the root ``old`` of z - old becomes ``new`` (umlauf2005
        Procedure 6.4)."""
        return EigenvalueReplacement(self.block, (-self.old, fmpq(1)), (self.new,))

    def describe(self) -> str:
        """A short text naming the tuning, e.g. ``block1:1/2->3/5`` (part of the scheme's parameters)."""
        return f"block{self.block}:{self.old}->{self.new}"


@dataclass(frozen=True)
class SwapRoots:
    """In block ``block``: exchange the two eigenvalues of the 2 x 2 diagonal block that contains the sector
    point ``point`` (chart coordinates in lattice units), e.g. the ring-1 block of Catmull–Clark."""

    block: int
    point: tuple[int, int]

    def at(self, rules: Rules) -> EigenvalueReplacement:
        """The replacement at one valence: the exact quadratic of the 2 x 2 diagonal block holding ``point`` in block
        ``block`` of the untuned matrix, each root x mapped to trace - x (the other root); SchemeError when that
        diagonal block is not 2 x 2."""
        from rigsub.subdivision.lattice import UNIT

        matrix = build_subdivision_matrix(dataclasses.replace(rules, tuning=()))
        block = fourier_block(matrix, self.block)
        k = matrix.sector_labels.index((self.point[0] * UNIT, self.point[1] * UNIT))
        component = next(c for c in block.block_triangular_components() if k in c)
        if len(component) != 2:
            raise SchemeError(
                f"the diagonal block of point {self.point} is {len(component)} x {len(component)}, not 2 x 2"
            )
        quadratic = block.submatrix(component).charpoly()
        trace = -quadratic.coeffs[1]
        return EigenvalueReplacement(self.block, quadratic.coeffs, (trace, fmpq(-1)))

    def describe(self) -> str:
        """A short text naming the tuning, e.g. ``block1:swap(1, 0)`` (part of the scheme's parameters)."""
        return f"block{self.block}:swap{self.point}"


class Tuned(Scheme):
    """``base`` with eigenvalues replaced in some blocks (and their conjugates), eigenvectors kept.

    The characteristic map of the tuned scheme is the map of whichever
    eigenvector of block 1 becomes subdominant; with an eigenvector other than
    the base's subdominant one this gives controlled negative examples.
    """

    def __init__(self, base: Scheme, changes: Sequence[ReplaceEigenvalue | SwapRoots]) -> None:
        self.base = base
        self.changes = tuple(changes)
        self.name = base.name + "+tuned"
        self.patch_layout = base.patch_layout
        self.summary = f"{base.name} with eigenvalues replaced (Procedure 6.4)"
        super().__init__({})

    def canonical_params(self) -> dict[str, str]:
        params = dict(self.base.canonical_params())
        params["tuning"] = ",".join(c.describe() for c in self.changes)
        return params

    def rules(self, n: int) -> Rules:
        base = self.base.rules(n)
        return dataclasses.replace(
            base, name=self.label(), tuning=base.tuning + tuple(c.at(base) for c in self.changes)
        )


__all__ = ["ReplaceEigenvalue", "SwapRoots", "Tuned"]
