"""One entry point per boundary scheme kind: analyse(kind, k, params) -> certified / refuted / inconclusive.

The proof, in the order of biermann-grundel-zorin2015:
1. exact S on N_2(0, R_k), its checks and its split into reflection parts (``matrix``, ``symmetry``);
2. certified spectrum and dominant pair (Thm 4.2; ``spectrum``);
3. exact boundary structure of the dominant eigenvectors (``structure``);
4. the dominant characteristic map on the ring from proved eigenvector enclosures (``charmap``);
5. regularity: one strict sign of the Jacobian (Thm 4.2, Thm 4.4 (2); ``injectivity``);
6. boundary tangents and corner type (Thm 4.3; ``tangents``), which give Thm 4.4 (3);
7. Thm 4.4 (1) (Phi vanishes only at 0) and (4) (a point outside the image), hence injectivity;
8. the boundary type found against the rule's claim (smooth boundary, convex or concave corner).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from flint import arb, fmpq_poly

from rigsub.analysis.boundary.charmap import (
    CharacteristicMap,
    EigenvectorData,
    basis_for,
    build_patches,
    enclose_eigenvector,
    extend,
    parity,
)
from rigsub.analysis.boundary.injectivity import (
    ImageProof,
    SignCondition,
    prove_image_not_plane,
    prove_nonvanishing,
    prove_regular,
)
from rigsub.analysis.boundary.spectrum import (
    CERTIFIED,
    INCONCLUSIVE,
    REFUTED,
    DominantPair,
    SpectralResult,
    analyse_spectrum,
    exact_text,
)
from rigsub.analysis.boundary.structure import BoundaryFacts, boundary_facts
from rigsub.analysis.boundary.tangents import TangentResult, analyse_tangents
from rigsub.analysis.budget import deepest_within_budget
from rigsub.exact.cyclotomic import Cyclo, Exact
from rigsub.kernel.balls import precision
from rigsub.kernel.limits import MAX_EXACT_WORK, exact_work
from rigsub.kernel.structure import strongly_connected_components
from rigsub.kernel.truth import Truth
from rigsub.schemes.boundary import boundary_rules
from rigsub.subdivision.boundary.complex import Label
from rigsub.subdivision.boundary.matrix import NEIGHBOURHOOD, BoundaryMatrix, build_matrix
from rigsub.subdivision.boundary.rules import BoundaryRules
from rigsub.subdivision.symmetry.reflection import ReflectionSymmetry, block_of

EXTENDED_RADIUS = 5


@dataclass(frozen=True)
class BoundaryAnalysis:
    """The verdict for one rule at one k and every proof object behind it (None where the analysis stopped)."""

    rules: BoundaryRules
    verdict: str
    reason: str
    outcome: str | None
    matrix_size: int
    part_sizes: tuple[int, int]
    spectrum: SpectralResult
    facts: BoundaryFacts | None = None
    characteristic_map: CharacteristicMap | None = None
    regularity: SignCondition | None = None
    tangents: TangentResult | None = None
    nonvanishing: SignCondition | None = None
    r0_squared: arb | None = None
    """A ball whose values are lower bounds of f_a^2 + f_c^2 on the ring (Thm 4.4 (1); None unless proved)."""
    image: ImageProof | None = None
    precision: int = 128
    depth: int = 6
    seconds: float = 0.0
    conditions: dict[str, tuple[str, str]] = field(default_factory=dict)
    certificate_path: str | None = None

    @property
    def pair(self) -> DominantPair | None:
        """The certified dominant pair (None unless the spectrum is certified)."""
        return self.spectrum.pair

    def to_json(self) -> dict[str, Any]:
        """The result as ``rigsub certify --json`` prints it for a boundary scheme: scheme, faces k, verdict, reason,
        the claimed and the found boundary type, each step's {verdict, reason}, the dominant pair, precision, depth,
        seconds, and the certificate file when one was written."""
        pair = self.pair
        return {
            "scheme": self.rules.kind,
            "name": self.rules.name,
            "faces": self.rules.k,
            "verdict": self.verdict,
            "reason": self.reason,
            "claim": str(self.rules.claim),
            "outcome": None if self.outcome is None else str(self.outcome),
            "checks": {name: {"verdict": v, "reason": r} for name, (v, r) in self.conditions.items()},
            "pair": None
            if pair is None
            else {"kind": pair.kind, "lambda_a": exact_text(pair.a.value), "lambda_c": exact_text(pair.c.value)},
            "precision": self.precision,
            "depth": self.depth,
            "seconds": round(self.seconds, 3),
            "certificate": self.certificate_path,
        }

    @property
    def claim(self) -> str:
        """What the rule is meant to produce: 'smooth', 'convex' or 'concave'."""
        return self.rules.claim


def analyse(
    kind: str, k: int, params: Mapping[str, object] | None = None, *, depth: int = 6, bits: int = 128
) -> BoundaryAnalysis:
    """Certify, refute or leave open that ``kind`` at k faces yields a C1 surface whose boundary is what the rule
    claims (a C1 boundary, a convex or a concave nondegenerate corner), by BGZ Thm 4.2, 4.3 and 4.4.

    ``certified``: every step proved (exact structure, balls, Bézier sign
    proofs). ``refuted``: a condition provably fails, with its witness
    recorded in the proof objects (an eigenvalue, an exact tie, a Jacobian of
    both signs, a cusp, the claimed corner type contradicted).
    ``inconclusive``: something was not decided (the reason says what).
    RigsubError for bad input (one line).
    """
    return analyse_rules(boundary_rules(kind, k, params), depth=depth, bits=bits)


def _beyond_the_checker(parts: ReflectionSymmetry) -> str | None:
    """Why the checker could not re-verify a certificate of these rules, or None. The checker computes the exact
    characteristic polynomial of every triangular component of both reflection parts, within MAX_EXACT_WORK of
    kernel.limits.exact_work (degree, field, coefficient bits); a larger one is refused here, before any work, so
    that no certificate is written that its checker must leave undecided (k = 200 faces at a Loop boundary vertex:
    100 x 100 in Q(zeta_400), 6.9e11)."""
    for j in (0, 1):
        block = parts.exact_block(j)
        for component in strongly_connected_components([set(row) for row in block.rows]):
            if len(component) < 2:
                continue
            inside = set(component)
            entries = [v for r in component for c, v in block.rows[r].items() if c in inside]
            fields = [v.field for v in entries if isinstance(v, Cyclo)]
            degree = max((f.degree for f in fields), default=1)
            height = max(_bits(v) for v in entries)
            work = exact_work(len(component), degree, 4, height)
            if work > MAX_EXACT_WORK:
                order = max((f.order for f in fields), default=1)
                return (
                    "not attempted: its certificate could not be re-verified, since the checker's exact "
                    f"characteristic polynomial of a {len(component)} x {len(component)} part in Q(zeta_{order}) "
                    f"costs {work:.1e}, beyond its bound on exact work ({MAX_EXACT_WORK:.0e}); fewer faces keep "
                    "within it"
                )
    return None


def _bits(value: Exact) -> int:
    """The bit height of an exact entry's coefficients (numerator and common denominator), as the checker counts."""
    poly = value.poly if isinstance(value, Cyclo) else fmpq_poly([value])
    return int(poly.numer().height_bits()) + int(poly.denom().bit_length())


def analyse_rules(rules: BoundaryRules, *, depth: int = 6, bits: int = 128, max_bits: int = 1024) -> BoundaryAnalysis:
    """``analyse`` for exact rules (rigsub.schemes.boundary.BoundaryScheme.boundary_rules); the spectrum escalates
    its precision from ``bits`` up to ``max_bits`` where moduli are not separated."""
    start = time.perf_counter()
    matrix = build_matrix(rules, NEIGHBOURHOOD)
    parts = ReflectionSymmetry(matrix)
    beyond = _beyond_the_checker(parts)
    if beyond is not None:
        return BoundaryAnalysis(
            verdict=INCONCLUSIVE,
            reason=beyond,
            seconds=time.perf_counter() - start,
            rules=rules,
            matrix_size=matrix.size,
            part_sizes=(parts.exact_block(0).size, parts.exact_block(1).size),
            spectrum=SpectralResult(INCONCLUSIVE, beyond, (), None, bits),
            precision=bits,
            depth=depth,
            conditions={"spectrum": (INCONCLUSIVE, beyond)},
            outcome=None,
        )
    spectrum = analyse_spectrum(parts, bits, max(bits, max_bits))
    conditions: dict[str, tuple[str, str]] = {"spectrum": (spectrum.verdict, spectrum.reason)}
    base = {
        "rules": rules,
        "matrix_size": matrix.size,
        "part_sizes": (parts.exact_block(0).size, parts.exact_block(1).size),
        "spectrum": spectrum,
        "precision": bits,
        "depth": depth,
        "conditions": conditions,
    }

    def finish(verdict: str, reason: str, **more: object) -> BoundaryAnalysis:
        return BoundaryAnalysis(verdict=verdict, reason=reason, seconds=time.perf_counter() - start, **base, **more)  # type: ignore[arg-type]

    if spectrum.verdict != CERTIFIED or spectrum.pair is None:
        return finish(spectrum.verdict, f"spectrum: {spectrum.reason}", outcome=None)
    pair = spectrum.pair
    matrix_ext = build_matrix(rules, EXTENDED_RADIUS)
    facts = boundary_facts(matrix, matrix_ext, pair.a, pair.c)
    if facts.zero == (True, True):
        conditions["boundary data"] = (REFUTED, "both dominant components vanish on the boundary")
        return finish(
            REFUTED,
            "Phi vanishes on the whole boundary (exactly: "
            f"{facts.zero_reasons[0]}; {facts.zero_reasons[1]}): Phi^-1(0) != {{0}}, BGZ Thm 4.4 (1)",
            outcome=None,
            facts=facts,
        )
    conditions["boundary data"] = (CERTIFIED, "Phi does not vanish on the whole boundary (exact boundary data)")
    bits = max(bits, spectrum.precision)
    base["precision"] = bits
    with precision(bits):  # the map does not depend on the depth: made once, not once per try of map_stage
        cm = _characteristic_map(matrix_ext, parts, pair, facts)
    if isinstance(cm, str):
        conditions["map"] = (INCONCLUSIVE, cm)
        return finish(INCONCLUSIVE, cm, outcome=None, facts=facts)
    before_map = dict(conditions)

    def map_stage(level: int) -> BoundaryAnalysis:
        """The map's proofs and the verdict with sign trees at most ``level`` deep (each try starts from the
        conditions decided before the proofs)."""
        assert not isinstance(cm, str)
        base["depth"] = level
        conditions.clear()
        conditions.update(before_map)
        with precision(bits):
            regularity = prove_regular(cm, level)
            conditions["regularity"] = (_verdict(regularity.truth), regularity.reason)
            if regularity.truth is not Truth.TRUE:
                return finish(
                    _verdict(regularity.truth),
                    f"regularity: {regularity.reason}",
                    outcome=None,
                    facts=facts,
                    characteristic_map=cm,
                    regularity=regularity,
                )
            tangents = analyse_tangents(cm, pair, facts, regularity.sign, level)
            conditions["boundary"] = (_verdict(tangents.truth), tangents.reason)
            more = {"facts": facts, "characteristic_map": cm, "regularity": regularity, "tangents": tangents}
            if tangents.truth is not Truth.TRUE:
                return finish(_verdict(tangents.truth), f"boundary: {tangents.reason}", outcome=None, **more)
            nonvanishing, r0_squared = prove_nonvanishing(cm, level)
            conditions["preimage of 0"] = (_verdict(nonvanishing.truth), nonvanishing.reason)
            more["nonvanishing"] = nonvanishing
            more["r0_squared"] = r0_squared
            image = None
            if nonvanishing.truth is Truth.TRUE and r0_squared is not None:
                direction = _exterior_direction(tangents, regularity.sign, cm.parities)
                la = pair.a.value.exact().refined().ball.real
                lc = pair.c.value.exact().refined().ball.real
                image = prove_image_not_plane(cm, (la, lc), direction, r0_squared)
                conditions["image not the plane"] = (_verdict(image.truth), image.reason)
                more["image"] = image
        outcome = tangents.outcome
        if outcome != rules.claim:
            conditions["claim"] = (REFUTED, f"claimed {rules.claim}, found {outcome}")
            return finish(
                REFUTED,
                f"the rule is meant to give a {rules.claim} boundary vertex but gives a {outcome} one: "
                f"{tangents.reason}",
                outcome=outcome,
                **more,
            )
        if nonvanishing.truth is not Truth.TRUE:
            return finish(INCONCLUSIVE, f"preimage of 0: {nonvanishing.reason}", outcome=outcome, **more)
        assert image is not None
        if image.truth is not Truth.TRUE:
            return finish(INCONCLUSIVE, f"image not the whole plane: {image.reason}", outcome=outcome, **more)
        conditions["claim"] = (CERTIFIED, f"{outcome}, as claimed")
        return finish(
            CERTIFIED,
            f"C1 with a {outcome} boundary vertex: {spectrum.reason}; {regularity.reason}; "
            f"{tangents.reason}; injective by BGZ Thm 4.4",
            outcome=outcome,
            **more,
        )

    analysis, _, note = deepest_within_budget(map_stage, depth, bits)
    if note is not None and analysis.verdict == INCONCLUSIVE:
        return dataclasses.replace(analysis, reason=f"{analysis.reason}; {note}")
    return analysis


def _verdict(truth: Truth) -> str:
    return {Truth.TRUE: CERTIFIED, Truth.FALSE: REFUTED, Truth.UNKNOWN: INCONCLUSIVE}[truth]


def _characteristic_map(
    matrix_ext: BoundaryMatrix, parts: ReflectionSymmetry, pair: DominantPair, facts: BoundaryFacts
) -> CharacteristicMap | str:
    """Phi from proved eigenvector enclosures, extended to N_5, with the exact boundary zeros (``charmap``)."""
    cx = matrix_ext.complex
    data = []
    for member, zero in zip((pair.a, pair.c), facts.zero, strict=True):
        enclosure = enclose_eigenvector(parts, member)
        if isinstance(enclosure, str):
            return enclosure
        vector, index = enclosure
        values: dict[Label, arb] = parts.lift(block_of(member.part), vector, arb(0))
        if zero:
            for lab in facts.labels:
                values[lab] = arb(0)
        eigenvalue = member.value.exact().refined().ball.real
        values = extend(matrix_ext, values, eigenvalue)
        normalised = parts.orbits(block_of(member.part))[index][0]
        data.append(EigenvectorData(member, index, normalised, values))
    patches = build_patches(cx, basis_for(cx.triangular), (data[0].values, data[1].values), matrix_ext)
    return CharacteristicMap((data[0], data[1]), (parity(pair.a), parity(pair.c)), patches)


def _exterior_direction(tangents: TangentResult, jacobian_sign: int, parities: tuple[int, int]) -> tuple[arb, arb]:
    """A direction pointing away from the image near 0: -(n_1 + n_2) with the inner normals n_1 = sJ rot(u_1),
    n_2 = -sJ rot(u_2) of the two boundary rays (a proposal; the image test proves whatever it gets)."""
    if tangents.tangent_ball is not None:
        u1 = (arb(tangents.tangent_ball[0].mid()), arb(tangents.tangent_ball[1].mid()))
    else:
        u1 = (arb(tangents.tangent[0]), arb(tangents.tangent[1]))
    u2 = (u1[0] * parities[0], u1[1] * parities[1])
    n1 = (-u1[1] * jacobian_sign, u1[0] * jacobian_sign)
    n2 = (u2[1] * jacobian_sign, -u2[0] * jacobian_sign)
    return (-(n1[0] + n2[0]), -(n1[1] + n2[1]))
