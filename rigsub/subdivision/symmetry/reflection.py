"""The reflection of a boundary vertex (biermann-grundel-zorin2015 §3): S split exactly into two parts, its blocks.

The k-regular complex with boundary R_k has one symmetry, the reflection rho across the bisector of its boundary
sector (spoke i <-> spoke k - i). A rho-invariant rule commutes with the permutation of rho (checked exactly when S
is built), so in the basis e_l + e_rho(l) (orbits of rho: pairs and fixed labels) and e_l - e_rho(l) (pairs) S is
exactly block diagonal: block 0, the symmetric part, and block 1, the antisymmetric part. Every eigenvector of S can
be chosen symmetric or antisymmetric; the eigenvalue 1 (the constant vector) is symmetric. There are no Fourier
blocks and no block that alone must hold the subdominant eigenvalue: the dominant pair takes one eigenvalue from
each part (``analysis.boundary.spectrum``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rigsub.exact.cyclotomic import Exact, exact_is_zero, simplify
from rigsub.exact.linalg import ExactMatrix
from rigsub.kernel.vocabulary import Part
from rigsub.kernel.vocabulary import Symmetry as SymmetryKind
from rigsub.subdivision.boundary.complex import Label
from rigsub.subdivision.boundary.matrix import BoundaryMatrix

PARTS = (Part.SYMMETRIC, Part.ANTISYMMETRIC)
"""The parts in block order: block 0 symmetric, block 1 antisymmetric."""

Orbit = tuple[Label, Label]
"""(representative, image under rho); equal for a label rho fixes."""


def block_of(part: Part) -> int:
    """The block of a part: 0 symmetric, 1 antisymmetric."""
    return PARTS.index(part)


def parity(part: Part) -> int:
    """+1 for a symmetric vector, -1 for an antisymmetric one: f(rho t) = parity * f(t) for its limit function."""
    return 1 if part is Part.SYMMETRIC else -1


class ReflectionSymmetry:
    """The two parts of S (or of its principal submatrix on a rho-invariant label set), built exactly.

    Coordinate i of part 0 is the coefficient of e_rep + e_image (e_rep for a fixed label) of ``orbits(0)[i]``;
    coordinate i of part 1 the coefficient of e_rep - e_image of ``orbits(1)[i]``:
    (S_sym)_ij = S[r_i, r_j] + S[r_i, rho r_j] (the second term only for a pair j), (S_anti)_ij = S[r_i, r_j] -
    S[r_i, rho r_j].
    """

    kind = SymmetryKind.REFLECTION
    unit_block = 0
    split_rational = True
    """Rational eigenvalues are split off exactly (boundary rules tie beta = 1/2 across the parts)."""

    def __init__(self, matrix: BoundaryMatrix, labels: Sequence[Label] | None = None) -> None:
        self.matrix = matrix
        self.n = matrix.complex.k
        cx = matrix.complex
        chosen = list(matrix.labels if labels is None else labels)
        inside = set(chosen)
        sym: list[Orbit] = []
        anti: list[Orbit] = []
        seen: set[Label] = set()
        for lab in chosen:
            if lab in seen:
                continue
            image = cx.reflect(lab)
            if image not in inside:
                raise ValueError("the label set is not invariant under the reflection")
            seen.update((lab, image))
            sym.append((lab, image))
            if image != lab:
                anti.append((lab, image))
        self._orbits = (tuple(sym), tuple(anti))
        self._blocks = (self._part(sym, 1), self._part(anti, -1))

    def _part(self, orbits: list[Orbit], sign: int) -> ExactMatrix:
        rows: list[dict[int, Exact]] = []
        for rep, _ in orbits:
            row: dict[int, Exact] = {}
            for j, (col, col_image) in enumerate(orbits):
                value = self.matrix.entry(rep, col)
                if col_image != col:
                    value = simplify(value + sign * self.matrix.entry(rep, col_image))
                if not exact_is_zero(value):
                    row[j] = value
            rows.append(row)
        return ExactMatrix(len(orbits), rows)

    # -- the Symmetry protocol ---------------------------------------------------------------------------------------
    def blocks(self) -> Sequence[int]:
        """Blocks 0 (symmetric part) and 1 (antisymmetric part)."""
        return (0, 1)

    def copies(self, j: int) -> int:
        """Each part's eigenvalues occur once in S."""
        return 1

    def orbit(self, j: int) -> tuple[int, ...]:
        """A part has no partner block."""
        return (j,)

    def exact_block(self, j: int) -> ExactMatrix:
        """Part j exactly (built once)."""
        return self._blocks[j]

    def family(self) -> None:
        """No symbol: the parts are not a family in a root of unity."""
        return None

    def family_at(self, j: int) -> None:
        """No symbol at any part."""
        return None

    # -- the map stage -----------------------------------------------------------------------------------------------
    def orbits(self, j: int) -> tuple[Orbit, ...]:
        """The (representative, image) pairs indexing the coordinates of block j."""
        return self._orbits[j]

    def lift(self, j: int, coordinates: Sequence[Any], zero: Any) -> dict[Label, Any]:
        """The vector on every label of a block-j vector: symmetric spreads equal values, antisymmetric opposite ones
        (and ``zero`` on the labels rho fixes)."""
        out: dict[Label, Any] = {rep: zero for rep, image in self._orbits[0] if rep == image}
        for (rep, image), value in zip(self._orbits[j], coordinates, strict=True):
            out[rep] = value
            if image != rep:
                out[image] = value if j == 0 else -value
        return out
