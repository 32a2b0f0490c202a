"""Certified spectral conditions of Reif's theorem at one valence, mu = |lambda_3| and the curvature class.

Conditions (umlauf2000 Thm 3.1 and Lemma 3.2; reif-schroeder2001 §3.2;
umlauf2005 Assumptions 4.2-4.3):

* ``dominant``: 1 is a simple eigenvalue and every other eigenvalue has modulus < 1;
* ``real`` / ``positive``: the eigenvalue lambda of largest modulus in block 1 is real and positive;
* ``double``: lambda is simple in block 1 (so it is double in S, with geometric
  multiplicity 2 from blocks 1 and n-1, and strongly subdominant);
* ``from blocks 1, n-1`` and ``gap``: every other eigenvalue of every block has modulus < lambda.

The curvature class compares mu = |lambda_3| with lambda^2 (umlauf2005 Thm 5.2;
reif-schroeder2001 Thm 1-2), deciding equality exactly.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from flint import acb, arb, fmpq

from rigsub.analysis.blocks import BlockSpectra, block_spectra
from rigsub.analysis.exactness import moduli_equal, modulus_equals, provably_real
from rigsub.exact.algebraic import AlgebraicNumber
from rigsub.exact.cyclotomic import Cyclo, exact_is_zero
from rigsub.exact.eigen import Eigenvalue, has_jordan_block
from rigsub.kernel.balls import DEFAULT_PRECISION, MAX_PRECISION, ball_to_json, complex_to_json, precision
from rigsub.kernel.errors import Undecided
from rigsub.kernel.limits import MAX_WITNESSES
from rigsub.kernel.listing import listing
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import SpectralCondition, Verdict
from rigsub.schemes.base import Scheme
from rigsub.subdivision.matrix import SubdivisionMatrix, build_subdivision_matrix
from rigsub.subdivision.symmetry.rotation import RotationSymmetry, representative_block

ONE = AlgebraicNumber.of_exact(fmpq(1))

CERTIFIED = Verdict.CERTIFIED
REFUTED = Verdict.REFUTED
INCONCLUSIVE = Verdict.INCONCLUSIVE


@dataclass(frozen=True)
class Condition:
    """One spectral condition and how it was decided."""

    name: str
    truth: Truth
    detail: str


@dataclass(frozen=True)
class ListedEigenvalue:
    """An eigenvalue of block j with its algebraic multiplicity in that block."""

    block: int
    value: acb
    multiplicity: int


@dataclass(frozen=True)
class MuEigenvalue:
    """An eigenvalue of modulus mu = |lambda_3| in analysed block ``block``, and whether it is real: decided from its
    exact value (``provably_real``; UNKNOWN where that does not decide, or where the Jordan structure at mu is not
    decided, which leaves the shape facts undecided anyway)."""

    block: int
    eigenvalue: Eigenvalue
    real: Truth


@dataclass(frozen=True)
class SpectrumResult:
    """The certified spectral statement for one scheme and valence (immutable).

    Balls are Arb balls; ``to_json`` writes each real ball as
    {"mid": decimal, "rad": decimal} with the true value in [mid-rad, mid+rad].
    """

    scheme: str
    params: tuple[tuple[str, str], ...]
    valence: int
    verdict: Verdict
    """certified, refuted or inconclusive (a StrEnum: equal to the plain strings)."""
    reason: str
    conditions: tuple[Condition, ...]
    lambda_ball: arb | None
    lambda_blocks: tuple[int, ...]
    mu_ball: arb | None
    mu_blocks: tuple[int, ...]
    curvature: str
    p_star: arb | str | None
    subdominant: str | None
    mu_defective: bool | None
    matrix_size: int
    precision: int
    block_eigenvalues: tuple[tuple[int, tuple[tuple[acb, int], ...]], ...] = field(compare=False, repr=False)
    """The eigenvalues (ball, multiplicity in the block) of the analysed blocks 0..n/2; blocks j > n/2 have the
    conjugates of block n - j's."""
    refutation: tuple[SpectralCondition, tuple[tuple[int, Eigenvalue], ...]] | None = None
    """For a refutation: the condition that fails and every eigenvalue (block, eigenvalue) that shows it."""
    lambda_eigenvalue: Eigenvalue | None = field(default=None, compare=False, repr=False)
    """The proved subdominant eigenvalue of block 1 (certified spectra only)."""
    mu_eigenvalues: tuple[MuEigenvalue, ...] = field(default=(), compare=False, repr=False)
    """The eigenvalues of modulus mu, their moduli proved equal exactly: the one of largest ball midpoint first, then
    in block order (certified spectra only; empty when every eigenvalue but 1 and lambda is 0)."""
    mu_is_lambda_squared: bool = field(default=False, compare=False, repr=False)
    """mu = lambda^2, proved exactly (certified spectra only; umlauf2005 Constraint 6.1)."""

    @property
    def eigenvalues(self) -> tuple[ListedEigenvalue, ...]:
        """Every block's eigenvalues, blocks 0..n-1 (expanded on demand from the analysed blocks)."""
        n = self.valence
        spectra = dict(self.block_eigenvalues)
        out = []
        for j in range(n if spectra else 0):
            base = representative_block(n, j)
            for value, multiplicity in spectra[base]:
                out.append(ListedEigenvalue(j, value if base == j else value.conjugate(), multiplicity))
        return tuple(out)

    @property
    def gap(self) -> arb | None:
        """lambda - mu, a ball."""
        if self.lambda_ball is None or self.mu_ball is None:
            return None
        return self.lambda_ball - self.mu_ball

    def to_json(self, full: bool = False) -> dict[str, Any]:
        """The result as the JSON object of ``rigsub spectrum --json`` (keys listed in the README); every real ball as
        {"mid", "rad"} with the true value in [mid - rad, mid + rad], decimals rounded outward at the result's
        precision; ``full`` adds every eigenvalue with its block and multiplicity."""
        with precision(self.precision):
            data: dict[str, Any] = {
                "scheme": self.scheme,
                "params": dict(self.params),
                "valence": self.valence,
                "verdict": self.verdict,
                "reason": self.reason,
                "lambda": _ball(self.lambda_ball),
                "lambda_blocks": list(self.lambda_blocks),
                "mu": _ball(self.mu_ball),
                "mu_blocks": list(self.mu_blocks),
                "gap": _ball(self.gap),
                "curvature": self.curvature,
                "p_star": self.p_star if isinstance(self.p_star, str) or self.p_star is None else _ball(self.p_star),
                "subdominant": self.subdominant,
                "mu_defective": self.mu_defective,
                "matrix_size": self.matrix_size,
                "precision": self.precision,
                "conditions": {c.name: {"truth": c.truth.value, "detail": c.detail} for c in self.conditions},
            }
            if full:
                data["eigenvalues"] = [
                    {"block": e.block, **complex_to_json(e.value), "multiplicity": e.multiplicity}
                    for e in self.eigenvalues
                ]
        return data


def _ball(x: arb | None) -> dict[str, str] | None:
    return None if x is None else ball_to_json(x)


def show(x: arb | acb, digits: int = 6) -> str:
    """A short decimal for messages (never for decisions)."""
    if isinstance(x, acb):
        if (x.imag.contains(0) and x.imag.rad() < 1e-30) or x.imag.is_zero():
            x = x.real
        else:
            return f"{show(x.real, digits)}{'+' if x.imag.mid() >= 0 else '-'}{show(abs(x.imag), digits)}i"
    return x.mid().str(digits, radius=False)


def describe(ev: Eigenvalue) -> str:
    """An eigenvalue for messages: exact when it is rational, else a short decimal."""
    value = ev.exact().exact
    if value is not None and not isinstance(value, Cyclo):
        return str(value)
    return show(ev.ball)


class _Member:
    """An eigenvalue of block ``block``, ``copies`` the number of blocks with its spectrum (j and n - j), and its
    modulus ball (computed once)."""

    __slots__ = ("block", "copies", "ev", "modulus")

    def __init__(self, block: int, ev: Eigenvalue, copies: int) -> None:
        self.block, self.ev, self.copies = block, ev, copies
        self.modulus = abs(ev.ball)


def scheme_matrix(scheme: Scheme, n: int) -> SubdivisionMatrix:
    """The exact subdivision matrix of ``scheme`` at valence ``n``: its rules at n, built and checked exactly
    (``build_subdivision_matrix``); the input of the spectrum and of the map."""
    return build_subdivision_matrix(scheme.rules(n))


def analyse_spectrum(
    scheme: Scheme, n: int, prec: int = DEFAULT_PRECISION, max_prec: int | None = None
) -> SpectrumResult:
    """Certify or refute Reif's spectral conditions for ``scheme`` at valence ``n``.

    Decisions use exact structure and balls; undecided comparisons are
    resolved by exact algebraic arithmetic or by raising the precision (up to
    ``max_prec``); what stays undecided is reported as inconclusive.
    """
    scheme.check_valence(n)
    matrix = scheme_matrix(scheme, n)
    limit = max_prec if max_prec is not None else max(4 * prec, 1024)
    limit = min(limit, MAX_PRECISION)
    bits = prec
    last_reason = ""
    while True:
        with precision(bits):
            try:
                spectra = block_spectra(RotationSymmetry(matrix))
                return _decide(scheme, matrix, spectra, bits)
            except Undecided as err:
                last_reason = str(err)
        if bits * 2 > limit:
            break
        bits *= 2
    reason = f"undecided at {bits} bits: {last_reason}; try a larger --max-prec"
    return inconclusive_spectrum(scheme, matrix, bits, reason)


def analyse_matrix(scheme: Scheme, matrix: SubdivisionMatrix, bits: int) -> tuple[SpectrumResult, BlockSpectra]:
    """The spectral analysis at a fixed precision, with the block spectra it used (raises when undecided)."""
    with precision(bits):
        spectra = block_spectra(RotationSymmetry(matrix))
        return _decide(scheme, matrix, spectra, bits), spectra


def inconclusive_spectrum(scheme: Scheme, matrix: SubdivisionMatrix, bits: int, reason: str) -> SpectrumResult:
    """The inconclusive result for a valence whose spectrum was not decided at ``bits`` (no enclosures, curvature
    undecided), with the reason."""
    return SpectrumResult(
        scheme.name,
        tuple(scheme.canonical_params().items()),
        matrix.valence,
        INCONCLUSIVE,
        reason,
        (),
        None,
        (),
        None,
        (),
        "undecided",
        None,
        None,
        None,
        matrix.size,
        bits,
        (),
    )


def _block_eigenvalues(spectra: BlockSpectra) -> tuple[tuple[int, tuple[tuple[acb, int], ...]], ...]:
    return tuple((j, tuple((ev.ball, ev.multiplicity) for ev in evs)) for j, evs in spectra.spectra.items())


def _members(spectra: BlockSpectra) -> list[_Member]:
    out = []
    for j, evs in spectra.spectra.items():
        copies = spectra.symmetry.copies(j)
        for ev in evs:
            out.append(_Member(j, ev, copies))
    return out


def _is_one(ev: Eigenvalue) -> bool:
    if not ev.ball.contains(1):
        return False
    return ev.exact().equals(ONE)


def _compare_modulus(ev: Eigenvalue, target_ball: arb, target: AlgebraicNumber, modulus: arb | None = None) -> str:
    """'less', 'equal' or 'greater': |ev| (``modulus``, when known) against a positive real target, exactly when
    balls overlap."""
    m = abs(ev.ball) if modulus is None else modulus
    if m < target_ball:
        return "less"
    if m > target_ball:
        return "greater"
    equal = modulus_equals(ev.exact(), target)
    if equal is True:
        return "equal"
    raise Undecided(f"|{show(ev.ball)}| not separated from {show(target_ball)}")


def _compare_moduli(a: _Member, b: _Member, block: list[_Member]) -> str:
    """'less', 'equal' or 'greater': |a| against |b| for two eigenvalues of one block, exactly when balls overlap.

    Equality is proved exactly (``moduli_equal``), or by conjugation: the block's characteristic polynomial is
    real (S commutes with the reflection, checked exactly), so for a non-real a, conj(a) is an eigenvalue of the
    block; when b's ball is the only one that meets conj(a)'s ball, b = conj(a).
    """
    ma, mb = a.modulus, b.modulus
    if ma < mb:
        return "less"
    if ma > mb:
        return "greater"
    if not a.ev.ball.imag.contains(0):
        mirror = a.ev.ball.conjugate()
        hits = [m for m in block if m.ev.ball.overlaps(mirror)]
        if len(hits) == 1 and hits[0] is b:
            return "equal"
    if moduli_equal(a.ev, b.ev) is True:
        return "equal"
    raise Undecided(f"|{show(a.ev.ball)}| and |{show(b.ev.ball)}| in block {a.block} not separated")


def _largest_modulus(block: list[_Member]) -> list[_Member]:
    """The eigenvalues of one block that attain its largest modulus, proved (in the block's order).

    Floats only order the comparisons (largest midpoint first, so that small
    eigenvalues are compared with the largest one and separate at once);
    every comparison is decided by balls or exactly, else Undecided.
    """
    order = sorted(range(len(block)), key=lambda k: -block[k].modulus.mid())
    top = [order[0]]
    for k in order[1:]:
        relation = _compare_moduli(block[k], block[top[0]], block)
        if relation == "greater":
            top = [k]
        elif relation == "equal":
            top.append(k)
    return [block[k] for k in sorted(top)]


class _Decision:
    """The spectral conditions decided so far at one valence, and the results they end in."""

    def __init__(self, scheme: Scheme, matrix: SubdivisionMatrix, spectra: BlockSpectra, bits: int) -> None:
        self.conditions: list[Condition] = []
        self.spectra = spectra
        self.symmetry = spectra.symmetry
        self.pair = self.symmetry.orbit(self.symmetry.subdominant_block)
        self.base = dict(
            scheme=scheme.name,
            params=tuple(scheme.canonical_params().items()),
            valence=matrix.valence,
            matrix_size=matrix.size,
            precision=bits,
            block_eigenvalues=_block_eigenvalues(spectra),
        )

    def holds(self, condition: str, detail: str) -> None:
        """Record a condition proved true."""
        self.conditions.append(Condition(condition, Truth.TRUE, detail))

    def finish(self, verdict: Verdict, reason: str, **extra: Any) -> SpectrumResult:
        """The result with the conditions decided so far; fields not given are undecided."""
        fields = dict(
            lambda_ball=None,
            lambda_blocks=(),
            mu_ball=None,
            mu_blocks=(),
            curvature="undecided",
            p_star=None,
            subdominant=None,
            mu_defective=None,
            refutation=None,
        )
        fields.update(extra)
        return SpectrumResult(verdict=verdict, reason=reason, conditions=tuple(self.conditions), **self.base, **fields)  # type: ignore[arg-type]

    def refute(
        self, condition: SpectralCondition, detail: str, reason: str, shown: list[_Member], **extra: Any
    ) -> SpectrumResult:
        """A refutation of ``condition``, with the eigenvalues that show it fails as its witnesses: the first
        MAX_WITNESSES of them (a certificate holds no more; any of them shows the condition fails)."""
        self.conditions.append(Condition(condition.value, Truth.FALSE, detail))
        witnesses = tuple((m.block, m.ev) for m in shown[:MAX_WITNESSES])
        return self.finish(REFUTED, reason, refutation=(condition, witnesses), **extra)


def _decide(scheme: Scheme, matrix: SubdivisionMatrix, spectra: BlockSpectra, bits: int) -> SpectrumResult:
    """The spectral verdict, condition by condition in the order of the module docstring; a refutation carries
    every eigenvalue that shows its condition fails (the checker derives the same, rigsub.check.conditions)."""
    decision = _Decision(scheme, matrix, spectra, bits)
    others = _dominant_one(decision, _members(spectra))
    if isinstance(others, SpectrumResult):
        return others
    lam = _subdominant_candidate(decision, others)
    if isinstance(lam, SpectrumResult):
        return lam
    rest = [m for m in others if m is not lam]
    gap = _strictly_subdominant(decision, lam, rest)
    if gap is not None:
        return gap
    return _curvature(decision, lam, rest)


def _dominant_one(decision: _Decision, members: list[_Member]) -> list[_Member] | SpectrumResult:
    """Condition ``dominant`` (1 exists exactly: rows of S sum to 1): the other eigenvalues, or the refutation."""
    symmetry = decision.symmetry
    units = [m for m in members if m.block == symmetry.unit_block and _is_one(m.ev)]
    if len(units) != 1:
        raise Undecided("the eigenvalue 1 of block 0 was not identified")
    unit = units[0]
    if unit.ev.multiplicity > 1:
        detail = f"1 has multiplicity {unit.ev.multiplicity} in block 0"
        return decision.refute(SpectralCondition.DOMINANT, detail, f"lambda_0 = 1 is not simple: {detail}", [unit])
    others = [m for m in members if m is not unit]
    one = arb(1)
    outside = [
        (m, relation)
        for m in others
        if not m.modulus < one and (relation := _compare_modulus(m.ev, one, ONE, m.modulus)) != "less"
    ]
    if outside:
        m, relation = outside[0]
        detail = f"block {m.block} has eigenvalue {describe(m.ev)} with |z| {'=' if relation == 'equal' else '>'} 1"
        reason = f"lambda_0 = 1 is not dominant: {detail}"
        return decision.refute(SpectralCondition.DOMINANT, detail, reason, [m for m, _ in outside])
    decision.holds("dominant", "1 is simple and every other eigenvalue has |z| < 1")
    return others


def _subdominant_candidate(decision: _Decision, others: list[_Member]) -> _Member | SpectrumResult:
    """Conditions ``real``, ``positive`` and ``double`` for the eigenvalue of largest modulus of block 1: that
    eigenvalue (lambda), or the refutation."""
    symmetry, pair = decision.symmetry, decision.pair
    block1 = [m for m in others if m.block == symmetry.subdominant_block]
    leaders = _largest_modulus(block1)
    if len(leaders) > 1:
        total = sum(m.copies * m.ev.multiplicity for m in leaders)
        detail = (
            f"block 1's largest modulus {show(abs(leaders[0].ev.ball))} is attained by {len(leaders)} eigenvalues "
            f"({', '.join(describe(m.ev) for m in leaders)}): {total} eigenvalues of S have it, not 2"
        )
        realness = [_lambda_real(m.ev, [o.ev for o in block1 if o is not m]) for m in leaders]
        if Truth.UNKNOWN in realness:
            raise Undecided("realness of block 1's leading eigenvalues not decided")
        condition = SpectralCondition.REAL if Truth.FALSE in realness else SpectralCondition.DOUBLE
        return decision.refute(condition, detail, f"no unique subdominant eigenvalue lambda: {detail}", leaders)
    lam = leaders[0]
    lam_ev = lam.ev
    lam_exact = lam_ev.exact()
    real = _lambda_real(lam_ev, [m.ev for m in block1 if m is not lam])
    if real is Truth.FALSE:
        detail = f"the largest eigenvalue of block 1 is {show(lam_ev.ball)}"
        reason = f"the subdominant candidate of block 1 is not real: {detail}"
        return decision.refute(SpectralCondition.REAL, detail, reason, [lam])
    if real is Truth.UNKNOWN:
        raise Undecided("realness of the block-1 eigenvalue not decided")
    how = (
        "exact: lambda equals its conjugate in Q(zeta_n)"
        if lam_exact.exact is not None
        else "a simple root of block 1's real characteristic polynomial, isolated in a disc symmetric about R"
    )
    decision.holds("real", how)
    if not lam_ev.ball.real > 0:
        if lam_ev.ball.real < 0 or (lam_exact.exact is not None and _exact_zero(lam_exact)):
            detail = f"lambda = {show(lam_ev.ball)}"
            reason = f"the subdominant candidate lambda = {show(lam_ev.ball)} is not positive"
            return decision.refute(SpectralCondition.POSITIVE, detail, reason, [lam])
        raise Undecided("sign of lambda not decided")
    decision.holds("positive", f"lambda = {show(lam_ev.ball)} > 0")
    if lam_ev.multiplicity > 1:
        weak = has_jordan_block(
            decision.spectra.exact_block(symmetry.subdominant_block), lam_exact, lam_ev.multiplicity
        )
        kind = "with a Jordan block (weakly subdominant)" if weak else "non-defective"
        detail = f"lambda has algebraic multiplicity {lam_ev.multiplicity} in block 1, {kind}"
        reason = f"lambda is not double: {detail}"
        return decision.refute(
            SpectralCondition.DOUBLE, detail, reason, [lam], lambda_ball=lam_ev.ball.real, lambda_blocks=pair
        )
    decision.holds("double", f"lambda is simple in blocks {listing(pair)}: double, geometric multiplicity 2")
    return lam


def _strictly_subdominant(decision: _Decision, lam: _Member, rest: list[_Member]) -> SpectrumResult | None:
    """Conditions ``blocks`` and ``gap``: every other eigenvalue has modulus < lambda (umlauf2000 Lemma 3.2); None
    when they hold, else the refutation."""
    lam_ev, pair = lam.ev, decision.pair
    lam_ball = lam_ev.ball.real
    lam_exact = lam_ev.exact()
    above: list[_Member] = []
    same: list[_Member] = []
    tied: list[_Member] = []
    for m in rest:
        if m.modulus < lam_ball:
            continue
        relation = _compare_modulus(m.ev, lam_ball, lam_exact, m.modulus)
        if relation == "greater":
            above.append(m)
        elif relation == "equal":
            (same if m.ev.exact().equals(lam_exact) else tied).append(m)
    found = {"lambda_ball": lam_ball, "lambda_blocks": pair}
    if above:
        m = above[0]
        excess = m.modulus - lam_ball
        detail = (
            f"block {m.block} has eigenvalue {describe(m.ev)} with |z| exceeding block 1's {describe(lam_ev)} by "
            f"{show(excess, 3)} (umlauf2000 Lemma 3.2)"
        )
        reason = f"the subdominant eigenvalue does not come from blocks {listing(pair)}: {detail}"
        return decision.refute(SpectralCondition.BLOCKS, detail, reason, [lam, *above], **found)
    if same:
        total = 2 + sum(x.copies * x.ev.multiplicity for x in same)
        detail = (
            f"block {same[0].block} also has the eigenvalue {describe(same[0].ev)}: multiplicity {total} in S, not 2"
        )
        reason = f"lambda = {describe(lam_ev)} is not double: {detail}"
        return decision.refute(SpectralCondition.DOUBLE, detail, reason, [lam, *same], **found)
    if tied:
        m = tied[0]
        detail = (
            f"block {m.block} has eigenvalue {describe(m.ev)} of modulus lambda = {describe(lam_ev)} "
            "(|lambda_3| = lambda)"
        )
        reason = f"lambda is not strictly subdominant: {detail}"
        return decision.refute(SpectralCondition.GAP, detail, reason, [lam, *tied], **found)
    decision.holds("blocks", "no other block has an eigenvalue of modulus >= lambda")
    decision.holds("gap", "every other eigenvalue has modulus < lambda")
    return None


def _curvature(decision: _Decision, lam: _Member, rest: list[_Member]) -> SpectrumResult:
    """mu = |lambda_3| against lambda^2, equality decided exactly (umlauf2005 Thm 5.2; reif-schroeder2001 Thm 1-2),
    and the certified result."""
    lam_ev = lam.ev
    lam_ball = lam_ev.ball.real
    nonzero = [m for m in rest if not (m.ev.ball.contains(0) and _exactly_zero_ev(m.ev))]
    mu_blocks: tuple[int, ...] = ()
    attaining: list[_Member] = []
    defective: bool | None = False
    if not nonzero:
        mu_ball, relation = arb(0), "less"
    else:
        top = max(nonzero, key=lambda m: m.modulus.mid())
        attaining = [top]
        for m in nonzero:
            if m is top or m.modulus < top.modulus:
                continue
            if moduli_equal(m.ev, top.ev) is not True:
                raise Undecided("moduli of the subsubdominant candidates not separated")
            attaining.append(m)
        mu_ball = top.modulus
        for m in attaining:
            mu_ball = mu_ball.intersection(m.modulus)
        mu_blocks = tuple(sorted({b for m in attaining for b in decision.symmetry.orbit(m.block)}))
        lam_sq_ball = lam_ball * lam_ball
        if top.modulus < lam_sq_ball:
            relation = "less"
        elif top.modulus > lam_sq_ball:
            relation = "greater"
        else:
            relation = _compare_modulus(top.ev, lam_sq_ball, lam_ev.exact().squared(), top.modulus)
        defective = _any_defective(decision.spectra, attaining)
    if relation == "less":
        curvature = "flat"
    elif relation == "greater":
        curvature = "divergent"
    else:
        curvature = {True: "divergent", False: "bounded", None: "undecided"}[defective]
    p_star: arb | str | None
    if relation == "greater":
        two_log = 2 * lam_ball.log()
        p_star = two_log / (two_log - mu_ball.log())
    elif curvature == "undecided":
        p_star = None
    else:
        p_star = "inf"
    pair = decision.pair
    reason = (
        f"1 > lambda = {describe(lam_ev)} (blocks {listing(pair)}) > mu = {show(mu_ball)}"
        + (f" (blocks {listing(mu_blocks)})" if mu_blocks else "")
        + f"; curvature {curvature}"
    )
    return decision.finish(
        CERTIFIED,
        reason,
        lambda_ball=lam_ball,
        lambda_blocks=pair,
        mu_ball=mu_ball,
        mu_blocks=mu_blocks,
        curvature=curvature,
        p_star=p_star,
        subdominant="strong",
        mu_defective=defective,
        lambda_eigenvalue=lam_ev,
        mu_eigenvalues=tuple(MuEigenvalue(m.block, m.ev, _realness(m.ev, defective)) for m in attaining),
        mu_is_lambda_squared=relation == "equal",
    )


def _realness(ev: Eigenvalue, defective: bool | None) -> Truth:
    """Whether an eigenvalue of modulus mu is real, from its exact value (UNKNOWN where that is not decided at this
    precision, and where mu's Jordan structure is undecided: the shape facts then need neither)."""
    if defective is None:
        return Truth.UNKNOWN
    try:
        return provably_real(ev.exact())
    except Undecided:
        return Truth.UNKNOWN


def _any_defective(spectra: BlockSpectra, attaining: list[_Member]) -> bool | None:
    """Whether some eigenvalue of modulus mu has a Jordan block (None when that is not decided)."""
    undecided = False
    for m in attaining:
        if m.ev.multiplicity == 1:
            continue
        flag = has_jordan_block(spectra.exact_block(m.block), m.ev.exact(), m.ev.multiplicity)
        if flag is True:
            return True
        undecided = undecided or flag is None
    return None if undecided else False


def _exact_zero(x: AlgebraicNumber) -> bool:
    return x.exact is not None and exact_is_zero(x.exact)


def _exactly_zero_ev(ev: Eigenvalue) -> bool:
    if not ev.ball.contains(0):
        return False
    known = ev.known_field_value()
    if known is not None:
        return exact_is_zero(known)
    return _exact_zero(ev.exact())


def _lambda_real(lam: Eigenvalue, others_in_block: list[Eigenvalue]) -> Truth:
    """Realness of lambda: exactly for field elements; otherwise a simple root of the real characteristic
    polynomial of block 1 (real by the dihedral symmetry checked exactly) isolated in a disc symmetric about
    the real axis is real."""
    value = lam.exact()
    if value.exact is not None:
        return Truth.of(not isinstance(value.exact, Cyclo) or value.exact.is_real())
    if not lam.ball.imag.contains(0):
        return Truth.FALSE
    if lam.multiplicity != 1:
        return provably_real(value)
    centre = acb(lam.ball.real.mid())
    radius = arb(abs(lam.ball - centre).abs_upper())
    if all(abs(o.ball - centre) > radius for o in others_in_block):
        return Truth.TRUE
    return provably_real(value)


__all__ = [
    "CERTIFIED",
    "INCONCLUSIVE",
    "ONE",
    "REFUTED",
    "Condition",
    "ListedEigenvalue",
    "MuEigenvalue",
    "SpectrumResult",
    "analyse_matrix",
    "analyse_spectrum",
    "describe",
    "inconclusive_spectrum",
    "scheme_matrix",
    "show",
]
