"""What a scheme is at one valence: a refinement operator with its regular stencils, the stated rows of S at the
new points near the extraordinary element, optional tuning, and the rules whose eigenvectors tuned rows keep (data,
not code paths).

The same data is the certificate's definition (rigsub.kernel.model.Definition): the checker rebuilds S from it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from math import isqrt

from flint import fmpq

from rigsub.exact.cyclotomic import CyclotomicField, Exact
from rigsub.kernel.errors import SchemeError
from rigsub.kernel.limits import MAX_EXPANDED_WEIGHTS
from rigsub.subdivision.circulant import Circulant
from rigsub.subdivision.lattice import CENTER, UNIT, CenterKind, Label, LatticeKind

Row = dict[Label, Exact]
"""A row of S: old label -> exact weight."""

H = UNIT // 2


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


Stencils = tuple[tuple[str, tuple[tuple[str, fmpq], ...]], ...]
"""Regular stencils in hashable form: ((stencil name, ((weight name, weight), ...)), ...)."""


def stencils(table: Mapping[str, Mapping[str, fmpq]]) -> Stencils:
    """Regular stencils from a table {name: {weight name: weight}} (sorted, hashable)."""
    return tuple(
        (name, tuple(sorted((k, fmpq(w)) for k, w in weights.items()))) for name, weights in sorted(table.items())
    )


@dataclass(frozen=True)
class Rules:
    """A scheme instantiated at one valence.

    ``operator`` names a refinement operator (rigsub.subdivision.operators) whose ``regular`` stencils act on the
    regular lattice; ``stated`` gives the rows of S at the new points (sector 0, or the centre) whose rules
    involve the extraordinary element or differ from the regular ones; ``radius`` bounds the neighbourhood S acts
    on (the regular part around it determines one ring of the characteristic map, umlauf2000 §2); ``circulant``
    adds to stated rows weights at every sector's copy of one point in frequency form (rigsub.subdivision.circulant:
    the n-gon rule of a dual scheme), whose Fourier blocks then cost O(1) each.
    """

    name: str
    operator: str
    lattice: LatticeKind
    center: CenterKind
    valence: int
    radius: Fraction
    regular: Stencils
    stated: tuple[tuple[Label, tuple[tuple[Label, Exact], ...]], ...] = field(default=(), compare=False)
    tuning: tuple[EigenvalueReplacement, ...] = field(default=(), compare=False)
    circulant: tuple[Circulant, ...] = field(default=(), compare=False)
    """Parts of stated rows in frequency form: each adds weight w_m at (m, *at) of every sector m to the stated row
    of its point (whose listed weights avoid those points)."""
    keeps: Rules | None = field(default=None, compare=False)
    """Rules at the same valence with the same operator, stencils and radius whose dominant and subdominant
    eigenvectors these claim to keep (umlauf2005 Procedure 6.4): where that is proved, the characteristic map is
    theirs (rigsub.analysis.kept)."""

    def regular_table(self) -> dict[str, dict[str, fmpq]]:
        """The regular stencils as {stencil name: {weight name: exact weight}}."""
        return {name: dict(weights) for name, weights in self.regular}

    def stated_rows(self) -> dict[Label, Row]:
        """The scheme's stated rows as {new point: {old point: exact weight}}, circulant parts expanded (their n
        weights in Q(zeta_n) built here: O(n phi(n)) once per valence)."""
        rows = {label: dict(row) for label, row in self.stated}
        n = self.valence
        size = n * CyclotomicField.of(n).degree * len(self.circulant)
        if size > MAX_EXPANDED_WEIGHTS:
            always = isqrt(MAX_EXPANDED_WEIGHTS // max(len(self.circulant), 1))
            raise SchemeError(
                f"{self.name} at valence {n}: its n-gon rule's {n} weights in Q(zeta_{n}) would be built for the exact "
                f"checks of S ({size:.1e} rationals), more than {MAX_EXPANDED_WEIGHTS:.0e} (the checker's bound too); "
                f"every valence up to {always} is within it"
            )
        for part in self.circulant:
            row = rows.get(part.point)
            if row is None:
                raise SchemeError(f"{self.name}: a circulant part of the row of {part.point}, which is not stated")
            if any(old[1:] == part.at for old in row if old != CENTER):
                raise SchemeError(
                    f"{self.name}: the row of {part.point} lists a weight at a point of its circulant part"
                )
            row.update(part.entries(self.valence))
        return rows


def stated(rows: Mapping[Label, Mapping[Label, Exact]]) -> tuple[tuple[Label, tuple[tuple[Label, Exact], ...]], ...]:
    """Stated rows in the form Rules keeps."""
    return tuple((label, tuple(row.items())) for label, row in rows.items())


def vertex_row(n: int, center: Exact, edge: Exact, diagonal: Exact | None = None) -> Row:
    """The centre's row of a vertex rule: ``center`` at the centre, ``edge`` at every edge neighbour and
    ``diagonal`` at every face-diagonal neighbour (quadrilateral nets)."""
    row: Row = {CENTER: center} if center != 0 else {}
    with_edge = edge != 0  # each weight tested once, not once per sector
    with_diagonal = diagonal is not None and diagonal != 0
    for k in range(n):
        if with_edge:
            row[(k, UNIT, 0)] = edge
        if with_diagonal:
            assert diagonal is not None
            row[(k, UNIT, UNIT)] = diagonal
    return row


def ngon_row(weights: tuple[Exact, ...]) -> Row:
    """The row of the central n-gon's new point next to its corner 0: weights[m] at corner m (counter-clockwise)."""
    return {(m, H, H): w for m, w in enumerate(weights) if w != 0}


__all__ = ["EigenvalueReplacement", "H", "Row", "Rules", "Stencils", "ngon_row", "stated", "stencils", "vertex_row"]
