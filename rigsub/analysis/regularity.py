"""Regularity of the characteristic map (one strict sign of the Jacobian) and umlauf2000 Cor. 4.3 (x_v > 0).

Jacobian: J = X_u Y_v - X_v Y_u over each Bézier piece of the normalised
segment; the other segments are rotations of it, so J has the same values
there (reif-schroeder2001 §3.3). Cor. 4.3 (Thm 4.1 for quadrilateral nets):
if both components of the derivative along v are positive on the normalised
segment, the characteristic map is regular and injective.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from flint import arb

from rigsub.analysis.characteristic import Bezier, CharacteristicMap, Patch
from rigsub.analysis.signs import SignProof, Witness, prove_sign, subcell
from rigsub.kernel.truth import Truth
from rigsub.subdivision.lattice import UNIT


def jacobian(patch: Patch) -> Bezier:
    """J = X_u Y_v - X_v Y_u on the patch (u, v: the chart directions e_1, e_2)."""
    x, y = patch.components()
    xu, xv = patch.partials(x)
    yu, yv = patch.partials(y)
    return xu * yv - xv * yu  # type: ignore[operator]  # both pieces have the cell's kind


@dataclass(frozen=True)
class RegularityProof:
    """Per patch: the sign proof of J (sign +1 or -1 on the whole ring), or the witnesses of a sign change."""

    truth: Truth
    sign: int
    proofs: tuple[SignProof, ...]
    reason: str
    witnesses: tuple[tuple[int, Witness], ...] = ()


def _reference_sign(cm: CharacteristicMap, jacobians: list[Bezier]) -> tuple[int, int, Witness] | None:
    """A point of the ring where J is provably nonzero (corners first, then corners of sub-cells)."""
    for depth in range(4):
        for k, (patch, j) in enumerate(zip(cm.patches, jacobians, strict=True)):
            pieces: list[tuple[tuple[int, ...], Bezier]] = [((), j)]
            for _ in range(depth):
                pieces = [((*path, c), child) for path, p in pieces for c, child in enumerate(_split(p))]
            for path, piece in pieces:
                for corner, value in enumerate(piece.corner_values()):
                    if value > 0 or value < 0:
                        point = subcell(patch.cell, path)[corner]
                        return (1 if value > 0 else -1), k, Witness(path, corner, point, value)
    return None


def _split(poly: Bezier) -> tuple[Bezier, ...]:
    return tuple(poly.split4())


def prove_regular(cm: CharacteristicMap, depth: int) -> RegularityProof:
    """Certify a strict sign of the Jacobian on the whole ring, or refute regularity with two witnesses."""
    jacobians = [jacobian(p) for p in cm.patches]
    reference = _reference_sign(cm, jacobians)
    if reference is None:
        return RegularityProof(Truth.UNKNOWN, 0, (), "the Jacobian is not provably nonzero at any sampled point")
    sign, origin_patch, origin = reference
    proofs = []
    for k, (patch, j) in enumerate(zip(cm.patches, jacobians, strict=True)):
        proof = prove_sign(j, sign, depth, patch.cell)
        proofs.append(proof)
        if proof.truth is Truth.FALSE:
            assert proof.witness is not None
            return RegularityProof(
                Truth.FALSE,
                sign,
                tuple(proofs),
                f"the Jacobian changes sign: {_fmt(origin.value)} at {_point(origin.point)} (patch {origin_patch}) "
                f"and {_fmt(proof.witness.value)} at {_point(proof.witness.point)} (patch {k})",
                ((origin_patch, origin), (k, proof.witness)),
            )
    undecided = [k for k, p in enumerate(proofs) if p.truth is Truth.UNKNOWN]
    if undecided:
        k = undecided[0]
        return RegularityProof(
            Truth.UNKNOWN,
            sign,
            tuple(proofs),
            f"Jacobian sign undecided on patch {k} at depth {depth} (it may vanish)",
        )
    leaves = sum(p.leaves for p in proofs)
    return RegularityProof(
        Truth.TRUE,
        sign,
        tuple(proofs),
        f"Jacobian {'>' if sign > 0 else '<'} 0 on all {len(proofs)} patches ({leaves} Bézier cells)",
    )


def _point(p: tuple[Fraction, Fraction]) -> str:
    return f"({p[0] / UNIT}, {p[1] / UNIT})"


def _fmt(x: arb) -> str:
    return str(x.mid().str(4, radius=False))


@dataclass(frozen=True)
class DerivativeProof:
    """umlauf2000 Cor. 4.3: sign proofs of X_v > 0 and Y_v > 0 on every patch."""

    truth: Truth
    proofs: tuple[tuple[SignProof, SignProof], ...]
    reason: str
    escalate: bool = True
    """Whether more precision or depth may decide an undecided sign (not where x_v has an exact zero)."""


def v_derivative_may_vanish_at_a_corner(cm: CharacteristicMap) -> bool:
    """Whether a component of x_v is not provably nonzero at some corner of a piece of the normalised segment: only
    there can it be exactly 0 (rigsub.analysis.exact_map.exact_derivative_zero), so only then is the exact look
    worth its cost before umlauf2000 Cor. 4.3's sign trees are built. Balls only filter here; nothing is decided."""
    for patch in cm.patches:
        for component in patch.components():
            for value in patch.partials(component)[1].corner_values():
                if not (value > 0 or value < 0):
                    return True
    return False


def prove_positive_v_derivative(cm: CharacteristicMap, depth: int) -> DerivativeProof:
    """Certify x_v > 0 componentwise on the normalised segment (then x is regular and injective)."""
    proofs = []
    for k, patch in enumerate(cm.patches):
        x, y = patch.components()
        pair = (
            prove_sign(patch.partials(x)[1], 1, depth, patch.cell),
            prove_sign(patch.partials(y)[1], 1, depth, patch.cell),
        )
        proofs.append(pair)
        for name, proof in zip(("X_v", "Y_v"), pair, strict=True):
            if proof.truth is Truth.FALSE:
                assert proof.witness is not None
                return DerivativeProof(
                    Truth.FALSE,
                    tuple(proofs),
                    f"Cor. 4.3 does not apply: {name} = {_fmt(proof.witness.value)} < 0 at "
                    f"{_point(proof.witness.point)} (patch {k})",
                )
    if any(p.truth is Truth.UNKNOWN for pair in proofs for p in pair):
        return DerivativeProof(Truth.UNKNOWN, tuple(proofs), f"sign of x_v undecided at depth {depth}")
    return DerivativeProof(Truth.TRUE, tuple(proofs), "x_v > 0 componentwise on the normalised segment (Cor. 4.3)")


__all__ = [
    "DerivativeProof",
    "RegularityProof",
    "jacobian",
    "prove_positive_v_derivative",
    "prove_regular",
    "v_derivative_may_vanish_at_a_corner",
]
