"""The checker's own polynomial pieces: basis functions from limit values, power form, collocation to Bézier.

For a primal box-spline scheme the piece over a cell is the limit surface.
Its values at the points (i/4, j/4) of the cell are limits of vertices two
refinements down: the limit mask (the left eigenvector of eigenvalue 1 of
the regular one-ring matrix, solved exactly) applied to the twice refined
net. Interpolating these values in the monomial basis gives each control
point's basis function.

For a dual scheme (dual-split on square nets, Doo-Sabin type: control
points at the half-integer points, the face centres of the lattice) no
control point sits at a lattice vertex. The face of the net around a lattice
vertex (knot) is mapped by the regular face rule onto the face around the
same knot one level down, so the limit at a knot is the left eigenvector of
eigenvalue 1 of that 4 x 4 matrix (solved exactly, as for the primal
one-ring) applied to the face. The biquadratic piece over a unit square is
fitted through the limits at its 3 x 3 knots (i/2, j/2), read from the once
refined net.

Bernstein coefficients on any (sub-)cell are then obtained by collocation:
values at the cell's principal lattice times the exact inverse of the
Bernstein collocation matrix.

Collocation alone would fit a polynomial to any stencils. The fitted pieces
are accepted only after the refinement relation has been verified exactly
(in rationals) for every cell shape handed out and every shape its children
need: the pieces over the children of a cell, computed from the once refined
control points, equal the parent piece restricted to each child (the
two-scale relation of a box spline). The pieces interpolate the limit mask's
value at each cell's first corner, so by induction over the levels they agree
with the limit surface at a dense set of dyadic points of every cell: they are
the limit surface, given that the regular scheme converges so that the limit
mask gives limit points (the premise of the whole box-spline analysis),
which is proved first from the regular mask's difference schemes
(rigsub.check.masks, umlauf2005 Thm 2.3).

Reif's criterion (umlauf2000 Thm 3.1) also presumes the surface is C1 away
from the extraordinary vertex, which the refinement relation does not give
(linear and bilinear rules satisfy it with C0 pieces). So the pieces are
handed out only after their joins are verified exactly: across every edge of
every cell shape, the two cells' pieces agree in value and in both chart
derivatives along the edge, for every control point.
"""

from __future__ import annotations

from fractions import Fraction
from functools import cache, lru_cache
from itertools import permutations
from math import comb, factorial
from typing import Any

from flint import acb, acb_mat, arb, ctx, fmpq, fmpq_mat

from rigsub.check.geometry import local_coordinates
from rigsub.check.lattice import CENTRE, Grid, Label, U
from rigsub.check.masks import convergence, regular_mask
from rigsub.check.neighbourhood import exact
from rigsub.check.numbers import Num
from rigsub.check.operators import Operator, Row, operator_for
from rigsub.check.report import CheckFailure
from rigsub.kernel.codec import write
from rigsub.kernel.model import Definition, dumps

H = U // 2
LAYOUTS: dict[str, tuple[str, tuple[int, ...]]] = {
    "primal-triangle": ("box-222", (4,)),
    "primal-quad": ("bicubic", (3, 3)),
    "dual-quad": ("biquadratic-dual", (2, 2)),
}
"""The pieces each operator's regular rules generate (the template and degree a definition must record): quartic
three-direction box splines, bicubic B-splines, biquadratic B-splines on the dual grid."""
_PIECES: dict[str, RegularPieces] = {}
_PIECES_LIMIT = 32

Poly = dict[tuple[int, int], Any]
"""sum c_ij s^i t^j with s, t local affine coordinates of a cell."""

Cell = tuple[tuple[int, int], ...]


def poly_add(a: Poly, b: Poly, scale: Any = 1) -> Poly:
    """a + scale b for polynomials in two variables ({(i, j): coefficient of s^i t^j})."""
    out = dict(a)
    for k, v in b.items():
        out[k] = out[k] + v * scale if k in out else v * scale
    return out


def poly_mul(a: Poly, b: Poly) -> Poly:
    """The product of two polynomials {(i, j): coefficient of s^i t^j}."""
    out: Poly = {}
    for (i, j), x in a.items():
        for (k, m), y in b.items():
            key = (i + k, j + m)
            out[key] = out[key] + x * y if key in out else x * y
    return out


def poly_ds(a: Poly) -> Poly:
    """The derivative along s of a polynomial {(i, j): coefficient of s^i t^j}."""
    return {(i - 1, j): c * i for (i, j), c in a.items() if i}


def poly_dt(a: Poly) -> Poly:
    """The derivative along t of a polynomial {(i, j): coefficient of s^i t^j}."""
    return {(i, j - 1): c * j for (i, j), c in a.items() if j}


def poly_eval(a: Poly, s: Fraction, t: Fraction) -> Any:
    """The value at a rational point (exact powers, one ball product per term)."""
    top_i = max((i for i, _ in a), default=0)
    top_j = max((j for _, j in a), default=0)
    fs, ft = fmpq(s.numerator, s.denominator), fmpq(t.numerator, t.denominator)
    ps = [fmpq(1)]
    for _ in range(top_i):
        ps.append(ps[-1] * fs)
    pt = [fmpq(1)]
    for _ in range(top_j):
        pt.append(pt[-1] * ft)
    total = None
    for (i, j), c in a.items():
        term = c * (ps[i] * pt[j])
        total = term if total is None else total + term
    return total


def chart_derivatives(cell: Cell, poly: Poly) -> tuple[Poly, Poly]:
    """Derivatives along the chart directions e1, e2 (one lattice step) of a piece in local coordinates."""
    (x0, y0), a, b = cell[0], cell[1], cell[-1]
    ax, ay = (a[0] - x0, a[1] - y0) if len(cell) == 3 else (U, 0)
    bx, by = (b[0] - x0, b[1] - y0) if len(cell) == 3 else (0, U)
    det = Fraction(ax * by - ay * bx)
    # e = alpha a + beta b for e = (U, 0) and (0, U)
    ps, pt = poly_ds(poly), poly_dt(poly)
    out = []
    for ex, ey in ((U, 0), (0, U)):
        alpha = (ex * by - ey * bx) / det
        beta = (ax * ey - ay * ex) / det
        along_s = {k: v * fmpq(alpha.numerator, alpha.denominator) for k, v in ps.items()} if alpha else {}
        out.append(poly_add(along_s, pt, fmpq(beta.numerator, beta.denominator)) if beta else along_s)
    return out[0], out[1]


@cache
def _tri_collocation_inverse(degree: int) -> tuple[tuple[fmpq, ...], ...]:
    indices = [(i, j, degree - i - j) for i in range(degree, -1, -1) for j in range(degree - i, -1, -1)]
    size = len(indices)
    matrix = fmpq_mat(size, size)
    for r, (pi, pj, pk) in enumerate(indices):
        for c, (a, b, e) in enumerate(indices):
            weight = fmpq(factorial(degree), factorial(a) * factorial(b) * factorial(e))
            matrix[r, c] = weight * fmpq(pi, degree) ** a * fmpq(pj, degree) ** b * fmpq(pk, degree) ** e
    inverse = matrix.inv()
    return tuple(tuple(inverse[r, c] for c in range(size)) for r in range(size))


@cache
def _line_collocation_inverse(degree: int) -> tuple[tuple[fmpq, ...], ...]:
    matrix = fmpq_mat(degree + 1, degree + 1)
    for r in range(degree + 1):
        t = fmpq(r, degree)
        for c in range(degree + 1):
            matrix[r, c] = comb(degree, c) * t**c * (1 - t) ** (degree - c)
    inverse = matrix.inv()
    return tuple(tuple(inverse[r, c] for c in range(degree + 1)) for r in range(degree + 1))


def _apply(inverse: tuple[tuple[fmpq, ...], ...], values: list[Any]) -> list[Any]:
    out = []
    for row in inverse:
        total = None
        for w, v in zip(row, values, strict=True):
            if w != 0:
                term = v * w
                total = term if total is None else total + term
        out.append(total)
    return out


@lru_cache(maxsize=512)
def _monomial_to_bernstein(degree: int, corners: tuple[tuple[Fraction, Fraction], ...], prec: int) -> acb_mat:
    """The exact matrix taking monomial coefficients (i + j <= degree) to Bernstein coefficients on a triangle, in
    balls at the working precision ``prec`` (part of the cache key: its entries are not all dyadic, so a matrix
    rounded at one precision must not serve another)."""
    monomials = [(i, j) for i in range(degree + 1) for j in range(degree + 1 - i)]
    inverse = _tri_collocation_inverse(degree)
    points = []
    for i in range(degree, -1, -1):
        for j in range(degree - i, -1, -1):
            k = degree - i - j
            points.append(
                (
                    (i * corners[0][0] + j * corners[1][0] + k * corners[2][0]) / degree,
                    (i * corners[0][1] + j * corners[1][1] + k * corners[2][1]) / degree,
                )
            )
    values = [
        [fmpq(s.numerator**a * t.numerator**b, s.denominator**a * t.denominator**b) for a, b in monomials]
        for s, t in points
    ]
    rows = []
    for r in range(len(points)):
        rows.append(
            [sum((inverse[r][m] * values[m][c] for m in range(len(points))), fmpq(0)) for c in range(len(monomials))]
        )
    return acb_mat(rows)


def triangle_bernstein(poly: Poly, degree: int, corners: list[tuple[Fraction, Fraction]]) -> list[Any]:
    """Bernstein coefficients on a triangle (local coordinates), in the order (i, j, k): i, then j descending."""
    monomials = [(i, j) for i in range(degree + 1) for j in range(degree + 1 - i)]
    if any(key not in monomials for key in poly):
        raise CheckFailure("polynomial degree exceeds the Bernstein degree")
    matrix = _monomial_to_bernstein(degree, tuple(corners), int(ctx.prec))
    column = acb_mat([[acb(poly.get(m, 0))] for m in monomials])
    product = matrix * column
    real = all(isinstance(v, arb) for v in poly.values())
    return [product[r, 0].real if real else product[r, 0] for r in range(product.nrows())]


@lru_cache(maxsize=512)
def _line_monomial_to_bernstein(degree: int, lo: Fraction, hi: Fraction, prec: int) -> acb_mat:
    """x^i (i <= degree) -> Bernstein coefficients of degree ``degree`` on [lo, hi]: exact rationals, in balls at the
    working precision ``prec`` (part of the cache key, as for ``_monomial_to_bernstein``)."""
    inverse = _line_collocation_inverse(degree)
    nodes = [lo + (hi - lo) * Fraction(r, degree) for r in range(degree + 1)]
    rows = []
    for r in range(degree + 1):
        rows.append(
            [
                sum(
                    (
                        inverse[r][m] * fmpq(nodes[m].numerator ** i, nodes[m].denominator ** i)
                        for m in range(degree + 1)
                    ),
                    fmpq(0),
                )
                for i in range(degree + 1)
            ]
        )
    return acb_mat(rows)


def square_bernstein(
    poly: Poly, du: int, dv: int, lo: tuple[Fraction, Fraction], hi: tuple[Fraction, Fraction]
) -> list[Any]:
    """Bernstein coefficients on [lo, hi] (local coordinates), row-major in (u, v)."""
    if any(i > du or j > dv for i, j in poly):
        raise CheckFailure("polynomial degree exceeds the Bernstein degree")
    coefficients = acb_mat([[acb(poly.get((i, j), 0)) for j in range(dv + 1)] for i in range(du + 1)])
    prec = int(ctx.prec)
    product = (
        _line_monomial_to_bernstein(du, lo[0], hi[0], prec)
        * coefficients
        * _line_monomial_to_bernstein(dv, lo[1], hi[1], prec).transpose()
    )
    real = all(isinstance(v, arb) for v in poly.values())
    return [product[i, j].real if real else product[i, j] for i in range(du + 1) for j in range(dv + 1)]


@cache
def triangle_split_matrices(degree: int) -> tuple[acb_mat, acb_mat, acb_mat, acb_mat]:
    """For the four sub-triangles of the midpoint split (order of the sign trees): the exact matrix taking a
    polynomial's Bernstein coefficients on a triangle to those on the sub-triangle (in ``triangle_bernstein``'s
    order). Collocation: the parent's Bernstein polynomial at the child's principal lattice, then the inverse
    collocation matrix. The entries are dyadic (de Casteljau at 1/2), so the ball matrices are exact, and the
    same matrices relate every sub-triangle to its parent (the split is affine-invariant).
    """
    d = degree
    indices = [(i, j, d - i - j) for i in range(d, -1, -1) for j in range(d - i, -1, -1)]
    inverse = _tri_collocation_inverse(d)
    half = Fraction(1, 2)
    p0, p1, p2 = (Fraction(0), Fraction(0)), (Fraction(1), Fraction(0)), (Fraction(0), Fraction(1))

    def mid(a: tuple[Fraction, Fraction], b: tuple[Fraction, Fraction]) -> tuple[Fraction, Fraction]:
        return ((a[0] + b[0]) * half, (a[1] + b[1]) * half)

    m01, m12, m20 = mid(p0, p1), mid(p1, p2), mid(p2, p0)
    out = []
    for q0, q1, q2 in ([p0, m01, m20], [m01, p1, m12], [m20, m12, p2], [m01, m12, m20]):
        values = fmpq_mat(len(indices), len(indices))
        for r, (i, j, k) in enumerate(indices):
            s = (i * q0[0] + j * q1[0] + k * q2[0]) / d
            t = (i * q0[1] + j * q1[1] + k * q2[1]) / d
            barycentric = (fmpq((1 - s - t).numerator, (1 - s - t).denominator), _q(s), _q(t))
            for c, (a, b, e) in enumerate(indices):
                weight = fmpq(factorial(d), factorial(a) * factorial(b) * factorial(e))
                values[r, c] = weight * barycentric[0] ** a * barycentric[1] ** b * barycentric[2] ** e
        matrix = fmpq_mat([list(row) for row in inverse]) * values
        out.append(acb_mat(matrix))
    return out[0], out[1], out[2], out[3]


@cache
def line_split_matrices(degree: int) -> tuple[acb_mat, acb_mat]:
    """The exact matrices taking Bernstein coefficients on an interval to those on its lower and upper halves."""
    inverse = fmpq_mat([list(row) for row in _line_collocation_inverse(degree)])
    out = []
    for lo in (Fraction(0), Fraction(1, 2)):
        values = fmpq_mat(degree + 1, degree + 1)
        for r in range(degree + 1):
            t = _q(lo + Fraction(r, 2 * degree))
            for c in range(degree + 1):
                values[r, c] = comb(degree, c) * t**c * (1 - t) ** (degree - c)
        out.append(acb_mat(inverse * values))
    return out[0], out[1]


def _q(x: Fraction) -> fmpq:
    return fmpq(x.numerator, x.denominator)


def along_segment(poly: Poly, start: tuple[Fraction, Fraction], end: tuple[Fraction, Fraction]) -> Poly:
    """The piece on the segment start + t (end - start) of its local coordinates, as a polynomial in t (keys (k, 0)):
    the substitution is exact, so the coefficients are sums of the piece's coefficients times rationals."""
    s = _affine(start[0], end[0] - start[0], Fraction(0))
    t = _affine(start[1], end[1] - start[1], Fraction(0))
    return _compose(poly, (s, t))


def line_bernstein(values_at: Any, degree: int, t0: Fraction, t1: Fraction) -> list[Any]:
    """Bernstein coefficients on [t0, t1] of a polynomial curve given as a function of the parameter."""
    values = [values_at(t0 + (t1 - t0) * Fraction(r, degree)) for r in range(degree + 1)]
    return _apply(_line_collocation_inverse(degree), values)


def check_layout(definition: Definition) -> None:
    """The recorded patch layout is the one the operator's regular rules generate (none for an operator without
    polynomial pieces): another template or degree would be a false description of the pieces."""
    layout = definition.patches
    expected = LAYOUTS.get(definition.operator)
    if expected is None:
        if layout is not None:
            raise CheckFailure(
                f"scheme.definition.patches: a {definition.operator} scheme has no polynomial pieces to lay out"
            )
        return
    template, degree = expected
    if layout is not None and (layout.template.value, layout.degree) != (template, degree):
        raise CheckFailure(
            f"scheme.definition.patches: a {definition.operator} scheme has the layout {template} of degree "
            f"{list(degree)}, not {layout.template.value} of degree {list(layout.degree)}"
        )


def regular_pieces(definition: Definition) -> RegularPieces:
    """The (cached) pieces of a definition's regular part: they depend only on its operator, regular stencils and
    patch layout."""
    key = dumps([definition.operator, write(definition.regular), write(definition.patches)])
    pieces = _PIECES.get(key)
    if pieces is None:
        if len(_PIECES) >= _PIECES_LIMIT:
            _PIECES.clear()
        pieces = RegularPieces(definition)
        _PIECES[key] = pieces
    return pieces


class _RowCache(dict[Label, Row]):
    """Rows of the regular lattice computed on demand (the operator's rules work for any point)."""

    def __init__(self, operator: Operator) -> None:
        super().__init__()
        self.operator = operator

    def __missing__(self, label: Label) -> Row:
        row = self.operator.row(label)
        self[label] = row
        return row


class RegularPieces:
    """Basis functions of the regular pieces, per cell shape, derived from the definition's regular stencils.

    ``basis`` hands out a shape's basis only once the refinement relation has
    been verified for the shape and for every shape its children need;
    otherwise it raises ``CheckFailure`` (and raises it again on every call).
    """

    def __init__(self, definition: Definition) -> None:
        kind = operator_for(definition.operator)
        check_layout(definition)
        if kind.name not in LAYOUTS:
            raise CheckFailure(f"polynomial pieces are checked for primal and dual-quad schemes, not {kind.name}")
        self.dual = kind.name == "dual-quad"
        self.grid: Grid = Grid(kind.lattice, kind.regular_valence)
        regular = {
            name: {
                key: exact(w, kind.regular_valence, f"scheme.definition.regular.{name}.{key}") for key, w in ws.items()
            }
            for name, ws in definition.regular.items()
        }
        self.level1 = _RowCache(kind(regular, self.grid))
        g = self.grid
        if self.dual:
            # the face around the knot (U, U), and the face around the same knot one level down (at (2U, 2U))
            corners = [(-H, -H), (H, -H), (H, H), (-H, H)]
            coarse = [g.canon(0, U + dx, U + dy) for dx, dy in corners]
            fine = [g.canon(0, 2 * U + dx, 2 * U + dy) for dx, dy in corners]
            self.mask = self._limit_mask(coarse, fine, corners)
        else:
            ring = (
                [CENTRE] + [(k, U, 0) for k in range(g.n)] + ([] if g.triangular else [(k, U, U) for k in range(g.n)])
            )
            self.mask = self._limit_mask(ring, ring, [g.regular_coordinates(label) for label in ring])
        self._definition = definition
        self._convergence: str | None = None
        self._cache: dict[Cell, dict[tuple[int, int], Poly]] = {}
        self._verified: set[Cell] = set()
        self._rejected: dict[Cell, str] = {}
        self._joined: set[Cell] = set()

    def _limit_mask(
        self, coarse: list[Label], fine: list[Label], offsets: list[tuple[int, int]]
    ) -> dict[tuple[int, int], fmpq]:
        """Offset (chart units) -> weight of the limit at a point, solved exactly from the matrix of its ring.

        ``coarse`` is the one-ring of the vertex at the origin (primal) or
        the face around a knot (dual), ``fine[i]`` the level-1 point that
        ``coarse[i]`` becomes (the same offset ``offsets[i]`` from the point,
        in level-1 coordinates). The refined ring must depend on the ring
        only (checked exactly). The solution is verified to be an exact left
        eigenvector of eigenvalue 1 with weights summing to 1 (a
        least-squares answer of an inconsistent system is rejected), and it
        must be unique (eigenvalue 1 geometrically simple).
        """
        what = "face around a knot" if self.dual else "one-ring"
        index = {label: i for i, label in enumerate(coarse)}
        size = len(coarse)
        system = fmpq_mat(size + 1, size)
        for i, label in enumerate(fine):
            for old, w in self.level1[label].items():
                if old not in index:
                    raise CheckFailure(f"the {what} is not invariant under the regular rules")
                system[index[old], i] += _rational(w)
            system[i, i] -= 1
        for c in range(size):
            system[size, c] = 1
        rhs = fmpq_mat(size + 1, 1)
        rhs[size, 0] = 1
        normal = system.transpose() * system
        try:
            solution = normal.solve(system.transpose() * rhs)
        except ZeroDivisionError:
            raise CheckFailure(f"the regular {what} has no unique limit mask (eigenvalue 1 is not simple)") from None
        if system * solution != rhs:
            raise CheckFailure(f"the regular {what} has no limit mask (no left eigenvector of eigenvalue 1)")
        return {offset: solution[i, 0] for i, offset in enumerate(offsets)}

    def _refined(self, label: Label, levels: int) -> dict[Label, fmpq]:
        """The row of a point ``levels`` refinements down in terms of the level-0 points, exactly."""
        out: dict[Label, fmpq] = {}
        for mid, w in self.level1[label].items():
            if levels == 1:
                out[mid] = out.get(mid, fmpq(0)) + _rational(w)
                continue
            for old, v in self._refined(mid, levels - 1).items():
                out[old] = out.get(old, fmpq(0)) + _rational(w) * v
        return out

    def basis(self, cell: Cell) -> dict[tuple[int, int], Poly]:
        """Control point offset (chart units, relative to the cell's first corner) -> its basis polynomial.

        Guaranteed: the refinement relation holds exactly for the cell's shape
        and every shape it refines into (see ``_verify_refinement``), so the
        basis polynomials are the limit surface's pieces over the cell; and
        they join C1 with the pieces across every edge (``_verify_joins``); and
        the regular scheme converges (``proved_convergent``), so the pieces are
        its limit.
        """
        shape = _shape(cell)
        if len(shape) == 4 and shape != ((0, 0), (U, 0), (U, U), (0, U)):
            raise CheckFailure("a square cell must be a unit square listed counterclockwise from its lower-left corner")
        if len(shape) != 4 and len(shape) != 3:
            raise CheckFailure("a cell must be a triangle or a square")
        if self.dual and len(shape) != 4:
            raise CheckFailure("the cells of a dual square layout are unit squares")
        if shape not in self._verified:
            self._verify_refinement(shape)
        if shape not in self._joined:
            self._verify_joins(shape)
        self.proved_convergent()
        return self._fitted(shape)

    def proved_convergent(self) -> str:
        """What proves the regular scheme convergent (rigsub.check.masks, umlauf2005 Thm 2.3), the premise of the
        pieces being its limit (proved once); CheckFailure when it is not proved."""
        if self._convergence is None:
            self._convergence = convergence(regular_mask(self._definition)[0])
        return self._convergence

    def _verify_joins(self, shape: Cell) -> None:
        """Exactly: the regular part is C1 across every edge of a cell of this shape. For each edge, the neighbour
        across it (the triangle a, b, a + b - c; the square translated through the edge) has its own verified pieces;
        for every control point the two pieces agree in value and in the derivatives along e1 and e2 at seven points
        of the edge, hence along the whole edge (each is a polynomial of degree at most 6 there)."""
        cell = tuple((U + x, U + y) for x, y in shape)
        mine = self._placed(cell)
        for i in range(len(cell)):
            a, b = cell[i], cell[(i + 1) % len(cell)]
            rest = [p for p in cell if p not in (a, b)]
            if len(cell) == 3:
                other: Cell = (a, b, (a[0] + b[0] - rest[0][0], a[1] + b[1] - rest[0][1]))
            else:
                dx = (a[0] + b[0] - rest[0][0] - rest[1][0]) // 2
                dy = (a[1] + b[1] - rest[0][1] - rest[1][1]) // 2
                other = tuple((x + dx, y + dy) for x, y in cell)
            if _shape(other) not in self._verified:
                self._verify_refinement(_shape(other))
            theirs = self._placed(other)
            points = [(a[0] + (b[0] - a[0]) * Fraction(k, 6), a[1] + (b[1] - a[1]) * Fraction(k, 6)) for k in range(7)]
            for control in sorted(set(mine) | set(theirs)):
                if _jets(cell, mine.get(control, {}), points) != _jets(other, theirs.get(control, {}), points):
                    raise CheckFailure(
                        f"the regular stencils' pieces are not C1: across the edge {list(a)}-{list(b)} of cell shape "
                        f"{list(shape)} the basis function of control point {list(control)} changes its value or "
                        "tangent (Reif's criterion needs a C1 regular part)"
                    )
        self._joined.add(shape)

    def _placed(self, cell: Cell) -> dict[tuple[int, int], Poly]:
        """The fitted pieces over ``cell``, keyed by the control point's chart position."""
        x0, y0 = cell[0]
        return {(x0 + dx, y0 + dy): phi for (dx, dy), phi in self._fitted(_shape(cell)).items()}

    def _fitted(self, shape: Cell) -> dict[tuple[int, int], Poly]:
        """The fit through exact limits at (i/4, j/4) (dual: the knots (i/2, j/2)); not yet known to be the limit."""
        if shape in self._cache:
            return self._cache[shape]
        g = self.grid
        base = (U, U)
        triangle = len(shape) == 3
        # limits are read `levels` refinements down, at points of the cell spaced 1/scale apart
        levels = 1 if self.dual else 2
        scale = 2**levels
        if triangle:
            degree = 4
            nodes = [(i, j) for i in range(degree, -1, -1) for j in range(degree - i, -1, -1)]
            local = [(Fraction(j, 4), Fraction(degree - i - j, 4)) for i, j in nodes]
        else:
            degree = 2 if self.dual else 3
            local = [(Fraction(i, scale), Fraction(j, scale)) for i in range(degree + 1) for j in range(degree + 1)]
        a = (shape[1][0], shape[1][1]) if triangle else (U, 0)
        b = (shape[2][0], shape[2][1]) if triangle else (0, U)
        values: list[dict[Label, fmpq]] = []
        for s, t in local:
            x = scale * base[0] + int(scale * (s * a[0] + t * b[0]))
            y = scale * base[1] + int(scale * (s * a[1] + t * b[1]))
            value: dict[Label, fmpq] = {}
            for (dx, dy), w in self.mask.items():
                for old, v in self._refined(g.canon(0, x + dx, y + dy), levels).items():
                    value[old] = value.get(old, fmpq(0)) + w * v
            values.append(value)
        monomials = (
            [(i, j) for i in range(5) for j in range(5 - i)]
            if triangle
            else [(i, j) for i in range(degree + 1) for j in range(degree + 1)]
        )
        vandermonde = fmpq_mat(len(local), len(monomials))
        for r, (s, t) in enumerate(local):
            for c, (i, j) in enumerate(monomials):
                vandermonde[r, c] = fmpq(s.numerator**i * t.numerator**j, s.denominator**i * t.denominator**j)
        inverse = vandermonde.inv()
        labels = sorted({lab for v in values for lab in v})
        result: dict[tuple[int, int], Poly] = {}
        for label in labels:
            column = [v.get(label, fmpq(0)) for v in values]
            coefficients: Poly = {}
            for c, mono in enumerate(monomials):
                coefficient = sum((inverse[c, r] * column[r] for r in range(len(local))), fmpq(0))
                if coefficient != 0:
                    coefficients[mono] = coefficient
            if coefficients:
                cx, cy = g.regular_coordinates(label)
                result[(cx - base[0], cy - base[1])] = coefficients
        self._cache[shape] = result
        return result

    # -- polynomial reproduction: the refinement relation ----------------------------------------------------------
    def _verify_refinement(self, shape: Cell) -> None:
        """Exactly: for ``shape`` and every shape reached by refining it, child pieces = restricted parent piece.

        For a parent cell P (level 0) and each child C (level 1, coordinates
        doubled) with the affine map A from C's local coordinates to P's:
        sum_q S[q, p] psi_q = phi_p o A for every level-0 control point p,
        where phi are the parent's basis polynomials, psi the child's and S the
        regular rows of the refined control points q. The set of shapes is
        closed under refinement, so the relation holds on every level and the
        pieces agree with the limit at all dyadic corners of the cell.
        """
        if shape in self._rejected:
            raise CheckFailure(self._rejected[shape])
        pending, seen = [shape], {shape}
        while pending:
            current = pending.pop()
            if current in self._verified:
                continue
            for child in self._children(current):
                child_shape = _shape(child)
                mismatch = self._refinement_mismatch(current, child)
                if mismatch:
                    reason = (
                        f"the regular stencils do not generate polynomial pieces of degree {self._degree_text(current)}"
                        f" over the ring cells (cell shape {list(current)}: {mismatch})"
                    )
                    self._rejected[shape] = self._rejected[current] = reason
                    raise CheckFailure(reason)
                if child_shape not in seen:
                    seen.add(child_shape)
                    pending.append(child_shape)
        self._verified.update(seen)

    def _degree_text(self, shape: Cell) -> str:
        return "4" if len(shape) == 3 else "(2, 2)" if self.dual else "(3, 3)"

    def _children(self, shape: Cell) -> list[Cell]:
        """The child cells (level-1 coordinates) of the cell with this shape whose first corner is at (U, U).

        Triangles split at edge midpoints into three corner triangles (the
        parent's shape) and the middle one; squares into four squares listed
        counterclockwise from their lower-left corner. The dual (Doo-Sabin
        type) layout refines its cells the same way: its points also double
        their coordinates.
        """
        corners = [(U + x, U + y) for x, y in shape]
        if len(shape) == 4:
            (x0, y0) = corners[0]
            out: list[Cell] = []
            for i in (0, 1):
                for j in (0, 1):
                    px, py = 2 * x0 + i * U, 2 * y0 + j * U
                    out.append(((px, py), (px + U, py), (px + U, py + U), (px, py + U)))
            return out
        c0, c1, c2 = corners

        def mid(p: tuple[int, int], q: tuple[int, int]) -> tuple[int, int]:
            return (p[0] + q[0], p[1] + q[1])

        m01, m02, m12 = mid(c0, c1), mid(c0, c2), mid(c1, c2)
        middle = self._known_ordering((m12, m02, m01))
        return [(mid(c0, c0), m01, m02), (m01, mid(c1, c1), m12), (m02, m12, mid(c2, c2)), middle]

    def _known_ordering(self, triangle: Cell) -> Cell:
        """An ordering of a triangle's corners whose shape is already fitted, if there is one (saves a fit)."""
        for order in permutations(triangle):
            if _shape(order) in self._cache:
                return tuple(order)
        return triangle

    def _refinement_mismatch(self, parent_shape: Cell, child: Cell) -> str:
        """'' if the child's pieces from the refined net equal the parent's pieces restricted to it, else why not."""
        g = self.grid
        parent = self._fitted(parent_shape)
        corners = tuple((U + x, U + y) for x, y in parent_shape)
        refined: dict[tuple[int, int], Poly] = {}
        for (dx, dy), psi in self._fitted(_shape(child)).items():
            label = g.canon(0, child[0][0] + dx, child[0][1] + dy)
            for old, w in self.level1[label].items():
                ox, oy = g.regular_coordinates(old)
                key = (ox - U, oy - U)
                refined[key] = poly_add(refined.get(key, {}), psi, _rational(w))
        restricted = {p: _compose(phi, _restriction(corners, child)) for p, phi in parent.items()}
        for p in sorted(set(refined) | set(restricted)):
            if _nonzero(refined.get(p, {})) != _nonzero(restricted.get(p, {})):
                return f"the refined pieces differ from the restricted piece at control point {p}, child {list(child)}"
        return ""


def _jets(cell: Cell, poly: Poly, points: list[tuple[Fraction, Fraction]]) -> list[tuple[fmpq, fmpq, fmpq]]:
    """Value and derivatives along e1, e2 of a piece (in the cell's local coordinates) at chart points, exactly."""
    du, dv = chart_derivatives(cell, poly)
    out = []
    for point in points:
        s, t = local_coordinates(cell, point)
        out.append(tuple(fmpq(0) if not p else fmpq(poly_eval(p, s, t)) for p in (poly, du, dv)))
    return out  # type: ignore[return-value]


def _shape(cell: Cell) -> Cell:
    x0, y0 = cell[0]
    return tuple((x - x0, y - y0) for x, y in cell)


def _frame(cell: Cell) -> tuple[tuple[int, int], tuple[int, int], tuple[int, int]]:
    """Origin and the two edge vectors of a cell's local coordinates (corner 0 + s a + t b), as in ``basis``."""
    (x0, y0) = cell[0]
    if len(cell) == 4:
        return (x0, y0), (U, 0), (0, U)
    return (x0, y0), (cell[1][0] - x0, cell[1][1] - y0), (cell[2][0] - x0, cell[2][1] - y0)


def _restriction(parent: Cell, child: Cell) -> tuple[Poly, Poly]:
    """The parent's local (s, t) as affine polynomials in the child's (s', t'); the child is in doubled coordinates."""
    (ox, oy), (ax, ay), (bx, by) = _frame(parent)
    (cx, cy), (ux, uy), (vx, vy) = _frame(child)
    det = Fraction(ax * by - ay * bx)
    if det == 0:
        raise CheckFailure("a degenerate cell")

    def local(px: Fraction, py: Fraction) -> tuple[Fraction, Fraction]:
        return (px * by - py * bx) / det, (ax * py - ay * px) / det

    s0, t0 = local(Fraction(cx, 2) - ox, Fraction(cy, 2) - oy)
    s1, t1 = local(Fraction(ux, 2), Fraction(uy, 2))
    s2, t2 = local(Fraction(vx, 2), Fraction(vy, 2))
    return _affine(s0, s1, s2), _affine(t0, t1, t2)


def _affine(c: Fraction, cs: Fraction, ct: Fraction) -> Poly:
    terms = {(0, 0): c, (1, 0): cs, (0, 1): ct}
    return {k: fmpq(v.numerator, v.denominator) for k, v in terms.items() if v}


def _compose(poly: Poly, substitution: tuple[Poly, Poly]) -> Poly:
    """poly(s(s', t'), t(s', t')) exactly."""
    s, t = substitution
    top_i = max((i for i, _ in poly), default=0)
    top_j = max((j for _, j in poly), default=0)
    powers_s: list[Poly] = [{(0, 0): fmpq(1)}]
    for _ in range(top_i):
        powers_s.append(poly_mul(powers_s[-1], s))
    powers_t: list[Poly] = [{(0, 0): fmpq(1)}]
    for _ in range(top_j):
        powers_t.append(poly_mul(powers_t[-1], t))
    out: Poly = {}
    for (i, j), c in poly.items():
        out = poly_add(out, poly_mul(powers_s[i], powers_t[j]), c)
    return out


def _nonzero(poly: Poly) -> Poly:
    return {k: v for k, v in poly.items() if v != 0}


def _rational(w: Num) -> fmpq:
    if w.order != 1 and w.poly.degree() > 0:
        raise CheckFailure("regular stencils must be rational")
    return w.poly[0] if w.poly.degree() == 0 else fmpq(0)


__all__ = [
    "RegularPieces",
    "Row",
    "along_segment",
    "chart_derivatives",
    "check_layout",
    "line_bernstein",
    "line_split_matrices",
    "poly_add",
    "poly_eval",
    "poly_mul",
    "regular_pieces",
    "square_bernstein",
    "triangle_bernstein",
    "triangle_split_matrices",
]
