"""The checker's verification of eigenvalue enclosures: Pellet root counts and Krawczyk inclusions.

Pellet's theorem (a consequence of Rouché): if q(w) = p(c + r w) has
|q_m| > sum_{k != m} |q_k|, then p has exactly m roots in the open disc
|z - c| < r. Discs around the recorded eigenvalues, pairwise disjoint and
with multiplicities adding up to the block size, locate every eigenvalue of
the block. A simple root is then enclosed tightly by Krawczyk's operator
K(X) = m - p(m)/a + (1 - p'(X)/a)(X - m) with K(X) inside X.
"""

from __future__ import annotations

from dataclasses import dataclass

from rigsub.check.lattice import CENTRE, Label
from rigsub.check.rebuild import CheckFailure, Row
from rigsub.kernel.balls import acb, acb_mat, acb_poly, arb, ctx, fmpq


@dataclass(frozen=True)
class Disc:
    """|z - centre| < radius holds exactly ``multiplicity`` eigenvalues of a block."""

    centre: acb
    radius: arb
    multiplicity: int

    def modulus_upper(self) -> arb:
        return arb(abs(self.centre).abs_upper()) + self.radius


def sector_order(rows: dict[Label, Row]) -> list[tuple[int, int]]:
    return sorted({(x, y) for (s, x, y) in rows if s == 0})


class FourierBlocks:
    """S^_j = sum_k S[(0,p),(k,q)] omega^(jk) in balls (block 0 with the centre first), for any j."""

    def __init__(self, rows: dict[Label, Row], n: int, order: list[tuple[int, int]]) -> None:
        self.n = n
        self.order = order
        self.has_centre = CENTRE in rows
        position = {p: i for i, p in enumerate(order)}
        self.terms: list[list[tuple[int, int, acb]]] = []
        self.to_centre: list[acb] = []
        for x, y in order:
            terms, centre = [], acb(0)
            for (s, cx, cy), w in rows[(0, x, y)].items():
                if (s, cx, cy) == CENTRE:
                    centre += w.ball()
                else:
                    terms.append((position[(cx, cy)], s, w.ball()))
            self.terms.append(terms)
            self.to_centre.append(centre)
        self.centre_row = [acb(0)] * (len(order) + 1)
        if self.has_centre:
            for label, w in rows[CENTRE].items():
                k = 0 if label == CENTRE else 1 + position[(label[1], label[2])]
                self.centre_row[k] += w.ball()
        self.powers = [acb(fmpq(2 * k, n)).exp_pi_i() if k else acb(1) for k in range(n)]

    def block(self, j: int) -> acb_mat:
        n, size = self.n, len(self.order)
        centre = self.has_centre and j % n == 0
        offset = 1 if centre else 0
        entries = [[acb(0)] * (size + offset) for _ in range(size + offset)]
        for r, terms in enumerate(self.terms):
            row = entries[r + offset]
            for q, s, w in terms:
                row[q + offset] += w * self.powers[(j * s) % n]
            if centre:
                row[0] = self.to_centre[r]
        if centre:
            entries[0] = list(self.centre_row)
        return acb_mat(entries)


def pellet_count(poly: acb_poly, centre: acb, radius: arb) -> int | None:
    """The number of roots in |z - centre| < radius when Pellet's test decides it, else None."""
    shifted = poly(acb_poly([centre, acb(radius)]))
    coeffs = shifted.coeffs()
    magnitudes = [abs(c) for c in coeffs]
    total = sum(magnitudes, arb(0))
    for m, lead in enumerate(magnitudes):
        if lead > total - lead:  # the ball total - lead contains sum_{k != m} |q_k|
            return m
    return None


def verify_block(poly: acb_poly, recorded: list[tuple[acb, int]], block: int) -> list[Disc]:
    """Every recorded eigenvalue verified where it was recorded, the discs disjoint, the multiplicities complete.

    A simple eigenvalue: Krawczyk's operator proves exactly one root in the
    recorded ball, inflated as far as the root's conditioning needs (at most
    to 2^(-prec/3)), so a recorded ball that does not hold the eigenvalue
    fails. A cluster of multiplicity m: Pellet's test on a disc
    of radius max(2 rad, 2^(-prec/(m+1))) around it (the resolution at which
    m roots can be told apart from none), and else on a disc of a quarter of
    the distance to the other recorded eigenvalues over the block size.
    Together with disjoint discs and multiplicities adding up to the block
    size, every eigenvalue of the block is located.
    """
    size = poly.degree()
    if sum(m for _, m in recorded) != size:
        raise CheckFailure(
            f"block {block}: recorded multiplicities add up to {sum(m for _, m in recorded)}, not {size}"
        )
    prec = int(ctx.prec)
    centres = [acb(z.real.mid(), z.imag.mid()) for z, _ in recorded]
    discs = []
    for k, (c, (ball, multiplicity)) in enumerate(zip(centres, recorded, strict=True)):
        recorded_radius = arb(max(ball.real.rad(), ball.imag.rad()))
        where = c.real.mid().str(8, radius=False)
        if multiplicity == 1:
            tight = None
            radius = recorded_radius * 2 + arb(2) ** (-(prec - 16))
            while tight is None and radius < arb(2) ** (-(prec // 3)):  # the root's conditioning sets the radius
                tight = krawczyk_root(poly, c, radius)
                radius *= 2**16
            if tight is None:
                raise CheckFailure(f"block {block}: the eigenvalue recorded at {where} is not verified there")
            centre = acb(tight.real.mid(), tight.imag.mid())
            discs.append(Disc(centre, arb(abs(tight - centre).abs_upper()), 1))
            continue
        radius = max(recorded_radius * 2, arb(2) ** (-(prec // (multiplicity + 1))), key=lambda v: float(v.mid()))
        if pellet_count(poly, c, radius) != multiplicity:
            gaps = [abs(c - other).abs_lower() for i, other in enumerate(centres) if i != k]
            separation = min((arb(g) for g in gaps), key=lambda v: float(v.mid())) if gaps else arb(1)
            radius = arb((separation / (4 * size)).mid())
            count = pellet_count(poly, c, radius) if radius > 0 else None
            if count != multiplicity:
                raise CheckFailure(
                    f"block {block}: the eigenvalue recorded at {where} is not verified with "
                    f"multiplicity {multiplicity} (root count {count})"
                )
        discs.append(Disc(c, radius, multiplicity))
    for a in range(len(discs)):
        for b in range(a + 1, len(discs)):
            if not abs(discs[a].centre - discs[b].centre) > discs[a].radius + discs[b].radius:
                raise CheckFailure(f"block {block}: two recorded eigenvalue enclosures overlap")
    return discs


def krawczyk_root(poly: acb_poly, guess: acb, radius: arb) -> acb | None:
    """A ball around ``guess`` that provably holds exactly one root of ``poly``, or None."""
    derivative = poly.derivative()
    m = acb(guess.real.mid(), guess.imag.mid())
    ball = acb(arb(m.real, radius), arb(m.imag, radius))
    a = derivative(m)
    if a.contains(0):
        return None
    a = acb(a.real.mid(), a.imag.mid())
    image = m - poly(m) / a + (1 - derivative(ball) / a) * (ball - m)
    inside = ball.real.contains_interior(image.real) and ball.imag.contains_interior(image.imag)
    return image if inside else None
