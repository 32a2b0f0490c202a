"""The dominant characteristic map on one ring: proved eigenvector enclosures and Bézier pieces (BGZ Def. 4.1, §4.2).

Phi = (f_a, f_c) is the pair of limit functions of the eigenvectors of the
dominant pair (BGZ Def. 4.1 case 1; Prop. 5.1: "the characteristic map
defined by the eigenvectors of beta and lambda_1"). Each eigenvector is
enclosed in its reflection part (``eigenvector_enclosure``: proved for every
eigenvalue in the ball), lifted to N_2 and extended outwards to N_5 by its
own rows, x(v) = lambda^-1 sum_w s_vw x(w) for |v| >= 3, which only use
points closer to the centre: the extension is the eigenvector of S on N_5.
Coordinates that the exact boundary structure proves to vanish are set to
exact zeros. The ring is Omega = {2 <= |t| <= 4} (chart units, |.| = x + y on
triangles, max(x, y) on squares) with its lattice cells; by the reflection
only the cells of sectors 0..k/2 (x >= y in a middle sector) are built:
Phi(rho t) = D Phi(t), D = diag(+-1) with the parities of f_a, f_c.
"""

from __future__ import annotations

from dataclasses import dataclass

from flint import arb, arb_mat, fmpq

from rigsub.analysis.boundary.spectrum import PartEigenvalue, provably_real
from rigsub.exact.bernstein import TensorBezier, TriBezier
from rigsub.exact.cyclotomic import exact_ball
from rigsub.exact.linalg import ExactMatrix
from rigsub.kernel.errors import SchemeError
from rigsub.kernel.truth import Truth
from rigsub.subdivision.boundary.complex import BoundaryComplex, Label, Point
from rigsub.subdivision.boundary.halfplane import regular_stencil
from rigsub.subdivision.boundary.matrix import BoundaryMatrix
from rigsub.subdivision.boundary.patches import Cell, PatchBasis, children, derive_basis, is_boundary_cell, template
from rigsub.subdivision.boundary.refine import Mesh, refine
from rigsub.subdivision.symmetry.reflection import ReflectionSymmetry, block_of
from rigsub.subdivision.symmetry.reflection import parity as part_parity

Bezier = TriBezier | TensorBezier
RING = (2, 4)
INTERIOR_SHIFT = 16
EXTENDED = 5
"""Norm of the largest template point of a ring cell: the eigenvectors are extended to N_5."""


@dataclass(frozen=True)
class Patch:
    """One polynomial piece of Phi over a lattice cell of sector ``sector`` (chart coordinates of that sector)."""

    sector: int
    cell: Cell
    boundary: bool
    components: tuple[Bezier, Bezier]
    template: tuple[Label, ...]

    def partials(self, poly: Bezier) -> tuple[Bezier, Bezier]:
        """Derivatives of ``poly`` along the chart directions x and y."""
        if isinstance(poly, TensorBezier):
            return poly.derivative_u(), poly.derivative_v()
        return poly.derivative(chart_direction(self.cell, (1, 0))), poly.derivative(chart_direction(self.cell, (0, 1)))


def chart_direction(cell: Cell, step: Point) -> tuple[fmpq, fmpq, fmpq]:
    """Barycentric coordinates (with respect to the triangle ``cell``) of a chart direction."""
    (x0, y0), (x1, y1), (x2, y2) = cell
    ax, ay, bx, by = x1 - x0, y1 - y0, x2 - x0, y2 - y0
    det = ax * by - ay * bx
    d1 = fmpq(step[0] * by - step[1] * bx, det)
    d2 = fmpq(ax * step[1] - ay * step[0], det)
    return (-(d1 + d2), d1, d2)


@dataclass(frozen=True)
class EigenvectorData:
    """A proved enclosure of one dominant eigenvector on N_5 (real balls; exact zeros where proved)."""

    pair_member: PartEigenvalue
    index: int
    """The coordinate of the eigenvector's reflection part fixed to 1."""
    normalised: Label
    """The label of that coordinate (the representative of its orbit)."""
    values: dict[Label, arb]


@dataclass(frozen=True)
class CharacteristicMap:
    """Phi = (f_a, f_c): the two eigenvector enclosures, their reflection parities and the ring's Bézier pieces."""

    components: tuple[EigenvectorData, EigenvectorData]
    parities: tuple[int, int]
    patches: tuple[Patch, ...]


def ring_cells(triangular: bool, k: int, sector: int) -> list[Cell]:
    """The lattice cells of Omega in one sector chart, restricted to x >= y in the middle sector of odd k."""
    lo, hi = RING
    cells: list[Cell] = []
    for a in range(hi + 1):
        for b in range(hi + 1):
            if triangular:
                options: list[Cell] = [((a, b), (a + 1, b), (a, b + 1)), ((a + 1, b), (a + 1, b + 1), (a, b + 1))]
                keep = [c for c in options if all(lo <= x + y <= hi for x, y in c)]
            else:
                square = ((a, b), (a + 1, b), (a + 1, b + 1), (a, b + 1))
                keep = [square] if lo <= max(a, b) < hi else []
            cells.extend(keep)
    if k % 2 == 1 and sector == (k - 1) // 2:
        cells = [c for c in cells if sum(x for x, _ in c) >= sum(y for _, y in c)]
    return cells


def fundamental_sectors(k: int) -> list[int]:
    """Sectors 0 .. ceil(k/2) - 1: together with their mirror images (and the x >= y half of a middle sector)
    they cover R_k."""
    return list(range((k + 1) // 2))


def basis_for(triangular: bool) -> PatchBasis:
    """The conversions for every cell shape of the ring (seeded by sector 0 of a large k, which has them all)."""
    seeds = ring_cells(triangular, 4, 0)
    return derive_basis(triangular, seeds)


def _real_ball_matrix(block: ExactMatrix) -> arb_mat:
    """An arb_mat containing the exact real matrix (working precision)."""
    n = block.size
    out = arb_mat(n, n)
    for i, row in enumerate(block.rows):
        for j, v in row.items():
            out[i, j] = exact_ball(v).real
    return out


def _approximate_null_vectors(block: arb_mat, value: arb, size: int) -> tuple[list[float], list[float]]:
    """Moduli of approximate right and left eigenvectors (one approximate inverse-iteration step; hints only)."""
    shift = value + arb(fmpq(1, 1 << 20))
    system = block - shift * arb_mat(size, size, [arb(int(i == j)) for i in range(size) for j in range(size)])
    # a generic right-hand side (not the eigenvector 1 of eigenvalue 1, which every row sum reproduces)
    generic = arb_mat([[arb(fmpq((7919 * i) % 101 + 17, 101))] for i in range(size)])
    out = []
    for matrix in (system, system.transpose()):
        x = matrix.solve(generic, algorithm="approx")
        out.append([abs(float(x[i, 0].mid())) if x[i, 0].is_finite() else 0.0 for i in range(size)])
    return out[0], out[1]


def enclose_eigenvector(split: ReflectionSymmetry, member: PartEigenvalue) -> tuple[list[arb], int] | str:
    """The part eigenvector of ``member`` with coordinate ``index`` fixed to 1, proved.

    With B = block - lambda I, drop one row r and the column ``index``: when
    Arb proves the reduced matrix nonsingular for every lambda in the
    eigenvalue's ball (real balls: the part and lambda are real), the true
    eigenvector has v[index] != 0 (else v would be a nonzero kernel vector of
    the reduced matrix) and, scaled to v[index] = 1, is the unique solution of
    the reduced system, enclosed by Arb's solution (the argument of
    rigsub.exact.eigen.eigenvector_enclosure). Which row and column to use is
    proposed by approximate right and left eigenvectors.
    """
    block = split.exact_block(block_of(member.part))
    number = member.value.exact().refined()
    if provably_real(number) is not Truth.TRUE:
        return f"{member.describe()} is not provably real"
    value = number.ball.real
    balls = _real_ball_matrix(block)
    m = block.size
    right, left = _approximate_null_vectors(balls, value, m)
    columns = sorted(range(m), key=lambda i: -right[i])[:3]
    rows = sorted(range(m), key=lambda i: -left[i])[:3]
    shifted = balls - value * arb_mat(m, m, [arb(int(i == j)) for i in range(m) for j in range(m)])
    for index in columns:
        others = [c for c in range(m) if c != index]
        for dropped in rows:
            kept = [r for r in range(m) if r != dropped]
            reduced = arb_mat([[shifted[r, c] for c in others] for r in kept])
            rhs = arb_mat([[-shifted[r, index]] for r in kept])
            try:
                solution = reduced.solve(rhs)
            except ZeroDivisionError:
                continue
            vector = [arb(1)] * m
            for k, c in enumerate(others):
                vector[c] = solution[k, 0]
            return vector, index
    return f"the eigenvector of {member.describe()} could not be enclosed (reduced systems not provably nonsingular)"


def extend(matrix_ext: BoundaryMatrix, values: dict[Label, arb], eigenvalue: arb) -> dict[Label, arb]:
    """The eigenvector extended from N_2 to all labels of ``matrix_ext`` by x(v) = lambda^-1 (S x)(v).

    Labels are processed by increasing norm; a row that refers to a label not
    yet known raises SchemeError (the recursion needs |w| < |v|)."""
    cx = matrix_ext.complex
    out = dict(values)
    for label in sorted(matrix_ext.labels, key=lambda lab: (cx.norm(lab), lab)):
        if label in out:
            continue
        total = arb(0)
        for j, w in matrix_ext.rows[matrix_ext.index[label]].items():
            source = matrix_ext.labels[j]
            if source not in out:
                raise SchemeError(f"the extension of the eigenvector to {label} needs {source} (not closer to 0)")
            total += exact_ball(w).real * out[source]
        out[label] = total / eigenvalue
    return out


def check_regular_refinement(cx: BoundaryComplex, rules_matrix: BoundaryMatrix, sector: int, cell: Cell) -> None:
    """Exactly: the rules of R_k refine the template of ``cell`` into its children's templates as the regular
    (half) plane does (the relation M_child A_i = D_i M_cell behind the conversion holds at the first step).

    Deeper levels need no check: R_k's rules differ from the regular ones only
    for new points computed by the centre's vertex rule or by a stencil of an
    edge or face at the centre, all of norm <= 1, while the descendants of a
    ring cell (norm >= 2) have templates of norm >= 3 at every later level.
    """
    stencils = _level_one_stencils(rules_matrix)
    half_plane = sector == 0
    checked = _CHECKED.setdefault(id(stencils), set())
    for kid in children(cell):
        for p in template(cx.triangular, kid):
            if (sector, p) in checked:
                continue
            checked.add((sector, p))
            label = cx.canonical(sector, *p)
            if label is None:
                raise SchemeError(f"template point {p} of sector {sector} lies outside R_k")
            mine = stencils.get(label)
            regular = regular_stencil(cx.triangular, half_plane, p)
            expected: dict[Label, fmpq] = {}
            for q, w in regular.items():
                old = cx.canonical(sector, *q)
                if old is None:
                    raise SchemeError(f"regular stencil of {p} leaves R_k")
                expected[old] = expected.get(old, fmpq(0)) + w
            if mine is None or mine != expected:
                raise SchemeError(f"R_k does not refine like the regular lattice at {label} (sector {sector})")


_STENCIL_CACHE: dict[tuple[str, int, tuple], dict] = {}
_CHECKED: dict[int, set[tuple[int, Point]]] = {}


def _level_one_stencils(matrix: BoundaryMatrix) -> dict:
    rules = matrix.rules
    key = (rules.kind, rules.k, tuple(sorted((n, str(v)) for n, v in rules.weights.items())))
    cached = _STENCIL_CACHE.get(key)
    if cached is None:
        cx = matrix.complex
        limit = 2 * RING[1] + 2
        sectors = range(min(cx.k, max(fundamental_sectors(cx.k)) + 2))
        cached, _ = refine(rules, Mesh(cx, cx.faces_within(limit // 2 + 3, sectors)), limit)
        if len(_STENCIL_CACHE) > 64:
            _STENCIL_CACHE.clear()
            _CHECKED.clear()
        _STENCIL_CACHE[key] = cached
    return cached


def build_patches(
    cx: BoundaryComplex,
    basis: PatchBasis,
    components: tuple[dict[Label, arb], dict[Label, arb]],
    matrix_ext: BoundaryMatrix,
) -> tuple[Patch, ...]:
    """The Bézier pieces of Phi over the ring cells of the fundamental sectors (after the refinement check)."""
    patches = []
    for sector in fundamental_sectors(cx.k):
        for cell in ring_cells(cx.triangular, cx.k, sector):
            boundary = sector == 0 and is_boundary_cell(cell)
            check_regular_refinement(cx, matrix_ext, sector, cell)
            # off sector 0 the line y = 0 is an interior spoke: look the (translation invariant) interior shape up
            # away from it
            shift = 0 if sector == 0 else INTERIOR_SHIFT
            lifted = tuple((x, y + shift) for x, y in cell)
            points = [(x, y - shift) for x, y in template(cx.triangular, lifted)]
            labels = []
            for p in points:
                lab = cx.canonical(sector, *p)
                if lab is None:
                    raise SchemeError(f"template point {p} of sector {sector} lies outside R_k")
                labels.append(lab)
            m = basis.matrix(lifted)
            polys: list[Bezier] = []
            for values in components:
                coeffs = []
                for row in m:
                    acc = arb(0)
                    for lab, w in zip(labels, row, strict=True):
                        if w != 0:
                            acc += values[lab] * w
                    coeffs.append(acc)
                if cx.triangular:
                    polys.append(TriBezier(4, coeffs))
                else:
                    polys.append(TensorBezier(3, 3, [coeffs[4 * i : 4 * i + 4] for i in range(4)]))
            patches.append(Patch(sector, cell, boundary, (polys[0], polys[1]), tuple(labels)))
    return tuple(patches)


def parity(member: PartEigenvalue) -> int:
    """+1 for a symmetric eigenvector, -1 for an antisymmetric one: f(rho t) = parity * f(t)."""
    return part_parity(member.part)
