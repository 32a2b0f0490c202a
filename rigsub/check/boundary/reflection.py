"""The reflection split of a boundary vertex's subdivision matrix (biermann-grundel-zorin2015 §3): S commutes with
the permutation rho of the 2-neighbourhood across the bisector of the boundary sector, so S is similar to
S_sym (+) S_anti, on the symmetric vectors e_O = sum of e_i over an orbit O of rho and the antisymmetric vectors
e_r - e_rho(r) of the orbits of two points (representative r the first point of the orbit in the labels' order):

    (S_sym)[O1, O2] = sum over j in O2 of S[r1, j],     (S_anti)[r1, r2] = S[r1, r2] - S[r1, rho(r2)],

and det(z - S) = det(z - S_sym) det(z - S_anti).
"""

from __future__ import annotations

from dataclasses import dataclass

from flint import acb

from rigsub.check.algebra import Matrix
from rigsub.check.boundary.complex import Complex, Label
from rigsub.check.numbers import Num
from rigsub.check.report import CheckFailure


@dataclass(frozen=True)
class Parts:
    """The two parts of S: the orbit representatives of each (labels of N_2) and the exact matrices."""

    symmetric: list[Label]
    antisymmetric: list[Label]
    s_sym: Matrix
    s_anti: Matrix


def split(cx: Complex, labels: list[Label], rows: Matrix) -> Parts:
    """The symmetric and antisymmetric parts of S after proving exactly that S commutes with rho
    (S[rho i, rho j] = S[i, j] for every entry); CheckFailure when it does not."""
    index = {label: i for i, label in enumerate(labels)}
    mirror = [index[cx.reflect(label)] for label in labels]
    for i, row in enumerate(rows):
        for j, value in enumerate(row):
            if rows[mirror[i]][mirror[j]] != value:
                raise CheckFailure(
                    f"S does not commute with the reflection: S[{labels[i]}, {labels[j]}] differs from its mirror entry"
                )
    symmetric = [i for i in range(len(labels)) if mirror[i] >= i]
    antisymmetric = [i for i in range(len(labels)) if mirror[i] > i]
    s_sym = [[_orbit_sum(rows[r], c, mirror[c]) for c in symmetric] for r in symmetric]
    s_anti = [[rows[r][c] - rows[r][mirror[c]] for c in antisymmetric] for r in antisymmetric]
    return Parts([labels[i] for i in symmetric], [labels[i] for i in antisymmetric], s_sym, s_anti)


def _orbit_sum(row: list[Num], c: int, image: int) -> Num:
    return row[c] if image == c else row[c] + row[image]


def full_vector(cx: Complex, labels: list[Label], part: list[Label], values: list[acb], symmetric: bool) -> list[acb]:
    """The vector on N_2 of a vector of one part: x at r and +-x at rho(r) (0 on fixed points when antisymmetric)."""
    found = dict(zip(part, values, strict=True))
    out = []
    for label in labels:
        if label in found:
            out.append(found[label])
        elif cx.reflect(label) == label:
            out.append(acb(0))
        else:
            value = found[cx.reflect(label)]
            out.append(value if symmetric else -value)
    return out
