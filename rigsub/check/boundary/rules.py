"""The checker's own subdivision rules at a boundary vertex and its exact subdivision matrix
(biermann-grundel-zorin2015 Fig. 2 for Loop, Fig. 5 for Catmull–Clark, the tension (5.2) for corners).

A new vertex of chart coordinates (X, Y) at level j+1 sits at (X/2, Y/2) of level j: an old vertex (both even), the
midpoint of an old edge, or (squares, both odd) the centre of an old face. Its rule is the regular one (Loop:
5/8 and 1/16 on the six neighbours, edges 3/8, 3/8, 1/8, 1/8; Catmull–Clark: 9/16, 3/32, 1/64, edges 3/8, 3/8 and
1/16 on four, faces 1/4 each), the cubic B-spline on boundary spokes (vertices 1/8, 3/4, 1/8, edges 1/2, 1/2),
and at the boundary vertex Fig. 2 / Fig. 5: vertex (1 - 2 alpha) p0 + alpha (p1_0 + p1_k); boundary edges
(1 - beta) p0 + beta p1; Loop's interior edges (1 - 2 delta - gamma) p0 + gamma p1_i + delta (p1_(i-1) + p1_(i+1));
Catmull–Clark's interior edges eps1 p0 + gamma p1_i + delta1 (p1_(i-1) + p1_(i+1)) + delta2 (f_(i-1) + f_i) and
faces eps2 p0 + eta2 (p1_i + p1_(i+1)) + eta1 f_i, eps1 and eps2 from affine invariance.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from flint import fmpq

from rigsub.check.algebra import Matrix
from rigsub.check.boundary.complex import CENTRE, Complex, Label
from rigsub.check.numbers import ONE, ZERO, Num
from rigsub.check.report import CheckFailure

Stencil = dict[Label, Num]


def _q(p: int, q: int = 1) -> Num:
    return Num.rational(fmpq(p, q))


@dataclass(frozen=True)
class BoundaryRules:
    """The exact parameters of the rules at one boundary vertex of valence k (k faces).

    Loop uses alpha, beta, gamma, delta; Catmull–Clark alpha, beta, gamma, delta1, delta2, eta1, eta2. ``tension``
    is s of (5.2) (None: no tension), applied to the centre and first ring (a corner rule: alpha = 0)."""

    triangular: bool
    k: int
    alpha: Num
    beta: Num
    gamma: Num
    delta1: Num
    delta2: Num = field(default_factory=lambda: ZERO)
    eta1: Num = field(default_factory=lambda: ZERO)
    eta2: Num = field(default_factory=lambda: ZERO)
    tension: Num | None = None

    @property
    def complex(self) -> Complex:
        """The complex R_k these rules act on."""
        return Complex(self.triangular, self.k)


class Refinement:
    """One subdivision step of R_k under ``rules``: the stencil of every new vertex in the old vertices."""

    def __init__(self, rules: BoundaryRules) -> None:
        self.rules = rules
        self.cx = rules.complex

    def stencil(self, label: Label) -> Stencil:
        """The rule of the new vertex ``label`` (level j+1) in the vertices of level j."""
        cx = self.cx
        if label == CENTRE:
            return self._vertex(CENTRE)
        s = cx.home(label)
        x, y = cx.chart(label, s)
        if x % 2 == 0 and y % 2 == 0:
            old = cx.label(s, x // 2, y // 2)
            assert old is not None
            return self._vertex(old)
        if cx.triangular or x % 2 == 0 or y % 2 == 0:
            if x % 2 and y % 2:  # triangles: the edge along (1, -1)
                a, b = (s, (x - 1) // 2, (y + 1) // 2), (s, (x + 1) // 2, (y - 1) // 2)
            elif x % 2:
                a, b = (s, (x - 1) // 2, y // 2), (s, (x + 1) // 2, y // 2)
            else:
                a, b = (s, x // 2, (y - 1) // 2), (s, x // 2, (y + 1) // 2)
            return self._edge(s, (a[1], a[2]), (b[1], b[2]))
        return self._face(s, (x - 1) // 2, (y - 1) // 2)

    # -- vertices ---------------------------------------------------------------------------------------------------
    def _vertex(self, v: Label) -> Stencil:
        cx, r = self.cx, self.rules
        k = cx.k
        if v == CENTRE:
            return _combine([(CENTRE, ONE - r.alpha - r.alpha), ((0, 1, 0), r.alpha), ((k, 1, 0), r.alpha)])
        if cx.on_boundary(v):
            spoke, d = v[0], v[1]
            inner = CENTRE if d == 1 else (spoke, d - 1, 0)
            return _combine([(inner, _q(1, 8)), (v, _q(3, 4)), ((spoke, d + 1, 0), _q(1, 8))])
        ring = self._ring(v)
        if cx.triangular:
            return _combine([(v, _q(5, 8))] + [(n, _q(1, 16)) for n in ring])
        s = cx.home(v)
        x, y = cx.chart(v, s)
        diagonals = [self._at(s, x + dx, y + dy) for dx, dy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
        return _combine([(v, _q(9, 16))] + [(n, _q(3, 32)) for n in ring] + [(n, _q(1, 64)) for n in diagonals])

    def _ring(self, v: Label) -> list[Label]:
        ring = self.cx.neighbours(v)
        if any(n is None for n in ring):
            raise CheckFailure(f"the interior vertex {v} has a neighbour outside R_{self.cx.k}")
        return [n for n in ring if n is not None]

    def _at(self, s: int, x: int, y: int) -> Label:
        found = self.cx.label(s, x, y)
        if found is None:
            raise CheckFailure(f"the stencil point ({x}, {y}) of chart {s} lies outside R_{self.cx.k}")
        return found

    # -- edges --------------------------------------------------------------------------------------------------------
    def _edge(self, s: int, a: tuple[int, int], b: tuple[int, int]) -> Stencil:
        cx, r = self.cx, self.rules
        la, lb = self._at(s, *a), self._at(s, *b)
        boundary = cx.on_boundary(la) and cx.on_boundary(lb) and _same_spoke(la, lb, cx.k)
        if CENTRE in (la, lb):
            p = lb if la == CENTRE else la
            if boundary:
                return _combine([(CENTRE, ONE - r.beta), (p, r.beta)])
            i = p[0]
            before, after = (i - 1, 1, 0), (i + 1, 1, 0)
            if cx.triangular:
                weight = ONE - r.delta1 - r.delta1 - r.gamma
                return _combine([(CENTRE, weight), (p, r.gamma), (before, r.delta1), (after, r.delta1)])
            eps1 = ONE - r.gamma - r.delta1 - r.delta1 - r.delta2 - r.delta2
            faces = [(i - 1, 1, 1), (i, 1, 1)]
            return _combine(
                [(CENTRE, eps1), (p, r.gamma), (before, r.delta1), (after, r.delta1)] + [(f, r.delta2) for f in faces]
            )
        if boundary:
            return _combine([(la, _q(1, 2)), (lb, _q(1, 2))])
        dx, dy = b[0] - a[0], b[1] - a[1]
        if cx.triangular:
            # the two vertices opposite the edge a -> a + (dx, dy)
            opposite = {(1, 0): ((0, 1), (1, -1)), (0, 1): ((1, 0), (-1, 1)), (1, -1): ((1, 0), (0, -1))}[(dx, dy)]
            far = [self._at(s, a[0] + ox, a[1] + oy) for ox, oy in opposite]
            return _combine([(la, _q(3, 8)), (lb, _q(3, 8))] + [(f, _q(1, 8)) for f in far])
        nx, ny = -dy, dx  # the normal direction: the edge's two faces lie at +-(nx, ny)
        far = [self._at(s, p[0] + e * nx, p[1] + e * ny) for e in (1, -1) for p in (a, b)]
        return _combine([(la, _q(3, 8)), (lb, _q(3, 8))] + [(f, _q(1, 16)) for f in far])

    # -- faces (squares) --------------------------------------------------------------------------------------------
    def _face(self, s: int, x: int, y: int) -> Stencil:
        r = self.rules
        corners = [self._at(s, x + dx, y + dy) for dx, dy in ((0, 0), (1, 0), (1, 1), (0, 1))]
        if corners[0] == CENTRE:
            eps2 = ONE - r.eta2 - r.eta2 - r.eta1
            return _combine([(CENTRE, eps2), (corners[1], r.eta2), (corners[3], r.eta2), (corners[2], r.eta1)])
        return _combine([(c, _q(1, 4)) for c in corners])


def _same_spoke(a: Label, b: Label, k: int) -> bool:
    spokes = {0, k} if a == CENTRE else {a[0]}
    spokes &= {0, k} if b == CENTRE else {b[0]}
    return bool(spokes)


def _combine(terms: list[tuple[Label, Num]]) -> Stencil:
    out: Stencil = {}
    for label, w in terms:
        out[label] = out[label] + w if label in out else w
    return {label: w for label, w in out.items() if not w.is_zero()}


def neighbourhood(rules: BoundaryRules) -> list[Label]:
    """The vertices of the 2-neighbourhood N_2 of the boundary vertex (3k + 3 on triangles, 6k + 3 on squares): S
    acts on them (biermann-grundel-zorin2015 §5, Fig. 3 and Fig. 6)."""
    return rules.complex.ring(2)


def subdivision_matrix(rules: BoundaryRules) -> tuple[list[Label], Matrix]:
    """The labels of N_2 and the exact subdivision matrix S on them (rows: new vertices), with the tension (5.2)
    applied when the rules state one. CheckFailure when a rule reaches beyond N_2 or is not affine."""
    labels = neighbourhood(rules)
    index = {label: i for i, label in enumerate(labels)}
    step = Refinement(rules)
    rows: Matrix = []
    for label in labels:
        row = [ZERO] * len(labels)
        total = ZERO
        for old, w in step.stencil(label).items():
            if old not in index:
                raise CheckFailure(f"the rule of {label} reaches {old}, outside the 2-neighbourhood")
            row[index[old]] = row[index[old]] + w
            total = total + w
        if total != ONE:
            raise CheckFailure(f"the rule of {label} is not affine: its weights sum to {total}")
        rows.append(row)
    if rules.tension is not None:
        rows = _tensioned(rules, labels, rows)
    return labels, rows


def _tensioned(rules: BoundaryRules, labels: list[Label], rows: Matrix) -> Matrix:
    """T S with T = diag(M, I) of (5.2) on the centre and the first ring: M = (1 - s) I + s (x0 l0 + x_b l + x_b' l')
    with l0 = e_p0, l = e_(p1_0) - e_p0, l' = e_(p1_k) - e_p0 and x_b, x_b' the eigenvectors of beta on the first
    ring (x_b = 1 at p1_0 and 0 at p1_k, x_b' the reverse; solved exactly). Requires alpha = 0."""
    s = rules.tension
    assert s is not None
    if not rules.alpha.is_zero():
        raise CheckFailure("scheme.definition: the tension (5.2) is defined for corner rules (alpha = 0) only")
    cx = rules.complex
    first = [i for i, label in enumerate(labels) if cx.norm(label) <= 1]
    c, p10, p1k = labels.index(CENTRE), labels.index((0, 1, 0)), labels.index((cx.k, 1, 0))
    x_b = _beta_vector(rules.beta, rows, first, (c, p10, p1k), p10)
    x_b2 = _beta_vector(rules.beta, rows, first, (c, p10, p1k), p1k)
    one_minus = ONE - s
    m = {}
    for i in first:
        for j in first:
            value = one_minus if i == j else ZERO
            projector = ONE if j == c else ZERO  # x0 = (1, ..., 1) times l0 = e_c
            projector = projector + x_b[i] * _left(j, p10, c) + x_b2[i] * _left(j, p1k, c)
            m[(i, j)] = value + s * projector
    out = [list(r) for r in rows]
    for i in first:
        out[i] = [_dot([m[(i, j)] for j in first], [rows[j][col] for j in first]) for col in range(len(labels))]
    return out


def _left(j: int, p: int, c: int) -> Num:
    return ONE if j == p else (ZERO - ONE if j == c else ZERO)


def _dot(a: list[Num], b: list[Num]) -> Num:
    total = ZERO
    for x, y in zip(a, b, strict=True):
        if not x.is_zero() and not y.is_zero():
            total = total + x * y
    return total


def _beta_vector(beta: Num, rows: Matrix, first: list[int], fixed: tuple[int, int, int], one: int) -> dict[int, Num]:
    """The eigenvector of beta of S on the centre and first ring that is 0 at the centre, 1 at ``one`` and 0 at the
    other boundary neighbour: the remaining entries solve (B_rr - beta I) x_r = -B_r,one exactly."""
    rest = [i for i in first if i not in fixed]
    system = [[rows[i][j] - (beta if i == j else ZERO) for j in rest] + [ZERO - rows[i][one]] for i in rest]
    solution = solve(system)
    if solution is None:
        raise CheckFailure(
            "scheme.definition: beta is an eigenvalue of the first ring's interior block, so the eigenvectors of (5.2) "
            "and the tension are not defined"
        )
    x = {i: ZERO for i in first}
    x[one] = ONE
    x.update(zip(rest, solution, strict=True))
    return x


def solve(augmented: Matrix) -> list[Num] | None:
    """The unique solution of the square system [A | b] (Gaussian elimination in Q(zeta_N)); None when A is
    singular."""
    rows = [list(r) for r in augmented]
    n = len(rows)
    for col in range(n):
        pivot = next((i for i in range(col, n) if not rows[i][col].is_zero()), None)
        if pivot is None:
            return None
        rows[col], rows[pivot] = rows[pivot], rows[col]
        inverse = rows[col][col].inverse()
        rows[col] = [a * inverse for a in rows[col]]
        for i in range(n):
            if i != col and not rows[i][col].is_zero():
                factor = rows[i][col]
                rows[i] = [a - factor * b for a, b in zip(rows[i], rows[col], strict=True)]
    return [rows[i][n] for i in range(n)]
