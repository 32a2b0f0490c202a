"""∇-difference schemes of a scheme's regular stencils, decided exactly (umlauf2003 §2; umlauf2005 Thm 2.3–2.5).

On the regular lattice a scheme is c'_k = sum_j a_(k-2j) c_j with a finite
mask a; points are indexed by their chart coordinates in lattice units (dual
lattices shifted by (1/2, 1/2) to integers). The differences
(∇_e c)_k = c_(k+e) - c_k obey a scalar scheme exactly when 1 + z^(-e)
divides the symbol a(z); its mask is b = a / (1 + z^(-e)) (umlauf2005 after
Thm 2.3), and the divided differences 2^m ∇_e c^m obey the scheme with mask
2b (Remark 2.4). That scheme uses convex combinations when 2b >= 0 and every
coset of 2b sums to 1 (Assumption 4.7). It converges, so that its limit is
the derivative along e (Thm 2.5), when for two independent directions e' its
own difference scheme 2b / (1 + z^(-e')) has a power of infinity-norm below 1
(Thm 2.3; Dyn 1992, contractivity).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

from flint import fmpq

from rigsub.kernel.errors import SchemeError
from rigsub.subdivision.lattice import UNIT, CenterKind, Charts, LatticeKind
from rigsub.subdivision.matrix import build_subdivision_matrix, regular_version
from rigsub.subdivision.rules import Rules

Index = tuple[int, int]
Mask = dict[Index, fmpq]
Point = tuple[int, int]
"""A chart point in units of 1/UNIT."""

GRID_DIRECTIONS: dict[LatticeKind, tuple[Index, ...]] = {
    LatticeKind.TRIANGLE: ((1, 0), (0, 1), (-1, 1)),
    LatticeKind.QUAD: ((1, 0), (0, 1)),
}
"""The edge directions of the lattice in chart coordinates: umlauf2003's e_1, e_3, e_2 on triangles (e_3 = e_1 +
e_2 there is the chart axis (0, 1) here), e_1, e_2 on squares."""

CONE_DIRECTIONS: tuple[Index, Index] = ((1, 0), (0, 1))
"""The two directions of the cone test: the chart axes E_s, E_(s+1) (umlauf2003 Thm 1: e_1 and e_3)."""

MAX_POWER = 6


def _dot(k: Index, e: Index) -> int:
    return k[0] * e[0] + k[1] * e[1]


def divide(mask: Mask, e: Index) -> Mask | None:
    """b with a(z) = (1 + z^(-e)) b(z), i.e. a_k = b_k + b_(k+e), exactly; None when 1 + z^(-e) does not divide a.

    Along each line k0 + t e the recurrence b_k = a_k - b_(k+e) runs down
    from the top of the support; a is divisible exactly when it ends at zero.
    """
    lines: dict[int, list[Index]] = {}
    for k in mask:
        lines.setdefault(k[0] * e[1] - k[1] * e[0], []).append(k)
    quotient: Mask = {}
    for keys in lines.values():
        top = max(keys, key=lambda k: _dot(k, e))
        bottom = _dot(min(keys, key=lambda k: _dot(k, e)), e)
        carry = fmpq(0)
        k = top
        while _dot(k, e) >= bottom:
            carry = mask.get(k, fmpq(0)) - carry
            if carry != 0:
                quotient[k] = carry
            k = (k[0] - e[0], k[1] - e[1])
        if carry != 0:
            return None
    return quotient


def times_factor(mask: Mask, e: Index) -> Mask:
    """(1 + z^(-e)) b(z): the inverse of ``divide``."""
    out: Mask = {}
    for (x, y), w in mask.items():
        for k in ((x, y), (x - e[0], y - e[1])):
            total = out.get(k, fmpq(0)) + w
            if total == 0:
                out.pop(k, None)
            else:
                out[k] = total
    return out


def scaled(mask: Mask, factor: int) -> Mask:
    """The mask with every weight multiplied by ``factor`` (exactly)."""
    return {k: w * factor for k, w in mask.items()}


def coset_sums(mask: Mask, modulus: int = 2) -> dict[Index, fmpq]:
    """Sum of the mask over each coset k = gamma mod ``modulus``: the total weight of each stencil."""
    sums: dict[Index, fmpq] = {(gx, gy): fmpq(0) for gx in range(modulus) for gy in range(modulus)}
    for (x, y), w in mask.items():
        key = (x % modulus, y % modulus)
        sums[key] = sums[key] + w
    return sums


def power_mask(mask: Mask, steps: int) -> Mask:
    """The mask of ``steps`` rounds of the scheme: q(z) q(z^2) ... q(z^(2^(steps-1)))."""
    out: Mask = dict(mask)
    for level in range(1, steps):
        scale = 2**level
        product: Mask = {}
        for (x, y), w in out.items():
            for (u, v), c in mask.items():
                k = (x + scale * u, y + scale * v)
                product[k] = product.get(k, fmpq(0)) + w * c
        out = {k: w for k, w in product.items() if w != 0}
    return out


def power_norm(mask: Mask, steps: int) -> fmpq:
    """The infinity norm of the ``steps``-th power of the scheme: the largest absolute stencil sum."""
    modulus = 2**steps
    totals: dict[Index, fmpq] = {}
    for (x, y), w in power_mask(mask, steps).items():
        key = (x % modulus, y % modulus)
        totals[key] = totals.get(key, fmpq(0)) + abs(w)
    return max(totals.values())


@dataclass(frozen=True)
class Contraction:
    """The differences along ``direction`` of a divided difference scheme: their mask and a contractive power."""

    direction: Index
    mask: Mask | None
    steps: int
    norm: fmpq | None

    @property
    def contractive(self) -> bool:
        """Whether a power of the difference scheme is proved contractive: its exact infinity norm is < 1 (Dyn's
        convergence criterion)."""
        return self.norm is not None and self.norm < 1


@dataclass(frozen=True)
class DifferenceScheme:
    """The ∇_e-difference scheme of a regular mask along one lattice direction, with its exact properties."""

    direction: Index
    mask: Mask | None
    """b: (∇c')_k = sum_j b_(k-2j) (∇c)_j; None when the ∇_e-differences have no scalar scheme."""
    convex: bool
    contractions: tuple[Contraction, ...]

    def convergent(self) -> tuple[Contraction, Contraction] | None:
        """Two contractive difference schemes along independent directions: the divided scheme converges."""
        good = [c for c in self.contractions if c.contractive]
        for i, first in enumerate(good):
            for second in good[i + 1 :]:
                (a, b), (c, d) = first.direction, second.direction
                if a * d - b * c != 0:
                    return first, second
        return None

    @property
    def usable(self) -> bool:
        """Scalar, convex and convergent: its divided differences converge to the derivative (Thm 2.3-2.5)."""
        return self.mask is not None and self.convex and self.convergent() is not None

    def reason(self) -> str:
        """One line saying whether the ∇_e-differences obey a scalar, convex, convergent scheme (umlauf2005 Assumption
        4.7), and if not, which of the three fails; with the proved contraction norms when they do."""
        name = direction_name(self.direction)
        if self.mask is None:
            return f"the {name}-differences have no scalar scheme (1 + z^-e does not divide the symbol)"
        if not self.convex:
            return f"the divided {name}-difference scheme does not use convex combinations only"
        pair = self.convergent()
        if pair is None:
            tried = "; ".join(
                f"{direction_name(c.direction)}: "
                + ("no scalar scheme" if c.mask is None else f"norm {c.norm} after {c.steps} steps")
                for c in self.contractions
            )
            return (
                f"the divided {name}-difference scheme is not proved convergent (no two independent contractive "
                f"difference schemes: {tried})"
            )
        powers = ", ".join(f"||{direction_name(c.direction)}^{c.steps}|| = {c.norm}" for c in pair)
        return f"{name}: scalar, convex, convergent ({powers})"

    def stencils(self) -> dict[Index, dict[Index, fmpq]]:
        """For each coset gamma of new indices 2i + gamma: the weight of each old difference i + offset."""
        assert self.mask is not None
        out: dict[Index, dict[Index, fmpq]] = {}
        for (x, y), w in self.mask.items():
            gamma = (x % 2, y % 2)
            out.setdefault(gamma, {})[((gamma[0] - x) // 2, (gamma[1] - y) // 2)] = w
        return out


def direction_name(e: Index) -> str:
    """The name of the difference operator along e, e.g. ``∇(1,0)``."""
    return f"∇({e[0]},{e[1]})"


def analyse_direction(
    mask: Mask, e: Index, directions: Sequence[Index], max_power: int = MAX_POWER
) -> DifferenceScheme:
    """Decide exactly whether the ∇_e-difference scheme of ``mask`` exists, is convex and converges.

    Convergence is tried through the difference schemes of the divided scheme
    along each of ``directions`` (the lattice's edge directions).
    """
    b = divide(mask, e)
    if b is None:
        return DifferenceScheme(e, None, False, ())
    divided = scaled(b, 2)
    convex = all(w > 0 for w in divided.values()) and all(s == 1 for s in coset_sums(divided).values())
    contractions = []
    for second in directions:
        q = divide(divided, second)
        if q is None:
            contractions.append(Contraction(second, None, 0, None))
            continue
        best: fmpq | None = None
        steps = 0
        for steps in range(1, max_power + 1):
            best = power_norm(q, steps)
            if best < 1:
                break
        contractions.append(Contraction(second, q, steps, best))
    return DifferenceScheme(e, b, convex, tuple(contractions))


def lattice_offset(rules: Rules) -> int:
    """The offset of the point lattice in units (UNIT/2 for dual lattices, whose points are face centres)."""
    return UNIT // 2 if rules.center is CenterKind.FACE else 0


def regular_mask(rules: Rules) -> Mask:
    """The mask a of the scheme's regular stencils, read off rows of the exact regular subdivision matrix."""
    return _mask_of(dataclasses.replace(regular_version(rules), name="regular", radius=Fraction(8)))


@lru_cache(maxsize=32)
def _mask_of(regular: Rules) -> Mask:
    rules = regular
    matrix = build_subdivision_matrix(regular)
    charts = matrix.charts
    shift = lattice_offset(rules)
    mask: Mask = {}
    base = 3 * UNIT + shift
    for gx in (0, 1):
        for gy in (0, 1):
            p = (base + gx * UNIT, base + gy * UNIT)
            row = matrix.row(charts.canonical(0, *p))
            for old, w in row.items():
                if not isinstance(w, fmpq):
                    raise SchemeError(f"{rules.name}: regular stencils must be rational")
                q = regular_coordinates(charts, old)
                k = ((p[0] - shift) - 2 * (q[0] - shift), (p[1] - shift) - 2 * (q[1] - shift))
                if k[0] % UNIT or k[1] % UNIT:
                    raise SchemeError(f"{rules.name}: a regular stencil leaves the lattice")
                mask[(k[0] // UNIT, k[1] // UNIT)] = w
    return mask


def regular_coordinates(charts: Charts, label: tuple[int, int, int]) -> Point:
    """Chart-0 coordinates of a label of the regular lattice (valence 6 or 4: the charts form one plane)."""
    if label[0] < 0:
        return (0, 0)
    s, x, y = label
    for _ in range(s):
        x, y = (-y, x + y) if charts.kind is LatticeKind.TRIANGLE else (-y, x)
    return (x, y)


@dataclass(frozen=True)
class DifferenceAnalysis:
    """The regular mask of a scheme and its ∇-difference scheme along every lattice direction."""

    mask: Mask
    offset: int
    schemes: dict[Index, DifferenceScheme]

    def mask_of(self, e: Index) -> Mask:
        """The ∇_e-difference mask (the scheme must exist)."""
        mask = self.schemes[e].mask
        if mask is None:
            raise ValueError(f"no scalar {direction_name(e)}-difference scheme")
        return mask


def difference_schemes(rules: Rules) -> DifferenceAnalysis:
    """All ∇-difference schemes of the scheme's regular stencils (umlauf2005 Thm 2.3-2.5, Assumption 4.7)."""
    mask = regular_mask(rules)
    directions = GRID_DIRECTIONS[rules.lattice]
    schemes = {e: analyse_direction(mask, e, directions) for e in directions}
    return DifferenceAnalysis(mask, lattice_offset(rules), schemes)


@dataclass(frozen=True)
class Convergence:
    """The ∇_e-difference schemes of the regular mask itself along the lattice's edge directions, each with its
    smallest contractive power found (umlauf2005 Thm 2.3)."""

    contractions: tuple[Contraction, ...]

    def proof(self) -> tuple[Contraction, Contraction] | None:
        """Two contractive difference schemes along independent directions, if there are."""
        good = [c for c in self.contractions if c.contractive]
        for i, first in enumerate(good):
            for second in good[i + 1 :]:
                (a, b), (c, d) = first.direction, second.direction
                if a * d - b * c != 0:
                    return first, second
        return None

    def reason(self) -> str:
        """One line: the proved contraction norms of two independent difference schemes (Dyn's criterion), or what was
        tried when no such pair was found."""
        pair = self.proof()
        if pair is not None:
            return "convergent: " + ", ".join(f"||{direction_name(c.direction)}^{c.steps}|| = {c.norm}" for c in pair)
        tried = "; ".join(
            f"{direction_name(c.direction)}: "
            + ("no scalar difference scheme" if c.mask is None else f"norm {c.norm} after {c.steps} steps")
            for c in self.contractions
        )
        return f"not proved convergent (no two independent contractive difference schemes: {tried})"


def regular_convergence(rules: Rules, max_power: int = MAX_POWER) -> Convergence:
    """Whether the scheme's regular stencils converge, decided exactly (a sufficient test).

    For a lattice edge direction e with 1 + z^(-e) dividing the regular mask a, the ∇_e-differences of the nets
    obey the scalar scheme b = a / (1 + z^(-e)) (umlauf2005 after Thm 2.3); a power of it with infinity norm
    below 1 makes them tend to zero geometrically. Two such directions that are independent (any two of the
    lattice's edge directions generate the lattice, so every difference of neighbouring points is a sum of two
    of them) make every ∇_k-difference tend to zero uniformly, and then the nets converge uniformly to a
    continuous limit (umlauf2005 Thm 2.3, after Dyn 1992). A scheme this does not prove convergent is not
    thereby proved divergent: the test tries powers up to ``max_power`` and scalar difference schemes only.
    """
    mask = regular_mask(rules)
    found = []
    for e in GRID_DIRECTIONS[rules.lattice]:
        b = divide(mask, e)
        if b is None:
            found.append(Contraction(e, None, 0, None))
            continue
        norm = power_norm(b, 1)
        steps = 1
        while norm >= 1 and steps < max_power:
            steps += 1
            norm = power_norm(b, steps)
        found.append(Contraction(e, b, steps, norm))
    return Convergence(tuple(found))


def regular_part_c1(rules: Rules) -> bool:
    """Whether the regular stencils are proved to generate C1 limits (a sufficient test, exact): the ∇_e-differences
    along two independent lattice directions obey scalar schemes b_e whose divided schemes 2 b_e converge (each by
    two independent contractive difference schemes), so the divided differences converge to the two directional
    derivatives, uniformly and continuously (Dyn 1992; umlauf2005 Thm 2.3-2.4). Reif's criterion (umlauf2000 Thm 3.1)
    presumes a C1 regular part; linear and bilinear rules, whose divided schemes are piecewise constant, fail."""
    analysis = difference_schemes(rules)
    good = [e for e, scheme in analysis.schemes.items() if scheme.mask is not None and scheme.convergent() is not None]
    return any(a * d - b * c != 0 for i, (a, b) in enumerate(good) for c, d in good[i + 1 :])


# -- which differences of the control net determine the derivatives over a cell ------------------------------------

ShapeKey = tuple[Point, ...]
MAX_SWEEPS = 64


def shape_key(cell: Sequence[Point]) -> tuple[ShapeKey, Point]:
    """(the cell's corners relative to its anchor (min x, min y), the anchor): cells of one key are translates."""
    anchor = (min(p[0] for p in cell), min(p[1] for p in cell))
    return tuple(sorted((x - anchor[0], y - anchor[1]) for x, y in cell)), anchor


def _in_closed_cell(cell: Sequence[Point], x: Fraction, y: Fraction) -> bool:
    if len(cell) == 4:
        xs = [p[0] for p in cell]
        ys = [p[1] for p in cell]
        return min(xs) <= x <= max(xs) and min(ys) <= y <= max(ys)
    signs = []
    for i in range(3):
        (ax, ay), (bx, by) = cell[i], cell[(i + 1) % 3]
        signs.append((bx - ax) * (y - ay) - (by - ay) * (x - ax))
    return all(t >= 0 for t in signs) or all(t <= 0 for t in signs)


def _seed(cell: Sequence[Point], offset: int, e: Index) -> set[Point]:
    """The differences along e whose midpoint lies in the closed cell."""
    out = set()
    xs = [p[0] for p in cell]
    ys = [p[1] for p in cell]
    for x in range(min(xs) - 2 * UNIT + offset, max(xs) + UNIT, UNIT):
        for y in range(min(ys) - 2 * UNIT + offset, max(ys) + UNIT, UNIT):
            if _in_closed_cell(cell, Fraction(x) + Fraction(e[0] * UNIT, 2), Fraction(y) + Fraction(e[1] * UNIT, 2)):
                out.add((x, y))
    return out


def derivative_nets(
    cells: Sequence[Sequence[Point]], offset: int, e: Index, b: Mask
) -> dict[ShapeKey, frozenset[Point]]:
    """For each cell shape: the smallest set R of base points q (relative to the anchor) of differences
    c(q + e) - c(q) that holds the differences along the cell's edges and, for each child, every difference the
    ∇_e-difference scheme ``b`` uses to form the child's set.

    By induction every level's ∇_e-differences in R over the descendants of a
    cell C are combinations, by the divided scheme 2b, of the level-0
    differences in R(C). When 2b is convex and convergent their limit, the
    derivative along e at a point of C (umlauf2005 Thm 2.5), lies in the
    convex hull of the level-0 differences in R(C).
    """
    from rigsub.subdivision.patches import children

    shapes: dict[ShapeKey, tuple[Point, ...]] = {}
    pending = [tuple(c) for c in cells]
    while pending:
        cell = pending.pop()
        key, anchor = shape_key(cell)
        if key not in shapes:
            shapes[key] = tuple(key)
            pending.extend(children(cell))
    nets: dict[ShapeKey, set[Point]] = {key: _seed(corners, offset, e) for key, corners in shapes.items()}
    for _sweep in range(MAX_SWEEPS):
        grown = False
        for key, corners in shapes.items():
            net = nets[key]
            for child in children(corners):
                child_key, anchor = shape_key(child)
                for dx, dy in list(nets[child_key]):
                    ix, iy = (anchor[0] + dx - offset) // UNIT, (anchor[1] + dy - offset) // UNIT
                    for kx, ky in b:
                        if (ix - kx) % 2 or (iy - ky) % 2:
                            continue
                        old = ((ix - kx) // 2 * UNIT + offset, (iy - ky) // 2 * UNIT + offset)
                        if old not in net:
                            net.add(old)
                            grown = True
        if not grown:
            return {key: frozenset(net) for key, net in nets.items()}
    raise SchemeError("the difference nets do not close (the difference scheme's support does not contract)")


def net_of(cell: Sequence[Point], nets: dict[ShapeKey, frozenset[Point]]) -> frozenset[Point]:
    """The base points of the differences that determine the derivative over ``cell`` (chart units)."""
    key, (x0, y0) = shape_key(cell)
    return frozenset((x0 + dx, y0 + dy) for dx, dy in nets[key])


__all__ = [
    "CONE_DIRECTIONS",
    "GRID_DIRECTIONS",
    "MAX_POWER",
    "MAX_SWEEPS",
    "Contraction",
    "DifferenceAnalysis",
    "DifferenceScheme",
    "Index",
    "Mask",
    "Point",
    "ShapeKey",
    "analyse_direction",
    "coset_sums",
    "derivative_nets",
    "difference_schemes",
    "direction_name",
    "divide",
    "lattice_offset",
    "net_of",
    "power_mask",
    "power_norm",
    "regular_coordinates",
    "regular_mask",
    "scaled",
    "shape_key",
    "times_factor",
]
