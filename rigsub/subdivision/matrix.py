"""The exact subdivision matrix S of a scheme at one valence, built from stencils and checked exactly."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, Exact, exact_is_zero, simplify
from rigsub.kernel.errors import SchemeError
from rigsub.subdivision.lattice import CENTER, Charts, Label, in_units
from rigsub.subdivision.mesh import Mesh, neighbourhood_mesh
from rigsub.subdivision.refine import Stencil, refine
from rigsub.subdivision.rules import SchemeRules


@dataclass(frozen=True)
class SubdivisionMatrix:
    """S with d_(m+1) = S d_m on the labelled neighbourhood (umlauf2000 §2; reif-schroeder2001 (2)).

    ``labels`` lists the neighbourhood: the centre first (primal schemes),
    then sector after sector in the order of ``sector_labels``. ``rows[i]``
    maps column indices to exact nonzero weights.
    """

    rules: SchemeRules
    charts: Charts
    labels: tuple[Label, ...]
    rows: tuple[dict[int, Exact], ...]
    sector_labels: tuple[tuple[int, int], ...]
    index: dict[Label, int] = field(compare=False, repr=False)

    @property
    def size(self) -> int:
        return len(self.labels)

    @property
    def valence(self) -> int:
        return self.rules.valence

    @property
    def has_center(self) -> bool:
        return self.labels[0] == CENTER

    def entry(self, row: Label, col: Label) -> Exact:
        return self.rows[self.index[row]].get(self.index[col], fmpq(0))


def _sector_order(charts: Charts, labels: set[Label]) -> list[tuple[int, int]]:
    coords = {(x, y) for (s, x, y) in labels if (s, x, y) != CENTER and s == 0}
    return sorted(coords, key=lambda p: (charts.norm((0, p[0], p[1])), p[1], p[0]))


def _compose(levels: list[dict[Label, Stencil]], target: Label) -> Stencil:
    if len(levels) == 1:
        return levels[0][target]
    current: Stencil = {target: fmpq(1)}
    for level in reversed(levels):
        expanded: Stencil = {}
        for label, weight in current.items():
            inner = level.get(label)
            if inner is None:
                raise KeyError(label)
            for old, w in inner.items():
                expanded[old] = simplify(expanded.get(old, fmpq(0)) + weight * w)
        current = {k: v for k, v in expanded.items() if not exact_is_zero(v)}
    return current


def build_subdivision_matrix(rules: SchemeRules) -> SubdivisionMatrix:
    """The exact subdivision matrix of ``rules`` on its neighbourhood, checked for invariance and symmetry.

    Raises ``SchemeError`` (one line, naming the violated property) when the
    neighbourhood is not invariant under subdivision, a row does not sum to 1
    (affine invariance, reif-schroeder2001 (3)), or S does not commute with
    the rotation and the reflection of the labelling (umlauf2000 §3).
    """
    n = rules.valence
    charts = Charts(rules.lattice, n)
    radius = in_units(rules.radius)
    coarse_rings = math.ceil(rules.radius / 2) + 1
    targets = charts.labels_within(radius, rules.center)
    last = len(rules.steps) - 1
    for _attempt in range(4):
        mesh = neighbourhood_mesh(rules.lattice, rules.center, n, coarse_rings)
        levels: list[dict[Label, Stencil]] = []
        current: Mesh | None = mesh
        for k, op in enumerate(rules.steps):
            assert current is not None
            limit = radius + in_units(2 * (last - k) + 1) if k < last else radius
            current, stencils = refine(op, current, limit, with_faces=k < last)
            levels.append(stencils)
        try:
            composed = {t: _compose(levels, t) for t in targets}
            break
        except KeyError:
            coarse_rings += 1
    else:
        raise SchemeError(f"{rules.name}: the refined neighbourhood does not cover radius {rules.radius}")
    order = _sector_order(charts, targets)
    labels: list[Label] = [CENTER] if CENTER in targets else []
    for s in range(n):
        labels.extend((s, x, y) for x, y in order)
    if set(labels) != targets:
        raise SchemeError(f"{rules.name}: neighbourhood labels are not rotation invariant")
    index = {lab: i for i, lab in enumerate(labels)}
    rows: list[dict[int, Exact]] = []
    for lab in labels:
        row: dict[int, Exact] = {}
        for old, w in composed[lab].items():
            if old not in index:
                raise SchemeError(
                    f"{rules.name}: the neighbourhood of radius {radius} is not invariant under subdivision "
                    f"(a new point depends on {old} outside it)"
                )
            row[index[old]] = w
        rows.append(row)
    matrix = SubdivisionMatrix(rules, charts, tuple(labels), tuple(rows), tuple(order), index)
    if rules.tuning:
        from rigsub.subdivision.tuning import tune

        for replacement in rules.tuning:
            matrix = tune(matrix, replacement)
    check_structure(matrix)
    return matrix


def check_structure(matrix: SubdivisionMatrix) -> None:
    """Exact checks: every row sums to 1; S commutes with the sector rotation and with the reflection."""
    name = matrix.rules.name
    for i, row in enumerate(matrix.rows):
        total: Exact = fmpq(0)
        for w in row.values():
            total = total + w
        if not exact_is_zero(simplify(total - 1)):
            raise SchemeError(
                f"{name}: row of point {matrix.labels[i]} sums to {_show(simplify(total))}, not 1 (affine invariance)"
            )
    charts = matrix.charts
    index = matrix.index
    rows = matrix.rows
    for what, permute in (("rotation of sectors", charts.rotate), ("reflection", charts.reflect)):
        image = [index[permute(lab)] for lab in matrix.labels]
        for i, row in enumerate(rows):
            target = rows[image[i]]
            if len(target) != len(row):
                raise SchemeError(f"{name}: S does not commute with the {what} (row {matrix.labels[i]})")
            for j, w in row.items():
                other = target.get(image[j])
                if other is None or other != w:  # exact: canonical forms
                    raise SchemeError(
                        f"{name}: S does not commute with the {what} (entry {matrix.labels[i]}, {matrix.labels[j]})"
                    )


def _show(x: Exact) -> str:
    if isinstance(x, Cyclo):
        return f"{x.ball().real.mid()} (irrational)"
    return str(x)
