"""Boundary tangents of the dominant characteristic map and the corner type (biermann-grundel-zorin2015 Thm 4.3).

Let I_1 be spoke 0 (outwards) and I_2 spoke k. By the reflection, Phi on I_2
is D Phi on I_1 with D = diag(parity_a, parity_c), so everything follows from
the outward derivatives d f_a, d f_c along I_1. On the ring part of I_1
(2 <= t <= 4) each is either exactly zero (``structure``: boundary data
vanish), or of one strict sign (proved on the Bézier curves of the ring's
boundary edges); since d f(t/2) = 2 lambda d f(t), that sign holds on all of
I_1, and f itself has that sign there (f(0) = 0).

* lambda_a > lambda_c (Thm 4.3 (2)): the outward tangent of I_1 is
  sign(d f_a) e_a, or sign(d f_c) e_c if f_a = 0 on the boundary.
* lambda_a = lambda_c (Thm 4.3 (4)): if one component vanishes the tangent is
  along the other; if neither does, the image of I_1 is a straight ray only
  when the boundary structure is rank one (``structure``), and then the
  tangent is (d f_a, d f_c) at any point of I_1.
* The tangent of I_2 is u_2 = D u_1: a C1 boundary iff u_2 = -u_1 (the tangent
  component is antisymmetric), a nondegenerate corner iff u_1, u_2 are
  independent, otherwise the tangents coincide (a cusp: refuted).
* Thm 4.3 (3) (a Jordan block as dominant pair) cannot occur for a rule with
  the reflection symmetry: both chain vectors lie in one part, Phi(rho t) =
  +-Phi(t), and ``spectrum`` refutes it.
* Corner type: the sectors run counter-clockwise from spoke 0 to spoke k, so
  for J > 0 the image sweeps counter-clockwise from u_1 to u_2; the corner is
  convex iff sign(J) det(u_1, u_2) > 0, with det(u_1, D u_1) = (parity_c -
  parity_a) u_1a u_1c.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from flint import arb

from rigsub.analysis.boundary.charmap import CharacteristicMap, Patch
from rigsub.analysis.boundary.curves import CurveSignProof, prove_curve_sign, reference_sign
from rigsub.analysis.boundary.spectrum import DISTINCT, DominantPair
from rigsub.analysis.boundary.structure import BoundaryFacts
from rigsub.exact.bernstein import BezierCurve, TensorBezier, TriBezier
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import BoundaryType

ZERO = "zero"
POSITIVE = "positive"
NEGATIVE = "negative"
CHANGES = "changes sign"
UNKNOWN = "undecided"


@dataclass(frozen=True)
class ComponentStatus:
    """The outward derivative of one component along I_1: its status and the proofs on the ring's boundary edges."""

    status: str
    reason: str
    proofs: tuple[CurveSignProof, ...] = ()
    witnesses: tuple[tuple[int, object], ...] = ()

    @property
    def sign(self) -> int:
        """+1 / -1 for a proved sign, else 0."""
        return {POSITIVE: 1, NEGATIVE: -1}.get(self.status, 0)


@dataclass(frozen=True)
class TangentResult:
    """BGZ Thm 4.3 on this map: ``truth`` TRUE when the boundary type is established, FALSE when refuted."""

    truth: Truth
    outcome: str | None
    reason: str
    statuses: tuple[ComponentStatus, ComponentStatus]
    tangent: tuple[int, int] = (0, 0)
    """Signs of the outward tangent u_1 of I_1 in the (f_a, f_c) plane."""
    tangent_ball: tuple[arb, arb] | None = None
    """For a corner: (d f_a, d f_c) at the inner end of the ring's boundary (a vector along u_1)."""
    separation: str = ""
    extra: dict = field(default_factory=dict)


def boundary_edges(cm: CharacteristicMap) -> list[tuple[Patch, list[BezierCurve]]]:
    """The ring's boundary edges on spoke 0 (increasing x), with each component restricted to the edge."""
    out = []
    for patch in cm.patches:
        if patch.sector != 0:
            continue
        on_line = [i for i, (_, y) in enumerate(patch.cell) if y == 0]
        if len(on_line) != 2:
            continue
        first, second = sorted(on_line, key=lambda i: patch.cell[i][0])
        curves = []
        for poly in patch.components:
            if isinstance(poly, TriBezier):
                curves.append(poly.edge(first, second))
            else:
                assert isinstance(poly, TensorBezier)
                curves.append(poly.edge_u(0))
        out.append((patch, curves))
    return sorted(out, key=lambda item: min(x for x, _ in item[0].cell))


def component_status(
    edges: list[tuple[Patch, list[BezierCurve]]], component: int, zero: bool, zero_reason: str, depth: int
) -> ComponentStatus:
    """The status of d f along I_1 for one component (exact zero, one proved sign, a proved change, undecided)."""
    derivatives = [curves[component].derivative() for _, curves in edges]
    if zero:
        if not all(all(c == 0 for c in curve.coeffs) for _, curves in edges for curve in [curves[component]]):
            return ComponentStatus(UNKNOWN, "structurally zero boundary data gave nonzero coefficients (internal)")
        return ComponentStatus(ZERO, zero_reason)
    sign = None
    for d in derivatives:
        sign = reference_sign(d)
        if sign is not None:
            break
    if sign is None:
        return ComponentStatus(UNKNOWN, "the boundary derivative is not provably nonzero anywhere on the ring")
    proofs = tuple(prove_curve_sign(d, sign, depth) for d in derivatives)
    for k, proof in enumerate(proofs):
        if proof.truth is Truth.FALSE:
            return ComponentStatus(
                CHANGES, f"the outward derivative changes sign on spoke 0 (edge {k})", proofs, ((k, proof.witness),)
            )
    if all(p.truth is Truth.TRUE for p in proofs):
        return ComponentStatus(
            POSITIVE if sign > 0 else NEGATIVE, "one strict sign on the ring's boundary edges", proofs
        )
    return ComponentStatus(UNKNOWN, f"boundary derivative sign undecided at depth {depth}", proofs)


def analyse_tangents(
    cm: CharacteristicMap, pair: DominantPair, facts: BoundaryFacts, jacobian_sign: int, depth: int
) -> TangentResult:
    """Classify the boundary at the vertex (BGZ Thm 4.3): C1 boundary, convex or concave corner, or refute."""
    edges = boundary_edges(cm)
    statuses = (
        component_status(edges, 0, facts.zero[0], facts.zero_reasons[0], depth),
        component_status(edges, 1, facts.zero[1], facts.zero_reasons[1], depth),
    )
    pa, pc = cm.parities
    sa, sc = statuses
    if sa.status == ZERO and sc.status == ZERO:
        return TangentResult(
            Truth.FALSE,
            None,
            "Phi vanishes on the whole boundary (both boundary data are exactly "
            "zero): Phi^-1(0) is not {0}, BGZ Thm 4.4 (1) fails",
            statuses,
        )
    if pair.kind == DISTINCT or ZERO in (sa.status, sc.status):
        lead = 0 if (pair.kind == DISTINCT and sa.status != ZERO) or sc.status == ZERO else 1
        status = statuses[lead]
        name = "f_a" if lead == 0 else "f_c"
        if status.status == CHANGES:
            return TangentResult(
                Truth.FALSE,
                None,
                f"d {name} changes sign on the boundary: no limit tangent (BGZ Thm 4.3 (2))",
                statuses,
            )
        if status.status != POSITIVE and status.status != NEGATIVE:
            return TangentResult(Truth.UNKNOWN, None, f"{name} on the boundary: {status.reason}", statuses)
        tangent = (status.sign, 0) if lead == 0 else (0, status.sign)
        parity = (pa, pc)[lead]
        if parity == 1:
            return TangentResult(
                Truth.FALSE,
                None,
                f"the boundary tangent is along the symmetric component {name}, "
                "so both boundary curves leave 0 in the same direction (a cusp): neither a C1 "
                "boundary nor a nondegenerate corner (BGZ Thm 4.3)",
                statuses,
                tangent,
            )
        return TangentResult(
            Truth.TRUE,
            BoundaryType.SMOOTH,
            f"C1 boundary: both boundary tangents are along the antisymmetric "
            f"component {name}, in opposite directions (BGZ Thm 4.3)",
            statuses,
            tangent,
            separation=f"{name} is strictly monotone on each boundary ray, with opposite signs",
        )
    if not facts.rank_one:
        return TangentResult(
            Truth.UNKNOWN,
            None,
            "lambda_a = lambda_c and neither component vanishes on the "
            f"boundary, but the boundary image is not proved straight ({facts.rank_one_reason})",
            statuses,
        )
    for name, status in (("f_a", sa), ("f_c", sc)):
        if status.status == CHANGES:
            return TangentResult(
                Truth.FALSE,
                None,
                "the boundary image of spoke 0 is a straight ray "
                f"({facts.rank_one_reason}) along which d {name} changes sign: it folds back, Phi is "
                "not injective on the boundary (BGZ Thm 4.4 (3))",
                statuses,
            )
        if status.status not in (POSITIVE, NEGATIVE):
            return TangentResult(Truth.UNKNOWN, None, f"{name} on the boundary: {status.reason}", statuses)
    tangent = (sa.sign, sc.sign)
    determinant = (pc - pa) * sa.sign * sc.sign
    outcome = BoundaryType.CONVEX if jacobian_sign * determinant > 0 else BoundaryType.CONCAVE
    first_patch, curves = edges[0]
    ball = (curves[0].derivative().coeffs[0], curves[1].derivative().coeffs[0])
    return TangentResult(
        Truth.TRUE,
        outcome,
        f"nondegenerate {outcome} corner: the boundary images are straight rays "
        f"along u_1 = {_signs(tangent)} and D u_1 (det(u_1, u_2) has sign {determinant:+d}, the "
        f"Jacobian {jacobian_sign:+d}; BGZ Thm 4.3 (4))",
        statuses,
        tangent,
        ball,
        separation="the two boundary rays are distinct open rays from 0 (rank one structure, "
        "strictly monotone coordinates)",
        extra={"first_edge": first_patch.cell},
    )


def _signs(t: tuple[int, int]) -> str:
    return "(" + ", ".join("+" if s > 0 else ("-" if s < 0 else "0") for s in t) + ")"
