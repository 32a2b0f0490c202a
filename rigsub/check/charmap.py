"""The recorded proofs about the characteristic map, re-derived from the checker's own pieces of the normalised segment.

Each proof records a truth ('true', 'false', 'unknown') and the data that
decides it; every piece of that data is re-derived, whatever the truth, and
the truth must be what the data proves:

- sign trees (the Jacobian's sign, umlauf2000 Cor. 4.3's x_v > 0): a leaf '+'
  has Bernstein coefficients of the sign (the basis is a nonnegative
  partition of unity), a leaf '-' a corner of the other sign, a leaf '?' is
  undecided and stands on the recorded depth; cells split only above it;
- sign-change witnesses: corners of recorded sub-cells where the Jacobian
  provably has each sign;
- the winding number of the ring's outer boundary (Zorin's index test): the
  boundary curve cut into Bézier pieces each in an open half-plane avoiding 0,
  the change of argument summed; pieces halve their edge up to depth + 4 times.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from flint import acb, acb_mat, arb

from rigsub.check.enclosures import inside
from rigsub.check.geometry import in_cell, local_coordinates
from rigsub.check.lattice import U
from rigsub.check.pieces import (
    chart_derivatives,
    line_split_matrices,
    poly_add,
    poly_eval,
    poly_mul,
    square_bernstein,
    triangle_bernstein,
    triangle_split_matrices,
)
from rigsub.check.report import CheckFailure
from rigsub.kernel.codec import Tree
from rigsub.kernel.model import Cor43, Regularity, SignWitness
from rigsub.kernel.truth import Truth

Cell = tuple[tuple[int, int], ...]
Point = tuple[Fraction, Fraction]
LEAVES = {Truth.TRUE: ("+",), Truth.UNKNOWN: ("+", "?"), Truth.FALSE: ("+", "?", "-")}
"""The leaves a sign tree may hold when its proof is 'true', 'unknown' or 'false' (which ends in a '-')."""


Grid = list[tuple[int, int]]
"""Local corners of a sub-cell at level L as integers: the corners are these over 2^L (exact, and fast)."""

_ROOT: dict[bool, Grid] = {True: [(0, 0), (1, 0), (0, 1)], False: [(0, 0), (1, 1)]}
"""A whole cell: a triangle's three corners; a square's lower-left and upper-right corners."""


def _child(triangle: bool, corners: Grid, step: int) -> Grid:
    """The corners (one level finer) of sub-cell ``step`` (split4 order) of the sub-cell with ``corners``."""
    if triangle:
        (ax, ay), (bx, by), (cx, cy) = corners
        p0, p1, p2 = (2 * ax, 2 * ay), (2 * bx, 2 * by), (2 * cx, 2 * cy)
        m01, m12, m20 = (ax + bx, ay + by), (bx + cx, by + cy), (cx + ax, cy + ay)
        return [[p0, m01, m20], [m01, p1, m12], [m20, m12, p2], [m01, m12, m20]][step]
    (x0, y0), (x1, y1) = corners
    xm, ym = x0 + x1, y0 + y1
    xs = (2 * x0, xm) if step in (0, 3) else (xm, 2 * x1)
    ys = (2 * y0, ym) if step in (0, 1) else (ym, 2 * y1)
    return [(xs[0], ys[0]), (xs[1], ys[1])]


def _local(corners: Grid, level: int) -> list[Point]:
    scale = 2**level
    return [(Fraction(x, scale), Fraction(y, scale)) for x, y in corners]


def _split(triangle: bool, degree: Any, coefficients: acb_mat, step: int) -> acb_mat:
    """The Bernstein coefficients on sub-cell ``step`` (split4 order) from those on its parent."""
    if triangle:
        return triangle_split_matrices(int(degree))[step] * coefficients
    lower_u, upper_u = line_split_matrices(int(degree[0]))
    lower_v, upper_v = line_split_matrices(int(degree[1]))
    along_u = lower_u if step in (0, 3) else upper_u
    along_v = lower_v if step in (0, 1) else upper_v
    return along_u * coefficients * along_v.transpose()


def _entries(coefficients: acb_mat) -> list[arb]:
    return [coefficients[i, j].real for i in range(coefficients.nrows()) for j in range(coefficients.ncols())]


def _corner_entries(triangle: bool, coefficients: acb_mat) -> list[arb]:
    """The coefficients at the cell's corners (its values there), in the order of ``MapClaims.corners``."""
    if triangle:
        n = coefficients.nrows()
        d = next(d for d in range(n) if (d + 1) * (d + 2) // 2 == n)
        return [coefficients[0, 0].real, coefficients[d * (d + 1) // 2, 0].real, coefficients[n - 1, 0].real]
    du, dv = coefficients.nrows() - 1, coefficients.ncols() - 1
    return [coefficients[0, 0].real, coefficients[du, 0].real, coefficients[du, dv].real, coefficients[0, dv].real]


class MapClaims:
    """The normalised segment's pieces (complex polynomials over the ring cells) and the proofs recorded about it."""

    def __init__(self, cells: list[Cell], maps: list[Any], degree: Any, depth: int, n: int) -> None:
        self.cells = cells
        self.maps = maps
        self.degree = degree
        self.depth = depth
        self.n = n
        self.verified: list[str] = []
        triangle = len(cells[0]) == 3
        d = degree
        self.jac_degree = 2 * int(d) - 2 if triangle else [2 * int(d[0]) - 1, 2 * int(d[1]) - 1]
        self.vd_degree = int(d) - 1 if triangle else [int(d[0]), int(d[1]) - 1]

    # -- geometry of sub-cells -----------------------------------------------------------------------------------------
    def subcell(self, k: int, path: tuple[int, ...]) -> list[Point]:
        """Local corners of the sub-cell at ``path``: a triangle's three, or a square's lower-left and upper-right."""
        triangle = len(self.cells[k]) == 3
        corners = _ROOT[triangle]
        for step in path:
            corners = _child(triangle, corners, step)
        return _local(corners, len(path))

    def corners(self, k: int, path: tuple[int, ...]) -> list[Point]:
        """The sub-cell's corners in chart coordinates, in the order of its Bézier corner coefficients."""
        cell = self.cells[k]
        local = self.subcell(k, path)
        (x0, y0) = cell[0]
        if len(cell) == 4:
            (s0, t0), (s1, t1) = local
            return [(x0 + s * U, y0 + t * U) for s, t in ((s0, t0), (s1, t0), (s1, t1), (s0, t1))]
        (ax, ay), (bx, by) = (cell[1][0] - x0, cell[1][1] - y0), (cell[2][0] - x0, cell[2][1] - y0)
        return [(x0 + s * ax + t * bx, y0 + s * ay + t * by) for s, t in local]

    def bernstein(self, k: int, poly: Any, path: tuple[int, ...], degree: Any = None) -> list[Any]:
        """Bernstein coefficients of a piece on the sub-cell at ``path`` (collocation, exact up to the balls)."""
        degree = self.degree if degree is None else degree
        corners = self.subcell(k, path)
        if len(self.cells[k]) == 3:
            return triangle_bernstein(poly, int(degree), corners)
        du, dv = degree
        return square_bernstein(poly, int(du), int(dv), corners[0], corners[1])

    # -- the polynomials the proofs are about --------------------------------------------------------------------------
    def components(self, k: int) -> tuple[Any, Any]:
        """(X, Y) = (Re x, Im x) of piece k as real polynomials in the cell's local coordinates."""
        poly = self.maps[k]
        return ({key: v.real for key, v in poly.items()}, {key: v.imag for key, v in poly.items()})

    def jacobian(self, k: int) -> Any:
        """The Jacobian X_u Y_v - X_v Y_u of piece k along the chart directions e_1, e_2 (umlauf2000 Cor. 4.3's
        regularity condition), as an exact polynomial of balls."""
        x, y = self.components(k)
        xu, xv = chart_derivatives(self.cells[k], x)
        yu, yv = chart_derivatives(self.cells[k], y)
        return poly_add(poly_mul(xu, yv), poly_mul(xv, yu), -1)

    def v_derivatives(self, k: int) -> tuple[Any, Any]:
        """(X_v, Y_v): the derivative of piece k along the chart direction e_2 (umlauf2000 Cor. 4.3 needs both positive
        on the normalised segment)."""
        x, y = self.components(k)
        return chart_derivatives(self.cells[k], x)[1], chart_derivatives(self.cells[k], y)[1]

    # -- sign trees --------------------------------------------------------------------------------------------------
    def replay_sign(
        self,
        k: int,
        poly: Any,
        degree: Any,
        tree: Any,
        sign: int,
        where: str,
        allowed: tuple[str, ...],
        path: tuple[int, ...] = (),
        coefficients: acb_mat | None = None,
    ) -> set[str]:
        """Re-derive every leaf of a recorded sign tree of ``sign * poly`` on patch k; returns the leaf kinds seen.

        The Bernstein coefficients of a sub-cell come from its parent's by the exact split matrices (de Casteljau
        at 1/2). A search that ends in a sign change ('-' allowed) stops there, so its nodes on the way may hold
        fewer than four subtrees, the last of which holds the '-'.
        """
        triangle = len(self.cells[k]) == 3
        if coefficients is None:
            coefficients = self._root_coefficients(k, poly, degree)
        if isinstance(tree, tuple):
            if len(path) >= self.depth:
                raise CheckFailure(f"{where}: the cell at {list(path)} is split below the recorded depth {self.depth}")
            partial = "-" in allowed and 1 <= len(tree) <= 4
            if len(tree) != 4 and not partial:
                raise CheckFailure(f"{where}: the split node at {list(path)} (patch {k}) needs four subtrees")
            kinds: set[str] = set()
            last: set[str] = set()
            for i, sub in enumerate(tree):
                child = _split(triangle, degree, coefficients, i)
                last = self.replay_sign(k, poly, degree, sub, sign, where, allowed, (*path, i), child)
                kinds |= last
            if len(tree) < 4 and "-" not in last:
                raise CheckFailure(f"{where}: the node at {list(path)} has {len(tree)} subtrees without a sign change")
            return kinds
        if tree not in allowed:
            if allowed == ("+",):
                raise CheckFailure(f"{where}: the leaf at {list(path)} (patch {k}) is '{tree}', not proved")
            raise CheckFailure(f"{where}: the leaf at {list(path)} is {tree!r}, not one of {', '.join(allowed)}")
        if tree == "+":
            if not all(c * sign > 0 for c in _entries(coefficients)):
                raise CheckFailure(f"{where}: the sign at leaf {list(path)} (patch {k}) does not verify")
        elif tree == "-":
            if not any(c * sign < 0 for c in _corner_entries(triangle, coefficients)):
                raise CheckFailure(f"{where}: the sign change recorded at leaf {list(path)} does not verify")
        elif len(path) != self.depth:
            raise CheckFailure(f"{where}: the undecided leaf at {list(path)} is above the recorded depth {self.depth}")
        return {tree}

    def _root_coefficients(self, k: int, poly: Any, degree: Any) -> acb_mat:
        """The Bernstein coefficients on the whole cell: a column (triangle) or a (du+1) x (dv+1) matrix (square)."""
        values = self.bernstein(k, poly, (), degree)
        if len(self.cells[k]) == 3:
            return acb_mat([[acb(v)] for v in values])
        du, dv = int(degree[0]), int(degree[1])
        return acb_mat([[acb(values[i * (dv + 1) + j]) for j in range(dv + 1)] for i in range(du + 1)])

    def _trees(self, trees: tuple[Tree, ...], truth: Truth, where: str) -> None:
        """As many trees as patches; a refuting search stops at its patch, so it may record fewer."""
        count, cells = len(trees), len(self.cells)
        if count > cells:
            raise CheckFailure(f"{where} records {count} trees for the {cells} patches of the ring")
        if count < cells and not (truth is Truth.FALSE and count >= 1):
            raise CheckFailure(f"{where}: {count} trees recorded for {cells} patches")

    def verify_regularity(self, reg: Regularity) -> Truth:
        """The Jacobian's recorded sign proof: true (one strict sign), false (a verified sign change), unknown."""
        where = "characteristic_map.regularity"
        truth, sign = reg.truth, reg.sign
        if truth is not Truth.FALSE and reg.witnesses:
            raise CheckFailure(
                f"{where}.witnesses records a sign change of the Jacobian, but its sign proof is '{truth.value}' "
                f"({where}.truth): only a refuted sign has witnesses"
            )
        if sign == 0:
            if truth is not Truth.UNKNOWN or reg.trees:
                raise CheckFailure(f"{where}.sign is 0: no reference sign, so nothing can be proved or refuted")
            return truth
        trees_at = f"{where}.trees"
        self._trees(reg.trees, truth, trees_at)
        last: set[str] = set()
        for k, tree in enumerate(reg.trees):
            last = self.replay_sign(k, self.jacobian(k), self.jac_degree, tree, sign, f"{trees_at}[{k}]", LEAVES[truth])
        if truth is Truth.TRUE:
            self.verified.append("Jacobian of one strict sign on every recorded leaf")
        elif truth is Truth.FALSE:
            if "-" not in last:
                raise CheckFailure(f"{where}.truth is 'false', but its last tree holds no sign change ('-')")
            self._verify_sign_change(reg.witnesses, sign, where)
        return truth

    def _verify_sign_change(self, witnesses: tuple[SignWitness, ...], sign: int, where: str) -> None:
        """Two witnesses: the reference point (of the recorded sign) and a corner of the other sign."""
        signs = []
        for i, w in enumerate(witnesses):
            place = f"{where}.witnesses[{i}]"
            if w.patch >= len(self.cells):
                raise CheckFailure(f"{place}.patch {w.patch} is not a patch of the ring")
            k = w.patch
            if not in_cell(self.cells[k], *w.point):
                shown = [str(c) for c in w.point]
                raise CheckFailure(f"{place}.point {shown} does not lie in patch {k}")
            if len(w.path) > self.depth:
                raise CheckFailure(f"{place}.path is below the recorded depth {self.depth}")
            if w.corner >= len(self.cells[k]) or self.corners(k, w.path)[w.corner] != w.point:
                raise CheckFailure(f"{place}.point is not corner {w.corner} of the sub-cell at {list(w.path)}")
            s, t = local_coordinates(self.cells[k], w.point)
            value = poly_eval(self.jacobian(k), s, t)
            inside(w.value, value, f"{place}.value (the Jacobian at {place}.point)")
            signs.append(1 if value > 0 else (-1 if value < 0 else 0))
        if len(signs) != 2 or signs[0] != sign or signs[1] != -sign:
            raise CheckFailure(f"{where}.witnesses: the recorded sign change of the Jacobian does not verify")
        self.verified.append("refuted: the Jacobian is provably positive and negative at two points")

    def verify_cor_4_3(self, cor: Cor43) -> Truth:
        """umlauf2000 Cor. 4.3's recorded proof of x_v > 0 componentwise: per patch, a tree for X_v and one for Y_v."""
        where = "characteristic_map.cor_4_3"
        truth = cor.truth
        trees_at = f"{where}.trees"
        self._trees(tuple(Tree(pair) for pair in cor.trees), truth, trees_at)
        last: set[str] = set()
        for k, pair in enumerate(cor.trees):
            if len(pair) != 2:
                raise CheckFailure(f"{trees_at}[{k}] holds {len(pair)} trees, not the two of X_v and Y_v")
            last = set()
            for c, (derivative, tree) in enumerate(zip(self.v_derivatives(k), pair, strict=True)):
                last |= self.replay_sign(k, derivative, self.vd_degree, tree, 1, f"{trees_at}[{k}][{c}]", LEAVES[truth])
        if truth is Truth.TRUE:
            self.verified.append("x_v > 0 componentwise on every recorded leaf (umlauf2000 Cor. 4.3)")
        elif truth is Truth.FALSE and "-" not in last:
            raise CheckFailure(f"{where}.truth is 'false', but its last trees hold no negative x_v ('-')")
        return truth
