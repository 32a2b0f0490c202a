"""The claims about the characteristic map, re-derived by the checker from its own rows and pieces: lambda's
eigenvector enclosed again (Krawczyk) on the definition's rows or, when proved exactly, the kept rules' (check.kept);
the ring 2^k Omega derived (check.ring); the normalised segment recomputed from the checker's own pieces and compared
with the recorded Bézier data; every recorded proof about the map re-derived whatever its truth (sign trees,
witnesses, winding pieces, the exact zero, the cone test), and the map's outcome by the shared rule
(rigsub.kernel.outcome; umlauf2000 §2-4, Cor. 4.3, umlauf2003 Thm 1)."""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from typing import Any

from flint import acb, acb_poly, fmpq

from rigsub.check.algebra import Matrix
from rigsub.check.charmap import MapClaims
from rigsub.check.cones import verify_cones
from rigsub.check.eigen import Root
from rigsub.check.eigenvector import verified_eigenvector
from rigsub.check.enclosures import inside
from rigsub.check.exact_zero import verify_exact_zero
from rigsub.check.geometry import Cell, local_coordinates
from rigsub.check.kept import keeps_eigenvector
from rigsub.check.lattice import CENTRE, U
from rigsub.check.neighbourhood import Neighbourhood, exact
from rigsub.check.pieces import RegularPieces, poly_add, poly_eval, regular_pieces
from rigsub.check.report import CheckFailure
from rigsub.check.ring import Outward, ring, scale_of, smallest_scale, stated_template_point
from rigsub.check.ring import name as ring_name
from rigsub.check.rotation import RotationBlocks
from rigsub.check.winding import verify_winding
from rigsub.kernel.errors import Undecided
from rigsub.kernel.limits import MAX_RING_SCALE
from rigsub.kernel.model import Certificate
from rigsub.kernel.outcome import MapOutcome, combine
from rigsub.kernel.vocabulary import Verdict


class MapStage:
    """The map stage of one check: ``verify(lambda)`` re-derives every recorded claim about the characteristic map
    and returns the map's outcome. The exact state (rows, pieces) lasts the whole check; the ball state (the
    eigenvector's enclosure) is set again at each precision. What it verified is appended to ``verified``."""

    def __init__(
        self,
        certificate: Certificate,
        blocks: RotationBlocks,
        exact_block: Callable[[int], Matrix],
        space: Neighbourhood,
        kept: tuple[Neighbourhood, RotationBlocks] | None,
        verified: list[str],
    ) -> None:
        self.c = certificate
        self.n = certificate.valence
        self.blocks = blocks
        self.exact_block = exact_block
        self.space = space
        self.kept = kept
        """The rules the definition keeps the eigenvectors of, with their blocks (scheme.definition.keeps)."""
        self.order = space.sector_order()
        self.verified = verified
        self.map_space = space
        """The rows the map is checked on: the definition's, or the kept rules' (``_map_rules``)."""
        self.outward = Outward(space)
        self.scale = 0
        """k of the ring 2^k Omega (set by ``_ring_cells``)."""
        self._pieces: RegularPieces | None = None
        self.entries: dict[tuple[int, int], acb] = {}
        """The verified enclosure of lambda's eigenvector at the sector-0 points (set by the eigenvector stage; the
        outward extension adds points beyond the neighbourhood)."""
        self.lam: acb | None = None
        """lambda's ball, set with ``entries``."""

    def verify(self, lam: Root) -> MapOutcome:
        """Every recorded claim about the map of ``lam``'s eigenvector re-derived (CheckFailure on the first that
        does not hold); the outcome the re-derived proofs give, by the shared rule (rigsub.kernel.outcome)."""
        c = self.c
        char, cones, vector_data = c.characteristic_map, c.cones, c.eigenvector
        if c.claim.verdict is not Verdict.INCONCLUSIVE and (vector_data is None or (char is None and cones is None)):
            raise CheckFailure(f"a {c.claim.verdict.value} certificate without characteristic-map or cone data")
        if char is not None and vector_data is None:
            raise CheckFailure("characteristic_map is recorded without the eigenvector it is made of")
        if vector_data is not None:
            self._map_is_defined(lam)
            self._map_rules(vector_data.kept, lam)
            self._eigenvector(vector_data, lam)
        jacobian = derivative = winding = None
        zero = False
        if char is not None:
            cells = self._ring_cells()
            claims = self._segment(char, cells)
            if char.regularity is not None:
                jacobian = claims.verify_regularity(char.regularity)
            if char.cor_4_3 is not None:
                derivative = claims.verify_cor_4_3(char.cor_4_3)
            if char.winding is not None:
                winding = verify_winding(claims, char.winding)
            self.verified.extend(claims.verified)
            if char.exact_zero is not None:
                assert vector_data is not None
                block1 = self.exact_block(self.blocks.subdominant_block)
                labels = list(vector_data.labels)
                self.verified.append(
                    verify_exact_zero(
                        char.exact_zero, self.map_space, block1, lam, labels, self.order, cells, self.outward
                    )
                )
                zero = True
        cone_truth = None
        if cones is not None:
            result = verify_cones(cones, self.map_space, self._control, c.depth)
            if result.condition_problem is not None:
                raise CheckFailure(result.condition_problem)
            cone_truth = result.truth
            self.verified.append(result.note)
        return combine(jacobian, derivative, winding, cone_truth, zero)

    def _map_is_defined(self, lam: Root) -> None:
        """With tuning in blocks 1 or n-1, lambda must provably differ from every eigenvalue the tuning introduced:
        only then is its eigenvector one of the untuned S (p(B) v = p(lambda) v = lambda v), refined around the
        ring by the untuned regular rows."""
        for i, item in enumerate(self.c.scheme.definition.tuning):
            if item.block % self.n not in self.blocks.orbit(self.blocks.subdominant_block):
                continue
            target = acb_poly([exact(x, self.n, "tuning").ball() for x in item.target])
            try:
                replaced = list(target.roots())
            except ValueError:
                raise Undecided("the roots replaced by tuning are not isolated") from None
            for x in replaced:
                image = sum((exact(y, self.n, "tuning").ball() * x**k for k, y in enumerate(item.image)), acb(0))
                if any(lam.ball.overlaps(v) for v in (image, image.conjugate())):
                    raise CheckFailure(
                        f"scheme.definition.tuning[{i}]: lambda may be an eigenvalue put into block 1 by tuning, so "
                        "its map is not the regular-part map the certificate records"
                    )

    def _map_rules(self, kept: bool, lam: Root) -> None:
        """The rows the map is checked on: the kept rules' when the eigenvector is recorded as kept and the checker
        proves it exactly (check.kept), else the definition's own."""
        if not kept:
            self.map_space = self.space
            self.outward = Outward(self.space)
            return
        if self.kept is None:
            raise CheckFailure("eigenvector.kept is true, but the definition keeps no rules (scheme.definition.keeps)")
        space, blocks = self.kept
        j = self.blocks.subdominant_block
        if not keeps_eigenvector(self.exact_block(j), blocks.exact(j), lam):
            raise CheckFailure(
                "eigenvector.kept is true, but lambda's eigenvector is not that of scheme.definition.keeps: block 1 "
                "of the two rule sets differs on it"
            )
        self.map_space = space
        self.outward = Outward(space)
        self.verified.append(
            "lambda's eigenvector is exactly that of the kept rules (block 1 agrees on it, exactly): the map is theirs"
        )

    def _eigenvector(self, data: Any, lam: Root) -> None:
        if data.block != 1:
            raise CheckFailure(f"eigenvector.block is {data.block}, but lambda and its eigenvector are in block 1")
        labels = list(data.labels)
        if sorted(labels) != self.order:
            raise CheckFailure("eigenvector.labels are not the sector-0 points of the neighbourhood")
        if len(data.entries) != len(labels):
            raise CheckFailure(f"eigenvector.entries holds {len(data.entries)} entries for {len(labels)} labels")
        if data.index >= len(labels):
            raise CheckFailure(f"eigenvector.index {data.index} names no entry")
        mine = {p: i for i, p in enumerate(self.order)}
        start = [acb(0)] * len(self.order)
        for p, v in zip(labels, data.entries, strict=True):
            start[mine[p]] = v
        vector = verified_eigenvector(self.blocks.ball(1), lam.ball, mine[labels[data.index]], start)
        for i, (p, v) in enumerate(zip(labels, data.entries, strict=True)):
            inside(v, vector[mine[p]], f"eigenvector.entries[{i}] (at {list(p)})")
        self.entries = {p: vector[mine[p]] for p in self.order}
        self.lam = lam.ball
        self.verified.append("the eigenvector enclosure verified (Krawczyk), the recorded one holds it")

    def _control(self, x: int, y: int) -> acb:
        """The characteristic map's control point at chart-0 point (x, y): omega^s times the block-1 entry; beyond
        the neighbourhood the entry of the whole net's eigenvector (rigsub.check.ring.Outward)."""
        label = self.map_space.grid.canon(0, x, y)
        if label == CENTRE:
            return acb(0)
        s, px, py = label
        if (px, py) not in self.entries:
            if self.lam is None:
                raise CheckFailure("characteristic map data without a verified eigenvector (eigenvector)")
            self.outward.balls(self.entries, self.lam, {(px, py)})
        return self.entries[(px, py)] * _zeta(self.n, s)

    def _regular_pieces(self) -> RegularPieces:
        """The regular pieces of the certificate's definition (looked up once per check)."""
        if self._pieces is None:
            self._pieces = regular_pieces(self.c.scheme.definition)
        return self._pieces

    def _template(self, cell: Cell) -> list[tuple[int, int]]:
        """The chart-0 control points of the checker's own piece over ``cell``."""
        pieces = self._regular_pieces()
        return [(cell[0][0] + dx, cell[0][1] + dy) for dx, dy in pieces.basis(cell)]

    def check_recorded_ring(self) -> None:
        """The recorded ring is part of the definition, whatever the verdict: it must be 2^k Omega for the smallest k
        whose refined templates avoid every stated row of the rules the map is proved on (the kept rules' when the
        definition keeps some, as the producer records it), or Omega when no ring 2^k Omega (k <= MAX_RING_SCALE)
        does. A certificate without a map (refuted, undecided) is held to it too: a field the checker neither
        derives nor refuses would let two certificates of one scheme differ."""
        if self.c.scheme.definition.patches is not None:
            self._compare_ring(self.kept[0] if self.kept is not None else self.space, without=0)

    def _compare_ring(self, space: Neighbourhood, without: int | None) -> int | None:
        """The recorded ring's k, which must be the smallest whose refined templates avoid every stated row of
        ``space``'s rules, or ``without`` when no ring does (None: there must be one); CheckFailure otherwise."""
        definition = self.c.scheme.definition
        assert definition.patches is not None
        recorded = scale_of(list(definition.patches.ring_cells), definition.lattice.value)
        if recorded is None:
            raise CheckFailure(
                "scheme.definition.patches.ring_cells: the ring cells are not the segment domain Omega nor a ring "
                f"2^k Omega (k <= {MAX_RING_SCALE})"
            )
        scale, _ = smallest_scale(space, self._template)
        if recorded == (without if scale is None else scale):
            return scale
        spoiler = stated_template_point(space, self._template, ring(definition.lattice.value, recorded))
        if spoiler is not None:
            smallest = (
                f"the smallest ring that avoids them is {ring_name(scale)}"
                if scale is not None
                else (f"no ring 2^k Omega with k <= {MAX_RING_SCALE} avoids them")
            )
            raise CheckFailure(
                f"scheme.definition.patches.ring_cells is {ring_name(recorded)}: a control point of the ring "
                f"refined once, {spoiler}, is not beyond the stated rows (its refinement may use one): the Bézier "
                f"pieces of the regular part are not the characteristic map there ({smallest})"
            )
        assert scale is not None
        raise CheckFailure(
            f"scheme.definition.patches.ring_cells is {ring_name(recorded)}, but the smallest ring whose refined "
            f"control points have regular rows is {ring_name(scale)}"
        )

    def _ring_cells(self) -> list[Cell]:
        """The recorded ring, which must be 2^k Omega for the smallest k whose refined templates avoid every stated
        row (derived here; rigsub.check.ring): only there are the regular pieces the characteristic map."""
        patches = self.c.scheme.definition.patches
        if patches is None:
            raise CheckFailure("a certificate with Bézier data needs polynomial pieces (scheme.definition.patches)")
        scale = self._compare_ring(self.map_space, without=None)
        assert scale is not None
        self.scale = scale
        return list(patches.ring_cells)

    def _segment(self, char: Any, cells: list[Cell]) -> MapClaims:
        """The normalised segment from the checker's own pieces and eigenvector, compared with the recorded one."""
        patches = self.c.scheme.definition.patches
        assert patches is not None
        pieces = self._regular_pieces()
        raw = []
        for cell in cells:
            poly: dict[tuple[int, int], Any] = {}
            for (dx, dy), phi in pieces.basis(cell).items():
                value = self._control(cell[0][0] + dx, cell[0][1] + dy)
                poly = poly_add(poly, {k: value * w for k, w in phi.items()})
            raw.append(poly)
        anchor = _at_point(cells, raw, (2**self.scale * U, 2**self.scale * U))
        if anchor.contains(0):
            raise Undecided("the map at the bisector point is not provably nonzero")
        factor = anchor.conjugate()
        inside(char.normalisation, factor, "characteristic_map.normalisation")
        maps = [{k: v * factor for k, v in poly.items()} for poly in raw]
        degree: Any = patches.degree[0] if len(patches.degree) == 1 else list(patches.degree)
        claims = MapClaims(cells, maps, degree, self.c.depth, self.n)
        if len(char.patches) != len(cells):
            raise CheckFailure(
                f"characteristic_map.patches: {len(char.patches)} patches recorded, the ring has {len(cells)}"
            )
        for k, (cell, poly, item) in enumerate(zip(cells, maps, char.patches, strict=True)):
            where = f"characteristic_map.patches[{k}]"
            if item.cell != cell:
                raise CheckFailure(f"{where}.cell is not the ring's cell {k}")
            mine = claims.bernstein(k, poly, ())
            if len(item.bezier) != len(mine):
                raise CheckFailure(f"{where}.bezier holds {len(item.bezier)} coefficients, not {len(mine)}")
            for i, (theirs, own) in enumerate(zip(item.bezier, mine, strict=True)):
                inside(theirs, own, f"{where}.bezier[{i}]")
        self.verified.append(pieces.proved_convergent())
        self.verified.append(f"characteristic map recomputed from the checker's own pieces ({len(cells)} patches)")
        return claims


def _zeta(n: int, s: int) -> acb:
    """zeta_n^s at the working precision."""
    return acb(fmpq(2 * (s % n), n)).exp_pi_i() if s % n else acb(1)


def _at_point(cells: list[Cell], polys: list[Any], point: tuple[int, int]) -> acb:
    for cell, poly in zip(cells, polys, strict=True):
        if point in cell:
            s, t = local_coordinates(cell, (Fraction(point[0]), Fraction(point[1])))
            return poly_eval(poly, s, t)
    raise CheckFailure("no ring cell has the bisector point as a corner")


__all__ = ["MapStage"]
