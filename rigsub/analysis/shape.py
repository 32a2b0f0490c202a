"""Shape at one valence (umlauf2005 §5-6), from the certified spectrum: Constraints 6.1 and 6.2, the necessary
condition for C2 (Thm 5.3, Remark 5.4), the shapes of Thm 5.6 and the polar-artifact measure.

Every fact is decided exactly or with balls, never by floats: which eigenvalues attain mu = |lambda_3| (balls, and
exact modulus equality where they overlap), whether each is mu itself (provably real and positive), mu against
lambda^2 (exactly when the balls overlap: Constraint 6.1) -- these three decided once by the spectrum stage
(rigsub.analysis.spectrum), Jordan blocks at mu (the spectrum's exact ranks), and
lambda against 1/2, the subdominant eigenvalue of every binary refinement on the regular lattice (its
characteristic map is linear): lambda > 1/2 means the facets next to the vertex shrink by lambda per step, slower
than the regular ones by the factor 2 lambda -- the polar artifact (umlauf2005 §5, Fig. 7). The combination of
these facts into claims is rigsub.kernel.shapes (shared with the checker).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from flint import arb, fmpq

from rigsub.analysis.spectrum import (
    CERTIFIED,
    INCONCLUSIVE,
    MuEigenvalue,
    SpectrumResult,
    analyse_matrix,
    inconclusive_spectrum,
    scheme_matrix,
)
from rigsub.exact.algebraic import AlgebraicNumber
from rigsub.kernel.balls import DEFAULT_PRECISION, MAX_PRECISION, ball_to_json, precision
from rigsub.kernel.errors import Undecided
from rigsub.kernel.shapes import ShapeClaims, quadratic_blocks, shape_claims
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import PolarArtifact, Shapes
from rigsub.schemes.base import Scheme

HALF = AlgebraicNumber.of_exact(fmpq(1, 2))


@dataclass(frozen=True)
class ShapeResult:
    """The shape claims of one scheme at one valence, with the spectrum they come from (``shape`` is None when the
    spectrum is not certified)."""

    spectrum: SpectrumResult
    shape: ShapeFacts | None

    @property
    def verdict(self) -> str:
        """The spectrum's verdict (certified, refuted or inconclusive); only a certified spectrum has shape facts."""
        return self.spectrum.verdict

    @property
    def reason(self) -> str:
        """The spectrum's one-line reason for its verdict."""
        return self.spectrum.reason

    def to_json(self) -> dict[str, Any]:
        """The JSON object of ``rigsub shape --json`` for one valence: scheme, params, valence, verdict, reason, and
        the shape facts when there are (balls as {"mid", "rad"} at the spectrum's precision, rounded outward)."""
        s = self.spectrum
        data: dict[str, Any] = {
            "scheme": s.scheme,
            "params": dict(s.params),
            "valence": s.valence,
            "verdict": s.verdict,
            "reason": s.reason,
        }
        if self.shape is not None:
            with precision(s.precision):
                data.update(self.shape.to_json(s))
        return data


@dataclass(frozen=True)
class ShapeFacts:
    """The proved facts and the claims (rigsub.kernel.shapes) of a certified spectrum."""

    valence: int
    multiplicities: dict[int, int]
    """Analysed block (0..n/2) -> algebraic multiplicity of the eigenvalue mu itself (blocks with none omitted)."""
    others: tuple[int, ...]
    """Analysed blocks holding an eigenvalue of modulus mu other than mu."""
    constraint_6_1: bool
    claims: ShapeClaims
    polar: PolarArtifact
    shrink_ratio: arb
    """2 lambda: how much slower the facets next to the vertex shrink than the regular ones, per step."""

    @property
    def constraint_6_2(self) -> bool:
        """umlauf2005 Constraint 6.2: mu has exactly the multiplicities of the quadratic blocks 0, 2, n-2, no other
        eigenvalue has modulus mu, no Jordan block (rigsub.kernel.shapes; never true at n = 3)."""
        return self.claims.constraint_6_2

    @property
    def c2_necessary(self) -> bool:
        """The necessary condition for C2 (umlauf2005 Thm 5.3, Remark 5.4): mu = lambda^2, an eigenvalue of blocks
        0, 2, n-2 only, at most with their multiplicities, without a Jordan block, and no other eigenvalue of modulus mu
        (rigsub.kernel.shapes)."""
        return self.claims.c2_necessary

    @property
    def shapes(self) -> Shapes:
        """The shapes umlauf2005 Thm 5.6 allows at the extraordinary point for data that excite mu."""
        return self.claims.shapes

    def mu_blocks_text(self) -> str:
        """'0, 2, 3' with multiplicities beyond 1 as '2x2': the blocks 0..n-1 where mu is an eigenvalue."""
        n = self.valence
        parts = []
        for j in range(n):
            b = j if 2 * j <= n else n - j
            m = self.multiplicities.get(b, 0)
            if m:
                parts.append(f"{j}" if m == 1 else f"{j}x{m}")
        return ", ".join(parts) or "-"

    def to_json(self, spectrum: SpectrumResult) -> dict[str, Any]:
        """The shape keys of ``rigsub shape --json``: lambda and mu of ``spectrum`` (the spectrum these facts come
        from), mu's multiplicities per block against the quadratic blocks', the constraints and claims with their
        reasons, the polar artifact and 2 lambda; balls as {"mid", "rad"} at the current precision."""
        wanted = quadratic_blocks(self.valence)
        return {
            "lambda": None if spectrum.lambda_ball is None else ball_to_json(spectrum.lambda_ball),
            "mu": None if spectrum.mu_ball is None else ball_to_json(spectrum.mu_ball),
            "mu_multiplicities": {str(b): m for b, m in sorted(self.multiplicities.items())},
            "quadratic_multiplicities": {str(b): m for b, m in sorted(wanted.items())},
            "mu_others": list(self.others),
            "mu_defective": spectrum.mu_defective,
            "constraint_6_1": self.constraint_6_1,
            "constraint_6_2": self.constraint_6_2,
            "constraint_6_2_reason": self.claims.why_6_2,
            "c2_necessary": self.c2_necessary,
            "c2_necessary_reason": self.claims.why_c2,
            "shapes": self.shapes.value,
            "shapes_reason": self.claims.why_shapes,
            "polar_artifact": self.polar.value,
            "shrink_ratio": ball_to_json(self.shrink_ratio),
        }


def shape_facts(spectrum: SpectrumResult) -> ShapeFacts | None:
    """The shape facts of a certified spectrum (None otherwise or when its Jordan structure at mu is undecided);
    raises Undecided where the working precision does not separate what exact arithmetic cannot decide.

    The eigenvalues of modulus mu, the realness of each and whether mu = lambda^2 are the spectrum's own exact
    decisions (``SpectrumResult.mu_eigenvalues``, ``mu_is_lambda_squared``), taken once in the spectrum stage: no
    eigenvalue of any block is scanned or compared again here, so this is O(1) in the valence.
    """
    if spectrum.verdict != CERTIFIED or spectrum.mu_defective is None or spectrum.lambda_eigenvalue is None:
        return None
    n = spectrum.valence
    lam = spectrum.lambda_eigenvalue
    multiplicities: dict[int, int] = {}
    others: set[int] = set()
    for m in sorted(spectrum.mu_eigenvalues, key=lambda m: -abs(m.eigenvalue.ball).mid()):
        if _is_positive_real(m):
            multiplicities[m.block] = multiplicities.get(m.block, 0) + m.eigenvalue.multiplicity
        else:
            others.add(m.block)
    square = spectrum.mu_is_lambda_squared
    claims = shape_claims(n, multiplicities, others, square, bool(spectrum.mu_defective))
    half = arb(1) / 2
    lam_ball = lam.ball.real
    if lam_ball > half:
        polar = PolarArtifact.SLOWER
    elif lam_ball < half:
        polar = PolarArtifact.FASTER
    elif lam.exact().equals(HALF):
        polar = PolarArtifact.NONE
    else:
        raise Undecided("lambda is not separated from 1/2")
    return ShapeFacts(n, multiplicities, tuple(sorted(others)), square, claims, polar, 2 * lam_ball)


def _is_positive_real(mu: MuEigenvalue) -> bool:
    """Whether an eigenvalue of modulus mu is mu itself: real (decided exactly by the spectrum) and positive
    (Undecided when not decided)."""
    if mu.real is Truth.UNKNOWN:
        raise Undecided("realness of an eigenvalue of modulus mu is not decided")
    if mu.real is Truth.FALSE:
        return False
    ball = mu.eigenvalue.ball
    if ball.real > 0:
        return True
    if ball.real < 0:
        return False
    raise Undecided("the sign of an eigenvalue of modulus mu is not decided")


def analyse_shape(scheme: Scheme, n: int, prec: int = DEFAULT_PRECISION, max_prec: int | None = None) -> ShapeResult:
    """The certified spectrum of ``scheme`` at valence ``n`` and its shape facts, the precision doubled where
    undecided (up to ``max_prec``, default max(4 prec, 1024))."""
    scheme.check_valence(n)
    matrix = scheme_matrix(scheme, n)
    limit = min(max_prec if max_prec is not None else max(4 * prec, 1024), MAX_PRECISION)
    bits, last = prec, ""
    while True:
        with precision(bits):
            try:
                spectrum = analyse_matrix(scheme, matrix, bits)[0]
                return ShapeResult(spectrum, shape_facts(spectrum))
            except Undecided as err:
                last = str(err)
        if bits * 2 > limit:
            break
        bits *= 2
    reason = f"undecided at {bits} bits: {last}; try a larger --max-prec"
    spectrum = inconclusive_spectrum(scheme, matrix, bits, reason)
    assert spectrum.verdict == INCONCLUSIVE
    return ShapeResult(spectrum, None)
