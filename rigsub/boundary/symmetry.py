"""The reflection symmetry of a boundary vertex: S split exactly into its symmetric and antisymmetric parts.

R_k has one symmetry, the reflection rho across the bisector of the boundary
sector (spoke i <-> spoke k - i). A rho-invariant rule commutes with the
permutation P of rho (checked exactly in ``matrix.check_structure``), so in
the basis e_l + e_rho(l) (orbits of rho: pairs and fixed labels) and e_l -
e_rho(l) (pairs) the matrix is exactly block diagonal, S ~ S_sym (+) S_anti.
Every eigenvector of S can be chosen symmetric or antisymmetric. This is the
"reflection only" symmetry: no Fourier blocks.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from rigsub.boundary.complex import Label
from rigsub.boundary.matrix import BoundaryMatrix
from rigsub.exact.cyclotomic import Exact, exact_is_zero, simplify
from rigsub.exact.linalg import ExactMatrix

SYM = "sym"
ANTI = "anti"
PARTS = (SYM, ANTI)


@dataclass(frozen=True)
class ReflectionSplit:
    """Orbit representatives and the two exact parts.

    ``sym_orbits[i]`` = (representative, image) (equal for a fixed label):
    coordinate i of S_sym is the coefficient of e_rep + e_image (e_rep for a
    fixed label). ``anti_orbits[i]``: coordinate i of S_anti is the
    coefficient of e_rep - e_image.
    """

    sym_orbits: tuple[tuple[Label, Label], ...]
    anti_orbits: tuple[tuple[Label, Label], ...]
    sym: ExactMatrix
    anti: ExactMatrix

    def part(self, name: str) -> ExactMatrix:
        """S_sym or S_anti."""
        return self.sym if name == SYM else self.anti

    def orbits(self, name: str) -> tuple[tuple[Label, Label], ...]:
        """The (representative, image) pairs indexing the coordinates of a part."""
        return self.sym_orbits if name == SYM else self.anti_orbits

    def lift(self, name: str, coordinates: Sequence[Any], zero: Any) -> dict[Label, Any]:
        """The full vector (label -> value) of a part vector: sym spreads equal values, anti opposite ones (and
        ``zero`` on the labels fixed by rho)."""
        out: dict[Label, Any] = {rep: zero for rep, image in self.sym_orbits if rep == image}
        for (rep, image), value in zip(self.orbits(name), coordinates, strict=True):
            out[rep] = value
            if image != rep:
                out[image] = value if name == SYM else -value
        return out


def split(matrix: BoundaryMatrix, labels: Sequence[Label] | None = None) -> ReflectionSplit:
    """The exact parts of S (or of its principal submatrix on a rho-invariant label set).

    (S_sym)_ij = S[r_i, r_j] + S[r_i, rho r_j] (the second term only for a pair j),
    (S_anti)_ij = S[r_i, r_j] - S[r_i, rho r_j]; exact because S commutes with rho.
    """
    cx = matrix.complex
    chosen = list(matrix.labels if labels is None else labels)
    inside = set(chosen)
    sym: list[tuple[Label, Label]] = []
    anti: list[tuple[Label, Label]] = []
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

    def part(orbits: list[tuple[Label, Label]], sign: int) -> ExactMatrix:
        rows: list[dict[int, Exact]] = []
        for rep, _ in orbits:
            row: dict[int, Exact] = {}
            for j, (col, col_image) in enumerate(orbits):
                value = matrix.entry(rep, col)
                if col_image != col:
                    value = simplify(value + sign * matrix.entry(rep, col_image))
                if not exact_is_zero(value):
                    row[j] = value
            rows.append(row)
        return ExactMatrix(len(orbits), rows)

    return ReflectionSplit(tuple(sym), tuple(anti), part(sym, 1), part(anti, -1))




