"""Re-derive every claim of a boundary certificate (biermann-grundel-zorin2015) from its exact definition alone.

Order: the schema and its bounds (rigsub.kernel.boundary_model); the definition's hash and its consistency (scheme,
lattice, corner angle and claimed boundary type, the weights affine invariance fixes); S rebuilt by the checker's own
rules (rigsub.check.boundary.rules), affine, commuting with the reflection, split into its two parts; the checker's
own spectrum of each part matched one to one with the recorded eigenvalues, the dominant pair (or the failing
hypothesis and its witnesses) derived exactly and compared; the exact boundary facts; the eigenvectors enclosed again
(Krawczyk) and extended, the Bézier pieces recomputed from the checker's own pieces; the Jacobian's sign trees and
witnesses replayed (rigsub.check.charmap); Thm 4.3's boundary derivatives, tangent, boundary type; Thm 4.4 (1) and
(4) re-proved from the recorded hints; the steps, the outcome and the verdict derived by the contract's rule and
compared. Every recorded number is a claim the checker's own enclosure must lie in, or a hint that can only make the
check fail. What balls do not decide is retried at twice the precision (rigsub.check.verify's rule).
"""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction
from typing import Any

from flint import acb, acb_mat, arb, fmpq

from rigsub.check.boundary.charmap import (
    Cell,
    MapPieces,
    bernstein,
    enclose,
    exact_eigenvector,
    extend,
    extend_exact,
    fundamental_sectors,
    ring_cells,
)
from rigsub.check.boundary.complex import Complex, Label
from rigsub.check.boundary.reflection import Parts, split
from rigsub.check.boundary.rules import BoundaryRules, Refinement, subdivision_matrix
from rigsub.check.boundary.spectrum import ANTISYMMETRIC, SYMMETRIC, BoundarySpectrum, Eigenvalue, Pair
from rigsub.check.boundary.tangents import BoundaryFacts, boundary_facts, verify_tangents
from rigsub.check.charmap import MapClaims
from rigsub.check.eigen import Root, equal
from rigsub.check.enclosures import inside
from rigsub.check.field import field_order
from rigsub.check.lattice import U
from rigsub.check.numbers import ZERO, Num
from rigsub.check.report import CheckFailure, CheckReport
from rigsub.check.run import escalating, run_check
from rigsub.check.spectrum_claims import match_eigenvalues
from rigsub.kernel.boundary_model import BoundaryCertificate, is_boundary_certificate, read_boundary_certificate
from rigsub.kernel.codec import Reader
from rigsub.kernel.errors import SchemaError, Undecided
from rigsub.kernel.model import certificate_json
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import BoundaryStep, BoundaryType, CheckVerdict, Verdict

LOOP_WEIGHTS = ("alpha", "beta", "gamma", "delta")
CC_WEIGHTS = ("alpha", "beta", "gamma", "delta1", "delta2", "eta1", "eta2")
VERDICT_OF = {
    Truth.TRUE: CheckVerdict.CERTIFIED,
    Truth.FALSE: CheckVerdict.REFUTED,
    Truth.UNKNOWN: CheckVerdict.INCONCLUSIVE,
}


def boundary_json(source: str | bytes | dict[str, Any]) -> dict[str, Any] | None:
    """The parsed JSON of a certificate that names the boundary schema, else None. Text is parsed by the kernel's
    strict parser (rigsub.kernel.model.certificate_json) when it names the schema at all; text it refuses is left
    to the certificate reader, which refuses it with the reason."""
    if isinstance(source, dict):
        return source if is_boundary_certificate(source) else None
    if not isinstance(source, (str, bytes)):
        return None  # the certificate reader refuses it with the reason
    marker = "rigsub-boundary-certificate"
    if (marker if isinstance(source, str) else marker.encode()) not in source:  # type: ignore[operator]
        return None
    try:
        data = certificate_json(source)
    except SchemaError:
        return None
    return data if is_boundary_certificate(data) else None


def is_boundary_source(source: str | bytes | dict[str, Any]) -> bool:
    """Whether a certificate (text or parsed JSON) names the boundary schema."""
    return boundary_json(source) is not None


def check_boundary_certificate(source: str | bytes | dict[str, Any]) -> CheckReport:
    """Verify a boundary certificate (its JSON text or the parsed JSON). Bad input is a failed check with the reason,
    never an exception; a defect of the checker itself is reported as such."""
    return check_boundary_and_read(source)[0]


def check_boundary_and_read(source: str | bytes | dict[str, Any]) -> tuple[CheckReport, BoundaryCertificate | None]:
    """The report of ``check_boundary_certificate`` and the certificate as the checker read it (None when it is
    unreadable)."""
    return run_check(source, read_boundary_certificate, lambda c: c.faces, _prove, valence_kind="k")


def _prove(certificate: BoundaryCertificate, reader: Reader) -> tuple[list[str], int]:
    """The claims of a boundary certificate proved; a certificate that stops at an undecided spectrum is accepted
    as inconclusive when the checker cannot decide it either."""
    field_order(reader.orders, max(certificate.faces, 3))
    checker = _BoundaryChecker(certificate)

    def exhausted(err: Undecided, bits: int) -> list[str] | None:
        if checker.stage == "spectrum" and _claims_undecided_spectrum(certificate):
            return [f"the spectrum is not decided at {bits} bits either ({err}): inconclusive, as claimed"]
        return None

    return escalating(checker.run, certificate.precision, exhausted, reader.proof_steps)


def _claims_undecided_spectrum(c: BoundaryCertificate) -> bool:
    """An inconclusive certificate that stops at an undecided spectrum (its only claim: not decided)."""
    return (
        c.claim.verdict is Verdict.INCONCLUSIVE
        and c.spectrum.verdict is Verdict.INCONCLUSIVE
        and c.spectrum.pair is None
        and c.claim.checks == {BoundaryStep.SPECTRUM.value: CheckVerdict.INCONCLUSIVE}
        and c.claim.outcome is None
        and c.boundary_data is None
        and c.characteristic_map is None
    )


def _num(value: Any) -> Num:
    return Num.of(value)


def _rational(q: Fraction) -> Num:
    return Num.rational(fmpq(q.numerator, q.denominator))


class _BoundaryChecker:
    """The exact part of a check (once) and the ball part (at each precision)."""

    def __init__(self, c: BoundaryCertificate) -> None:
        self.c = c
        d = c.scheme.definition
        if d.sha256() != c.scheme.sha256:
            raise CheckFailure("the scheme definition does not match its SHA-256 (scheme.sha256)")
        loop = d.scheme.startswith("loop-")
        if d.lattice.value != ("triangle" if loop else "quad"):
            raise CheckFailure(f"scheme.definition.lattice {d.lattice.value!r} is not the lattice of {d.scheme}")
        corner = d.scheme.endswith("-corner")
        if corner:
            if d.theta is None or not (0 < d.theta < 2) or d.theta == 1:
                raise CheckFailure("scheme.definition.theta: a corner needs an angle theta/pi in (0, 1) or (1, 2)")
            expected = BoundaryType.CONVEX if d.theta < 1 else BoundaryType.CONCAVE
        else:
            if d.theta is not None:
                raise CheckFailure("scheme.definition.theta: a smooth boundary vertex has no corner angle")
            expected = BoundaryType.SMOOTH
        if d.claim is not expected:
            raise CheckFailure(
                f"scheme.definition.claim is {d.claim.value!r}, but the rule's angle means {expected.value!r}"
            )
        names = LOOP_WEIGHTS if loop else CC_WEIGHTS
        if set(d.weights) != set(names):
            raise CheckFailure(f"scheme.definition.weights must name exactly {', '.join(names)}")
        w = {name: _num(d.weights[name]) for name in names}
        derived: dict[str, Num] = {}
        if not loop:
            derived = {
                "eps1": Num.rational(1) - w["gamma"] - w["delta1"] - w["delta1"] - w["delta2"] - w["delta2"],
                "eps2": Num.rational(1) - w["eta1"] - w["eta2"] - w["eta2"],
            }
        if set(d.derived) != set(derived) or any(_num(d.derived[k]) != v for k, v in derived.items()):
            raise CheckFailure("scheme.definition.derived is not what affine invariance fixes (eps1, eps2)")
        if not (0 <= d.tension < 1):
            raise CheckFailure("scheme.definition.tension must lie in [0, 1)")
        for name, value in w.items():
            if not value.is_real():
                raise CheckFailure(f"scheme.definition.weights.{name} is not real")
        self.rules = BoundaryRules(
            loop,
            d.faces,
            w["alpha"],
            w["beta"],
            w["gamma"],
            w["delta"] if loop else w["delta1"],
            ZERO if loop else w["delta2"],
            ZERO if loop else w["eta1"],
            ZERO if loop else w["eta2"],
            None if d.tension == 0 else _rational(d.tension),
        )
        self.cx: Complex = self.rules.complex
        self.labels, self.rows = subdivision_matrix(self.rules)
        self.parts: Parts = split(self.cx, self.labels, self.rows)
        self.step = Refinement(self.rules)
        self.stage = "definition"

    # -- the check at one precision ------------------------------------------------------------------------------------
    def run(self) -> list[str]:
        c = self.c
        k = self.cx.k
        self.verified = [
            f"S rebuilt exactly on N_2 ({len(self.labels)} points, k = {k}): affine, commuting with the reflection; "
            f"parts of sizes {len(self.parts.s_sym)} and {len(self.parts.s_anti)}"
        ]
        self.steps: dict[str, CheckVerdict] = {}
        self.stage = "spectrum"
        spectrum = BoundarySpectrum(self.parts.s_sym, self.parts.s_anti)
        pair = spectrum.pair()
        self.stage = "claims"
        self._compare_spectrum(spectrum, pair)
        self.steps[BoundaryStep.SPECTRUM.value] = CheckVerdict(pair.verdict)
        if pair.verdict != "certified":
            for key in ("boundary_data", "characteristic_map"):
                if getattr(c, key) is not None:
                    raise CheckFailure(f"{key} is recorded, but the spectrum is {pair.verdict}: there is no map")
            return self._finish(Verdict(pair.verdict), None)
        assert pair.a is not None and pair.c is not None
        facts = boundary_facts(self.cx, self.labels, self.rows, self.step, pair.a, pair.c)
        self._compare_facts(facts)
        vanishing = facts.zero == (True, True)
        self.steps[BoundaryStep.BOUNDARY_DATA.value] = CheckVerdict.REFUTED if vanishing else CheckVerdict.CERTIFIED
        if vanishing:
            if c.characteristic_map is not None:
                raise CheckFailure("characteristic_map is recorded, but Phi vanishes on the whole boundary")
            return self._finish(Verdict.REFUTED, None)
        cm = c.characteristic_map
        if cm is None:
            # the producer could not enclose the map: sound only as an inconclusive verdict
            self.steps[BoundaryStep.MAP.value] = CheckVerdict.INCONCLUSIVE
            return self._finish(Verdict.INCONCLUSIVE, None)
        claims, parities = self._map(cm, pair, facts)
        self.steps[BoundaryStep.MAP.value] = CheckVerdict.CERTIFIED
        if cm.regularity is None:
            raise CheckFailure("characteristic_map.regularity is missing: the Jacobian's sign is not recorded")
        regularity = claims.verify_regularity(self._scaled_regularity(cm.regularity))
        self.verified.extend(claims.verified)
        self.steps[BoundaryStep.REGULARITY.value] = VERDICT_OF[regularity]
        if regularity is not Truth.TRUE:
            if cm.tangents is not None or cm.injectivity is not None:
                raise CheckFailure("tangents or injectivity are recorded, but the Jacobian's sign is not proved")
            return self._finish(Verdict(VERDICT_OF[regularity].value), None)
        if cm.tangents is None:
            raise CheckFailure("characteristic_map.tangents is missing (BGZ Thm 4.3)")
        tangents = verify_tangents(
            cm.tangents, claims, self.cells, self.sectors, pair, facts, parities, cm.regularity.sign, c.depth
        )
        self.verified.append(tangents.note)
        self.steps[BoundaryStep.TANGENTS.value] = VERDICT_OF[tangents.truth]
        if tangents.truth is not Truth.TRUE:
            if cm.injectivity is not None:
                raise CheckFailure("injectivity is recorded, but the boundary (Thm 4.3) is not established")
            return self._finish(Verdict(VERDICT_OF[tangents.truth].value), None)
        outcome = tangents.outcome
        assert outcome is not None
        inj = cm.injectivity
        if inj is None:
            raise CheckFailure("characteristic_map.injectivity is missing (BGZ Thm 4.4)")
        from rigsub.check.boundary.injectivity import verify_image, verify_preimage

        preimage, r0_squared = verify_preimage(inj, claims, c.depth)
        self.steps[BoundaryStep.PREIMAGE.value] = VERDICT_OF[preimage]
        self.verified.append(f"Thm 4.4 (1): Phi^-1(0) = {{0}} is {preimage.value}")
        if preimage is Truth.TRUE:
            assert r0_squared is not None
            image = verify_image(inj, claims, parities, pair, r0_squared)
            self.steps[BoundaryStep.IMAGE.value] = VERDICT_OF[image]
            self.verified.append(f"Thm 4.4 (4): a point outside the image is {image.value}")
        elif inj.image is not Truth.UNKNOWN or inj.separations:
            raise CheckFailure("injectivity.image is recorded, but Phi^-1(0) = {0} is not proved")
        if outcome is not c.scheme.definition.claim:
            self.steps[BoundaryStep.CLAIM.value] = CheckVerdict.REFUTED
            return self._finish(Verdict.REFUTED, outcome)
        if (
            self.steps.get(BoundaryStep.PREIMAGE.value) is not CheckVerdict.CERTIFIED
            or self.steps.get(BoundaryStep.IMAGE.value) is not CheckVerdict.CERTIFIED
        ):
            return self._finish(Verdict.INCONCLUSIVE, outcome)
        self.steps[BoundaryStep.CLAIM.value] = CheckVerdict.CERTIFIED
        return self._finish(Verdict.CERTIFIED, outcome)

    def _finish(self, verdict: Verdict, outcome: BoundaryType | None) -> list[str]:
        """Compare the claim with the checker's steps, outcome and verdict (the contract's rule)."""
        claim = self.c.claim
        if claim.checks != self.steps:
            raise CheckFailure(
                f"claim.checks is {_show(claim.checks)}, but the re-derived steps are {_show(self.steps)}"
            )
        if claim.outcome is not outcome:
            shown = None if outcome is None else outcome.value
            raise CheckFailure(f"claim.outcome is {_value(claim.outcome)}, but the re-derived boundary type is {shown}")
        if claim.verdict is not verdict:
            raise CheckFailure(
                f"claim.verdict is '{claim.verdict.value}', but the re-derived proofs give '{verdict.value}'"
            )
        refuted_by = None
        if verdict is Verdict.REFUTED:
            order = list(BoundaryStep)
            refuted = [BoundaryStep(s) for s, v in self.steps.items() if v is CheckVerdict.REFUTED]
            refuted_by = min(refuted, key=order.index) if refuted else None
        if claim.refuted_by is not refuted_by:
            raise CheckFailure(
                f"claim.refuted_by is {_value(claim.refuted_by)}, but the re-derived step is {_value(refuted_by)}"
            )
        self.verified.append(f"verdict {verdict.value} re-derived" + ("" if outcome is None else f" ({outcome.value})"))
        return self.verified

    # -- the spectrum --------------------------------------------------------------------------------------------------
    def _compare_spectrum(self, spectrum: BoundarySpectrum, pair: Pair) -> None:
        s = self.c.spectrum
        if [p.part.value for p in s.parts] != [SYMMETRIC, ANTISYMMETRIC]:
            raise CheckFailure("spectrum.parts must list the symmetric part, then the antisymmetric part")
        for i, (record, name) in enumerate(zip(s.parts, (SYMMETRIC, ANTISYMMETRIC), strict=True)):
            size = len(self.parts.s_sym if name == SYMMETRIC else self.parts.s_anti)
            if record.size != size:
                raise CheckFailure(f"spectrum.parts[{i}].size is {record.size}, the {name} part has {size} points")
            match_eigenvalues(
                spectrum.roots[name],
                record.eigenvalues,
                f"spectrum.parts[{i}].eigenvalues",
                f"the {name} part",
                lambda value, _where: _num(value),
            )
        self.verified.append("every eigenvalue of both parts enclosed by the checker; the recorded ones hold")
        if s.verdict.value != pair.verdict:
            raise CheckFailure(
                f"spectrum.verdict is '{s.verdict.value}', but the checker's spectrum gives '{pair.verdict}' "
                f"({pair.reason})"
            )
        if pair.verdict == "certified":
            assert pair.a is not None and pair.c is not None
            if s.pair is None or s.refutation is not None:
                raise CheckFailure("a certified spectrum records its dominant pair (spectrum.pair) and no refutation")
            if s.pair.kind.value != pair.kind:
                raise CheckFailure(f"spectrum.pair.kind is '{s.pair.kind.value}', the checker derives '{pair.kind}'")
            for name, member, mine in (("a", s.pair.a, pair.a), ("c", s.pair.c, pair.c)):
                where = f"spectrum.pair.{name}"
                if member.part.value != mine.part:
                    raise CheckFailure(
                        f"{where}.part is '{member.part.value}', lambda_{name} lies in the {mine.part} part"
                    )
                inside(member.value, mine.root.ball.real, f"{where}.value")
                if member.exact is not None and not equal(
                    Root(_num(member.exact).ball(), 1, _num(member.exact)), mine.root
                ):
                    raise CheckFailure(f"{where}.exact is not lambda_{name}'s exact value")
            largest = _largest_modulus(pair.others)
            if largest is not None:
                inside(s.pair.bound, largest, "spectrum.pair.bound")
                if not s.pair.bound < pair.c.root.ball.real:
                    if s.pair.bound > pair.c.root.ball.real:
                        raise CheckFailure("spectrum.pair.bound is not below lambda_c")
                    raise Undecided("spectrum.pair.bound is not separated from lambda_c at this precision")
            self.verified.append(
                f"dominant pair ({pair.kind}) derived exactly; every other eigenvalue strictly smaller"
            )
            return
        if s.pair is not None:
            raise CheckFailure(f"spectrum.pair is recorded, but the spectrum is {pair.verdict}")
        if s.refutation is None:
            raise CheckFailure(f"a {pair.verdict} spectrum records the failing hypothesis (spectrum.refutation)")
        if s.refutation.condition.value != pair.condition:
            raise CheckFailure(
                f"spectrum.refutation.condition is '{s.refutation.condition.value}', the checker finds "
                f"'{pair.condition}' ({pair.reason})"
            )
        if pair.verdict == "refuted" and not s.refutation.witnesses and pair.shown:
            raise CheckFailure("spectrum.refutation records no witness eigenvalue")
        for i, w in enumerate(s.refutation.witnesses):
            where = f"spectrum.refutation.witnesses[{i}]"
            found = [
                (e, j)
                for e, j in zip(pair.shown, pair.defective or (None,) * len(pair.shown), strict=True)
                if e.part == w.part.value and w.value.overlaps(e.root.ball)
            ]
            if len(found) != 1:
                raise CheckFailure(
                    f"{where} is not an eigenvalue of the {w.part.value} part that shows the condition fails"
                )
            e, defective = found[0]
            inside(w.value, e.root.ball, f"{where}.value")
            if w.multiplicity != e.multiplicity:
                raise CheckFailure(f"{where}.multiplicity is {w.multiplicity}, the checker finds {e.multiplicity}")
            if w.exact is not None and not equal(Root(_num(w.exact).ball(), 1, _num(w.exact)), e.root):
                raise CheckFailure(f"{where}.exact is not the eigenvalue's exact value")
            if w.defective is not None and defective is not None and w.defective != defective:
                raise CheckFailure(f"{where}.defective is {w.defective}, the exact rank says {defective}")
            if w.defective is not None and defective is None:
                jordan = e.multiplicity >= 2 and spectrum.jordan(e)
                if w.defective != jordan:
                    raise CheckFailure(f"{where}.defective is {w.defective}, the exact rank says {jordan}")
        self.verified.append(f"spectrum {pair.verdict}: {pair.condition} ({pair.reason}), witnesses re-derived")

    # -- the boundary facts --------------------------------------------------------------------------------------------
    def _compare_facts(self, facts: BoundaryFacts) -> None:
        data = self.c.boundary_data
        if data is None:
            raise CheckFailure("a certified spectrum records the exact boundary facts (boundary_data)")
        mine = (facts.boundary_invariant, facts.half_line_invariant, facts.zero, facts.rank_one)
        theirs = (data.boundary_invariant, data.half_line_invariant, tuple(data.zero), data.rank_one)
        for name, a, b in zip(
            ("boundary_invariant", "half_line_invariant", "zero", "rank_one"), theirs, mine, strict=True
        ):
            if a != b:
                raise CheckFailure(f"boundary_data.{name} is {a}, the exact boundary structure gives {b}")
        self.verified.append(f"exact boundary facts re-derived (zero = {facts.zero}, rank one = {facts.rank_one})")

    # -- the map ---------------------------------------------------------------------------------------------------
    def _map(self, cm: Any, pair: Pair, facts: BoundaryFacts) -> tuple[MapClaims, tuple[int, int]]:
        assert pair.a is not None and pair.c is not None
        vectors = []
        exact_vectors: list[dict[Label, Num] | None] = []
        parities = []
        for i, (member, record, zero) in enumerate(zip((pair.a, pair.c), cm.eigenvectors, facts.zero, strict=True)):
            where = f"characteristic_map.eigenvectors[{i}]"
            if record.part.value != member.part:
                raise CheckFailure(
                    f"{where}.part is '{record.part.value}', its eigenvalue lies in the {member.part} part"
                )
            sym = member.part == SYMMETRIC
            parities.append(1 if sym else -1)
            plabels = self.parts.symmetric if sym else self.parts.antisymmetric
            matrix = self.parts.s_sym if sym else self.parts.s_anti
            ball = acb_mat([[x.ball() for x in row] for row in matrix])
            hint = {tuple(lab): acb(v) for lab, v in zip(record.labels, record.entries, strict=False)}
            lam = acb(member.root.ball.real)
            normalised: Label = tuple(record.normalised)
            zeros = facts.zero_labels if zero else set()
            exact_value = member.root.value
            if exact_value is not None:
                exact_vector = exact_eigenvector(matrix, plabels, exact_value, normalised)
                exact_values = extend_exact(self.cx, self.step, self.labels, plabels, exact_vector, sym, exact_value)
                values = {label: v.ball() for label, v in exact_values.items()}
                exact_vectors.append(exact_values)
            else:
                exact_vectors.append(None)
                part_vector = enclose(ball, plabels, lam, normalised, hint)
                values = extend(self.cx, self.step, self.labels, plabels, part_vector, sym, lam, zeros)
            expected = sorted(values)
            if [tuple(lab) for lab in record.labels] != expected:
                raise CheckFailure(f"{where}.labels are not the points of N_5 in order")
            if len(record.entries) != len(expected):
                raise CheckFailure(f"{where}.entries holds {len(record.entries)} entries for {len(expected)} labels")
            for lab, entry in zip(expected, record.entries, strict=True):
                inside(entry, values[lab].real, f"{where}.entries at {list(lab)}")
            vectors.append(values)
        self.verified.append(
            "both dominant eigenvectors enclosed again (Krawczyk), extended to N_5; the recorded ones hold"
        )
        pieces = MapPieces(self.cx, vectors[0], vectors[1], (exact_vectors[0], exact_vectors[1]))
        cells: list[Cell] = []
        sectors: list[int] = []
        polys = []
        for sector in fundamental_sectors(self.cx.k):
            for cell in ring_cells(self.cx.triangular, self.cx.k, sector):
                cells.append(cell)
                sectors.append(sector)
                polys.append(pieces.piece(sector, cell))
        if len(cm.patches) != len(cells):
            raise CheckFailure(
                f"characteristic_map.patches: {len(cm.patches)} recorded, the fundamental ring has {len(cells)}"
            )
        for j, (record, cell, sector, poly) in enumerate(zip(cm.patches, cells, sectors, polys, strict=True)):
            where = f"characteristic_map.patches[{j}]"
            if record.sector != sector or tuple(tuple(p) for p in record.cell) != cell:
                raise CheckFailure(
                    f"{where}: sector {record.sector} cell {list(record.cell)} is not the ring's cell {j}"
                )
            boundary = sector == 0 and sum(1 for _, y in cell if y == 0) >= 1
            if record.boundary != boundary:
                raise CheckFailure(
                    f"{where}.boundary is {record.boundary}, the cell {'touches' if boundary else 'misses'} spoke 0"
                )
            coefficients = bernstein(poly, self.cx.triangular)
            exact_a = pieces.exact_bernstein(sector, cell, 0)
            exact_c = pieces.exact_bernstein(sector, cell, 1)
            for name, recorded, mine in (
                (
                    "f_a",
                    record.f_a,
                    [x.real for x in coefficients] if exact_a is None else [v.ball().real for v in exact_a],
                ),
                (
                    "f_c",
                    record.f_c,
                    [x.imag for x in coefficients] if exact_c is None else [v.ball().real for v in exact_c],
                ),
            ):
                if len(recorded) != len(mine):
                    raise CheckFailure(f"{where}.{name} holds {len(recorded)} coefficients, not {len(mine)}")
                for n, (theirs, own) in enumerate(zip(recorded, mine, strict=True)):
                    inside(theirs, own, f"{where}.{name}[{n}]")
        self.verified.append(f"Bézier pieces of Phi recomputed from the checker's own pieces ({len(cells)} cells)")
        self.cells, self.sectors = cells, sectors
        scaled = [tuple((U * x, U * y) for x, y in cell) for cell in cells]
        degree: Any = 4 if self.cx.triangular else [3, 3]
        return MapClaims(scaled, polys, degree, self.c.depth, max(self.cx.k, 3)), (parities[0], parities[1])

    @staticmethod
    def _scaled_regularity(reg: Any) -> Any:
        """The recorded witnesses' points in the checker's chart units (1/6 of a lattice step)."""
        return replace(
            reg,
            witnesses=tuple(replace(w, point=(w.point[0] * U, w.point[1] * U)) for w in reg.witnesses),
        )


def _largest_modulus(others: tuple[Eigenvalue, ...]) -> arb | None:
    """A ball holding the largest modulus of the eigenvalues (None for none)."""
    if not others:
        return None
    best = abs(others[0].root.ball)
    for e in others[1:]:
        best = best.max(abs(e.root.ball))
    return best


def _show(checks: dict[str, CheckVerdict]) -> str:
    return "{" + ", ".join(f"{k}: {v.value}" for k, v in sorted(checks.items())) + "}"


def _value(x: Any) -> str:
    return "null" if x is None else repr(x.value)


__all__ = ["boundary_json", "check_boundary_certificate", "is_boundary_source"]
