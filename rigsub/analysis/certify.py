"""The C1 proof at one valence: certified spectrum, characteristic map, regularity and injectivity, with escalation.

Theorem (umlauf2000 Thm 3.1; umlauf2005 Thm 4.4; Reif 1995): if lambda is a
real double eigenvalue with geometric multiplicity 2 and 1 = lambda_0 >
lambda > |lambda_3|, and the characteristic map is regular and injective, the
limit surface is C1 for almost all initial nets. Regularity is proved by the
sign of the Jacobian's Bézier coefficients; injectivity by umlauf2000
Cor. 4.3 (x_v > 0, which also gives regularity) and/or by Zorin's index test
(winding number 1 of the ring's boundary, together with regularity).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any

from flint import acb

from rigsub.analysis.blocks import BlockSpectra
from rigsub.analysis.budget import deepest_within_budget
from rigsub.analysis.characteristic import CharacteristicMap, characteristic_map
from rigsub.analysis.cones import ConeProof, prove_cones
from rigsub.analysis.exact_map import ExactZero, exact_derivative_zero, exact_jacobian_zero
from rigsub.analysis.kept import keeps_eigenvector
from rigsub.analysis.regularity import (
    DerivativeProof,
    RegularityProof,
    prove_positive_v_derivative,
    prove_regular,
    v_derivative_may_vanish_at_a_corner,
)
from rigsub.analysis.shape import ShapeFacts, shape_facts
from rigsub.analysis.spectrum import (
    CERTIFIED,
    INCONCLUSIVE,
    REFUTED,
    SpectrumResult,
    analyse_matrix,
    inconclusive_spectrum,
    scheme_matrix,
)
from rigsub.analysis.winding import WindingProof, prove_winding
from rigsub.exact.eigen import Eigenvalue
from rigsub.kernel.balls import DEFAULT_PRECISION, MAX_PRECISION, precision
from rigsub.kernel.errors import RigsubError, Undecided
from rigsub.kernel.limits import MAX_RING_SCALE
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import Verdict
from rigsub.options import DEFAULT_DEPTH, METHODS
from rigsub.schemes.base import Scheme
from rigsub.subdivision.differences import difference_schemes, regular_part_c1
from rigsub.subdivision.lattice import UNIT
from rigsub.subdivision.matrix import SubdivisionMatrix, build_subdivision_matrix
from rigsub.subdivision.patches import PatchBasis, Point, derive_patch_basis, ring_scale
from rigsub.subdivision.symmetry.rotation import RotationSymmetry
from rigsub.subdivision.tuning import introduced_eigenvalues

NOT_APPLICABLE = "not-applicable"


@dataclass(frozen=True)
class Check:
    """The verdict of one part of the proof and the method that decided it."""

    verdict: str
    method: str
    reason: str

    def to_json(self) -> dict[str, str]:
        """{verdict, method, reason} as strings."""
        return {"verdict": self.verdict, "method": self.method, "reason": self.reason}


@dataclass(frozen=True)
class Proofs:
    """Everything a certificate records: the spectrum, the characteristic map and each sign proof."""

    matrix: SubdivisionMatrix
    spectrum: SpectrumResult
    spectra: Any = None
    basis: PatchBasis | None = None
    cmap: CharacteristicMap | None = None
    regularity: RegularityProof | None = None
    derivative: DerivativeProof | None = None
    winding: WindingProof | None = None
    exact_zero: ExactZero | None = None
    cones: ConeProof | None = None
    kept: bool = False
    """The map was proved on the kept rules (``rules.keeps``): lambda's eigenvector is exactly theirs."""
    shape: ShapeFacts | None = None


@dataclass(frozen=True)
class CertifyResult:
    """The outcome for one scheme and valence (immutable); ``certificate`` is filled when one was built."""

    scheme: str
    params: tuple[tuple[str, str], ...]
    valence: int
    verdict: Verdict
    """certified, refuted or inconclusive (a StrEnum: equal to the plain strings)."""
    reason: str
    checks: dict[str, Check]
    injectivity_methods: dict[str, Check]
    spectrum: SpectrumResult
    precision: int
    depth: int
    proofs: Proofs | None = field(default=None, repr=False, compare=False)
    certificate: dict[str, Any] | None = field(default=None, repr=False, compare=False)
    certificate_path: str | None = None
    escalate: bool = True
    """Whether more precision or depth could change an inconclusive verdict."""

    def to_json(self) -> dict[str, Any]:
        """The result as the JSON object of ``rigsub certify --json``: scheme, params, valence, verdict, reason, checks
        (each {verdict, method, reason}; injectivity with every method's verdict), the certificate file, precision
        and depth."""
        checks: dict[str, dict[str, Any]] = {name: dict(check.to_json()) for name, check in self.checks.items()}
        checks["injectivity"]["methods"] = {k: v.to_json() for k, v in self.injectivity_methods.items()}
        return {
            "scheme": self.scheme,
            "params": dict(self.params),
            "valence": self.valence,
            "verdict": self.verdict,
            "reason": self.reason,
            "checks": checks,
            "certificate": self.certificate_path,
            "precision": self.precision,
            "depth": self.depth,
        }


def certify_valence(
    scheme: Scheme,
    n: int,
    *,
    prec: int = DEFAULT_PRECISION,
    max_prec: int | None = None,
    depth: int = DEFAULT_DEPTH,
    method: str = "auto",
) -> CertifyResult:
    """Prove or refute C1 at valence n; precision (and depth) escalate automatically up to ``max_prec``."""
    if method not in METHODS:
        raise RigsubError(f"unknown method '{method}' (accepted: {', '.join(METHODS)})")
    scheme.check_valence(n)
    matrix = scheme_matrix(scheme, n)
    limit = min(max_prec if max_prec is not None else max(4 * prec, 1024), MAX_PRECISION)
    bits, level = prec, depth
    last: CertifyResult | None = None
    while True:
        try:
            result = _attempt(scheme, matrix, bits, level, method)
        except Undecided as err:
            spectrum = inconclusive_spectrum(scheme, matrix, bits, f"undecided at {bits} bits: {err}")
            result = _result(
                scheme,
                n,
                INCONCLUSIVE,
                spectrum.reason,
                spectrum,
                bits,
                level,
                None,
                {"spectrum": Check(INCONCLUSIVE, "certified-eigenvalues", spectrum.reason)},
                {},
            )
        if result.verdict != INCONCLUSIVE or not result.escalate:
            return result
        last = result
        if bits * 2 > limit:
            break
        bits, level = bits * 2, level + 2
    assert last is not None
    return _with(
        last,
        reason=f"{last.reason}; still undecided at {bits} bits and depth {level}: try a larger --max-prec or --depth",
    )


def _with(result: CertifyResult, **changes: Any) -> CertifyResult:
    return replace(result, **changes)


def _result(
    scheme: Scheme,
    n: int,
    verdict: Verdict,
    reason: str,
    spectrum: SpectrumResult,
    bits: int,
    depth: int,
    proofs: Proofs | None,
    checks: dict[str, Check],
    methods: dict[str, Check],
) -> CertifyResult:
    for name in ("spectrum", "regularity", "injectivity"):
        checks.setdefault(name, Check(INCONCLUSIVE if verdict != REFUTED else NOT_APPLICABLE, "-", "not reached"))
    return CertifyResult(
        scheme.name,
        tuple(scheme.canonical_params().items()),
        n,
        verdict,
        reason,
        checks,
        methods,
        spectrum,
        bits,
        depth,
        proofs,
    )


def _attempt(scheme: Scheme, matrix: SubdivisionMatrix, bits: int, depth: int, method: str) -> CertifyResult:
    """One attempt at ``bits``, its proofs at ``depth`` or, when they outgrow a certificate's proof-step budget, at the
    deepest depth that fits (rigsub.analysis.budget); such an inconclusive map says so and does not escalate."""
    result, _, note = deepest_within_budget(lambda d: _attempt_at(scheme, matrix, bits, d, method), depth, bits)
    if note is not None and result.verdict == INCONCLUSIVE:
        return _with(result, reason=f"{result.reason}; {note}", escalate=False)
    return result


def _attempt_at(scheme: Scheme, matrix: SubdivisionMatrix, bits: int, depth: int, method: str) -> CertifyResult:
    n = matrix.valence
    with precision(bits):
        spectrum, spectra = analyse_matrix(scheme, matrix, bits)
        checks = {"spectrum": Check(spectrum.verdict, "certified-eigenvalues", spectrum.reason)}
        proofs = Proofs(matrix, spectrum, spectra)
        if spectrum.verdict != CERTIFIED:
            return _result(scheme, n, spectrum.verdict, spectrum.reason, spectrum, bits, depth, proofs, checks, {})
        lam = spectrum.lambda_eigenvalue
        assert lam is not None
        shape = _shape(spectrum)
        proofs = Proofs(matrix, spectrum, spectra, kept=False, shape=shape)
        kept, on, on_spectra = _map_rules(matrix, spectra, lam)
        blocked = map_not_defined(on, lam.ball)
        wants_bezier = method in ("auto", "all", "bezier", "winding")
        if blocked is None and wants_bezier and scheme.patch_layout is None and method not in ("auto", "all"):
            blocked = f"'{scheme.name}' has no polynomial pieces: the Bézier methods do not apply (try --method cones)"
        layout = scheme.patch_layout
        scale = None if layout is None else ring_scale(on.rules, layout)
        if layout is not None and scale is not None and matrix.rules.keeps is not None and not kept:
            scale = None if ring_scale(matrix.rules.keeps, layout) != scale else scale  # the certificate's ring
        if wants_bezier and layout is not None and scale is not None and not regular_part_c1(on.rules):
            if method in ("bezier", "winding") and blocked is None:
                blocked = (
                    "the regular part is not proved C1 (no two independent ∇-difference schemes whose divided schemes "
                    "converge, Dyn's criterion; umlauf2005 Thm 2.3-2.4): Reif's criterion, which presumes it, does not "
                    "apply"
                )
            wants_bezier = False
        if wants_bezier and layout is not None and scale is None:
            if method in ("bezier", "winding") and blocked is None:
                blocked = (
                    f"a stated row reaches the ring's control points one level down on every ring 2^k Omega, k <= "
                    f"{MAX_RING_SCALE}: the Bézier pieces of the regular part are not the characteristic map (try "
                    "--method cones)"
                )
            wants_bezier = False
        if blocked is not None:
            checks["regularity"] = Check(INCONCLUSIVE, "-", blocked)
            checks["injectivity"] = Check(INCONCLUSIVE, "-", blocked)
            final = _result(scheme, n, INCONCLUSIVE, blocked, spectrum, bits, depth, proofs, checks, {})
            return _with(final, escalate=False)
        basis = cmap = regular = derivative = winding = zero = None
        if wants_bezier and layout is not None and scale is not None:
            basis = derive_patch_basis(on.rules, layout.at_scale(scale))
            try:
                cmap = characteristic_map(on, on_spectra, lam, basis)
            except Undecided as undecided:
                checks["regularity"] = Check(INCONCLUSIVE, "-", undecided.reason)
                return _result(scheme, n, INCONCLUSIVE, undecided.reason, spectrum, bits, depth, proofs, checks, {})
            regular = prove_regular(cmap, depth) if method in ("auto", "all", "winding") else None
            if method in ("auto", "all", "bezier"):
                stuck = (
                    exact_derivative_zero(on, on_spectra, lam, basis)
                    if v_derivative_may_vanish_at_a_corner(cmap)
                    else None
                )
                derivative = prove_positive_v_derivative(cmap, depth) if stuck is None else _structural(stuck, None)
                if stuck is None and derivative.truth is Truth.UNKNOWN:
                    zero_v = exact_derivative_zero(on, on_spectra, lam, basis)
                    derivative = derivative if zero_v is None else _structural(zero_v, derivative)
            winding = prove_winding(cmap, depth + 4) if method in ("auto", "all", "winding") else None
            if regular is not None and regular.truth is Truth.UNKNOWN:
                zero = exact_jacobian_zero(on, on_spectra, lam, basis)
        cones = None
        if method in ("all", "cones") or (method == "auto" and not _bezier_decides(regular, derivative, winding)):
            cones = prove_cones(on, on_spectra, lam, difference_schemes(on.rules), depth)
    proofs = Proofs(matrix, spectrum, spectra, basis, cmap, regular, derivative, winding, zero, cones, kept, shape)
    return _combine(scheme, proofs, bits, depth, checks)


def _shape(spectrum: SpectrumResult) -> ShapeFacts | None:
    """The shape facts of the certified spectrum, or None where they stay undecided at this precision (they are
    claims of their own: a certificate without them claims none)."""
    try:
        return shape_facts(spectrum)
    except Undecided:
        return None


def _map_rules(
    matrix: SubdivisionMatrix, spectra: BlockSpectra, lam: Eigenvalue
) -> tuple[bool, SubdivisionMatrix, BlockSpectra]:
    """Whether the map is proved on the kept rules, and the rules (matrix, blocks) it is proved on: the kept rules
    when tuned rules provably keep lambda's eigenvector (rigsub.analysis.kept), else the scheme's own (the map is
    then proved from scratch, where their ring allows)."""
    kept = matrix.rules.keeps
    if kept is None:
        return False, matrix, spectra
    base = build_subdivision_matrix(kept)
    symmetry = RotationSymmetry(base)
    j = symmetry.subdominant_block
    if not keeps_eigenvector(spectra.exact_block(j), symmetry.exact_block(j), lam):
        return False, matrix, spectra
    return True, base, BlockSpectra(symmetry, {}, {})


def _bezier_decides(
    regular: RegularityProof | None, derivative: DerivativeProof | None, winding: WindingProof | None
) -> bool:
    """Whether the Bézier methods proved regularity and injectivity, or refuted the map."""
    proved = [p.truth for p in (regular, derivative) if p is not None]
    if regular is not None and regular.truth is Truth.FALSE:
        return True
    injective = (derivative is not None and derivative.truth is Truth.TRUE) or (
        winding is not None
        and regular is not None
        and regular.truth is Truth.TRUE
        and winding.truth is not Truth.UNKNOWN
    )
    return Truth.TRUE in proved and injective


def map_not_defined(matrix: SubdivisionMatrix, lam: acb) -> str | None:
    """Why the regular-part map of lambda's eigenvector is not this scheme's characteristic map, if it is not."""
    if not matrix.rules.tuning:
        return None
    introduced = introduced_eigenvalues(matrix.rules)
    if introduced is not None and not any(lam.overlaps(x) for x in introduced):
        return None
    return (
        "lambda's eigenvalue was put into block 1 by tuning: the untuned rows around the ring do not refine its "
        "eigenvector, so its characteristic map is not the regular-part map that rigsub analyses"
    )


def _combine(scheme: Scheme, proofs: Proofs, bits: int, depth: int, checks: dict[str, Check]) -> CertifyResult:
    """The verdict from every method that ran: regularity and injectivity each need one proof, a refutation needs
    a witness, and methods that disagree are reported, never resolved silently."""
    n = proofs.matrix.valence
    spectrum = proofs.spectrum
    regular, derivative, winding, cones = proofs.regularity, proofs.derivative, proofs.winding, proofs.cones

    def result(verdict: Verdict, reason: str, methods: dict[str, Check], escalate: bool = True) -> CertifyResult:
        made = _result(scheme, n, verdict, reason, spectrum, bits, depth, proofs, checks, methods)
        return made if escalate else _with(made, escalate=False)

    methods: dict[str, Check] = {}
    if derivative is not None:
        verdict = {Truth.TRUE: CERTIFIED, Truth.FALSE: NOT_APPLICABLE, Truth.UNKNOWN: INCONCLUSIVE}[derivative.truth]
        methods["cor-4.3"] = Check(verdict, "bezier-x_v", derivative.reason)
    if winding is not None and regular is not None:
        if regular.truth is Truth.TRUE:
            verdict = {Truth.TRUE: CERTIFIED, Truth.FALSE: REFUTED, Truth.UNKNOWN: INCONCLUSIVE}[winding.truth]
        else:
            verdict = NOT_APPLICABLE if regular.truth is Truth.FALSE else INCONCLUSIVE
        methods["winding"] = Check(verdict, "zorin-index", winding.reason)
    if cones is not None:
        verdict = CERTIFIED if cones.truth is Truth.TRUE else INCONCLUSIVE
        methods["cones"] = Check(verdict, "cone-test", cones.reason)
    zero = proofs.exact_zero
    refutation = None
    if zero is not None:
        where = f"({zero.point[0] / UNIT}, {zero.point[1] / UNIT})"
        refutation = Check(
            REFUTED,
            "exact-jacobian",
            f"the Jacobian vanishes exactly at {where} (patch {zero.patch}): the characteristic map is not regular",
        )
    elif regular is not None and regular.truth is Truth.FALSE:
        refutation = Check(REFUTED, "bezier-jacobian", regular.reason)
    refuted_by = [name for name, c in methods.items() if c.verdict == REFUTED]
    certified_by = [name for name, c in methods.items() if c.verdict == CERTIFIED]
    if (refutation is not None or refuted_by) and "cones" in certified_by:
        what = refutation.reason if refutation is not None else methods[refuted_by[0]].reason
        reason = f"the methods disagree (a defect in rigsub; please report): cone test certifies, but {what}"
        checks["regularity"] = Check(INCONCLUSIVE, "-", reason)
        checks["injectivity"] = Check(INCONCLUSIVE, "-", reason)
        return result(INCONCLUSIVE, reason, methods, escalate=False)
    if refutation is not None:
        checks["regularity"] = refutation
        checks["injectivity"] = Check(NOT_APPLICABLE, "-", "the map is not regular")
        if zero is not None:
            reason = (
                f"the characteristic map is provably not regular ({refutation.reason.split(': ')[0]}); Reif's "
                "criterion cannot certify C1, and a Jacobian without a sign change does not refute it"
            )
            return result(INCONCLUSIVE, reason, methods, escalate=False)
        return result(REFUTED, f"characteristic map not regular: {refutation.reason}", methods)
    regular_by = []
    if regular is not None and regular.truth is Truth.TRUE:
        regular_by.append(Check(CERTIFIED, "bezier-jacobian", regular.reason))
    if derivative is not None and derivative.truth is Truth.TRUE:
        regular_by.append(Check(CERTIFIED, "cor-4.3", derivative.reason))
    if cones is not None and cones.truth is Truth.TRUE:
        regular_by.append(Check(CERTIFIED, "cone-test", cones.reason))
    if regular_by:
        checks["regularity"] = Check(
            CERTIFIED, " + ".join(c.method for c in regular_by), "; ".join(c.reason for c in regular_by)
        )
    else:
        pending = [c.reason for c in methods.values()] or ["no method applies"]
        if regular is not None:
            pending.insert(0, regular.reason)
        checks["regularity"] = Check(INCONCLUSIVE, "-", "; ".join(dict.fromkeys(pending)))
    if refuted_by:
        check = methods[refuted_by[0]]
        checks["injectivity"] = Check(REFUTED, check.method, check.reason)
        return result(REFUTED, f"characteristic map not injective: {check.reason}", methods)
    if certified_by:
        checks["injectivity"] = Check(
            CERTIFIED,
            " + ".join(methods[m].method for m in certified_by),
            "; ".join(methods[m].reason for m in certified_by),
        )
    else:
        checks["injectivity"] = Check(INCONCLUSIVE, "-", "; ".join(c.reason for c in methods.values()) or "no method")
    if checks["regularity"].verdict == CERTIFIED and checks["injectivity"].verdict == CERTIFIED:
        reason = (
            f"C1: {spectrum.reason.split(';')[0]}; regular ({checks['regularity'].method}); "
            f"injective ({checks['injectivity'].method})"
        )
        return result(CERTIFIED, reason, methods)
    pending = [f"{k}: {c.reason}" for k, c in checks.items() if c.verdict == INCONCLUSIVE]
    return result(INCONCLUSIVE, "; ".join(pending), methods, escalate=_may_decide(proofs))


def _may_decide(proofs: Proofs) -> bool:
    """Whether more precision or depth may decide an inconclusive map: some method ran and stayed undecided where
    it is not structurally stuck (an exact zero of x_v for Cor. 4.3, a cone test that cannot apply), or none ran."""
    regular, derivative, winding, cones = proofs.regularity, proofs.derivative, proofs.winding, proofs.cones
    if regular is None and derivative is None and winding is None and cones is None:
        return True
    return (
        (regular is not None and regular.truth is Truth.UNKNOWN)
        or (derivative is not None and derivative.truth is Truth.UNKNOWN and derivative.escalate)
        or (winding is not None and winding.truth is Truth.UNKNOWN)
        or (cones is not None and cones.truth is Truth.UNKNOWN and cones.escalate)
    )


def _structural(zero: tuple[int, Point, str], trees: DerivativeProof | None) -> DerivativeProof:
    """Cor. 4.3 undecided for good: a component of x_v is exactly 0 at a corner (``exact_derivative_zero``), where
    x_v > 0 cannot hold at any precision or depth. Found before any sign tree was built (``trees`` None: none is), or
    after undecided ``trees`` (kept, marked as not to escalate)."""
    patch, point, name = zero
    where = f"({Fraction(point[0], UNIT)}, {Fraction(point[1], UNIT)})"
    found = "decided exactly, so no sign tree was built" if trees is None else "decided exactly"
    reason = (
        f"Cor. 4.3 cannot apply: {name} = 0 exactly at {where} (patch {patch}) and it needs x_v > 0 ({found}); more "
        "precision or depth cannot help (--method winding or cones may)"
    )
    if trees is None:
        return DerivativeProof(Truth.UNKNOWN, (), reason, escalate=False)
    return replace(trees, reason=reason, escalate=False)


__all__ = [
    "DEFAULT_DEPTH",
    "METHODS",
    "NOT_APPLICABLE",
    "CertifyResult",
    "Check",
    "Proofs",
    "certify_valence",
    "map_not_defined",
]
