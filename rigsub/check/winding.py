"""Zorin's index test re-derived: the winding number of the ring's outer boundary from the recorded pieces.

The outer boundary of the normalised segment is cut into the recorded dyadic pieces of its edges; each piece's
Bézier control points (by collocation from the checker's own map) must lie in an open half-plane avoiding 0, so
the piece avoids 0 and its change of argument is the principal argument of end/start; the pieces must cover
every edge without overlap. n times the total change over 2 pi is the winding number (an integer).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from flint import acb, arb

from rigsub.check.charmap import MapClaims
from rigsub.check.enclosures import inside
from rigsub.check.geometry import local_coordinates
from rigsub.check.pieces import line_bernstein, poly_eval
from rigsub.check.report import CheckFailure
from rigsub.kernel.model import Winding, WindingPiece
from rigsub.kernel.truth import Truth


def verify_winding(claims: MapClaims, wind: Winding) -> Truth:
    """The recorded winding proof: re-derived from the recorded pieces and compared (the recorded winding number
    must contain the re-derived one; 'true' needs it provably +-1, 'false' provably another integer)."""
    where = "characteristic_map.winding"
    truth = wind.truth
    total, uncovered = _turning(claims, wind.pieces, f"{where}.pieces")
    if truth is Truth.UNKNOWN and wind.winding is None:
        return truth
    if uncovered is not None:
        raise CheckFailure(f"{where}.pieces: the winding pieces do not cover boundary edge {uncovered}")
    if wind.winding is None:
        raise CheckFailure(f"{where}.winding is not recorded, but {where}.truth is '{truth.value}'")
    winding = total * claims.n / (2 * arb.pi())
    inside(wind.winding, winding, f"{where}.winding")
    half = arb(1) / 2
    once = abs(winding - 1) < half or abs(winding + 1) < half
    other = abs(winding - 1) > half and abs(winding + 1) > half
    if truth is Truth.TRUE and not once:
        raise CheckFailure(f"{where}.truth is 'true', but the re-derived winding number is not provably +-1")
    if truth is Truth.FALSE and not other:
        raise CheckFailure(f"{where}.truth is 'false', but the re-derived winding number may be +-1")
    if truth is Truth.TRUE:
        claims.verified.append("the ring's boundary winds once around 0 (Zorin's index)")
    elif truth is Truth.FALSE:
        claims.verified.append("refuted: the ring's boundary does not wind once around 0")
    return truth


def _outer_chain(claims: MapClaims) -> list[tuple[int, tuple[int, int], tuple[int, int]]]:
    cells = claims.cells

    def norm(p: tuple[int, int]) -> int:
        return p[0] + p[1] if len(cells[0]) == 3 else max(p)

    outer = max(norm(p) for cell in cells for p in cell)
    edges = [
        (k, cell[i], cell[(i + 1) % len(cell)])
        for k, cell in enumerate(cells)
        for i in range(len(cell))
        if norm(cell[i]) == outer and norm(cell[(i + 1) % len(cell)]) == outer
    ]
    chain = []
    point = min((p for _, a, b in edges for p in (a, b) if p[1] == 0), default=None)
    if point is None:
        raise CheckFailure("the outer boundary does not start on the ray E_0")
    pool = list(edges)
    while pool:
        item = next((e for e in pool if point in (e[1], e[2])), None)
        if item is None:
            raise CheckFailure("the outer boundary is not a chain")
        pool.remove(item)
        k, a, b = item
        other = b if point == a else a
        chain.append((k, point, other))
        point = other
    return chain


def _turning(claims: MapClaims, pieces: tuple[WindingPiece, ...], where: str) -> tuple[arb, int | None]:
    """The change of argument along the recorded pieces, and the first boundary edge they do not cover (or None).

    Each piece is a dyadic interval of its edge reached by at most depth + 4 halvings, its Bézier control points
    in an open half-plane avoiding 0; the pieces may not overlap.
    """
    chain = _outer_chain(claims)
    cells = claims.cells
    degree = int(claims.degree[0]) if len(cells[0]) == 4 else int(claims.degree)
    covered: dict[int, list[tuple[Fraction, Fraction]]] = {e: [] for e in range(len(chain))}
    total = arb(0)
    finest = Fraction(1, 2 ** (claims.depth + 4))
    for i, piece in enumerate(pieces):
        place = f"{where}[{i}]"
        e, t0, t1 = piece.edge, piece.start, piece.end
        if e not in covered or not 0 <= t0 < t1 <= 1:
            raise CheckFailure(f"{place} is not a piece [start, end] of a boundary edge")
        length = t1 - t0
        if length.numerator != 1 or length.denominator & (length.denominator - 1) or (t0 / length).denominator != 1:
            raise CheckFailure(f"{place} is not a dyadic piece of its edge (halved from [0, 1])")
        if length < finest:
            raise CheckFailure(f"{place} halves its edge more than the recorded depth + 4 = {claims.depth + 4} times")
        k, start, end = chain[e]
        s0, q0 = local_coordinates(cells[k], (Fraction(start[0]), Fraction(start[1])))
        s1, q1 = local_coordinates(cells[k], (Fraction(end[0]), Fraction(end[1])))
        poly = claims.maps[k]

        def value_at(
            t: Fraction, poly: Any = poly, s0: Fraction = s0, q0: Fraction = q0, s1: Fraction = s1, q1: Fraction = q1
        ) -> acb:
            return poly_eval(poly, s0 + (s1 - s0) * t, q0 + (q1 - q0) * t)

        control = line_bernstein(value_at, degree, t0, t1)
        direction = (control[0] + control[-1]).conjugate()
        if not all((direction * z).real > 0 for z in control):
            raise CheckFailure(f"{place} is not in a half-plane avoiding 0")
        total += (control[-1] / control[0]).arg()
        covered[e].append((t0, t1))
    uncovered = None
    for e, spans in covered.items():
        spans.sort()
        position = Fraction(0)
        for t0, t1 in spans:
            if t0 < position:
                raise CheckFailure(f"{where}: the winding pieces of boundary edge {e} overlap")
            if t0 != position and uncovered is None:
                uncovered = e
            position = t1
        if position != 1 and uncovered is None:
            uncovered = e
    return total, uncovered
