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

from flint import acb, acb_mat, arb, arb_mat, ctx, fmpq

from rigsub.check.algebra import Matrix, rank
from rigsub.check.boundary.complex import CENTRE, Complex, Label
from rigsub.check.boundary.reflection import full_vector
from rigsub.check.boundary.rules import Refinement, solve
from rigsub.check.eigen import components
from rigsub.check.lattice import U
from rigsub.check.numbers import ONE, ZERO, Num
from rigsub.check.pieces import (
    Poly,
    RegularPieces,
    _line_collocation_inverse,
    _tri_collocation_inverse,
    poly_add,
    square_bernstein,
    triangle_bernstein,
)
from rigsub.check.report import CheckFailure
from rigsub.kernel.encoding import ExactValue
from rigsub.kernel.errors import Undecided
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
    """A definition holding only the regular Loop or Catmull–Clark rules, as rigsub.check.pieces reads them."""

    def q(text: str) -> ExactValue:
        p, _, d = text.partition("/")
        return ExactValue(1, (fmpq(int(p), int(d or 1)),))

    degree: tuple[int, ...]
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


def enclose(
    part_ball: acb_mat,
    part_labels: list[Label],
    eigenvalue: acb,
    normalised: Label,
    hint: dict[Label, acb],
) -> list[acb]:
    """The real part eigenvector with entry ``normalised`` = 1, proved for every eigenvalue in the (real) ball by
    Krawczyk's operator: with B = part - lambda I, one row dropped and v[normalised] = 1, K(X) = x~ - C(A x~ - b) +
    (I - C A)(X - x~) strictly inside X proves a unique solution in X (then v[normalised] != 0 for the true
    eigenvector, which is that solution); K is applied again to tighten. x~ is a Newton step from the recorded
    entries (a proposal only). Undecided when the inclusion fails at this precision."""
    if normalised not in part_labels:
        raise CheckFailure(f"the normalised label {list(normalised)} is not a coordinate of its reflection part")
    m = len(part_labels)
    index = part_labels.index(normalised)
    lam = eigenvalue.real
    shifted = arb_mat([[part_ball[i, j].real - (lam if i == j else 0) for j in range(m)] for i in range(m)])
    others = [c for c in range(m) if c != index]
    start = [hint.get(part_labels[c], acb(0)).real for c in others]
    for dropped in [index, *others]:
        rows = [r for r in range(m) if r != dropped]
        a = arb_mat([[shifted[r, c] for c in others] for r in rows])
        b = arb_mat([[-shifted[r, index]] for r in rows])
        n = m - 1
        mid = arb_mat([[arb(a[i, j].mid()) for j in range(n)] for i in range(n)])
        try:
            inverse = mid.inv()
        except ZeroDivisionError:
            continue
        c = arb_mat([[arb(inverse[i, j].mid()) for j in range(n)] for i in range(n)])
        x_mid = arb_mat([[arb(v.mid())] for v in start])
        for _ in range(2):  # Newton steps from the proposal
            x_mid = x_mid - c * (a * x_mid - b)
            x_mid = arb_mat([[arb(x_mid[i, 0].mid())] for i in range(n)])
        residual = c * (a * x_mid - b)
        contraction = arb_mat(n, n, [arb(int(i == j)) for i in range(n) for j in range(n)]) - c * a
        radius = max((float(abs(residual[i, 0]).upper()) for i in range(n)), default=0.0) * 4
        radius = max(radius, 2.0 ** (-int(ctx.prec) + 20))
        for _ in range(6):
            box = arb_mat([[x_mid[i, 0] + arb(0, radius)] for i in range(n)])
            image = x_mid - residual + contraction * (box - x_mid)
            if all(box[i, 0].contains_interior(image[i, 0]) for i in range(n)):
                for _ in range(2):
                    image = x_mid - residual + contraction * (image - x_mid)
                vector = [acb(1)] * m
                for i, col in enumerate(others):
                    vector[col] = acb(image[i, 0])
                return vector
            radius *= 16
    raise Undecided("the eigenvector enclosure does not verify (Krawczyk inclusion fails) at this precision")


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


def exact_eigenvector(matrix: Matrix, part_labels: list[Label], value: Num, normalised: Label) -> list[Num]:
    """The exact eigenvector of a simple eigenvalue in Q(zeta_N) of one part, scaled so that the entry at
    ``normalised`` is 1, solved component by component of S's coupling pattern: 0 on every component that does not
    depend on the one component C whose block has the eigenvalue (their blocks minus lambda are nonsingular), a null
    vector of C's block minus lambda on C (exact Gaussian elimination, one entry fixed), then each dependent
    component from the equations (nonsingular blocks). Every eigen-equation is then checked exactly. CheckFailure
    when the eigenvalue is not simple there or the normalised entry is 0."""
    if normalised not in part_labels:
        raise CheckFailure(f"the normalised label {list(normalised)} is not a coordinate of its reflection part")
    m = len(part_labels)
    pattern = [{j for j, x in enumerate(row) if not x.is_zero()} for row in matrix]
    parts = components(pattern)
    owner = {i: n for n, part in enumerate(parts) for i in part}
    singular = [n for n, part in enumerate(parts) if _singular(matrix, part, value)]
    if len(singular) != 1:
        raise CheckFailure("the eigenvalue is not an eigenvalue of exactly one triangular component of its part")
    home = singular[0]
    depends = {n: {owner[j] for i in part for j in pattern[i]} - {n} for n, part in enumerate(parts)}
    downstream = {home}
    changed = True
    while changed:
        changed = False
        for n, needs in depends.items():
            if n not in downstream and needs & downstream:
                downstream.add(n)
                changed = True
    vector = [ZERO] * m
    block = parts[home]
    seed = _null_vector([[matrix[r][c] - (value if r == c else ZERO) for c in block] for r in block])
    for i, v in zip(block, seed, strict=True):
        vector[i] = v
    solved = {n for n in range(len(parts)) if n not in downstream} | {home}
    while len(solved) < len(parts):
        ready = [n for n in range(len(parts)) if n not in solved and depends[n] <= solved]
        if not ready:
            raise CheckFailure("the components of the part are not triangular (checker defect)")
        for n in ready:
            part = parts[n]
            system = []
            for r in part:
                rhs = ZERO
                for c in pattern[r]:
                    if owner[c] != n and not vector[c].is_zero():
                        rhs = rhs - matrix[r][c] * vector[c]
                system.append([matrix[r][c] - (value if r == c else ZERO) for c in part] + [rhs])
            solution = solve(system)
            if solution is None:
                raise CheckFailure("a dependent component's block minus lambda is singular (checker defect)")
            for i, v in zip(part, solution, strict=True):
                vector[i] = v
            solved.add(n)
    pivot = vector[part_labels.index(normalised)]
    if pivot.is_zero():
        raise CheckFailure(f"the eigenvector cannot be normalised at {list(normalised)} (its entry there is 0)")
    scale = pivot.inverse()
    vector = [v * scale if not v.is_zero() else v for v in vector]
    for r in range(m):
        total = ZERO - value * vector[r]
        for c in pattern[r]:
            if not vector[c].is_zero():
                total = total + matrix[r][c] * vector[c]
        if not total.is_zero():
            raise CheckFailure("the eigenvector does not solve the eigen-equations exactly (checker defect)")
    return vector


def _singular(matrix: Matrix, part: list[int], value: Num) -> bool:
    shifted = [[matrix[r][c] - (value if r == c else ZERO) for c in part] for r in part]
    return rank(shifted) < len(part)


def _null_vector(shifted: Matrix) -> list[Num]:
    """A nonzero exact null vector of a square matrix of corank 1 (one entry fixed to 1, the rest solved)."""
    n = len(shifted)
    if n == 1:
        return [ONE]
    for fixed in range(n):
        others = [c for c in range(n) if c != fixed]
        for dropped in range(n):
            rows = [r for r in range(n) if r != dropped]
            system = [[shifted[r][c] for c in others] + [ZERO - shifted[r][fixed]] for r in rows]
            solution = solve(system)
            if solution is None:
                continue
            vector = [ONE] * n
            for c, v in zip(others, solution, strict=True):
                vector[c] = v
            return vector
    raise CheckFailure("the eigenvalue's block has no one-dimensional null space")


def extend_exact(
    cx: Complex,
    step: Refinement,
    labels: list[Label],
    part_labels: list[Label],
    part_vector: list[Num],
    symmetric: bool,
    value: Num,
) -> dict[Label, Num]:
    """``extend`` in exact arithmetic (the eigenvalue and the eigenvector in Q(zeta_N)): exact zeros need no proof."""
    found = dict(zip(part_labels, part_vector, strict=True))
    values: dict[Label, Num] = {}
    for label in labels:
        if label in found:
            values[label] = found[label]
        elif cx.reflect(label) == label:
            values[label] = ZERO
        else:
            mirrored = found[cx.reflect(label)]
            values[label] = mirrored if symmetric else ZERO - mirrored
    inverse = value.inverse()
    for label in cx.ring(EXTENDED):
        if label in values:
            continue
        total = ZERO
        for old, w in step.stencil(label).items():
            if old not in values:
                raise CheckFailure(f"extending the eigenvector to {label} needs {old}, not closer to the centre")
            if not values[old].is_zero():
                total = total + values[old] * w
        values[label] = total * inverse
    return values


class MapPieces:
    """The pieces of Phi = (f_a, f_c) over the ring cells, from the checker's eigenvectors and regular pieces. Each
    piece is first a combination of R_k's labels with exact rational basis polynomials (the ghost points expanded
    exactly), so that combinations that vanish identically (a boundary edge's curve from interior points) are exact
    zeros before any ball is formed."""

    def __init__(
        self,
        cx: Complex,
        f_a: dict[Label, acb],
        f_c: dict[Label, acb],
        exact: tuple[dict[Label, Num] | None, dict[Label, Num] | None] = (None, None),
    ) -> None:
        self.cx = cx
        self.f_a = f_a
        self.f_c = f_c
        self.exact = exact
        self.pieces = regular_pieces(cx.triangular)
        self._bases: dict[tuple[int, Cell], dict[Label, dict[tuple[int, int], Any]]] = {}

    def weights(self, sector: int, x: int, y: int) -> dict[Label, int]:
        """The (mirror-extended) net at the chart-``sector`` point (x, y) as integer weights of R_k's labels."""
        cx = self.cx
        label = cx.label(sector, x, y)
        if label is not None:
            return {label: 1}
        x0, y0 = x, y
        for _ in range(sector):
            x0, y0 = cx.down(x0, y0)
        if y0 == -1 and x0 >= 1:
            return self._ghost(x0, identity=True)
        x1, y1 = x, y
        for _ in range(cx.k - 1 - sector):
            x1, y1 = cx.up(x1, y1)
        if x1 == -1 and y1 >= 1:
            return self._ghost(y1, identity=False)
        raise CheckFailure(f"the template point ({x}, {y}) of sector {sector} lies beyond the first ghost row")

    def _ghost(self, x: int, identity: bool) -> dict[Label, int]:
        """The ghost point one row beyond spoke 0 at chart-0 position (x, -1) (or its mirror beyond spoke k)."""
        cx = self.cx

        def at(px: int, py: int) -> Label:
            label = cx.label(0, px, py)
            if label is None:
                raise CheckFailure(f"the mirror of a ghost point, ({px}, {py}), lies outside R_{cx.k}")
            return label if identity else cx.reflect(label)

        terms = (
            [(at(x - 1, 0), 1), (at(x, 0), 1), (at(x - 1, 1), -1)] if cx.triangular else [(at(x, 0), 2), (at(x, 1), -1)]
        )
        out: dict[Label, int] = {}
        for label, w in terms:
            out[label] = out.get(label, 0) + w
        return out

    def label_basis(self, sector: int, cell: Cell) -> dict[Label, dict[tuple[int, int], Any]]:
        """Label -> its exact basis polynomial over ``cell`` (ghost points expanded; vanishing ones dropped)."""
        key = (sector, cell)
        if key not in self._bases:
            self._bases[key] = self._label_basis(sector, cell)
        return self._bases[key]

    def _label_basis(self, sector: int, cell: Cell) -> dict[Label, dict[tuple[int, int], Any]]:
        scaled = tuple((U * x, U * y) for x, y in cell)
        exact: dict[Label, dict[tuple[int, int], Any]] = {}
        for (dx, dy), phi in self.pieces.basis(scaled).items():
            if dx % U or dy % U:
                raise CheckFailure("a regular piece's control point is not a lattice point")
            for label, w in self.weights(sector, cell[0][0] + dx // U, cell[0][1] + dy // U).items():
                exact[label] = poly_add(exact.get(label, {}), phi, w)
        out = {}
        for label, basis in exact.items():
            basis = {key: c for key, c in basis.items() if c != 0}
            if basis:
                out[label] = basis
        return out

    def piece(self, sector: int, cell: Cell) -> Poly:
        """f_a + i f_c over ``cell`` of ``sector`` in the cell's local coordinates (a complex polynomial: the
        convention of rigsub.check.charmap.MapClaims)."""
        poly: Poly = {}
        for label, basis in self.label_basis(sector, cell).items():
            value = acb(_get(self.f_a, label).real, _get(self.f_c, label).real)
            if value.is_zero():
                continue
            poly = poly_add(poly, {key: value * c for key, c in basis.items()})
        return poly

    def exact_bernstein(self, sector: int, cell: Cell, component: int) -> list[Num] | None:
        """The exact Bernstein coefficients of one component (when its eigenvector is exact), else None."""
        values = self.exact[component]
        if values is None:
            return None
        out: list[Num] | None = None
        for label, basis in self.label_basis(sector, cell).items():
            value = values[label]
            if value.is_zero():
                continue
            coefficients = exact_bernstein(basis, self.cx.triangular)
            terms = [value * Num.rational(c) if c != 0 else ZERO for c in coefficients]
            out = terms if out is None else [a + b for a, b in zip(out, terms, strict=True)]
        if out is None:
            return [ZERO] * (15 if self.cx.triangular else 16)
        return out


_EXACT_BERNSTEIN: dict[tuple[bool, tuple[tuple[tuple[int, int], str], ...]], list[fmpq]] = {}
_EXACT_BERNSTEIN_LIMIT = 4096


def exact_bernstein(poly: dict[tuple[int, int], Any], triangular: bool) -> list[fmpq]:
    """Bernstein coefficients of a rational polynomial on the whole cell, exactly, in ``bernstein``'s order:
    collocation at the principal lattice and the exact inverse collocation matrix (cached: the ring's cells share
    their basis polynomials up to translation)."""
    key = (triangular, tuple(sorted((k, str(c)) for k, c in poly.items())))
    found = _EXACT_BERNSTEIN.get(key)
    if found is None:
        if len(_EXACT_BERNSTEIN) >= _EXACT_BERNSTEIN_LIMIT:
            _EXACT_BERNSTEIN.clear()
        found = _EXACT_BERNSTEIN[key] = _exact_bernstein(poly, triangular)
    return found


def _exact_bernstein(poly: dict[tuple[int, int], Any], triangular: bool) -> list[fmpq]:

    def at(s: fmpq, t: fmpq) -> fmpq:
        return sum((fmpq(c) * s**i * t**j for (i, j), c in poly.items()), fmpq(0))

    if triangular:
        d = 4
        nodes = [(fmpq(j, d), fmpq(d - i - j, d)) for i in range(d, -1, -1) for j in range(d - i, -1, -1)]
        values = [at(s, t) for s, t in nodes]
        inverse = _tri_collocation_inverse(d)
        return [sum((w * v for w, v in zip(row, values, strict=True)), fmpq(0)) for row in inverse]
    d = 3
    grid = [[at(fmpq(i, d), fmpq(j, d)) for j in range(d + 1)] for i in range(d + 1)]
    line = _line_collocation_inverse(d)
    rows = [[sum((line[r][m] * grid[m][j] for m in range(d + 1)), fmpq(0)) for j in range(d + 1)] for r in range(d + 1)]
    return [sum((line[c][m] * rows[r][m] for m in range(d + 1)), fmpq(0)) for r in range(d + 1) for c in range(d + 1)]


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
