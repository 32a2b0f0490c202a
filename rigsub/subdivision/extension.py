"""A block-1 eigenvector beyond its neighbourhood: the eigen-equation solved outwards at the farther points.

S v = lambda v on the neighbourhood, which subdivision keeps invariant. A new point p of sector 0 beyond it has the
regular row S[p, .] (stated rows lie inside the neighbourhood), whose old points lie near p/2, nearer the centre
than p. Setting v_p = lambda^-1 (S v)_p point by point outwards gives the eigenvector of the whole net around the
centre: S v = lambda v on every row, and v on the neighbourhood. Its limit surface over Omega is therefore the
characteristic map x, and one subdivision step maps it to lambda times itself with the parameter halved,
x(u/2) = lambda x(u) (umlauf2000 §2-3). So its pieces over 2^k Omega are x on 2^k Omega, lambda^-k times x on Omega
rescaled: regular and injective exactly when x is on Omega (umlauf2000 Cor. 4.3 and Zorin's index test transfer
through the positive factors (2 lambda)^-k of the derivatives once the segment is normalised at a bisector point).
Entry (o, q) of a row with sector offset o holds omega^o v^_q in block 1 (umlauf2000 (3.1)); the centre holds 0.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from fractions import Fraction

from flint import acb, fmpq

from rigsub.exact.cyclotomic import CyclotomicField, Exact, simplify
from rigsub.kernel.errors import SchemeError
from rigsub.subdivision.lattice import CENTER, UNIT
from rigsub.subdivision.matrix import SubdivisionMatrix, sector_rows

Point = tuple[int, int]
Term = tuple[Point, int, fmpq]
"""(the sector-0 position of an old point, its sector offset -1, 0 or 1, its weight)."""


@dataclass(frozen=True)
class Extension:
    """The rows of the sector-0 points beyond the neighbourhood, in an order in which each row uses only points of
    the neighbourhood or earlier ones (exact structure; ``balls`` and ``exact`` evaluate it)."""

    valence: int
    steps: tuple[tuple[Point, tuple[Term, ...]], ...]

    def balls(self, known: Mapping[Point, acb], lam: acb) -> dict[Point, acb]:
        """The entries at the extension's points, enclosed: if ``known`` holds the eigenvector of every lambda in
        the ball ``lam``, the result holds its entries farther out (interval arithmetic is inclusion monotone)."""
        omega = acb(fmpq(2, self.valence)).exp_pi_i()
        powers = {-1: omega.conjugate(), 0: acb(1), 1: omega}
        inverse = 1 / lam
        values = dict(known)
        for point, terms in self.steps:
            values[point] = sum((values[q] * powers[o] * w for q, o, w in terms), acb(0)) * inverse
        return {point: values[point] for point, _ in self.steps}

    def exact(self, known: Mapping[Point, Exact], lam: Exact) -> dict[Point, Exact]:
        """The entries at the extension's points, exactly (``known``: an exact eigenvector of the exact ``lam``)."""
        field = CyclotomicField.of(self.valence)
        inverse = lam.inverse() if not isinstance(lam, fmpq) else 1 / lam
        values: dict[Point, Exact] = dict(known)
        for point, terms in self.steps:
            total: Exact = fmpq(0)
            for q, o, w in terms:
                total = total + (values[q] * field.zeta(o) if o else values[q]) * w
            values[point] = simplify(total * inverse)
        return {point: values[point] for point, _ in self.steps}


def extension(matrix: SubdivisionMatrix, positions: Iterable[Point]) -> Extension:
    """The rows that give the block-1 eigenvector at ``positions`` (canonical sector-0 chart points) beyond the
    neighbourhood of ``matrix``, and at every farther point they need.

    Raises SchemeError when a row's old points are not all nearer the centre than its new point (the outward
    solution would not be determined); the regular rows of the shipped operators always are."""
    rules, charts = matrix.rules, matrix.charts
    inner = set(matrix.sector_labels)

    def norm(p: Point) -> int:
        return charts.norm((0, p[0], p[1]))

    wanted = {p for p in positions if p not in inner}
    if not wanted:
        return Extension(matrix.valence, ())
    table = sector_rows(rules.operator, Fraction(max(norm(p) for p in wanted), UNIT), rules.regular)
    plan: dict[Point, tuple[Term, ...]] = {}
    pending = sorted(wanted)
    while pending:
        point = pending.pop()
        if point in plan:
            continue
        row = table.rows.get(point)
        if row is None:
            raise SchemeError(f"{rules.name}: no regular row for the point {point} beyond the neighbourhood")
        terms = []
        for label, w in row.items():
            if label == CENTER:
                continue
            offset, x, y = label
            if (x, y) not in inner and norm((x, y)) >= norm(point):
                raise SchemeError(
                    f"{rules.name}: the row of {point} uses {label}, not nearer the centre: the eigenvector is not "
                    "determined outwards there"
                )
            terms.append(((x, y), offset, w))
            if (x, y) not in inner and (x, y) not in plan:
                pending.append((x, y))
        plan[point] = tuple(terms)
    order = sorted(plan, key=lambda p: (norm(p), p))
    return Extension(matrix.valence, tuple((p, plan[p]) for p in order))
