"""The checker's exact Fourier blocks over Q(zeta_n), their characteristic polynomials, and exact tuning.

Polynomials are lists of Num coefficients (low degree first). Everything
here uses ring operations and exact inverses in Q(zeta_n) only.
"""

from __future__ import annotations

from math import gcd
from typing import Any

from rigsub.check.lattice import CENTRE, Label
from rigsub.check.numbers import ONE, ZERO, Num
from rigsub.check.rebuild import CheckFailure, Row
from rigsub.kernel.balls import fmpq, fmpq_poly

Matrix = list[list[Num]]
Poly = list[Num]


def zeta_power(n: int, e: int) -> Num:
    e %= n
    return ONE if e == 0 else Num(n, fmpq_poly([fmpq(1)]).left_shift(e))


def exact_block(rows: dict[Label, Row], n: int, j: int, order: list[tuple[int, int]]) -> Matrix:
    """S^_j exactly (block 0 with the centre first)."""
    centre = CENTRE in rows and j % n == 0
    offset = 1 if centre else 0
    labels: list[Label] = ([CENTRE] if centre else []) + [(0, x, y) for x, y in order]
    position = {p: i + offset for i, p in enumerate(order)}
    size = len(labels)
    entries = [[ZERO] * size for _ in range(size)]
    for r, label in enumerate(labels):
        for (s, x, y), w in rows[label].items():
            if (s, x, y) == CENTRE:
                if centre:
                    entries[r][0] = entries[r][0] + w
                continue
            factor = w if label == CENTRE else w * zeta_power(n, j * s)
            entries[r][position[(x, y)]] = entries[r][position[(x, y)]] + factor
    return entries


def charpoly(entries: Matrix) -> Poly:
    """det(z I - A) low degree first, by Berkowitz's division-free algorithm (all arithmetic in one Q(zeta_N),
    N the least common order of the entries, so that no operation re-embeds its operands)."""
    order = 1
    for line in entries:
        for x in line:
            order = order * x.order // gcd(order, x.order)
    a = [[Num(order, x.lifted(order)) for x in line] for line in entries]
    one, zero = Num(order, fmpq_poly([1])), Num(order, fmpq_poly([]))
    size = len(a)
    vect = [one, zero - a[0][0]]
    for k in range(1, size):
        row = [a[k][i] for i in range(k)]
        v = [a[i][k] for i in range(k)]
        column = [one, zero - a[k][k]]
        for _ in range(k):
            column.append(zero - _dot(row, v, zero))
            v = [_dot(a[i][:k], v, zero) for i in range(k)]
        new = []
        for i in range(k + 2):
            acc = zero
            for m in range(min(i, k) + 1):
                if i - m < len(column):
                    acc = acc + column[i - m] * vect[m]
            new.append(acc)
        vect = new
    return list(reversed(vect))


def _dot(a: list[Num], b: list[Num], zero: Num = ZERO) -> Num:
    total = zero
    for x, y in zip(a, b, strict=True):
        total = total + x * y
    return total


def evaluate(poly: Poly, x: Num) -> Num:
    total = ZERO
    for c in reversed(poly):
        total = total * x + c
    return total


def _trim(p: Poly) -> Poly:
    p = list(p)
    while p and p[-1].is_zero():
        p.pop()
    return p


def _sub(a: Poly, b: Poly) -> Poly:
    size = max(len(a), len(b))
    return _trim([(a[i] if i < len(a) else ZERO) - (b[i] if i < len(b) else ZERO) for i in range(size)])


def _add(a: Poly, b: Poly) -> Poly:
    size = max(len(a), len(b))
    return _trim([(a[i] if i < len(a) else ZERO) + (b[i] if i < len(b) else ZERO) for i in range(size)])


def _mul(a: Poly, b: Poly) -> Poly:
    if not a or not b:
        return []
    out = [ZERO] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for k, y in enumerate(b):
            out[i + k] = out[i + k] + x * y
    return _trim(out)


def _divmod(a: Poly, b: Poly) -> tuple[Poly, Poly]:
    b = _trim(b)
    if not b:
        raise ZeroDivisionError("polynomial division by zero")
    remainder = _trim(a)
    inverse = b[-1].inverse()
    quotient = [ZERO] * max(len(remainder) - len(b) + 1, 1)
    while len(remainder) >= len(b):
        shift = len(remainder) - len(b)
        c = remainder[-1] * inverse
        quotient[shift] = c
        remainder = _sub(remainder, [ZERO] * shift + [c * x for x in b])
    return _trim(quotient), remainder


def _inverse_mod(a: Poly, modulus: Poly) -> Poly:
    r0, r1 = _trim(modulus), _divmod(a, modulus)[1]
    s0: Poly = []
    s1: Poly = [ONE]
    while r1:
        q, r = _divmod(r0, r1)
        r0, r1 = r1, r
        s0, s1 = s1, _sub(s0, _mul(q, s1))
    if len(r0) != 1:
        raise CheckFailure("tuning: the replaced eigenvalues are not simple")
    return _divmod([c * r0[0].inverse() for c in s0], modulus)[1]


def matrix_poly(entries: Matrix, poly: Poly) -> Matrix:
    """poly(A) exactly (Horner)."""
    size = len(entries)
    result = [[ZERO] * size for _ in range(size)]
    for c in reversed(poly):
        product = [[_dot(result[i], [entries[k][j] for k in range(size)]) for j in range(size)] for i in range(size)]
        result = [[product[i][j] + (c if i == j else ZERO) for j in range(size)] for i in range(size)]
    return result


def apply_tuning(rows: dict[Label, Row], n: int, order: list[tuple[int, int]], tuning: list[Any]) -> dict[Label, Row]:
    """Rows after the recorded eigenvalue replacements (umlauf2005 Procedure 6.4), recomputed exactly."""
    for item in tuning:
        j = int(item["block"]) % n
        if j == 0 or 2 * j == n:
            raise CheckFailure("tuning is only defined for blocks j != 0, n/2")
        target = [Num.read(c) for c in item["target"]]
        image = [Num.read(c) for c in item["image"]]
        block = exact_block(rows, n, j, order)
        chi = charpoly(block)
        rest, remainder = _divmod(chi, target)
        if remainder:
            raise CheckFailure("tuning: the replaced roots are not eigenvalues of the block")
        idempotent = _divmod(_mul(rest, _inverse_mod(rest, target)), chi)[1]
        z: Poly = [ZERO, ONE]
        p = _divmod(_add(z, _mul(_sub(image, z), idempotent)), chi)[1]
        tuned = matrix_poly(block, p)
        new_rows = {label: dict(row) for label, row in rows.items()}
        one_nth = Num.rational(fmpq(1, n))
        for pi, (px, py) in enumerate(order):
            for qi, (qx, qy) in enumerate(order):
                delta = tuned[pi][qi] - block[pi][qi]
                if delta.is_zero():
                    continue
                for m in range(n):
                    term = delta * zeta_power(n, -j * m)
                    coupling = (term + term.conjugate()) * one_nth
                    if coupling.is_zero():
                        continue
                    row = new_rows[(0, px, py)]
                    key = (m, qx, qy)
                    total = row[key] + coupling if key in row else coupling
                    if total.is_zero():
                        row.pop(key, None)
                    else:
                        row[key] = total
        rows = new_rows
    return rows


def rank(entries: Matrix) -> int:
    """The exact rank, by Gaussian elimination in Q(zeta_N)."""
    rows = [list(r) for r in entries]
    count = 0
    width = len(rows[0]) if rows else 0
    for column in range(width):
        pivot = next((i for i in range(count, len(rows)) if not rows[i][column].is_zero()), None)
        if pivot is None:
            continue
        rows[count], rows[pivot] = rows[pivot], rows[count]
        inverse = rows[count][column].inverse()
        for i in range(count + 1, len(rows)):
            if rows[i][column].is_zero():
                continue
            factor = rows[i][column] * inverse
            rows[i] = [a - factor * b for a, b in zip(rows[i], rows[count], strict=True)]
        count += 1
    return count


def root_order(poly: Poly, x: Num) -> int:
    """The multiplicity of x as a root of ``poly`` (exactly: how many derivatives vanish at x)."""
    order = 0
    current = _trim(list(poly))
    while len(current) > 1 and evaluate(current, x).is_zero():
        order += 1
        current = [c * Num.rational(fmpq(k)) for k, c in enumerate(current)][1:]
    return order
