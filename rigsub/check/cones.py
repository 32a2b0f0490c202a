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

import copy
from fractions import Fraction
from typing import Any

from rigsub.check.lattice import CENTRE, Grid, U
from rigsub.check.rebuild import CheckFailure, Rebuild
from rigsub.core.balls import acb, fmpq
from rigsub.core.schema import SchemaError, read_complex, read_rational, read_real
from rigsub.core.schema import field as need

Point = tuple[int, int]
Mask = dict[Point, fmpq]
Cell = tuple[Point, ...]
AXES: tuple[Point, Point] = ((1, 0), (0, 1))

RING = {
    "triangle": (((U, 0), (2 * U, 0), (U, U)), ((0, U), (U, U), (0, 2 * U)), ((U, 0), (U, U), (0, U))),
    "quad": (
        ((U, 0), (2 * U, 0), (2 * U, U), (U, U)),
        ((U, U), (2 * U, U), (2 * U, 2 * U), (U, 2 * U)),
        ((0, U), (U, U), (U, 2 * U), (0, 2 * U)),
    ),
}
"""The segment domain Omega (umlauf2000 §2) as chart cells, the checker's own copy."""


def split(cell: Cell) -> list[Cell]:
    """The four cells of the refined lattice (doubled coordinates) covering ``cell``, in split4 order."""
    if len(cell) == 3:
        a, b, c = cell

        def mid(p: Point, q: Point) -> Point:
            return (p[0] + q[0], p[1] + q[1])

        ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
        a2, b2, c2 = (2 * a[0], 2 * a[1]), (2 * b[0], 2 * b[1]), (2 * c[0], 2 * c[1])
        return [(a2, ab, ca), (ab, b2, bc), (ca, bc, c2), (ab, bc, ca)]
    x, y = 2 * cell[0][0], 2 * cell[0][1]
    return [
        tuple((x + dx + i, y + dy + j) for i, j in ((0, 0), (U, 0), (U, U), (0, U)))
        for dx, dy in ((0, 0), (U, 0), (U, U), (0, U))
    ]


def key_of(cell: Cell) -> tuple[tuple[Point, ...], Point]:
    anchor = (min(p[0] for p in cell), min(p[1] for p in cell))
    return tuple(sorted((x - anchor[0], y - anchor[1]) for x, y in cell)), anchor


def _read_mask(data: Any) -> Mask:
    out: Mask = {}
    for item in data:
        if not isinstance(item, list) or len(item) != 3:
            raise SchemaError(f"malformed mask entry {item!r}")
        out[(int(item[0]), int(item[1]))] = read_rational(item[2])
    return out


def _times_factor(mask: Mask, e: Point) -> Mask:
    """(1 + z^-e) m(z): entry k is m_k + m_(k+e)."""
    keys = set(mask) | {(k[0] - e[0], k[1] - e[1]) for k in mask}
    out = {k: mask.get(k, fmpq(0)) + mask.get((k[0] + e[0], k[1] + e[1]), fmpq(0)) for k in keys}
    return {k: v for k, v in out.items() if v != 0}


def _impulse_norm(mask: Mask, steps: int) -> fmpq:
    """||S^steps||_inf: refine a unit impulse ``steps`` times and take the largest absolute stencil sum."""
    values: dict[Point, fmpq] = {(0, 0): fmpq(1)}
    for _ in range(steps):
        refined: dict[Point, fmpq] = {}
        for (jx, jy), c in values.items():
            for (kx, ky), w in mask.items():
                target = (2 * jx + kx, 2 * jy + ky)
                refined[target] = refined.get(target, fmpq(0)) + w * c
        values = refined
    modulus = 2**steps
    sums: dict[Point, fmpq] = {}
    for (x, y), w in values.items():
        key = (x % modulus, y % modulus)
        sums[key] = sums.get(key, fmpq(0)) + abs(w)
    return max(sums.values())


def regular_mask(definition: dict[str, Any]) -> tuple[Mask, int]:
    """The mask of the regular stencils, from the checker's own rows at the regular valence; and the lattice offset."""
    regular = copy.deepcopy(definition)
    triangle = need(definition, "lattice") == "triangle"
    regular["valence"] = 6 if triangle else 4
    regular["radius"] = "6"
    regular["tuning"] = []
    for step in regular["steps"]:
        if step.get("op") == "primal-split":
            step["extraordinary_vertex"] = step["regular_vertex"]
        elif step.get("op") == "dual-split":
            step["extraordinary_face"] = step["regular_face"]
    rebuild = Rebuild(regular)
    grid = rebuild.grid
    offset = U // 2 if need(definition, "center") == "face" else 0
    mask: Mask = {}
    for gx in (0, 1):
        for gy in (0, 1):
            p = (2 * U + gx * U + offset, 2 * U + gy * U + offset)
            for label, weight in rebuild.row(grid.canon(0, *p)).items():
                w = weight.as_rational()
                if w is None:
                    raise CheckFailure("the regular stencils are not rational")
                q = grid.regular_coordinates(label)
                kx, ky = (p[0] - offset) - 2 * (q[0] - offset), (p[1] - offset) - 2 * (q[1] - offset)
                mask[(kx // U, ky // U)] = w
    return mask, offset


def _coset_sums(mask: Mask) -> dict[Point, fmpq]:
    sums = {(a, b): fmpq(0) for a in (0, 1) for b in (0, 1)}
    for (x, y), w in mask.items():
        sums[(x % 2, y % 2)] += w
    return sums


def verify_difference_scheme(a: Mask, data: dict[str, Any]) -> Mask:
    """Re-derive one recorded ∇_e-difference scheme; returns the divided mask 2b."""
    e = (int(need(data, "direction", 0)), int(need(data, "direction", 1)))
    raw = need(data, "mask")
    if raw is None:
        raise CheckFailure(f"no ∇{e}-difference scheme is recorded")
    b = _read_mask(raw)
    if _times_factor(b, e) != a:
        raise CheckFailure(f"the recorded ∇{e}-difference mask does not factor the regular mask: (1 + z^-e) b != a")
    divided = {k: 2 * w for k, w in b.items()}
    if any(w < 0 for w in divided.values()) or any(s != 1 for s in _coset_sums(divided).values()):
        raise CheckFailure(f"the divided ∇{e}-difference scheme is not convex")
    good = []
    for item in need(data, "contractions"):
        f = (int(need(item, "direction", 0)), int(need(item, "direction", 1)))
        q = _read_mask(need(item, "mask"))
        if _times_factor(q, f) != divided:
            raise CheckFailure(f"a recorded second-difference mask of ∇{e} does not factor 2b")
        steps = int(need(item, "steps"))
        if not 1 <= steps <= 8 or not _impulse_norm(q, steps) < 1:
            raise CheckFailure(f"the ∇{f}-differences of the divided ∇{e}-scheme are not contractive")
        good.append(f)
    if not any(u[0] * v[1] - u[1] * v[0] != 0 for i, u in enumerate(good) for v in good[i + 1 :]):
        raise CheckFailure(f"the divided ∇{e}-scheme is not shown convergent (two independent directions needed)")
    return divided


def in_cell(cell: Cell, x: Fraction, y: Fraction) -> bool:
    if len(cell) == 4:
        return cell[0][0] <= x <= cell[2][0] and cell[0][1] <= y <= cell[2][1]
    crosses = [
        (cell[(i + 1) % 3][0] - cell[i][0]) * (y - cell[i][1]) - (cell[(i + 1) % 3][1] - cell[i][1]) * (x - cell[i][0])
        for i in range(3)
    ]
    return all(c >= 0 for c in crosses) or all(c <= 0 for c in crosses)


class Nets:
    """Recorded derivative nets, verified: edge differences included, closed under the difference scheme."""

    def __init__(self, data: Any, divided: dict[Point, Mask], offset: int, ring: tuple[Cell, ...]) -> None:
        self.offset = offset
        self.divided = divided
        self.shapes: dict[Point, dict[tuple[Point, ...], frozenset[Point]]] = {}
        for entry in data:
            e = (int(need(entry, "direction", 0)), int(need(entry, "direction", 1)))
            shapes = {}
            for shape in need(entry, "shapes"):
                corners = tuple(sorted((int(p[0]), int(p[1])) for p in need(shape, "corners")))
                shapes[corners] = frozenset((int(q[0]), int(q[1])) for q in need(shape, "bases"))
            self.shapes[e] = shapes
        if set(self.shapes) != set(AXES):
            raise CheckFailure("the cone nets are not recorded for both axis directions")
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
                raise CheckFailure(f"no ∇{e} net is recorded for the cell shape {list(key)}")
            corners = tuple(key)
            net = self.shapes[e][key]
            for q in self._edges(corners, e):
                if q not in net:
                    raise CheckFailure(f"the ∇{e} net of shape {list(key)} misses the edge difference at {q}")
            for child in split(corners):
                for q in self.bases(child, e):
                    for old, _ in self.sources(q, e):
                        if old not in net:
                            raise CheckFailure(f"the ∇{e} net of shape {list(key)} is not closed under refinement")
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
        key, (x0, y0) = key_of(cell)
        if key not in self.shapes[e]:
            raise CheckFailure(f"no ∇{e} net is recorded for the cell shape {list(key)}")
        return sorted((x0 + dx, y0 + dy) for dx, dy in self.shapes[e][key])

    def sources(self, q: Point, e: Point) -> list[tuple[Point, fmpq]]:
        """The coarse differences (and divided weights) that refine into the difference at fine base point q."""
        ix, iy = (q[0] - self.offset) // U, (q[1] - self.offset) // U
        out = []
        for (kx, ky), w in self.divided[e].items():
            if (ix - kx) % 2 == 0 and (iy - ky) % 2 == 0:
                out.append((((ix - kx) // 2 * U + self.offset, (iy - ky) // 2 * U + self.offset), w))
        return out

    def points(self, cell: Cell) -> set[Point]:
        out = set()
        for e in AXES:
            for q in self.bases(cell, e):
                out |= {q, (q[0] + e[0] * U, q[1] + e[1] * U)}
        return out


def verify_regular_refinement(
    rebuild: Rebuild, a: Mask, offset: int, nets: Nets, ring: tuple[Cell, ...], radius: int
) -> None:
    """Net points of the segment lie in the neighbourhood; at every level, every net point of a cell nearer the
    centre than ``far_bound`` has the regular stencil read in chart 0 (checker's own rows; S is the same at
    every level, so each point is compared once); farther cells and their descendants have it by the bound's
    argument."""
    grid = rebuild.grid
    for cell in ring:
        for p in nets.points(cell):
            if grid.norm(grid.canon(0, *p)) > radius:
                raise CheckFailure("a cone net point lies outside the neighbourhood")
    far = far_bound(grid.triangular, a, offset, nets)
    level = [child for cell in ring for child in split(cell)]
    checked: set[Point] = set()
    while level:
        near = [cell for cell in level if _plane_norm(grid.triangular, *key_of(cell)[1]) < far]
        for cell in near:
            for p in nets.points(cell) - checked:
                checked.add(p)
                label = grid.canon(0, *p)
                if label == CENTRE or not _regular_row(rebuild, grid, a, offset, p):
                    raise CheckFailure(f"the refined net point {label} is not refined by the regular stencils")
        level = [child for cell in near for child in split(cell)]


def _plane_norm(triangular: bool, x: Fraction | int, y: Fraction | int) -> Fraction:
    """The ring norm continued to the whole chart plane: x + y on triangles, max(x, y) on squares."""
    return Fraction(x + y) if triangular else Fraction(max(x, y))


def far_bound(triangular: bool, a: Mask, offset: int, nets: Nets) -> Fraction:
    """A norm F >= 1 of cell anchors beyond which net points, and their stencil points, all have plane norm > 0.

    A chart-0 point of positive plane norm is neither the centre nor outside sectors n-1, 0, 1 (it is its own
    canonical position), so the lattice there is regular and the scheme's rules there are the regular ones (a
    definition distinguishes only the extraordinary element's rules, whose stencils reach norm <= 0). For a
    net point p = anchor + t and a stencil point q = p/2 + offset/2 - k U/2 (k anywhere in the mask's bounding
    box: a zero weight must not hide a point of an element's stencil), the norm is positively
    homogeneous with N(c + s) >= N(c) + (s_x + s_y, resp. min(s_x, s_y)). On squares N > 0 is not convex, but the
    stencil box lies above its corner of largest k, hence in x > 0 or in y > 0, two sectors exactly as in chart
    0. Children's anchors are at least
    twice their parent's, so a cell beyond F has only descendants beyond F.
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
    return max(Fraction(1), 1 - net, 1 - net - 2 * stencil)


def _regular_row(rebuild: Rebuild, grid: Grid, a: Mask, offset: int, p: Point) -> bool:
    ix, iy = (p[0] - offset) // U, (p[1] - offset) // U
    expected: dict[Any, fmpq] = {}
    for (kx, ky), w in a.items():
        if (ix - kx) % 2 or (iy - ky) % 2:
            continue
        old = grid.canon(0, (ix - kx) // 2 * U + offset, (iy - ky) // 2 * U + offset)
        expected[old] = expected.get(old, fmpq(0)) + w
    actual = {}
    for label, weight in rebuild.row(grid.canon(0, *p)).items():
        value = weight.as_rational()
        if value is None:
            return False
        actual[label] = value
    return {k: v for k, v in expected.items() if v != 0} == actual


def axis_conditions(values: dict[Point, dict[Point, acb]]) -> bool:
    """Every ∇(1,0)-difference in {Re > 0, Im < 0} and every ∇(0,1)-difference in {Re > 0, Im > 0}: conditions
    2, (4), (5) of umlauf2003 Thm 1 for a normalised (symmetric) segment."""
    first, second = values[AXES[0]].values(), values[AXES[1]].values()
    return all(w.real > 0 and w.imag < 0 for w in first) and all(w.real > 0 and w.imag > 0 for w in second)


def replay(cell: Cell, values: dict[Point, dict[Point, acb]], tree: Any, nets: Nets, path: str = "") -> None:
    """Re-prove every leaf of a recorded refinement tree (raises on the first leaf that does not verify)."""
    if isinstance(tree, list):
        if len(tree) != 4:
            raise CheckFailure(f"cone tree node {path or 'root'} does not have four subtrees")
        for i, (child, sub) in enumerate(zip(split(cell), tree, strict=True)):
            refined = {
                e: {q: sum((values[e][old] * w for old, w in nets.sources(q, e)), acb(0)) for q in nets.bases(child, e)}
                for e in AXES
            }
            replay(child, refined, sub, nets, f"{path}{i}")
        return
    if tree != "+":
        raise CheckFailure(f"cone tree leaf {path or 'root'} is '{tree}', not proved")
    if not axis_conditions(values):
        raise CheckFailure(f"the cone conditions do not verify on cone tree leaf {path or 'root'}")


def verify_cones(data: dict[str, Any], rebuild: Rebuild, definition: dict[str, Any], control: Any, radius: int) -> str:
    """Re-derive a recorded cone proof; returns what was verified (raises CheckFailure otherwise)."""
    kind = need(definition, "lattice")
    ring = RING[kind]
    a, offset = regular_mask(definition)
    divided = {}
    for entry in need(data, "difference_schemes"):
        e = (int(need(entry, "direction", 0)), int(need(entry, "direction", 1)))
        divided[e] = verify_difference_scheme(a, entry)
    if set(divided) != set(AXES):
        raise CheckFailure("the difference schemes of both axis directions are needed")
    nets = Nets(need(data, "nets"), divided, offset, ring)
    verify_regular_refinement(rebuild, a, offset, nets, ring, radius)
    anchor = (U + offset, U + offset)
    if [int(v) for v in need(data, "anchor")] != list(anchor):
        raise CheckFailure("the cone normalisation is not at the bisector point")
    base = control(*anchor).conjugate()
    stored = read_complex(need(data, "normalisation"))
    if stored.overlaps(base):
        factor = base
    elif stored.overlaps(-base):
        factor = -base
    else:
        raise CheckFailure("the recorded cone normalisation is inconsistent with the verified eigenvector")
    values: dict[Point, dict[Point, acb]] = {}
    for e in AXES:
        bases = sorted({q for cell in ring for q in nets.bases(cell, e)})
        values[e] = {q: (control(q[0] + e[0] * U, q[1] + e[1] * U) - control(*q)) * factor for q in bases}
    for entry in need(data, "differences"):
        e = (int(need(entry, "direction", 0)), int(need(entry, "direction", 1)))
        recorded = [(int(q[0]), int(q[1])) for q in need(entry, "bases")]
        if e not in values or sorted(recorded) != sorted(values[e]):
            raise CheckFailure(f"the recorded ∇{e}-differences are not those of the segment net")
        for q, v in zip(recorded, need(entry, "values"), strict=True):
            if not read_complex(v).overlaps(values[e][q]):
                raise CheckFailure(f"the recorded ∇{e}-difference at {q} is inconsistent with the verified one")
        low, high = (read_real(x) for x in need(entry, "cone"))
        args = [w.arg() for w in values[e].values()]
        if not (any(low.overlaps(t) for t in args) and any(high.overlaps(t) for t in args)):
            raise CheckFailure(f"the recorded cone B{e} is inconsistent with the verified differences")
    trees = need(data, "trees")
    if len(trees) != len(ring):
        raise CheckFailure(f"{len(trees)} cone trees recorded, the segment has {len(ring)} cells")
    for cell, tree in zip(ring, trees, strict=True):
        replay(cell, {e: {q: values[e][q] for q in nets.bases(cell, e)} for e in AXES}, tree, nets)
    return "cone test re-proved: difference schemes factor a, convex and contractive; nets closed; every leaf holds"
