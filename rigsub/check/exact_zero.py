"""An exact zero of the characteristic map's Jacobian, re-derived: the recorded exact eigenvector of lambda satisfies
the exact eigen-equations, and K = conj(x_u) x_v - x_u conj(x_v) = 2i J vanishes exactly at the recorded corner.

The eigenvalue must be lambda itself, proved exactly (a root of block 1 inside lambda's isolating ball), not merely
near it (reif-schroeder2001 §3.3: regular means the Jacobian has no zeros).
"""

from __future__ import annotations

from fractions import Fraction

from rigsub.check.eigen import Root, equal
from rigsub.check.geometry import Cell, in_cell, local_coordinates
from rigsub.check.lattice import CENTRE
from rigsub.check.neighbourhood import Neighbourhood, exact
from rigsub.check.numbers import ZERO, Num
from rigsub.check.pieces import chart_derivatives, poly_eval, regular_pieces
from rigsub.check.report import CheckFailure
from rigsub.check.ring import Outward
from rigsub.kernel.model import ExactZero


def verify_exact_zero(
    zero: ExactZero,
    space: Neighbourhood,
    block1: list[list[Num]],
    lam: Root,
    labels: list[tuple[int, int]],
    order: list[tuple[int, int]],
    cells: list[Cell],
    outward: Outward,
) -> str:
    """Verify the recorded exact zero (``labels``: the eigenvector's recorded labels, ``order``: sector 0's points;
    on a ring 2^k Omega, entries beyond the neighbourhood from the eigen-equation by ``outward``, exactly)."""
    where = "characteristic_map.exact_zero"
    n = space.n
    value = exact(zero.eigenvalue, n, f"{where}.eigenvalue")
    vector_by_label = [exact(v, n, f"{where}.eigenvector[{i}]") for i, v in enumerate(zero.eigenvector)]
    if sorted(labels) != order or len(vector_by_label) != len(labels):
        raise CheckFailure(f"{where}.eigenvector does not hold one entry per point of sector 0")
    if zero.index >= len(labels) or vector_by_label[zero.index] != Num.rational(1):
        raise CheckFailure(f"{where}.index does not name an entry equal to 1")
    if not equal(Root(value.ball(), 1, value), lam):
        raise CheckFailure(f"{where}.eigenvalue is not lambda (its exact eigenvalue must equal lambda exactly)")
    by_label = dict(zip(labels, vector_by_label, strict=True))
    vector = [by_label[p] for p in order]
    for i, row in enumerate(block1):
        total = ZERO - value * vector[i]
        for a, b in zip(row, vector, strict=True):
            total = total + a * b
        if not total.is_zero():
            raise CheckFailure(f"{where}.eigenvector does not satisfy the exact eigen-equations of block 1")
    if zero.patch >= len(cells):
        raise CheckFailure(f"{where}.patch {zero.patch} is not a patch of the ring")
    cell = cells[zero.patch]
    point = (Fraction(zero.point[0]), Fraction(zero.point[1]))
    if zero.point not in cell:
        raise CheckFailure(f"{where}.point {list(zero.point)} is not a corner of patch {zero.patch}")
    if not in_cell(cell, *point):
        raise CheckFailure(f"{where}.point {list(zero.point)} does not lie in patch {zero.patch}")
    grid = space.grid
    entries = dict(zip(order, vector, strict=True))
    basis = regular_pieces(space.definition).basis(cell)
    at = {offset: grid.canon(0, cell[0][0] + offset[0], cell[0][1] + offset[1]) for offset in basis}
    outward.exact(entries, value, {(label[1], label[2]) for label in at.values() if label != CENTRE})
    s, t = local_coordinates(cell, point)
    xu = xv = ZERO
    for offset, phi in basis.items():
        label = at[offset]
        if label == CENTRE:
            continue
        entry = entries[(label[1], label[2])] * Num.zeta(n, label[0])
        du, dv = chart_derivatives(cell, phi)
        xu = xu + entry * Num.rational(poly_eval(du, s, t) if du else 0)
        xv = xv + entry * Num.rational(poly_eval(dv, s, t) if dv else 0)
    if not (xu.conjugate() * xv - xu * xv.conjugate()).is_zero():
        raise CheckFailure(f"{where}.point: the Jacobian does not vanish at {list(zero.point)}")
    return f"the Jacobian vanishes exactly at {list(zero.point)} (patch {zero.patch}): the map is not regular"
