"""The checker's exact polynomials and matrices over Q(zeta_N): characteristic polynomials, Euclid, square-free
parts, root orders and ranks, with ring operations and exact inverses only.

Polynomials are lists of Num coefficients, low degree first, without trailing zeros (the zero polynomial is []).
"""

from __future__ import annotations

from math import gcd

from flint import acb_mat, acb_poly, fmpq_poly

from rigsub.check.numbers import ONE, ZERO, Num, field_degree
from rigsub.kernel import limits
from rigsub.kernel.errors import Undecided
from rigsub.kernel.limits import MAX_EXACT_WORK
from rigsub.kernel.structure import berkowitz

Matrix = list[list[Num]]
Poly = list[Num]


def trim(p: Poly) -> Poly:
    """p without exactly vanishing leading coefficients (coefficients low degree first)."""
    p = list(p)
    while p and p[-1].is_zero():
        p.pop()
    return p


def add(a: Poly, b: Poly) -> Poly:
    """a + b, coefficient by coefficient, exactly."""
    size = max(len(a), len(b))
    return trim([(a[i] if i < len(a) else ZERO) + (b[i] if i < len(b) else ZERO) for i in range(size)])


def sub(a: Poly, b: Poly) -> Poly:
    """a - b, coefficient by coefficient, exactly."""
    size = max(len(a), len(b))
    return trim([(a[i] if i < len(a) else ZERO) - (b[i] if i < len(b) else ZERO) for i in range(size)])


def mul(a: Poly, b: Poly) -> Poly:
    """a b exactly (schoolbook product, exact zeros skipped)."""
    if not a or not b:
        return []
    out = [ZERO] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        if x.is_zero():
            continue
        for k, y in enumerate(b):
            out[i + k] = out[i + k] + x * y
    return trim(out)


def scale(p: Poly, c: Num) -> Poly:
    """c p exactly."""
    return trim([x * c for x in p])


def monic(p: Poly) -> Poly:
    """p divided by its leading coefficient, exactly (the zero polynomial stays zero)."""
    p = trim(p)
    return scale(p, p[-1].inverse()) if p else p


def divmod_poly(a: Poly, b: Poly) -> tuple[Poly, Poly]:
    """Exact Euclidean division (ZeroDivisionError for b = 0)."""
    b = trim(b)
    if not b:
        raise ZeroDivisionError("polynomial division by zero")
    remainder = trim(a)
    inverse = b[-1].inverse()
    quotient = [ZERO] * max(len(remainder) - len(b) + 1, 1)
    while len(remainder) >= len(b):
        shift = len(remainder) - len(b)
        c = remainder[-1] * inverse
        quotient[shift] = c
        remainder = sub(remainder, [ZERO] * shift + [c * x for x in b])
    return trim(quotient), remainder


def gcd_poly(a: Poly, b: Poly) -> Poly:
    """The monic greatest common divisor (Euclid); [] only if both are zero; Undecided, before any division, when
    its exact work (``euclid_work``) exceeds MAX_EXACT_WORK."""
    a, b = trim(a), trim(b)
    _affordable_euclid(a if len(a) >= len(b) else b, "greatest common divisor", b if len(a) >= len(b) else a)
    while b:
        a, b = b, monic(divmod_poly(a, b)[1])
    return monic(a)


def derivative(p: Poly) -> Poly:
    """The derivative p' exactly."""
    return trim([c * Num.rational(k) for k, c in enumerate(p)][1:])


def evaluate(p: Poly, x: Num) -> Num:
    """p(x) exactly (Horner's rule in the field)."""
    total = ZERO
    for c in reversed(p):
        total = total * x + c
    return total


def root_order(p: Poly, x: Num) -> int:
    """The multiplicity of x as a root of p, exactly (how many derivatives vanish at x)."""
    order = 0
    current = trim(p)
    while len(current) > 1 and evaluate(current, x).is_zero():
        order += 1
        current = derivative(current)
    return order


def squarefree_factors(p: Poly) -> list[tuple[Poly, int]]:
    """Yun's algorithm: monic, square-free, pairwise coprime f_i of positive degree with p = lc * prod f_i^i;
    Undecided, before any gcd, when its exact work (``euclid_work``) exceeds MAX_EXACT_WORK."""
    _affordable_euclid(p, "square-free factorisation (Yun)")
    p = monic(p)
    if len(p) <= 1:
        return []
    dp = derivative(p)
    a = gcd_poly(p, dp)
    b = divmod_poly(p, a)[0]
    c = divmod_poly(dp, a)[0]
    d = sub(c, derivative(b))
    factors: list[tuple[Poly, int]] = []
    i = 1
    while len(b) > 1:
        g = gcd_poly(b, d)
        if len(g) > 1:
            factors.append((g, i))
        b = divmod_poly(b, g)[0]
        c = divmod_poly(d, g)[0]
        d = sub(c, derivative(b))
        i += 1
    return factors


def common_field(entries: Matrix) -> int:
    """The least order N with every entry in Q(zeta_N)."""
    order = 1
    for line in entries:
        for x in line:
            order = order * x.order // gcd(order, x.order)
    return order


def exact_work(size: int, order: int, power: int = 4, height: int = 0) -> int:
    """kernel.limits.exact_work of a size x size matrix in Q(zeta_order) (the field's degree phi(order))."""
    return limits.exact_work(size, field_degree(order), power, height)


def height(entries: Matrix) -> int:
    """The largest bit height of an entry's coefficients (numerator and common denominator)."""
    most = 0
    for line in entries:
        for x in line:
            if not x.poly.is_zero():
                most = max(most, int(x.poly.numer().height_bits()) + int(x.poly.denom().bit_length()))
    return most


def euclid_work(degree: int, order: int, height: int) -> int:
    """The exact work of Euclid's algorithm (a gcd, or Yun's square-free factorisation, whose gcds together cost about
    as much as its first) on polynomials of ``degree`` over Q(zeta_order) whose coefficients have at most ``height``
    bits, in the units of MAX_EXACT_WORK: about degree^2 products and degree inverses of leading coefficients, an
    inverse in Q(zeta_N) an extended Euclid against Phi_N of about phi(N)^2 products, each of numbers that grow to
    about degree * height bits (the subresultants'); counted degree^3 phi(N)^3 products (``exact_work`` at power 3,
    times phi(N)^2). ``order`` is 1 when every coefficient is rational (then the arithmetic stays in Q)."""
    return exact_work(degree, order, 3, height) * max(field_degree(order), 1) ** 2


def _affordable_euclid(p: Poly, what: str, other: Poly | None = None) -> None:
    """Undecided when Euclid on ``p`` (and ``other``, of no larger degree) would cost more than MAX_EXACT_WORK; the
    degree, field and bit height are read off the coefficients, before any arithmetic."""
    coefficients = [c for c in p + (other or []) if not c.is_zero()]
    if len(p) <= 2 or not coefficients:
        return
    rational = all(c.poly.degree() <= 0 for c in coefficients)
    order = 1 if rational else common_field([coefficients])
    degree = len(p) - 1
    work = euclid_work(degree, order, height([coefficients]))
    if work > MAX_EXACT_WORK:
        raise Undecided(
            f"an exact {what} of degree {degree} over Q(zeta_{order}) is beyond the checker's bound on exact work "
            f"({work:.1e} > {MAX_EXACT_WORK:.0e})"
        )


def _affordable(entries: Matrix, power: int, what: str) -> int:
    """The field of ``entries``; Undecided when the exact step would cost more than MAX_EXACT_WORK."""
    order = common_field(entries)
    work = exact_work(len(entries), order, power, height(entries))
    if work > MAX_EXACT_WORK:
        raise Undecided(
            f"an exact {what} of a {len(entries)} x {len(entries)} block in Q(zeta_{order}) is beyond the checker's "
            f"bound on exact work ({work:.1e} > {MAX_EXACT_WORK:.0e})"
        )
    return order


def charpoly(entries: Matrix) -> Poly:
    """det(z I - A) low degree first, by Berkowitz's division-free algorithm, in one field Q(zeta_N); Undecided beyond
    the bound on exact work."""
    if not entries:
        return [ONE]
    order = _affordable(entries, 4, "characteristic polynomial")
    a = [[Num(order, x.lifted(order)) for x in line] for line in entries]
    return trim(list(reversed(berkowitz(a, Num(order, fmpq_poly([])), Num(order, fmpq_poly([1]))))))


def rank(entries: Matrix) -> int:
    """The exact rank, by Gaussian elimination in Q(zeta_N); Undecided beyond the bound on exact work."""
    if entries:
        _affordable(entries, 3, "rank")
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


def rank_at_least(entries: acb_mat) -> int:
    """A lower bound on the rank of every matrix the balls hold: Gaussian elimination that takes only pivots whose
    ball excludes 0 (each step's balls hold the exact Schur complement of the exact pivots), so the pivots taken
    are nonzero in every such matrix. Cheap next to an exact rank in Q(zeta_N)."""
    rows = [[entries[i, j] for j in range(entries.ncols())] for i in range(entries.nrows())]
    count = 0
    for column in range(entries.ncols()):
        pivot = next((i for i in range(count, len(rows)) if not rows[i][column].contains(0)), None)
        if pivot is None:
            continue
        rows[count], rows[pivot] = rows[pivot], rows[count]
        top = rows[count]
        for i in range(count + 1, len(rows)):
            factor = rows[i][column] / top[column]
            rows[i] = [a - factor * b for a, b in zip(rows[i], top, strict=True)]
        count += 1
    return count


def shifted(entries: Matrix, x: Num) -> Matrix:
    """A - x I."""
    return [[a - (x if r == c else ZERO) for c, a in enumerate(row)] for r, row in enumerate(entries)]


def _dot(a: list[Num], b: list[Num]) -> Num:
    total = ZERO
    for x, y in zip(a, b, strict=True):
        total = total + x * y
    return total


def matrix_poly(entries: Matrix, p: Poly) -> Matrix:
    """p(A) exactly (Horner); Undecided beyond the bound on exact work."""
    if entries and len(p) > 1:
        _affordable(entries, 4, "matrix polynomial")
    size = len(entries)
    result = [[ZERO] * size for _ in range(size)]
    for c in reversed(p):
        product = [[_dot(result[i], [entries[k][j] for k in range(size)]) for j in range(size)] for i in range(size)]
        result = [[product[i][j] + (c if i == j else ZERO) for j in range(size)] for i in range(size)]
    return result


def inverse_mod(a: Poly, modulus: Poly) -> Poly | None:
    """a^-1 modulo ``modulus`` (extended Euclid), or None when they share a factor."""
    r0, r1 = trim(modulus), divmod_poly(a, modulus)[1]
    s0: Poly = []
    s1: Poly = [ONE]
    while r1:
        q, r = divmod_poly(r0, r1)
        r0, r1 = r1, r
        s0, s1 = s1, sub(s0, mul(q, s1))
    if len(r0) != 1:
        return None
    return divmod_poly(scale(s0, r0[0].inverse()), modulus)[1]


def ball_poly(p: Poly) -> acb_poly:
    """An acb_poly whose coefficient balls contain the exact coefficients (working precision)."""
    return acb_poly([c.ball() for c in p])
