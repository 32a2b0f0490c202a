"""Re-derive every claim of a certificate from its exact scheme definition; never trust a recorded value.

Order: the schema and every size bound (rigsub.kernel.model); the definition's hash; the rows of S rebuilt from
the definition, tuned where it says so, with exact invariance, affine and symmetry checks; the checker's own
spectrum of every Fourier block, matched one to one with the recorded eigenvalues (each recorded ball must
contain the checker's enclosure, multiplicities equal, recorded exact values equal exactly); the spectral verdict
and its refutation witnesses, lambda, mu, their blocks, the curvature class, p* and the Jordan flag derived by
the checker and compared; the shape claims (umlauf2005 §5-6, check.shape) re-derived and compared; for tuned rules
that keep another definition's eigenvectors, that proved exactly (check.kept) and the map then checked on the kept
rules' rows; the eigenvector enclosed again (Krawczyk); the characteristic map recomputed from the
checker's own pieces and compared with the recorded Bézier data; every recorded proof about the map re-derived
whatever its truth (sign trees, witnesses, winding pieces, the cone test); the verdict and the per-check claims
derived by the shared rule (rigsub.kernel.outcome) and compared.

What the balls do not decide at one precision is retried at twice the precision, up to max(4 x recorded, 1024)
bits (rigsub.kernel.limits.MAX_CHECK_PRECISION at most); what stays undecided fails, except a claim that the
spectrum is itself undecided.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from functools import partial
from typing import Any

from flint import acb, acb_poly, arb, fmpq

from rigsub.check.algebra import Matrix, exact_work
from rigsub.check.boundary.verify import boundary_json, check_boundary_and_read
from rigsub.check.charmap import MapClaims
from rigsub.check.conditions import Located, SpectralFacts, derive
from rigsub.check.cones import verify_cones
from rigsub.check.eigen import Root, SymbolView, block_roots, components, equal, modulus_is, provably_real
from rigsub.check.eigenvector import verified_eigenvector
from rigsub.check.enclosures import inside
from rigsub.check.exact_zero import verify_exact_zero
from rigsub.check.field import field_order
from rigsub.check.geometry import RING, Cell, local_coordinates
from rigsub.check.kept import check_kept_definition, keeps_eigenvector
from rigsub.check.lattice import CENTRE, U
from rigsub.check.neighbourhood import Neighbourhood, check_structure, exact
from rigsub.check.numbers import Num
from rigsub.check.pieces import RegularPieces, check_layout, poly_add, poly_eval, regular_pieces
from rigsub.check.report import CheckFailure, CheckReport
from rigsub.check.ring import Outward, ring, scale_of, smallest_scale, stated_template_point
from rigsub.check.ring import name as ring_name
from rigsub.check.rotation import RotationBlocks
from rigsub.check.run import escalating, run_check
from rigsub.check.shape import verify_shape
from rigsub.check.symbol import LaurentValue, SharedEigenvalues
from rigsub.check.tuning import apply_tuning
from rigsub.check.winding import verify_winding
from rigsub.kernel.boundary_model import BoundaryCertificate
from rigsub.kernel.codec import Reader
from rigsub.kernel.errors import SchemaError, Undecided
from rigsub.kernel.limits import MAX_EXACT_WORK, MAX_RING_SCALE, MAX_TUNED_VALENCE
from rigsub.kernel.model import Certificate, CheckClaim, Spectrum, read_certificate
from rigsub.kernel.outcome import MapOutcome, combine
from rigsub.kernel.vocabulary import CheckVerdict, Curvature, Method, Symmetry, Verdict


def check_certificate(source: str | bytes | dict[str, Any]) -> CheckReport:
    """Verify a certificate (its JSON text or the parsed JSON). Bad input is a failed check with the reason, never
    an exception; a defect of the checker itself is reported as such, not as a bad certificate."""
    return check_and_read(source)[0]


def check_and_read(
    source: str | bytes | dict[str, Any],
) -> tuple[CheckReport, Certificate | BoundaryCertificate | None]:
    """The report of ``check_certificate`` and the certificate as the checker read it (None when it is unreadable),
    so that a caller binding the certificate to a scheme does not parse it a second time. A boundary certificate
    (rigsub.kernel.boundary_model) is checked by rigsub.check.boundary."""
    boundary = boundary_json(source)
    if boundary is not None:
        return check_boundary_and_read(boundary)
    return run_check(source, read_certificate, lambda c: c.valence, _prove)


def _prove(certificate: Certificate, reader: Reader) -> tuple[list[str], int]:
    """The claims of an interior certificate proved (its numbers in the cyclotomic field its reading saw)."""
    checker = _Checker(certificate, field_order(reader.orders, certificate.valence))
    return escalating(checker.run, certificate.precision)


class _Checker:
    """The exact part of a check (computed once) and the ball part (computed at each precision)."""

    def __init__(self, certificate: Certificate, field: int) -> None:
        self.c = certificate
        definition = certificate.scheme.definition
        if definition.sha256() != certificate.scheme.sha256:
            raise CheckFailure("the scheme definition does not match its SHA-256 (scheme.sha256)")
        if definition.valence != certificate.valence:
            raise CheckFailure("valence: the certificate's valence differs from its scheme definition's")
        self.n = n = certificate.valence
        if (definition.tuning or definition.keeps is not None) and n > MAX_TUNED_VALENCE:
            raise SchemaError(f"tuned certificates are checked up to valence {MAX_TUNED_VALENCE}, not {n}")
        self.space = Neighbourhood(definition)
        check_layout(definition)
        self.order = self.space.sector_order()
        _affordable_definition(definition, len(self.order), field)
        rows = self.space.listed_rows()  # without circulant parts (none in a tuned definition)
        if definition.tuning:
            rows = apply_tuning(rows, n, self.order, definition.tuning)
        check_structure(self.space, rows, self.space.circulants)
        _holds_the_rings_control_points(definition, self.space)
        self.rows = rows
        self.blocks = RotationBlocks(rows, n, self.order, self.space.circulants)
        self.kept: tuple[Neighbourhood, RotationBlocks] | None = None
        if definition.keeps is not None:
            kept = check_kept_definition(definition)
            space = Neighbourhood(kept)
            kept_rows = space.rows()
            check_structure(space, kept_rows)
            self.kept = (space, RotationBlocks(kept_rows, n, space.sector_order()))
        self.map_space = self.space
        self.outward = Outward(self.space)
        self.scale = 0
        self.parts = {0: components(self.blocks.pattern(0)), 1: components(self.blocks.pattern(1))}
        self._exact: dict[int, Matrix] = {}
        self._pieces: RegularPieces | None = None
        self.verified: list[str] = []
        """What this check verified, in order (reset at each precision)."""
        self.roots: dict[int, list[Root]] = {}
        """The checker's own eigenvalues of every block (set by the spectrum stage)."""
        self.entries: dict[tuple[int, int], acb] = {}
        """The verified enclosure of lambda's eigenvector at the sector-0 points (set by the eigenvector stage; the
        outward extension adds points beyond the neighbourhood)."""
        self.lam: acb | None = None
        """lambda's ball, set with ``entries``."""
        self.structure_note = f"S rebuilt exactly ({len(rows)} points of sector 0 and the centre): invariant, affine, "
        self.structure_note += "rotation and reflection symmetric"

    # -- the exact blocks ------------------------------------------------------------------------------------------
    def exact_block(self, j: int) -> Matrix:
        block = self._exact.get(j)
        if block is None:
            block = self.blocks.exact(j)
            self._exact[j] = block
        return block

    def _exact_part(self, j: int) -> Callable[[list[int]], Matrix]:
        def part(indices: list[int]) -> Matrix:
            if len(indices) == 1 and j not in self._exact:
                return self.blocks.exact(j, indices, indices)
            block = self.exact_block(j)
            return [[block[r][c] for c in indices] for r in indices]

        return part

    # -- the check at one precision ----------------------------------------------------------------------------------
    def run(self) -> list[str]:
        c = self.c
        self.verified = [self.structure_note]
        spectrum = c.spectrum
        claim = c.claim
        if spectrum is None:
            if (
                claim.verdict is not Verdict.INCONCLUSIVE
                or claim.checks.spectrum.verdict is not CheckVerdict.INCONCLUSIVE
            ):
                raise CheckFailure(f"a {claim.verdict.value} certificate without spectral data")
            if c.shape is not None:
                raise CheckFailure("shape is recorded, but the certificate records no spectrum")
            self._no_map_sections("the certificate records no spectrum")
            self._undecided_checks()
            return self.verified
        if spectrum.symmetry is not Symmetry.ROTATION:
            raise CheckFailure(
                f"spectrum.symmetry {spectrum.symmetry.value!r} is not this scheme's symmetry 'rotation'"
            )
        roots = self._spectrum(spectrum)
        self.roots = roots
        facts = self._facts(roots, spectrum)
        if facts is None and c.shape is not None:
            raise CheckFailure("shape is recorded, but the spectrum is undecided")
        if facts is None:
            self._no_map_sections("the spectrum is undecided")
            self._undecided_checks()
            return self.verified
        self._compare_spectrum(spectrum, facts)
        shape_note = verify_shape(c.shape, facts, roots, self.n)
        if shape_note is not None:
            self.verified.append(shape_note)
        if facts.verdict is Verdict.REFUTED:
            if claim.verdict is not Verdict.REFUTED:
                raise CheckFailure(f"the spectrum is refuted, but claim.verdict is '{claim.verdict.value}'")
            self._no_map_sections("the spectrum is refuted")
            self._claim(claim.checks.regularity, CheckVerdict.NOT_APPLICABLE, (), "claim.checks.regularity")
            self._claim(claim.checks.injectivity, CheckVerdict.NOT_APPLICABLE, (), "claim.checks.injectivity")
            if claim.routes:
                raise CheckFailure("claim.routes records injectivity methods, but the spectrum is refuted")
            return self.verified
        assert facts.lam is not None
        outcome = self._map(facts.lam)
        self._compare_outcome(outcome)
        return self.verified

    def _undecided_checks(self) -> None:
        claim = self.c.claim
        if claim.verdict is not Verdict.INCONCLUSIVE:
            raise CheckFailure(f"claim.verdict is '{claim.verdict.value}', but the spectrum is undecided")
        self._claim(claim.checks.spectrum, CheckVerdict.INCONCLUSIVE, (Method.CERTIFIED_EIGENVALUES,), "spectrum")
        self._claim(claim.checks.regularity, CheckVerdict.INCONCLUSIVE, (), "claim.checks.regularity")
        self._claim(claim.checks.injectivity, CheckVerdict.INCONCLUSIVE, (), "claim.checks.injectivity")
        if claim.routes:
            raise CheckFailure("claim.routes records injectivity methods, but the spectrum is undecided")

    def _claim(self, recorded: CheckClaim, verdict: CheckVerdict, methods: tuple[Method, ...], where: str) -> None:
        if (
            recorded.verdict is not verdict
            or set(recorded.methods) != set(methods)
            or len(recorded.methods) != len(set(recorded.methods))
        ):
            shown = " + ".join(m.value for m in methods) or "-"
            mine = " + ".join(m.value for m in recorded.methods) or "-"
            raise CheckFailure(
                f"{where} records '{recorded.verdict.value}' by '{mine}', but the re-derived proofs give "
                f"'{verdict.value}' by '{shown}'"
            )

    def _no_map_sections(self, why: str) -> None:
        for key in ("eigenvector", "characteristic_map", "cones"):
            if getattr(self.c, key) is not None:
                raise CheckFailure(f"{key} is recorded, but {why}: there is no characteristic map to record")

    # -- the spectrum -------------------------------------------------------------------------------------------------
    def _spectrum(self, spectrum: Spectrum) -> dict[int, list[Root]]:
        """The checker's own eigenvalues of every block, matched one to one with the recorded ones."""
        n = self.n
        listed = [b.block for b in spectrum.blocks]
        if listed != list(self.blocks.indices()):
            raise CheckFailure(f"spectrum.blocks lists blocks {listed[:12]}, expected 0..{n // 2} in order")
        roots: dict[int, list[Root]] = {}
        symbol = self.blocks.symbol()
        shared = None if symbol is None else SharedEigenvalues(symbol)
        values: dict[tuple[int, int], LaurentValue] = {}
        for j in self.blocks.indices():
            _counts_fit(spectrum.blocks[j].eigenvalues, self.blocks.size(j), j)
        for j in self.blocks.indices():
            parts = self.parts[0 if j == 0 else 1]
            view = None
            if j and symbol is not None and shared is not None and not self.blocks.departs(j):
                view = SymbolView(symbol, shared, n, j, _rational_hints(spectrum.blocks[j].eigenvalues), values)
            ball_block = partial(self.blocks.ball, j)
            mine = block_roots(parts, ball_block, self._exact_part(j), self.blocks.size(j), view)
            self._match(mine, spectrum.blocks[j].eigenvalues, j)
            roots[j] = mine
        self.verified.append(f"every eigenvalue of blocks 0..{n // 2} enclosed by the checker; the recorded ones hold")
        return roots

    def _match(self, mine: list[Root], recorded: tuple[Any, ...], j: int) -> None:
        where = f"spectrum.blocks[{j}].eigenvalues"
        if len(recorded) != len(mine):
            raise CheckFailure(f"{where} lists {len(recorded)} distinct eigenvalues, block {j} has {len(mine)}")
        used: set[int] = set()
        for i, item in enumerate(recorded):
            place = f"{where}[{i}]"
            hits = [k for k, r in enumerate(mine) if item.value.overlaps(r.ball)]
            if not hits:
                raise CheckFailure(f"{place}.value holds no eigenvalue of block {j}")
            if len(hits) > 1:
                raise Undecided(f"{place}.value meets several eigenvalues of block {j}")
            k = hits[0]
            if k in used:
                raise CheckFailure(f"{place}: block {j}'s eigenvalue is listed twice")
            used.add(k)
            _inside_root(item.value, mine[k], mine, f"{place}.value")
            if item.multiplicity != mine[k].multiplicity:
                raise CheckFailure(
                    f"{place}.multiplicity is {item.multiplicity}, the eigenvalue's multiplicity in block {j} is "
                    f"{mine[k].multiplicity}"
                )
            if item.exact is not None:
                value = exact(item.exact, self.n, f"{place}.exact")
                if not equal(Root(value.ball(), 1, value), mine[k]):
                    raise CheckFailure(f"{place}.exact is not the eigenvalue's exact value")

    def _facts(self, roots: dict[int, list[Root]], spectrum: Spectrum) -> SpectralFacts | None:
        """The checker's spectral verdict; None when undecided and the certificate claims it undecided."""
        claimed = self.c.claim.checks.spectrum.verdict
        try:
            return derive(roots, self.blocks, self.exact_block)
        except Undecided:
            if claimed is CheckVerdict.INCONCLUSIVE and spectrum.verdict is Verdict.INCONCLUSIVE:
                self._inconclusive_spectrum(spectrum)
                return None
            raise

    def _inconclusive_spectrum(self, spectrum: Spectrum) -> None:
        empty = spectrum.mu is None and not spectrum.mu_blocks and spectrum.p_star is None
        empty = empty and spectrum.curvature is Curvature.UNDECIDED and spectrum.mu_defective is None
        if not empty or spectrum.refutation is not None or spectrum.subdominance is not None:
            raise CheckFailure("an undecided spectrum records mu, its blocks, a class, p* or a refutation")
        if spectrum.lambda_ is not None or spectrum.lambda_blocks:
            raise CheckFailure("an undecided spectrum records lambda")
        self.verified.append("the spectrum is undecided at this precision, as recorded")

    def _compare_spectrum(self, spectrum: Spectrum, facts: SpectralFacts) -> None:
        claim = self.c.claim.checks.spectrum
        if spectrum.verdict is not facts.verdict:
            if not (spectrum.verdict is Verdict.INCONCLUSIVE and claim.verdict is CheckVerdict.INCONCLUSIVE):
                raise CheckFailure(
                    f"spectrum.verdict is '{spectrum.verdict.value}', the re-derived spectrum is "
                    f"'{facts.verdict.value}'"
                )
            self._inconclusive_spectrum(spectrum)
            raise CheckFailure(
                f"the spectrum is recorded undecided, but the checker decides it ({facts.verdict.value}); "
                "the certificate omits the proofs that follow"
            )
        self._claim(claim, CheckVerdict(facts.verdict.value), (Method.CERTIFIED_EIGENVALUES,), "claim.checks.spectrum")
        if facts.verdict is Verdict.REFUTED:
            self._compare_refutation(spectrum, facts)
            return
        assert facts.lam is not None
        if spectrum.refutation is not None:
            raise CheckFailure("spectrum.refutation is recorded, but the spectrum is certified")
        if spectrum.lambda_ is None or spectrum.mu is None:
            raise CheckFailure("a certified spectrum records lambda and mu")
        _inside_root(acb(spectrum.lambda_), facts.lam, self.roots[self.blocks.subdominant_block], "spectrum.lambda")
        if spectrum.lambda_blocks != facts.lambda_blocks:
            raise CheckFailure(
                f"spectrum.lambda_blocks is {list(spectrum.lambda_blocks)}, not {list(facts.lambda_blocks)}"
            )
        assert facts.mu is not None
        self._inside_mu(spectrum.mu, facts)
        if spectrum.mu_blocks != facts.mu_blocks:
            raise CheckFailure(
                f"mu is attained in blocks {list(facts.mu_blocks)}, not the recorded {list(spectrum.mu_blocks)} "
                "(spectrum.mu_blocks)"
            )
        if spectrum.curvature is not facts.curvature:
            raise CheckFailure(
                f"the curvature class is {facts.curvature.value}, not the recorded {spectrum.curvature.value} "
                "(spectrum.curvature)"
            )
        if isinstance(facts.p_star, arb):
            if not isinstance(spectrum.p_star, arb):
                raise CheckFailure(f"spectrum.p_star is {spectrum.p_star!r}, but mu > lambda^2 gives a finite p*")
            inside(spectrum.p_star, facts.p_star, "spectrum.p_star")
        elif spectrum.p_star != facts.p_star:
            raise CheckFailure(f"spectrum.p_star is {spectrum.p_star!r}, the re-derived p* is {facts.p_star!r}")
        if spectrum.mu_defective is not facts.mu_defective:
            decided = "not decided" if facts.mu_defective is None else str(facts.mu_defective).lower()
            raise CheckFailure(
                f"spectrum.mu_defective is {spectrum.mu_defective}, but whether an eigenvalue of modulus mu has a "
                f"Jordan block is {decided}"
            )
        if spectrum.subdominance is not facts.subdominance:
            raise CheckFailure("spectrum.subdominance is not 'strong' (lambda is simple in blocks 1 and n-1)")
        self.verified.append(
            f"lambda, mu (blocks {list(facts.mu_blocks)}), the class ({facts.curvature.value}) and p* re-derived"
        )

    def _inside_mu(self, recorded: arb, facts: SpectralFacts) -> None:
        """The recorded mu holds the checker's; a recorded exact point must be |mu's eigenvalue| exactly."""
        assert facts.mu is not None
        try:
            inside(recorded, facts.mu, "spectrum.mu")
        except Undecided:
            if not recorded.rad().is_zero() or not facts.attaining:
                raise
            j, top = facts.attaining[0]
            point = Root(acb(recorded), 1, Num.rational(_dyadic(recorded)))
            if not modulus_is(top, point, self.roots[j]):
                raise CheckFailure("spectrum.mu records an exact value that is not mu") from None

    def _compare_refutation(self, spectrum: Spectrum, facts: SpectralFacts) -> None:
        refutation = spectrum.refutation
        if refutation is None:
            raise CheckFailure("a refuted spectrum records no spectrum.refutation")
        if refutation.condition is not facts.condition:
            assert facts.condition is not None
            raise CheckFailure(
                f"spectrum.refutation.condition is '{refutation.condition.value}', but the first condition that "
                f"fails is '{facts.condition.value}'"
            )
        if not refutation.witnesses:
            raise CheckFailure("spectrum.refutation records no witness")
        lam = facts.lam
        others = [(j, r) for j, r in facts.witnesses if r is not lam]
        named_other = False
        for i, w in enumerate(refutation.witnesses):
            place = f"spectrum.refutation.witnesses[{i}]"
            found = self._witness(w, facts.witnesses, place)
            named_other = named_other or found[1] is not lam
        if others and not named_other:
            raise CheckFailure("spectrum.refutation names only lambda, not the eigenvalue that breaks the condition")
        for key in ("mu", "p_star", "mu_defective", "subdominance"):
            if getattr(spectrum, key) is not None:
                raise CheckFailure(f"spectrum.{key} is recorded, but only a certified spectrum has it")
        if spectrum.mu_blocks or spectrum.curvature is not Curvature.UNDECIDED:
            raise CheckFailure("spectrum.mu_blocks or a curvature class is recorded, but the spectrum is refuted")
        if spectrum.lambda_ is not None:
            if lam is None:
                raise CheckFailure("spectrum.lambda is recorded, but the refutation comes before lambda is defined")
            _inside_root(acb(spectrum.lambda_), lam, self.roots[self.blocks.subdominant_block], "spectrum.lambda")
        pair = self.blocks.orbit(self.blocks.subdominant_block)
        if spectrum.lambda_blocks != (pair if spectrum.lambda_ is not None else ()):
            raise CheckFailure("spectrum.lambda_blocks does not go with spectrum.lambda")
        assert facts.condition is not None
        self.verified.append(f"refuted: condition '{facts.condition.value}' fails, shown by the recorded eigenvalues")

    def _witness(self, w: Any, witnesses: tuple[Located, ...], place: str) -> Located:
        matches = [(j, r) for j, r in witnesses if j == w.block and w.value.overlaps(r.ball)]
        if len(matches) != 1:
            raise CheckFailure(f"{place} is not an eigenvalue that shows the condition fails")
        j, r = matches[0]
        _inside_root(w.value, r, self.roots[j], f"{place}.value")
        if w.exact is not None:
            value = exact(w.exact, self.n, f"{place}.exact")
            if not equal(Root(value.ball(), 1, value), r):
                raise CheckFailure(f"{place}.exact is not the eigenvalue's exact value")
        return matches[0]

    # -- the characteristic map ---------------------------------------------------------------------------------------
    def _map(self, lam: Root) -> MapOutcome:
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

    def _ring_cells(self) -> list[Cell]:
        """The recorded ring, which must be 2^k Omega for the smallest k whose refined templates avoid every stated
        row (derived here; rigsub.check.ring): only there are the regular pieces the characteristic map."""
        definition = self.c.scheme.definition
        patches = definition.patches
        if patches is None:
            raise CheckFailure("a certificate with Bézier data needs polynomial pieces (scheme.definition.patches)")
        cells = list(patches.ring_cells)
        recorded = scale_of(cells, definition.lattice.value)
        if recorded is None:
            raise CheckFailure(
                "scheme.definition.patches.ring_cells: the ring cells are not the segment domain Omega nor a ring "
                f"2^k Omega (k <= {MAX_RING_SCALE})"
            )
        scale, _ = smallest_scale(self.map_space, self._template)
        if recorded != scale:
            spoiler = stated_template_point(self.map_space, self._template, ring(definition.lattice.value, recorded))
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
        self.scale = scale
        return cells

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
        self.verified.append(f"characteristic map recomputed from the checker's own pieces ({len(cells)} patches)")
        return claims

    def _compare_outcome(self, outcome: MapOutcome) -> None:
        claim = self.c.claim
        if outcome.contradiction is not None:
            raise CheckFailure(f"the recorded proofs contradict each other: {outcome.contradiction}")
        if claim.verdict is not outcome.verdict:
            raise CheckFailure(
                f"claim.verdict is '{claim.verdict.value}', but the re-derived proofs give '{outcome.verdict.value}'"
            )
        self._claim(claim.checks.regularity, *outcome.regularity, "claim.checks.regularity")
        self._claim(claim.checks.injectivity, *outcome.injectivity, "claim.checks.injectivity")
        derived = {route.value: verdict for route, verdict in outcome.routes.items()}
        if claim.routes != derived:
            raise CheckFailure(
                f"claim.routes is {_routes(claim.routes)}, but the re-derived injectivity routes are {_routes(derived)}"
            )


def _holds_the_rings_control_points(definition: Any, space: Neighbourhood) -> None:
    """S must act on every control point of the surface over the ring Omega (umlauf2000 §2-3): a smaller
    neighbourhood loses eigenvalues that govern the surface (Loop at n = 3 on its 1-ring loses the eigenvalue 1/8 =
    mu). For schemes with polynomial pieces the points are the checker's own pieces' control points over Omega."""
    if definition.patches is None:
        return
    pieces = regular_pieces(definition)
    for cell in RING[definition.lattice.value]:
        for dx, dy in pieces.basis(cell):
            label = space.grid.canon(0, cell[0][0] + dx, cell[0][1] + dy)
            if not space.contains(label):
                raise CheckFailure(
                    f"scheme.definition.radius {definition.radius} leaves out the control point {list(label)} of the "
                    "pieces over the ring Omega: S must act on every control point of the surface there"
                )


def _affordable_definition(definition: Any, size: int, field: int) -> None:
    """Tuning and kept rules need exact polynomials of size x size blocks in Q(zeta_field) (a characteristic and a
    matrix polynomial per tuning item, and for the kept eigenvector): their exact work is validated against
    MAX_EXACT_WORK before any is computed (SchemaError)."""
    polynomials = 2 * len(definition.tuning) + (2 if definition.keeps is not None else 0)
    work = polynomials * exact_work(size, field)
    if work > MAX_EXACT_WORK:
        raise SchemaError(
            f"scheme.definition: its tuning and kept rules need {polynomials} exact characteristic or matrix "
            f"polynomials of {size} x {size} blocks in Q(zeta_{field}) (exact work {work:.1e}); the checker computes "
            f"at most {MAX_EXACT_WORK:.0e}"
        )


def _counts_fit(recorded: tuple[Any, ...], size: int, j: int) -> None:
    """A block's recorded eigenvalues are at most its size: checked for every block before any recorded value is used
    (their rationals are hints, each tested exactly)."""
    if len(recorded) > size:
        raise CheckFailure(
            f"spectrum.blocks[{j}].eigenvalues lists {len(recorded)} eigenvalues, but block {j} is {size} x {size}"
        )


def _rational_hints(recorded: tuple[Any, ...]) -> tuple[fmpq, ...]:
    """The distinct rationals a block's recorded eigenvalues name (exact values, or real points of radius 0), in
    their order: candidates the checker proves or ignores, never assumes."""
    hints: dict[tuple[int, int], fmpq] = {}  # keyed by numerator and denominator: python-flint hashes fmpq slowly
    for item in recorded:
        q = None if item.exact is None else item.exact.rational_value()
        if q is None and item.value.imag.is_zero() and item.value.real.rad().is_zero():
            q = _dyadic(item.value.real)
        if q is not None:
            hints.setdefault((int(q.p), int(q.q)), q)
    return tuple(hints.values())


def _dyadic(x: arb) -> fmpq:
    man, exp = x.mid().man_exp()
    return fmpq(int(man)) * fmpq(2) ** int(exp)


def _inside_root(recorded: acb, root: Root, block: list[Root], what: str) -> None:
    """The recorded ball holds the checker's enclosure of an eigenvalue. A recorded imaginary part that is exactly 0
    claims the eigenvalue is real (proved from the block's real characteristic polynomial), and a recorded exact
    point (radius 0) claims its exact value (checked exactly, never by balls)."""
    if recorded.contains(root.ball):
        return
    real_claim = recorded.imag.is_zero()
    if real_claim:
        if not provably_real(root, block):
            raise CheckFailure(f"{what} records a real value, but the eigenvalue is not real")
        if recorded.real.contains(root.ball.real):
            return
    if real_claim and recorded.real.rad().is_zero():
        point = Root(recorded, 1, Num.rational(_dyadic(recorded.real)))
        if equal(point, root):
            return
        raise CheckFailure(f"{what} records an exact value that is not the eigenvalue")
    inside(recorded.real if real_claim else recorded, root.ball.real if real_claim else root.ball, what)


def _routes(routes: dict[str, CheckVerdict]) -> str:
    return "{" + ", ".join(f"{k}: {v.value}" for k, v in sorted(routes.items())) + "}"


def _zeta(n: int, s: int) -> acb:
    """zeta_n^s at the working precision."""
    return acb(fmpq(2 * (s % n), n)).exp_pi_i() if s % n else acb(1)


def _at_point(cells: list[Cell], polys: list[Any], point: tuple[int, int]) -> acb:
    for cell, poly in zip(cells, polys, strict=True):
        if point in cell:
            s, t = local_coordinates(cell, (Fraction(point[0]), Fraction(point[1])))
            return poly_eval(poly, s, t)
    raise CheckFailure("no ring cell has the bisector point as a corner")


__all__ = ["CheckReport", "check_certificate"]
