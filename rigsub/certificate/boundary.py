"""The producer's writer of boundary certificates: a BoundaryAnalysis -> rigsub.kernel.boundary_model objects."""

from __future__ import annotations

import datetime
from fractions import Fraction
from pathlib import Path
from typing import Any

from flint import acb, arb, fmpq

from rigsub.analysis.boundary.certify import BoundaryAnalysis
from rigsub.analysis.boundary.charmap import CharacteristicMap
from rigsub.analysis.boundary.injectivity import ImageProof, SignCondition
from rigsub.analysis.boundary.spectrum import PartEigenvalue, SpectralResult
from rigsub.analysis.boundary.tangents import NEGATIVE, POSITIVE, ZERO, ComponentStatus, TangentResult
from rigsub.certificate.definition import exact_value
from rigsub.certificate.files import certificate_filename
from rigsub.exact.bernstein import TensorBezier, TriBezier
from rigsub.exact.eigen import Eigenvalue
from rigsub.kernel.balls import precision
from rigsub.kernel.boundary_model import (
    BOUNDARY_SCHEMA,
    BOUNDARY_SCHEMA_VERSION,
    BoundaryCertificate,
    BoundaryClaim,
    BoundaryData,
    BoundaryDefinition,
    BoundaryEigenvector,
    BoundaryMap,
    BoundaryPatch,
    BoundaryRefutation,
    BoundarySchemeRecord,
    BoundarySpectrum,
    ComponentBoundary,
    CurveWitness,
    DominantPair,
    Injectivity,
    PairMember,
    PartSpectrum,
    PartWitness,
    Separation,
    Tangents,
    dumps,
)
from rigsub.kernel.codec import Tree
from rigsub.kernel.encoding import ExactValue
from rigsub.kernel.model import Eigen, Regularity, SignWitness, Versions
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import (
    BoundaryCondition,
    BoundaryDerivative,
    BoundaryStep,
    BoundaryType,
    CheckVerdict,
    Lattice,
    PairKind,
    Part,
    Verdict,
)
from rigsub.schemes.boundary import BoundaryScheme
from rigsub.subdivision.boundary.rules import BoundaryRules
from rigsub.subdivision.lattice import LatticeKind
from rigsub.version import versions

STEP_OF_CONDITION = {
    "spectrum": BoundaryStep.SPECTRUM,
    "boundary data": BoundaryStep.BOUNDARY_DATA,
    "boundary": BoundaryStep.TANGENTS,
    "map": BoundaryStep.MAP,
    "regularity": BoundaryStep.REGULARITY,
    "preimage of 0": BoundaryStep.PREIMAGE,
    "image not the plane": BoundaryStep.IMAGE,
    "claim": BoundaryStep.CLAIM,
}
"""The analysis' condition names (rigsub.analysis.boundary.certify) as certificate steps."""


def boundary_definition(rules: BoundaryRules, theta: fmpq | None) -> BoundaryDefinition:
    """The exact definition of one boundary rule set (BGZ Fig. 2 / Fig. 5 weights, the corner angle, (5.2)'s s)."""
    quad = rules.lattice is LatticeKind.QUAD
    derived = {name: exact_value(rules.weight(name)) for name in ("eps1", "eps2")} if quad else {}
    return BoundaryDefinition(
        name=rules.name,
        scheme=rules.kind,  # type: ignore[arg-type]
        lattice=Lattice.QUAD if quad else Lattice.TRIANGLE,
        faces=rules.k,
        theta=None if theta is None else Fraction(int(theta.p), int(theta.q)),
        weights={name: exact_value(value) for name, value in rules.weights.items()},
        derived=derived,
        tension=Fraction(int(rules.tension.p), int(rules.tension.q)),
        radius=2,
        claim=rules.claim,
    )


def build_boundary_certificate(result: BoundaryAnalysis, scheme: BoundaryScheme) -> BoundaryCertificate:
    """The certificate of a boundary analysis of ``scheme``: its claims and every proof object that supports them."""
    definition = boundary_definition(result.rules, scheme.corner_angle())
    recorded = versions()
    with precision(result.precision):
        return BoundaryCertificate(
            schema=BOUNDARY_SCHEMA,  # type: ignore[arg-type]
            schema_version=BOUNDARY_SCHEMA_VERSION,  # type: ignore[arg-type]
            versions=Versions(recorded["rigsub"], recorded["python-flint"], recorded["flint"]),
            created=datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
            scheme=BoundarySchemeRecord(scheme.name, scheme.canonical_params(), definition, definition.sha256()),
            faces=result.rules.k,
            precision=result.precision,
            depth=result.depth,
            claim=_claim(result),
            spectrum=_spectrum(result.spectrum),
            boundary_data=None
            if result.facts is None
            else BoundaryData(
                result.facts.boundary_invariant,
                result.facts.half_line_invariant,
                result.facts.zero,
                result.facts.rank_one,
            ),
            characteristic_map=None if result.characteristic_map is None else _map(result),
        )


def write_boundary_certificate(certificate: BoundaryCertificate, directory: Path) -> Path:
    """Write atomically (a temporary file, then a rename) and return the path ('loop-boundary-k5.json')."""
    directory.mkdir(parents=True, exist_ok=True)
    name = certificate_filename(certificate.scheme.name, certificate.scheme.params, certificate.faces)
    path = directory / name.replace(f"-n{certificate.faces}.json", f"-k{certificate.faces}.json")
    temporary = path.with_suffix(".json.tmp")
    temporary.write_text(dumps(certificate.to_json()), encoding="utf-8")
    temporary.replace(path)
    return path


def _claim(result: BoundaryAnalysis) -> BoundaryClaim:
    checks = {STEP_OF_CONDITION[name].value: CheckVerdict(verdict) for name, (verdict, _) in result.conditions.items()}
    if result.facts is not None and BoundaryStep.BOUNDARY_DATA.value not in checks:
        checks[BoundaryStep.BOUNDARY_DATA.value] = CheckVerdict.CERTIFIED
    if result.characteristic_map is not None:
        checks[BoundaryStep.MAP.value] = CheckVerdict.CERTIFIED
    refuted_by = None
    if result.verdict == Verdict.REFUTED:
        order = list(BoundaryStep)
        refuted = [BoundaryStep(k) for k, v in checks.items() if v is CheckVerdict.REFUTED]
        refuted_by = min(refuted, key=order.index) if refuted else None
    outcome = None if result.outcome is None else BoundaryType(result.outcome)
    return BoundaryClaim(Verdict(result.verdict), result.reason, outcome, checks, refuted_by)


def _exact(ev: Eigenvalue) -> ExactValue | None:
    value = ev.known_field_value()
    return None if value is None else exact_value(value)


def _spectrum(s: SpectralResult) -> BoundarySpectrum:
    parts = tuple(
        PartSpectrum(
            part,
            sum(e.multiplicity for e in s.eigenvalues if e.part is part),
            tuple(Eigen(e.value.ball, e.multiplicity, _exact(e.value)) for e in s.eigenvalues if e.part is part),
        )
        for part in (Part.SYMMETRIC, Part.ANTISYMMETRIC)
    )
    pair = None
    if s.pair is not None:
        pair = DominantPair(PairKind(s.pair.kind), _member(s.pair.a), _member(s.pair.c), s.pair.bound)
    refutation = None
    if s.condition is not None and s.verdict != Verdict.CERTIFIED:
        jordan = s.jordan or (None,) * len(s.shown)
        witnesses = tuple(
            PartWitness(e.part, e.value.ball, _exact(e.value), e.multiplicity, j)
            for e, j in zip(s.shown[:8], jordan[:8], strict=True)
        )
        refutation = BoundaryRefutation(BoundaryCondition(s.condition), witnesses)
    return BoundarySpectrum(Verdict(s.verdict), s.reason, (parts[0], parts[1]), pair, refutation)


def _member(member: PartEigenvalue) -> PairMember:
    return PairMember(member.part, member.value.exact().refined().ball.real, _exact(member.value))


def _tree(tree: Any) -> Any:
    return tree if isinstance(tree, str) else Tree(_tree(t) for t in tree)


def _nonvanishing_tree(tree: Any) -> Any:
    """A nonvanishing proof's tree as a certificate tree: a decided leaf (component, sign) is '+', undecided '?'."""
    if tree is None:
        return "?"
    if isinstance(tree, tuple):
        return "+"
    return Tree(_nonvanishing_tree(t) for t in tree)


def _coefficients(poly: TriBezier | TensorBezier) -> tuple[arb, ...]:
    flat = tuple(poly.coeffs) if isinstance(poly, TriBezier) else tuple(poly.flat())
    return tuple(c.real if isinstance(c, acb) else c for c in flat)


def _map(result: BoundaryAnalysis) -> BoundaryMap:
    cm = result.characteristic_map
    assert cm is not None
    eigenvectors = tuple(_eigenvector(cm, i) for i in (0, 1))
    patches = tuple(
        BoundaryPatch(
            p.sector,
            tuple((int(x), int(y)) for x, y in p.cell),
            p.boundary,
            _coefficients(p.components[0]),
            _coefficients(p.components[1]),
        )
        for p in cm.patches
    )
    regularity = None if result.regularity is None else _regularity(result.regularity)
    tangents = None if result.tangents is None else _tangents(result.tangents)
    injectivity = None
    if result.nonvanishing is not None:
        injectivity = _injectivity(result.nonvanishing, result.r0_squared, result.image)
    return BoundaryMap((eigenvectors[0], eigenvectors[1]), patches, regularity, tangents, injectivity)


def _eigenvector(cm: CharacteristicMap, i: int) -> BoundaryEigenvector:
    data = cm.components[i]
    labels = tuple(sorted(data.values))
    return BoundaryEigenvector(
        data.pair_member.part, data.normalised, labels, tuple(_real(data.values[lab]) for lab in labels)
    )


def _real(x: Any) -> arb:
    return x.real if isinstance(x, acb) else x


def _regularity(r: SignCondition) -> Regularity:
    return Regularity(
        r.sign,
        r.truth,
        tuple(_tree(p.tree) for p in r.proofs),
        tuple(
            SignWitness(k, tuple(w.path), w.corner, (Fraction(w.point[0]), Fraction(w.point[1])), w.value)
            for k, w in r.witnesses[:2]
        ),
    )


DERIVATIVE = {
    ZERO: BoundaryDerivative.ZERO,
    POSITIVE: BoundaryDerivative.POSITIVE,
    NEGATIVE: BoundaryDerivative.NEGATIVE,
}


def _component(status: ComponentStatus) -> ComponentBoundary:
    if status.status in DERIVATIVE:
        derivative = DERIVATIVE[status.status]
    elif status.witnesses:
        derivative = BoundaryDerivative.CHANGES
    else:
        derivative = BoundaryDerivative.UNDECIDED
    witness = None
    if status.witnesses:
        edge, w = status.witnesses[0]
        witness = CurveWitness(edge, Fraction(w.parameter), w.value)  # type: ignore[attr-defined]
    return ComponentBoundary(derivative, tuple(_tree(p.tree) for p in status.proofs), witness)


def _tangents(t: TangentResult) -> Tangents:
    outcome = None if t.outcome is None else BoundaryType(t.outcome)
    return Tangents(
        t.truth,
        outcome,
        t.reason,
        (_component(t.statuses[0]), _component(t.statuses[1])),
        (int(t.tangent[0]), int(t.tangent[1])),
        None if t.tangent_ball is None else (t.tangent_ball[0], t.tangent_ball[1]),
    )


def _fraction(x: fmpq) -> Fraction:
    return Fraction(int(x.p), int(x.q))


def _injectivity(nonvanishing: SignCondition, r0_squared: arb | None, image: ImageProof | None) -> Injectivity:
    trees = tuple(_nonvanishing_tree(p.tree) for p in nonvanishing.nonvanishing)
    if nonvanishing.truth is not Truth.TRUE:
        r0_squared = None
    if image is None:
        return Injectivity(nonvanishing.truth, trees, r0_squared, Truth.UNKNOWN, None, (), None, ())
    separations = tuple(
        Separation(m, piece, bool(mirror), tuple(path), (_fraction(n[0]), _fraction(n[1])))
        for m, piece, mirror, path, n in image.separations
    )
    point = None if image.point is None else (_fraction(image.point[0]), _fraction(image.point[1]))
    radii = None if image.radii is None else (image.radii[0], image.radii[1])
    return Injectivity(nonvanishing.truth, trees, r0_squared, image.truth, point, image.orbit, radii, separations)


__all__ = ["boundary_definition", "build_boundary_certificate", "write_boundary_certificate"]
