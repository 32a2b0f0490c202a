"""The boundary checker's own mathematics against biermann-grundel-zorin2015 (BGZ): the spectrum of S in closed form
(§5.1 Loop, §5.2 Catmull–Clark's blocks B(i)), Table 1's eigenvectors, the reflection split, the tension (5.2), the
mirror extension behind the boundary pieces, and the dominant-pair decisions of the paper's rules and of rules that
must fail. References are evaluated with mpmath at 60 digits, never with the checker's code."""

from __future__ import annotations

import mpmath
import pytest
from flint import arb, ctx, fmpq

from rigsub.check.boundary.charmap import MapPieces, exact_eigenvector, regular_pieces, ring_cells
from rigsub.check.boundary.complex import CENTRE, Complex
from rigsub.check.boundary.reflection import split
from rigsub.check.boundary.rules import BoundaryRules, Refinement, subdivision_matrix
from rigsub.check.boundary.spectrum import ANTISYMMETRIC, SYMMETRIC, BoundarySpectrum
from rigsub.check.numbers import Num

mpmath.mp.dps = 60


def q(p: int, d: int = 1) -> Num:
    return Num.rational(fmpq(p, d))


def cos_pi(p: int, d: int) -> Num:
    """cos(p pi / d) exactly in Q(zeta_2d)."""
    z = Num.zeta(2 * d, p)
    return (z + z.conjugate()) * q(1, 2)


def loop(k: int, alpha: Num, beta: Num, gamma: Num, delta: Num, tension: Num | None = None) -> BoundaryRules:
    return BoundaryRules(True, k, alpha, beta, gamma, delta, tension=tension)


def catmull_clark(k: int, gamma: Num, alpha: Num | None = None) -> BoundaryRules:
    return BoundaryRules(
        False, k, q(1, 8) if alpha is None else alpha, q(1, 2), gamma, q(1, 16), q(1, 16), q(1, 4), q(1, 4)
    )


def spectrum(rules: BoundaryRules) -> BoundarySpectrum:
    ctx.prec = 128
    labels, rows = subdivision_matrix(rules)
    parts = split(rules.complex, labels, rows)
    return BoundarySpectrum(parts.s_sym, parts.s_anti)


def eigenvalue_list(sp: BoundarySpectrum) -> list[float]:
    out = []
    for e in sp.all():
        out += [float(e.root.ball.real.mid())] * e.multiplicity
    return sorted(out)


@pytest.mark.parametrize("k", [2, 3, 4, 5, 7, 10, 16])
def test_loop_spectrum_is_the_closed_form_of_section_5_1(k: int) -> None:
    """BGZ §5.1: 1, beta, beta - 2 alpha, 1/8 (k times), 1/16 (k - 1 times) and 2 delta cos(j pi/k) + gamma, with the
    two boundary vertices of ring 2 at 1/8 (their B-spline vertex rule); Hoppe's weights for variety."""
    alpha, beta, gamma, delta = (mpmath.mpf(p) / 8 for p in (1, 5, 3, 1))
    sp = spectrum(loop(k, q(1, 8), q(5, 8), q(3, 8), q(1, 8)))
    pi = mpmath.pi
    expected = [1, beta, beta - 2 * alpha] + [mpmath.mpf(1) / 8] * (k + 2) + [mpmath.mpf(1) / 16] * (k - 1)
    reference = sorted(
        [float(x) for x in expected] + [float(2 * delta * mpmath.cos(j * pi / k) + gamma) for j in range(1, k)]
    )
    assert eigenvalue_list(sp) == pytest.approx(reference, abs=1e-12)
    assert sum(len(m) for m in sp.matrices.values()) == 3 * k + 3


@pytest.mark.parametrize("k", [1, 2, 3, 6, 11, 20, 40])
def test_prop_5_1_has_the_exact_double_eigenvalue_one_half_in_both_parts(k: int) -> None:
    """BGZ Prop. 5.1: gamma = 1/2 - cos(theta_k)/4 makes lambda_1 = beta = 1/2 exactly (k >= 2), one eigenvector in
    each reflection part; k = 1: the pair is 1/2 > 1/4."""
    sp = spectrum(loop(k, q(1, 8), q(1, 2), q(1, 2) - cos_pi(1, k) * q(1, 4), q(1, 8)))
    pair = sp.pair()
    assert pair.verdict == "certified"
    assert pair.a is not None and pair.c is not None
    assert pair.a.part == ANTISYMMETRIC  # the eigenvector of beta: (0, 1, -1) on the centre and the boundary ring
    if k == 1:
        assert (pair.kind, pair.a.root.value, pair.c.root.value) == ("distinct", q(1, 2), q(1, 4))
        return
    assert pair.kind == "equal" and pair.c.part == SYMMETRIC
    assert pair.a.root.value == q(1, 2) and pair.c.root.value == q(1, 2)
    largest = max(pair.others, key=lambda e: float(abs(e.root.ball).mid())).root.ball
    pi = mpmath.pi
    second = max(mpmath.mpf(1) / 4, mpmath.cos(2 * pi / k) / 4 + mpmath.mpf(1) / 2 - mpmath.cos(pi / k) / 4)
    reference = arb(mpmath.nstr(second, 50)) + arb(0, fmpq(1, 10**45))
    assert largest.real.overlaps(reference) and float(largest.real.rad()) < 1e-20


@pytest.mark.parametrize("k", [2, 3, 5, 8])
def test_catmull_clark_blocks_b_i_are_in_the_spectrum(k: int) -> None:
    """BGZ §5.2: the eigenvalues of B(i) = [[gamma + 2 delta1 cos(i pi/k), delta2 (1 + cos(i pi/k))], [2 eta2, eta1]],
    i = 1..k-1, besides 1, beta, beta - 2 alpha, are eigenvalues of S (defaults, gamma = 3/8 - cos(pi/k)/4)."""
    sp = spectrum(catmull_clark(k, q(3, 8) - cos_pi(1, k) * q(1, 4)))
    values = eigenvalue_list(sp)
    pi = mpmath.pi
    gamma = mpmath.mpf(3) / 8 - mpmath.cos(pi / k) / 4
    expected = [1.0, 0.5, 0.25]
    for i in range(1, k):
        c = mpmath.cos(i * pi / k)
        block = mpmath.matrix([[gamma + c / 8, (1 + c) / 16], [mpmath.mpf(1) / 2, mpmath.mpf(1) / 4]])
        expected += [float(mpmath.re(x)) for x in mpmath.eig(block)[0]]
    for value in expected:
        assert min(abs(value - v) for v in values) < 1e-25
    assert sum(len(m) for m in sp.matrices.values()) == 6 * k + 3


def test_tension_scales_every_eigenvalue_but_1_and_beta() -> None:
    """BGZ (5.2): with the tension s the first ring's eigenvalues other than 1 and beta are scaled by 1 - s (a
    concave corner theta = 3 pi/2 at k = 4, the per-face gamma = 1/2 - cos(3 pi/8)/4)."""
    gamma = q(1, 2) - cos_pi(3, 8) * q(1, 4)
    plain = eigenvalue_list(spectrum(loop(4, q(0), q(1, 2), gamma, q(1, 8))))
    tensed = eigenvalue_list(spectrum(loop(4, q(0), q(1, 2), gamma, q(1, 8), tension=q(1, 2))))
    pi = mpmath.pi
    first_ring = [float(mpmath.cos(j * pi / 4) / 4 + mpmath.mpf(1) / 2 - mpmath.cos(3 * pi / 8) / 4) for j in (1, 2, 3)]
    for value in first_ring:
        assert min(abs(value - v) for v in plain) < 1e-25
        assert min(abs(value / 2 - v) for v in tensed) < 1e-25
    assert tensed.count(1.0) == 1 and tensed.count(0.5) == 2


def test_corner_eigenvectors_are_table_1s_sines() -> None:
    """BGZ Table 1 (-2 < r < 2): the eigenvectors of beta on the first ring of a corner (alpha = 0) are sin(i phi) and
    sin((k - i) phi) with r = (gamma - beta)/delta = -2 cos(phi); here phi = theta/k, theta = pi/2, k = 5."""
    k = 5
    rules = loop(k, q(0), q(1, 2), q(1, 2) - cos_pi(1, 10) * q(1, 4), q(1, 8))
    labels, rows = subdivision_matrix(rules)
    parts = split(rules.complex, labels, rows)
    phi = mpmath.pi / 10
    for part, matrix, sign in ((parts.symmetric, parts.s_sym, 1), (parts.antisymmetric, parts.s_anti, -1)):
        vector = dict(zip(part, exact_eigenvector(matrix, part, q(1, 2), (0, 1, 0)), strict=True))
        for i in range(1, k):  # spoke i's first-ring point, reflected into the part's representative
            label = (i, 1, 0) if (i, 1, 0) in vector else (k - i, 1, 0)
            mirrored = -1 if label != (i, 1, 0) and sign < 0 else 1
            expected = (mpmath.sin((k - i) * phi) + sign * mpmath.sin(i * phi)) / (mpmath.sin(k * phi))
            assert float(vector[label].ball().real.mid()) * mirrored == pytest.approx(float(expected), abs=1e-25)


# -- the decisions: the paper's rules and the negative controls --------------------------------------------------


def decision(rules: BoundaryRules) -> tuple[str, str | None, str | None]:
    pair = spectrum(rules).pair()
    return pair.verdict, pair.condition, pair.kind


def test_decisions_of_the_paper_and_of_the_negative_controls() -> None:
    half, eighth = q(1, 2), q(1, 8)
    # Prop. 5.2: convex and (with the tension) concave corners have the exact double eigenvalue 1/2
    assert decision(loop(4, q(0), half, half - cos_pi(1, 8) * q(1, 4), eighth)) == ("certified", None, "equal")
    concave = half - cos_pi(3, 8) * q(1, 4)
    assert decision(loop(4, q(0), half, concave, eighth, tension=half)) == ("certified", None, "equal")
    # s = 0 concave corner: lambda_1 = 1/2 + cos(pi/4)/4 - cos(3 pi/8)/4 > 1/2 and 1/2 twice below it: a tie
    assert decision(loop(4, q(0), half, concave, eighth))[:2] == ("refuted", "tie")
    # section 5.1, k = 2, gamma = 1/4: 1/4 = beta - 2 alpha = lambda_1 exactly, a tie below lambda_a = 1/2
    assert decision(loop(2, eighth, half, q(1, 4), eighth))[:2] == ("refuted", "tie")
    # beta an eigenvalue of A11 at a corner: a Jordan block of beta (gamma = 1/2 at k = 4: lambda_2 = 1/2)
    verdict, condition, _ = decision(loop(4, q(0), half, half, eighth))
    assert condition == "jordan" and verdict != "certified"
    # Catmull-Clark at k = 1 (defaults): lambda_c = 1/4 carries a Jordan block
    assert decision(catmull_clark(1, q(3, 8) - cos_pi(1, 1) * q(1, 4)))[:2] == ("inconclusive", "jordan")
    # unit: a rule whose centre is not affine-invariant never gets here (rows sum to 1); beta = 1 makes 1 double
    assert decision(loop(3, eighth, q(1), q(3, 8), eighth))[:2] == ("refuted", "unit")


# -- the mirror extension of the boundary pieces ------------------------------------------------------------------


def _regular_rule(cx: Complex, sector: int, x: int, y: int) -> dict[tuple[int, int], fmpq]:
    """The regular Loop / Catmull-Clark rule of the new point (x, y) of a plane chart, in old chart points."""
    h = (x // 2, y // 2)
    if x % 2 == 0 and y % 2 == 0:
        if cx.triangular:
            ring = [(1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1)]
            out = {h: fmpq(5, 8)}
            out.update({(h[0] + a, h[1] + b): fmpq(1, 16) for a, b in ring})
            return out
        out = {h: fmpq(9, 16)}
        out.update({(h[0] + a, h[1] + b): fmpq(3, 32) for a, b in [(1, 0), (0, 1), (-1, 0), (0, -1)]})
        out.update({(h[0] + a, h[1] + b): fmpq(1, 64) for a, b in [(1, 1), (-1, 1), (-1, -1), (1, -1)]})
        return out
    if cx.triangular:
        if x % 2 and y % 2:
            a, b = ((x - 1) // 2, (y + 1) // 2), ((x + 1) // 2, (y - 1) // 2)
            far = [(a[0] + 1, a[1]), (a[0], a[1] - 1)]
        elif x % 2:
            a, b = ((x - 1) // 2, y // 2), ((x + 1) // 2, y // 2)
            far = [(a[0], a[1] + 1), (a[0] + 1, a[1] - 1)]
        else:
            a, b = (x // 2, (y - 1) // 2), (x // 2, (y + 1) // 2)
            far = [(a[0] + 1, a[1]), (a[0] - 1, a[1] + 1)]
        return {a: fmpq(3, 8), b: fmpq(3, 8), far[0]: fmpq(1, 8), far[1]: fmpq(1, 8)}
    if x % 2 and y % 2:
        return {((x + dx) // 2, (y + dy) // 2): fmpq(1, 4) for dx in (-1, 1) for dy in (-1, 1)}
    if x % 2:
        a, b = ((x - 1) // 2, y // 2), ((x + 1) // 2, y // 2)
        return {a: fmpq(3, 8), b: fmpq(3, 8)} | {(p[0], p[1] + e): fmpq(1, 16) for p in (a, b) for e in (1, -1)}
    a, b = (x // 2, (y - 1) // 2), (x // 2, (y + 1) // 2)
    return {a: fmpq(3, 8), b: fmpq(3, 8)} | {(p[0] + e, p[1]): fmpq(1, 16) for p in (a, b) for e in (1, -1)}


@pytest.mark.parametrize("triangular", [True, False])
@pytest.mark.parametrize("k", [1, 2, 6])
def test_mirror_extension_reproduces_the_boundary_rules_and_its_own_ghosts(triangular: bool, k: int) -> None:
    """The lemma behind the boundary pieces (check.boundary.charmap): on the net extended beyond spoke 0 by its
    ghosts, the regular rules give the true new points next to the boundary (B-spline rules on the spoke) and new
    ghosts that are again the ghost formula of the new points — exactly, for every new point of norm >= 3 (the
    templates of the ring's descendants), so by induction the regular pieces are the limit on the boundary cells."""
    rules = loop(k, q(1, 8), q(1, 2), q(3, 8), q(1, 8)) if triangular else catmull_clark(k, q(3, 8))
    cx = rules.complex
    step = Refinement(rules)
    pieces = MapPieces(cx, {}, {})

    def extended(x: int, y: int) -> dict[object, fmpq]:
        out: dict[object, fmpq] = {}
        for (px, py), w in _regular_rule(cx, 0, x, y).items():
            for label, v in pieces.weights(0, px, py).items():
                out[label] = out.get(label, fmpq(0)) + w * v
        return {label: w for label, w in out.items() if w != 0}

    def true_rule(label: object) -> dict[object, fmpq]:
        return {old: w.as_rational() for old, w in step.stencil(label).items()}  # type: ignore[arg-type,misc]

    for x in range(3, 12):
        for y in (0, 1, 2):
            label = cx.label(0, x, y)
            assert label is not None
            assert extended(x, y) == true_rule(label), (x, y)
        # the new ghost (x, -1): the regular rule on the extended net equals the ghost formula of the new points
        ghost: dict[object, fmpq] = {}
        for label, w in pieces.weights(0, x, -1).items():
            for old, v in true_rule(label).items():
                ghost[old] = ghost.get(old, fmpq(0)) + w * v
        assert extended(x, -1) == {lab: w for lab, w in ghost.items() if w != 0}, x


@pytest.mark.parametrize("triangular", [True, False])
def test_ring_cells_cover_the_fundamental_sectors(triangular: bool) -> None:
    """12 cells per sector (Fig. 4c: 'the 12 triangles in each sector'; squares likewise), the middle sector of odd k
    halved; the regular pieces exist for every cell shape (refinement relation proved by check.pieces)."""
    assert len(ring_cells(triangular, 4, 0)) == 12
    assert len(ring_cells(triangular, 5, 2)) < 12
    assert regular_pieces(triangular).basis(tuple((6 * a, 6 * b) for a, b in ring_cells(triangular, 4, 1)[0]))
    assert Complex(triangular, 3).reflect(CENTRE) == CENTRE
