"""Forgeries of issue 9 §1, each built here by editing a genuine certificate: the checker re-derives every claim
(whatever the verdict) and rejects each forgery with a reason that names the field it got wrong."""

from __future__ import annotations

import json
from types import SimpleNamespace
from typing import Any

import mpmath
import pytest
from flint import fmpq

from rigsub.analysis.blocks import BlockSpectra
from rigsub.analysis.exact_map import exact_jacobian_zero
from rigsub.certificate.definition import exact_value
from rigsub.check.eigen import Root
from rigsub.check.exact_zero import verify_exact_zero
from rigsub.check.neighbourhood import Neighbourhood
from rigsub.check.numbers import Num
from rigsub.check.ring import Outward
from rigsub.check.rotation import RotationBlocks
from rigsub.check.tuning import apply_tuning
from rigsub.kernel.codec import Reader, write
from rigsub.kernel.model import ExactZero
from rigsub.kernel.outcome import combine
from rigsub.kernel.truth import Truth
from rigsub.schemes import get_scheme
from rigsub.subdivision.fourier import fourier_block
from rigsub.subdivision.matrix import build_subdivision_matrix
from rigsub.subdivision.patches import derive_patch_basis
from rigsub.subdivision.symmetry.rotation import RotationSymmetry
from tests.conftest import in_interval
from tests.forging import (
    TUNED,
    Data,
    accepted,
    ball,
    ball_exact,
    claim_spectrum,
    complex_ball,
    definition_of,
    genuine,
    moved,
    refuted_by_spectrum,
    rejected,
    value_of,
)

C1_SCHEMES = [("loop", 5), ("loop", 7), ("loop-warren", 6), ("catmull-clark", 5), ("doo-sabin", 4), ("midpoint", 5)]
"""Schemes the checker certifies at these valences (each forged refutation below must fail)."""

DISC = complex_ball(0, 0, 4)
"""|z| < 4 (in the max norm): a disc holding every eigenvalue of every block."""


def copy_of(data: Data) -> Data:
    return json.loads(json.dumps(data))  # type: ignore[no-any-return]


def real(value: str, rad: str = "0") -> dict[str, Any]:
    return complex_ball(fmpq(value), 0, fmpq(rad))


# -- forged refutations of C1 schemes -------------------------------------------------------------------------------


@pytest.fixture(scope="module", params=C1_SCHEMES, ids=[f"{s}-{n}" for s, n in C1_SCHEMES])
def c1(request: pytest.FixtureRequest) -> Data:
    name, n = request.param
    data = genuine(name, n)
    accepted(data, "certified")
    return data


def block_size(data: Data, j: int) -> int:
    return sum(e["multiplicity"] for e in data["spectrum"]["blocks"][j]["eigenvalues"])


def test_one_disc_for_a_whole_block_with_a_forged_multiplicity(c1: Data) -> None:
    """Block 1 recorded as one Pellet disc |z| < 4 holding the whole block, the witness '0' named twice."""
    data = copy_of(c1)
    size = block_size(data, 1)
    data["spectrum"]["blocks"][1]["eigenvalues"] = [{"value": DISC, "multiplicity": size, "exact": None}]
    zero = {"block": 1, "value": real("0"), "exact": "0"}
    refuted_by_spectrum(data, "double", [zero, zero])
    distinct = len(c1["spectrum"]["blocks"][1]["eigenvalues"])
    rejected(data, f"spectrum.blocks[1].eigenvalues lists 1 distinct eigenvalues, block 1 has {distinct}")


def test_every_eigenvalue_of_a_block_recorded_as_the_same_wide_disc(c1: Data) -> None:
    """As many entries as the block has, each the wide disc: no entry isolates an eigenvalue, at any precision."""
    data = copy_of(c1)
    for entry in data["spectrum"]["blocks"][1]["eigenvalues"]:
        entry["value"], entry["exact"] = DISC, None
    zero = {"block": 1, "value": DISC, "exact": "0"}
    refuted_by_spectrum(data, "double", [zero, zero])
    rejected(data, "not decided", "spectrum.blocks[1].eigenvalues[0].value meets several eigenvalues of block 1")


def test_a_wide_disc_with_its_exact_value_claimed_elsewhere(c1: Data) -> None:
    """A disc holding lambda and another eigenvalue, with lambda's multiplicity given to it: counts do not add up."""
    data = copy_of(c1)
    entries = data["spectrum"]["blocks"][1]["eigenvalues"]
    top = max(range(len(entries)), key=lambda i: float(value_of(entries[i]["value"]["re"])[0]))
    entries[top]["multiplicity"] = 2
    lam = {"block": 1, "value": entries[top]["value"], "exact": entries[top]["exact"]}
    refuted_by_spectrum(data, "double", [lam])
    rejected(data, f"spectrum.blocks[1].eigenvalues[{top}].multiplicity is 2")


@pytest.mark.parametrize(
    ("condition", "witness"),
    [
        ("double", {"block": 1, "value": real("0"), "exact": "0"}),  # 0 is multiple in block 1, lambda is not
        ("double", {"block": 0, "value": real("1"), "exact": "1"}),
        ("dominant", {"block": 0, "value": real("1"), "exact": "1"}),
        ("gap", {"block": 0, "value": real("0"), "exact": "0"}),
        ("blocks", {"block": 2, "value": real("0"), "exact": "0"}),
        ("real", {"block": 1, "value": real("0"), "exact": "0"}),
        ("positive", {"block": 1, "value": real("0"), "exact": "0"}),
    ],
)
def test_a_refutation_claimed_with_a_genuine_spectrum(c1: Data, condition: str, witness: dict[str, Any]) -> None:
    """The spectrum as the producer recorded it, a refutation claimed beside it: the checker derives its own verdict."""
    data = refuted_by_spectrum(copy_of(c1), condition, [witness, witness])
    rejected(data, "spectrum.verdict is 'refuted', the re-derived spectrum is 'certified'")


def test_a_refutation_claimed_with_lambda_twice(c1: Data) -> None:
    lam = {"block": 1, "value": {"re": c1["spectrum"]["lambda"], "im": ball(0)}, "exact": None}
    data = refuted_by_spectrum(copy_of(c1), "double", [lam, dict(lam, block=c1["valence"] - 1)])
    rejected(data, "spectrum.verdict is 'refuted'")


def test_an_inconclusive_claim_cannot_hide_a_decided_spectrum(c1: Data) -> None:
    data = claim_spectrum(copy_of(c1), "inconclusive")
    rejected(data, "spectrum")


def test_a_genuine_refutation_checks_and_its_witnesses_are_proved() -> None:
    """midpoint n = 3: the producer's refutation checks; a witness moved off its eigenvalue does not."""
    data = genuine("midpoint", 3)
    accepted(data, "refuted")
    refutation = data["spectrum"]["refutation"]
    assert refutation["witnesses"]
    forged = copy_of(data)
    witness = forged["spectrum"]["refutation"]["witnesses"][-1]
    witness["value"]["re"] = moved(witness["value"]["re"], fmpq(1, 2**40), fmpq(1, 2**60))
    rejected(forged, "spectrum.refutation.witnesses[")
    forged = copy_of(data)
    forged["spectrum"]["refutation"]["witnesses"] = []
    rejected(forged, "spectrum.refutation records no witness")
    forged = copy_of(data)
    forged["spectrum"]["refutation"]["condition"] = "gap" if refutation["condition"] != "gap" else "blocks"
    rejected(forged, "spectrum.refutation.condition")


# -- forged curvature class ------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def divergent() -> Data:
    """Loop with alpha = 3/8 at n = 3: lambda = 1/4, mu = 1/8 > lambda^2 = 1/16, divergent, p* = 4."""
    data = genuine("loop", 3, alpha="3/8")
    accepted(data, "certified")
    spectrum = data["spectrum"]
    assert spectrum["curvature"] == "divergent"
    assert in_interval(mpmath.mpf(1) / 4, spectrum["lambda"])
    assert in_interval(mpmath.mpf(1) / 8, spectrum["mu"])
    p_star = 2 * mpmath.log(mpmath.mpf(1) / 4) / (2 * mpmath.log(mpmath.mpf(1) / 4) - mpmath.log(mpmath.mpf(1) / 8))
    assert abs(p_star - 4) < mpmath.mpf(10) ** -50 and in_interval(p_star, spectrum["p_star"])
    return data


def as_bounded(data: Data) -> Data:
    """The class claimed bounded (mu = lambda^2 = 1/16, no Jordan block, p* = inf)."""
    spectrum = data["spectrum"]
    spectrum.update(curvature="bounded", p_star="inf", mu=ball("1/16"), mu_defective=False)
    return data


def test_forged_bounded_class(divergent: Data) -> None:
    data = copy_of(divergent)
    data["spectrum"]["curvature"] = "bounded"
    rejected(data, "spectrum.curvature")
    data = copy_of(divergent)
    data["spectrum"]["p_star"] = "inf"
    rejected(data, "spectrum.p_star")
    rejected(as_bounded(copy_of(divergent)), "spectrum.mu")
    data = as_bounded(copy_of(divergent))
    data["spectrum"]["mu"] = ball("1/16", "1/16")  # a ball that holds mu = 1/8 as well as 1/16
    rejected(data, "spectrum.curvature")
    data["spectrum"]["curvature"] = "flat"
    rejected(data, "spectrum.curvature")


def test_forged_class_with_merged_clusters(divergent: Data) -> None:
    """Blocks 0 and 1 recorded as single wide clusters: every root is the checker's own, none is skipped."""
    data = as_bounded(copy_of(divergent))
    for j in (0, 1):
        size = block_size(data, j)
        data["spectrum"]["blocks"][j]["eigenvalues"] = [{"value": DISC, "multiplicity": size, "exact": None}]
    rejected(data, "spectrum.blocks[0].eigenvalues lists 1 distinct eigenvalues")
    data = as_bounded(copy_of(divergent))
    for j in (0, 1):
        for entry in data["spectrum"]["blocks"][j]["eigenvalues"]:
            entry["value"], entry["exact"] = complex_ball("1/16", 0, "1/8"), None  # holds 0, 1/16, 1/8, 1/4
    rejected(data, "spectrum.blocks[0].eigenvalues[0].value meets several eigenvalues of block 0")
    data = as_bounded(copy_of(divergent))
    for j in (0, 1):
        for entry in data["spectrum"]["blocks"][j]["eigenvalues"]:
            if entry["exact"] == "1/8":
                entry["value"], entry["exact"] = real("1/16"), "1/16"  # mu's eigenvalue renamed lambda^2
    rejected(data, "spectrum.blocks[0].eigenvalues[")


# -- recorded fields the checker derives itself ----------------------------------------------------------------------


def test_mu_blocks_are_derived_not_read_off_a_wide_mu() -> None:
    """Loop n = 7: mu is attained in blocks 2 and 5 only; a mu widened to +-1/4 is a true enclosure, but it does not
    make every block attain mu."""
    base = genuine("loop", 7)
    assert base["spectrum"]["mu_blocks"] == [2, 5]
    data = copy_of(base)
    mid, _ = value_of(data["spectrum"]["mu"])
    data["spectrum"]["mu"] = ball_exact(mid, fmpq(1, 4))
    accepted(data, "certified")
    data["spectrum"]["mu_blocks"] = list(range(7))
    rejected(data, "spectrum.mu_blocks", "[2, 5]")
    data["spectrum"]["mu_blocks"] = [2]
    rejected(data, "spectrum.mu_blocks")


@pytest.mark.parametrize(("n", "defective"), [(4, False), (5, True)])
def test_mu_defective_is_derived_where_mu_is_attained_by_a_multiple_eigenvalue(n: int, defective: bool) -> None:
    """Doo-Sabin with lambda = 9/10: mu = 1/4 is attained in block 2 by an eigenvalue of multiplicity 2, without a
    Jordan block at n = 4 and with one at n = 5 (exact ranks)."""
    data = genuine("doo-sabin", n, **{"lambda": "9/10"})
    accepted(data, "certified")
    block2 = {e["exact"]: e["multiplicity"] for e in data["spectrum"]["blocks"][2]["eigenvalues"]}
    assert block2["1/4"] == 2
    scheme = get_scheme("doo-sabin", {"lambda": fmpq(9, 10)})
    block = fourier_block(build_subdivision_matrix(scheme.rules(n)), 2)
    geometric = block.size - block.shifted(fmpq(1, 4)).rank()
    assert (geometric < 2) is defective
    assert data["spectrum"]["mu_defective"] is defective
    for forged in (not defective, None):
        data["spectrum"]["mu_defective"] = forged
        rejected(data, f"spectrum.mu_defective is {forged}")


def test_subdominance_and_lambda_blocks_are_derived(c1: Data) -> None:
    data = copy_of(c1)
    data["spectrum"]["subdominance"] = "weak"
    rejected(data, "spectrum.subdominance")
    data = copy_of(c1)
    data["spectrum"]["lambda_blocks"] = [1]
    rejected(data, "spectrum.lambda_blocks")
    data = copy_of(c1)
    data["spectrum"]["lambda"] = None
    rejected(data, "lambda")


# -- an exact zero of the Jacobian must be lambda's ----------------------------------------------------------------


@pytest.fixture(scope="module")
def near_lambda() -> Data:
    """Loop n = 6 tuned: the eigenvalue 1/16 of block 1 becomes 1/2 - 2^-60, next to lambda = 1/2. The map of its
    eigenvector (the untuned 1/16-eigenvector) has a Jacobian that vanishes exactly at (6, 0)."""
    data = genuine("loop-1/16-to-1/2-2^-60", 6)
    accepted(data, "certified")
    return data


NEAR = fmpq(1, 2) - fmpq(1, 2**60)


def exact_zero_near_lambda() -> dict[str, Any]:
    """The forger's exact zero: the exact eigenvector of 1/2 - 2^-60 (producer algebra) and a corner where its map's
    Jacobian vanishes exactly."""
    scheme = TUNED["loop-1/16-to-1/2-2^-60"]
    rules = scheme.rules(6)
    matrix = build_subdivision_matrix(rules)
    basis = derive_patch_basis(rules, scheme.patch_layout)
    other = SimpleNamespace(exact=lambda: SimpleNamespace(exact=NEAR))  # stands for the producer's Eigenvalue
    zero = exact_jacobian_zero(matrix, BlockSpectra(RotationSymmetry(matrix), {}, {}), other, basis)  # type: ignore[arg-type]
    assert zero is not None and zero.eigenvalue == NEAR
    record = ExactZero(
        zero.patch,
        (int(zero.point[0]), int(zero.point[1])),
        zero.index,
        exact_value(zero.eigenvalue),
        tuple(exact_value(v) for v in zero.eigenvector),
    )
    return json.loads(json.dumps(write(record)))  # type: ignore[no-any-return]


def test_the_forged_exact_zero_is_genuine_but_for_its_eigenvalue(near_lambda: Data) -> None:
    """Control: with 1/2 - 2^-60 in place of lambda, the recorded zero verifies (the eigen-equations hold exactly and
    the Jacobian vanishes): the only thing wrong in the forgeries below is the eigenvalue."""
    zero = Reader().read(ExactZero, exact_zero_near_lambda(), "characteristic_map.exact_zero")
    definition = definition_of(near_lambda)
    space = Neighbourhood(definition)
    order = space.sector_order()
    rows = apply_tuning(space.rows(), 6, order, definition.tuning)
    block1 = RotationBlocks(rows, 6, order).exact(1)
    value = Num.rational(NEAR)
    other = Root(value.ball(), 1, value)
    labels = [tuple(p) for p in near_lambda["eigenvector"]["labels"]]
    cells = [tuple(tuple(p) for p in cell) for cell in near_lambda["scheme"]["definition"]["patches"]["ring_cells"]]
    note = verify_exact_zero(zero, space, block1, other, labels, order, cells, Outward(space))  # type: ignore[arg-type]
    assert "vanishes exactly" in note


def test_an_exact_zero_of_an_eigenvalue_near_lambda_is_rejected(near_lambda: Data) -> None:
    zero = exact_zero_near_lambda()
    data = copy_of(near_lambda)
    data["characteristic_map"]["exact_zero"] = zero
    rejected(data, "characteristic_map.exact_zero.eigenvalue is not lambda")
    # the regularity proof relabelled 'unknown' (its all-'+' trees are allowed then), the verdict made inconclusive
    data["characteristic_map"]["regularity"]["truth"] = "unknown"
    data["claim"]["verdict"] = "inconclusive"
    data["claim"]["checks"]["regularity"] = {"verdict": "refuted", "methods": ["exact-jacobian"], "reason": "-"}
    data["claim"]["checks"]["injectivity"] = {"verdict": "not-applicable", "methods": [], "reason": "-"}
    rejected(data, "characteristic_map.exact_zero.eigenvalue is not lambda")
    data["characteristic_map"]["exact_zero"]["eigenvalue"] = "1/2"  # the value lambda, its vector not lambda's
    rejected(data, "characteristic_map.exact_zero.eigenvector does not satisfy the exact eigen-equations")


def test_proved_claims_that_contradict_each_other_are_named() -> None:
    """The shared rule (rigsub.kernel.outcome) names every contradiction between proved truths."""
    cases = [
        (Truth.TRUE, None, None, None, True),  # one strict sign, and an exact zero
        (Truth.FALSE, Truth.TRUE, None, None, False),  # a sign change, and Cor. 4.3
        (None, None, None, Truth.TRUE, True),  # the cone test, and an exact zero
        (Truth.TRUE, Truth.TRUE, Truth.FALSE, None, False),  # Cor. 4.3, and a winding number other than 1
        (Truth.TRUE, None, Truth.FALSE, Truth.TRUE, False),
    ]
    for case in cases:
        assert combine(*case).contradiction is not None, case
    assert combine(Truth.TRUE, Truth.TRUE, Truth.TRUE, Truth.TRUE, False).contradiction is None


@pytest.fixture(scope="module")
def folding() -> Data:
    data = genuine("doo-sabin", 3, "all", **{"lambda": "9/10"})
    accepted(data, "refuted")
    return data


def test_claims_that_contradict_the_proofs_are_rejected(c1: Data) -> None:
    data = copy_of(c1)
    data["claim"]["checks"]["regularity"]["verdict"] = "refuted"
    rejected(data, "claim.checks.regularity")
    data = copy_of(c1)
    data["claim"]["checks"]["injectivity"] = {"verdict": "refuted", "methods": ["zorin-index"], "reason": "-"}
    rejected(data, "claim.checks.injectivity")


def test_claims_that_contradict_a_refutation_are_rejected(folding: Data) -> None:
    data = copy_of(folding)
    data["claim"]["verdict"] = "certified"
    rejected(data, "claim.verdict is 'certified'")
    data = copy_of(folding)
    data["claim"]["routes"]["winding"] = "certified"
    rejected(data, "claim.routes")
    data = copy_of(folding)
    data["characteristic_map"]["cor_4_3"]["truth"] = "true"  # Cor. 4.3 beside a sign change of the Jacobian
    rejected(data, "characteristic_map.cor_4_3")


# -- enclosures must contain the value -----------------------------------------------------------------------------


def test_lambda_shifted_off_its_value_with_a_tiny_radius() -> None:
    data = genuine("loop", 5)
    spectrum = data["spectrum"]
    mid, _ = value_of(spectrum["lambda"])
    spectrum["lambda"] = ball_exact(mid + fmpq(1, 2**83), fmpq(3, 10**48))  # 2^-83 ~ 1e-25
    rejected(data, "spectrum.lambda does not contain")
    spectrum["lambda"] = ball_exact(mid + fmpq(1, 2**83), fmpq(0))  # an exact point that is not lambda
    rejected(data, "spectrum.lambda records an exact value that is not the eigenvalue")
    spectrum["lambda"] = ball_exact(mid, fmpq(0))  # lambda is irrational at n = 5: no dyadic point is lambda
    rejected(data, "spectrum.lambda records an exact value that is not the eigenvalue")


def test_an_exact_eigenvalue_shifted_by_1e_20() -> None:
    """Loop alpha = 3/8, n = 3: block 0 holds 1/16 exactly; its recorded ball moved by 2^-66 ~ 1e-20."""
    data = genuine("loop", 3, alpha="3/8")
    entries = data["spectrum"]["blocks"][0]["eigenvalues"]
    i = next(k for k, e in enumerate(entries) if e["exact"] == "1/16")
    for radius in (fmpq(0), fmpq(1, 2**100)):
        data["spectrum"]["blocks"][0]["eigenvalues"][i]["value"]["re"] = ball_exact(
            fmpq(1, 16) + fmpq(1, 2**66), radius
        )
        rejected(data, f"spectrum.blocks[0].eigenvalues[{i}].value")
    data["spectrum"]["blocks"][0]["eigenvalues"][i]["value"]["re"] = ball("1/16")
    data["spectrum"]["blocks"][0]["eigenvalues"][i]["exact"] = "1/17"
    rejected(data, f"spectrum.blocks[0].eigenvalues[{i}]")


def tiny_shift(json_ball: dict[str, str]) -> dict[str, str]:
    """Moved by 2^-80 of its size with a radius 2^-40 of the move: a ball near the value that misses it."""
    mid, _ = value_of(json_ball)
    step = (abs(mid) if mid != 0 else fmpq(1)) * fmpq(1, 2**80)
    return ball_exact(mid + step, step * fmpq(1, 2**40))


@pytest.fixture(scope="module")
def every_proof() -> Data:
    data = genuine("catmull-clark", 5, "all")
    accepted(data, "certified")
    return data


@pytest.mark.parametrize(
    ("path", "field"),
    [
        (("eigenvector", "entries", 4, "re"), "eigenvector.entries[4]"),
        (("characteristic_map", "patches", 2, "bezier", 7, "im"), "characteristic_map.patches[2].bezier[7]"),
        (("characteristic_map", "normalisation", "re"), "characteristic_map.normalisation"),
        (("cones", "differences", 1, "cone", 0), "cones.differences[1].cone[0]"),
        (("cones", "differences", 0, "cone", 1), "cones.differences[0].cone[1]"),
        (("cones", "differences", 0, "values", 3, "re"), "cones.differences[0].values[3]"),
        (("characteristic_map", "winding", "winding"), "characteristic_map.winding.winding"),
        (("spectrum", "mu"), "spectrum.mu"),
        (("spectrum", "p_star"), "spectrum.p_star"),
        (("spectrum", "lambda"), "spectrum.lambda"),
    ],
)
def test_every_recorded_ball_must_contain_its_value(every_proof: Data, path: tuple[Any, ...], field: str) -> None:
    data = copy_of(every_proof)
    holder: Any = data
    for key in path[:-1]:
        holder = holder[key]
    holder[path[-1]] = tiny_shift(holder[path[-1]])
    rejected(data, field)


def test_p_star_shifted_off_4(divergent: Data) -> None:
    data = copy_of(divergent)
    data["spectrum"]["p_star"] = ball_exact(fmpq(4) + fmpq(1, 2**66), fmpq(1, 2**100))
    rejected(data, "spectrum.p_star does not contain")
    data["spectrum"]["p_star"] = ball_exact(fmpq(4), fmpq(1, 2**100))
    accepted(data, "certified")


def test_a_winding_number_other_than_one(every_proof: Data) -> None:
    data = copy_of(every_proof)
    data["characteristic_map"]["winding"]["winding"] = ball("-1", "1/1000")
    rejected(data, "characteristic_map.winding.winding")
    data["characteristic_map"]["winding"]["winding"] = ball("1", "2")  # holds 1: a true, wide enclosure
    accepted(data, "certified")


# -- the regular pieces are the characteristic map only where the rules are regular -----------------------------


RING_RULE = """
name = "ring-loop"
lattice = "triangle"
refinement = "primal"

[regular]
vertex = { center = "5/8", edge = "1/16" }
edge = { endpoint = "3/8", wing = "1/8" }

[extraordinary.vertex]
center = "3/8 + (3/8 + cos(2*pi/n)/4)**2"
edge = "(1 - (3/8 + (3/8 + cos(2*pi/n)/4)**2))/n"

[[extraordinary.rows]]
point = "2, 0"
weights = { "center" = "1/12", "1, 0" = { "j=0" = "1/2", "j=1" = "1/12", "j=-1" = "1/12", default = "0" }, \
"1, 1" = { "j=0" = "1/12", "j=-1" = "1/12", default = "0" }, "2, 0" = { "j=0" = "1/12", default = "0" } }
"""
"""Loop with a vertex rule (1/2, 1/12 instead of 5/8, 1/16) stated at the vertex points of the ring-1 vertices."""


def ring_rule_forgery(monkeypatch: pytest.MonkeyPatch, tmp_path: Any) -> Data:
    """The certificate an unguarded producer writes for RING_RULE at n = 5: its spectrum and eigenvector are those of
    the stated rules, but Omega is refined by the stated rule, not the box spline's, so its Bézier data on Omega are
    the regular pieces of the eigenvector's net, not this scheme's characteristic map. (rigsub's producer moves the
    ring out to 4 Omega; the forger keeps Omega.)"""
    import rigsub.analysis.certify as producer
    import rigsub.certificate.definition as writer
    from rigsub import certify, load_scheme

    path = tmp_path / "ring-loop.toml"
    path.write_text(RING_RULE)
    scheme = load_scheme(str(path))
    honest = certify(scheme, 5).certificate
    assert honest is not None and len(honest["scheme"]["definition"]["patches"]["ring_cells"]) > 3  # not Omega
    monkeypatch.setattr(producer, "ring_scale", lambda *_: 0)
    monkeypatch.setattr(writer, "ring_scale", lambda *_: 0)
    result = certify(scheme, 5)
    assert result.verdict == "certified" and result.certificate is not None
    data = result.certificate
    assert [row["point"] for row in data["scheme"]["definition"]["extraordinary"]] == ["centre", [12, 0]]
    assert data["characteristic_map"] is not None
    return data


def test_stated_rows_away_from_the_extraordinary_element_void_the_regular_map(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Any
) -> None:
    data = ring_rule_forgery(monkeypatch, tmp_path)
    rejected(data, "is not beyond the stated rows", "not the characteristic map")
    data["scheme"]["name"] = "loop"  # named after a shipped scheme, its rules are not that scheme's
    rejected(data, "is not beyond the stated rows")
