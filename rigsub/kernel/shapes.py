"""The rule that turns proved facts about mu into umlauf2005's shape claims (§5-6): Constraint 6.2, the necessary
condition for C2 and what shapes Thm 5.6 allows.

Written once and used by the producer (to state the claims) and by the checker (to derive them from the facts it
proved itself), like rigsub.kernel.outcome. The facts: the valence n; for each analysed Fourier block b = 0..n/2 the
algebraic multiplicity of the eigenvalue mu itself (the positive real subsubdominant eigenvalue) in block b; the
blocks that hold an eigenvalue of modulus mu other than mu; whether mu = lambda^2 (Constraint 6.1, exactly);
whether mu has a Jordan block.

The blocks of the quadratic eigenfunctions sigma_1^2, sigma_1 sigma_2, sigma_2^2 (the squares of the
characteristic map's components, of rotation modes 0, 2 and -2; umlauf2005 Remark 4.6) are the multiset
{0, 2, n - 2} taken mod n: at n = 4 block 2 twice (it is block n - 2), at n = 3 blocks 2 and 1 (= n - 1 and n - 2).

Constraint 6.2: "mu is a simple eigenvalue of S^_0, S^_2 and S^_(n-2) and of no other S^_i, i in {3..n-3} and
{1, n-1}": mu has exactly the multiplicities of that multiset (at n = 4 twice in block 2, once in block 0), without a
Jordan block. At n = 3 it cannot hold: blocks 2 and n - 2 are blocks n - 1 and 1, which it excludes. So read,
Catmull-Clark satisfies it only at n = 4 and Loop only at n = 6 (Karciauskas et al., quoted in umlauf2005 §5).

The necessary condition for C2 (Thm 5.3, Remark 5.4): mu = lambda^2 and every eigenfunction of mu lies in the span
of sigma_1^2, sigma_1 sigma_2, sigma_2^2, so mu is an eigenvalue only of blocks 0, 2, n - 2 (mod n; at n = 3 the
blocks 0, 1, 2), at most with the multiset's multiplicities, without a Jordan block, and no other eigenvalue has
modulus mu.

Thm 5.6 for data that excite mu: mu not an eigenvalue of block 0 -- no such point is convex; mu an eigenvalue of
block 0 only -- every such point is convex (umlauf2005 writes blocks 2..n-2; blocks 1 and n-1 are counted too here,
since a mode +-1 eigenfunction of mu changes sign around the point like those of 2..n-2, and at n = 3 they are the
blocks of the quadratic modes); convex points and saddles need the triple of Constraint 6.2 (umlauf2005 §5: "a
subdivision algorithm designed to generate high-quality surfaces should have a triple subsubdominant eigenvalue
corresponding to S^_0, S^_2 and S^_(n-2)"); otherwise neither is guaranteed.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass

from rigsub.kernel.listing import listing
from rigsub.kernel.vocabulary import Shapes


def quadratic_blocks(n: int) -> dict[int, int]:
    """Analysed block b (0..n/2) -> how often b is among the blocks 0, 2, n - 2 (mod n) of the quadratic modes. Block
    n - b has the conjugate spectrum of b, so mu (real) has the same multiplicity there: n = 3 gives {0: 1, 1: 1}
    (modes 0, 2 = n - 1, 1 = n - 2), n = 4 {0: 1, 2: 2}, n >= 5 {0: 1, 2: 1}."""
    out: dict[int, int] = {}
    for mode in (0, 2 % n, (n - 2) % n):
        if 2 * mode <= n:
            out[mode] = out.get(mode, 0) + 1
    return out


@dataclass(frozen=True)
class ShapeClaims:
    """Constraint 6.2, the necessary condition for C2, and the shapes of Thm 5.6, each with the reason."""

    constraint_6_2: bool
    c2_necessary: bool
    shapes: Shapes
    why_6_2: str
    why_c2: str
    why_shapes: str


def shape_claims(
    n: int, multiplicities: Mapping[int, int], others: Collection[int], square: bool, defective: bool
) -> ShapeClaims:
    """The claims from the proved facts (the module docstring); ``multiplicities`` lists the analysed blocks where
    mu itself has multiplicity > 0 (empty when every other eigenvalue is 0)."""
    wanted = quadratic_blocks(n)
    held = {b: m for b, m in multiplicities.items() if m > 0}
    held_text = listing((f"{b}: {m}" for b, m in sorted(held.items())), "none")
    wanted_text = listing(f"{b}: {m}" for b, m in sorted(wanted.items()))
    if not held:
        why = "every eigenvalue other than 1 and lambda is 0: there is no subsubdominant eigenvalue mu"
        return ShapeClaims(False, False, Shapes.NOT_APPLICABLE, why, why, why)
    if others:
        blocks = listing(sorted(others))
        why = f"block(s) {blocks} hold an eigenvalue of modulus mu other than mu (Assumption 5.1 fails)"
        return ShapeClaims(False, False, Shapes.NOT_APPLICABLE, why, why, why)
    exact = held == wanted and n > 3
    if n == 3:
        why_6_2 = "at n = 3 blocks 2 and n-2 are blocks n-1 and 1, which Constraint 6.2 excludes: it cannot hold"
    elif exact and not defective:
        why_6_2 = f"mu has multiplicities {{{held_text}}} in blocks 0..n/2, those of the quadratic modes 0, 2, n-2"
    elif exact:
        why_6_2 = "mu has the multiplicities of blocks 0, 2, n-2, with a Jordan block"
    else:
        why_6_2 = f"mu has multiplicities {{{held_text}}} in blocks 0..n/2, not {{{wanted_text}}} (blocks 0, 2, n-2)"
    within = all(m <= wanted.get(b, 0) for b, m in held.items())
    c2 = square and within and not defective
    if c2:
        why_c2 = "mu = lambda^2 and mu is an eigenvalue only of blocks 0, 2, n-2, semisimple (Thm 5.3, Remark 5.4)"
    elif not square:
        why_c2 = "mu != lambda^2 (Thm 5.3)"
    elif not within:
        outside = listing(b for b, m in sorted(held.items()) if m > wanted.get(b, 0))
        why_c2 = f"mu is an eigenvalue of block(s) {outside} beyond blocks 0, 2, n-2 (Remark 5.4)"
    else:
        why_c2 = f"mu has a Jordan block (Thm 5.3 needs {len(held)} eigenfunctions)"
    if 0 not in held:
        shapes, why_shapes = Shapes.NOT_CONVEX, "mu is not an eigenvalue of block 0: no convex point (Thm 5.6.1)"
    elif set(held) == {0}:
        shapes, why_shapes = Shapes.CONVEX_ONLY, "mu is an eigenvalue of block 0 only: convex points only (Thm 5.6.2)"
    elif exact:
        shapes = Shapes.CONVEX_AND_SADDLE
        why_shapes = "mu is the triple eigenvalue of blocks 0, 2, n-2: convex points and saddles (Thm 5.6)"
    else:
        shapes = Shapes.UNGUARANTEED
        rest = listing(b for b in sorted(held) if b != 0)
        why_shapes = (
            f"mu is an eigenvalue of blocks 0 and {rest}, not the triple of 0, 2, n-2: Thm 5.6 guarantees neither"
        )
    return ShapeClaims(exact and not defective, c2, shapes, why_6_2, why_c2, why_shapes)
