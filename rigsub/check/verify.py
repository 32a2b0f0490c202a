"""Re-derive every claim of a certificate from its exact scheme definition; never trust a recorded value.

Order: the schema and every size bound (rigsub.kernel.model); the definition's hash; the rows of S rebuilt from
the definition, tuned where it says so, with exact invariance, affine and symmetry checks (here); the spectral
claims (check.spectrum_claims: the checker's own spectrum of every Fourier block matched one to one with the
recorded eigenvalues, the spectral verdict, its witnesses, lambda, mu, the curvature class, p*, the Jordan flag);
the shape claims (umlauf2005 §5-6, check.shape); the claims about the characteristic map (check.map_stage: for
tuned rules that keep another definition's eigenvectors, that proved exactly; the eigenvector enclosed again, the
map recomputed from the checker's own pieces, every recorded proof about it re-derived whatever its truth); the
verdict and the per-check claims derived by the shared rule (rigsub.kernel.outcome) and compared (here).

What the balls do not decide at one precision is retried at twice the precision, up to max(4 x recorded, 1024)
bits (rigsub.kernel.limits.MAX_CHECK_PRECISION at most); what stays undecided fails, except a claim that the
spectrum is itself undecided.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from rigsub.check.algebra import Matrix, exact_work
from rigsub.check.boundary.verify import boundary_json, check_boundary_and_read
from rigsub.check.eigen import components
from rigsub.check.field import field_order
from rigsub.check.geometry import RING
from rigsub.check.kept import check_kept_definition
from rigsub.check.map_stage import MapStage
from rigsub.check.neighbourhood import Neighbourhood, check_structure
from rigsub.check.pieces import check_layout, regular_pieces
from rigsub.check.report import CheckFailure, CheckReport, compare_claim
from rigsub.check.rotation import RotationBlocks
from rigsub.check.run import escalating, run_check
from rigsub.check.shape import verify_shape
from rigsub.check.spectrum_claims import SpectrumClaims
from rigsub.check.tuning import apply_tuning
from rigsub.kernel.boundary_model import BoundaryCertificate
from rigsub.kernel.codec import Reader
from rigsub.kernel.errors import SchemaError
from rigsub.kernel.limits import MAX_EXACT_WORK, MAX_TUNED_VALENCE
from rigsub.kernel.model import Certificate, read_certificate
from rigsub.kernel.outcome import MapOutcome
from rigsub.kernel.vocabulary import CheckVerdict, Method, Symmetry, Verdict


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
    return escalating(checker.run, certificate.precision, steps=reader.proof_steps)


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
        self.parts = {0: components(self.blocks.pattern(0)), 1: components(self.blocks.pattern(1))}
        self._exact: dict[int, Matrix] = {}
        self.verified: list[str] = []
        """What this check verified, in order (emptied at each precision; the stages append to it)."""
        self.spectral = SpectrumClaims(
            certificate, self.blocks, self.parts, self.exact_block, self._exact_part, self.verified
        )
        self.map_stage = MapStage(certificate, self.blocks, self.exact_block, self.space, self.kept, self.verified)
        self.map_stage.check_recorded_ring()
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
        self.verified[:] = [self.structure_note]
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
        roots = self.spectral.derive(spectrum)
        facts = self.spectral.facts(roots, spectrum)
        if facts is None and c.shape is not None:
            raise CheckFailure("shape is recorded, but the spectrum is undecided")
        if facts is None:
            self._no_map_sections("the spectrum is undecided")
            self._undecided_checks()
            return self.verified
        self.spectral.compare(spectrum, facts)
        shape_note = verify_shape(c.shape, facts, roots, self.n)
        if shape_note is not None:
            self.verified.append(shape_note)
        if facts.verdict is Verdict.REFUTED:
            if claim.verdict is not Verdict.REFUTED:
                raise CheckFailure(f"the spectrum is refuted, but claim.verdict is '{claim.verdict.value}'")
            self._no_map_sections("the spectrum is refuted")
            compare_claim(claim.checks.regularity, CheckVerdict.NOT_APPLICABLE, (), "claim.checks.regularity")
            compare_claim(claim.checks.injectivity, CheckVerdict.NOT_APPLICABLE, (), "claim.checks.injectivity")
            if claim.routes:
                raise CheckFailure("claim.routes records injectivity methods, but the spectrum is refuted")
            return self.verified
        assert facts.lam is not None
        outcome = self.map_stage.verify(facts.lam)
        self._compare_outcome(outcome)
        return self.verified

    def _undecided_checks(self) -> None:
        claim = self.c.claim
        if claim.verdict is not Verdict.INCONCLUSIVE:
            raise CheckFailure(f"claim.verdict is '{claim.verdict.value}', but the spectrum is undecided")
        compare_claim(claim.checks.spectrum, CheckVerdict.INCONCLUSIVE, (Method.CERTIFIED_EIGENVALUES,), "spectrum")
        compare_claim(claim.checks.regularity, CheckVerdict.INCONCLUSIVE, (), "claim.checks.regularity")
        compare_claim(claim.checks.injectivity, CheckVerdict.INCONCLUSIVE, (), "claim.checks.injectivity")
        if claim.routes:
            raise CheckFailure("claim.routes records injectivity methods, but the spectrum is undecided")

    def _no_map_sections(self, why: str) -> None:
        for key in ("eigenvector", "characteristic_map", "cones"):
            if getattr(self.c, key) is not None:
                raise CheckFailure(f"{key} is recorded, but {why}: there is no characteristic map to record")

    def _compare_outcome(self, outcome: MapOutcome) -> None:
        claim = self.c.claim
        if outcome.contradiction is not None:
            raise CheckFailure(f"the recorded proofs contradict each other: {outcome.contradiction}")
        if claim.verdict is not outcome.verdict:
            raise CheckFailure(
                f"claim.verdict is '{claim.verdict.value}', but the re-derived proofs give '{outcome.verdict.value}'"
            )
        compare_claim(claim.checks.regularity, *outcome.regularity, "claim.checks.regularity")
        compare_claim(claim.checks.injectivity, *outcome.injectivity, "claim.checks.injectivity")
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


def _routes(routes: dict[str, CheckVerdict]) -> str:
    return "{" + ", ".join(f"{k}: {v.value}" for k, v in sorted(routes.items())) + "}"


__all__ = ["CheckReport", "check_certificate"]
