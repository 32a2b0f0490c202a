"""The checker's own polynomial pieces: basis functions from limit values, power form, collocation to Bézier.

For a primal box-spline scheme the piece over a cell is the limit surface.
Its values at the points (i/4, j/4) of the cell are limits of vertices two
refinements down: the limit mask (the left eigenvector of eigenvalue 1 of
the regular one-ring matrix, solved exactly) applied to the twice refined
net. Interpolating these values in the monomial basis gives each control
point's basis function. Bernstein coefficients on any (sub-)cell are then
obtained by collocation: values at the cell's principal lattice times the
exact inverse of the Bernstein collocation matrix.
"""

from __future__ import annotations

from fractions import Fraction
from functools import cache
from math import comb, factorial
from typing import Any

from rigsub.check.lattice import CENTRE, Grid, Label, U
from rigsub.check.numbers import Num
from rigsub.check.rebuild import CheckFailure, Rebuild, Row
from rigsub.core.balls import acb, acb_mat, arb, fmpq, fmpq_mat

_PIECES: dict[str, RegularPieces] = {}

Poly = dict[tuple[int, int], Any]
"""sum c_ij s^i t^j with s, t local affine coordinates of a cell."""

Cell = tuple[tuple[int, int], ...]


def poly_add(a: Poly, b: Poly, scale: Any = 1) -> Poly:
    out = dict(a)
    for k, v in b.items():
        out[k] = out[k] + v * scale if k in out else v * scale
    return out


def poly_mul(a: Poly, b: Poly) -> Poly:
    out: Poly = {}
    for (i, j), x in a.items():
        for (k, m), y in b.items():
            key = (i + k, j + m)
            out[key] = out[key] + x * y if key in out else x * y
    return out


def poly_ds(a: Poly) -> Poly:
    return {(i - 1, j): c * i for (i, j), c in a.items() if i}


def poly_dt(a: Poly) -> Poly:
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


@cache
def _monomial_to_bernstein(degree: int, corners: tuple[tuple[Fraction, Fraction], ...]) -> acb_mat:
    """The exact matrix taking monomial coefficients (i + j <= degree) to Bernstein coefficients on a triangle."""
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
    matrix = _monomial_to_bernstein(degree, tuple(corners))
    column = acb_mat([[acb(poly.get(m, 0))] for m in monomials])
    product = matrix * column
    real = all(isinstance(v, arb) for v in poly.values())
    return [product[r, 0].real if real else product[r, 0] for r in range(product.nrows())]


@cache
def _line_monomial_to_bernstein(degree: int, lo: Fraction, hi: Fraction) -> acb_mat:
    """x^i (i <= degree) -> Bernstein coefficients of degree ``degree`` on [lo, hi], exactly."""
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
    product = (
        _line_monomial_to_bernstein(du, lo[0], hi[0])
        * coefficients
        * _line_monomial_to_bernstein(dv, lo[1], hi[1]).transpose()
    )
    real = all(isinstance(v, arb) for v in poly.values())
    return [product[i, j].real if real else product[i, j] for i in range(du + 1) for j in range(dv + 1)]


def line_bernstein(values_at: Any, degree: int, t0: Fraction, t1: Fraction) -> list[Any]:
    """Bernstein coefficients on [t0, t1] of a polynomial curve given as a function of the parameter."""
    values = [values_at(t0 + (t1 - t0) * Fraction(r, degree)) for r in range(degree + 1)]
    return _apply(_line_collocation_inverse(degree), values)


def regular_pieces(definition: dict[str, Any]) -> RegularPieces:
    """The (cached) pieces of a definition's regular part: they depend only on the regular stencils."""
    import json

    key = json.dumps(
        [
            definition["lattice"],
            definition["steps"][0].get("regular_vertex"),
            definition["steps"][0].get("edge"),
            definition["steps"][0].get("face_corner"),
        ],
        sort_keys=True,
    )
    if key not in _PIECES:
        _PIECES[key] = RegularPieces(definition)
    return _PIECES[key]


class _RowCache(dict[Label, Row]):
    """Rows of the regular lattice computed on demand (the checker's point rules work for any point)."""

    def __init__(self, rebuild: Rebuild) -> None:
        super().__init__()
        self.rebuild = rebuild

    def __missing__(self, label: Label) -> Row:
        row = self.rebuild.row(label)
        self[label] = row
        return row


class RegularPieces:
    """Basis functions of the regular pieces, per cell shape, derived from the definition's regular stencils."""

    def __init__(self, definition: dict[str, Any]) -> None:
        regular = dict(definition)
        kind = definition["lattice"]
        step = dict(definition["steps"][0])
        if step.get("op") != "primal-split" or len(definition["steps"]) != 1:
            raise CheckFailure("polynomial pieces are checked for primal box-spline schemes only")
        step["extraordinary_vertex"] = step["regular_vertex"]
        regular["steps"] = [step]
        regular["valence"] = 6 if kind == "triangle" else 4
        regular["radius"] = "16"
        self.rebuild = Rebuild(regular)
        self.grid: Grid = self.rebuild.grid
        self.level1 = _RowCache(self.rebuild)
        self.mask = self._limit_mask()
        self._cache: dict[Cell, dict[tuple[int, int], Poly]] = {}

    def _limit_mask(self) -> dict[tuple[int, int], fmpq]:
        """Offset (chart units) -> weight of the limit point of a vertex, solved exactly from the one-ring matrix."""
        g = self.grid
        ring = [CENTRE] + [(k, U, 0) for k in range(g.n)] + ([] if g.triangular else [(k, U, U) for k in range(g.n)])
        index = {label: i for i, label in enumerate(ring)}
        size = len(ring)
        system = fmpq_mat(size + 1, size)
        for i, label in enumerate(ring):
            for old, w in self.level1[label].items():
                if old not in index:
                    raise CheckFailure("the one-ring is not invariant under the regular rules")
                system[index[old], i] += _rational(w)
            system[i, i] -= 1
        for c in range(size):
            system[size, c] = 1
        rhs = fmpq_mat(size + 1, 1)
        rhs[size, 0] = 1
        normal = system.transpose() * system
        solution = normal.solve(system.transpose() * rhs)
        mask = {}
        for label, i in index.items():
            mask[g.regular_coordinates(label)] = solution[i, 0]
        return mask

    def _level2(self, label: Label) -> dict[Label, fmpq]:
        out: dict[Label, fmpq] = {}
        for mid, w in self.level1[label].items():
            for old, v in self.level1[mid].items():
                out[old] = out.get(old, fmpq(0)) + _rational(w) * _rational(v)
        return out

    def basis(self, cell: Cell) -> dict[tuple[int, int], Poly]:
        """Control point offset (chart units, relative to the cell's first corner) -> its basis polynomial."""
        x0, y0 = cell[0]
        shape: Cell = tuple((x - x0, y - y0) for x, y in cell)
        if shape in self._cache:
            return self._cache[shape]
        g = self.grid
        base = (U, U)
        triangle = len(shape) == 3
        if triangle:
            degree = 4
            nodes = [(i, j) for i in range(degree, -1, -1) for j in range(degree - i, -1, -1)]
            local = [(Fraction(j, 4), Fraction(degree - i - j, 4)) for i, j in nodes]
        else:
            local = [(Fraction(i, 4), Fraction(j, 4)) for i in range(4) for j in range(4)]
        a = (shape[1][0], shape[1][1]) if triangle else (U, 0)
        b = (shape[2][0], shape[2][1]) if triangle else (0, U)
        values: list[dict[Label, fmpq]] = []
        for s, t in local:
            x = 4 * base[0] + int(4 * (s * a[0] + t * b[0]))
            y = 4 * base[1] + int(4 * (s * a[1] + t * b[1]))
            value: dict[Label, fmpq] = {}
            for (dx, dy), w in self.mask.items():
                for old, v in self._level2(g.canon(0, x + dx, y + dy)).items():
                    value[old] = value.get(old, fmpq(0)) + w * v
            values.append(value)
        monomials = (
            [(i, j) for i in range(5) for j in range(5 - i)]
            if triangle
            else [(i, j) for i in range(4) for j in range(4)]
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


def _rational(w: Num) -> fmpq:
    if w.order != 1 and w.poly.degree() > 0:
        raise CheckFailure("regular stencils must be rational")
    return w.poly[0] if w.poly.degree() == 0 else fmpq(0)


__all__ = [
    "RegularPieces",
    "Row",
    "chart_derivatives",
    "line_bernstein",
    "poly_add",
    "poly_eval",
    "poly_mul",
    "regular_pieces",
    "square_bernstein",
    "triangle_bernstein",
]
