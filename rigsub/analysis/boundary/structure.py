"""Exact facts about the boundary curves of eigenvector limits (BGZ §5: "the boundaries do not depend on the
control points in the interior").

B = the centre and the points of spokes 0 and k. When the rows of B depend on
B only (checked exactly), the boundary data x_B of an eigenvector x of
eigenvalue lambda satisfies S_BB x_B = lambda x_B, and the limit along the
boundary is the limit of the curve scheme S_BB. Hence, exactly:

* if lambda is not an eigenvalue of the reflection part of S_BB that holds
  x_B (x symmetric -> symmetric part), then x_B = 0 and the limit function
  vanishes on the whole boundary;
* with alpha = 0 the half line B_0 (centre and spoke 0) is invariant too; if
  lambda is a simple eigenvalue of S_B0B0 (or of S_BB), the boundary data of
  every eigenvector of lambda on spoke 0 is a multiple of one vector y: the
  image of spoke 0 under any map built from such eigenvectors lies on a line
  through 0 (BGZ Thm 4.3 (4): a combination of d1 f1, d1 f2 vanishes there).
"""

from __future__ import annotations

from dataclasses import dataclass

from rigsub.analysis.boundary.spectrum import PartEigenvalue, exact_text
from rigsub.exact.linalg import ExactMatrix
from rigsub.subdivision.boundary.complex import Label
from rigsub.subdivision.boundary.matrix import BoundaryMatrix, boundary_labels
from rigsub.subdivision.symmetry.reflection import ReflectionSymmetry, block_of


@dataclass(frozen=True)
class BoundaryFacts:
    """Exact structural facts for the two components of the dominant pair."""

    boundary_invariant: bool
    half_line_invariant: bool
    zero: tuple[bool, bool]
    zero_reasons: tuple[str, str]
    rank_one: bool
    rank_one_reason: str
    labels: tuple[Label, ...]


def _root_multiplicity(member: PartEigenvalue, block: ExactMatrix) -> int:
    """How often the eigenvalue is a root of the characteristic polynomial of ``block`` (0, 1 or 2 = 'at least 2')."""
    if block.size == 0:
        return 0
    poly = block.charpoly()
    number = member.value.exact()
    if not number.is_root_of(poly):
        return 0
    return 2 if number.is_root_of(poly.derivative()) else 1


def boundary_facts(
    matrix: BoundaryMatrix, matrix_ext: BoundaryMatrix, a: PartEigenvalue, c: PartEigenvalue
) -> BoundaryFacts:
    """Decide exactly which dominant components vanish on the boundary and whether spoke 0's image is straight.

    The facts are derived on N_2 (``matrix``); ``matrix_ext`` (the rows used
    to extend eigenvectors outwards) must keep the boundary and the half line
    invariant too, so that the extension, and the limit along the whole
    boundary, inherit them."""
    labels = boundary_labels(matrix)
    if not (matrix.is_invariant(labels) and matrix_ext.is_invariant(boundary_labels(matrix_ext))):
        reason = "the boundary rows depend on interior points: no exact boundary structure"
        return BoundaryFacts(False, False, (False, False), (reason, reason), False, reason, tuple(labels))
    parts = ReflectionSymmetry(matrix, labels)
    half = boundary_labels(matrix, 0)
    half_invariant = matrix.is_invariant(half) and matrix_ext.is_invariant(boundary_labels(matrix_ext, 0))
    half_block = matrix.principal(half) if half_invariant else None
    zeros: list[bool] = []
    reasons: list[str] = []
    for member in (a, c):
        part_block = parts.exact_block(block_of(member.part))
        if _root_multiplicity(member, part_block) == 0:
            zeros.append(True)
            reasons.append(
                f"{exact_text(member.value)} is not an eigenvalue of the {member.part} part of the boundary "
                "curve scheme S_BB: the boundary data vanish"
            )
        elif half_block is not None and _root_multiplicity(member, half_block) == 0:
            zeros.append(True)
            reasons.append(f"{exact_text(member.value)} is not an eigenvalue of the half-line scheme S_B0B0")
        else:
            zeros.append(False)
            reasons.append(f"{exact_text(member.value)} is an eigenvalue of the boundary curve scheme")
    rank_one = False
    rank_reason = ""
    if half_block is not None and _root_multiplicity(a, half_block) == 1:
        rank_one = True
        rank_reason = "lambda is a simple eigenvalue of the invariant half-line scheme S_B0B0"
    elif _root_multiplicity(a, matrix.principal(labels)) == 1:
        rank_one = True
        rank_reason = "lambda is a simple eigenvalue of the boundary curve scheme S_BB"
    else:
        rank_reason = "lambda_a is not a simple eigenvalue of the boundary curve schemes"
    return BoundaryFacts(
        True, half_invariant, (zeros[0], zeros[1]), (reasons[0], reasons[1]), rank_one, rank_reason, tuple(labels)
    )
