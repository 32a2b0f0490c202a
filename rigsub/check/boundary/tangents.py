"""The checker's exact boundary facts and its re-derivation of BGZ Thm 4.3 (boundary tangents, the boundary type) and
Thm 4.4 (3) (no self-intersection of the boundary image) for a boundary certificate.

Boundary facts (BGZ §5: the boundary curve scheme): B = the centre and spokes 0 and k within N_2. When the rows of B
depend on B only (on N_2 and on the rows that extend eigenvectors to N_5), an eigenvector x of lambda has
S_BB x_B = lambda x_B; so x_B = 0 exactly when lambda is not an eigenvalue of the matching reflection part of S_BB (or,
when the centre and spoke 0 alone are invariant, of that half-line scheme). The image of spoke 0 is a straight ray
when lambda_a is a simple eigenvalue of the half-line (or boundary curve) scheme: every eigenvector's boundary data are
multiples of one vector.

Thm 4.3 along spoke 0 (I_1; spoke k is its mirror, Phi(rho t) = D Phi(t)): the outward derivative of each component
on the ring's boundary edges is exactly zero, of one strict sign (halving trees replayed on the Bernstein coefficients
of the derivative), or provably of both signs (a witness); by d f(t/2) = 2 lambda d f(t) the sign holds on all of I_1.
The tangent u_1, the boundary type (smooth iff D u_1 = -u_1, a cusp iff D u_1 = u_1, else convex iff
sign(J) det(u_1, D u_1) > 0, det(u_1, D u_1) = (par_c - par_a) u_1a u_1c) follow as in Thm 4.3 (2) and (4).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from flint import acb, arb, fmpq

from rigsub.check.algebra import Matrix, charpoly, derivative
from rigsub.check.boundary.complex import CENTRE, Complex, Label
from rigsub.check.boundary.reflection import split
from rigsub.check.boundary.rules import Refinement
from rigsub.check.boundary.spectrum import SYMMETRIC, Eigenvalue, Pair
from rigsub.check.charmap import MapClaims
from rigsub.check.eigen import is_root
from rigsub.check.enclosures import inside
from rigsub.check.pieces import line_bernstein
from rigsub.check.report import CheckFailure
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import BoundaryDerivative, BoundaryType

EXTENDED = 5


@dataclass(frozen=True)
class BoundaryFacts:
    """The exact boundary facts (boundary_model.BoundaryData) and the labels whose data are proved zero."""

    boundary_invariant: bool
    half_line_invariant: bool
    zero: tuple[bool, bool]
    rank_one: bool
    zero_labels: set[Label]


def _boundary(cx: Complex, radius: int, half: bool = False) -> list[Label]:
    spokes = (0,) if half else (0, cx.k)
    return [CENTRE] + [(s, x, 0) for s in spokes for x in range(1, radius + 1)]


def _invariant(step: Refinement, labels: list[Label]) -> bool:
    inside_set = set(labels)
    return all(set(step.stencil(label)) <= inside_set for label in labels)


def _block(all_labels: list[Label], rows: Matrix, chosen: list[Label]) -> Matrix:
    index = {label: i for i, label in enumerate(all_labels)}
    return [[rows[index[r]][index[c]] for c in chosen] for r in chosen]


def _multiplicity(e: Eigenvalue, block: Matrix) -> int:
    """How often the eigenvalue is a root of the block's characteristic polynomial: 0, 1 or 2 (= at least 2); exact."""
    if not block:
        return 0
    p = charpoly(block)
    if not is_root(e.root, p):
        return 0
    return 2 if is_root(e.root, derivative(p)) else 1


def boundary_facts(
    cx: Complex, labels: list[Label], rows: Matrix, step: Refinement, a: Eigenvalue, c: Eigenvalue
) -> BoundaryFacts:
    """The exact boundary facts of the dominant pair (module docstring)."""
    b2, b5 = _boundary(cx, 2), _boundary(cx, EXTENDED)
    if not (_invariant(step, b2) and _invariant(step, b5)):
        return BoundaryFacts(False, False, (False, False), False, set())
    half2, half5 = _boundary(cx, 2, True), _boundary(cx, EXTENDED, True)
    half_invariant = _invariant(step, half2) and _invariant(step, half5)
    bb = _block(labels, rows, b2)
    parts = split(cx, b2, bb)
    half_block = _block(labels, rows, half2) if half_invariant else None
    zeros = []
    for member in (a, c):
        part_block = parts.s_sym if member.part == SYMMETRIC else parts.s_anti
        vanishes = _multiplicity(member, part_block) == 0
        zeros.append(vanishes or (half_block is not None and _multiplicity(member, half_block) == 0))
    rank_one = (half_block is not None and _multiplicity(a, half_block) == 1) or _multiplicity(a, bb) == 1
    return BoundaryFacts(True, half_invariant, (zeros[0], zeros[1]), rank_one, set(b2))


@dataclass(frozen=True)
class TangentCheck:
    truth: Truth
    outcome: BoundaryType | None
    note: str


def boundary_edges(cells: list[Any], sectors: list[int]) -> list[int]:
    """The patches of the ring's boundary edges on spoke 0 (two corners on y = 0), by increasing x."""
    edges = [
        j
        for j, (cell, s) in enumerate(zip(cells, sectors, strict=True))
        if s == 0 and sum(y == 0 for _, y in cell) == 2
    ]
    for j in edges:
        if cells[j][0][1] != 0 or cells[j][1][1] != 0 or cells[j][1][0] != cells[j][0][0] + 1:
            raise CheckFailure("a boundary cell of the ring does not start with its edge on spoke 0")
    return sorted(edges, key=lambda j: cells[j][0][0])


def _edge_derivative(claims: MapClaims, j: int, component: int) -> dict[int, Any]:
    """The derivative of one component along the boundary edge s in [0, 1], t = 0 of patch j (power coefficients)."""
    x, y = claims.components(j)
    poly = (x, y)[component]
    return {i - 1: i * c for (i, t), c in poly.items() if t == 0 and i >= 1}


def _at(univariate: dict[int, Any], u: Fraction) -> arb:
    q = fmpq(u.numerator, u.denominator)
    total = arb(0)
    for i, c in univariate.items():
        total += arb(c) * q**i if not isinstance(c, acb) else c.real * q**i
    return total


def _curve_bernstein(univariate: dict[int, Any], lo: Fraction, hi: Fraction) -> list[arb]:
    return line_bernstein(lambda u: _at(univariate, u), 3, lo, hi)


def _replay(
    univariate: dict[int, Any], tree: Any, sign: int, depth: int, where: str, lo: Fraction, width: Fraction, level: int
) -> set[str]:
    """Replay a halving tree of sign * curve on [lo, lo + width]: '+' all coefficients of the sign, '-' an end
    coefficient of the other sign, '?' undecided (only at the depth), [left, right] a split."""
    if isinstance(tree, tuple):
        if len(tree) != 2:
            raise CheckFailure(f"{where}: a split of a curve has two halves")
        if level >= depth:
            raise CheckFailure(f"{where}: the curve is split below the recorded depth {depth}")
        half = width / 2
        return _replay(univariate, tree[0], sign, depth, where, lo, half, level + 1) | _replay(
            univariate, tree[1], sign, depth, where, lo + half, half, level + 1
        )
    coefficients = _curve_bernstein(univariate, lo, lo + width)
    if tree == "+":
        if not all(c * sign > 0 for c in coefficients):
            raise CheckFailure(f"{where}: the sign at a '+' leaf does not verify")
    elif tree == "-":
        if not (coefficients[0] * sign < 0 or coefficients[-1] * sign < 0):
            raise CheckFailure(f"{where}: the sign change at a '-' leaf does not verify")
    elif tree == "?":
        if level != depth:
            raise CheckFailure(f"{where}: an undecided leaf above the recorded depth {depth}")
    else:
        raise CheckFailure(f"{where}: unknown leaf {tree!r}")
    return {tree}


def _component(
    record: Any, claims: MapClaims, edges: list[int], component: int, zero: bool, depth: int, where: str
) -> int | str:
    """The verified status of one component: +1 / -1 (a strict sign), 'zero', 'changes' or 'undecided'."""
    curves = [_edge_derivative(claims, j, component) for j in edges]
    kind = record.derivative
    if zero != (kind is BoundaryDerivative.ZERO):
        raise CheckFailure(
            f"{where}.derivative is '{kind.value}', but the exact boundary structure says the component "
            f"{'vanishes' if zero else 'does not vanish'} on the boundary"
        )
    if kind is BoundaryDerivative.ZERO:
        if record.trees or record.witness is not None:
            raise CheckFailure(f"{where}: an exactly vanishing component has no trees or witness")
        if not all(c.is_zero() for curve in curves for c in curve.values()):
            raise CheckFailure(f"{where}: the boundary data vanish, but the pieces do not (checker defect)")
        return "zero"
    if kind in (BoundaryDerivative.POSITIVE, BoundaryDerivative.NEGATIVE):
        sign = 1 if kind is BoundaryDerivative.POSITIVE else -1
        if len(record.trees) != len(edges) or record.witness is not None:
            raise CheckFailure(f"{where}: a proved sign needs one tree per boundary edge ({len(edges)}) and no witness")
        for e, (curve, tree) in enumerate(zip(curves, record.trees, strict=True)):
            if _replay(curve, tree, sign, depth, f"{where}.trees[{e}]", Fraction(0), Fraction(1), 0) != {"+"}:
                raise CheckFailure(f"{where}.trees[{e}]: not every leaf proves the sign")
        return sign
    if kind is BoundaryDerivative.CHANGES:
        w = record.witness
        if w is None or w.edge >= len(edges) or not (0 <= w.parameter <= 1):
            raise CheckFailure(f"{where}: a sign change needs a witness on a boundary edge")
        value = _at(curves[w.edge], w.parameter)
        inside(w.value, value, f"{where}.witness.value")
        if not (value > 0 or value < 0):
            raise CheckFailure(f"{where}.witness: the derivative has no proved sign at the witness")
        other = -1 if value > 0 else 1
        seen: set[str] = set()
        for e, (curve, tree) in enumerate(zip(curves, record.trees, strict=False)):
            seen |= _replay(curve, tree, other, depth, f"{where}.trees[{e}]", Fraction(0), Fraction(1), 0)
        if "+" not in seen:
            raise CheckFailure(f"{where}: no recorded leaf proves the opposite sign of the witness")
        return "changes"
    return "undecided"


def verify_tangents(
    record: Any,
    claims: MapClaims,
    cells: list[Any],
    sectors: list[int],
    pair: Pair,
    facts: BoundaryFacts,
    parities: tuple[int, int],
    jacobian_sign: int,
    depth: int,
) -> TangentCheck:
    """Thm 4.3 re-derived; CheckFailure where the recorded tangents say otherwise."""
    where = "characteristic_map.tangents"
    edges = boundary_edges(cells, sectors)
    statuses = [
        _component(record.components[i], claims, edges, i, facts.zero[i], depth, f"{where}.components[{i}]")
        for i in (0, 1)
    ]
    sa, sc = statuses
    pa, pc = parities
    truth, outcome, tangent, ball = Truth.UNKNOWN, None, (0, 0), None
    if sa == "zero" and sc == "zero":
        truth = Truth.FALSE
    elif pair.kind == "distinct" or "zero" in (sa, sc):
        lead = 0 if (pair.kind == "distinct" and sa != "zero") or sc == "zero" else 1
        status = statuses[lead]
        if status == "changes":
            truth = Truth.FALSE
        elif isinstance(status, int):
            tangent = (status, 0) if lead == 0 else (0, status)
            if (pa, pc)[lead] == 1:
                truth = Truth.FALSE  # a cusp: both boundary rays leave 0 in the same direction
            else:
                truth, outcome = Truth.TRUE, BoundaryType.SMOOTH
    elif facts.rank_one:
        if "changes" in (sa, sc):
            truth = Truth.FALSE
        elif isinstance(sa, int) and isinstance(sc, int):
            tangent = (sa, sc)
            determinant = (pc - pa) * sa * sc
            if determinant == 0:
                truth = Truth.FALSE if pa == pc else Truth.UNKNOWN
            else:
                truth = Truth.TRUE
                outcome = BoundaryType.CONVEX if jacobian_sign * determinant > 0 else BoundaryType.CONCAVE
                first = edges[0]
                ball = (
                    _curve_bernstein(_edge_derivative(claims, first, 0), Fraction(0), Fraction(1))[0],
                    _curve_bernstein(_edge_derivative(claims, first, 1), Fraction(0), Fraction(1))[0],
                )
    if record.truth is not truth:
        raise CheckFailure(
            f"{where}.truth is '{record.truth.value}', the re-derived boundary analysis gives '{truth.value}'"
        )
    if record.outcome is not outcome:
        raise CheckFailure(
            f"{where}.outcome is {_name(record.outcome)}, the re-derived boundary type is {_name(outcome)}"
        )
    if truth is Truth.TRUE and tuple(record.signs) != tangent:
        raise CheckFailure(f"{where}.signs is {list(record.signs)}, the outward tangent has signs {list(tangent)}")
    if (record.ball is None) != (ball is None):
        raise CheckFailure(f"{where}.ball is {'missing' if ball is not None else 'recorded'} for this boundary type")
    if ball is not None:
        for i in (0, 1):
            inside(record.ball[i], ball[i], f"{where}.ball[{i}]")
    note = f"BGZ Thm 4.3 re-derived: boundary derivatives {statuses}, truth {truth.value}"
    if outcome is not None:
        note += f", a {outcome.value} boundary vertex"
    return TangentCheck(truth, outcome, note)


def _name(x: Any) -> str:
    return "null" if x is None else repr(x.value)
