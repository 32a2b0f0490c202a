"""The certificate of a certify result (certified, refuted or inconclusive), as the kernel's typed model."""

from __future__ import annotations

import datetime
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from flint import acb, arb, fmpq

from rigsub.analysis.certify import CertifyResult, Check
from rigsub.analysis.cones import ConeProof
from rigsub.analysis.shape import ShapeFacts
from rigsub.certificate.definition import exact_value, scheme_definition
from rigsub.exact.bernstein import TensorBezier, TriBezier
from rigsub.kernel.balls import precision
from rigsub.kernel.codec import Tree
from rigsub.kernel.model import (
    SCHEMA,
    SCHEMA_VERSION,
    BezierPatch,
    BlockSpectrum,
    Certificate,
    CharacteristicMap,
    CheckClaim,
    Checks,
    Claim,
    Cones,
    Contraction,
    Cor43,
    Differences,
    DifferenceScheme,
    Eigen,
    Eigenvector,
    ExactZero,
    MaskEntry,
    MuMultiplicity,
    Net,
    NetShape,
    Refutation,
    Regularity,
    SchemeRecord,
    Shape,
    SignWitness,
    Spectrum,
    Versions,
    Winding,
    WindingPiece,
    Witness,
)
from rigsub.kernel.vocabulary import (
    CheckVerdict,
    ConeCondition,
    Curvature,
    Method,
    SpectralCondition,
    Subdominance,
    Symmetry,
    Verdict,
)
from rigsub.subdivision.patches import PatchLayout
from rigsub.version import versions


def build_certificate(result: CertifyResult, layout: PatchLayout | None) -> Certificate:
    """The certificate of a certify result: its claims and every proof object that supports them."""
    proofs = result.proofs
    assert proofs is not None
    definition = scheme_definition(proofs.matrix.rules, layout)
    recorded = versions()
    with precision(result.precision):
        return Certificate(
            schema=SCHEMA,  # type: ignore[arg-type]
            schema_version=SCHEMA_VERSION,  # type: ignore[arg-type]
            versions=Versions(recorded["rigsub"], recorded["python-flint"], recorded["flint"]),
            created=datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
            scheme=SchemeRecord(result.scheme, dict(result.params), definition, definition.sha256()),
            valence=result.valence,
            precision=result.precision,
            depth=result.depth,
            claim=_claim(result),
            spectrum=_spectrum(result),
            eigenvector=_eigenvector(result),
            characteristic_map=_characteristic_map(result),
            cones=None if proofs.cones is None else _cones(proofs.cones),
            shape=None if proofs.shape is None else _shape(proofs.shape),
        )


def _methods(check: Check) -> tuple[Method, ...]:
    return tuple(Method(m) for m in check.method.split(" + ")) if check.method != "-" else ()


def _check(check: Check) -> CheckClaim:
    return CheckClaim(CheckVerdict(check.verdict), _methods(check), check.reason)


def _claim(result: CertifyResult) -> Claim:
    checks = Checks(
        _check(result.checks["spectrum"]), _check(result.checks["regularity"]), _check(result.checks["injectivity"])
    )
    return Claim(Verdict(result.verdict), result.reason, checks, _routes(result))


def _routes(result: CertifyResult) -> dict[str, CheckVerdict]:
    """The injectivity methods the certificate records a proof of, with their verdicts: not Cor. 4.3 when an exact
    zero of x_v decided it without sign trees (rigsub.analysis.certify; the reason says so, and the checker, which
    re-derives the routes from the recorded proofs, sees none)."""
    derivative = None if result.proofs is None else result.proofs.derivative
    unrecorded = {"cor-4.3"} if derivative is not None and not derivative.proofs else set()
    methods = result.injectivity_methods.items()
    return {name: CheckVerdict(check.verdict) for name, check in methods if name not in unrecorded}


def _spectrum(result: CertifyResult) -> Spectrum | None:
    proofs = result.proofs
    assert proofs is not None
    if proofs.spectra is None:
        return None
    s = result.spectrum
    blocks = tuple(
        BlockSpectrum(j, tuple(Eigen(e.ball, e.multiplicity, _known(e)) for e in proofs.spectra.spectra[j]))
        for j in sorted(proofs.spectra.spectra)
    )
    refutation = None
    if s.refutation is not None:
        condition, shown = s.refutation
        refutation = Refutation(SpectralCondition(condition), tuple(Witness(j, ev.ball, _known(ev)) for j, ev in shown))
    return Spectrum(
        symmetry=Symmetry.ROTATION,
        verdict=Verdict(s.verdict),
        blocks=blocks,
        lambda_=s.lambda_ball,
        lambda_blocks=tuple(s.lambda_blocks) if s.lambda_ball is not None else (),
        mu=s.mu_ball,
        mu_blocks=tuple(s.mu_blocks),
        curvature=Curvature(s.curvature),
        p_star="inf" if s.p_star == "inf" else (s.p_star if isinstance(s.p_star, arb) else None),
        subdominance=None if s.subdominant is None or s.verdict != "certified" else Subdominance(s.subdominant),
        mu_defective=s.mu_defective if s.verdict == "certified" else None,
        refutation=refutation,
    )


def _known(ev: Any) -> Any:
    """The exact value of an eigenvalue when it has been computed and lies in the field (else None)."""
    value = ev.known_field_value()
    return None if value is None else exact_value(value)


def _eigenvector(result: CertifyResult) -> Eigenvector | None:
    proofs = result.proofs
    assert proofs is not None
    cmap, cones = proofs.cmap, proofs.cones
    if cmap is not None:
        index, entries = cmap.normalised_index, cmap.eigenvector
    elif cones is not None and cones.eigenvector:
        index, entries = cones.index, cones.eigenvector
    else:
        return None
    labels = tuple((x, y) for x, y in proofs.matrix.sector_labels)
    return Eigenvector(1, index, labels, tuple(entries), proofs.kept)


def _shape(facts: ShapeFacts) -> Shape:
    """The shape claims (umlauf2005 §5-6) of the certified spectrum."""
    return Shape(
        constraint_6_1=facts.constraint_6_1,
        mu_multiplicities=tuple(MuMultiplicity(b, m) for b, m in sorted(facts.multiplicities.items())),
        mu_others=facts.others,
        constraint_6_2=facts.constraint_6_2,
        c2_necessary=facts.c2_necessary,
        shapes=facts.shapes,
        polar_artifact=facts.polar,
        shrink_ratio=facts.shrink_ratio,
    )


def _bezier(poly: TriBezier | TensorBezier) -> tuple[acb, ...]:
    return tuple(poly.coeffs) if isinstance(poly, TriBezier) else tuple(poly.flat())


def _tree(tree: Any) -> Any:
    return tree if isinstance(tree, str) else Tree(_tree(t) for t in tree)


def _characteristic_map(result: CertifyResult) -> CharacteristicMap | None:
    proofs = result.proofs
    assert proofs is not None
    cmap = proofs.cmap
    if cmap is None:
        return None
    patches = tuple(BezierPatch(tuple(patch.cell), _bezier(patch.bezier)) for patch in cmap.patches)
    regularity = None
    if proofs.regularity is not None:
        r = proofs.regularity
        regularity = Regularity(
            r.sign, r.truth, tuple(_tree(p.tree) for p in r.proofs), tuple(_witness(k, w) for k, w in r.witnesses)
        )
    cor = None
    if proofs.derivative is not None and proofs.derivative.proofs:  # none: decided exactly, without sign trees
        d = proofs.derivative
        cor = Cor43(d.truth, tuple((_tree(px.tree), _tree(py.tree)) for px, py in d.proofs))
    winding = None
    if proofs.winding is not None:
        w = proofs.winding
        pieces = tuple(WindingPiece(e, Fraction(t0), Fraction(t1)) for e, t0, t1 in w.pieces)
        winding = Winding(w.truth, w.winding, pieces)
    zero = None
    if proofs.exact_zero is not None:
        z = proofs.exact_zero
        zero = ExactZero(
            z.patch,
            (int(z.point[0]), int(z.point[1])),
            z.index,
            exact_value(z.eigenvalue),
            tuple(exact_value(v) for v in z.eigenvector),
        )
    return CharacteristicMap(cmap.normalisation, patches, regularity, cor, winding, zero)


def _witness(patch: int, witness: Any) -> SignWitness:
    return SignWitness(patch, tuple(witness.path), witness.corner, (witness.point[0], witness.point[1]), witness.value)


def _point(p: Sequence[Any]) -> tuple[int, int]:
    return (int(p[0]), int(p[1]))


def _mask(mask: dict[tuple[int, int], fmpq]) -> tuple[MaskEntry, ...]:
    return tuple(MaskEntry(k, w) for k, w in sorted(mask.items()))


def _cones(cones: ConeProof) -> Cones:
    """The cone test's data: difference schemes, closed nets, level-0 differences and cones, refinement trees."""
    schemes = tuple(
        DifferenceScheme(
            _point(scheme.direction),
            None if scheme.mask is None else _mask(scheme.mask),
            scheme.convex,
            tuple(
                Contraction(_point(c.direction), _mask(c.mask), c.steps, c.norm)
                for c in scheme.contractions
                if c.mask is not None and c.norm is not None and c.contractive
            ),
        )
        for scheme in cones.schemes
    )
    nets: Sequence[Net] = ()
    if cones.nets is not None:
        nets = tuple(
            Net(
                _point(e),
                tuple(
                    NetShape(tuple(_point(p) for p in key), tuple(sorted(_point(q) for q in bases)))
                    for key, bases in sorted(shapes.items())
                ),
            )
            for e, shapes in cones.nets.items()
        )
    differences = tuple(
        Differences(_point(cone.direction), tuple(map(_point, cone.bases)), tuple(cone.values), cone.angles())
        for cone in cones.cones
    )
    return Cones(
        truth=cones.truth,
        condition=ConeCondition(cones.condition) if cones.condition else None,
        reason=cones.reason,
        difference_schemes=schemes,
        anchor=None if cones.anchor is None else _point(cones.anchor),
        normalisation=cones.factor,
        nets=tuple(nets),
        differences=differences,
        trees=tuple(_tree(t) for t in cones.trees),
    )


__all__ = ["build_certificate"]
