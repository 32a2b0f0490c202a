"""The certificate model: every claim of a C1 proof with the data that proves it, in lossless JSON.

A certificate records the exact scheme definition at one valence (and its
SHA-256), all eigenvalue enclosures with multiplicities, the proved
eigenvector enclosure and normalisation, the Bézier pieces of the normalised
segment, the subdivision trees that decided each sign, the winding pieces,
the verdict claimed, and the versions and precision used. The independent
checker (``rigsub.check``) re-derives every claim and never trusts the
recorded verdict.
"""

from __future__ import annotations

import datetime
import hashlib
import json
import re
from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from flint import acb, fmpq

from rigsub.analysis.certify import CertifyResult
from rigsub.analysis.cones import ConeProof
from rigsub.exact.bernstein import TensorBezier, TriBezier
from rigsub.exact.cyclotomic import Cyclo, Exact
from rigsub.kernel.balls import precision
from rigsub.kernel.schema import SCHEMA, SCHEMA_VERSION, complex_ball, dumps, rational, real_ball
from rigsub.subdivision.patches import PatchLayout
from rigsub.subdivision.rules import DualCentroid, DualSplit, PrimalSplit, SchemeRules
from rigsub.version import versions


def exact_weight(x: Exact) -> str | dict[str, Any]:
    """A rational as 'p/q'; an element of Q(zeta_N) as its polynomial in zeta_N."""
    if isinstance(x, Cyclo):
        return {"order": x.field.order, "coeffs": [rational(c) for c in x.poly.coeffs()]}
    return rational(x)


def scheme_definition(rules: SchemeRules, layout: PatchLayout | None) -> dict[str, Any]:
    """The exact rule set at one valence as JSON data (what the checker rebuilds S from)."""
    steps: list[dict[str, Any]] = []
    for op in rules.steps:
        if isinstance(op, PrimalSplit):
            steps.append(
                {
                    "op": "primal-split",
                    "regular_vertex": _vertex(op.regular_vertex),
                    "extraordinary_vertex": _vertex(op.extraordinary_vertex),
                    "edge": {"endpoint": exact_weight(op.edge.endpoint), "wing": exact_weight(op.edge.wing)},
                    "face_corner": None if op.face_corner is None else exact_weight(op.face_corner),
                }
            )
        elif isinstance(op, DualSplit):
            steps.append(
                {
                    "op": "dual-split",
                    "regular_face": [exact_weight(w) for w in op.regular_face.weights],
                    "extraordinary_face": [exact_weight(w) for w in op.extraordinary_face.weights],
                }
            )
        elif isinstance(op, DualCentroid):
            steps.append({"op": "dual-centroid"})
    definition: dict[str, Any] = {
        "name": rules.name,
        "lattice": rules.lattice.value,
        "center": rules.center.value,
        "valence": rules.valence,
        "radius": str(Fraction(rules.radius)),
        "steps": steps,
        "tuning": [
            {
                "block": t.block,
                "target": [exact_weight(c) for c in t.target],
                "image": [exact_weight(c) for c in t.image],
            }
            for t in rules.tuning
        ],
        "patches": None,
    }
    if layout is not None:
        definition["patches"] = {
            "template": layout.template.value,
            "degree": layout.degree if isinstance(layout.degree, int) else list(layout.degree),
            "ring_cells": [[list(p) for p in cell] for cell in layout.ring_cells],
            "unit": 6,
        }
    return definition


def _vertex(v: Any) -> dict[str, Any]:
    return {"center": exact_weight(v.center), "edge": exact_weight(v.edge), "diagonal": exact_weight(v.diagonal)}


def definition_hash(definition: dict[str, Any]) -> str:
    return hashlib.sha256(dumps(definition).encode()).hexdigest()


def _bezier_coeffs(poly: TriBezier | TensorBezier) -> list[Any]:
    return list(poly.coeffs) if isinstance(poly, TriBezier) else poly.flat()


def build_certificate(result: CertifyResult, layout: PatchLayout | None) -> dict[str, Any]:
    """The certificate of a certify result (certified, refuted or inconclusive)."""
    proofs = result.proofs
    assert proofs is not None
    definition = scheme_definition(proofs.matrix.rules, layout)
    data: dict[str, Any] = {
        "schema": SCHEMA,
        "schema_version": SCHEMA_VERSION,
        "versions": versions(),
        "created": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "scheme": {
            "name": result.scheme,
            "params": dict(result.params),
            "definition": definition,
            "sha256": definition_hash(definition),
        },
        "valence": result.valence,
        "precision": result.precision,
        "depth": result.depth,
        "claim": {
            "verdict": result.verdict,
            "reason": result.reason,
            "checks": {k: v.to_json() for k, v in result.checks.items()},
        },
        "spectrum": None,
        "eigenvector": None,
        "characteristic_map": None,
        "cones": None,
    }
    spectrum = result.spectrum
    if proofs.spectra is not None:
        blocks = []
        for j in sorted(proofs.spectra.spectra):
            blocks.append(
                {
                    "block": j,
                    "eigenvalues": [
                        {"value": complex_ball(e.ball), "multiplicity": e.multiplicity}
                        for e in proofs.spectra.spectra[j]
                    ],
                }
            )
        data["spectrum"] = {
            "verdict": spectrum.verdict,
            "blocks": blocks,
            "lambda": None if spectrum.lambda_ball is None else real_ball(spectrum.lambda_ball),
            "mu": None if spectrum.mu_ball is None else real_ball(spectrum.mu_ball),
            "mu_blocks": list(spectrum.mu_blocks),
            "curvature": spectrum.curvature,
            "p_star": spectrum.p_star
            if isinstance(spectrum.p_star, str) or spectrum.p_star is None
            else real_ball(spectrum.p_star),
            "exact_witness": [{"block": j, "value": exact_weight(x)} for j, x in spectrum.witness],
            "mu_defective": spectrum.mu_defective,
            "mu_witness": [{"block": j, "value": exact_weight(x)} for j, x in spectrum.mu_witness],
        }
    cmap = proofs.cmap
    cones = proofs.cones
    if cmap is not None:
        data["eigenvector"] = _eigenvector(proofs, cmap.normalised_index, cmap.eigenvector)
    elif cones is not None and cones.eigenvector:
        data["eigenvector"] = _eigenvector(proofs, cones.index, cones.eigenvector)
    if cones is not None:
        with precision(result.precision):
            data["cones"] = _cones(cones)
    if cmap is not None:
        char: dict[str, Any] = {
            "normalisation": complex_ball(cmap.normalisation),
            "patches": [
                {
                    "cell": [list(p) for p in patch.cell],
                    "bezier": [complex_ball(c) for c in _bezier_coeffs(patch.bezier)],
                }
                for patch in cmap.patches
            ],
        }
        if proofs.regularity is not None:
            char["regularity"] = {
                "sign": proofs.regularity.sign,
                "truth": proofs.regularity.truth.value,
                "trees": [p.tree for p in proofs.regularity.proofs],
                "witnesses": [_witness(k, w) for k, w in proofs.regularity.witnesses],
            }
        if proofs.derivative is not None:
            char["cor_4_3"] = {
                "truth": proofs.derivative.truth.value,
                "trees": [[px.tree, py.tree] for px, py in proofs.derivative.proofs],
            }
        if proofs.winding is not None:
            char["winding"] = {
                "truth": proofs.winding.truth.value,
                "winding": None if proofs.winding.winding is None else real_ball(proofs.winding.winding),
                "pieces": [[e, str(t0), str(t1)] for e, t0, t1 in proofs.winding.pieces],
            }
        if proofs.exact_zero is not None:
            zero = proofs.exact_zero
            char["exact_zero"] = {
                "patch": zero.patch,
                "point": list(zero.point),
                "index": zero.index,
                "lambda": exact_weight(zero.eigenvalue),
                "eigenvector": [exact_weight(v) for v in zero.eigenvector],
            }
        data["characteristic_map"] = char
    return data


def _eigenvector(proofs: Any, index: int, entries: Sequence[acb]) -> dict[str, Any]:
    return {
        "block": 1,
        "index": index,
        "labels": [list(p) for p in proofs.matrix.sector_labels],
        "entries": [complex_ball(v) for v in entries],
    }


def _mask(mask: dict[tuple[int, int], fmpq]) -> list[list[Any]]:
    return [[k[0], k[1], rational(w)] for k, w in sorted(mask.items())]


def _cones(cones: ConeProof) -> dict[str, Any]:
    """The cone test's data: difference schemes, closed nets, level-0 differences and cones, refinement trees."""
    data: dict[str, Any] = {
        "truth": cones.truth.value,
        "condition": cones.condition,
        "reason": cones.reason,
        "difference_schemes": [],
        "anchor": None if cones.anchor is None else list(cones.anchor),
        "normalisation": None if cones.factor is None else complex_ball(cones.factor),
        "nets": [],
        "differences": [],
        "trees": list(cones.trees),
    }
    for scheme in cones.schemes:
        data["difference_schemes"].append(
            {
                "direction": list(scheme.direction),
                "mask": None if scheme.mask is None else _mask(scheme.mask),
                "convex": scheme.convex,
                "contractions": [
                    {"direction": list(c.direction), "mask": _mask(c.mask), "steps": c.steps, "norm": rational(c.norm)}
                    for c in scheme.contractions
                    if c.mask is not None and c.norm is not None and c.contractive
                ],
            }
        )
    if cones.nets is not None:
        for e, shapes in cones.nets.items():
            data["nets"].append(
                {
                    "direction": list(e),
                    "shapes": [
                        {"corners": [list(p) for p in key], "bases": sorted(list(q) for q in bases)}
                        for key, bases in sorted(shapes.items())
                    ],
                }
            )
    for cone in cones.cones:
        low, high = cone.angles()
        data["differences"].append(
            {
                "direction": list(cone.direction),
                "bases": [list(q) for q in cone.bases],
                "values": [complex_ball(v) for v in cone.values],
                "cone": [real_ball(low), real_ball(high)],
            }
        )
    return data


def _witness(patch: int, witness: Any) -> dict[str, Any]:
    return {
        "patch": patch,
        "path": list(witness.path),
        "corner": witness.corner,
        "point": [str(witness.point[0]), str(witness.point[1])],
        "value": real_ball(witness.value),
    }


MAX_FILENAME = 120
"""Certificate file names stay within this many characters (file systems allow 255 bytes)."""


def certificate_filename(scheme: str, params: dict[str, str], valence: int) -> str:
    """'loop-n7.json', 'loop-alpha=1_2-n7.json' (one file per scheme, parameters and valence).

    When the readable name would exceed ``MAX_FILENAME`` characters (a 300-digit parameter), the parameters are
    replaced by the first 16 hex digits of the SHA-256 of their canonical JSON: 'loop-p3f9c...-n7.json'.
    """
    name = re.sub(r"[^0-9A-Za-z.+_-]", "_", scheme)
    parts = [name]
    for key in sorted(params):
        parts.append(f"{key}={re.sub(r'[^0-9A-Za-z.-]', '_', params[key])}")
    parts.append(f"n{valence}")
    readable = "-".join(parts) + ".json"
    if len(readable) <= MAX_FILENAME:
        return readable
    canonical = json.dumps(dict(sorted(params.items())), separators=(",", ":"))
    digest = hashlib.sha256(f"{scheme}\n{canonical}".encode()).hexdigest()[:16]
    return f"{name[:48]}-p{digest}-n{valence}.json"


def write_certificate(data: dict[str, Any], directory: Path) -> Path:
    """Write atomically (temporary file, then rename) and return the path."""
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / certificate_filename(data["scheme"]["name"], data["scheme"]["params"], data["valence"])
    temporary = path.with_suffix(".json.tmp")
    temporary.write_text(dumps(data))
    temporary.replace(path)
    return path


def bind_to_scheme(data: dict[str, Any]) -> tuple[bool | None, str]:
    """Whether the certificate's exact definition is rigsub's own for the scheme and parameters it names.

    The checker proves statements about the rules in the certificate; this
    ties those rules to a name. (None, note) for schemes rigsub does not ship
    (tuned or user-made): their rules are reported, not named.
    """
    from rigsub.kernel.errors import RigsubError
    from rigsub.schemes import SCHEMES, get_scheme

    scheme = data["scheme"]
    name, params, n = scheme["name"], dict(scheme.get("params") or {}), int(data["valence"])
    if name not in SCHEMES:
        return None, f"'{name}' is not a shipped scheme: the rules proved are those recorded in the certificate"
    try:
        chosen = get_scheme(name, params)
        definition = scheme_definition(chosen.rules(n), chosen.patch_layout)
    except (RigsubError, ValueError) as err:
        return False, f"the certificate names '{name}' with parameters rigsub does not accept: {err}"
    if definition_hash(definition) != scheme["sha256"]:
        return False, f"the recorded rules are not rigsub's '{chosen.label()}' at valence {n}"
    return True, f"the rules are rigsub's '{chosen.label()}' at valence {n}"
