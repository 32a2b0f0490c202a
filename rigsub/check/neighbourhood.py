"""The checker's rows of S from a scheme definition: the operator's regular rules and the stated rows, checked
exactly for invariance, affine invariance, real weights and the rotation and reflection symmetries.

The rows are built point by point from the chart coordinates of each new point (a different algorithm from the
producer's mesh refinement). S commutes with the rotation of sectors by construction (a point of sector s has
the row of its sector-0 copy, rotated); the centre's row is checked to be rotation invariant, and every row
against the reflection.
"""

from __future__ import annotations

from fractions import Fraction

from rigsub.check.circulant import NgonRule
from rigsub.check.lattice import CENTRE, Grid, Label, U
from rigsub.check.numbers import ONE, Num, field_degree
from rigsub.check.operators import Operator, Row, add, operator_for
from rigsub.check.report import CheckFailure
from rigsub.kernel.encoding import ExactValue
from rigsub.kernel.errors import SchemaError, Undecided
from rigsub.kernel.limits import MAX_EXPANDED_WEIGHTS, MAX_RADIUS, max_order
from rigsub.kernel.model import Circulant, Definition, RowEntry

H = U // 2


def exact(value: ExactValue, valence: int, where: str) -> Num:
    """A recorded weight as the checker's number, its field bounded for this valence before it is built."""
    bound = max_order(valence)
    if value.order > bound:
        raise SchemaError(f"{where}: a weight in Q(zeta_{value.order}), beyond the bound {bound} for valence {valence}")
    return Num.of(value)


class Neighbourhood:
    """The labels of the centre and sector 0 within the definition's radius, and their rows of S.

    A stated row lists each of its points once (an entry at a point for every sector, or per sector): its entries
    are then at most as many as the points it names, so the work of reading it grows with the row, not the file.
    Its circulant parts (n-gon rules in frequency form, rigsub.check.circulant) name points it does not list; they
    are kept as ``circulants`` and expanded to their n weights only where a full row is asked for (``row``).
    """

    def __init__(self, definition: Definition, valence: int | None = None, radius: Fraction | None = None) -> None:
        n = definition.valence if valence is None else valence
        self.n = n
        self.definition = definition
        self.lattice = definition.lattice.value
        self.centre_kind = definition.centre.value
        radius = definition.radius if radius is None else radius
        if not 0 < radius <= MAX_RADIUS or (radius * U).denominator != 1:
            raise SchemaError(
                f"scheme.definition.radius must be a multiple of 1/{U} in (0, {MAX_RADIUS}], got {radius}"
            )
        self.radius = int(radius * U)
        self.grid = Grid(self.lattice, n)
        kind = operator_for(definition.operator)
        if (kind.lattice, kind.centre) != (self.lattice, self.centre_kind):
            raise SchemaError(
                f"operator {kind.name} refines {kind.lattice} nets around a {kind.centre}, not {self.lattice} nets "
                f"around a {self.centre_kind}"
            )
        regular = {
            name: {key: exact(w, n, f"scheme.definition.regular.{name}.{key}") for key, w in weights.items()}
            for name, weights in definition.regular.items()
        }
        self.operator: Operator = kind(regular, self.grid)
        self.labels = self._labels()
        self.circulants: list[NgonRule] = []
        self._full: dict[Label, Row] = {}
        self.stated = self._stated() if valence is None else {}
        if valence is None and n != kind.regular_valence:
            for point in self.operator.extraordinary():
                if point not in self.stated:
                    raise CheckFailure(
                        f"scheme.definition: the definition states no row for the extraordinary point {point}"
                    )

    def _labels(self) -> list[Label]:
        out: list[Label] = [CENTRE] if self.centre_kind == "vertex" else []
        first = U if self.centre_kind == "vertex" else H
        low_y = 0 if self.centre_kind == "vertex" else H
        for x in range(first, self.radius + U, U):
            for y in range(low_y, self.radius + U, U):
                if self.grid.norm((0, x, y)) <= self.radius:
                    out.append((0, x, y))
        return out

    def contains(self, label: Label) -> bool:
        """Whether ``label`` (in canonical form) is a point of the neighbourhood: on the lattice of the operator, of
        norm <= radius, or the centre of a primal scheme."""
        if label == CENTRE:
            return self.centre_kind == "vertex"
        return self.grid.canon(*label) == label and self.grid.norm(label) <= self.radius and self._on_lattice(label)

    def _on_lattice(self, label: Label) -> bool:
        offset = 0 if self.centre_kind == "vertex" else H
        return (label[1] - offset) % U == 0 and (label[2] - offset) % U == 0

    def _stated(self) -> dict[Label, Row]:
        n = self.n
        out: dict[Label, Row] = {}
        for i, stated in enumerate(self.definition.extraordinary):
            where = f"scheme.definition.extraordinary[{i}]"
            point = CENTRE if stated.point == "centre" else (0, *stated.point)
            if point not in self.labels:
                raise CheckFailure(f"{where}.point {stated.point} is not a point of the neighbourhood's sector 0")
            if point in out:
                raise CheckFailure(f"{where}: the row of {stated.point} is stated twice")
            row: Row = {}
            listed: set[Label] = set()
            for k, entry in enumerate(stated.row):
                labels = self._entry_labels(entry, f"{where}.row[{k}]")
                if any(label in listed for label in labels):
                    raise CheckFailure(f"{where}.row[{k}]: the point {_shown(entry)} is listed twice in the row")
                listed.update(labels)
                weight = exact(entry.weight, n, f"{where}.row[{k}].weight")
                for label in labels:
                    add(row, label, weight)
            out[point] = row
            self._read_circulants(stated.circulant, point, listed, where)
        return out

    def _read_circulants(self, parts: tuple[Circulant, ...], point: Label, listed: set[Label], where: str) -> None:
        """The stated row's circulant parts, on the bisector (the reflection then maps each to itself: w_m = w_-m),
        at points of the neighbourhood the row does not list, not in a tuned definition (tuning recomputes rows
        densely)."""
        for c, part in enumerate(parts):
            here = f"{where}.circulant[{c}]"
            if self.definition.tuning:
                raise SchemaError(f"{here}: a tuned definition states its rows without circulant parts")
            if point == CENTRE or point[1] != point[2]:
                raise CheckFailure(f"{here}: a circulant part belongs to the row of a point on the bisector x = y")
            x, y = part.at
            if x != y or not self.contains((0, x, y)):
                raise CheckFailure(f"{here}.at {[x, y]} is not a point of the neighbourhood on the bisector x = y")
            if any(label[1:] == (x, y) for label in listed if label != CENTRE):
                raise CheckFailure(f"{here}.at {[x, y]}: the row lists a weight at that point too")
            listed.update((m, x, y) for m in range(self.n))
            self.circulants.append(NgonRule(part, self.n, point, here))

    def _entry_labels(self, entry: RowEntry, where: str) -> list[Label]:
        if entry.at == "centre":
            if entry.sector is not None:
                raise SchemaError(f"{where}: the centre has no sector")
            if self.centre_kind != "vertex":
                raise CheckFailure(f"{where}: a dual net has no point at the centre")
            return [CENTRE]
        x, y = entry.at
        if entry.sector is not None and entry.sector >= self.n:
            raise SchemaError(f"{where}.sector must be in 0..{self.n - 1}, got {entry.sector}")
        sectors = range(self.n) if entry.sector is None else [entry.sector]
        labels = [(k, x, y) for k in sectors]
        if not self.contains((0, x, y)):
            raise CheckFailure(f"{where}.at {[x, y]} is not a point of the neighbourhood")
        return labels

    def row(self, label: Label) -> Row:
        """The whole row of any point: the stated one with its circulant parts' n weights (built once), or the
        operator's regular rule read around the point."""
        stated = self.stated.get(label)
        if stated is None:
            return self.operator.row(label)
        parts = [part for part in self.circulants if part.row == label]
        if not parts:
            return stated
        full = self._full.get(label)
        if full is None:
            if self.n * field_degree(self.n) * len(parts) > MAX_EXPANDED_WEIGHTS:
                raise Undecided(
                    f"the whole row of {label} (its n-gon rule's {self.n} weights in Q(zeta_{self.n})) is beyond "
                    f"{MAX_EXPANDED_WEIGHTS} rationals"
                )
            full = dict(stated)
            for part in parts:
                for m, at in enumerate(part.labels()):
                    add(full, at, part.weight(m))
            self._full[label] = full
        return full

    def rows(self) -> dict[Label, Row]:
        """The whole rows of the centre and of sector 0 (the whole S: other sectors are rotations)."""
        return {label: self.row(label) for label in self.labels}

    def listed_rows(self) -> dict[Label, Row]:
        """The rows of the centre and of sector 0 without their circulant parts (``circulants``): with them, S."""
        return {label: self._listed(label) for label in self.labels}

    def _listed(self, label: Label) -> Row:
        stated = self.stated.get(label)
        return stated if stated is not None else self.operator.row(label)

    def rotated(self, row: Row, steps: int) -> Row:
        """A row rotated by ``steps`` sectors (the row of the rotated point, since S commutes with the rotation)."""
        return {self.grid.rotate_by(k, steps): w for k, w in row.items()}

    def sector_order(self) -> list[tuple[int, int]]:
        """The chart coordinates of the sector-0 points, sorted by (x, y): the checker's own order of block rows."""
        return sorted((x, y) for (s, x, y) in self.labels if (s, x, y) != CENTRE)


def _shown(entry: RowEntry) -> str:
    at = "centre" if entry.at == "centre" else str(list(entry.at))
    return at if entry.sector is None else f"{at} of sector {entry.sector}"


def check_structure(
    neighbourhood: Neighbourhood, rows: dict[Label, Row], circulants: list[NgonRule] | None = None
) -> None:
    """Exactly: invariance of the neighbourhood, rows summing to 1, real weights, rotation and reflection symmetry.

    ``rows`` holds the centre and sector 0; rows of other sectors are their rotations, so S commutes with the
    rotation exactly when the centre's row is rotation invariant, and with the reflection when the reflection of
    each of these rows is the row of the reflected point. ``circulants``: the rows' parts in frequency form that
    ``rows`` leaves out (Neighbourhood.listed_rows). Each has rational, hence real, weights at points of the
    neighbourhood (checked when read) and adds its transform at j = 0, sum_m w_m, to its row's sum; it lies on the
    bisector, where the reflection maps (m, p) to (-m - 1, p) and the row of (0, p) to that of (n - 1, p): the
    reflected part is its own rotation because w_m = w_-m (a cosine series), so the reflection test of the listed
    part decides the whole row.
    """
    extra: dict[Label, Num] = {}
    for part in circulants or ():
        extra[part.row] = extra.get(part.row, Num.rational(0)) + Num.rational(part.total())
    g = neighbourhood.grid
    for label, row in rows.items():
        weights: dict[int, tuple[Num, int]] = {}
        for old, w in row.items():
            if not neighbourhood.contains(old):
                raise CheckFailure(
                    f"scheme.definition: the neighbourhood is not invariant: point {label} depends on {old}"
                )
            seen = weights.get(id(w))
            weights[id(w)] = (w, 1 if seen is None else seen[1] + 1)
        total = extra.get(label, Num.rational(0))
        for w, count in weights.values():
            if not w.is_real():
                raise CheckFailure(f"scheme.definition: a weight of point {label} is not real")
            total = total + w * Num.rational(count)
        if total != ONE:
            raise CheckFailure(f"scheme.definition: the row of point {label} does not sum to 1")

    def row_of(label: Label) -> Row:
        if label == CENTRE:
            return rows[CENTRE]
        return neighbourhood.rotated(rows[(0, label[1], label[2])], label[0])

    if CENTRE in rows and neighbourhood.rotated(rows[CENTRE], 1) != rows[CENTRE]:
        raise CheckFailure("scheme.definition: S does not commute with the rotation at the centre")
    for label, row in rows.items():
        image = row_of(g.reflect(label))
        reflected = {g.reflect(k): w for k, w in row.items()}
        if image != reflected:
            raise CheckFailure(f"scheme.definition: S does not commute with the reflection at point {label}")
