"""Exact matrices over Q(zeta_N): block-triangular structure, characteristic polynomial, rank, echelon forms."""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache
from typing import cast

from flint import acb_mat, fmpq, fmpq_mat, fmpq_poly

from rigsub.exact.cyclotomic import Cyclo, Exact, exact_ball, exact_is_zero, simplify
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.structure import strongly_connected_components


def _inverse(x: Exact) -> Exact:
    if isinstance(x, Cyclo):
        return simplify(x.inverse())
    return fmpq(1) / x


class ExactMatrix:
    """A square matrix with exact entries, stored sparsely by rows (only exact nonzeros are kept).

    >>> m = ExactMatrix.from_dense([[fmpq(1), fmpq(2)], [fmpq(0), fmpq(3)]])
    >>> m.block_triangular_components()
    [[0], [1]]
    >>> str(m.charpoly())
    'z^2 - 4*z + 3'
    """

    __slots__ = ("rows", "size")

    def __init__(self, size: int, rows: Sequence[dict[int, Exact]]) -> None:
        self.size = size
        self.rows: list[dict[int, Exact]] = []
        for row in rows:
            clean: dict[int, Exact] = {}
            for j, v in row.items():
                if isinstance(v, Cyclo):
                    v = simplify(v)
                    if isinstance(v, Cyclo) or v != 0:  # a non-rational element is nonzero
                        clean[j] = v
                elif v != 0:
                    clean[j] = v
            self.rows.append(clean)
        if len(self.rows) != size:
            raise ValueError("row count does not match the size")

    @staticmethod
    def from_dense(entries: Sequence[Sequence[Exact]]) -> ExactMatrix:
        """The matrix of a dense list of rows (exact zeros are dropped)."""
        return ExactMatrix(len(entries), [dict(enumerate(row)) for row in entries])

    def entry(self, i: int, j: int) -> Exact:
        """The entry (i, j), exactly (0 where nothing is stored)."""
        return self.rows[i].get(j, fmpq(0))

    def dense(self) -> list[list[Exact]]:
        """The matrix as a dense list of rows of exact entries."""
        return [[self.entry(i, j) for j in range(self.size)] for i in range(self.size)]

    def is_rational(self) -> bool:
        """Whether every entry is rational (no element of Q(zeta_N) that is not in Q is stored)."""
        return all(not isinstance(v, Cyclo) for row in self.rows for v in row.values())

    @staticmethod
    def _of_clean_rows(size: int, rows: list[dict[int, Exact]]) -> ExactMatrix:
        """A matrix of rows already in the stored form (simplified exact nonzeros), taken without cleaning again."""
        matrix = ExactMatrix.__new__(ExactMatrix)
        matrix.size = size
        matrix.rows = rows
        return matrix

    def submatrix(self, indices: Sequence[int]) -> ExactMatrix:
        """The principal submatrix on ``indices`` (rows and columns, in that order)."""
        position = {old: new for new, old in enumerate(indices)}
        rows = []
        for old in indices:
            rows.append({position[j]: v for j, v in self.rows[old].items() if j in position})
        return ExactMatrix._of_clean_rows(len(indices), rows)

    def block_triangular_components(self) -> list[list[int]]:
        """Strongly connected components of the exact nonzero pattern, in an order making M block upper triangular
        (rigsub.kernel.structure): the eigenvalues of M are those of the diagonal blocks, with multiplicities."""
        return [list(c) for c in _components(tuple(tuple(row) for row in self.rows))]

    def charpoly(self) -> FieldPoly:
        """det(z I - M), exactly: FLINT for rational matrices; the principal minors' sums for orders 2 and 3; for
        M = A0 + c A1 with rational A0, A1 and one cyclotomic number c, interpolation in c of rational characteristic
        polynomials (``affine_charpoly``); Hessenberg reduction otherwise."""
        if self.size == 0:
            return FieldPoly([fmpq(1)])
        if self.is_rational():
            entries = cast(list[fmpq], [self.entry(i, j) for i in range(self.size) for j in range(self.size)])
            m = fmpq_mat(self.size, self.size, entries)
            return FieldPoly(m.charpoly().coeffs())
        if self.size <= 3:
            return _small_charpoly(self.dense())
        split = self.affine_split()
        if split is not None:
            return affine_charpoly(*split)
        return _hessenberg_charpoly(self.dense())

    def affine_split(self) -> tuple[fmpq_mat, fmpq_mat, Cyclo] | None:
        """(A0, A1, c) with M = A0 + c A1 exactly, A0 and A1 rational, when every irrational entry is a + b c for
        one cyclotomic number c (the first irrational entry); None otherwise."""
        n = self.size
        c: Cyclo | None = None
        a0, a1 = fmpq_mat(n, n), fmpq_mat(n, n)
        for i, row in enumerate(self.rows):
            for j, v in row.items():
                if not isinstance(v, Cyclo):
                    a0[i, j] = v
                    continue
                c = v if c is None else c
                parts = _affine_parts(v, c)
                if parts is None:
                    return None
                a1[i, j], a0[i, j] = parts
        return None if c is None else (a0, a1, c)

    def rank(self) -> int:
        """The exact rank (Gaussian elimination over the field)."""
        return len(reduced_echelon(self.dense())[1])

    def kernel_vector(self, index: int) -> list[Exact] | None:
        """The kernel vector with component ``index`` equal to 1, exactly, when the kernel is one-dimensional
        and not orthogonal to that coordinate; else None (Gaussian elimination over the field)."""
        echelon, pivots = reduced_echelon(self.dense())
        if [c for c in range(self.size) if c not in pivots] != [index]:
            return None
        vector: list[Exact] = [fmpq(0)] * self.size
        vector[index] = fmpq(1)
        for r, col in enumerate(pivots):
            vector[col] = simplify(-echelon[r][index])
        return vector

    def shifted(self, shift: Exact) -> ExactMatrix:
        """M - shift * I."""
        rows = [dict(r) for r in self.rows]
        for i in range(self.size):
            rows[i][i] = rows[i].get(i, fmpq(0)) - shift
        return ExactMatrix(self.size, rows)

    def __add__(self, other: ExactMatrix) -> ExactMatrix:
        rows = [dict(r) for r in self.rows]
        for i, row in enumerate(other.rows):
            for k, v in row.items():
                rows[i][k] = rows[i].get(k, fmpq(0)) + v
        return ExactMatrix(self.size, rows)

    def __neg__(self) -> ExactMatrix:
        return ExactMatrix(self.size, [{k: -v for k, v in row.items()} for row in self.rows])

    def __sub__(self, other: ExactMatrix) -> ExactMatrix:
        return self + (-other)

    def is_zero(self) -> bool:
        """Whether every entry is exactly zero (only exact nonzeros are stored)."""
        return not any(self.rows)

    def __matmul__(self, other: ExactMatrix) -> ExactMatrix:
        out: list[dict[int, Exact]] = []
        for row in self.rows:
            acc: dict[int, Exact] = {}
            for k, a in row.items():
                for j, b in other.rows[k].items():
                    acc[j] = acc.get(j, fmpq(0)) + a * b
            out.append(acc)
        return ExactMatrix(self.size, out)

    def evaluate_poly(self, poly: FieldPoly) -> ExactMatrix:
        """poly(M), exactly (Horner)."""
        result = ExactMatrix(self.size, [{} for _ in range(self.size)])
        for c in reversed(poly.coeffs):
            result = (result @ self).shifted(-c)
        return result

    def ball_matrix(self) -> acb_mat:
        """An acb_mat containing the exact matrix (working precision)."""
        return acb_mat([[exact_ball(self.entry(i, j)) for j in range(self.size)] for i in range(self.size)])

    def rank_lower_bound(self) -> int:
        """A proved lower bound on the rank: Gaussian elimination in ball arithmetic, pivoting on an entry whose
        ball excludes 0 (the true pivot is then nonzero and the true eliminated matrix lies in the balls)."""
        rows = [[exact_ball(self.entry(i, j)) for j in range(self.size)] for i in range(self.size)]
        count = 0
        while rows:
            best = None
            for r, row in enumerate(rows):
                for c, x in enumerate(row):
                    if not x.contains(0) and (best is None or abs(x).mid() > abs(rows[best[0]][best[1]]).mid()):
                        best = (r, c)
            if best is None:
                return count
            r, c = best
            pivot_row = rows.pop(r)
            inverse = 1 / pivot_row[c]
            rows = [[x - row[c] * inverse * y for x, y in zip(row, pivot_row, strict=True)] for row in rows]
            count += 1
        return count


Dense = list[list[Exact]]


def reduced_echelon(rows: Sequence[Sequence[Exact]]) -> tuple[Dense, list[int]]:
    """The reduced row echelon form and its pivot columns, exactly (Gauss-Jordan over the field)."""
    work = [[simplify(x) for x in row] for row in rows]
    pivots: list[int] = []
    rank = 0
    cols = len(work[0]) if work else 0
    for col in range(cols):
        pivot = next((r for r in range(rank, len(work)) if not exact_is_zero(work[r][col])), None)
        if pivot is None:
            continue
        work[rank], work[pivot] = work[pivot], work[rank]
        inv = _inverse(work[rank][col])
        work[rank] = [simplify(x * inv) for x in work[rank]]
        for r in range(len(work)):
            if r != rank and not exact_is_zero(work[r][col]):
                t = work[r][col]
                work[r] = [simplify(a - t * b) for a, b in zip(work[r], work[rank], strict=True)]
        pivots.append(col)
        rank += 1
    return work, pivots


def kernel_basis(rows: Sequence[Sequence[Exact]], cols: int) -> Dense:
    """A basis of {v : rows v = 0}, exactly: one vector per free column, that column set to 1."""
    if not rows:
        return [[fmpq(int(i == j)) for i in range(cols)] for j in range(cols)]
    echelon, pivots = reduced_echelon(rows)
    basis: Dense = []
    for free in (c for c in range(cols) if c not in pivots):
        v: list[Exact] = [fmpq(0)] * cols
        v[free] = fmpq(1)
        for r, p in enumerate(pivots):
            v[p] = simplify(-echelon[r][free])
        basis.append(v)
    return basis


def dense_product(a: Sequence[Sequence[Exact]], b: Sequence[Sequence[Exact]]) -> Dense:
    """The exact product of two dense matrices."""
    cols = len(b[0]) if b else 0
    out: Dense = []
    for row in a:
        acc: list[Exact] = [fmpq(0)] * cols
        for k, x in enumerate(row):
            if exact_is_zero(x):
                continue
            for j, y in enumerate(b[k]):
                if not exact_is_zero(y):
                    acc[j] = acc[j] + x * y
        out.append([simplify(v) for v in acc])
    return out


def transposed(a: Sequence[Sequence[Exact]]) -> Dense:
    """The transpose of a dense matrix."""
    return [list(col) for col in zip(*a, strict=True)] if a else []


def dense_inverse(a: Sequence[Sequence[Exact]]) -> Dense | None:
    """The exact inverse of a square dense matrix, or None when it is singular."""
    n = len(a)
    augmented = [list(row) + [fmpq(int(i == j)) for j in range(n)] for i, row in enumerate(a)]
    echelon, pivots = reduced_echelon(augmented)
    if pivots != list(range(n)):
        return None
    return [row[n:] for row in echelon[:n]]


def _affine_parts(v: Cyclo, c: Cyclo) -> tuple[fmpq, fmpq] | None:
    """(b, a) with v = a + b c exactly, or None."""
    vc, cc = v.poly.coeffs(), c.poly.coeffs()
    index = next((i for i in range(1, len(cc)) if cc[i] != 0), None)
    if index is None:
        return None
    b = (vc[index] if index < len(vc) else fmpq(0)) / cc[index]
    rest = simplify(v - c * b)
    if isinstance(rest, Cyclo):
        return None
    return fmpq(b), fmpq(rest)


def affine_charpoly(a0: fmpq_mat, a1: fmpq_mat, c: Cyclo) -> FieldPoly:
    """det(z I - A0 - c A1) exactly: det(z I - A0 - t A1) has degree <= d = rank(A1) in t, so it is the Newton
    interpolant of the rational characteristic polynomials at t = 0..d, evaluated at t = c (no swell of exact
    elimination over Q(zeta_N)). The Newton coefficients (divided differences) and their combination with the
    basis values prod_{i<j} (c - i) are exact rational matrix products (FLINT), not one field operation each."""
    n, d = a0.nrows(), a1.rank()
    samples = fmpq_mat(d + 1, n + 1)
    for t in range(d + 1):
        for k, x in enumerate((a0 + a1 * t).charpoly().coeffs()):
            samples[t, k] = x
    newton = _divided_differences(d) * samples  # newton[j, k]: the j-th Newton coefficient of z^k's coefficient
    field = c.field
    basis = [fmpq_poly([1])]
    for j in range(1, d + 1):
        basis.append(field.reduce(basis[-1] * (c.poly - (j - 1))))
    values = fmpq_mat(d + 1, field.degree)
    for j, poly in enumerate(basis):
        for e, x in enumerate(poly.coeffs()):
            values[j, e] = x
    combined = newton.transpose() * values  # row k: the coefficient of z^k in the basis 1, zeta, ..., exactly
    coefficients: list[Exact] = [
        simplify(Cyclo(field, fmpq_poly([combined[k, e] for e in range(field.degree)]))) for k in range(n + 1)
    ]
    return FieldPoly(coefficients)


def _divided_differences(d: int) -> fmpq_mat:
    """The (d+1) x (d+1) matrix taking the values f(0..d) to the Newton coefficients Delta^j f(0) / j! of the
    interpolant in the basis prod_{i<j} (t - i): entry (j, i) = (-1)^(j-i) binom(j, i) / j!."""
    out = fmpq_mat(d + 1, d + 1)
    for j in range(d + 1):
        factorial = math.factorial(j)
        for i in range(j + 1):
            out[j, i] = fmpq((-1) ** (j - i) * math.comb(j, i), factorial)
    return out


@lru_cache(maxsize=256)
def _components(pattern: tuple[tuple[int, ...], ...]) -> tuple[tuple[int, ...], ...]:
    """The strongly connected components of a nonzero pattern, kept per pattern (blocks of every valence share a
    few patterns)."""
    return tuple(tuple(c) for c in strongly_connected_components(pattern))


def _small_charpoly(a: list[list[Exact]]) -> FieldPoly:
    """det(z I - A) for an order n <= 3: z^n - e1 z^(n-1) + e2 z^(n-2) - e3, with e_k the sum of the principal k x k
    minors of A (the coefficients of the characteristic polynomial, exactly)."""
    n = len(a)
    trace: Exact = sum((a[i][i] for i in range(n)), fmpq(0))
    if n == 1:
        return FieldPoly([-trace, fmpq(1)])
    minors: Exact = fmpq(0)
    for i in range(n):
        for j in range(i + 1, n):
            minors = minors + (a[i][i] * a[j][j] - a[i][j] * a[j][i])
    if n == 2:
        return FieldPoly([minors, -trace, fmpq(1)])
    det = (
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
        - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    )
    return FieldPoly([-det, minors, -trace, fmpq(1)])


def _hessenberg_charpoly(a: list[list[Exact]]) -> FieldPoly:
    """Characteristic polynomial via exact reduction to upper Hessenberg form (Cohen, Alg. 2.2.9)."""
    n = len(a)
    h = [list(r) for r in a]
    for k in range(n - 2):
        pivot = next((i for i in range(k + 1, n) if not exact_is_zero(h[i][k])), None)
        if pivot is None:
            continue
        if pivot != k + 1:
            h[pivot], h[k + 1] = h[k + 1], h[pivot]
            for row in h:
                row[pivot], row[k + 1] = row[k + 1], row[pivot]
        inv = _inverse(h[k + 1][k])
        for r in range(k + 2, n):
            if exact_is_zero(h[r][k]):
                continue
            t = simplify(h[r][k] * inv)
            h[r] = [simplify(x - t * y) for x, y in zip(h[r], h[k + 1], strict=True)]
            for row in h:
                row[k + 1] = simplify(row[k + 1] + t * row[r])
    polys = [FieldPoly([fmpq(1)])]
    z = FieldPoly([fmpq(0), fmpq(1)])
    for m in range(n):
        p = (z - FieldPoly([h[m][m]])) * polys[m]
        product: Exact = fmpq(1)
        for i in range(m - 1, -1, -1):
            product = simplify(product * h[i + 1][i])
            if exact_is_zero(product):
                break
            coeff = simplify(h[i][m] * product)
            if not exact_is_zero(coeff):
                p = p - polys[i].scale(coeff)
        polys.append(p)
    return polys[n]


__all__ = ["ExactMatrix"]
