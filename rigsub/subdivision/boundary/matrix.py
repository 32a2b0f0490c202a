"""The exact subdivision matrix S of a boundary rule on N_R(0, R_k), with its exact structural checks (BGZ §3.1).

S maps the control points on the labels of norm <= R at level j to those at
level j+1 (p^(j+1) = S p^j, BGZ §3.1 "Subdivision matrices"). For Loop N_2 has
3k + 3 points (BGZ Fig. 3), for Catmull–Clark 6k + 3 (BGZ Fig. 6); larger R
give the rows needed to extend eigenvectors outwards.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from flint import fmpq

from rigsub.exact.cyclotomic import Exact, exact_is_zero, simplify
from rigsub.exact.linalg import Dense, ExactMatrix, dense_inverse, dense_product, kernel_basis, transposed
from rigsub.kernel.errors import SchemeError
from rigsub.subdivision.boundary.complex import CENTER, BoundaryComplex, Label
from rigsub.subdivision.boundary.refine import Mesh, refine
from rigsub.subdivision.boundary.rules import BoundaryRules

NEIGHBOURHOOD = 2
"""Q of BGZ §3.1: N_2(0, R_k) is invariant under subdivision for Loop and Catmull–Clark."""


@dataclass(frozen=True)
class BoundaryMatrix:
    """S on the labels of norm <= ``radius``: ``rows[i]`` maps column indices to exact nonzero weights."""

    rules: BoundaryRules
    complex: BoundaryComplex
    radius: int
    labels: tuple[Label, ...]
    rows: tuple[dict[int, Exact], ...]
    index: dict[Label, int] = field(compare=False, repr=False)

    @property
    def size(self) -> int:
        """The number of labels (N + 1 of BGZ §3.1)."""
        return len(self.labels)

    def entry(self, row: Label, col: Label) -> Exact:
        """S[row, col], exactly (0 when absent)."""
        return self.rows[self.index[row]].get(self.index[col], fmpq(0))

    def exact(self) -> ExactMatrix:
        """S as an ExactMatrix (rigsub.exact.linalg)."""
        return ExactMatrix(self.size, list(self.rows))

    def principal(self, labels: list[Label]) -> ExactMatrix:
        """The principal submatrix on ``labels`` (in that order)."""
        position = {lab: i for i, lab in enumerate(labels)}
        rows = []
        for lab in labels:
            rows.append(
                {
                    position[self.labels[j]]: w
                    for j, w in self.rows[self.index[lab]].items()
                    if self.labels[j] in position
                }
            )
        return ExactMatrix(len(labels), rows)

    def is_invariant(self, labels: list[Label]) -> bool:
        """Exactly: do the rows of ``labels`` depend on ``labels`` only (an invariant leading block)?"""
        inside = set(labels)
        return all(self.labels[j] in inside for lab in labels for j in self.rows[self.index[lab]])


def build_matrix(rules: BoundaryRules, radius: int = NEIGHBOURHOOD) -> BoundaryMatrix:
    """The exact S of ``rules`` on N_radius, with the tension of BGZ (5.2) applied, checked exactly.

    Raises SchemeError (one line, naming the property) unless: every label of
    norm <= radius gets a complete stencil that depends only on such labels
    (invariance of the neighbourhood), every row sums to 1 (affine invariance,
    BGZ §3.1), and S commutes with the reflection rho of R_k across the
    bisector of the boundary sector.
    """
    cx = BoundaryComplex(rules.lattice, rules.k)
    mesh = Mesh(cx, cx.faces_within(radius + 2))
    stencils, _ = refine(rules, mesh, radius)
    labels = tuple(cx.labels_within(radius))
    index = {lab: i for i, lab in enumerate(labels)}
    rows: list[dict[int, Exact]] = []
    for lab in labels:
        st = stencils.get(lab)
        if st is None:
            raise SchemeError(f"{rules.name}: no complete stencil for the point {lab} (mesh too small)")
        row: dict[int, Exact] = {}
        for old, w in st.items():
            if old not in index:
                raise SchemeError(f"{rules.name}: N_{radius} is not invariant (the new {lab} depends on {old})")
            row[index[old]] = w
        rows.append(row)
    matrix = BoundaryMatrix(rules, cx, radius, labels, tuple(rows), index)
    if rules.tension != 0:
        matrix = with_tension(matrix)
    check_structure(matrix)
    return matrix


def one_ring(matrix: BoundaryMatrix) -> list[Label]:
    """The centre and its neighbours (norm <= 1): the leading block on which BGZ (5.2) acts."""
    return [lab for lab in matrix.labels if matrix.complex.norm(lab) <= 1]


def spectral_projector(matrix: BoundaryMatrix) -> tuple[list[Label], Dense]:
    """The 1-ring labels and the exact projector P of the invariant 1-ring block S_11 onto the eigenvectors of 1 and
    beta along the other eigenvectors (BGZ §5.1: P = x_0 l_0^T + x_beta l^T + x'_beta l'^T).

    P = X (Y^T X)^-1 Y^T with X, Y bases of the right and left kernels of
    S_11 - 1 and S_11 - beta (exact Gaussian elimination); checked exactly:
    P^2 = P and P S_11 = S_11 P. Raises SchemeError when the 1-ring block is
    not invariant or 1, beta are not semisimple there.
    """
    rules = matrix.rules
    ring = one_ring(matrix)
    if not matrix.is_invariant(ring):
        raise SchemeError(f"{rules.name}: the 1-ring block is not invariant; the tension of (5.2) does not apply")
    block = matrix.principal(ring).dense()
    n = len(ring)
    right: Dense = []
    left: Dense = []
    for value in (fmpq(1), rules.weight("beta")):
        shifted = [[simplify(block[i][j] - (value if i == j else 0)) for j in range(n)] for i in range(n)]
        right += kernel_basis(shifted, n)
        left += kernel_basis(transposed(shifted), n)
    gram = dense_product(left, transposed(right))
    inverse = dense_inverse(gram) if len(left) == len(right) else None
    if inverse is None:
        raise SchemeError(f"{rules.name}: 1 and beta are not semisimple in the 1-ring block; (5.2) does not apply")
    projector = dense_product(dense_product(transposed(right), inverse), left)
    if dense_product(projector, projector) != projector or dense_product(projector, block) != dense_product(
        block, projector
    ):
        raise SchemeError(f"{rules.name}: the spectral projector of (5.2) is not exact (internal error)")
    return ring, projector


def with_tension(matrix: BoundaryMatrix) -> BoundaryMatrix:
    """S' = T S with T = diag(M, I), M = (1 - s) I + s P on the 1-ring (BGZ (5.2), P = ``spectral_projector``).

    M S_11 keeps the eigenvalues 1 and beta (and their eigenvectors) and
    multiplies every other eigenvalue of S_11 by 1 - s; the other rows of S
    are unchanged, so S' is block triangular like S.
    """
    ring, projector = spectral_projector(matrix)
    n = len(ring)
    s = matrix.rules.tension
    m = [[simplify((1 - s) * (1 if i == j else 0) + s * projector[i][j]) for j in range(n)] for i in range(n)]
    position = {lab: i for i, lab in enumerate(ring)}
    rows = list(matrix.rows)
    for lab in ring:
        combined: dict[int, Exact] = {}
        for other, weight in zip(ring, m[position[lab]], strict=True):
            if exact_is_zero(weight):
                continue
            for j, w in matrix.rows[matrix.index[other]].items():
                combined[j] = simplify(combined.get(j, fmpq(0)) + weight * w)
        rows[matrix.index[lab]] = {j: w for j, w in combined.items() if not exact_is_zero(w)}
    return BoundaryMatrix(matrix.rules, matrix.complex, matrix.radius, matrix.labels, tuple(rows), matrix.index)


def check_structure(matrix: BoundaryMatrix) -> None:
    """Exact checks: every row sums to 1; S commutes with the reflection rho (P S = S P)."""
    name = matrix.rules.name
    for i, row in enumerate(matrix.rows):
        total: Exact = fmpq(0)
        for w in row.values():
            total = total + w
        if not exact_is_zero(simplify(total - 1)):
            raise SchemeError(f"{name}: the row of {matrix.labels[i]} does not sum to 1 (affine invariance)")
    cx = matrix.complex
    image = [matrix.index[cx.reflect(lab)] for lab in matrix.labels]
    for i, row in enumerate(matrix.rows):
        target = matrix.rows[image[i]]
        if len(target) != len(row) or any(target.get(image[j]) != w for j, w in row.items()):
            raise SchemeError(f"{name}: S does not commute with the reflection (row {matrix.labels[i]})")


def boundary_labels(matrix: BoundaryMatrix, spoke: int | None = None) -> list[Label]:
    """The centre and the points of spoke 0 and spoke k (or of one spoke), in label order."""
    cx = matrix.complex
    if spoke is None:
        return [lab for lab in matrix.labels if cx.on_boundary(lab)]
    return [lab for lab in matrix.labels if lab == CENTER or (lab[2] == 0 and lab[0] == spoke)]
