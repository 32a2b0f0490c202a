"""The checker's own dominant characteristic map of a boundary vertex (biermann-grundel-zorin2015 Def. 4.1, §4.2,
Prop. 5.1's proof): eigenvectors, their extension to N_5, and the Bézier pieces over the ring Omega = {2 <= |t| <= 4}.

Eigenvectors: enclosed by Krawczyk's operator on their reflection part (rigsub.check.eigenvector; the recorded
entries only propose the box), lifted to N_2 by their parity, with the boundary data set to exact zeros only where
the checker proves they vanish (``boundary_zero``), and extended outwards by x(v) = lambda^-1 sum_w S_vw x(w), each
row reaching only points closer to the centre (checked).

Pieces: over a ring cell the limit is the regular piece of its template (rigsub.check.pieces: quartic box splines,
bicubic B-splines, proved by the exact refinement relation). Across the boundary spoke the net is extended by its
mirror image (BGZ §5: "the limit map behaves as if we would extend the mesh by its mirror image over the boundary"):
a point one row beyond spoke 0 gets p(a) + p(b) - p(c) on triangles (a, b the ends of the boundary edge it faces,
c the vertex the reflection across the spoke maps it to) and 2 p(b) - p(c) on squares. With these ghost points the
regular rules reproduce the cubic B-spline boundary rules 1/8, 3/4, 1/8 and 1/2, 1/2 and the ghosts of the
refined net (tested exactly in tests/test_check_boundary_map.py), so the regular pieces are the limit there too. The
ring's rows are regular at every level: the centre's special rules make new points of norm <= 1 only, while a ring
cell's descendants have templates of norm >= 3 (the ring's templates reach norm 1 at level 0).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from flint import acb, acb_mat

from rigsub.check.boundary.complex import CENTRE, Complex, Label
from rigsub.check.boundary.reflection import full_vector
from rigsub.check.boundary.rules import Refinement
from rigsub.check.eigenvector import verified_eigenvector
from rigsub.check.lattice import U
from rigsub.check.pieces import Poly, RegularPieces, poly_add, square_bernstein, triangle_bernstein
from rigsub.check.report import CheckFailure
from rigsub.kernel.model import Definition, Patches
from rigsub.kernel.vocabulary import Centre, Lattice, Template

RING = (2, 4)
EXTENDED = 5

Cell = tuple[tuple[int, int], ...]


def ring_cells(triangular: bool, k: int, sector: int) -> list[Cell]:
    """The lattice cells of Omega in one sector chart (lattice units), the x >= y half of the middle sector of odd
    k (the rest of R_k is their mirror image). Triangles list (a, b), (a+1, b), (a, b+1) and
    (a+1, b), (a+1, b+1), (a, b+1); squares counter-clockwise from the lower left corner."""
    lo, hi = RING
    cells: list[Cell] = []
    for a in range(hi + 1):
        for b in range(hi + 1):
            if triangular:
                for cell in (((a, b), (a + 1, b), (a, b + 1)), ((a + 1, b), (a + 1, b + 1), (a, b + 1))):
                    if all(lo <= x + y <= hi for x, y in cell):
                        cells.append(cell)
            elif lo <= max(a, b) < hi:
                cells.append(((a, b), (a + 1, b), (a + 1, b + 1), (a, b + 1)))
    if k % 2 == 1 and sector == (k - 1) // 2:
        cells = [c for c in cells if sum(x for x, _ in c) >= sum(y for _, y in c)]
    return cells


def fundamental_sectors(k: int) -> list[int]:
    """Sectors 0 .. ceil(k/2) - 1 (with the mirror images they cover R_k)."""
    return list(range((k + 1) // 2))


_PIECES: dict[bool, RegularPieces] = {}


def regular_pieces(triangular: bool) -> RegularPieces:
    """The checker's regular pieces for Loop's (5/8, 1/16; 3/8, 1/8) or Catmull–Clark's (9/16, 3/32, 1/64; 3/8, 1/16;
    1/4) regular rules, proved by the exact refinement relation (rigsub.check.pieces)."""
    pieces = _PIECES.get(triangular)
    if pieces is None:
        pieces = RegularPieces(_regular_definition(triangular))
        _PIECES[triangular] = pieces
    return pieces


def _regular_definition(triangular: bool) -> Definition:
    from rigsub.kernel.encoding import ExactValue

    def q(text: str) -> ExactValue:
        p, _, d = text.partition("/")
        return ExactValue(1, (Fraction(int(p), int(d or 1)),))

    if triangular:
        regular = {"vertex": {"center": q("5/8"), "edge": q("1/16")}, "edge": {"endpoint": q("3/8"), "wing": q("1/8")}}
        operator, lattice, valence, template, degree = "primal-triangle", Lattice.TRIANGLE, 6, Template.BOX_222, (4,)
    else:
        regular = {
            "vertex": {"center": q("9/16"), "edge": q("3/32"), "diagonal": q("1/64")},
            "edge": {"endpoint": q("3/8"), "wing": q("1/16")},
            "face": {"corner": q("1/4")},
        }
        operator, lattice, valence, template, degree = "primal-quad", Lattice.QUAD, 4, Template.BICUBIC, (3, 3)
    return Definition(
        name="regular",
        lattice=lattice,
        centre=Centre.VERTEX,
        valence=valence,
        radius=Fraction(2),
        operator=operator,
        regular=regular,
        extraordinary=(),
        tuning=(),
        patches=Patches(template, degree, (), 6),
        keeps=None,
    )


class Eigenvector:
    """One dominant eigenvector on N_5 (real balls), as the checker encloses and extends it."""

    def __init__(self, values: dict[Label, acb], eigenvalue: acb) -> None:
        self.values = values
        self.eigenvalue = eigenvalue


def enclose(
    part_ball: acb_mat,
    part_labels: list[Label],
    eigenvalue: acb,
    normalised: Label,
    hint: dict[Label, acb],
) -> list[acb]:
    """The part eigenvector with entry ``normalised`` = 1, proved by Krawczyk for every eigenvalue in the ball (the
    recorded ``hint`` only proposes the box); Undecided when the inclusion fails at this precision."""
    if normalised not in part_labels:
        raise CheckFailure(f"the normalised label {list(normalised)} is not a coordinate of its reflection part")
    start = [hint.get(label, acb(0)) for label in part_labels]
    return verified_eigenvector(part_ball, eigenvalue, part_labels.index(normalised), start)


def extend(
    cx: Complex,
    step: Refinement,
    labels: list[Label],
    part_labels: list[Label],
    part_vector: list[acb],
    symmetric: bool,
    eigenvalue: acb,
    zero: set[Label],
) -> dict[Label, acb]:
    """The eigenvector on N_5: lifted from its part to N_2 (the exact zeros ``zero`` put in), then x(v) =
    lambda^-1 (S x)(v) ring by ring, each rule reaching only points already known (CheckFailure otherwise)."""
    values = dict(zip(labels, full_vector(cx, labels, part_labels, part_vector, symmetric), strict=True))
    for label in zero:
        values[label] = acb(0)
    inverse = 1 / eigenvalue
    for label in cx.ring(EXTENDED):
        if label in values:
            continue
        total = acb(0)
        for old, w in step.stencil(label).items():
            if old not in values:
                raise CheckFailure(f"extending the eigenvector to {label} needs {old}, not closer to the centre")
            if not values[old].is_zero():
                total += values[old] * w.ball()
        values[label] = total * inverse if not total.is_zero() else acb(0)
    return values


class MapPieces:
    """The pieces of Phi = (f_a, f_c) over the ring cells, from the checker's eigenvectors and regular pieces."""

    def __init__(self, cx: Complex, f_a: dict[Label, acb], f_c: dict[Label, acb]) -> None:
        self.cx = cx
        self.f_a = f_a
        self.f_c = f_c
        self.pieces = regular_pieces(cx.triangular)

    def value(self, values: dict[Label, acb], sector: int, x: int, y: int) -> acb:
        """The (mirror-extended) net at the chart-``sector`` point (x, y)."""
        cx = self.cx
        label = cx.label(sector, x, y)
        if label is not None:
            return _get(values, label)
        x0, y0 = x, y
        for _ in range(sector):
            x0, y0 = cx.down(x0, y0)
        if y0 == -1 and x0 >= 1:
            return self._ghost(values, x0, identity=True)
        x1, y1 = x, y
        for _ in range(cx.k - 1 - sector):
            x1, y1 = cx.up(x1, y1)
        if x1 == -1 and y1 >= 1:
            return self._ghost(values, y1, identity=False)
        raise CheckFailure(f"the template point ({x}, {y}) of sector {sector} lies beyond the first ghost row")

    def _ghost(self, values: dict[Label, acb], x: int, identity: bool) -> acb:
        """The ghost point one row beyond spoke 0 at chart-0 position (x, -1) (or its mirror beyond spoke k)."""
        cx = self.cx

        def at(px: int, py: int) -> acb:
            label = cx.label(0, px, py)
            if label is None:
                raise CheckFailure(f"the mirror of a ghost point, ({px}, {py}), lies outside R_{cx.k}")
            return _get(values, label if identity else cx.reflect(label))

        if cx.triangular:
            return at(x - 1, 0) + at(x, 0) - at(x - 1, 1)
        return 2 * at(x, 0) - at(x, 1)

    def piece(self, sector: int, cell: Cell) -> Poly:
        """f_a + i f_c over ``cell`` of ``sector`` in the cell's local coordinates (a complex polynomial: the
        convention of rigsub.check.charmap.MapClaims)."""
        scaled = tuple((U * x, U * y) for x, y in cell)
        poly: Poly = {}
        for (dx, dy), phi in self.pieces.basis(scaled).items():
            if dx % U or dy % U:
                raise CheckFailure("a regular piece's control point is not a lattice point")
            x, y = cell[0][0] + dx // U, cell[0][1] + dy // U
            value = acb(self.value(self.f_a, sector, x, y).real, self.value(self.f_c, sector, x, y).real)
            poly = poly_add(poly, {key: value * w for key, w in phi.items()})
        return poly


def bernstein(poly: Poly, triangular: bool) -> list[Any]:
    """The Bernstein coefficients of a piece on its whole cell (triangles: degree 4, (i, j) descending; squares:
    bicubic, row-major with the first index along the chart's x)."""
    if triangular:
        return triangle_bernstein(
            poly, 4, [(Fraction(0), Fraction(0)), (Fraction(1), Fraction(0)), (Fraction(0), Fraction(1))]
        )
    return square_bernstein(poly, 3, 3, (Fraction(0), Fraction(0)), (Fraction(1), Fraction(1)))


def _get(values: dict[Label, acb], label: Label) -> acb:
    found = values.get(label)
    if found is None:
        raise CheckFailure(f"the eigenvector has no entry at {list(label)} (it is extended to N_{EXTENDED})")
    return found


__all__ = ["CENTRE", "RING", "MapPieces", "bernstein", "enclose", "extend", "fundamental_sectors", "ring_cells"]
