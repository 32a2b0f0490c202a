"""The checker's re-verification of a cone test (umlauf2003 Thm 1; umlauf2005 Thm 4.8), from recorded data.

Everything recorded is verified rather than trusted: the regular mask a is
read off the checker's own rows; each recorded ∇_e-difference mask b must
satisfy (1 + z^-e) b = a exactly, 2b must be nonnegative with stencil sums 1,
and two recorded second-difference masks Q along independent directions must
satisfy (1 + z^-e') Q = 2b with a power of norm below 1 (computed here by
applying the scheme to an impulse). The recorded nets must contain the
differences along each cell's edges and be closed under b; the net points
must refine by the regular stencils (compared with the checker's rows). The
differences come from the checker's own eigenvector; every leaf of every
recorded refinement tree is re-proved.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction

from flint import acb, acb_mat, arb, fmpq, fmpq_mat

from rigsub.check import masks
from rigsub.check.enclosures import inside
from rigsub.check.geometry import RING, Cell, Point, in_cell, key_of, split
from rigsub.check.lattice import CENTRE, Grid, U
from rigsub.check.masks import AXES, Mask, regular_mask
from rigsub.check.neighbourhood import Neighbourhood
from rigsub.check.report import CheckFailure
from rigsub.check.ring import FARTHEST
from rigsub.check.ring import name as ring_name
from rigsub.check.ring import ring as ring_at
from rigsub.kernel.codec import Tree
from rigsub.kernel.errors import Undecided
from rigsub.kernel.limits import MAX_RING_SCALE
from rigsub.kernel.model import Cones, DifferenceScheme, MaskEntry, Net
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import ConeCondition


def _read_mask(entries: tuple[MaskEntry, ...], where: str) -> Mask:
    """A recorded mask: its nonzero entries, each once. (A zero weight changes nothing but the work: the impulse
    norm refines through every entry at every step.)"""
    out: Mask = {}
    for entry in entries:
        if entry.index in out:
            raise CheckFailure(f"{where} records the entry at {entry.index} twice")
        if entry.weight == 0:
            raise CheckFailure(f"{where} records a zero weight at {entry.index} (a mask lists its nonzero entries)")
        out[entry.index] = entry.weight
    return out


def derive_difference_scheme(a: Mask, data: DifferenceScheme, where: str, required: bool) -> tuple[Mask | None, bool]:
    """Re-derive one recorded ∇_e-difference scheme: (the divided mask 2b or None, whether it is usable).

    Every recorded fact is compared with the checker's: the mask must factor a, ``convex`` must be whether 2b
    is convex, each recorded contraction must factor 2b with the recorded norm of its recorded power (exactly)
    below 1. ``required`` (a proved cone test): the scheme must also be convex and convergent.
    """
    e = data.direction
    if data.mask is None:
        if required:
            raise CheckFailure(f"{where}.mask: no ∇{e}-difference scheme is recorded")
        if data.convex or data.contractions:
            raise CheckFailure(f"{where}: without a mask there is no convex or contractive ∇{e}-difference scheme")
        return None, False
    b = _read_mask(data.mask, f"{where}.mask")
    if masks.times_factor(b, e) != a:
        raise CheckFailure(
            f"{where}.mask: the ∇{e}-difference mask does not factor the regular mask: (1 + z^-e) b != a"
        )
    divided = {k: 2 * w for k, w in b.items()}
    convex = all(w >= 0 for w in divided.values()) and all(s == 1 for s in masks.coset_sums(divided).values())
    if data.convex != convex:
        raise CheckFailure(
            f"{where}.convex is {str(data.convex).lower()}, but the divided ∇{e}-difference scheme is "
            + ("convex" if convex else "not convex")
        )
    if required and not convex:
        raise CheckFailure(f"{where}: the divided ∇{e}-difference scheme is not convex")
    directions = [item.direction for item in data.contractions]
    if len(set(directions)) != len(directions):
        raise CheckFailure(
            f"{where}.contractions: a direction is recorded twice (each direction's norm is proved once)"
        )
    good = []
    for i, item in enumerate(data.contractions):
        place = f"{where}.contractions[{i}]"
        f = item.direction
        q = _read_mask(item.mask, f"{place}.mask")
        if masks.times_factor(q, f) != divided:
            raise CheckFailure(f"a recorded second-difference mask of ∇{e} does not factor 2b ({place})")
        norm = masks.impulse_norm(q, item.steps)
        if item.norm != norm:
            raise CheckFailure(f"{place}.norm is not ||∇{f}^{item.steps}|| = {norm} of the divided ∇{e}-scheme")
        if not norm < 1:
            raise CheckFailure(f"the ∇{f}-differences of the divided ∇{e}-scheme are not contractive ({place})")
        good.append(f)
    convergent = any(u[0] * v[1] - u[1] * v[0] != 0 for i, u in enumerate(good) for v in good[i + 1 :])
    if required and not convergent:
        raise CheckFailure(
            f"{where}.contractions: the divided ∇{e}-scheme is not shown convergent (two independent directions needed)"
        )
    return divided, convex and convergent


class Nets:
    """Recorded derivative nets, verified: edge differences included, closed under the difference scheme."""

    def __init__(self, data: tuple[Net, ...], divided: dict[Point, Mask], offset: int, ring: tuple[Cell, ...]) -> None:
        self.offset = offset
        self.divided = divided
        self._children: dict[Cell, list[tuple[Cell, dict[Point, acb_mat]]]] = {}
        self.shapes: dict[Point, dict[tuple[Point, ...], frozenset[Point]]] = {}
        for i, entry in enumerate(data):
            where = f"cones.nets[{i}]"
            e = entry.direction
            if e in self.shapes:
                raise CheckFailure(f"{where}: the ∇{e} nets are recorded twice")
            shapes: dict[tuple[Point, ...], frozenset[Point]] = {}
            for k, shape in enumerate(entry.shapes):
                corners = tuple(sorted(shape.corners))
                if corners in shapes:
                    raise CheckFailure(f"{where}.shapes[{k}]: the net of shape {list(corners)} is recorded twice")
                shapes[corners] = frozenset(shape.bases)
            self.shapes[e] = shapes
        if set(self.shapes) != set(AXES):
            raise CheckFailure("cones.nets: the cone nets are not recorded for both axis directions")
        for e in AXES:
            self._verify(e, ring)

    def _verify(self, e: Point, ring: tuple[Cell, ...]) -> None:
        pending, seen = list(ring), set()
        while pending:
            cell = pending.pop()
            key, _ = key_of(cell)
            if key in seen:
                continue
            seen.add(key)
            if key not in self.shapes[e]:
                raise CheckFailure(f"cones.nets: no ∇{e} net is recorded for the cell shape {list(key)}")
            corners = tuple(key)
            net = self.shapes[e][key]
            for q in self._edges(corners, e):
                if q not in net:
                    raise CheckFailure(
                        f"cones.nets: the ∇{e} net of shape {list(key)} misses the edge difference at {q}"
                    )
            for child in split(corners):
                for q in self.bases(child, e):
                    for old, _ in self.sources(q, e):
                        if old not in net:
                            raise CheckFailure(
                                f"cones.nets: the ∇{e} net of shape {list(key)} is not closed under refinement"
                            )
                pending.append(child)

    def _edges(self, cell: Cell, e: Point) -> set[Point]:
        out = set()
        xs, ys = [p[0] for p in cell], [p[1] for p in cell]
        for x in range(min(xs) - 2 * U + self.offset, max(xs) + U, U):
            for y in range(min(ys) - 2 * U + self.offset, max(ys) + U, U):
                if in_cell(cell, Fraction(x) + Fraction(e[0] * U, 2), Fraction(y) + Fraction(e[1] * U, 2)):
                    out.add((x, y))
        return out

    def bases(self, cell: Cell, e: Point) -> list[Point]:
        """The base points q of the recorded ∇_e derivative net of ``cell`` (each net member is the difference x(q + e)
        - x(q)); CheckFailure when no net is recorded for the cell's shape."""
        key, (x0, y0) = key_of(cell)
        if key not in self.shapes[e]:
            raise CheckFailure(f"cones.nets: no ∇{e} net is recorded for the cell shape {list(key)}")
        return sorted((x0 + dx, y0 + dy) for dx, dy in self.shapes[e][key])

    def sources(self, q: Point, e: Point) -> list[tuple[Point, fmpq]]:
        """The coarse differences (and divided weights) that refine into the difference at fine base point q."""
        ix, iy = (q[0] - self.offset) // U, (q[1] - self.offset) // U
        out = []
        for (kx, ky), w in self.divided[e].items():
            if (ix - kx) % 2 == 0 and (iy - ky) % 2 == 0:
                out.append((((ix - kx) // 2 * U + self.offset, (iy - ky) // 2 * U + self.offset), w))
        return out

    def children(self, cell: Cell) -> list[tuple[Cell, dict[Point, acb_mat]]]:
        """For each child (split4 order) of a cell given relative to its anchor: the child relative to its own
        anchor, and per direction the matrix taking the cell's ∇_e-differences (in the order of ``bases``) to the
        child's: the divided scheme's weights, exactly, as ball matrices (cached).

        Refining doubles coordinates, so the sources of a child's difference lie at the same offsets from the
        parent's anchor wherever the cell is: the matrices depend on the relative corners only.
        """
        if cell not in self._children:
            out = []
            for child in split(cell):
                _, (x0, y0) = key_of(child)
                matrices = {}
                for e in AXES:
                    parent = self.bases(cell, e)
                    position = {q: i for i, q in enumerate(parent)}
                    rows = self.bases(child, e)
                    matrix = fmpq_mat(len(rows), len(parent))
                    for r, q in enumerate(rows):
                        for old, w in self.sources(q, e):
                            if old not in position:
                                raise CheckFailure(
                                    f"cones.nets: the ∇{e} net of shape {list(cell)} is not closed under refinement"
                                )
                            matrix[r, position[old]] += w
                    matrices[e] = acb_mat(matrix)
                out.append((tuple((x - x0, y - y0) for x, y in child), matrices))
            self._children[cell] = out
        return self._children[cell]

    def points(self, cell: Cell) -> set[Point]:
        """Every control point the derivative nets of ``cell`` read (both ends of every net difference, along both
        axes)."""
        out = set()
        for e in AXES:
            for q in self.bases(cell, e):
                out |= {q, (q[0] + e[0] * U, q[1] + e[1] * U)}
        return out


def verify_regular_refinement(space: Neighbourhood, a: Mask, offset: int, nets: Nets, ring: tuple[Cell, ...]) -> None:
    """At every level below the ring's own, every net point of a cell nearer the centre than ``far_bound`` has the
    regular stencil read in chart 0 (the checker's own rows, stated rows included; S is the same at every level, so
    each point is compared once); farther cells and their descendants have it by the bound's argument. The ring's
    own net points are entries of the eigenvector (beyond the neighbourhood: rigsub.check.ring.Outward), within
    ``FARTHEST`` of the centre."""
    grid = space.grid
    for cell in ring:
        for p in nets.points(cell):
            if grid.norm(grid.canon(0, *p)) > FARTHEST:
                raise CheckFailure("cones.nets: a cone net point lies farther from the centre than any ring reaches")
    reach = max((Fraction(grid.norm(label)) for label in space.stated), default=Fraction(0))
    far = far_bound(grid.triangular, a, offset, nets, reach)
    level = [child for cell in ring for child in split(cell)]
    checked: set[Point] = set()
    while level:
        near = [cell for cell in level if _plane_norm(grid.triangular, *key_of(cell)[1]) < far]
        for cell in near:
            for p in nets.points(cell) - checked:
                checked.add(p)
                label = grid.canon(0, *p)
                if label == CENTRE or not _regular_row(space, grid, a, offset, p):
                    raise CheckFailure(
                        f"cones.nets: the refined net point {label} is not refined by the regular stencils"
                    )
        level = [child for cell in near for child in split(cell)]


def regular_ring(space: Neighbourhood, a: Mask, offset: int, nets: Nets) -> tuple[int | None, str | None]:
    """(the smallest k <= MAX_RING_SCALE whose ring 2^k Omega passes ``verify_regular_refinement``, why Omega does
    not), or (None, why Omega does not). On 2^k Omega the map is lambda^-k times the map on Omega (x(u/2) =
    lambda x(u)), its derivatives (2 lambda)^-k times those on Omega: the same cones (umlauf2003 Thm 1)."""
    first = None
    for scale in range(MAX_RING_SCALE + 1):
        try:
            verify_regular_refinement(space, a, offset, nets, ring_at(space.lattice, scale))
        except CheckFailure as problem:
            first = first or str(problem)
            continue
        return scale, first
    return None, first


def _plane_norm(triangular: bool, x: Fraction | int, y: Fraction | int) -> Fraction:
    """The ring norm continued to the whole chart plane: x + y on triangles, max(x, y) on squares."""
    return Fraction(x + y) if triangular else Fraction(max(x, y))


def far_bound(triangular: bool, a: Mask, offset: int, nets: Nets, reach: Fraction) -> Fraction:
    """A norm F >= 1 of cell anchors beyond which net points have plane norm > max(0, reach) and their stencil
    points plane norm > 0.

    A chart-0 point of positive plane norm is neither the centre nor outside sectors n-1, 0, 1 (it is its own
    canonical position), so the lattice there is regular; a point farther than every stated row (``reach``, the
    largest norm of a point whose row the definition states) has the operator's regular rule. For a net point
    p = anchor + t and a stencil point q = p/2 + offset/2 - k U/2 (k anywhere in the mask's bounding box: a zero
    weight must not hide a point of an element's stencil), the norm is positively homogeneous with
    N(c + s) >= N(c) + (s_x + s_y, resp. min(s_x, s_y)). On squares N > 0 is not convex, but the stencil box lies
    above its corner of largest k, hence in x > 0 or in y > 0, two sectors exactly as in chart 0. Children's
    anchors are at least twice their parent's, so a cell beyond F has only descendants beyond F.
    """

    def least(shifts: list[tuple[Fraction, Fraction]]) -> Fraction:
        return min(sx + sy if triangular else min(sx, sy) for sx, sy in shifts)

    bases = [t for e in AXES for shape in nets.shapes[e].values() for t in shape]
    net = least([(Fraction(tx + dx * U), Fraction(ty + dy * U)) for tx, ty in bases for dx, dy in ((0, 0), *AXES)])
    box = [
        (kx, ky)
        for kx in range(min(k[0] for k in a), max(k[0] for k in a) + 1)
        for ky in range(min(k[1] for k in a), max(k[1] for k in a) + 1)
    ]
    stencil = least([(Fraction(offset - kx * U, 2), Fraction(offset - ky * U, 2)) for kx, ky in box])
    return max(Fraction(1), 1 + reach - net, 1 - net - 2 * stencil)


def _regular_row(space: Neighbourhood, grid: Grid, a: Mask, offset: int, p: Point) -> bool:
    ix, iy = (p[0] - offset) // U, (p[1] - offset) // U
    expected: dict[tuple[int, int, int], fmpq] = {}
    for (kx, ky), w in a.items():
        if (ix - kx) % 2 or (iy - ky) % 2:
            continue
        old = grid.canon(0, (ix - kx) // 2 * U + offset, (iy - ky) // 2 * U + offset)
        expected[old] = expected.get(old, fmpq(0)) + w
    actual = {}
    for label, weight in space.row(grid.canon(0, *p)).items():
        value = weight.as_rational()
        if value is None:
            return False
        actual[label] = value
    return {k: v for k, v in expected.items() if v != 0} == actual


Values = dict[Point, acb_mat]
"""For each axis direction, a cell's differences as a column in the order of ``Nets.bases``."""


def _entries(column: acb_mat) -> list[acb]:
    return [column[i, 0] for i in range(column.nrows())]


def axis_conditions(values: Values) -> bool:
    """Every ∇(1,0)-difference in {Re > 0, Im < 0} and every ∇(0,1)-difference in {Re > 0, Im > 0}: conditions
    2, (4), (5) of umlauf2003 Thm 1 for a normalised (symmetric) segment."""
    first, second = _entries(values[AXES[0]]), _entries(values[AXES[1]])
    return all(w.real > 0 and w.imag < 0 for w in first) and all(w.real > 0 and w.imag > 0 for w in second)


def condition_4_fails(values: Values) -> bool:
    """Condition (4) provably fails: a difference has Re < 0 (B1 ∪ B3 is not in an open half-plane)."""
    return any(w.real < 0 for e in AXES for w in _entries(values[e]))


def condition_5_fails(values: Values) -> bool:
    """Condition (5) provably fails: a ∇(1,0)-difference above or a ∇(0,1)-difference below the axis of symmetry."""
    first, second = _entries(values[AXES[0]]), _entries(values[AXES[1]])
    return any(w.imag > 0 for w in first) or any(w.imag < 0 for w in second)


def axis_failure(values: Values) -> bool:
    """A condition provably fails (umlauf2003 Thm 1's (4) or (5) in axis form)."""
    return condition_4_fails(values) or condition_5_fails(values)


LEAVES = {Truth.TRUE: ("+",), Truth.UNKNOWN: ("+", "-", "?")}
"""The leaves a cone tree of a proved ('true') or undecided cone test may hold."""


def replay(
    cell: Cell,
    values: Values,
    tree: Tree | str,
    nets: Nets,
    depth: int,
    allowed: tuple[str, ...] = ("+",),
    path: str = "",
    where: str = "cones.trees",
    failures: list[Values] | None = None,
) -> set[str]:
    """Re-prove every leaf of a recorded refinement tree (raises on the first leaf that does not verify).

    '+': the conditions hold; '-': a condition provably fails; '?': undecided. '-' and '?' stand only on the
    finest level (``depth``), where the search stops; cells are split only above it. Returns the leaf kinds seen.
    ``cell`` may be given relative to its anchor (the refinement does not depend on where the cell is).
    """
    if isinstance(tree, tuple):
        if len(path) >= depth:
            raise CheckFailure(f"{where}: cone tree node {path or 'root'} is split below the recorded depth {depth}")
        if len(tree) != 4:
            raise CheckFailure(f"{where}: cone tree node {path or 'root'} does not have four subtrees")
        kinds: set[str] = set()
        _, (x0, y0) = key_of(cell)
        relative = tuple((x - x0, y - y0) for x, y in cell)
        for i, ((child, matrices), sub) in enumerate(zip(nets.children(relative), tree, strict=True)):
            refined = {e: matrices[e] * values[e] for e in AXES}
            kinds |= replay(child, refined, sub, nets, depth, allowed, f"{path}{i}", where, failures)
        return kinds
    if tree not in allowed:
        if tree in ("-", "?"):
            raise CheckFailure(f"{where}: cone tree leaf {path or 'root'} is '{tree}', not proved")
        raise CheckFailure(f"{where}: cone tree leaf {path or 'root'} is {tree!r}, not one of {', '.join(allowed)}")
    if tree == "+" and not axis_conditions(values):
        raise CheckFailure(f"{where}: the cone conditions do not verify on cone tree leaf {path or 'root'}")
    if tree == "-":
        if not axis_failure(values):
            raise CheckFailure(f"{where}: cone tree leaf {path or 'root'} records a failure that does not hold")
        if failures is not None:
            failures.append(values)
    if tree in ("-", "?") and len(path) != depth:
        raise CheckFailure(f"{where}: cone tree leaf {path or 'root'} is '{tree}' above the recorded depth {depth}")
    return {tree}


def _least(balls: list[arb]) -> arb:
    out = balls[0]
    for b in balls[1:]:
        out = out.min(b)
    return out


def _largest(balls: list[arb]) -> arb:
    out = balls[0]
    for b in balls[1:]:
        out = out.max(b)
    return out


@dataclass(frozen=True)
class ConeResult:
    """A re-derived cone test: its truth (true or unknown), what was verified, and, for an undecided test, why its
    recorded failing ``condition`` is not the re-derived one (None when it is)."""

    truth: Truth
    note: str
    condition_problem: str | None = None


def _condition_problem(condition: ConeCondition | None, expected: tuple[ConeCondition, ...], why: str) -> str | None:
    if condition in expected:
        return None
    shown = "null" if condition is None else repr(condition.value)
    return f"cones.condition is {shown}, but {why} (expected {' or '.join(repr(c.value) for c in expected)})"


def verify_cones(data: Cones, space: Neighbourhood, control: Callable[[int, int], acb], depth: int) -> ConeResult:
    """Re-derive a recorded cone test; raises CheckFailure when a recorded fact is not re-derived.

    A proved test is re-proved entirely. An undecided one is held to the same standard for what it records: its
    difference schemes' facts, and, when it records the differences, the nets, the refinement, the differences,
    their cones and every leaf of its trees ('+' re-proved, '-' a provable failure); its failing condition must
    be what the checker finds where that is decided exactly or by a provable failure.
    """
    truth, condition = data.truth, data.condition
    if truth is Truth.FALSE:
        raise CheckFailure("cones.truth is 'false': the cone test proves, or leaves undecided; it never refutes")
    proved = truth is Truth.TRUE
    if proved and condition is not None:
        raise CheckFailure(f"cones.condition is {condition.value!r}, but a proved cone test has no failing condition")
    definition = space.definition
    omega = RING[definition.lattice.value]
    a, offset = regular_mask(definition)
    divided, usable = _difference_schemes(data, a, proved)
    recorded = [data.anchor is not None, data.normalisation is not None, bool(data.differences), bool(data.trees)]
    if not any(recorded) and not proved:
        return _undecided_before_differences(data, space, a, offset, divided, usable)
    if not all(recorded):
        missing = ["anchor", "normalisation", "differences", "trees"][recorded.index(False)]
        raise CheckFailure(f"cones.{missing} is not recorded, but the cone test records other differences data")
    if not usable:
        raise CheckFailure("cones.differences are recorded, but a difference scheme is not convex and convergent")
    nets = Nets(data.nets, {e: m for e, m in divided.items() if m is not None}, offset, omega)
    ring = _ring_of_the_trees(data, space, a, offset, nets)
    anchor = (U + offset, U + offset)
    if data.anchor != anchor:
        raise CheckFailure("cones.anchor: the cone normalisation is not at the bisector point")
    values = _differences(data, ring, nets, control, _normalisation(data, control(*anchor)))
    failures: list[Values] = []
    for k, (cell, tree) in enumerate(zip(ring, data.trees, strict=True)):
        start = {e: acb_mat([[values[e][q]] for q in nets.bases(cell, e)]) for e in AXES}
        replay(cell, start, tree, nets, depth, LEAVES[truth], "", f"cones.trees[{k}]", failures)
    if proved:
        return ConeResult(
            truth,
            "cone test re-proved: difference schemes factor a, convex and contractive; nets closed; every leaf holds",
        )
    return _undecided_by_the_trees(condition, failures)


def _difference_schemes(data: Cones, a: Mask, proved: bool) -> tuple[dict[Point, Mask | None], bool]:
    """Both axis directions' difference schemes re-derived from the regular mask (the divided masks by direction),
    and whether both are convex and convergent."""
    divided: dict[Point, Mask | None] = {}
    usable = True
    for i, entry in enumerate(data.difference_schemes):
        where = f"cones.difference_schemes[{i}]"
        e = entry.direction
        if e in divided:
            raise CheckFailure(f"{where}: the ∇{e}-difference scheme is recorded twice")
        divided[e], good = derive_difference_scheme(a, entry, where, proved)
        usable = usable and good
    if set(divided) != set(AXES):
        raise CheckFailure("cones.difference_schemes: the difference schemes of both axis directions are needed")
    return divided, usable


def _undecided_before_differences(
    data: Cones, space: Neighbourhood, a: Mask, offset: int, divided: dict[Point, Mask | None], usable: bool
) -> ConeResult:
    """An undecided cone test that records no differences: its failing condition must be one the checker finds
    before any difference (the difference schemes, or the net, the eigenvector or the normalisation)."""
    condition = data.condition
    note = "undecided cone test: its difference schemes re-derived"
    if not usable:
        why = "a difference scheme is not convex and convergent"
        return ConeResult(data.truth, note, _condition_problem(condition, (ConeCondition.DIFFERENCE_SCHEMES,), why))
    if not data.nets:
        raise CheckFailure("cones.nets is not recorded, but both difference schemes are convex and convergent")
    omega = RING[space.definition.lattice.value]
    nets = Nets(data.nets, {e: m for e, m in divided.items() if m is not None}, offset, omega)
    regular = regular_ring(space, a, offset, nets)[0] is not None
    expected: tuple[ConeCondition, ...] = (ConeCondition.EIGENVECTOR, ConeCondition.NORMALISATION)
    if not regular:
        expected = (ConeCondition.NET, *expected)
    why = "the difference schemes are usable and no differences are recorded"
    if regular:
        why += "; the segment net is refined regularly"
    return ConeResult(data.truth, note + ", nets re-derived", _condition_problem(condition, expected, why))


def _ring_of_the_trees(data: Cones, space: Neighbourhood, a: Mask, offset: int, nets: Nets) -> tuple[Cell, ...]:
    """The ring the trees are over: the smallest 2^k Omega whose refined nets have regular rows, one tree a cell."""
    lattice = space.definition.lattice.value
    scale, problem = regular_ring(space, a, offset, nets)
    if scale is None:
        raise CheckFailure(f"{problem} (and on every ring 2^k Omega, k <= {MAX_RING_SCALE})")
    ring = ring_at(lattice, scale)
    if len(data.trees) != len(ring):
        matching = [k for k in range(MAX_RING_SCALE + 1) if len(ring_at(lattice, k)) == len(data.trees)]
        over = f" (those of the ring {ring_name(matching[0])})" if matching else ""
        if matching and matching[0] < scale:
            try:
                verify_regular_refinement(space, a, offset, nets, ring_at(lattice, matching[0]))
            except CheckFailure as failure:
                over = f" (those of the ring {ring_name(matching[0])}, where {failure})"
        raise CheckFailure(
            f"{len(data.trees)} cone trees recorded (cones.trees){over}, but the smallest ring whose refined nets "
            f"have regular rows is {ring_name(scale)}, of {len(ring)} cells"
        )
    return ring


def _normalisation(data: Cones, at_anchor: acb) -> acb:
    """The factor that turns the map at the bisector point real and positive, with the sign the recorded one has
    (the sign only where the balls decide it)."""
    base = at_anchor.conjugate()
    stored = data.normalisation
    assert stored is not None
    if stored.overlaps(base) and not stored.overlaps(-base):
        factor = base
    elif stored.overlaps(-base) and not stored.overlaps(base):
        factor = -base
    elif not stored.overlaps(base) and not stored.overlaps(-base):
        raise CheckFailure("cones.normalisation: the recorded cone normalisation is inconsistent with the eigenvector")
    else:
        raise Undecided("the cone normalisation's sign is not decided at this precision")
    inside(stored, factor, "cones.normalisation")
    return factor


def _differences(
    data: Cones, ring: tuple[Cell, ...], nets: Nets, control: Callable[[int, int], acb], factor: acb
) -> dict[Point, dict[Point, acb]]:
    """The normalised segment net's differences along both axes (by direction and base point), the recorded ones
    and their cones checked against them."""
    values: dict[Point, dict[Point, acb]] = {}
    for e in AXES:
        bases = sorted({q for cell in ring for q in nets.bases(cell, e)})
        values[e] = {q: (control(q[0] + e[0] * U, q[1] + e[1] * U) - control(*q)) * factor for q in bases}
    seen: set[Point] = set()
    for i, diffs in enumerate(data.differences):
        where = f"cones.differences[{i}]"
        e = diffs.direction
        if e in seen:
            raise CheckFailure(f"{where}: the ∇{e}-differences are recorded twice")
        seen.add(e)
        if e not in values or sorted(diffs.bases) != sorted(values[e]):
            raise CheckFailure(f"{where}.bases: the recorded ∇{e}-differences are not those of the segment net")
        if len(diffs.values) != len(diffs.bases):
            raise CheckFailure(f"{where}.values holds {len(diffs.values)} values for {len(diffs.bases)} base points")
        for j, (q, v) in enumerate(zip(diffs.bases, diffs.values, strict=True)):
            inside(v, values[e][q], f"{where}.values[{j}] (the ∇{e}-difference at {q})")
        args = [w.arg() for w in values[e].values()]
        inside(diffs.cone[0], _least(args), f"{where}.cone[0] (the smallest argument of B{e})")
        inside(diffs.cone[1], _largest(args), f"{where}.cone[1] (the largest argument of B{e})")
    if seen != set(AXES):
        raise CheckFailure("cones.differences must record the differences of both axis directions")
    return values


def _undecided_by_the_trees(condition: ConeCondition | None, failures: list[Values]) -> ConeResult:
    """An undecided cone test whose trees were replayed: its failing condition must be one the first failing leaf
    fails (or, with no failing leaf, one that stays undecided)."""
    note = "undecided cone test: every recorded leaf re-derived ('+' proved, '-' provably failing)"
    expected: tuple[ConeCondition, ...] = (ConeCondition.NONZERO, ConeCondition.HALF_PLANE, ConeCondition.DISJOINT)
    if not failures:
        return ConeResult(Truth.UNKNOWN, note, _condition_problem(condition, expected, "no recorded leaf fails"))
    first = failures[0]
    expected = tuple(
        c
        for c, fails in (
            (ConeCondition.HALF_PLANE, condition_4_fails(first)),
            (ConeCondition.DISJOINT, condition_5_fails(first)),
        )
        if fails
    )
    why = "the first failing leaf of the cone trees fails it"
    return ConeResult(Truth.UNKNOWN, note, _condition_problem(condition, expected, why))
