"""Re-derive every claim of a certificate; never trust its recorded verdict.

Order of the checks: schema and definition hash; the subdivision matrix
rebuilt from the definition with exact invariance, affine and symmetry
checks; every recorded eigenvalue verified (Pellet discs covering each
block); the spectral conditions (or the refutation) from those discs; lambda
and the eigenvector enclosed again (Krawczyk); the characteristic map
recomputed from the checker's own polynomial pieces and compared with the
recorded Bézier data; every sign leaf of the recorded trees re-proved; the
winding pieces re-proved.
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from rigsub.check.cones import RING, in_cell, verify_cones
from rigsub.check.exact_blocks import apply_tuning, charpoly, evaluate, exact_block, rank, root_order, zeta_power
from rigsub.check.lattice import CENTRE, U
from rigsub.check.numbers import ZERO, Num
from rigsub.check.pieces import (
    chart_derivatives,
    line_bernstein,
    poly_add,
    poly_eval,
    poly_mul,
    regular_pieces,
    square_bernstein,
    triangle_bernstein,
)
from rigsub.check.rebuild import CheckFailure, Rebuild, check_structure
from rigsub.check.spectral import Disc, FourierBlocks, krawczyk_root, sector_order, verify_block
from rigsub.check.vector import verified_eigenvector
from rigsub.core.balls import acb, acb_poly, arb, fmpq, precision
from rigsub.core.schema import SchemaError, dumps, loads, read_complex, read_real
from rigsub.core.schema import field as need
from rigsub.core.truth import Truth

GUARD_BITS = 64
VERDICTS = ("certified", "refuted", "inconclusive")


@dataclass(frozen=True)
class CheckReport:
    """The checker's answer for one certificate: ok, the verdict that was re-derived, and the reasons."""

    ok: bool
    verdict: str | None
    scheme: str | None
    valence: int | None
    reasons: tuple[str, ...]
    seconds: float = 0.0
    verified: tuple[str, ...] = field(default=())

    def to_json(self) -> dict[str, Any]:
        return {
            "ok": self.ok,
            "verdict": self.verdict,
            "scheme": self.scheme,
            "valence": self.valence,
            "reasons": list(self.reasons),
            "verified": list(self.verified),
            "seconds": round(self.seconds, 4),
        }


Cell = tuple[tuple[int, int], ...]


def _pair(p: Any) -> tuple[int, int]:
    if not isinstance(p, list) or len(p) != 2:
        raise SchemaError(f"expected a point [x, y], got {p!r}")
    return int(p[0]), int(p[1])


def _local(cell: Cell, point: tuple[Fraction, Fraction]) -> tuple[Fraction, Fraction]:
    """Local affine coordinates (s, t) of a chart point in a cell (corner 0 + s a + t b)."""
    (x0, y0), a, b = cell[0], cell[1], cell[-1]
    px, py = point[0] - x0, point[1] - y0
    if len(cell) == 4:
        return px / U, py / U
    ax, ay, bx, by = a[0] - x0, a[1] - y0, b[0] - x0, b[1] - y0
    det = Fraction(ax * by - ay * bx)
    return (px * by - py * bx) / det, (ax * py - ay * px) / det


def _disc_ball(disc: Disc) -> acb:
    return acb(arb(disc.centre.real, disc.radius), arb(disc.centre.imag, disc.radius))


def check_certificate(data: dict[str, Any] | str) -> CheckReport:
    """Verify a certificate (parsed JSON or its text). Bad input is a failed check with the reason, never an error."""
    start = time.perf_counter()
    scheme = valence = verdict = None
    try:
        certificate = loads(data) if isinstance(data, str) else loads(dumps(data))
        scheme = str(need(certificate, "scheme", "name"))
        valence = int(need(certificate, "valence"))
        verdict = str(need(certificate, "claim", "verdict"))
        if verdict not in VERDICTS:
            raise SchemaError(f"unknown verdict {verdict!r} (accepted: {', '.join(VERDICTS)})")
        verified = _Checker(certificate).run()
        return CheckReport(True, verdict, scheme, valence, (), time.perf_counter() - start, tuple(verified))
    except (
        SchemaError,
        CheckFailure,
        ValueError,
        TypeError,
        KeyError,
        IndexError,
        ZeroDivisionError,
        AttributeError,
        RecursionError,
    ) as err:
        kind = (
            "malformed certificate"
            if isinstance(err, (SchemaError, TypeError, KeyError, IndexError, AttributeError, RecursionError))
            else "check failed"
        )
        return CheckReport(False, verdict, scheme, valence, (f"{kind}: {err}",), time.perf_counter() - start)


class _Checker:
    def __init__(self, certificate: dict[str, Any]) -> None:
        self.c = certificate
        self.verified: list[str] = []

    def run(self) -> list[str]:
        c = self.c
        definition = need(c, "scheme", "definition")
        digest = hashlib.sha256(dumps(definition).encode()).hexdigest()
        if digest != need(c, "scheme", "sha256"):
            raise CheckFailure("the scheme definition does not match its SHA-256")
        self.n = int(need(definition, "valence"))
        if self.n != int(need(c, "valence")):
            raise CheckFailure("the certificate's valence differs from its scheme definition")
        self.definition = definition
        self.rebuild = Rebuild(definition)
        self.rows = self.rebuild.rows()
        tuning = definition.get("tuning") or []
        if tuning:
            self.rows = apply_tuning(self.rows, self.n, sector_order(self.rows), tuning)
        check_structure(self.rebuild, self.rows)
        self.verified.append(
            f"S rebuilt exactly ({len(self.rows)} points): invariant, affine, rotation/reflection symmetric"
        )
        claim = need(c, "claim", "verdict")
        bits = int(need(c, "precision")) + GUARD_BITS
        with precision(bits):
            spectrum = need(c, "spectrum")
            if spectrum is None:
                if claim != "inconclusive":
                    raise CheckFailure(f"a {claim} certificate without spectral data")
                return self.verified
            self._verify_spectrum(spectrum)
            spectral_claim = need(c, "claim", "checks", "spectrum", "verdict")
            if spectral_claim not in VERDICTS:
                raise SchemaError(f"unknown spectral verdict {spectral_claim!r} (accepted: {', '.join(VERDICTS)})")
            if spectral_claim == "refuted":
                self._verify_spectral_refutation(spectrum)
                if claim != "refuted":
                    raise CheckFailure("the spectrum is refuted but the verdict claimed is " + claim)
                return self.verified
            if spectral_claim != "certified":
                if claim != "inconclusive":
                    raise CheckFailure(f"a {claim} verdict with an undecided spectrum")
                return self.verified
            self._verify_spectral_conditions(spectrum)
            self._verify_curvature(spectrum)
            char = need(c, "characteristic_map")
            cones = need(c, "cones")
            vector_data = need(c, "eigenvector")
            if char is not None and char.get("exact_zero") is not None:
                self._verify_exact_zero(char["exact_zero"])
            if claim == "inconclusive":
                return self.verified
            if vector_data is None or (char is None and cones is None):
                raise CheckFailure(f"a {claim} certificate without characteristic-map or cone data")
            self._verify_map_is_defined()
            self._verify_eigenvector(vector_data)
            regular = injective = Truth.UNKNOWN
            refutation = None
            if char is not None:
                regular, injective, refutation = self._verify_map(char)
            if cones is not None and cones.get("truth") == "true":
                self.verified.append(
                    verify_cones(cones, self.rebuild, self.definition, self._control, self.rebuild.radius)
                )
                if refutation is not None:
                    raise CheckFailure(f"the cone test certifies a map that is refuted ({refutation})")
                regular = injective = Truth.TRUE
            if refutation is not None:
                if claim != "refuted":
                    raise CheckFailure(f"a verified refutation ({refutation}) contradicts the claimed verdict")
                return self.verified
            if claim == "refuted":
                raise CheckFailure("the refutation is not re-derivable from the recorded data")
            if not (regular is Truth.TRUE and injective is Truth.TRUE):
                raise CheckFailure("regularity and injectivity are not both re-derived")
        return self.verified

    # -- spectrum ----------------------------------------------------------------------------------------------
    def _verify_spectrum(self, spectrum: dict[str, Any]) -> None:
        n = self.n
        self.order = sector_order(self.rows)
        recorded = {int(need(b, "block")): b for b in need(spectrum, "blocks")}
        if sorted(recorded) != list(range(n // 2 + 1)):
            raise CheckFailure(f"eigenvalues are recorded for blocks {sorted(recorded)}, expected 0..{n // 2}")
        self.discs: dict[int, list[Disc]] = {}
        self.polys = {}
        self.blocks = {}
        fourier = FourierBlocks(self.rows, n, self.order)
        for j in range(n // 2 + 1):
            block = fourier.block(j)
            poly = block.charpoly()
            values = [
                (read_complex(need(e, "value")), int(need(e, "multiplicity"))) for e in need(recorded[j], "eigenvalues")
            ]
            self.discs[j] = verify_block(poly, values, j)
            self.polys[j] = poly
            self.blocks[j] = block
        self.verified.append(f"all eigenvalues of blocks 0..{n // 2} located in disjoint discs (Pellet)")

    def _all_discs(self) -> list[tuple[int, Disc]]:
        return [(j, d) for j, ds in self.discs.items() for d in ds]

    def _unit_disc(self) -> Disc:
        units = [d for d in self.discs[0] if abs(d.centre - 1) < d.radius]
        if len(units) != 1 or units[0].multiplicity != 1:
            raise CheckFailure("1 is not verified as a simple eigenvalue of block 0")
        return units[0]

    def _lambda(self, spectrum: dict[str, Any]) -> tuple[Disc, arb]:
        """The disc of lambda in block 1 and a real enclosure of lambda.

        Krawczyk's operator on a box symmetric about the real axis proves one
        root there; conjugation maps the box and the roots of block 1's real
        characteristic polynomial (S commutes with the reflection) to
        themselves, so that root is real.
        """
        stored = read_real(need(spectrum, "lambda"))
        candidates = [d for d in self.discs[1] if _disc_ball(d).overlaps(acb(stored))]
        if len(candidates) != 1 or candidates[0].multiplicity != 1:
            raise CheckFailure("the recorded lambda is not a verified simple eigenvalue of block 1")
        disc = candidates[0]
        floor = arb(2) ** (-(int(need(self.c, "precision")) - 16))
        radius = max(disc.radius * 2 + floor, arb(abs(disc.centre.imag).abs_upper()) * 2, key=lambda v: float(v.mid()))
        tight = krawczyk_root(self.polys[1], acb(disc.centre.real.mid()), arb(radius))
        if tight is None:
            raise CheckFailure("lambda is not verified real (Krawczyk on a real-symmetric box fails)")
        value = tight.real
        if not stored.overlaps(value):
            raise CheckFailure("the recorded lambda does not match the verified eigenvalue")
        return disc, value

    def _verify_spectral_conditions(self, spectrum: dict[str, Any]) -> None:
        unit = self._unit_disc()
        disc, lam = self._lambda(spectrum)
        if not lam > 0:
            raise CheckFailure("lambda is not verified positive")
        for j, d in self._all_discs():
            if d is unit or d is disc:
                continue
            if not d.modulus_upper() < 1:
                raise CheckFailure(f"an eigenvalue of block {j} is not verified inside the unit disc")
            if not d.modulus_upper() < lam:
                raise CheckFailure(f"an eigenvalue of block {j} is not verified smaller than lambda in modulus")
        self.lam = lam
        self.lam_disc = disc
        self.unit = unit
        self.verified.append("1 simple; lambda real, positive, simple in blocks 1 and n-1; all others |z| < lambda")

    def _verify_curvature(self, spectrum: dict[str, Any]) -> None:
        """mu (largest modulus after 1 and lambda), the blocks attaining it, the curvature class and p*.

        mu = lambda^2 exactly needs the recorded exact witness: lambda and every
        eigenvalue of modulus mu, each verified a root of its block's
        characteristic polynomial, |z|^2 = lambda^4 exactly, and the Jordan
        structure from exact ranks (bounded: no Jordan block).
        """
        others = [(j, d) for j, d in self._all_discs() if d is not self.unit and d is not self.lam_disc]
        moduli = [(j, d, abs(d.centre) - d.radius, abs(d.centre) + d.radius) for j, d in others]
        if not moduli:
            raise CheckFailure("no eigenvalue besides 1 and lambda")
        low = max((lo for _, _, lo, _ in moduli), key=lambda v: float(v.mid()))  # any disc's bound is one
        cover = moduli[0][3]
        for _, _, _, hi in moduli[1:]:
            cover = cover.union(hi)
        high = arb(cover.upper())  # an upper bound of every modulus
        span = low.union(high)  # mu lies in [low, high]
        mu = read_real(need(spectrum, "mu"))
        if not mu.overlaps(span):
            raise CheckFailure("the recorded mu is not the largest modulus after 1 and lambda")
        attaining = {j for j, _, lo, hi in moduli if not hi < mu and not lo > mu}
        recorded = {int(b) % self.n for b in need(spectrum, "mu_blocks")}
        recorded = {min(b, self.n - b) for b in recorded}
        if attaining != recorded:
            raise CheckFailure(f"mu is attained in blocks {sorted(attaining)}, not the recorded {sorted(recorded)}")
        lam2 = self.lam * self.lam
        curvature = need(spectrum, "curvature")
        p_star = need(spectrum, "p_star")
        if high < lam2:
            found = "flat"
        elif low > lam2:
            found = "divergent"
        else:
            found = self._exact_curvature(need(spectrum, "mu_witness"), [d for _, d, _, _ in moduli])
        if found != curvature:
            raise CheckFailure(f"the curvature class is {found}, not the recorded {curvature}")
        if low > lam2:
            expected = 2 * self.lam.log() / (2 * self.lam.log() - span.log())
            if p_star == "inf" or not read_real(p_star).overlaps(expected):
                raise CheckFailure("the recorded p* is inconsistent with lambda and mu")
        elif p_star != "inf":
            raise CheckFailure("p* must be infinite unless mu > lambda^2")
        self.verified.append(f"mu, its blocks {sorted(attaining)} and the curvature class ({found}) re-derived")

    def _exact_curvature(self, witness: list[dict[str, Any]], discs: list[Disc]) -> str:
        """divergent: one witness of modulus lambda^2 with a Jordan block; bounded: every eigenvalue of modulus mu is
        witnessed, and none has a Jordan block (exact ranks)."""
        if len(witness) < 2 or int(need(witness[0], "block")) != 1:
            raise CheckFailure("mu = lambda^2 is not decided by balls and no exact witness is recorded")
        lam = Num.read(need(witness[0], "value"))
        chi = charpoly(exact_block(self.rows, self.n, 1, self.order))
        if not evaluate(chi, lam).is_zero() or lam != lam.conjugate() or not acb(self.lam).overlaps(lam.ball()):
            raise CheckFailure("the exact lambda of the curvature witness does not verify")
        fourth = lam * lam * lam * lam
        covered = []
        for item in witness[1:]:
            j, x = int(need(item, "block")) % self.n, Num.read(need(item, "value"))
            j = min(j, self.n - j)
            block = exact_block(self.rows, self.n, j, self.order)
            if not evaluate(charpoly(block), x).is_zero() or x * x.conjugate() != fourth:
                raise CheckFailure(f"the exact witness {x.ball()} of block {j} does not have modulus lambda^2")
            home = [d for d in self.discs[j] if abs(x.ball() - d.centre) < d.radius]
            if len(home) != 1:
                raise CheckFailure("an exact mu witness is not in one verified disc")
            shifted = [[a - (x if r == c else ZERO) for c, a in enumerate(row)] for r, row in enumerate(block)]
            if len(block) - rank(shifted) < root_order(charpoly(block), x):
                return "divergent"
            covered.append(home[0])
        for d in discs:
            if d not in covered and not abs(abs(d.centre) - self.lam * self.lam) >= d.radius:
                raise CheckFailure("an eigenvalue of modulus mu has no exact witness")
        return "bounded"

    def _verify_spectral_refutation(self, spectrum: dict[str, Any]) -> None:
        """A refutation is re-derived: an eigenvalue provably too large, or an exact tie verified exactly."""
        unit = self._unit_disc()
        others = [(j, d) for j, d in self._all_discs() if d is not unit]
        if any(abs(d.centre).abs_lower() - d.radius > 1 for _, d in others):
            self.verified.append("refuted: an eigenvalue has modulus > 1")
            return
        cover = self.discs[1][0].modulus_upper()
        for d in self.discs[1][1:]:
            cover = cover.union(d.modulus_upper())
        top = arb(cover.upper())  # an upper bound of every block-1 modulus
        if any(j not in (1,) and (abs(d.centre).abs_lower() - d.radius) > top for j, d in others):
            self.verified.append("refuted: an eigenvalue of another block exceeds block 1's largest (Lemma 3.2)")
            return
        witness = need(spectrum, "exact_witness")
        if witness:
            self._verify_exact_tie(witness)
            return
        raise CheckFailure("the refutation is not re-derivable from the recorded data")

    def _verify_exact_tie(self, witness: list[dict[str, Any]]) -> None:
        """Exact witnesses: each value is a root of its block's characteristic polynomial; the first has the largest
        modulus in block 1; a second value equal to it must be a new occurrence (another block than 1 and n-1, or a
        verified multiple root of block 1), and a second value of the same modulus must be another number."""
        n = self.n
        values = []
        for item in witness:
            j, x = int(need(item, "block")), Num.read(need(item, "value"))
            if not 0 <= j <= n // 2:
                raise CheckFailure(f"an exact witness names block {j}, not one of 0..{n // 2}")
            chi = charpoly(exact_block(self.rows, n, j, self.order))
            if not evaluate(chi, x).is_zero():
                raise CheckFailure(f"the exact witness is not an eigenvalue of block {j}")
            values.append((j, x))
        if not 1 <= len(values) <= 2:
            raise CheckFailure("an exact witness has one or two values")
        (j1, a), (j2, b) = values[0], values[-1]
        home = [d for d in self.discs[1] if abs(a.ball() - d.centre) < d.radius]
        if j1 != 1 or len(home) != 1:
            raise CheckFailure("the exact witness is not an eigenvalue of block 1 in one verified disc")
        top = abs(a.ball())
        tied = [b.ball()] if len(values) == 2 else []
        for d in self.discs[1]:
            if d is home[0] or any(abs(t - d.centre) < d.radius for t in tied):
                continue
            if not d.modulus_upper() < top:
                raise CheckFailure("the exact witness is not proved to be block 1's largest eigenvalue in modulus")
        if len(values) == 1:
            if abs(a.ball()).overlaps(arb(1)) and (a * a.conjugate()) == Num.rational(fmpq(1)):
                self.verified.append(f"refuted exactly: block {j1} has an eigenvalue of modulus 1")
                return
            raise CheckFailure("the exact witness does not refute the spectral conditions")
        if a == b:
            again = j2 not in (1, n - 1) or (j2 == 1 and home[0].multiplicity > 1)
            if not again:
                raise CheckFailure("the exact witness repeats lambda without a second occurrence")
            self.verified.append(f"refuted exactly: lambda is also an eigenvalue of block {j2} (not double)")
        elif b != a.conjugate() and (a * a.conjugate()) == (b * b.conjugate()):
            self.verified.append(f"refuted exactly: block {j2} has another eigenvalue of modulus lambda")
        else:
            raise CheckFailure("the exact witness shows no tie")

    def _verify_exact_zero(self, data: dict[str, Any]) -> None:
        """An exact eigenvector of block 1 and a point where the Jacobian vanishes exactly (the map is not regular)."""
        labels = [_pair(p) for p in need(self.c, "eigenvector", "labels")]
        lam = Num.read(need(data, "lambda"))
        recorded = [Num.read(v) for v in need(data, "eigenvector")]
        index = int(need(data, "index"))
        if sorted(labels) != self.order or len(recorded) != len(labels) or recorded[index] != Num.rational(fmpq(1)):
            raise CheckFailure("the exact eigenvector is malformed")
        by_label = dict(zip(labels, recorded, strict=True))
        vector = [by_label[p] for p in self.order]
        block = exact_block(self.rows, self.n, 1, self.order)
        for i, row in enumerate(block):
            total = Num.rational(fmpq(0)) - lam * vector[i]
            for a, b in zip(row, vector, strict=True):
                total = total + a * b
            if not total.is_zero():
                raise CheckFailure("the exact eigenvector does not satisfy the eigen-equations")
        if not abs(lam.ball() - acb(self.lam)) < arb(2) ** -20:
            raise CheckFailure("the exact eigenvector belongs to another eigenvalue than lambda")
        cells = self._ring_cells()
        k = int(need(data, "patch"))
        cell = cells[k]
        point = _pair(need(data, "point"))
        if not in_cell(cell, Fraction(point[0]), Fraction(point[1])):
            raise CheckFailure(f"the exact zero {point} does not lie in patch {k}")
        grid = self.rebuild.grid
        position = {p: i for i, p in enumerate(self.order)}
        s, t = _local(cell, (Fraction(point[0]), Fraction(point[1])))
        xu = xv = Num.rational(fmpq(0))
        for (dx, dy), phi in regular_pieces(self.definition).basis(cell).items():
            label = grid.canon(0, cell[0][0] + dx, cell[0][1] + dy)
            if label == CENTRE:
                continue
            value = vector[position[(label[1], label[2])]] * zeta_power(self.n, label[0])
            du, dv = chart_derivatives(cell, phi)
            xu = xu + value * Num.rational(poly_eval(du, s, t) if du else fmpq(0))
            xv = xv + value * Num.rational(poly_eval(dv, s, t) if dv else fmpq(0))
        if not (xu.conjugate() * xv - xu * xv.conjugate()).is_zero():
            raise CheckFailure("the Jacobian does not vanish at the recorded point")
        self.verified.append(f"the Jacobian vanishes exactly at {point} (patch {k}): the map is not regular")

    # -- characteristic map ---------------------------------------------------------------------------------------
    def _ring_cells(self) -> list[tuple[tuple[int, int], ...]]:
        """The definition's ring cells, which must be the segment domain Omega (the checker's own copy)."""
        patches = need(self.definition, "patches")
        if patches is None:
            raise CheckFailure("a certificate with Bézier data needs polynomial pieces")
        cells = [tuple(_pair(p) for p in cell) for cell in need(patches, "ring_cells")]
        if cells != list(RING[need(self.definition, "lattice")]):
            raise CheckFailure("the ring cells are not the segment domain Omega")
        return cells

    def _verify_map_is_defined(self) -> None:
        """With tuning in blocks 1 or n-1, lambda must provably differ from every eigenvalue the tuning introduced:
        only then is its eigenvector one of the untuned S, refined around the ring by the untuned (regular) rows."""
        for item in self.definition.get("tuning") or []:
            if int(need(item, "block")) % self.n not in (1, self.n - 1):
                continue
            target = acb_poly([Num.read(c).ball() for c in need(item, "target")])
            try:
                roots = target.roots()
            except ValueError:
                raise CheckFailure("the roots replaced by tuning cannot be isolated") from None
            for x in roots:
                image = sum((Num.read(c).ball() * x**k for k, c in enumerate(need(item, "image"))), acb(0))
                if any(acb(self.lam).overlaps(v) for v in (image, image.conjugate())):
                    raise CheckFailure(
                        "lambda may be an eigenvalue put into block 1 by tuning: its map is not the regular-part map"
                    )

    def _verify_eigenvector(self, vector_data: dict[str, Any]) -> None:
        labels = [_pair(p) for p in need(vector_data, "labels")]
        if sorted(labels) != self.order:
            raise CheckFailure("the eigenvector labels are not the sector-0 points of the neighbourhood")
        stored = [read_complex(e) for e in need(vector_data, "entries")]
        index = int(need(vector_data, "index"))
        mine = {p: i for i, p in enumerate(self.order)}
        start = [acb(0)] * len(self.order)
        for p, v in zip(labels, stored, strict=True):
            start[mine[p]] = v
        vector = verified_eigenvector(self.blocks[1], acb(self.lam), mine[labels[index]], start)
        for p, v in zip(labels, stored, strict=True):
            if not v.overlaps(vector[mine[p]]):
                raise CheckFailure(f"the recorded eigenvector entry at {p} is inconsistent with the verified one")
        self.vector = vector
        self.position = mine
        self.verified.append("eigenvector enclosure verified (Krawczyk)")

    def _control(self, x: int, y: int) -> acb:
        """The characteristic map's control point at chart-0 point (x, y): omega^s times the block-1 entry."""
        label = self.rebuild.grid.canon(0, x, y)
        if label == CENTRE:
            return acb(0)
        s, px, py = label
        return self.vector[self.position[(px, py)]] * acb(fmpq(2 * s, self.n)).exp_pi_i()

    # -- characteristic map ---------------------------------------------------------------------------------------
    def _verify_map(self, char: dict[str, Any]) -> tuple[Truth, Truth, str | None]:
        definition = self.definition
        patches_def = need(definition, "patches")
        cells = self._ring_cells()
        control = self._control
        pieces = regular_pieces(definition)
        raw = []
        for cell in cells:
            basis = pieces.basis(cell)
            poly: dict[tuple[int, int], Any] = {}
            for (dx, dy), phi in basis.items():
                value = control(cell[0][0] + dx, cell[0][1] + dy)
                poly = poly_add(poly, {k: value * c for k, c in phi.items()})
            raw.append(poly)
        anchor = self._at_point(cells, raw, (U, U))
        if anchor.contains(0):
            raise CheckFailure("the map at the bisector point is not provably nonzero")
        factor = anchor.conjugate()
        if not factor.overlaps(read_complex(need(char, "normalisation"))):
            raise CheckFailure("the recorded normalisation is inconsistent")
        self.maps = [{k: v * factor for k, v in poly.items()} for poly in raw]
        self.cells = cells
        self.degree = need(patches_def, "degree")
        recorded_patches = need(char, "patches")
        if len(recorded_patches) != len(cells):
            raise CheckFailure(f"{len(recorded_patches)} patches recorded, the ring has {len(cells)}")
        for k, (cell, poly, item) in enumerate(zip(cells, self.maps, recorded_patches, strict=True)):
            if [_pair(p) for p in need(item, "cell")] != list(cell):
                raise CheckFailure(f"patch {k} is recorded over the wrong cell")
            mine_coeffs = self._bernstein(k, poly, ())
            theirs = [read_complex(z) for z in need(item, "bezier")]
            if len(theirs) != len(mine_coeffs) or any(
                not a.overlaps(b) for a, b in zip(theirs, mine_coeffs, strict=True)
            ):
                raise CheckFailure(f"the recorded Bézier coefficients of patch {k} are inconsistent")
        self.verified.append(f"characteristic map recomputed from the checker's own pieces ({len(cells)} patches)")
        return self._verify_proofs(char)

    def _at_point(self, cells: list[tuple[tuple[int, int], ...]], polys: list[Any], point: tuple[int, int]) -> acb:
        for cell, poly in zip(cells, polys, strict=True):
            if point in cell:
                s, t = _local(cell, (Fraction(point[0]), Fraction(point[1])))
                return poly_eval(poly, s, t)
        raise CheckFailure("no ring cell has the bisector point as a corner")

    def _subcell(self, k: int, path: tuple[int, ...]) -> list[tuple[Fraction, Fraction]]:
        triangle = len(self.cells[k]) == 3
        corners = (
            [(Fraction(0), Fraction(0)), (Fraction(1), Fraction(0)), (Fraction(0), Fraction(1))]
            if triangle
            else [(Fraction(0), Fraction(0)), (Fraction(1), Fraction(1))]
        )
        for step in path:
            if triangle:
                p0, p1, p2 = corners

                def mid(a: tuple[Fraction, Fraction], b: tuple[Fraction, Fraction]) -> tuple[Fraction, Fraction]:
                    return ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)

                m01, m12, m20 = mid(p0, p1), mid(p1, p2), mid(p2, p0)
                corners = [[p0, m01, m20], [m01, p1, m12], [m20, m12, p2], [m01, m12, m20]][step]
            else:
                (x0, y0), (x1, y1) = corners
                xm, ym = (x0 + x1) / 2, (y0 + y1) / 2
                xs = (x0, xm) if step in (0, 3) else (xm, x1)
                ys = (y0, ym) if step in (0, 1) else (ym, y1)
                corners = [(xs[0], ys[0]), (xs[1], ys[1])]
        return corners

    def _bernstein(self, k: int, poly: Any, path: tuple[int, ...], degree: Any = None) -> list[Any]:
        degree = self.degree if degree is None else degree
        corners = self._subcell(k, path)
        if len(self.cells[k]) == 3:
            return triangle_bernstein(poly, int(degree), corners)
        du, dv = degree
        return square_bernstein(poly, int(du), int(dv), corners[0], corners[1])

    def _leaves_positive(
        self, k: int, poly: Any, degree: Any, tree: Any, sign: int, path: tuple[int, ...] = ()
    ) -> None:
        if isinstance(tree, list):
            if len(tree) != 4:
                raise CheckFailure(f"patch {k}: a split node needs four subtrees")
            for i, sub in enumerate(tree):
                self._leaves_positive(k, poly, degree, sub, sign, (*path, i))
            return
        if tree != "+":
            raise CheckFailure(f"patch {k}: a leaf at {list(path)} is '{tree}', not proved")
        if not all(c * sign > 0 for c in self._bernstein(k, poly, path, degree)):
            raise CheckFailure(f"patch {k}: the sign at leaf {list(path)} does not verify")

    def _components(self, k: int) -> tuple[Any, Any]:
        poly = self.maps[k]
        return ({key: v.real for key, v in poly.items()}, {key: v.imag for key, v in poly.items()})

    def _jacobian(self, k: int) -> Any:
        x, y = self._components(k)
        xu, xv = chart_derivatives(self.cells[k], x)
        yu, yv = chart_derivatives(self.cells[k], y)
        return poly_add(poly_mul(xu, yv), poly_mul(xv, yu), -1)

    def _verify_proofs(self, char: dict[str, Any]) -> tuple[Truth, Truth, str | None]:
        """(regularity, injectivity, a verified refutation or None) from the recorded Bézier proofs."""
        triangle = len(self.cells[0]) == 3
        d = self.degree
        jac_degree = 2 * int(d) - 2 if triangle else [2 * int(d[0]) - 1, 2 * int(d[1]) - 1]
        vd_degree = int(d) - 1 if triangle else [int(d[0]), int(d[1]) - 1]
        regular = injective = Truth.UNKNOWN
        reg = char.get("regularity")
        if reg is not None and reg.get("truth") == "true":
            sign = int(need(reg, "sign"))
            trees = need(reg, "trees")
            for k in range(len(self.cells)):
                self._leaves_positive(k, self._jacobian(k), jac_degree, need(trees, k), sign)
            regular = Truth.TRUE
            self.verified.append("Jacobian of one strict sign on every recorded leaf")
        elif reg is not None and reg.get("truth") == "false":
            self._verify_sign_change(reg)
            return Truth.FALSE, Truth.UNKNOWN, "the Jacobian changes sign"
        cor = char.get("cor_4_3")
        if cor is not None and cor.get("truth") == "true":
            trees = need(cor, "trees")
            for k in range(len(self.cells)):
                x, y = self._components(k)
                self._leaves_positive(k, chart_derivatives(self.cells[k], x)[1], vd_degree, need(trees, k, 0), 1)
                self._leaves_positive(k, chart_derivatives(self.cells[k], y)[1], vd_degree, need(trees, k, 1), 1)
            regular = injective = Truth.TRUE
            self.verified.append("x_v > 0 componentwise on every recorded leaf (umlauf2000 Cor. 4.3)")
        wind = char.get("winding")
        if wind is not None and wind.get("truth") in ("true", "false") and regular is Truth.TRUE:
            winding = self._verify_winding(need(wind, "pieces"))
            half = arb(1) / 2
            if abs(winding - 1) < half or abs(winding + 1) < half:
                injective = Truth.TRUE
                self.verified.append("the ring's boundary winds once around 0 (Zorin's index)")
            elif wind.get("truth") == "false" and abs(winding - 1) > half and abs(winding + 1) > half:
                self.verified.append("refuted: the ring's boundary does not wind once around 0")
                return regular, Truth.FALSE, "the ring's boundary does not wind once around 0"
        return regular, injective, None

    def _verify_sign_change(self, reg: dict[str, Any]) -> None:
        signs = []
        for w in need(reg, "witnesses"):
            k = int(need(w, "patch"))
            point = (Fraction(need(w, "point", 0)), Fraction(need(w, "point", 1)))
            if not in_cell(self.cells[k], *point):
                raise CheckFailure(f"the sign witness {point} does not lie in patch {k}")
            s, t = _local(self.cells[k], point)
            value = poly_eval(self._jacobian(k), s, t)
            signs.append(1 if value > 0 else (-1 if value < 0 else 0))
        if 1 in signs and -1 in signs:
            self.verified.append("refuted: the Jacobian is provably positive and negative at two points")
            return
        raise CheckFailure("the recorded sign change of the Jacobian does not verify")

    def _outer_chain(self) -> list[tuple[int, tuple[int, int], tuple[int, int]]]:
        def norm(p: tuple[int, int]) -> int:
            return p[0] + p[1] if len(self.cells[0]) == 3 else max(p)

        outer = max(norm(p) for cell in self.cells for p in cell)
        edges = [
            (k, cell[i], cell[(i + 1) % len(cell)])
            for k, cell in enumerate(self.cells)
            for i in range(len(cell))
            if norm(cell[i]) == outer and norm(cell[(i + 1) % len(cell)]) == outer
        ]
        chain = []
        point = min((p for _, a, b in edges for p in (a, b) if p[1] == 0), default=None)
        if point is None:
            raise CheckFailure("the outer boundary does not start on the ray E_0")
        pool = list(edges)
        while pool:
            item = next((e for e in pool if point in (e[1], e[2])), None)
            if item is None:
                raise CheckFailure("the outer boundary is not a chain")
            pool.remove(item)
            k, a, b = item
            other = b if point == a else a
            chain.append((k, point, other))
            point = other
        return chain

    def _verify_winding(self, pieces: list[Any]) -> arb:
        chain = self._outer_chain()
        degree = int(self.degree) if len(self.cells[0]) == 3 else int(self.degree[0])
        covered: dict[int, list[tuple[Fraction, Fraction]]] = {e: [] for e in range(len(chain))}
        total = arb(0)
        for item in pieces:
            e, t0, t1 = int(item[0]), Fraction(item[1]), Fraction(item[2])
            if e not in covered or not 0 <= t0 < t1 <= 1:
                raise CheckFailure(f"winding piece {item} is malformed")
            k, start, end = chain[e]
            s0, q0 = _local(self.cells[k], (Fraction(start[0]), Fraction(start[1])))
            s1, q1 = _local(self.cells[k], (Fraction(end[0]), Fraction(end[1])))
            poly = self.maps[k]

            def at(
                t: Fraction,
                poly: Any = poly,
                s0: Fraction = s0,
                q0: Fraction = q0,
                s1: Fraction = s1,
                q1: Fraction = q1,
            ) -> acb:
                return poly_eval(poly, s0 + (s1 - s0) * t, q0 + (q1 - q0) * t)

            control = line_bernstein(at, degree, t0, t1)
            direction = (control[0] + control[-1]).conjugate()
            if not all((direction * z).real > 0 for z in control):
                raise CheckFailure(f"winding piece {item} is not in a half-plane avoiding 0")
            total += (control[-1] / control[0]).arg()
            covered[e].append((t0, t1))
        for e, spans in covered.items():
            spans.sort()
            position = Fraction(0)
            for t0, t1 in spans:
                if t0 != position:
                    raise CheckFailure(f"the winding pieces do not cover boundary edge {e}")
                position = t1
            if position != 1:
                raise CheckFailure(f"the winding pieces do not cover boundary edge {e}")
        return total * self.n / (2 * arb.pi())


__all__ = ["CheckReport", "check_certificate"]
