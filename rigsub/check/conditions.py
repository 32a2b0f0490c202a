"""Reif's spectral conditions, mu and the curvature class, derived by the checker from its own spectrum of every
Fourier block (umlauf2000 Thm 3.1 and Lemma 3.2; umlauf2005 Thm 5.2; reif-schroeder2001 Thm 1-2).

In order, as the producer states them: 1 is a simple eigenvalue and every other eigenvalue has modulus < 1
(dominant); block 1 has one eigenvalue lambda of largest modulus (else real / double fail), real, positive and
simple in block 1 (so double in S, from blocks 1 and n-1, with geometric multiplicity 2); every other eigenvalue
of every block has modulus < lambda (gap in block 1, blocks elsewhere; an eigenvalue equal to lambda makes double
fail). Then mu is the largest modulus of the others, attained in mu_blocks, compared with lambda^2: flat, bounded
(equal, no Jordan block), divergent (greater, or equal with a Jordan block); p* = 2 ln lambda / (2 ln lambda -
ln mu) when mu > lambda^2.

Comparisons are decided by balls, and where balls cannot decide (ties) exactly (check.eigen); what neither
decides raises Undecided, and the check escalates precision.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from flint import acb, acb_mat, arb, fmpq

from rigsub.check.algebra import Matrix, matrix_poly, rank, rank_at_least, shifted
from rigsub.check.eigen import (
    Root,
    equal,
    exact_value,
    is_root,
    modulus_is,
    modulus_is_square,
    negated,
    provably_real,
)
from rigsub.check.numbers import ONE, ZERO
from rigsub.check.rotation import RotationBlocks
from rigsub.kernel.errors import Undecided
from rigsub.kernel.vocabulary import Curvature, SpectralCondition, Subdominance, Verdict

Located = tuple[int, Root]
"""An eigenvalue and its block."""


@dataclass(frozen=True)
class SpectralFacts:
    """What the checker derived: the verdict, the failing condition and its witnesses, or lambda, mu and the class."""

    verdict: Verdict
    condition: SpectralCondition | None = None
    witnesses: tuple[Located, ...] = ()
    unit: Located | None = None
    lam: Root | None = None
    lambda_blocks: tuple[int, ...] = ()
    mu: arb | None = None
    mu_blocks: tuple[int, ...] = ()
    attaining: tuple[Located, ...] = ()
    curvature: Curvature = Curvature.UNDECIDED
    p_star: arb | str | None = None
    mu_defective: bool | None = None
    subdominance: Subdominance | None = None


ONE_ROOT = Root(acb(1), 1, ONE)


def derive(roots: dict[int, list[Root]], blocks: RotationBlocks, exact_block: Callable[[int], Matrix]) -> SpectralFacts:
    """The spectral verdict from every block's distinct eigenvalues (``exact_block(j)`` gives block j exactly, for
    Jordan structure). A refutation carries every eigenvalue that shows its condition fails."""
    home, sub = blocks.unit_block, blocks.subdominant_block
    units = [r for r in roots[home] if r.ball.contains(1)]
    if len(units) != 1:
        raise Undecided("the eigenvalue 1 of block 0 is not isolated")
    unit = units[0]
    if unit.multiplicity > 1:
        return SpectralFacts(Verdict.REFUTED, SpectralCondition.DOMINANT, ((home, unit),))
    others = [(j, r) for j, rs in roots.items() for r in rs if r is not unit]
    outside = tuple((j, r) for j, r in others if _dominance_fails(r, roots[j], j))
    if outside:
        return SpectralFacts(Verdict.REFUTED, SpectralCondition.DOMINANT, outside, (home, unit))
    block1 = roots[sub]
    leaders = largest(block1, block1)
    if len(leaders) > 1:
        real = all(provably_real(r, block1) for r in leaders)
        condition = SpectralCondition.DOUBLE if real else SpectralCondition.REAL
        return SpectralFacts(Verdict.REFUTED, condition, tuple((sub, r) for r in leaders), (home, unit))
    lam = leaders[0]
    if not provably_real(lam, block1):
        return SpectralFacts(Verdict.REFUTED, SpectralCondition.REAL, ((sub, lam),), (home, unit))
    if not lam.ball.real > 0:
        if lam.ball.real < 0 or is_root(lam, [ZERO, ONE]):
            return SpectralFacts(Verdict.REFUTED, SpectralCondition.POSITIVE, ((sub, lam),), (home, unit))
        raise Undecided("the sign of lambda is not decided")
    if lam.multiplicity > 1:
        return SpectralFacts(Verdict.REFUTED, SpectralCondition.DOUBLE, ((sub, lam),), (home, unit), lam)
    rest = [(j, r) for j, r in others if r is not lam]
    above, same, tied = [], [], []
    lam_modulus = lam.ball.real
    for j, r in rest:
        modulus = abs(r.ball)
        if modulus < lam_modulus:
            continue
        if modulus > lam_modulus:
            above.append((j, r))
        elif not modulus_is(r, lam, roots[j]):
            raise Undecided(f"an eigenvalue of block {j} is not separated from lambda in modulus")
        elif equal(r, lam):
            same.append((j, r))
        else:
            tied.append((j, r))
    for condition, found in (
        (SpectralCondition.BLOCKS, above),
        (SpectralCondition.DOUBLE, same),
        (SpectralCondition.GAP, tied),
    ):
        if found:
            return SpectralFacts(Verdict.REFUTED, condition, ((sub, lam), *found), (home, unit), lam)
    return _curvature(rest, roots, blocks, lam, unit, exact_block)


def _dominance_fails(r: Root, block: list[Root], j: int) -> bool:
    """|r| >= 1, proved; Undecided when the balls and exact tests do not decide."""
    modulus = abs(r.ball)
    if modulus < 1:
        return False
    if modulus > 1:
        return True
    if modulus_is(r, ONE_ROOT, block):
        return True
    raise Undecided(f"an eigenvalue of block {j} is not separated from the unit circle")


def largest(candidates: list[Root], block: list[Root]) -> list[Root]:
    """The eigenvalues of one block that attain its largest modulus (exact ties; Undecided otherwise)."""
    return [r for _, r in _largest([(0, r) for r in candidates], {0: block})]


def _largest(candidates: list[Located], roots: dict[int, list[Root]]) -> list[Located]:
    order = sorted(candidates, key=lambda c: -float(abs(c[1].ball).mid()))
    top = [order[0]]
    for item in order[1:]:
        relation = _compare(item, top[0], roots)
        if relation > 0:
            top = [item]
        elif relation == 0:
            top.append(item)
    return top


def _compare(a: Located, b: Located, roots: dict[int, list[Root]]) -> int:
    """-1, 0, 1: |a| against |b|, exactly where the balls overlap."""
    ma, mb = abs(a[1].ball), abs(b[1].ball)
    if ma < mb:
        return -1
    if ma > mb:
        return 1
    ja, ra = a
    jb, rb = b
    if ja == jb and not ra.ball.imag.contains(0):
        mirror = ra.ball.conjugate()
        hits = [r for r in roots[ja] if r.ball.overlaps(mirror)]
        if len(hits) == 1 and hits[0] is rb:
            return 0
    if ra.value is not None and rb.value is not None:
        if ra.value * ra.value.conjugate() == rb.value * rb.value.conjugate():
            return 0
        raise Undecided("two eigenvalues of different moduli are not separated at this precision")
    if provably_real(rb, roots[jb]) and modulus_is(ra, _absolute(rb), roots[ja]):
        return 0
    raise Undecided("two eigenvalues' moduli are not separated at this precision")


def _is_zero(r: Root) -> bool:
    """Exactly: r = 0 (at once for a rational Laurent root; else as a root of z)."""
    if r.laurent is not None and all(e == 0 for e, _ in r.laurent):
        return sum((c for _, c in r.laurent), fmpq(0)) == 0
    return is_root(r, [ZERO, ONE])


def _absolute(r: Root) -> Root:
    """|r| for a real r whose sign its ball decides (or that is exactly zero)."""
    if r.ball.real > 0 or (r.value is not None and r.value.is_zero()):
        return r
    if r.ball.real < 0:
        return negated(r)
    raise Undecided("the sign of a real eigenvalue is not decided")


def _curvature(
    rest: list[Located],
    roots: dict[int, list[Root]],
    blocks: RotationBlocks,
    lam: Root,
    unit: Root,
    exact_block: Callable[[int], Matrix],
) -> SpectralFacts:
    nonzero = [(j, r) for j, r in rest if not (r.ball.contains(0) and _is_zero(r))]
    lam_blocks = blocks.orbit(blocks.subdominant_block)
    if not nonzero:
        return SpectralFacts(
            Verdict.CERTIFIED,
            unit=(blocks.unit_block, unit),
            lam=lam,
            lambda_blocks=lam_blocks,
            mu=arb(0),
            curvature=Curvature.FLAT,
            p_star="inf",
            mu_defective=False,
            subdominance=Subdominance.STRONG,
        )
    attaining = _largest(nonzero, roots)
    mu = abs(attaining[0][1].ball)
    for _, r in attaining[1:]:
        mu = mu.intersection(abs(r.ball))
    mu_blocks = tuple(sorted({b for j, _ in attaining for b in blocks.orbit(j)}))
    lam_ball = lam.ball.real
    square = lam_ball * lam_ball
    top_j, top = attaining[0]
    if mu < square:
        relation = -1
    elif mu > square:
        relation = 1
    elif modulus_is_square(top, lam, roots[top_j]):
        relation = 0
    else:
        raise Undecided("mu is not separated from lambda^2 at this precision")
    defective = _defective(attaining, exact_block, blocks.ball)
    if relation < 0:
        curvature = Curvature.FLAT
    elif relation > 0:
        curvature = Curvature.DIVERGENT
    else:
        curvature = {True: Curvature.DIVERGENT, False: Curvature.BOUNDED, None: Curvature.UNDECIDED}[defective]
    p_star: arb | str | None
    if relation > 0:
        two_log = 2 * lam_ball.log()
        p_star = two_log / (two_log - mu.log())
    else:
        p_star = None if curvature is Curvature.UNDECIDED else "inf"
    return SpectralFacts(
        Verdict.CERTIFIED,
        unit=(blocks.unit_block, unit),
        lam=lam,
        lambda_blocks=lam_blocks,
        mu=mu,
        mu_blocks=mu_blocks,
        attaining=tuple(attaining),
        curvature=curvature,
        p_star=p_star,
        mu_defective=defective,
        subdominance=Subdominance.STRONG,
    )


def _defective(
    attaining: list[Located], exact_block: Callable[[int], Matrix], ball_block: Callable[[int], acb_mat]
) -> bool | None:
    """Whether an eigenvalue of modulus mu has a Jordan block: simple ones have none; a multiple one x in the field
    has one when the geometric multiplicity size - rank(B - x) is below its multiplicity, the rank bounded below by
    balls first (``rank_at_least``: enough to prove a Jordan block) and else computed exactly; one of higher degree,
    a simple root of an exact square-free p, has none when rank p(B) = rank p(B)^2 (no root of p is defective); None
    when undecided."""
    undecided = False
    for j, r in attaining:
        if r.multiplicity == 1:
            continue
        value = exact_value(r)
        if value is not None:
            balls, x = ball_block(j), value.ball()
            size = balls.nrows()
            minus_x = acb_mat([[balls[a, b] - (x if a == b else 0) for b in range(size)] for a in range(size)])
            if size - rank_at_least(minus_x) < r.multiplicity:
                return True
            block = exact_block(j)
            if len(block) - rank(shifted(block, value)) < r.multiplicity:
                return True
            continue
        block = exact_block(j)
        image = matrix_poly(block, r.poly())
        if rank(image) != rank(matrix_poly(image, [ZERO, ZERO, ONE])):
            undecided = True
    return None if undecided else False
