"""The checker's ring 2^k Omega: its cells, the smallest k whose refined control points have regular rows, and the
subdominant eigenvector beyond the neighbourhood, by its eigen-equation solved outwards.

The characteristic map satisfies x(u/2) = lambda x(u) (one subdivision step halves the parameter and scales by
lambda; umlauf2000 §2-3), so on 2^k Omega it is lambda^-k times the map on Omega: its Jacobian has the same sign,
x_v the same componentwise signs after normalising at a bisector point (umlauf2000 Cor. 4.3), the outer boundary
the same winding number (Zorin's index), the derivatives the same cones (umlauf2003 Thm 1). A stated row next to
the centre spoils the pieces over Omega (their refined templates use it) but not those farther out; the ring is
moved out to the smallest k that avoids every stated row. Its control points beyond the neighbourhood are entries
of the eigenvector of the whole net: v_p = lambda^-1 (S v)_p, where p's row is the operator's regular rule (stated
rows lie inside the neighbourhood) and uses only points nearer the centre, so S v = lambda v holds on every row.
"""

from __future__ import annotations

from collections.abc import Callable

from flint import acb, fmpq

from rigsub.check.geometry import RING, Cell, split
from rigsub.check.lattice import CENTRE, Label, U
from rigsub.check.neighbourhood import Neighbourhood
from rigsub.check.numbers import Num
from rigsub.check.report import CheckFailure
from rigsub.kernel.limits import MAX_RADIUS, MAX_RING_SCALE

Position = tuple[int, int]
FARTHEST = (2 ** (MAX_RING_SCALE + 1) + MAX_RADIUS) * U
"""The checker refuses control points farther from the centre (a size bound for hostile input): the templates and
cone nets of 2^k Omega, k <= MAX_RING_SCALE, reach norm 2^(k+1) + 1 (9 lattice steps for k = 2 in every shipped
scheme), less than 2^(k+1) plus the largest neighbourhood radius."""


def ring(lattice: str, scale: int) -> tuple[Cell, ...]:
    """The cells of 2^scale Omega: the cells of Omega (umlauf2000 §2) split ``scale`` times (split4 order)."""
    cells = list(RING[lattice])
    for _ in range(scale):
        cells = [child for cell in cells for child in split(cell)]
    return tuple(cells)


def scale_of(cells: list[Cell], lattice: str) -> int | None:
    """The k with ``cells`` = 2^k Omega exactly (cells and corners in the checker's order), or None."""
    for scale in range(MAX_RING_SCALE + 1):
        if list(ring(lattice, scale)) == cells:
            return scale
    return None


def name(scale: int) -> str:
    """The ring's name in messages: 'Omega', '2 Omega', '4 Omega'."""
    return "Omega" if scale == 0 else f"{2**scale} Omega"


def stated_template_point(
    space: Neighbourhood, template: Callable[[Cell], list[Position]], cells: tuple[Cell, ...]
) -> Label | None:
    """The first control point, one level down, of a ring cell's refined template that is the centre or lies within
    the reach of the stated rows (None when there is none).

    Beyond the reach every row is the operator's regular rule, so the refined net there is the regular refinement
    of the eigenvector (S v = lambda v), and the two-scale relation of the regular pieces makes them the limit.
    Deeper levels need no check: a template's nearest point is one step (half a step on the dual grid) nearer the
    centre than its cell's anchor, and refining at least doubles the anchors' norms."""
    grid = space.grid
    reach = max((grid.norm(label) for label in space.stated), default=0)
    for cell in cells:
        for child in split(cell):
            for x, y in template(child):
                point = grid.canon(0, x, y)
                if point == CENTRE or grid.norm(point) <= reach:
                    return point
    return None


def smallest_scale(space: Neighbourhood, template: Callable[[Cell], list[Position]]) -> tuple[int | None, Label | None]:
    """(the smallest k <= MAX_RING_SCALE whose ring's refined templates avoid the stated rows, the point that
    spoils Omega's), or (None, that point) when no such ring exists."""
    lattice = space.lattice
    first = None
    for scale in range(MAX_RING_SCALE + 1):
        point = stated_template_point(space, template, ring(lattice, scale))
        if point is None:
            return scale, first
        first = first if first is not None else point
    return None, first


class Outward:
    """The block-1 eigenvector at sector-0 points beyond the neighbourhood, from the checker's own rows.

    ``plan`` orders the points a set of targets needs so that each row uses only neighbourhood points and earlier
    ones (each old point nearer the centre than the new point: checked), and ``balls`` / ``exact`` evaluate it.
    The rows are exact and kept; the values are the caller's (one dictionary per precision).
    """

    def __init__(self, space: Neighbourhood) -> None:
        self.space = space
        self.inner = set(space.sector_order())
        self._rows: dict[Position, list[tuple[Position, int, Num]]] = {}

    def _row(self, p: Position) -> list[tuple[Position, int, Num]]:
        terms = self._rows.get(p)
        if terms is None:
            grid = self.space.grid
            if grid.norm((0, *p)) > FARTHEST:
                raise CheckFailure(f"the control point {list(p)} lies farther from the centre than any ring reaches")
            terms = []
            for label, w in self.space.row((0, *p)).items():
                if label == CENTRE:
                    continue
                s, x, y = label
                if (x, y) not in self.inner and grid.norm(label) >= grid.norm((0, *p)):
                    raise CheckFailure(
                        f"the row of {[0, *p]} uses {list(label)}, not nearer the centre: the eigenvector is not "
                        "determined outwards there"
                    )
                terms.append(((x, y), s, w))
            self._rows[p] = terms
        return terms

    def plan(self, targets: set[Position], known: set[Position]) -> list[Position]:
        """The points beyond ``known`` (which holds the neighbourhood) that ``targets`` need, nearest first."""
        grid = self.space.grid
        seen: set[Position] = set()
        pending = [p for p in targets if p not in known]
        while pending:
            p = pending.pop()
            if p in seen:
                continue
            seen.add(p)
            pending.extend(q for q, _, _ in self._row(p) if q not in known and q not in seen)
        return sorted(seen, key=lambda p: (grid.norm((0, *p)), p))

    def balls(self, values: dict[Position, acb], lam: acb, targets: set[Position]) -> None:
        """Adds enclosures at the targets (and the points they need) to ``values``, which holds the neighbourhood's
        entries of the eigenvector of every lambda in the ball ``lam`` (inclusion monotone arithmetic)."""
        n = self.space.n
        zeta: dict[int, acb] = {}
        inverse = 1 / lam
        for p in self.plan(targets, set(values)):
            total = acb(0)
            for q, s, w in self._row(p):
                if s not in zeta:
                    zeta[s] = acb(fmpq(2 * s, n)).exp_pi_i() if s else acb(1)
                total += values[q] * zeta[s] * w.ball()
            values[p] = total * inverse

    def exact(self, values: dict[Position, Num], lam: Num, targets: set[Position]) -> None:
        """Adds the exact entries at the targets to ``values`` (an exact eigenvector of the exact ``lam``)."""
        n = self.space.n
        inverse = lam.inverse()
        for p in self.plan(targets, set(values)):
            total = Num.rational(0)
            for q, s, w in self._row(p):
                total = total + values[q] * Num.zeta(n, s) * w
            values[p] = total * inverse
