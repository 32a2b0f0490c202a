"""Boundary certificates (rigsub.kernel.boundary_model) and ``rigsub certify`` for boundary schemes, end to end.

References: the exact weights of BGZ Prop. 5.1 / Fig. 5 evaluated with mpmath, the exact eigenvalue 1/2 of the
dominant pair (BGZ §5.1), and the verdicts of the analysis the certificate records; negative controls (an exact
tie, a Jordan block, a claimed concave corner without tension) must never be recorded as certified.
"""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path
from typing import Any

import mpmath
import pytest
from flint import acb, arb, fmpq

from rigsub.analysis.boundary.certify import analyse_rules
from rigsub.certificate.boundary import build_boundary_certificate
from rigsub.cli import main
from rigsub.kernel.boundary_model import (
    BOUNDARY_SCHEMA,
    BoundaryCertificate,
    dumps,
    is_boundary_certificate,
    read_boundary_certificate,
)
from rigsub.kernel.errors import SchemaError
from rigsub.kernel.vocabulary import BoundaryCondition, BoundaryStep, BoundaryType, PairKind, Part, Verdict
from rigsub.schemes.boundary import boundary_scheme


def _certificate(kind: str, k: int, params: dict[str, str] | None = None) -> BoundaryCertificate:
    scheme = boundary_scheme(kind, params)
    return build_boundary_certificate(analyse_rules(scheme.boundary_rules(k)), scheme)


def _value(exact: Any) -> mpmath.mpf:
    """An ExactValue at zeta_N = exp(2 pi i/N), real part, by mpmath (independent of the library's balls)."""
    zeta = mpmath.exp(2j * mpmath.pi / exact.order)
    total = sum(mpmath.mpf(int(c.p)) / int(c.q) * zeta**e for e, c in enumerate(exact.coeffs))
    return mpmath.re(total)


@pytest.fixture(scope="module")
def smooth() -> BoundaryCertificate:
    return _certificate("loop-boundary", 4)


def test_prop_5_1_certificate_records_the_exact_rules_and_pair(smooth: BoundaryCertificate) -> None:
    mpmath.mp.dps = 50
    definition = smooth.scheme.definition
    assert definition.faces == 4 and definition.theta is None and definition.claim is BoundaryType.SMOOTH
    gamma = _value(definition.weights["gamma"])
    assert abs(gamma - (mpmath.mpf(1) / 2 - mpmath.cos(mpmath.pi / 4) / 4)) < mpmath.mpf(10) ** -45
    assert [definition.weights[n].coeffs for n in ("alpha", "beta", "delta")] == [
        (fmpq(1, 8),),
        (fmpq(1, 2),),
        (fmpq(1, 8),),
    ]
    assert smooth.claim.verdict is Verdict.CERTIFIED and smooth.claim.outcome is BoundaryType.SMOOTH
    pair = smooth.spectrum.pair
    assert pair is not None and pair.kind is PairKind.EQUAL
    assert {pair.a.part, pair.c.part} == {Part.SYMMETRIC, Part.ANTISYMMETRIC}
    assert pair.a.exact is not None and pair.a.exact.coeffs == (fmpq(1, 2),)
    assert pair.bound < pair.c.value
    assert sum(p.size for p in smooth.spectrum.parts) == 3 * 4 + 3
    for step in BoundaryStep:
        assert smooth.claim.checks[step.value] == "certified", step
    cmap = smooth.characteristic_map
    assert cmap is not None and cmap.regularity is not None and cmap.injectivity is not None
    assert len(cmap.regularity.trees) == len(cmap.patches)
    assert cmap.injectivity.point is not None and cmap.injectivity.separations


def test_boundary_certificate_round_trips_through_the_strict_reader(smooth: BoundaryCertificate) -> None:
    text = dumps(smooth.to_json())
    data = json.loads(text)
    assert is_boundary_certificate(data) and data["schema"] == BOUNDARY_SCHEMA
    back = read_boundary_certificate(text)
    assert back.scheme == smooth.scheme and back.claim == smooth.claim
    assert back.scheme.definition.sha256() == smooth.scheme.sha256
    assert len(back.characteristic_map.patches) == len(smooth.characteristic_map.patches)  # type: ignore[union-attr]


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        (("schema_version",), 2, "version"),
        (("faces",), 5, "faces"),
        (("scheme", "definition", "radius"), 3, "radius"),
        (("scheme", "definition", "faces"), 0, "faces"),
        (("scheme", "definition", "claim"), "flat", "claim"),
        (("claim", "refuted_by"), "nowhere", "refuted_by"),
        (("spectrum", "pair", "kind"), "triple", "kind"),
        (("characteristic_map", "tangents", "signs"), [2, 0], "signs"),
        (("spectrum", "parts"), [], "parts"),
    ],
)
def test_malformed_fields_are_rejected(
    smooth: BoundaryCertificate, path: tuple[str, ...], value: Any, message: str
) -> None:
    data = json.loads(dumps(smooth.to_json()))
    target = data
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    with pytest.raises(SchemaError, match=message):
        read_boundary_certificate(data)


def test_an_unknown_field_is_rejected(smooth: BoundaryCertificate) -> None:
    data = json.loads(dumps(smooth.to_json()))
    data["spectrum"]["proved_elsewhere"] = True
    with pytest.raises(SchemaError):
        read_boundary_certificate(data)


def test_exact_tie_refutation_records_its_witnesses() -> None:
    # unmodified concave corner rule (no tension): lambda_a = 5/8 then beta = 1/2 in both parts (exact tie)
    cert = _certificate("loop-corner", 3, {"theta": "3/2"})
    assert cert.claim.verdict is Verdict.REFUTED and cert.claim.refuted_by is BoundaryStep.SPECTRUM
    refutation = cert.spectrum.refutation
    assert refutation is not None and refutation.condition is BoundaryCondition.TIE
    halves = [w for w in refutation.witnesses if w.exact is not None and w.exact.coeffs == (fmpq(1, 2),)]
    assert {w.part for w in halves} == {Part.SYMMETRIC, Part.ANTISYMMETRIC}
    assert cert.characteristic_map is None


def test_beta_jordan_block_is_inconclusive_with_its_witness() -> None:
    # gamma = 1/2 at k = 4 makes beta = 1/2 a Jordan block of the antisymmetric part: never certified
    cert = _certificate("loop-boundary", 4, {"gamma": "1/2"})
    assert cert.claim.verdict is not Verdict.CERTIFIED
    refutation = cert.spectrum.refutation
    assert refutation is not None and refutation.condition is BoundaryCondition.JORDAN
    (witness,) = refutation.witnesses
    assert witness.defective is True and witness.multiplicity == 2 and witness.part is Part.ANTISYMMETRIC
    assert acb(witness.value).overlaps(acb(0.5))


def test_concave_corner_with_tension_certified_and_its_angle_recorded() -> None:
    cert = _certificate("loop-corner", 3, {"theta": "3/2", "s": "1/2"})
    assert cert.claim.verdict is Verdict.CERTIFIED and cert.claim.outcome is BoundaryType.CONCAVE
    definition = cert.scheme.definition
    assert (
        definition.claim is BoundaryType.CONCAVE
        and definition.tension == Fraction(1, 2)
        and definition.theta == Fraction(3, 2)
    )
    assert cert.characteristic_map is not None and cert.characteristic_map.tangents is not None
    assert cert.characteristic_map.tangents.outcome is BoundaryType.CONCAVE


def test_catmull_clark_definition_records_the_affine_weights() -> None:
    cert = _certificate("catmull-clark-boundary", 3)
    definition = cert.scheme.definition
    mpmath.mp.dps = 50
    gamma = mpmath.mpf(3) / 8 - mpmath.cos(mpmath.pi / 3) / 4
    eps1 = 1 - gamma - 2 * mpmath.mpf(1) / 16 - 2 * mpmath.mpf(1) / 16
    assert abs(_value(definition.derived["eps1"]) - eps1) < mpmath.mpf(10) ** -45
    assert abs(_value(definition.derived["eps2"]) - (1 - mpmath.mpf(1) / 4 - 2 * mpmath.mpf(1) / 4)) < 1e-45
    assert cert.claim.verdict is Verdict.CERTIFIED


def test_cli_certify_boundary_table_json_files_and_exit_codes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "certs"
    assert main(["certify", "loop-boundary", "--valence", "1..3", "--out", str(out), "--json"]) == 0
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [(r["faces"], r["verdict"], r["outcome"]) for r in lines] == [(k, "certified", "smooth") for k in (1, 2, 3)]
    files = sorted(p.name for p in out.iterdir())
    assert files == ["loop-boundary-k1.json", "loop-boundary-k2.json", "loop-boundary-k3.json"]
    read = read_boundary_certificate((out / files[1]).read_text())
    assert read.faces == 2 and read.claim.verdict is Verdict.CERTIFIED
    # refuted (exact tie) -> 1; Jordan block -> inconclusive -> 3; bad k -> usage error 2
    assert main(["certify", "loop-corner", "--valence", "3", "-p", "theta=3/2", "--no-certificates"]) == 1
    assert main(["certify", "loop-boundary", "--valence", "4", "-p", "gamma=1/2", "--no-certificates"]) == 3
    assert main(["certify", "loop-boundary", "--valence", "1001", "--no-certificates"]) == 2
    text = capsys.readouterr()
    assert "1..1000" in text.err and "Traceback" not in text.err


def test_cli_plot_draws_the_boundary_map(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    image = tmp_path / "corner.png"
    assert main(["plot", "loop-corner", "--valence", "3", "-p", "theta=3/2", "-p", "s=1/2", "--out", str(image)]) == 0
    assert image.stat().st_size > 10_000 and "concave" in capsys.readouterr().out
    # no map to draw for an exact tie: a one-line error, exit 2
    assert main(["plot", "loop-corner", "--valence", "3", "-p", "theta=3/2", "--out", str(image)]) == 2
    assert "no characteristic map" in capsys.readouterr().err


def test_sweep_task_of_a_boundary_scheme_stores_its_certificate() -> None:
    import zlib

    from rigsub.sweep.tasks import run_task, task_for

    outcome = run_task(task_for(boundary_scheme("loop-boundary"), 2, 128, None, 6, "auto"))
    assert outcome["verdict"] == "certified" and outcome["traceback"] is None
    assert json.loads(outcome["lambda_"])["mid"].startswith("0.5")
    cert = read_boundary_certificate(zlib.decompress(outcome["certificate"]).decode())
    assert cert.faces == 2 and cert.claim.verdict is Verdict.CERTIFIED
    refuted = run_task(task_for(boundary_scheme("loop-corner", {"theta": "3/2"}), 3, 128, None, 6, "auto"))
    assert refuted["verdict"] == "refuted" and refuted["lambda_"] is None


def test_binding_ties_a_boundary_certificate_to_rigsubs_rules(smooth: BoundaryCertificate) -> None:
    from dataclasses import replace

    from rigsub.certificate.binding import bind_boundary

    assert bind_boundary(smooth).bound is True
    # the same recorded rules under other parameters (Hoppe's beta) or another k are not rigsub's
    other = replace(smooth, scheme=replace(smooth.scheme, params={"beta": "5/8"}))
    assert bind_boundary(other).bound is False
    moved = replace(smooth, faces=5)
    assert bind_boundary(moved).bound is False
    unknown = replace(smooth, scheme=replace(smooth.scheme, name="loop"))
    assert bind_boundary(unknown).bound is False


def test_sweep_row_columns_are_recomputed_from_the_boundary_certificate(smooth: BoundaryCertificate) -> None:
    from rigsub.sweep.columns import boundary_certificate_columns

    columns = boundary_certificate_columns(read_boundary_certificate(dumps(smooth.to_json())))
    assert columns["verdict"] == "certified" and columns["mu"] is None and columns["curvature"] is None
    assert mpmath.mpf(json.loads(columns["lambda_"])["mid"]) == mpmath.mpf(1) / 2


@pytest.mark.parametrize(
    ("kind", "k", "params"), [("loop-boundary", 2, {}), ("loop-corner", 4, {"theta": "3/2", "s": "1/2"})]
)
def test_r0_squared_is_below_phi_squared_at_every_cell_corner(kind: str, k: int, params: dict[str, str]) -> None:
    # the corner coefficients of a Bézier piece are Phi's values there: a lower bound of f_a^2 + f_c^2 on the ring
    # must not exceed any of them (a union of per-piece bounds of |f| once did: found by the boundary checker)
    cert = _certificate(kind, k, params)
    cmap = cert.characteristic_map
    assert cmap is not None and cmap.injectivity is not None and cmap.injectivity.r0_squared is not None
    r0_squared = cmap.injectivity.r0_squared
    assert r0_squared > 0
    # corners: tri_indices(4) positions of (4,0,0), (0,4,0), (0,0,4); bicubic row-major (0,0), (0,3), (3,0), (3,3)
    corners = (0, 10, 14) if cert.scheme.definition.lattice == "triangle" else (0, 3, 12, 15)
    slack = arb(2) ** -100
    for patch in cmap.patches:
        for i in corners:
            value = patch.f_a[i] * patch.f_a[i] + patch.f_c[i] * patch.f_c[i]
            assert (r0_squared - value).upper() <= slack
    radii = cmap.injectivity.radii
    assert radii is not None and radii[0].overlaps(r0_squared.sqrt())


def test_tension_needs_alpha_zero(capsys: pytest.CaptureFixture[str]) -> None:
    # BGZ (5.2) is the corner construction (alpha = 0): a tension on another rule is refused with one line
    assert (
        main(["certify", "loop-corner", "--valence", "3", "-p", "alpha=1/8", "-p", "s=1/2", "--no-certificates"]) == 2
    )
    assert "alpha = 0" in capsys.readouterr().err
