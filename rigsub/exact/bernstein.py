"""Bernstein–Bézier polynomials on triangles, squares and intervals, over any exact or ball scalar type.

Coefficients may be ``fmpq`` (exact), ``arb`` or ``acb`` (balls): every
operation is a finite sum of products with exact rational weights, so with
balls the result encloses the exact result for every choice of points in the
input balls. Subdivision is de Casteljau's algorithm (blossoming); products
and derivatives use the usual Bernstein formulas (umlauf2000 §4, Cor. 4.3).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import cache
from itertools import pairwise
from math import comb, factorial
from typing import Any

from flint import fmpq

Scalar = Any
"""fmpq, arb or acb (anything with +, -, * and multiplication by fmpq)."""

HALF = fmpq(1, 2)

Bary = tuple[fmpq, fmpq, fmpq]
"""A point or a direction in barycentric coordinates of a triangle (sum 1, or 0 for directions)."""


@cache
def tri_indices(degree: int) -> tuple[tuple[int, int, int], ...]:
    """Multi-indices (i, j, k), i + j + k = degree, in a fixed order (i descending, then j descending)."""
    return tuple((i, j, degree - i - j) for i in range(degree, -1, -1) for j in range(degree - i, -1, -1))


@cache
def _tri_position(degree: int) -> dict[tuple[int, int, int], int]:
    return {idx: n for n, idx in enumerate(tri_indices(degree))}


def _multinomial(degree: int, idx: tuple[int, int, int]) -> int:
    return factorial(degree) // (factorial(idx[0]) * factorial(idx[1]) * factorial(idx[2]))


def _zero_like(x: Scalar) -> Scalar:
    return x * 0


class TriBezier:
    """sum_{i+j+k=d} b_ijk B_ijk(t) with B_ijk = d!/(i!j!k!) t0^i t1^j t2^k on a triangle (t: barycentric)."""

    __slots__ = ("coeffs", "degree")

    def __init__(self, degree: int, coeffs: Sequence[Scalar]) -> None:
        if len(coeffs) != len(tri_indices(degree)):
            raise ValueError("wrong number of coefficients for a triangular Bézier polynomial")
        self.degree = degree
        self.coeffs = tuple(coeffs)

    def coefficient(self, idx: tuple[int, int, int]) -> Scalar:
        """The Bernstein coefficient of the barycentric index (i, j, k), i + j + k = degree."""
        return self.coeffs[_tri_position(self.degree)[idx]]

    def map(self, fn: Callable[[Scalar], Scalar]) -> TriBezier:
        """The patch with ``fn`` applied to every coefficient (e.g. the real part of complex coefficients)."""
        return TriBezier(self.degree, [fn(c) for c in self.coeffs])

    def __add__(self, other: TriBezier) -> TriBezier:
        return TriBezier(self.degree, [a + b for a, b in zip(self.coeffs, other.coeffs, strict=True)])

    def __sub__(self, other: TriBezier) -> TriBezier:
        return TriBezier(self.degree, [a - b for a, b in zip(self.coeffs, other.coeffs, strict=True)])

    def __mul__(self, other: TriBezier) -> TriBezier:
        """The product, of degree d1 + d2."""
        d1, d2 = self.degree, other.degree
        d = d1 + d2
        pos = _tri_position(d)
        out: list[Scalar] = [None] * len(pos)
        for a_idx, a in zip(tri_indices(d1), self.coeffs, strict=True):
            wa = _multinomial(d1, a_idx)
            for b_idx, b in zip(tri_indices(d2), other.coeffs, strict=True):
                g = (a_idx[0] + b_idx[0], a_idx[1] + b_idx[1], a_idx[2] + b_idx[2])
                term = a * b * fmpq(wa * _multinomial(d2, b_idx), _multinomial(d, g))
                k = pos[g]
                out[k] = term if out[k] is None else out[k] + term
        return TriBezier(d, out)

    def derivative(self, direction: Bary) -> TriBezier:
        """The directional derivative along a barycentric direction (components summing to 0)."""
        d = self.degree
        if d == 0:
            return TriBezier(0, [_zero_like(self.coeffs[0])])
        out = []
        for i, j, k in tri_indices(d - 1):
            acc = self.coefficient((i + 1, j, k)) * direction[0]
            acc = acc + self.coefficient((i, j + 1, k)) * direction[1]
            acc = acc + self.coefficient((i, j, k + 1)) * direction[2]
            out.append(acc * d)
        return TriBezier(d - 1, out)

    def _casteljau_step(
        self, table: dict[tuple[int, int, int], Scalar], point: Bary
    ) -> dict[tuple[int, int, int], Scalar]:
        degree = sum(next(iter(table))) - 1
        out = {}
        for i, j, k in tri_indices(degree):
            acc = None
            for weight, key in ((point[0], (i + 1, j, k)), (point[1], (i, j + 1, k)), (point[2], (i, j, k + 1))):
                if weight != 0:
                    term = table[key] * weight
                    acc = term if acc is None else acc + term
            out[(i, j, k)] = acc
        return out

    def restrict(self, q0: Bary, q1: Bary, q2: Bary) -> TriBezier:
        """The same polynomial on the sub-triangle (q0, q1, q2), by blossoming (de Casteljau)."""
        d = self.degree
        base = dict(zip(tri_indices(d), self.coeffs, strict=True))
        out = {}
        after_q0 = base
        for alpha in range(d + 1):
            after_q1 = after_q0
            for beta in range(d - alpha + 1):
                table = after_q1
                for _ in range(d - alpha - beta):
                    table = self._casteljau_step(table, q2)
                out[(alpha, beta, d - alpha - beta)] = table[(0, 0, 0)]
                if beta < d - alpha:
                    after_q1 = self._casteljau_step(after_q1, q1)
            if alpha < d:
                after_q0 = self._casteljau_step(after_q0, q0)
        return TriBezier(d, [out[idx] for idx in tri_indices(d)])

    def split4(self) -> tuple[TriBezier, TriBezier, TriBezier, TriBezier]:
        """Restrictions to the four triangles cut off by the edge midpoints: corners 0, 1, 2, then the middle."""
        h, z, o = fmpq(1, 2), fmpq(0), fmpq(1)
        p0, p1, p2 = (o, z, z), (z, o, z), (z, z, o)
        m01, m12, m20 = (h, h, z), (z, h, h), (h, z, h)
        return (
            self.restrict(p0, m01, m20),
            self.restrict(m01, p1, m12),
            self.restrict(m20, m12, p2),
            self.restrict(m01, m12, m20),
        )

    def evaluate(self, point: Bary) -> Scalar:
        """The value at a point given in barycentric coordinates, by de Casteljau's algorithm."""
        table = dict(zip(tri_indices(self.degree), self.coeffs, strict=True))
        for _ in range(self.degree):
            table = self._casteljau_step(table, point)
        return table[(0, 0, 0)]

    def corner_values(self) -> tuple[Scalar, Scalar, Scalar]:
        """The values at the triangle's corners (barycentric (1,0,0), (0,1,0), (0,0,1)): the corner coefficients."""
        d = self.degree
        return self.coefficient((d, 0, 0)), self.coefficient((0, d, 0)), self.coefficient((0, 0, d))

    def edge(self, first: int, second: int) -> BezierCurve:
        """The restriction to the edge from vertex ``first`` to vertex ``second`` (a curve of the same degree)."""
        d = self.degree
        coeffs = []
        for m in range(d + 1):
            idx = [0, 0, 0]
            idx[first] = d - m
            idx[second] = m
            coeffs.append(self.coefficient((idx[0], idx[1], idx[2])))
        return BezierCurve(d, coeffs)


class TensorBezier:
    """sum b_ij B_i^du(u) B_j^dv(v) on the unit square."""

    __slots__ = ("coeffs", "du", "dv")

    def __init__(self, du: int, dv: int, coeffs: Sequence[Sequence[Scalar]]) -> None:
        if len(coeffs) != du + 1 or any(len(row) != dv + 1 for row in coeffs):
            raise ValueError("wrong shape for a tensor-product Bézier polynomial")
        self.du, self.dv = du, dv
        self.coeffs = tuple(tuple(row) for row in coeffs)

    @property
    def degree(self) -> tuple[int, int]:
        """(du, dv): the degrees in u and v."""
        return self.du, self.dv

    def flat(self) -> list[Scalar]:
        """The coefficients row by row (u index outer, v index inner)."""
        return [c for row in self.coeffs for c in row]

    def map(self, fn: Callable[[Scalar], Scalar]) -> TensorBezier:
        """The patch with ``fn`` applied to every coefficient."""
        return TensorBezier(self.du, self.dv, [[fn(c) for c in row] for row in self.coeffs])

    def __add__(self, other: TensorBezier) -> TensorBezier:
        rows = [[a + b for a, b in zip(r, s, strict=True)] for r, s in zip(self.coeffs, other.coeffs, strict=True)]
        return TensorBezier(self.du, self.dv, rows)

    def __sub__(self, other: TensorBezier) -> TensorBezier:
        rows = [[a - b for a, b in zip(r, s, strict=True)] for r, s in zip(self.coeffs, other.coeffs, strict=True)]
        return TensorBezier(self.du, self.dv, rows)

    def __mul__(self, other: TensorBezier) -> TensorBezier:
        du, dv = self.du + other.du, self.dv + other.dv
        out: list[list[Scalar]] = [[None] * (dv + 1) for _ in range(du + 1)]
        for i1, row1 in enumerate(self.coeffs):
            for j1, a in enumerate(row1):
                for i2, row2 in enumerate(other.coeffs):
                    for j2, b in enumerate(row2):
                        i, j = i1 + i2, j1 + j2
                        w = fmpq(
                            comb(self.du, i1) * comb(other.du, i2) * comb(self.dv, j1) * comb(other.dv, j2),
                            comb(du, i) * comb(dv, j),
                        )
                        term = a * b * w
                        out[i][j] = term if out[i][j] is None else out[i][j] + term
        return TensorBezier(du, dv, out)

    def derivative_u(self) -> TensorBezier:
        """The derivative d/du as a tensor Bézier patch of degree (du - 1, dv) (zero of degree (0, dv) when du = 0)."""
        if self.du == 0:
            return TensorBezier(0, self.dv, [[_zero_like(c) for c in self.coeffs[0]]])
        rows = [
            [(b - a) * self.du for a, b in zip(self.coeffs[i], self.coeffs[i + 1], strict=True)] for i in range(self.du)
        ]
        return TensorBezier(self.du - 1, self.dv, rows)

    def derivative_v(self) -> TensorBezier:
        """The derivative d/dv as a tensor Bézier patch of degree (du, dv - 1)."""
        return self.transpose().derivative_u().transpose()

    def transpose(self) -> TensorBezier:
        """The patch with u and v exchanged."""
        return TensorBezier(self.dv, self.du, [list(col) for col in zip(*self.coeffs, strict=True)])

    def split_u(self, t: fmpq = HALF) -> tuple[TensorBezier, TensorBezier]:
        """Restrictions to u in [0, t] and [t, 1]."""
        columns = [
            BezierCurve(self.du, [self.coeffs[i][j] for i in range(self.du + 1)]).split(t) for j in range(self.dv + 1)
        ]
        left = [[columns[j][0].coeffs[i] for j in range(self.dv + 1)] for i in range(self.du + 1)]
        right = [[columns[j][1].coeffs[i] for j in range(self.dv + 1)] for i in range(self.du + 1)]
        return TensorBezier(self.du, self.dv, left), TensorBezier(self.du, self.dv, right)

    def split_v(self, t: fmpq = HALF) -> tuple[TensorBezier, TensorBezier]:
        """The two halves [v <= t] and [v >= t] by de Casteljau subdivision in v, exactly for fmpq coefficients."""
        lo, hi = self.transpose().split_u(t)
        return lo.transpose(), hi.transpose()

    def split4(self) -> tuple[TensorBezier, TensorBezier, TensorBezier, TensorBezier]:
        """Quadrants (u low, v low), (u high, v low), (u high, v high), (u low, v high)."""
        left, right = self.split_u()
        ll, lh = left.split_v()
        rl, rh = right.split_v()
        return ll, rl, rh, lh

    def evaluate(self, u: Scalar, v: Scalar) -> Scalar:
        """The value at (u, v) by de Casteljau's algorithm in each direction."""
        values = [BezierCurve(self.dv, row).evaluate(v) for row in self.coeffs]
        return BezierCurve(self.du, values).evaluate(u)

    def corner_values(self) -> tuple[Scalar, Scalar, Scalar, Scalar]:
        """The values at the corners (0, 0), (1, 0), (1, 1), (0, 1): the corner coefficients."""
        c = self.coeffs
        return c[0][0], c[-1][0], c[-1][-1], c[0][-1]

    def edge_u(self, v_end: int) -> BezierCurve:
        """The restriction to v = 0 (v_end = 0) or v = 1 (v_end = 1), as a curve in u."""
        j = 0 if v_end == 0 else self.dv
        return BezierCurve(self.du, [self.coeffs[i][j] for i in range(self.du + 1)])

    def edge_v(self, u_end: int) -> BezierCurve:
        """The restriction to u = 0 or u = 1, as a curve in v."""
        i = 0 if u_end == 0 else self.du
        return BezierCurve(self.dv, list(self.coeffs[i]))


class BezierCurve:
    """sum b_i B_i^d(t) on [0, 1]."""

    __slots__ = ("coeffs", "degree")

    def __init__(self, degree: int, coeffs: Sequence[Scalar]) -> None:
        if len(coeffs) != degree + 1:
            raise ValueError("wrong number of coefficients for a Bézier curve")
        self.degree = degree
        self.coeffs = tuple(coeffs)

    def map(self, fn: Callable[[Scalar], Scalar]) -> BezierCurve:
        """The curve with ``fn`` applied to every coefficient (e.g. the real part of complex coefficients)."""
        return BezierCurve(self.degree, [fn(c) for c in self.coeffs])

    def reversed(self) -> BezierCurve:
        """The same curve traversed backwards (t -> 1 - t)."""
        return BezierCurve(self.degree, list(reversed(self.coeffs)))

    def split(self, t: fmpq = HALF) -> tuple[BezierCurve, BezierCurve]:
        """Restrictions to [0, t] and [t, 1] (de Casteljau)."""
        row = list(self.coeffs)
        left, right = [row[0]], [row[-1]]
        s = 1 - t
        while len(row) > 1:
            row = [a * s + b * t for a, b in pairwise(row)]
            left.append(row[0])
            right.append(row[-1])
        return BezierCurve(self.degree, left), BezierCurve(self.degree, list(reversed(right)))

    def evaluate(self, t: Scalar) -> Scalar:
        """The value at t by de Casteljau's algorithm, in the coefficients' arithmetic (exact for fmpq, enclosing for
        balls)."""
        row = list(self.coeffs)
        while len(row) > 1:
            row = [a * (1 - t) + b * t for a, b in pairwise(row)]
        return row[0]

    def derivative(self) -> BezierCurve:
        """The derivative d/dt as a Bézier curve of degree d - 1 (coefficients d (b_(i+1) - b_i))."""
        d = self.degree
        return BezierCurve(d - 1, [(b - a) * d for a, b in pairwise(self.coeffs)])


__all__ = ["HALF", "Bary", "BezierCurve", "Scalar", "TensorBezier", "TriBezier", "tri_indices"]
