"""The checker's own spectrum of a block: every distinct eigenvalue with an isolating ball and its exact algebraic
multiplicity; and exact comparisons (equality, moduli) where balls cannot decide.

Method, per block: the strongly connected components of the coupling pattern order the block triangularly. A
1 x 1 component's eigenvalue is its exact entry (an element of Q(zeta_N)). A larger component's ball
characteristic polynomial goes to Arb's validated root isolation (each ball then holds exactly one root, which
is simple); when that fails (a multiple root), the component's exact characteristic polynomial is split into
square-free parts by Yun's algorithm and their roots isolated. Equal eigenvalues of different components are
merged after an exact equality test, never by proximity of balls. Undecided is raised where the balls at this
precision do not decide (the check then escalates precision).

An eigenvalue keeps an exact handle: its value when it lies in the field, else a square-free exact polynomial
of which it is a root, with a ball that isolates it among that polynomial's roots.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from flint import acb, acb_mat, acb_poly, arb, ctx, fmpq

from rigsub.check.algebra import (
    Matrix,
    Poly,
    ball_poly,
    charpoly,
    evaluate,
    gcd_poly,
    monic,
    squarefree_factors,
    trim,
)
from rigsub.check.numbers import ONE, ZERO, Num
from rigsub.check.symbol import Laurent, LaurentValue, SharedEigenvalues, Symbol
from rigsub.kernel.errors import Undecided
from rigsub.kernel.structure import strongly_connected_components

_CONSTANTS: dict[tuple[tuple[int, int, int], ...], Num] = {}
"""Rational Laurent roots met before (the same in every block and valence); bounded."""


class Root:
    """A distinct eigenvalue: ``ball`` isolates it among the block's eigenvalues (and among the roots of ``poly``);
    ``multiplicity`` is exact. In the field: its exact ``value`` (built on demand from ``laurent`` at
    omega = zeta_n^j, when the eigenvalue is a Laurent polynomial in omega); otherwise ``poly`` produces an exact
    polynomial of which it is a simple root."""

    __slots__ = ("_poly", "_value", "at", "ball", "laurent", "make_poly", "multiplicity")

    def __init__(
        self,
        ball: acb,
        multiplicity: int,
        value: Num | None = None,
        make_poly: Callable[[], Poly] | None = None,
        poly: Poly | None = None,
        laurent: Laurent | None = None,
        at: tuple[int, int] = (1, 0),
    ) -> None:
        self.ball = ball
        self.multiplicity = multiplicity
        self._value = value
        self.make_poly = make_poly
        self._poly = poly
        self.laurent = laurent
        self.at = at

    @staticmethod
    def of_laurent(terms: Laurent, n: int, j: int, multiplicity: int = 1, prepared: LaurentValue | None = None) -> Root:
        """The eigenvalue sum c_e zeta_n^(j e): a rational (constant terms) at once, else built on demand;
        ``prepared`` is ``terms`` prepared for evaluation (LaurentValue)."""
        if all(e == 0 for e, _ in terms):
            key = tuple((e, int(c.p), int(c.q)) for e, c in terms)  # python-flint hashes an fmpq slowly
            value = _CONSTANTS.get(key)
            if value is None:
                if len(_CONSTANTS) >= 256:
                    _CONSTANTS.clear()
                value = _CONSTANTS[key] = Num.rational(sum((c for _, c in terms), fmpq(0)))
            return Root(value.ball(), multiplicity, value, laurent=terms, at=(n, j))
        ball = (prepared if prepared is not None else LaurentValue(terms)).ball(n, j)
        return Root(ball, multiplicity, laurent=terms, at=(n, j))

    @property
    def in_field(self) -> bool:
        """Whether the eigenvalue lies in the field (then ``value`` is its exact value)."""
        return self._value is not None or self.laurent is not None

    @property
    def value(self) -> Num | None:
        """The exact eigenvalue when it lies in the field (sum c_e zeta_n^(j e) of its Laurent terms, built once on
        demand), else None."""
        if self._value is None and self.laurent is not None:
            n, j = self.at
            total = ZERO
            for e, c in self.laurent:
                total = total + Num.rational(c) * Num.zeta(n, j * e)
            self._value = total
        return self._value

    def is_real_laurent(self) -> bool:
        """Real by symmetry of its Laurent coefficients (c_e = c_-e: the value equals its conjugate exactly)."""
        if self.laurent is None:
            return False
        terms = dict(self.laurent)
        return all(terms.get(-e) == c for e, c in terms.items())

    def same_laurent(self, other: Root) -> bool:
        """Both are the same Laurent polynomial at the same root of unity (hence equal, exactly)."""
        return self.laurent is not None and self.laurent == other.laurent and self.at == other.at

    def poly(self) -> Poly:
        """An exact polynomial of which this eigenvalue is a simple root: z - value when the value is exact, else the
        square-free factor (built once)."""
        if self._poly is None:
            value = self.value
            if value is not None:
                self._poly = [ZERO - value, ONE]
            else:
                assert self.make_poly is not None
                self._poly = self.make_poly()
        return self._poly

    def with_multiplicity(self, multiplicity: int) -> Root:
        """The same eigenvalue (ball and exact handles) with another algebraic multiplicity."""
        return Root(self.ball, multiplicity, self._value, self.make_poly, self._poly, self.laurent, self.at)

    def __repr__(self) -> str:
        return f"Root({self.ball}, x{self.multiplicity})"


def components(pattern: list[set[int]]) -> list[list[int]]:
    """Strongly connected components of a dependency pattern (row i depends on column j), in an order that makes
    the matrix block upper triangular (rigsub.kernel.structure)."""
    return strongly_connected_components(pattern)


@dataclass
class SymbolView:
    """Block j of a symmetry whose blocks are B(zeta_n^j) for one Laurent matrix B (rigsub.check.symbol): the
    eigenvalue of a 1 x 1 diagonal block is its entry, exactly; a larger diagonal block's entries are enclosed from
    B; and the rationals the certificate names (``hints``) that are eigenvalues of a diagonal block for every omega
    (proved once, exactly) are divided out of its characteristic polynomial."""

    symbol: Symbol
    shared: SharedEigenvalues
    n: int
    j: int
    hints: tuple[fmpq, ...] = ()
    """Distinct rationals."""
    values: dict[tuple[int, int], LaurentValue] = field(default_factory=dict)
    """The symbol's entries prepared for evaluation, filled on demand (one dictionary shared by every block)."""

    def _value(self, a: int, b: int) -> LaurentValue:
        value = self.values.get((a, b))
        if value is None:
            value = self.values[(a, b)] = LaurentValue(self.symbol.get((a, b), ()))
        return value

    def diagonal(self, i: int) -> Root:
        """The eigenvalue of the 1 x 1 diagonal block {i}: the entry B_ii(omega) at omega = zeta_n^j, exactly (a
        Laurent polynomial in omega), multiplicity 1."""
        return Root.of_laurent(self.symbol.get((i, i), ()), self.n, self.j, prepared=self._value(i, i))

    def ball_part(self, part: list[int]) -> acb_mat:
        """The diagonal block on ``part`` in balls at the working precision."""
        return acb_mat([[self._value(a, b).ball(self.n, self.j) for b in part] for a in part])

    def shared_roots(self, part: list[int]) -> list[fmpq]:
        """The hints (distinct) that are eigenvalues of the diagonal block on ``part`` for every omega."""
        return [x for x in self.hints if self.shared.everywhere(part, x)]


def _deflated_roots(sub: acb_mat, shared: list[fmpq], make: Callable[[], Poly]) -> list[Root] | None:
    """The eigenvalues of a diagonal block with the exact eigenvalues ``shared`` divided out: p = prod (z - x) q
    exactly, so the ball quotient of the ball characteristic polynomial encloses q; its isolated roots and the
    points x, when all are disjoint, are the block's distinct eigenvalues, each simple. None when they are not
    disjoint (the caller isolates the whole polynomial)."""
    poly = sub.charpoly()
    for x in shared:
        poly = divmod(poly, acb_poly([-x, 1]))[0]
    balls = isolated(poly) if poly.degree() >= 1 else []
    points = [acb(x) for x in shared]
    if any(b.overlaps(x) for b in balls for x in points):
        return None
    return [Root(x, 1, Num.rational(q)) for x, q in zip(points, shared, strict=True)] + [
        Root(b, 1, None, make) for b in balls
    ]


def block_roots(
    parts: list[list[int]],
    ball_block: Callable[[], acb_mat],
    exact: Callable[[list[int]], Matrix],
    size: int,
    symbol: SymbolView | None = None,
) -> list[Root]:
    """Every distinct eigenvalue of a block with exact multiplicities (``parts``: its triangular components;
    ``ball_block()``: the block in balls, built when a component needs it; ``exact(part)``: the exact diagonal block of
    a component; ``symbol``: the block as B(omega) at a root of unity, when the symmetry has a rational symbol)."""
    roots: list[Root] = []
    ball: acb_mat | None = None
    for part in parts:
        if len(part) == 1:
            if symbol is not None:
                roots.append(symbol.diagonal(part[0]))
                continue
            value = exact(part)[0][0]
            roots.append(Root(value.ball(), 1, value))
            continue

        def make(part: list[int] = part) -> Poly:
            return monic(charpoly(exact(part)))

        if symbol is not None:
            sub = symbol.ball_part(part)
            shared = symbol.shared_roots(part)
            found = _deflated_roots(sub, shared, make) if shared else None
            if found is not None:
                roots.extend(found)
                continue
        else:
            ball = ball_block() if ball is None else ball
            sub = acb_mat([[ball[a, b] for b in part] for a in part])
        try:
            balls = isolated(sub.charpoly())
        except ValueError:
            roots.extend(_exact_roots(charpoly(exact(part))))
            continue
        roots.extend(Root(b, 1, None, make) for b in balls)
    merged = merge(roots)
    if sum(r.multiplicity for r in merged) != size:
        raise Undecided("the eigenvalue count of a block does not match its size")
    return merged


def isolated(poly: acb_poly) -> list[acb]:
    """Balls each holding exactly one root of every polynomial in the ball polynomial (Arb's validated isolation,
    refined towards the working precision); ValueError when the roots are not isolated (e.g. a multiple root)."""
    bits = int(ctx.prec)
    if poly.degree() == 1:
        c0, c1 = poly.coeffs()
        return [-c0 / c1]
    if poly.degree() == 2:
        # (-b +- s) / 2a with s enclosing a square root of b^2 - 4ac enclose the two roots of every quadratic in
        # the ball polynomial; when they are disjoint, each holds exactly one.
        c, b, a = poly.coeffs()
        root = (b * b - 4 * a * c).sqrt()
        pair = [(-b + root) / (2 * a), (-b - root) / (2 * a)]
        if all(x.is_finite() for x in pair) and not pair[0].overlaps(pair[1]):
            return pair
    return list(poly.roots(tol=arb(2) ** (-(bits - 16)), maxprec=2 * bits))


def _exact_roots(chi: Poly) -> list[Root]:
    out = []
    for factor, multiplicity in squarefree_factors(chi):
        if len(factor) == 2:
            value = ZERO - factor[0]
            out.append(Root(value.ball(), multiplicity, value))
            continue
        try:
            balls = isolated(ball_poly(factor))
        except ValueError:
            raise Undecided("the roots of a square-free factor are not isolated at this precision") from None
        out.extend(Root(b, multiplicity, None, None, factor) for b in balls)
    return out


def merge(roots: list[Root]) -> list[Root]:
    """Equal eigenvalues (decided exactly where balls overlap) merged, multiplicities added."""
    merged: list[Root] = []
    for root in roots:
        for k, seen in enumerate(merged):
            if seen.ball.overlaps(root.ball) and equal(seen, root):
                keep = seen if seen.in_field or not root.in_field else root
                merged[k] = keep.with_multiplicity(seen.multiplicity + root.multiplicity)
                break
        else:
            merged.append(root)
    for a in range(len(merged)):
        for b in range(a + 1, len(merged)):
            if merged[a].ball.overlaps(merged[b].ball):
                raise Undecided("two distinct eigenvalues of a block are not separated at this precision")
    return merged


# -- exact comparisons --------------------------------------------------------------------------------------------


def is_root(root: Root, q: Poly) -> bool:
    """Exactly: is the number a root of the exact polynomial q?"""
    if root.value is not None:
        return evaluate(q, root.value).is_zero()
    common = gcd_poly(root.poly(), q)
    if len(common) <= 1:
        return False
    if len(common) == len(root.poly()):
        return True
    try:
        balls = isolated(ball_poly(common)) if len(common) > 2 else [(ZERO - common[0]).ball()]
    except ValueError:
        raise Undecided("a common factor's roots are not isolated") from None
    if any(root.ball.contains(b) for b in balls):
        return True
    if all(not root.ball.overlaps(b) for b in balls):
        return False
    raise Undecided("a root of a common factor is not separated from the number's ball")


def equal(a: Root, b: Root) -> bool:
    """Exactly: a = b."""
    if not a.ball.overlaps(b.ball):
        return False
    if a.same_laurent(b):
        return True
    if a.value is not None and b.value is not None:
        return a.value == b.value
    if a.value is not None or b.value is not None:
        known, other = (a, b) if a.value is not None else (b, a)
        assert known.value is not None
        if not evaluate(other.poly(), known.value).is_zero():
            return False
        if other.ball.contains(known.value.ball()):
            return True
        raise Undecided("an exact value is not separated from an eigenvalue's ball")
    common = gcd_poly(a.poly(), b.poly())
    if len(common) <= 1:
        return False
    try:
        balls = isolated(ball_poly(common)) if len(common) > 2 else [(ZERO - common[0]).ball()]
    except ValueError:
        raise Undecided("a common factor's roots are not isolated") from None
    decided = True
    for r in balls:
        in_a, in_b = a.ball.contains(r), b.ball.contains(r)
        if in_a and in_b:
            return True
        out_a, out_b = not a.ball.overlaps(r), not b.ball.overlaps(r)
        if not (out_a or out_b or (in_a and out_b) or (in_b and out_a)):
            decided = False
    if decided:
        return False
    raise Undecided("equality of two algebraic eigenvalues is not decided at this precision")


def negated(root: Root) -> Root:
    """-root, with the same exact handle negated."""
    if root.value is not None:
        return Root(-root.ball, root.multiplicity, ZERO - root.value)
    flipped = monic([c if k % 2 == 0 else ZERO - c for k, c in enumerate(root.poly())])
    return Root(-root.ball, root.multiplicity, None, None, flipped)


def provably_real(root: Root, others: list[Root]) -> bool:
    """Whether a distinct eigenvalue of a block whose characteristic polynomial is real is real: its conjugate is an
    eigenvalue of the same multiplicity, so a disc symmetric about the real axis that holds it and meets no other
    eigenvalue's ball holds its conjugate too (False when its ball excludes the real axis; Undecided otherwise)."""
    if root.is_real_laurent():
        return True
    if root.value is not None:
        return root.value.is_real()
    if not root.ball.imag.contains(0):
        return False
    centre = acb(root.ball.real.mid())
    radius = arb(abs(root.ball - centre).abs_upper())
    disc = acb(arb(centre.real, radius), arb(0, radius))
    if all(not disc.overlaps(o.ball) for o in others if o is not root):
        return True
    raise Undecided("realness of an eigenvalue is not decided at this precision")


def modulus_is(root: Root, target: Root, others: list[Root]) -> bool:
    """Exactly: |root| = target for a real target >= 0 (raises Undecided where no exact route applies)."""
    if root.value is not None:
        norm = root.value * root.value.conjugate()
        if target.value is not None:
            return norm == target.value * target.value
        return is_root(target, [ZERO - norm, ZERO, ONE])
    if provably_real(root, others):
        return equal(root, target) or equal(negated(root), target)
    raise Undecided("the modulus of a non-real algebraic eigenvalue is compared only by balls")


def modulus_is_square(root: Root, target: Root, others: list[Root]) -> bool:
    """Exactly: |root| = target^2 for a real target > 0 (mu against lambda^2; raises Undecided otherwise)."""
    if root.value is not None:
        norm = root.value * root.value.conjugate()
        if target.value is not None:
            square = target.value * target.value
            return norm == square * square
        return is_root(target, [ZERO - norm, ZERO, ZERO, ZERO, ONE])
    if not provably_real(root, others):
        raise Undecided("the modulus of a non-real algebraic eigenvalue is compared only by balls")
    return any(_is_square_of(candidate, target) for candidate in (root, negated(root)))


def _is_square_of(root: Root, target: Root) -> bool:
    """Exactly: root = target^2 (root a real algebraic number, isolated by its ball among its polynomial's roots)."""
    square_ball = target.ball * target.ball
    if not square_ball.overlaps(root.ball):
        return False
    if target.value is not None:
        return equal(root, Root(square_ball, 1, target.value * target.value))
    f = root.poly()
    composed = trim([f[k // 2] if k % 2 == 0 else ZERO for k in range(2 * len(f) - 1)])
    if not is_root(target, composed):
        return False
    if root.ball.contains(square_ball):
        return True
    try:  # target^2 is a root of f: the one whose isolating ball alone meets the square's
        near = [b for b in isolated(ball_poly(f)) if b.overlaps(square_ball)]
    except ValueError:
        raise Undecided("the roots of an eigenvalue's polynomial are not isolated") from None
    if len(near) == 1 and root.ball.contains(near[0]):
        return True
    if len(near) == 1 and not root.ball.overlaps(near[0]):
        return False
    raise Undecided("a square is not separated from an eigenvalue's ball")


def exact_value(root: Root) -> Num | None:
    """The eigenvalue's value when it lies in the field (a linear exact polynomial), else None."""
    if root.value is not None:
        return root.value
    p = root.poly()
    if len(p) == 2:
        return ZERO - p[0] * p[1].inverse()
    return None
