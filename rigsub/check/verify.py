"""Re-derive every claim of a certificate; never trust its recorded verdict.

Order of the checks: schema, field layout and definition hash; the recorded
scalars (versions, time, precision, depth); the subdivision matrix rebuilt
from the definition with exact invariance, affine and symmetry checks; every
recorded eigenvalue verified (Pellet discs covering each block); the spectral
conditions (or the refutation) from those discs, and every recorded spectral
quantity compared with its re-derivation; lambda and the eigenvector
enclosed again (Krawczyk); the characteristic map recomputed from the
checker's own polynomial pieces and compared with the recorded Bézier data;
every recorded proof about the map re-derived whatever its truth (sign
trees, witnesses, winding pieces and number, the cone test's schemes, nets,
differences, cones and trees); finally the verdict and the per-check claims
(``claim.checks``) derived from what was verified and compared with the
recorded ones. A recorded field that is false is a failed check even when the
verdict does not depend on it.
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from rigsub.check.charmap import MapClaims, local_coordinates
from rigsub.check.cones import RING, in_cell, verify_cones
from rigsub.check.exact_blocks import apply_tuning, charpoly, evaluate, exact_block, rank, root_order, zeta_power
from rigsub.check.fields import (
    at,
    boolean,
    check_layout,
    choice,
    complex_ball,
    integer,
    listing,
    real_ball,
    text,
    timestamp,
)
from rigsub.check.lattice import CENTRE, U
from rigsub.check.numbers import ZERO, Num
from rigsub.check.outcome import INCONCLUSIVE, NOT_APPLICABLE, UNDECIDED, Outcome, derive_outcome
from rigsub.check.pieces import chart_derivatives, poly_add, poly_eval, regular_pieces
from rigsub.check.rebuild import CheckFailure, Rebuild, check_structure
from rigsub.check.spectral import Disc, FourierBlocks, krawczyk_root, sector_order, verify_block
from rigsub.check.vector import verified_eigenvector
from rigsub.kernel.balls import acb, acb_poly, arb, fmpq, precision
from rigsub.kernel.schema import SchemaError, dumps, loads
from rigsub.kernel.schema import field as need

GUARD_BITS = 64
MAX_RECORDED_PRECISION = 2**16
VERDICTS = ("certified", "refuted", "inconclusive")
SPECTRAL_METHOD = "certified-eigenvalues"
SECTIONS = ("eigenvector", "characteristic_map", "cones")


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


def _pair(p: Any, where: str = "a point") -> tuple[int, int]:
    if not isinstance(p, list) or len(p) != 2:
        raise SchemaError(f"expected a point [x, y] at {where}, got {p!r}")
    return integer(p[0], at(where, 0)), integer(p[1], at(where, 1))


def _disc_ball(disc: Disc) -> acb:
    return acb(arb(disc.centre.real, disc.radius), arb(disc.centre.imag, disc.radius))


def check_certificate(data: dict[str, Any] | str) -> CheckReport:
    """Verify a certificate (parsed JSON or its text). Bad input is a failed check with the reason, never an error."""
    start = time.perf_counter()
    scheme = valence = verdict = None
    checker: _Checker | None = None
    try:
        certificate = loads(data) if isinstance(data, str) else loads(dumps(data))
        check_layout(certificate)
        scheme = text(need(certificate, "scheme", "name"), "scheme.name")
        valence = integer(need(certificate, "valence"), "valence", 3)
        verdict = str(need(certificate, "claim", "verdict"))
        if verdict not in VERDICTS:
            raise SchemaError(f"unknown verdict {verdict!r} (accepted: {', '.join(VERDICTS)})")
        checker = _Checker(certificate)
        verified = checker.run()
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
        message = str(err)
        if not isinstance(err, (SchemaError, CheckFailure)) and checker is not None:
            message = f"in {checker.where}: {message}"
        return CheckReport(False, verdict, scheme, valence, (f"{kind}: {message}",), time.perf_counter() - start)


class _Checker:
    def __init__(self, certificate: dict[str, Any]) -> None:
        self.c = certificate
        self.verified: list[str] = []
        self.where = "the certificate"
        self.vector: list[acb] | None = None
        self.cone_problem: str | None = None

    def run(self) -> list[str]:
        c = self.c
        self._verify_record()
        self.where = "scheme.definition"
        definition = need(c, "scheme", "definition")
        digest = hashlib.sha256(dumps(definition).encode()).hexdigest()
        if digest != need(c, "scheme", "sha256"):
            raise CheckFailure("the scheme definition does not match its SHA-256")
        self.n = int(need(definition, "valence"))
        if self.n != need(c, "valence"):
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
        with precision(self.prec + GUARD_BITS):
            self.where = "spectrum"
            spectrum = need(c, "spectrum")
            if spectrum is None:
                if claim != "inconclusive":
                    raise CheckFailure(f"a {claim} certificate without spectral data")
                self._no_sections("the certificate records no spectrum")
                recorded = need(c, "claim", "checks", "spectrum", "verdict")
                if recorded != INCONCLUSIVE:
                    raise CheckFailure(f"claim.checks.spectrum.verdict is {recorded!r}, but no spectrum is recorded")
                self._verify_checks(Outcome(INCONCLUSIVE, UNDECIDED, UNDECIDED))
                return self.verified
            self._verify_spectrum(spectrum)
            spectral_claim = need(c, "claim", "checks", "spectrum", "verdict")
            if spectral_claim not in VERDICTS:
                raise SchemaError(f"unknown spectral verdict {spectral_claim!r} (accepted: {', '.join(VERDICTS)})")
            if spectral_claim == "refuted":
                self._verify_spectral_refutation(spectrum)
                if claim != "refuted":
                    raise CheckFailure("the spectrum is refuted but the verdict claimed is " + claim)
                self._verify_unproved_spectrum(spectrum, "refuted")
                self._no_sections("the spectrum is refuted")
                not_applicable = (NOT_APPLICABLE, "-")
                self._verify_checks(Outcome("refuted", not_applicable, not_applicable))
                return self.verified
            if spectral_claim != "certified":
                if claim != "inconclusive":
                    raise CheckFailure(f"a {claim} verdict with an undecided spectrum")
                self._verify_unproved_spectrum(spectrum, "inconclusive")
                self._no_sections("the spectrum is undecided")
                self._verify_checks(Outcome(INCONCLUSIVE, UNDECIDED, UNDECIDED))
                return self.verified
            self._verify_spectral_conditions(spectrum)
            self._verify_curvature(spectrum)
            self._same_spectral_verdict(spectrum, "certified")
            if listing(need(spectrum, "exact_witness"), "spectrum.exact_witness"):
                raise CheckFailure("spectrum.exact_witness records a refutation witness, but the spectrum is certified")
            outcome = self._verify_map_proofs(claim)
            self._verify_verdict(claim, outcome)
            if self.cone_problem is not None:
                raise CheckFailure(self.cone_problem)
            self._verify_checks(outcome)
        return self.verified

    # -- recorded scalars and claims -----------------------------------------------------------------------------------
    def _verify_record(self) -> None:
        """Versions, creation time, precision, depth, parameters and the claim's texts: well-formed."""
        c = self.c
        self.where = "the certificate's header"
        for key, value in c["versions"].items():
            if not isinstance(value, str) or not value:
                raise SchemaError(f"versions.{key} must be a version string, got {value!r}")
        timestamp(c["created"], "created")
        self.prec = integer(c["precision"], "precision", 1, MAX_RECORDED_PRECISION)
        self.depth = integer(c["depth"], "depth", 0)
        text(c["scheme"]["sha256"], "scheme.sha256")
        params = c["scheme"]["params"]
        if not isinstance(params, dict) or not all(isinstance(v, str) for v in params.values()):
            raise SchemaError(f"scheme.params must map parameter names to exact values 'p/q', got {params!r}")
        text(c["claim"]["reason"], "claim.reason")
        for name, check in c["claim"]["checks"].items():
            for key in ("verdict", "method", "reason"):
                text(check[key], f"claim.checks.{name}.{key}")

    def _same_spectral_verdict(self, spectrum: dict[str, Any], verdict: str) -> None:
        recorded = choice(need(spectrum, "verdict"), "spectrum.verdict", VERDICTS)
        if recorded != verdict:
            raise CheckFailure(f"spectrum.verdict is '{recorded}', but claim.checks.spectrum.verdict is '{verdict}'")
        method = need(self.c, "claim", "checks", "spectrum", "method")
        if method != SPECTRAL_METHOD:
            raise CheckFailure(f"claim.checks.spectrum.method is {method!r}, but the spectrum is '{SPECTRAL_METHOD}'")

    def _no_sections(self, why: str) -> None:
        for key in SECTIONS:
            if self.c[key] is not None:
                raise CheckFailure(f"{key} is recorded, but {why}: there is no characteristic map to record")

    def _verify_verdict(self, claim: str, outcome: Outcome) -> None:
        derived = outcome.verdict
        if derived == "refuted" and claim != "refuted":
            raise CheckFailure(f"a verified refutation ({outcome.refutation}) contradicts the claimed verdict")
        if claim == "refuted" and derived != "refuted":
            raise CheckFailure("the refutation is not re-derivable from the recorded data")
        if claim == "certified" and derived != "certified":
            raise CheckFailure("regularity and injectivity are not both re-derived")
        if claim == "inconclusive" and derived == "certified":
            raise CheckFailure("the recorded proofs certify regularity and injectivity; the verdict is inconclusive")

    def _verify_checks(self, outcome: Outcome) -> None:
        """claim.checks.regularity and .injectivity: the verdict and method(s) the verified proofs give."""
        self.where = "claim.checks"
        for name, (verdict, method) in (("regularity", outcome.regularity), ("injectivity", outcome.injectivity)):
            recorded = self.c["claim"]["checks"][name]
            theirs = (recorded["verdict"], set(recorded["method"].split(" + ")))
            if theirs != (verdict, set(method.split(" + "))):
                raise CheckFailure(
                    f"claim.checks.{name} records '{recorded['verdict']}' by '{recorded['method']}', but the "
                    f"recorded proofs give '{verdict}' by '{method}'"
                )

    # -- spectrum ----------------------------------------------------------------------------------------------
    def _verify_spectrum(self, spectrum: dict[str, Any]) -> None:
        n = self.n
        self.order = sector_order(self.rows)
        blocks = listing(need(spectrum, "blocks"), "spectrum.blocks")
        recorded = {
            integer(need(b, "block", at=f"spectrum.blocks[{i}]"), f"spectrum.blocks[{i}].block"): b
            for i, b in enumerate(blocks)
        }
        if sorted(recorded) != list(range(n // 2 + 1)) or len(blocks) != len(recorded):
            listed = sorted(integer(b["block"], "spectrum.blocks[].block") for b in blocks)
            raise CheckFailure(f"eigenvalues are recorded for blocks {listed}, expected 0..{n // 2} once each")
        self.discs: dict[int, list[Disc]] = {}
        self.polys = {}
        self.blocks = {}
        fourier = FourierBlocks(self.rows, n, self.order)
        for j in range(n // 2 + 1):
            block = fourier.block(j)
            poly = block.charpoly()
            values = []
            for i, e in enumerate(need(recorded[j], "eigenvalues")):
                where = f"spectrum.blocks[{j}].eigenvalues[{i}]"
                multiplicity = integer(need(e, "multiplicity", at=where), at(where, "multiplicity"), 1)
                values.append((complex_ball(need(e, "value", at=where), at(where, "value")), multiplicity))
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
        stored = real_ball(need(spectrum, "lambda"), "spectrum.lambda")
        candidates = [d for d in self.discs[1] if _disc_ball(d).overlaps(acb(stored))]
        if len(candidates) != 1 or candidates[0].multiplicity != 1:
            raise CheckFailure("the recorded lambda is not a verified simple eigenvalue of block 1")
        disc = candidates[0]
        floor = arb(2) ** (-(self.prec - 16))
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
        """mu (largest modulus after 1 and lambda), the blocks attaining it, the curvature class, p*, and whether an
        eigenvalue of modulus mu has a Jordan block.

        mu = lambda^2 exactly needs the recorded exact witness: lambda and every
        eigenvalue of modulus mu, each verified a root of its block's
        characteristic polynomial, |z|^2 = lambda^4 exactly, and the Jordan
        structure from exact ranks (bounded: no Jordan block). Otherwise no
        witness is recorded, and an eigenvalue of modulus mu that is simple in
        its block has no Jordan block.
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
        mu = real_ball(need(spectrum, "mu"), "spectrum.mu")
        if not mu.overlaps(span):
            raise CheckFailure("the recorded mu is not the largest modulus after 1 and lambda")
        attaining = [(j, d) for j, d, lo, hi in moduli if not hi < mu and not lo > mu]
        n = self.n
        expected = sorted({b for j, _ in attaining for b in (j, (n - j) % n)})
        recorded = [
            integer(b, f"spectrum.mu_blocks[{i}]")
            for i, b in enumerate(listing(need(spectrum, "mu_blocks"), "spectrum.mu_blocks"))
        ]
        if recorded != expected:
            raise CheckFailure(f"mu is attained in blocks {expected}, not the recorded {recorded} (spectrum.mu_blocks)")
        lam2 = self.lam * self.lam
        curvature = need(spectrum, "curvature")
        p_star = need(spectrum, "p_star")
        witness = listing(need(spectrum, "mu_witness"), "spectrum.mu_witness")
        defective: bool | None
        if high < lam2 or low > lam2:
            found = "flat" if high < lam2 else "divergent"
            if witness:
                raise CheckFailure("spectrum.mu_witness records an exact witness of mu = lambda^2, but they differ")
            defective = False if all(d.multiplicity == 1 for _, d in attaining) else None
        else:
            found = self._exact_curvature(witness, [d for _, d, _, _ in moduli])
            defective = found == "divergent"
        if found != curvature:
            raise CheckFailure(f"the curvature class is {found}, not the recorded {curvature}")
        if low > lam2:
            expected_p = 2 * self.lam.log() / (2 * self.lam.log() - span.log())
            if p_star == "inf" or not real_ball(p_star, "spectrum.p_star").overlaps(expected_p):
                raise CheckFailure("the recorded p* is inconsistent with lambda and mu")
        elif p_star != "inf":
            raise CheckFailure("p* must be infinite unless mu > lambda^2")
        recorded_defective = need(spectrum, "mu_defective")
        if defective is None:
            # an eigenvalue of modulus mu is multiple in its block: its Jordan structure is not re-derived here
            if recorded_defective is not None:
                boolean(recorded_defective, "spectrum.mu_defective")
        elif recorded_defective is not defective:
            raise CheckFailure(
                f"spectrum.mu_defective is {recorded_defective!r}, but an eigenvalue of modulus mu "
                + ("has" if defective else "has no")
                + " Jordan block"
            )
        self.verified.append(f"mu, its blocks {[j for j, _ in attaining]} and the curvature class ({found}) re-derived")

    def _exact_curvature(self, witness: list[Any], discs: list[Disc]) -> str:
        """divergent: a witness of modulus lambda^2 with a Jordan block; bounded: every eigenvalue of modulus mu is
        witnessed, and none has a Jordan block (exact ranks). Every recorded witness is verified."""
        if len(witness) < 2 or need(witness[0], "block", at="spectrum.mu_witness[0]") != 1:
            raise CheckFailure("mu = lambda^2 is not decided by balls and no exact witness is recorded")
        lam = Num.read(need(witness[0], "value"))
        chi = charpoly(exact_block(self.rows, self.n, 1, self.order))
        if not evaluate(chi, lam).is_zero() or lam != lam.conjugate() or not acb(self.lam).overlaps(lam.ball()):
            raise CheckFailure("the exact lambda of the curvature witness does not verify")
        fourth = lam * lam * lam * lam
        covered = []
        defective = False
        for i, item in enumerate(witness[1:], start=1):
            place = f"spectrum.mu_witness[{i}]"
            j, x = integer(need(item, "block", at=place), at(place, "block")), Num.read(need(item, "value"))
            if not 0 <= j <= self.n // 2:
                raise CheckFailure(f"{place} names block {j}, not one of 0..{self.n // 2}")
            block = exact_block(self.rows, self.n, j, self.order)
            if not evaluate(charpoly(block), x).is_zero() or x * x.conjugate() != fourth:
                raise CheckFailure(f"the exact witness {x.ball()} of block {j} does not have modulus lambda^2")
            home = [d for d in self.discs[j] if abs(x.ball() - d.centre) < d.radius]
            if len(home) != 1:
                raise CheckFailure("an exact mu witness is not in one verified disc")
            shifted = [[a - (x if r == c else ZERO) for c, a in enumerate(row)] for r, row in enumerate(block)]
            if len(block) - rank(shifted) < root_order(charpoly(block), x):
                defective = True
            covered.append(home[0])
        if defective:
            return "divergent"
        for d in discs:
            if d not in covered and not abs(abs(d.centre) - self.lam * self.lam) >= d.radius:
                raise CheckFailure("an eigenvalue of modulus mu has no exact witness")
        return "bounded"

    def _verify_unproved_spectrum(self, spectrum: dict[str, Any], verdict: str) -> None:
        """A spectrum that is not certified has no mu, curvature or p*; a recorded lambda must be of block 1."""
        self._same_spectral_verdict(spectrum, verdict)
        for key, empty in (
            ("mu", None),
            ("mu_blocks", []),
            ("curvature", "undecided"),
            ("p_star", None),
            ("mu_defective", None),
            ("mu_witness", []),
        ):
            value = need(spectrum, key)
            if value != empty:
                raise CheckFailure(f"spectrum.{key} records {value!r}, but only a certified spectrum has it")
        lam = need(spectrum, "lambda")
        if lam is None:
            return
        value = acb(real_ball(lam, "spectrum.lambda"))
        if not any(_disc_ball(d).overlaps(value) for d in self.discs[1]):
            raise CheckFailure("spectrum.lambda is not an eigenvalue of block 1")

    def _verify_spectral_refutation(self, spectrum: dict[str, Any]) -> None:
        """A refutation is re-derived: an eigenvalue provably too large, or an exact tie verified exactly."""
        unit = self._unit_disc()
        others = [(j, d) for j, d in self._all_discs() if d is not unit]
        witness = listing(need(spectrum, "exact_witness"), "spectrum.exact_witness")
        if any(abs(d.centre).abs_lower() - d.radius > 1 for _, d in others):
            self._verify_witness_values(witness)
            self.verified.append("refuted: an eigenvalue has modulus > 1")
            return
        cover = self.discs[1][0].modulus_upper()
        for d in self.discs[1][1:]:
            cover = cover.union(d.modulus_upper())
        top = arb(cover.upper())  # an upper bound of every block-1 modulus
        if any(j not in (1,) and (abs(d.centre).abs_lower() - d.radius) > top for j, d in others):
            self._verify_witness_values(witness)
            self.verified.append("refuted: an eigenvalue of another block exceeds block 1's largest (Lemma 3.2)")
            return
        if witness:
            self._verify_exact_tie(witness)
            return
        raise CheckFailure("the refutation is not re-derivable from the recorded data")

    def _verify_witness_values(self, witness: list[Any]) -> list[tuple[int, Num]]:
        """Each recorded exact witness is an eigenvalue of its block (a root of its exact characteristic polynomial)."""
        n = self.n
        values = []
        for i, item in enumerate(witness):
            place = f"spectrum.exact_witness[{i}]"
            j, x = integer(need(item, "block", at=place), at(place, "block")), Num.read(need(item, "value", at=place))
            if not 0 <= j <= n // 2:
                raise CheckFailure(f"an exact witness names block {j}, not one of 0..{n // 2}")
            chi = charpoly(exact_block(self.rows, n, j, self.order))
            if not evaluate(chi, x).is_zero():
                raise CheckFailure(f"the exact witness is not an eigenvalue of block {j} ({place})")
            values.append((j, x))
        return values

    def _verify_exact_tie(self, witness: list[Any]) -> None:
        """Exact witnesses: each value is a root of its block's characteristic polynomial; the first has the largest
        modulus in block 1; a second value equal to it must be a new occurrence (another block than 1 and n-1, or a
        verified multiple root of block 1), and a second value of the same modulus must be another number."""
        n = self.n
        values = self._verify_witness_values(witness)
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

    # -- the characteristic map and the proofs about it ------------------------------------------------------------
    def _verify_map_proofs(self, claim: str) -> Outcome:
        """Everything recorded about the characteristic map, re-derived; the outcome it gives."""
        c = self.c
        char, cones, vector_data = need(c, "characteristic_map"), need(c, "cones"), need(c, "eigenvector")
        zero = char.get("exact_zero") if char is not None else None
        if claim != "inconclusive" and (vector_data is None or (char is None and cones is None)):
            raise CheckFailure(f"a {claim} certificate without characteristic-map or cone data")
        if vector_data is not None:
            self.where = "eigenvector"
            self._verify_map_is_defined()
            self._verify_eigenvector(vector_data)
        elif char is not None:
            raise CheckFailure("characteristic_map is recorded without the eigenvector it is made of")
        if zero is not None:
            self.where = "characteristic_map.exact_zero"
            self._verify_exact_zero(zero)
        truths: dict[str, str | None] = {"regularity": None, "cor_4_3": None, "winding": None}
        if char is not None:
            self.where = "characteristic_map"
            claims = self._verify_map(char)
            for key in truths:
                if key in char:
                    self.where = f"characteristic_map.{key}"
                    proof = char[key]
                    if key == "regularity":
                        truths[key] = claims.verify_regularity(proof)
                    elif key == "cor_4_3":
                        truths[key] = claims.verify_cor_4_3(proof)
                    else:
                        truths[key] = claims.verify_winding(proof)
            self.verified.extend(claims.verified)
        cone_truth = None
        self.cone_problem = None
        if cones is not None:
            self.where = "cones"
            result = verify_cones(cones, self.rebuild, self.definition, self._control, self.rebuild.radius, self.depth)
            cone_truth, self.cone_problem = result.truth, result.condition_problem
            self.verified.append(result.note)
        return derive_outcome(truths["regularity"], truths["cor_4_3"], truths["winding"], cone_truth, zero is not None)

    def _verify_exact_zero(self, data: dict[str, Any]) -> None:
        """An exact eigenvector of block 1 and a point where the Jacobian vanishes exactly (the map is not regular)."""
        where = "characteristic_map.exact_zero"
        labels = [_pair(p, f"eigenvector.labels[{i}]") for i, p in enumerate(need(self.c, "eigenvector", "labels"))]
        lam = Num.read(need(data, "lambda", at=where))
        recorded = [Num.read(v) for v in listing(need(data, "eigenvector", at=where), at(where, "eigenvector"))]
        index = integer(need(data, "index", at=where), at(where, "index"), 0, max(len(recorded) - 1, 0))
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
        k = integer(need(data, "patch", at=where), at(where, "patch"), 0, len(cells) - 1)
        cell = cells[k]
        point = _pair(need(data, "point", at=where), at(where, "point"))
        if not in_cell(cell, Fraction(point[0]), Fraction(point[1])):
            raise CheckFailure(f"the exact zero {point} does not lie in patch {k}")
        grid = self.rebuild.grid
        position = {p: i for i, p in enumerate(self.order)}
        s, t = local_coordinates(cell, (Fraction(point[0]), Fraction(point[1])))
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

    def _ring_cells(self) -> list[tuple[tuple[int, int], ...]]:
        """The definition's ring cells, which must be the segment domain Omega (the checker's own copy)."""
        patches = need(self.definition, "patches")
        if patches is None:
            raise CheckFailure("a certificate with Bézier data needs polynomial pieces")
        where = "scheme.definition.patches.ring_cells"
        cells = [tuple(_pair(p, where) for p in cell) for cell in need(patches, "ring_cells")]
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
        block = integer(need(vector_data, "block", at="eigenvector"), "eigenvector.block")
        if block != 1:
            raise CheckFailure(f"eigenvector.block is {block}, but lambda and its verified eigenvector are in block 1")
        labels = [
            _pair(p, f"eigenvector.labels[{i}]")
            for i, p in enumerate(listing(need(vector_data, "labels", at="eigenvector"), "eigenvector.labels"))
        ]
        if sorted(labels) != self.order:
            raise CheckFailure("the eigenvector labels are not the sector-0 points of the neighbourhood")
        entries = listing(need(vector_data, "entries", at="eigenvector"), "eigenvector.entries")
        if len(entries) != len(labels):
            raise CheckFailure(f"eigenvector.entries holds {len(entries)} entries for {len(labels)} labels")
        stored = [complex_ball(e, f"eigenvector.entries[{i}]") for i, e in enumerate(entries)]
        index = integer(need(vector_data, "index", at="eigenvector"), "eigenvector.index", 0, len(labels) - 1)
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
        if self.vector is None:
            raise CheckFailure("the certificate records control-net data but no eigenvector")
        label = self.rebuild.grid.canon(0, x, y)
        if label == CENTRE:
            return acb(0)
        s, px, py = label
        return self.vector[self.position[(px, py)]] * acb(fmpq(2 * s, self.n)).exp_pi_i()

    def _verify_map(self, char: dict[str, Any]) -> MapClaims:
        """The normalised segment from the checker's own pieces and eigenvector, compared with the recorded one."""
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
        if not factor.overlaps(complex_ball(need(char, "normalisation"), "characteristic_map.normalisation")):
            raise CheckFailure("the recorded normalisation is inconsistent")
        maps = [{k: v * factor for k, v in poly.items()} for poly in raw]
        claims = MapClaims(cells, maps, need(patches_def, "degree"), self.depth, self.n)
        recorded_patches = need(char, "patches")
        if len(recorded_patches) != len(cells):
            raise CheckFailure(f"{len(recorded_patches)} patches recorded, the ring has {len(cells)}")
        for k, (cell, poly, item) in enumerate(zip(cells, maps, recorded_patches, strict=True)):
            where = f"characteristic_map.patches[{k}]"
            recorded_cell = [
                _pair(p, f"{where}.cell[{i}]") for i, p in enumerate(listing(need(item, "cell"), f"{where}.cell"))
            ]
            if recorded_cell != list(cell):
                raise CheckFailure(f"patch {k} is recorded over the wrong cell")
            mine_coeffs = claims.bernstein(k, poly, ())
            theirs = [
                complex_ball(z, f"{where}.bezier[{i}]")
                for i, z in enumerate(listing(need(item, "bezier"), f"{where}.bezier"))
            ]
            if len(theirs) != len(mine_coeffs) or any(
                not a.overlaps(b) for a, b in zip(theirs, mine_coeffs, strict=True)
            ):
                raise CheckFailure(f"the recorded Bézier coefficients of patch {k} are inconsistent")
        self.verified.append(f"characteristic map recomputed from the checker's own pieces ({len(cells)} patches)")
        return claims

    def _at_point(self, cells: list[tuple[tuple[int, int], ...]], polys: list[Any], point: tuple[int, int]) -> acb:
        for cell, poly in zip(cells, polys, strict=True):
            if point in cell:
                s, t = local_coordinates(cell, (Fraction(point[0]), Fraction(point[1])))
                return poly_eval(poly, s, t)
        raise CheckFailure("no ring cell has the bisector point as a corner")


__all__ = ["CheckReport", "check_certificate"]
