"""The cone test: regularity and injectivity of the characteristic map from its control net alone.

umlauf2003 Thm 1 (conditions (4), (5)); umlauf2005 Assumption 4.7, Thm 4.8,
Procedure 4.9. Let the divided ∇_e-difference schemes along the chart axes
e = (1, 0), (0, 1) be scalar, convex and convergent
(``rigsub.subdivision.differences``), and let X be the control points of one
segment whose differences determine themselves under refinement (the
closure of ``differences.closes``). Then every derivative of the segment
along e is a convex combination of the ∇_e-differences of X. With the
segment normalised symmetric about the 1-axis (a bisector control point made
real), the test proves in ball arithmetic:

- every difference is nonzero (condition 2),
- every difference lies in the open half-plane Re > 0, so B_1 ∪ B_3 lies in
  an open half-plane (condition (4): |B_1 ∪ B_3| < pi),
- the ∇_(1,0)-differences lie below the real axis and the ∇_(0,1)-differences
  above it, so the cones are disjoint (condition (5)).

Because the normalised net is symmetric (B_3 is the mirror image of B_1),
(4) and (5) hold for some half-plane and separating line exactly when they
hold for these. The axis form also gives umlauf2000 Thm 4.2's hypothesis
(x_v > 0 componentwise, since B_3 lies in the open first quadrant), and a
direct argument: the rays v = 0 and u = 0 map monotonically onto the rays at
angles -pi/n and pi/n, the open sector into the open wedge between them
(the Jacobian has one sign), so the n rotated segments are disjoint and each
is injective (Thm 1's proof), i.e. the characteristic map is regular and
injective.

The segment's domain is Omega, or 2^k Omega (``regular_ring``) when stated rows
next to the extraordinary element keep Omega's refined nets from refining by
the regular mask: the map there is lambda^-k times the map on Omega
(umlauf2000 §2-3), with the same cones.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

from flint import acb, arb, fmpq

from rigsub.analysis.blocks import BlockSpectra
from rigsub.analysis.budget import pay
from rigsub.analysis.characteristic import beyond_neighbourhood, subdominant_eigenvector
from rigsub.exact.eigen import Eigenvalue
from rigsub.kernel.errors import Undecided
from rigsub.kernel.limits import CONE_NODE_STEPS, MAX_RING_SCALE
from rigsub.kernel.truth import Truth
from rigsub.subdivision.differences import (
    CONE_DIRECTIONS,
    DifferenceAnalysis,
    DifferenceScheme,
    Index,
    Point,
    ShapeKey,
    derivative_nets,
    direction_name,
    net_of,
)
from rigsub.subdivision.lattice import UNIT, Charts, LatticeKind
from rigsub.subdivision.matrix import SubdivisionMatrix, build_subdivision_matrix
from rigsub.subdivision.patches import LOOP_RING, QUAD_RING, children, scaled_ring

SEGMENT_CELLS: dict[LatticeKind, tuple[tuple[Point, ...], ...]] = {
    LatticeKind.TRIANGLE: LOOP_RING,
    LatticeKind.QUAD: QUAD_RING,
}
"""The cells of the normalised segment's domain (umlauf2000 §2: Omega^Delta, Omega^Square)."""


SegmentNets = dict[Index, dict[ShapeKey, frozenset[Point]]]
"""For each cone direction, the derivative net of every cell shape (``differences.derivative_nets``)."""


@dataclass(frozen=True)
class Cone:
    """The ∇_e-differences c(q + e) - c(q) of the normalised segment net, for the base points q (chart units)."""

    direction: Index
    bases: tuple[Point, ...]
    values: tuple[acb, ...]

    def angles(self) -> tuple[arb, arb]:
        """Enclosures of the smallest and largest argument (radians): the cone B_e as an interval of angles."""
        args = [v.arg() for v in self.values]
        return min(args, key=lambda a: float(a.mid())), max(args, key=lambda a: float(a.mid()))


@dataclass(frozen=True)
class ConeProof:
    """The outcome of the cone test; ``condition`` names what failed or was undecided ('' when proved)."""

    truth: Truth
    condition: str
    reason: str
    escalate: bool = False
    anchor: Point | None = None
    factor: acb | None = None
    cones: tuple[Cone, ...] = ()
    eigenvector: tuple[acb, ...] = ()
    index: int = -1
    nets: SegmentNets | None = None
    trees: tuple[Tree, ...] = ()
    schemes: tuple[DifferenceScheme, ...] = ()


def degrees(angle: arb) -> str:
    """An angle (radians, a ball) as degrees with two decimals, for messages only (the midpoint in floating point
    decides nothing)."""
    return f"{float((angle * 180 / arb.pi()).mid()):.2f}°"


def cone_conditions(below: Cone, above: Cone) -> tuple[Truth, str, str]:
    """Conditions 2, (4) and (5) of umlauf2003 Thm 1 in axis form, decided in ball arithmetic.

    ``below`` holds the ∇_(1,0)-differences, ``above`` the ∇_(0,1)-differences
    of a normalised segment. Returns (truth, condition, reason); a condition
    that provably fails gives False with the amount by which it fails.
    """
    pending: list[tuple[str, str]] = []
    for cone in (below, above):
        for q, w in zip(cone.bases, cone.values, strict=True):
            if w.contains(0):
                at = f"at ({q[0] / UNIT:g}, {q[1] / UNIT:g})"
                pending.append(("2", f"the {direction_name(cone.direction)}-difference {at} is not provably nonzero"))
                break
    low_b, high_b = below.angles()
    low_a, high_a = above.angles()
    everything = [*below.values, *above.values]
    if any(w.real < 0 for w in everything):
        span = max(high_a, high_b, key=lambda a: float(a.mid())) - min(low_a, low_b, key=lambda a: float(a.mid()))
        return (
            Truth.FALSE,
            "(4)",
            f"condition (4) fails: a difference has negative real part; B1 ∪ B3 spans {degrees(span)} (not < 180°)",
        )
    if not all(w.real > 0 for w in everything):
        pending.append(("(4)", "condition (4) undecided: a difference's real part is not provably positive"))
    wrong_b = [w for w in below.values if w.imag > 0]
    wrong_a = [w for w in above.values if w.imag < 0]
    if wrong_b or wrong_a:
        if wrong_b:
            where = f"a ∇(1,0)-difference lies above the axis of symmetry (B1 reaches {degrees(high_b)})"
        else:
            where = f"a ∇(0,1)-difference lies below the axis of symmetry (B3 reaches {degrees(low_a)})"
        return (
            Truth.FALSE,
            "(5)",
            f"condition (5) fails: {where}; the mirror-image cones of the segment intersect",
        )
    if not (all(w.imag < 0 for w in below.values) and all(w.imag > 0 for w in above.values)):
        pending.append(("(5)", "condition (5) undecided: a difference is not provably off the axis of symmetry"))
    if pending:
        return Truth.UNKNOWN, pending[0][0], pending[0][1]
    span = high_a - low_b
    gap = low_a - high_b
    return (
        Truth.TRUE,
        "",
        f"cone test (umlauf2003 Thm 1): {len(below.values)} ∇(1,0)- and {len(above.values)} ∇(0,1)-differences, "
        f"none zero; B1 ⊂ [{degrees(low_b)}, {degrees(high_b)}], B3 ⊂ [{degrees(low_a)}, {degrees(high_a)}]: "
        f"B1 ∪ B3 spans {degrees(span)} < 180°, the cones are {degrees(gap)} apart",
    )


def segment_nets(analysis: DifferenceAnalysis, kind: LatticeKind) -> SegmentNets:
    """The derivative nets of every cell shape, for both cone directions."""
    cells = SEGMENT_CELLS[kind]
    return {e: derivative_nets(cells, analysis.offset, e, analysis.mask_of(e)) for e in CONE_DIRECTIONS}


def _net_points(cell: Sequence[Point], e: Index, nets: SegmentNets) -> set[Point]:
    out = set()
    for q in net_of(cell, nets[e]):
        out |= {q, (q[0] + e[0] * UNIT, q[1] + e[1] * UNIT)}
    return out


def _faithful(matrix: SubdivisionMatrix, analysis: DifferenceAnalysis, point: Point) -> bool:
    """Whether the row of S at the label of chart-0 point ``point`` is the regular mask read in chart 0 (exactly)."""
    charts = matrix.charts
    offset = analysis.offset
    ix, iy = (point[0] - offset) // UNIT, (point[1] - offset) // UNIT
    expected: dict[tuple[int, int, int], fmpq] = {}
    for (kx, ky), w in analysis.mask.items():
        if (ix - kx) % 2 or (iy - ky) % 2:
            continue
        old = charts.canonical(0, (ix - kx) // 2 * UNIT + offset, (iy - ky) // 2 * UNIT + offset)
        if not matrix.contains(old):
            return False
        expected[old] = expected.get(old, fmpq(0)) + w
    actual = matrix.row(charts.canonical(0, *point))
    return {k: v for k, v in expected.items() if v != 0} == actual


def _stencil_points(analysis: DifferenceAnalysis, point: Point) -> list[Point]:
    """The old chart-0 points that the regular mask uses for the new point ``point``."""
    offset = analysis.offset
    ix, iy = (point[0] - offset) // UNIT, (point[1] - offset) // UNIT
    return [
        ((ix - kx) // 2 * UNIT + offset, (iy - ky) // 2 * UNIT + offset)
        for kx, ky in analysis.mask
        if (ix - kx) % 2 == 0 and (iy - ky) % 2 == 0
    ]


def _away_from_centre(charts: Charts, analysis: DifferenceAnalysis, point: Point) -> bool:
    """Whether the regular stencil of ``point`` uses only points of sectors n-1, 0, 1 other than the centre, each at
    its own chart-0 position: then only regular rules act there and chart 0 is the mesh (the operators' rules
    differ from the regular ones at the centre alone)."""
    for q in _stencil_points(analysis, point):
        label = charts.canonical(0, *q)
        if label[0] < 0 or label[0] not in (0, 1, charts.valence - 1) or charts.in_chart(label, 0) != q:
            return False
    return True


def _drop(kind: LatticeKind, shift: tuple[Fraction, Fraction]) -> Fraction:
    """A lower bound on N(a + shift) - N(a) for every a, where N is the chart norm extended to the plane."""
    return shift[0] + shift[1] if kind is LatticeKind.TRIANGLE else min(shift)


def far_norm(kind: LatticeKind, analysis: DifferenceAnalysis, nets: SegmentNets, reach: Fraction) -> Fraction:
    """A bound F such that every cell of the closed quadrant whose anchor has norm N >= F, and every descendant of
    it, has only net points that refine by the regular mask read in chart 0 (``reach``: the largest norm of a point
    whose row the scheme states).

    With N(x, y) = x + y (triangles) or max(x, y) (squares) on the whole chart
    plane: a chart-0 point with N > 0 is not the centre and lies in sector 0,
    1 or n-1 at its own chart-0 position (canonical form), so the mesh there
    is the regular lattice. A net point is p = anchor + t (t from the cell's
    template), its stencil points are q = p/2 + offset/2 - k UNIT/2 (k in the
    mask's bounding box, so that a zero weight cannot hide a point of an
    element's stencil; the corner of largest k is the worst case, as drop
    decreases in k); N is positively homogeneous and N(a + s) >= N(a) + drop(s), so
    N(q) >= (N(anchor) + min drop(t)) / 2 + drop(offset/2 - k_max UNIT/2).
    F >= 1 makes that (and N(p)) positive, and F >= reach + 1 - min drop(t) puts every net point beyond the stated
    rows, where the operator's regular rules act. On triangles N > 0 is a half-plane;
    on squares it is three quadrants, but the whole stencil box lies above its
    corner of largest k, so in x > 0 or in y > 0: a half-plane of two sectors
    laid out exactly as in chart 0, so such a net point has the regular rule. Children's
    anchors are at least twice their parent's (coordinates double), so the
    bound is inherited by every descendant.
    """
    templates = [t for e in CONE_DIRECTIONS for net in nets[e].values() for t in net]
    shifted = [(t[0] + e[0] * UNIT, t[1] + e[1] * UNIT) for t in templates for e in ((0, 0), *CONE_DIRECTIONS)]
    net_drop = min(_drop(kind, (Fraction(x), Fraction(y))) for x, y in shifted)
    half = Fraction(analysis.offset, 2)
    top_x, top_y = max(k[0] for k in analysis.mask), max(k[1] for k in analysis.mask)
    stencil_drop = _drop(kind, (half - Fraction(top_x * UNIT, 2), half - Fraction(top_y * UNIT, 2)))
    return max(Fraction(1), max(-net_drop, -2 * stencil_drop - net_drop, reach - net_drop) + 1)


def _cell_norm(kind: LatticeKind, cell: Sequence[Point]) -> int:
    """N of the cell's anchor (min x, min y): a lower bound of N over the cell."""
    x, y = min(p[0] for p in cell), min(p[1] for p in cell)
    return x + y if kind is LatticeKind.TRIANGLE else max(x, y)


def regular_refinement(
    matrix: SubdivisionMatrix, analysis: DifferenceAnalysis, nets: SegmentNets, cells: Sequence[Sequence[Point]]
) -> None:
    """Check that the model behind the cone test describes the scheme over the ring ``cells`` (Omega or 2^k Omega;
    Undecided naming the first violation, which more precision cannot change, otherwise).

    The test computes the differences of refined nets in chart 0 by the
    regular mask. That is the scheme's refinement of the labelled points when,
    at every level below the ring's own, each net point refines by the regular
    mask read through the charts (the ring's own net points are entries of the
    eigenvector, beyond the neighbourhood by rigsub.subdivision.extension).
    Cells at least ``far_norm`` from the centre (and their descendants) do so
    by construction; for the others (each point once: S is the same at every
    level), inside the neighbourhood each net point's
    row of the untuned S must equal the mask exactly; outside, its stencil must
    stay away from the centre in sectors n-1, 0, 1, else the rows of a larger
    exact S are compared. Then by the lattice identity
    a(z)(z^-e - 1) = b(z)(z^-2e - 1) the refined differences are the
    difference scheme applied to the parent's.
    """
    rules = matrix.rules
    charts = matrix.charts
    kind = rules.lattice
    limit = rules.radius * UNIT
    stated_reach = max((Fraction(charts.norm(label)) for label, _ in rules.stated), default=Fraction(0))
    far = far_norm(kind, analysis, nets, stated_reach)
    level = [child for cell in cells for child in children(cell)]
    outside: set[Point] = set()
    checked: set[Point] = set()
    while level:
        near = [cell for cell in level if _cell_norm(kind, cell) < far]
        for cell in near:
            points = {p for e in CONE_DIRECTIONS for p in _net_points(cell, e, nets)} - checked
            checked |= points
            for p in points:
                if charts.norm(charts.canonical(0, *p)) <= limit:
                    if not _faithful(matrix, analysis, p):
                        raise Undecided(_unfaithful(charts, p), escalate=False)
                elif not _away_from_centre(charts, analysis, p):
                    outside.add(p)
        level = [child for cell in near for child in children(cell)]
    if outside:
        reach = max(charts.norm(charts.canonical(0, *p)) for p in outside)
        extended = build_subdivision_matrix(dataclasses.replace(rules, radius=Fraction(reach, UNIT)))
        for p in sorted(outside):
            if not _faithful(extended, analysis, p):
                raise Undecided(_unfaithful(charts, p), escalate=False)


def _unfaithful(charts: Charts, p: Point) -> str:
    return f"the refined net point {charts.canonical(0, *p)} is not refined by the regular stencils in chart 0"


def regular_ring(
    matrix: SubdivisionMatrix, analysis: DifferenceAnalysis, nets: SegmentNets
) -> tuple[int | None, Undecided | None]:
    """(the smallest k <= MAX_RING_SCALE whose ring 2^k Omega passes ``regular_refinement``, why Omega does not),
    or (None, why Omega does not). The map on 2^k Omega is lambda^-k times the map on Omega (x(u/2) = lambda x(u),
    umlauf2000 §2-3), its derivatives along e (2 lambda)^-k times: the same cones, so umlauf2003 Thm 1's
    conditions hold for one exactly when they hold for the other."""
    first = None
    for scale in range(MAX_RING_SCALE + 1):
        try:
            regular_refinement(matrix, analysis, nets, scaled_ring(SEGMENT_CELLS[matrix.rules.lattice], scale))
        except Undecided as problem:
            first = first or problem
            continue
        return scale, first
    return None, first


def cone_bases(cells: Sequence[Sequence[Point]], nets: SegmentNets) -> dict[Index, tuple[Point, ...]]:
    """For each cone direction e, the base points q of the ∇_e-differences of the segment net X over ``cells``."""
    out: dict[Index, tuple[Point, ...]] = {}
    for e in CONE_DIRECTIONS:
        bases: set[Point] = set()
        for cell in cells:
            bases |= net_of(cell, nets[e])
        out[e] = tuple(sorted(bases, key=lambda p: (p[1], p[0])))
    return out


def bisector_anchor(offset: int) -> Point:
    """A control point on the segment's bisector (fixed by the symmetry (x, y) -> (y, x))."""
    return (UNIT + offset, UNIT + offset)


Tree = str | list["Tree"]
"""'+' a cell whose cones satisfy the conditions; '?' undecided; '-' a condition fails on the finest net; a list of
four subtrees for a cell whose nets were refined (children in split4 order)."""

Values = dict[Index, dict[Point, acb]]
"""For each cone direction: the (normalised) difference at each base point of a cell's net."""


def refine_values(
    cell: Sequence[Point], values: Values, nets: SegmentNets, analysis: DifferenceAnalysis
) -> list[Values]:
    """The nets of the four children (doubled coordinates): each difference is the divided ∇_e-difference scheme
    2b applied to the cell's differences (convex combinations; the nets are closed, so all inputs are present)."""
    offset = analysis.offset
    out: list[Values] = []
    for child in children(cell):
        child_values: Values = {}
        for e in CONE_DIRECTIONS:
            mask = analysis.mask_of(e)
            parent = values[e]
            current: dict[Point, acb] = {}
            for q in net_of(child, nets[e]):
                ix, iy = (q[0] - offset) // UNIT, (q[1] - offset) // UNIT
                total = acb(0)
                for (kx, ky), w in mask.items():
                    if (ix - kx) % 2 or (iy - ky) % 2:
                        continue
                    total += parent[((ix - kx) // 2 * UNIT + offset, (iy - ky) // 2 * UNIT + offset)] * (2 * w)
                current[q] = total
            child_values[e] = current
        out.append(child_values)
    return out


def _cones_of(values: Values) -> tuple[Cone, Cone]:
    first, second = (Cone(e, tuple(values[e]), tuple(values[e][q] for q in values[e])) for e in CONE_DIRECTIONS)
    return first, second


@dataclass
class _Search:
    nets: SegmentNets
    analysis: DifferenceAnalysis
    leaves: int = 0
    deepest: int = 0
    failure: tuple[Truth, str, str] | None = None

    def prove(self, cell: Sequence[Point], values: Values, depth: int, level: int = 0) -> Tree:
        truth, condition, reason = cone_conditions(*_cones_of(values))
        if truth is Truth.TRUE:
            self.leaves += 1
            self.deepest = max(self.deepest, level)
            return "+"
        cells = children(cell) if depth > 0 else []
        if not cells or not pay(CONE_NODE_STEPS * len(cells)):
            if self.failure is None or (self.failure[0] is Truth.UNKNOWN and truth is Truth.FALSE):
                self.failure = (truth, condition, reason)
            return "-" if truth is Truth.FALSE else "?"
        return [
            self.prove(child, child_values, depth - 1, level + 1)
            for child, child_values in zip(cells, refine_values(cell, values, self.nets, self.analysis), strict=True)
        ]


def prove_cones(
    matrix: SubdivisionMatrix, spectra: BlockSpectra, lam: Eigenvalue, analysis: DifferenceAnalysis, depth: int
) -> ConeProof:
    """The cone test for the characteristic map of lambda (the subdominant eigenvalue of block 1).

    The conditions are tried on each segment cell's net; where they do not
    hold the net is refined by the difference schemes (the derivative over a
    sub-cell lies in the convex hull of the sub-cell's refined net), up to
    ``depth`` times.
    """
    kind = matrix.rules.lattice
    schemes = tuple(analysis.schemes[e] for e in CONE_DIRECTIONS)
    unusable = [scheme for scheme in schemes if not scheme.usable]
    if unusable:
        return ConeProof(Truth.UNKNOWN, "1", f"condition 1 fails: {unusable[0].reason()}", schemes=schemes)
    nets = segment_nets(analysis, kind)
    base = matrix
    if matrix.rules.tuning:
        base = build_subdivision_matrix(dataclasses.replace(matrix.rules, tuning=()))
    scale, problem = regular_ring(base, analysis, nets)
    if scale is None:
        assert problem is not None
        reason = f"the segment net is not refined regularly: {problem.reason}"
        if MAX_RING_SCALE:
            reason += f" (and on every ring 2^k Omega, k <= {MAX_RING_SCALE})"
        return ConeProof(Truth.UNKNOWN, "net", reason, nets=nets, schemes=schemes)
    cells = scaled_ring(SEGMENT_CELLS[kind], scale)
    try:
        vector, index = subdominant_eigenvector(matrix, spectra, lam)
    except Undecided as undecided:
        return ConeProof(Truth.UNKNOWN, "eigenvector", undecided.reason, escalate=True, nets=nets, schemes=schemes)
    bases_of = cone_bases(cells, nets)
    anchor = bisector_anchor(analysis.offset)
    points = {anchor}
    for e, bases in bases_of.items():
        for q in bases:
            points |= {q, (q[0] + e[0] * UNIT, q[1] + e[1] * UNIT)}
    try:
        beyond = beyond_neighbourhood(matrix, vector, lam.ball, points)
    except Undecided as undecided:
        return ConeProof(Truth.UNKNOWN, "net", undecided.reason, nets=nets, schemes=schemes)
    control = spectra.symmetry.control_net(vector, points, beyond)
    pivot = control[anchor]
    if pivot.contains(0):
        reason = "the bisector control point is not provably nonzero"
        return ConeProof(Truth.UNKNOWN, "normalisation", reason, True, nets=nets, schemes=schemes)
    factor = pivot.conjugate()
    differences = {
        e: {q: (control[(q[0] + e[0] * UNIT, q[1] + e[1] * UNIT)] - control[q]) * factor for q in bases}
        for e, bases in bases_of.items()
    }
    if sum((w for d in differences.values() for w in d.values()), acb(0)).real < 0:
        factor = -factor
        differences = {e: {q: -w for q, w in d.items()} for e, d in differences.items()}
    cones = _cones_of(differences)
    whole = cone_conditions(*cones)
    search = _Search(nets, analysis)
    trees = tuple(
        search.prove(cell, {e: {q: differences[e][q] for q in net_of(cell, nets[e])} for e in CONE_DIRECTIONS}, depth)
        for cell in cells
    )
    on_ring = f" on the ring {2**scale} Omega" if scale else ""
    proof = ConeProof(
        Truth.TRUE, "", whole[2] + on_ring, False, anchor, factor, cones, tuple(vector), index, nets, trees, schemes
    )
    if search.failure is None:
        if whole[0] is Truth.TRUE:
            return proof
        reason = (
            f"cone test with refined nets{on_ring} ({search.leaves} cells, depth <= {search.deepest}; on the "
            f"unrefined net X: {whole[2]})"
        )
        return dataclasses.replace(proof, reason=reason)
    truth, condition, reason = search.failure
    return dataclasses.replace(
        proof,
        truth=Truth.UNKNOWN,
        condition=condition,
        reason=f"{reason} (on a cell refined {depth} times)",
        escalate=truth is Truth.UNKNOWN,
    )


__all__ = [
    "SEGMENT_CELLS",
    "Cone",
    "ConeProof",
    "SegmentNets",
    "Tree",
    "Values",
    "bisector_anchor",
    "cone_bases",
    "cone_conditions",
    "degrees",
    "far_norm",
    "prove_cones",
    "refine_values",
    "regular_refinement",
    "segment_nets",
]
