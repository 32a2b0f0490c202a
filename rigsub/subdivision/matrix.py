"""The exact subdivision matrix S of a scheme at one valence, from its operator's regular rows and its stated rows.

With the labelling sector after sector, S commutes with the rotation of sectors, so S is the rows of the centre
and of sector 0 (the other sectors are their rotations). The rows of sector-0 points under the regular rules do
not depend on the valence: the stencil of a point of sector 0 (other than the centre) lies in sectors n-1, 0, 1
and the centre, read through charts that are the same for every n (umlauf2000 §2). They are derived once per
operator, stencils and radius by refining a mesh of a reference valence, with sector offsets taken relative to
sector 0; each valence adds the centre's row and the scheme's stated rows, and the exact structure (invariance,
affine invariance, rotation and reflection symmetry) is checked at every valence.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property, lru_cache

from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, Exact, exact_is_zero, exact_sum, simplify
from rigsub.exact.symbol import LaurentMatrix
from rigsub.kernel.errors import SchemeError
from rigsub.subdivision.circulant import CirculantRule
from rigsub.subdivision.lattice import CENTER, CenterKind, Charts, Label, in_units
from rigsub.subdivision.mesh import neighbourhood_mesh
from rigsub.subdivision.operators import Stencil, operator_for
from rigsub.subdivision.rules import Row, Rules, Stencils

REFERENCE_VALENCE = 8
"""The valence at which the valence-independent sector rows are derived (offsets -1, 0, 1 are distinct there)."""

RelativeLabel = tuple[int, int, int]
"""(sector offset from sector 0, x, y), or CENTER."""


@dataclass(frozen=True)
class SectorRows:
    """The regular rows of the sector-0 points of a neighbourhood, with sector offsets relative to sector 0 (absent
    where the operator leaves a point to statements), and whether the operator gives the centre a rule."""

    order: tuple[tuple[int, int], ...]
    rows: dict[tuple[int, int], dict[RelativeLabel, fmpq]]
    centre: bool
    checked: set[tuple[int, int]] = dataclasses.field(default_factory=set, compare=False)
    """The points whose rows have passed check_structure at some valence (a row, and the reflection between two of
    them, do not depend on the valence: relative sector offsets, n >= 3)."""

    @cached_property
    def symbol(self) -> LaurentMatrix:
        """The sector symbol B(omega) of these rows (sector offset k -> omega^k): S^_j = B(zeta_n^j), j != 0, at
        every valence n >= 3 whose sector-0 rows are all these (the offsets -1, 0, 1 stay distinct mod n)."""
        position = {p: i for i, p in enumerate(self.order)}
        entries: dict[tuple[int, int], dict[int, fmpq]] = {}
        for point, row in self.rows.items():
            for label, w in row.items():
                if label != CENTER:
                    terms = entries.setdefault((position[point], position[(label[1], label[2])]), {})
                    terms[label[0]] = terms.get(label[0], fmpq(0)) + w
        return LaurentMatrix.build(len(self.order), entries)


@lru_cache(maxsize=32)
def sector_rows(operator: str, radius: Fraction, regular: Stencils) -> SectorRows:
    """Refine a neighbourhood of the reference valence by the regular rules and read off sector 0's rows."""
    op = operator_for(operator)
    table = {name: dict(weights) for name, weights in regular}
    for weights in table.values():
        for name, w in weights.items():
            if not isinstance(w, fmpq):
                raise SchemeError(f"the regular weight '{name}' is not rational")
    n = REFERENCE_VALENCE
    charts = Charts(op.lattice, n)
    limit = in_units(radius)
    targets = charts.labels_within(limit, op.center)
    rings = math.ceil(radius / 2) + 1
    for _attempt in range(6):
        mesh = neighbourhood_mesh(op.lattice, op.center, n, rings)
        _, stencils = op.refine(table, mesh, limit, False)
        if all(t in stencils for t in targets if _needed(t, op.extraordinary())):
            break
        rings += 1
    else:
        raise SchemeError(f"operator {operator}: the refined neighbourhood does not cover radius {radius}")
    order = _sector_order(charts, targets)
    rows: dict[tuple[int, int], dict[RelativeLabel, fmpq]] = {}
    for x, y in order:
        stencil = stencils.get((0, x, y))
        if stencil is not None:
            rows[(x, y)] = {_relative(label, n): _rational(w) for label, w in stencil.items()}
    return SectorRows(tuple(order), rows, CENTER in stencils)


def _rational(w: Exact) -> fmpq:
    if not isinstance(w, fmpq):
        raise SchemeError("the regular stencils must be rational")
    return w


def _needed(label: Label, statable: list[Label]) -> bool:
    """Whether the regular rules must give the row of ``label``: every point of sector 0 but the statable ones."""
    return label != CENTER and label[0] == 0 and label not in statable


def _relative(label: Label, n: int) -> RelativeLabel:
    if label == CENTER:
        return label
    s, x, y = label
    offset = s if 2 * s <= n else s - n
    if offset not in (-1, 0, 1):
        raise SchemeError(f"a regular stencil of sector 0 reaches sector offset {offset}")
    return (offset, x, y)


def _sector_order(charts: Charts, labels: set[Label]) -> list[tuple[int, int]]:
    coords = {(x, y) for (s, x, y) in labels if (s, x, y) != CENTER and s == 0}
    return sorted(coords, key=lambda p: (charts.norm((0, p[0], p[1])), p[1], p[0]))


@dataclass(frozen=True)
class SubdivisionMatrix:
    """S with d_(m+1) = S d_m on the labelled neighbourhood (umlauf2000 §2; reif-schroeder2001 (2)), held as the
    rows of sector 0 and of the centre (``sector_rows[i]`` is the row of (0, *sector_labels[i])).

    ``labels``, ``rows`` and ``index`` give the whole matrix (the centre first, then sector after sector), built
    on demand by rotation.
    """

    rules: Rules
    charts: Charts
    sector_labels: tuple[tuple[int, int], ...]
    sector_rows: tuple[Row, ...]
    centre_row: Row | None
    shared: frozenset[tuple[int, int]] = frozenset()
    """Sector-0 points whose rows are the operator's valence-independent regular rows (``regular``), unchanged."""
    regular: SectorRows | None = dataclasses.field(default=None, compare=False, repr=False)
    circulant: tuple[tuple[int, int, CirculantRule], ...] = dataclasses.field(default=(), compare=False, repr=False)
    """(p, q, rule): the weights of sector-0 row p at the points q of every sector are ``rule``'s w_m (held densely in
    ``sector_rows`` too; the Fourier blocks read the rule's exact transform instead, rigsub.subdivision.fourier)."""

    @property
    def regular_symbol(self) -> LaurentMatrix | None:
        """The sector symbol shared by every valence, when every sector-0 row is a regular row (else None)."""
        if self.regular is None or len(self.shared) != len(self.sector_labels):
            return None
        return self.regular.symbol

    @property
    def valence(self) -> int:
        """The valence n of the extraordinary element."""
        return self.rules.valence

    @property
    def has_center(self) -> bool:
        """Whether the neighbourhood holds the extraordinary vertex (primal schemes); dual schemes have none."""
        return self.centre_row is not None

    @property
    def size(self) -> int:
        """The order of S: n times the sector-0 points, plus the centre when there is one."""
        return len(self.sector_labels) * self.valence + (1 if self.has_center else 0)

    @cached_property
    def sector_position(self) -> dict[tuple[int, int], int]:
        """The index of each sector-0 point in ``sector_labels`` (built once; not to be modified)."""
        return {p: i for i, p in enumerate(self.sector_labels)}

    def contains(self, label: Label) -> bool:
        """Whether ``label`` is a point of the neighbourhood."""
        if label == CENTER:
            return self.has_center
        return 0 <= label[0] < self.valence and (label[1], label[2]) in self.sector_position

    def row(self, label: Label) -> Row:
        """The row of any point of the neighbourhood (old label -> weight)."""
        if label == CENTER:
            assert self.centre_row is not None
            return self.centre_row
        base = self.sector_rows[self.sector_position[(label[1], label[2])]]
        return base if label[0] == 0 else {self.charts.rotate(k, label[0]): w for k, w in base.items()}

    @cached_property
    def labels(self) -> tuple[Label, ...]:
        out: list[Label] = [CENTER] if self.has_center else []
        for s in range(self.valence):
            out.extend((s, x, y) for x, y in self.sector_labels)
        return tuple(out)

    @cached_property
    def index(self) -> dict[Label, int]:
        return {label: i for i, label in enumerate(self.labels)}

    @cached_property
    def rows(self) -> tuple[dict[int, Exact], ...]:
        index = self.index
        return tuple({index[k]: w for k, w in self.row(label).items()} for label in self.labels)

    def entry(self, row: Label, col: Label) -> Exact:
        """S[row, col] exactly (0 where the row's stencil does not reach ``col``)."""
        return self.row(row).get(col, fmpq(0))


def build_subdivision_matrix(rules: Rules) -> SubdivisionMatrix:
    """The exact subdivision matrix of ``rules`` on its neighbourhood, checked exactly.

    Raises ``SchemeError`` (one line, naming the violated property) when an extraordinary point has no rule, the
    neighbourhood is not invariant under subdivision, a row does not sum to 1 (affine invariance,
    reif-schroeder2001 (3)), or S does not commute with the rotation and the reflection of the labelling
    (umlauf2000 §3).
    """
    n = rules.valence
    op = operator_for(rules.operator)
    if (op.lattice, op.center) != (rules.lattice, rules.center):
        raise SchemeError(
            f"{rules.name}: operator {op.name} refines {op.lattice.value} nets around a {op.center.value}"
        )
    charts = Charts(rules.lattice, n)
    regular = sector_rows(rules.operator, rules.radius, rules.regular)
    stated = rules.stated_rows()
    for label in stated:
        if label != CENTER and (label[0] != 0 or (label[1], label[2]) not in regular.order):
            raise SchemeError(f"{rules.name}: a stated row for {label}, not a point of sector 0 of the neighbourhood")
    defined = n == op.regular_valence or not op.extraordinary()
    missing = [(0, x, y) for x, y in regular.order if (0, x, y) not in stated and (x, y) not in regular.rows]
    if rules.center is CenterKind.VERTEX and CENTER not in stated:
        missing.insert(0, CENTER)
    if missing and not defined:
        raise SchemeError(f"{rules.name}: the new point {missing[0]} needs a stated rule ({op.name} has none there)")
    own = _regular_rows(rules, n, missing) if missing else {}
    rows: list[Row] = []
    shared: set[tuple[int, int]] = set()
    for x, y in regular.order:
        label = (0, x, y)
        if label in stated:
            rows.append(_clean(stated[label]))
        elif label in own:
            rows.append(own[label])
        else:
            rows.append({_absolute(k, n): w for k, w in regular.rows[(x, y)].items()})
            shared.add((x, y))
    centre: Row | None = None
    if rules.center is CenterKind.VERTEX:
        centre = _clean(stated[CENTER]) if CENTER in stated else own[CENTER]
    matrix = SubdivisionMatrix(
        rules, charts, regular.order, tuple(rows), centre, frozenset(shared), regular, _circulant(rules, regular.order)
    )
    if rules.tuning:
        from rigsub.subdivision.tuning import tune

        for replacement in rules.tuning:
            matrix = tune(matrix, replacement)
    check_structure(matrix, skip=frozenset(regular.checked & matrix.shared))
    regular.checked.update(matrix.shared)
    return matrix


def _circulant(rules: Rules, order: tuple[tuple[int, int], ...]) -> tuple[tuple[int, int, CirculantRule], ...]:
    """The circulant parts of the stated rows as (row, column) positions among the sector-0 points."""
    position = {p: i for i, p in enumerate(order)}
    out = []
    for part in rules.circulant:
        if part.point == CENTER or part.point[0] != 0 or part.point[1:] not in position or part.at not in position:
            raise SchemeError(f"{rules.name}: a circulant part of the row of {part.point} at {part.at}, not sector 0")
        out.append((position[part.point[1:]], position[part.at], part.rule))
    return tuple(out)


def _regular_rows(rules: Rules, n: int, labels: list[Label]) -> dict[Label, Row]:
    """The rows of points next to the extraordinary element by the regular rules at valence n (where the operator
    defines them: at the regular valence, or at every valence): refine the neighbourhood of valence n."""
    op = operator_for(rules.operator)
    table = rules.regular_table()
    limit = max(Charts(rules.lattice, n).norm(label) for label in labels)
    for rings in (2, 3, 4, 5):
        _, stencils = op.refine(table, neighbourhood_mesh(rules.lattice, rules.center, n, rings), limit, False)
        if all(label in stencils for label in labels):
            return {label: _clean(stencils[label]) for label in labels}
    raise SchemeError(f"{rules.name}: no regular rule for the points {labels[:3]} next to the extraordinary element")


def _absolute(label: RelativeLabel, n: int) -> Label:
    return label if label == CENTER else (label[0] % n, label[1], label[2])


def _clean(row: Row | Stencil) -> Row:
    out: Row = {}
    for label, w in row.items():
        w = simplify(w) if isinstance(w, Cyclo) else w
        if not exact_is_zero(w):
            out[label] = w
    return out


def regular_version(rules: Rules) -> Rules:
    """The same operator and regular stencils on the regular lattice (regular valence, no stated rows, no tuning)."""
    valence = operator_for(rules.operator).regular_valence
    return dataclasses.replace(
        rules, valence=valence, radius=Fraction(8), name=rules.name + "/regular", stated=(), circulant=(), tuning=()
    )


def check_structure(matrix: SubdivisionMatrix, skip: frozenset[tuple[int, int]] = frozenset()) -> None:
    """Exact checks on the rows of the centre and of sector 0: every row's points lie in the neighbourhood and its
    weights sum to 1; the centre's row is invariant under the rotation of sectors; S commutes with the reflection
    (the row of each reflected point is the reflected row). The other sectors' rows are rotations, so these
    checks cover S. Rows of the points in ``skip`` (valence-independent regular rows already checked at another
    valence) are not checked again, nor the reflection between two of them."""
    name = matrix.rules.name
    charts = matrix.charts
    own = [
        ((0, x, y), row)
        for (x, y), row in zip(matrix.sector_labels, matrix.sector_rows, strict=True)
        if (x, y) not in skip or (charts.reflect((0, x, y))[1:] not in skip)
    ]
    if matrix.centre_row is not None:
        own.insert(0, (CENTER, matrix.centre_row))
    for label, row in own:
        for old in row:
            if not matrix.contains(old):
                raise SchemeError(
                    f"{name}: the neighbourhood of radius {matrix.rules.radius} is not invariant under subdivision "
                    f"(the new point {label} depends on {old} outside it)"
                )
        total = exact_sum(row.values())
        if total != 1:
            raise SchemeError(f"{name}: row of point {label} sums to {_show(total)}, not 1 (affine invariance)")
    if matrix.centre_row is not None:
        rotated = {charts.rotate(k, 1): w for k, w in matrix.centre_row.items()}
        if rotated != matrix.centre_row:
            raise SchemeError(f"{name}: S does not commute with the rotation of sectors (row {CENTER})")
    for label, row in own:
        image = matrix.row(charts.reflect(label))
        reflected = {charts.reflect(k): w for k, w in row.items()}
        if image != reflected:
            raise SchemeError(f"{name}: S does not commute with the reflection (row {label})")


def _show(x: Exact) -> str:
    if isinstance(x, Cyclo):
        return f"{x.ball().real.mid()} (irrational)"
    return str(x)


__all__ = [
    "REFERENCE_VALENCE",
    "RelativeLabel",
    "SectorRows",
    "SubdivisionMatrix",
    "build_subdivision_matrix",
    "check_structure",
    "regular_version",
    "sector_rows",
]
