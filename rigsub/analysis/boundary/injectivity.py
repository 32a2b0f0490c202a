"""Regularity and injectivity of the dominant characteristic map (biermann-grundel-zorin2015 §4.2, Thm 4.4).

All proofs run on the Bézier pieces of Phi over the ring Omega = {2 <= |t| <= 4}
of the fundamental sectors; the other half is D Phi(rho t). Phi(t/2) = T Phi(t)
with T = diag(lambda_a, lambda_c), lambda's > 0, and the scaled rings 2^-m
Omega (m in Z) cover R_k \\ {0}, so:

* (2) J(t/2) = 4 lambda_a lambda_c J(t) and J(rho t) = J(t) (det D = -1, det rho
  = -1): one strict sign of J on the pieces is that sign on R_k \\ {0};
* (1) f_a^2 + f_c^2 > 0 on the pieces gives Phi != 0 on Omega, hence (T
  invertible) on R_k \\ {0}; Phi(0) = lambda Phi(0) forces Phi(0) = 0;
* (4) Phi(R_k) = {0} u U_m T^m Phi(Omega) with Phi(Omega) inside the annulus
  r0 <= |y| <= R0 (r0^2: smallest Bernstein coefficient of f_a^2 + f_c^2 on
  the leaves of its sign proof, R0: largest |control point|). A point y0 is
  outside the image when every orbit point T^-m y0 in that annulus (finitely
  many: both coordinates grow with m) is separated by a line from the convex
  hull of the Bézier control points of every piece (and its mirror) or of its
  de Casteljau sub-pieces; the hull contains the piece (partition of unity).
* (3) (no self-intersection of the boundary image) is established with the
  tangents (``tangents``): one coordinate is strictly monotone on each
  boundary ray, and the two rays are separated.
Theorem 4.4 then gives injectivity.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache
from math import factorial

from flint import arb, fmpq

from rigsub.analysis.boundary.charmap import Bezier, CharacteristicMap, Patch
from rigsub.analysis.budget import pay
from rigsub.analysis.signs import SignProof, Witness, prove_sign, subcell
from rigsub.exact.bernstein import TriBezier, tri_indices
from rigsub.kernel.limits import SEPARATION_STEPS
from rigsub.kernel.truth import Truth


@lru_cache(maxsize=32)
def _tri_product_table(d1: int, d2: int) -> tuple[tuple[int, int, int, fmpq], ...]:
    """(i, j, target, weight) with B_i^d1 B_j^d2 = weight B_target^(d1+d2) (the formula of TriBezier.__mul__)."""
    d = d1 + d2
    position = {idx: n for n, idx in enumerate(tri_indices(d))}

    def multinomial(n: int, idx: tuple[int, int, int]) -> int:
        return factorial(n) // (factorial(idx[0]) * factorial(idx[1]) * factorial(idx[2]))

    table = []
    for i, a in enumerate(tri_indices(d1)):
        for j, b in enumerate(tri_indices(d2)):
            g = (a[0] + b[0], a[1] + b[1], a[2] + b[2])
            table.append((i, j, position[g], fmpq(multinomial(d1, a) * multinomial(d2, b), multinomial(d, g))))
    return tuple(table)


def product(p: Bezier, q: Bezier) -> Bezier:
    """p * q in Bernstein form (tabulated weights; the same exact formula as the bernstein module's product)."""
    if isinstance(p, TriBezier) and isinstance(q, TriBezier):
        out: list = [None] * len(tri_indices(p.degree + q.degree))
        for i, j, g, w in _tri_product_table(p.degree, q.degree):
            term = p.coeffs[i] * q.coeffs[j] * w
            out[g] = term if out[g] is None else out[g] + term
        return TriBezier(p.degree + q.degree, out)
    return p * q  # type: ignore[operator]


def jacobian(patch: Patch) -> Bezier:
    """J = d_x f_a d_y f_c - d_y f_a d_x f_c on the piece (chart coordinates of its sector)."""
    fa, fc = patch.components
    ax, ay = patch.partials(fa)
    cx, cy = patch.partials(fc)
    return product(ax, cy) - product(ay, cx)  # type: ignore[operator]


@dataclass(frozen=True)
class NonvanishingProof:
    """Thm 4.4 (1) on one piece: a tree of sub-pieces; on each leaf one component has a strict sign.

    Leaves are (component, sign) = (0 or 1, +-1): all Bernstein coefficients
    of that component have that sign, so |Phi| >= its smallest |coefficient|
    there; None marks an undecided leaf. Internal nodes list the four
    sub-pieces of ``split4``.
    """

    truth: Truth
    tree: object
    lower: arb | None


@dataclass(frozen=True)
class SignCondition:
    """A strict sign proved on every piece (or refuted by two witnesses of opposite sign)."""

    truth: Truth
    sign: int
    proofs: tuple[SignProof, ...]
    reason: str
    witnesses: tuple[tuple[int, Witness], ...] = ()
    nonvanishing: tuple[NonvanishingProof, ...] = ()


def _split(poly: Bezier) -> tuple[Bezier, ...]:
    return tuple(poly.split4())


def _coefficients(poly: Bezier) -> list:
    return list(poly.coeffs) if isinstance(poly, TriBezier) else poly.flat()


def _reference(cm: CharacteristicMap, polys: list[Bezier]) -> tuple[int, int, Witness] | None:
    for depth in range(3):
        for k, (patch, poly) in enumerate(zip(cm.patches, polys, strict=True)):
            pieces: list[tuple[tuple[int, ...], Bezier]] = [((), poly)]
            for _ in range(depth):
                pieces = [((*path, c), child) for path, p in pieces for c, child in enumerate(_split(p))]
            for path, piece in pieces:
                for corner, value in enumerate(piece.corner_values()):
                    if value > 0 or value < 0:
                        point = subcell(patch.cell, path)[corner]
                        return (1 if value > 0 else -1), k, Witness(path, corner, point, value)
    return None


def prove_constant_sign(cm: CharacteristicMap, polys: list[Bezier], depth: int, what: str) -> SignCondition:
    """One strict sign of the polynomials on all pieces (BGZ Prop. 5.1 proof steps 1-2), or two witnesses."""
    reference = _reference(cm, polys)
    if reference is None:
        return SignCondition(Truth.UNKNOWN, 0, (), f"{what} is not provably nonzero at any sampled point")
    sign, origin, origin_witness = reference
    proofs = []
    for k, (patch, poly) in enumerate(zip(cm.patches, polys, strict=True)):
        proof = prove_sign(poly, sign, depth, patch.cell)
        proofs.append(proof)
        if proof.truth is Truth.FALSE:
            assert proof.witness is not None
            return SignCondition(
                Truth.FALSE,
                sign,
                tuple(proofs),
                f"{what} changes sign: {_fmt(origin_witness.value)} at {_pt(origin_witness.point)} "
                f"(sector {cm.patches[origin].sector}) and {_fmt(proof.witness.value)} at "
                f"{_pt(proof.witness.point)} (sector {patch.sector})",
                ((origin, origin_witness), (k, proof.witness)),
            )
    if any(p.truth is Truth.UNKNOWN for p in proofs):
        return SignCondition(Truth.UNKNOWN, sign, tuple(proofs), f"{what}: sign undecided at depth {depth}")
    leaves = sum(p.leaves for p in proofs)
    return SignCondition(
        Truth.TRUE,
        sign,
        tuple(proofs),
        f"{what} {'>' if sign > 0 else '<'} 0 on all {len(proofs)} pieces ({leaves} Bézier cells)",
    )


def _fmt(x: arb) -> str:
    return str(x.mid().str(4, radius=False))


def _pt(p: tuple[Fraction, Fraction]) -> str:
    return f"({p[0]}, {p[1]})"


def prove_regular(cm: CharacteristicMap, depth: int) -> SignCondition:
    """Thm 4.4 (2) / Thm 4.2: the Jacobian of Phi has one strict sign on R_k \\ {0}."""
    return prove_constant_sign(cm, [jacobian(p) for p in cm.patches], depth, "the Jacobian")


def _nonvanishing(fa: Bezier, fc: Bezier, depth: int) -> NonvanishingProof:
    for component, poly in enumerate((fa, fc)):
        coeffs = _coefficients(poly)
        for sign in (1, -1):
            if all(c * sign > 0 for c in coeffs):
                low = abs(coeffs[0]).lower()
                for c in coeffs[1:]:
                    value = abs(c).lower()
                    if value < low:
                        low = value
                return NonvanishingProof(Truth.TRUE, (component, sign), low)
    if depth == 0:
        return NonvanishingProof(Truth.UNKNOWN, None, None)
    children = []
    lower: arb | None = None
    for a, c in zip(_split(fa), _split(fc), strict=True):
        child = _nonvanishing(a, c, depth - 1)
        children.append(child)
        if child.truth is not Truth.TRUE:
            return NonvanishingProof(Truth.UNKNOWN, [ch.tree for ch in children], None)
        if child.lower is not None:
            lower = child.lower if lower is None else lower.min(child.lower)
    return NonvanishingProof(Truth.TRUE, [child.tree for child in children], lower)


def prove_nonvanishing(cm: CharacteristicMap, depth: int) -> tuple[SignCondition, arb | None]:
    """Thm 4.4 (1): on every (sub-)piece f_a or f_c has one strict sign, so f_a^2 + f_c^2 > 0 on the ring; also a
    lower bound r0 > 0 of |Phi| there (the smallest |coefficient| of the signed component over the leaves).

    Returns the condition (trees in ``nonvanishing``) and r0^2."""
    proofs = []
    for k, patch in enumerate(cm.patches):
        proof = _nonvanishing(*patch.components, depth)
        proofs.append(proof)
        if proof.truth is not Truth.TRUE:
            return SignCondition(
                Truth.UNKNOWN, 1, (), f"|Phi| > 0 undecided on piece {k} at depth {depth}", nonvanishing=tuple(proofs)
            ), None
    lower = proofs[0].lower
    for p in proofs[1:]:
        assert p.lower is not None and lower is not None
        lower = lower.min(p.lower)  # a ball holding the minimum, even where the balls overlap
    assert lower is not None
    leaves = sum(_count_leaves(p.tree) for p in proofs)
    return SignCondition(
        Truth.TRUE,
        1,
        (),
        f"f_a or f_c has a strict sign on each of {leaves} Bézier cells of the "
        f"{len(proofs)} pieces: Phi != 0 on the ring",
        nonvanishing=tuple(proofs),
    ), lower * lower


def _count_leaves(tree: object) -> int:
    return sum(_count_leaves(t) for t in tree) if isinstance(tree, list) else 1


@dataclass(frozen=True)
class ImageProof:
    """Thm 4.4 (4): a point y0 outside Phi(R_k), with the finite orbit checked and the separating lines."""

    truth: Truth
    reason: str
    point: tuple[fmpq, fmpq] | None = None
    orbit: tuple[int, ...] = ()
    radii: tuple[arb, arb] | None = None
    separations: list[tuple[int, int, int, tuple[int, ...], tuple[fmpq, fmpq]]] = field(default_factory=list)
    """(orbit exponent m, piece, mirror 0/1, sub-piece path, normal n): <n, b> < <n, T^-m y0> for all control
    points b of that (sub-)piece."""


def _control_points(poly_a: Bezier, poly_c: Bezier, mirror: tuple[int, int] | None) -> list[tuple[arb, arb]]:
    ca, cc = _coefficients(poly_a), _coefficients(poly_c)
    if mirror is None:
        return list(zip(ca, cc, strict=True))
    return [(a * mirror[0], c * mirror[1]) for a, c in zip(ca, cc, strict=True)]


_DIRECTIONS = [
    (fmpq(1), fmpq(0)),
    (fmpq(1), fmpq(1)),
    (fmpq(0), fmpq(1)),
    (fmpq(-1), fmpq(1)),
    (fmpq(-1), fmpq(0)),
    (fmpq(-1), fmpq(-1)),
    (fmpq(0), fmpq(-1)),
    (fmpq(1), fmpq(-1)),
    (fmpq(2), fmpq(1)),
    (fmpq(1), fmpq(2)),
    (fmpq(-1), fmpq(2)),
    (fmpq(-2), fmpq(1)),
    (fmpq(-2), fmpq(-1)),
    (fmpq(-1), fmpq(-2)),
    (fmpq(1), fmpq(-2)),
    (fmpq(2), fmpq(-1)),
]


def _rational(x: arb) -> fmpq:
    """A short rational near the midpoint of a ball (a proposal; whatever it is, the test that uses it is exact)."""
    man, exp = x.mid().man_exp()
    value = fmpq(int(man)) * fmpq(2) ** int(exp)
    return fmpq(int((value * (1 << 24)).floor()), 1 << 24)


def _separates(normal: tuple[fmpq, fmpq], points: list[tuple[arb, arb]], z: tuple[arb, arb]) -> bool:
    bound = z[0] * normal[0] + z[1] * normal[1]
    return all(b[0] * normal[0] + b[1] * normal[1] < bound for b in points)


def _separate(
    poly_a: Bezier,
    poly_c: Bezier,
    mirror: tuple[int, int] | None,
    z: tuple[arb, arb],
    depth: int,
    path: tuple[int, ...] = (),
) -> list[tuple[tuple[int, ...], tuple[fmpq, fmpq]]] | None:
    points = _control_points(poly_a, poly_c, mirror)
    n = len(points)
    centre = (sum((p[0] for p in points), arb(0)) / n, sum((p[1] for p in points), arb(0)) / n)
    towards = (_rational(z[0] - centre[0]), _rational(z[1] - centre[1]))
    for normal in [towards, *_DIRECTIONS]:
        if normal != (0, 0) and _separates(normal, points, z):
            return [(path, normal)]
    if len(path) >= depth:
        return None
    out = []
    for index, (ca, cc) in enumerate(zip(_split(poly_a), _split(poly_c), strict=True)):
        sub = _separate(ca, cc, mirror, z, depth, (*path, index))
        if sub is None:
            return None
        out.extend(sub)
    return out


def prove_image_not_plane(
    cm: CharacteristicMap, scaling: tuple[arb, arb], direction: tuple[arb, arb], r0_squared: arb, depth: int = 3
) -> ImageProof:
    r"""Thm 4.4 (4): prove that y0 = s * direction (s chosen between r0 and R0; the direction is only a proposal
    from the tangents) is not in Phi(R_k).

    Proof: Phi(R_k) = {0} u (union over m in Z of T^m Phi(Omega)) because Phi(t/2) = T Phi(t) and the rings
    2^-m Omega cover R_k \ {0}; y0 != 0 lies in T^m Phi(Omega) iff T^-m y0 lies in Phi(Omega) (T invertible). Phi(Omega)
    lies in the annulus r0 <= |y| <= R0 (``prove_nonvanishing`` gives r0; each piece lies in the convex hull of its
    control points, whose moduli are <= R0, and so does its mirror D Phi). |T^-m y0| increases with m (0 < lambda
    < 1), so only the m of ``_orbit_range`` can matter; for each of them and every piece and mirror a line with
    <n, b> < <n, T^-m y0> for all control points b (of the piece or of each of its de Casteljau sub-pieces, which
    together cover it) separates T^-m y0 from the piece. Returns TRUE with every separating line, or UNKNOWN (also
    when the lines would outgrow the proof-step budget: each costs SEPARATION_STEPS, rigsub.analysis.budget).
    """
    if not r0_squared > 0:
        return ImageProof(Truth.UNKNOWN, "no positive lower bound of |Phi| on the ring")
    r0 = r0_squared.sqrt()
    big = arb(0)
    for patch in cm.patches:
        for a, c in _control_points(*patch.components, None):
            size = (a * a + c * c).sqrt()
            big = size if size.upper() > big.upper() else big
    r_big = arb(big.upper())
    dx, dy = _rational(direction[0]), _rational(direction[1])
    if dx == 0 and dy == 0:
        return ImageProof(Truth.UNKNOWN, "no exterior direction proposed")
    scale_q = _rational((r0 * r_big).sqrt() / (arb(dx) ** 2 + arb(dy) ** 2).sqrt())
    y0 = (dx * scale_q, dy * scale_q)
    la, lc = scaling
    mirror = cm.parities
    orbit: list[int] = []
    separations: list = []
    exponents = _orbit_range(y0, la, lc, r0, r_big)
    if exponents is None:
        return ImageProof(Truth.UNKNOWN, "the orbit of y0 does not leave the annulus within |m| <= 200")
    for m in exponents:
        z = (arb(y0[0]) / la**m, arb(y0[1]) / lc**m)
        orbit.append(m)
        for k, patch in enumerate(cm.patches):
            for flip, image in ((0, None), (1, mirror)):
                found = _separate(patch.components[0], patch.components[1], image, z, depth)
                if found is None:
                    return ImageProof(
                        Truth.UNKNOWN,
                        f"the orbit point T^{-m} y0 is not separated from piece {k} (mirror {flip}) at depth {depth}",
                        y0,
                        tuple(orbit),
                        (r0, r_big),
                    )
                if not pay(SEPARATION_STEPS * len(found)):
                    return ImageProof(
                        Truth.UNKNOWN,
                        "the separating lines outgrow the certificate's proof-step budget (kernel.limits)",
                        y0,
                        tuple(orbit),
                        (r0, r_big),
                    )
                separations.extend((m, k, flip, path, normal) for path, normal in found)
    return ImageProof(
        Truth.TRUE,
        f"y0 = ({y0[0]}, {y0[1]}) is not in the image: its orbit points T^-m y0, m in "
        f"{orbit[0] if orbit else '-'}..{orbit[-1] if orbit else '-'}, are separated from every piece "
        "(all others lie outside the annulus holding Phi(Omega))",
        y0,
        tuple(orbit),
        (r0, r_big),
        separations,
    )


def _orbit_range(y0: tuple[fmpq, fmpq], la: arb, lc: arb, r0: arb, r_big: arb) -> list[int] | None:
    """Every integer m for which |T^-m y0| may lie in [r0, R0] (|T^-m y0| grows with m: below the first m whose
    |T^-m y0| < r0 is proved, and above the first with |T^-m y0| > R0 proved, none can); None when either bound is
    not reached within |m| <= 200."""

    def size(m: int) -> arb:
        a = arb(y0[0]) / la**m
        c = arb(y0[1]) / lc**m
        return (a * a + c * c).sqrt()

    lo = 0
    while not size(lo) < r0:
        lo -= 1
        if lo < -200:
            return None
    hi = 0
    while not size(hi) > r_big:
        hi += 1
        if hi > 200:
            return None
    return list(range(lo + 1, hi))
