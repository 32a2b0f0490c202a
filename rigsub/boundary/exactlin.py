"""Small exact linear algebra over Q(zeta_N) on dense lists: kernel bases, inverses, products (Gaussian elimination)."""

from __future__ import annotations

from collections.abc import Sequence

from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, Exact, exact_is_zero, simplify

Dense = list[list[Exact]]


def inverse(x: Exact) -> Exact:
    """The exact inverse of a nonzero field element."""
    if isinstance(x, Cyclo):
        return simplify(x.inverse())
    return fmpq(1) / x


def reduced_echelon(rows: Sequence[Sequence[Exact]]) -> tuple[Dense, list[int]]:
    """The reduced row echelon form and the pivot columns, exactly."""
    work = [[simplify(x) for x in row] for row in rows]
    pivots: list[int] = []
    rank = 0
    cols = len(work[0]) if work else 0
    for col in range(cols):
        pivot = next((r for r in range(rank, len(work)) if not exact_is_zero(work[r][col])), None)
        if pivot is None:
            continue
        work[rank], work[pivot] = work[pivot], work[rank]
        inv = inverse(work[rank][col])
        work[rank] = [simplify(x * inv) for x in work[rank]]
        for r in range(len(work)):
            if r != rank and not exact_is_zero(work[r][col]):
                t = work[r][col]
                work[r] = [simplify(a - t * b) for a, b in zip(work[r], work[rank], strict=True)]
        pivots.append(col)
        rank += 1
    return work, pivots


def kernel_basis(rows: Sequence[Sequence[Exact]], cols: int) -> Dense:
    """A basis of {v : rows v = 0}, exactly (one vector per free column, that column set to 1)."""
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


def matmul(a: Sequence[Sequence[Exact]], b: Sequence[Sequence[Exact]]) -> Dense:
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


def transpose(a: Sequence[Sequence[Exact]]) -> Dense:
    """The transpose of a dense matrix."""
    return [list(col) for col in zip(*a, strict=True)] if a else []


def solve_inverse(a: Sequence[Sequence[Exact]]) -> Dense | None:
    """The exact inverse of a square matrix, or None when it is singular."""
    n = len(a)
    augmented = [list(row) + [fmpq(int(i == j)) for j in range(n)] for i, row in enumerate(a)]
    echelon, pivots = reduced_echelon(augmented)
    if pivots != list(range(n)):
        return None
    return [row[n:] for row in echelon[:n]]
