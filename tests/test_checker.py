"""The independent checker: untampered certificates pass, every kind of tampering is rejected with its reason."""

from __future__ import annotations

import copy
import json
from typing import Any

import pytest
from flint import fmpq

from rigsub import certify
from rigsub.api import check
from rigsub.certificate import definition_hash
from rigsub.check import check_certificate
from rigsub.kernel.schema import dumps
from rigsub.schemes import get_scheme
from rigsub.schemes.tuned import ReplaceEigenvalue, SwapRoots, Tuned


@pytest.fixture(scope="module")
def loop5() -> dict[str, Any]:
    return certify("loop", 5).certificate  # type: ignore[return-value]


@pytest.fixture(scope="module")
def cc7() -> dict[str, Any]:
    return certify("catmull-clark", 7).certificate  # type: ignore[return-value]


def failed(data: dict[str, Any] | str, fragment: str) -> None:
    report = check_certificate(data)
    assert not report.ok
    assert any(fragment in r for r in report.reasons), report.reasons


def shift_ball(ball: dict[str, str], relative: str) -> dict[str, str]:
    """Move a dyadic midpoint by a relative amount (or to 2^-10 if it is 0)."""
    man, exp = (int(v) for v in ball["mid"].split("*2^"))
    if man == 0:
        return {"mid": "1*2^-10", "rad": ball["rad"]}
    scaled = man * 2**64
    moved = scaled + int(fmpq(relative) * scaled)
    return {"mid": f"{moved}*2^{exp - 64}", "rad": ball["rad"]}


def test_untampered_certificates_of_every_scheme_pass() -> None:
    cases = [
        certify("loop", 4),
        certify("loop-warren", 9),
        certify("catmull-clark", 3),
        certify("midpoint", 3),
        certify("midpoint", 6),
        certify("doo-sabin", 5),
        certify("doo-sabin", 3, **{"lambda": "9/10"}),
        certify(Tuned(get_scheme("catmull-clark"), [SwapRoots(1, (1, 0))]), 5),
        certify(Tuned(get_scheme("loop"), [ReplaceEigenvalue(1, fmpq(1, 8), fmpq(1, 10))]), 6),
    ]
    for r in cases:
        report = check(r.certificate)
        assert report.ok, (r.scheme, r.valence, report.reasons)
        assert report.verdict == r.verdict


def test_changed_eigenvalue(loop5: dict[str, Any]) -> None:
    data = copy.deepcopy(loop5)
    simple = next(e for e in data["spectrum"]["blocks"][2]["eigenvalues"] if e["multiplicity"] == 1)
    simple["value"]["re"] = shift_ball(simple["value"]["re"], "1/1000")
    failed(data, "not verified there")


def test_changed_lambda(loop5: dict[str, Any]) -> None:
    data = copy.deepcopy(loop5)
    data["spectrum"]["lambda"] = shift_ball(data["spectrum"]["lambda"], "1/100000")
    failed(data, "lambda")


def test_changed_eigenvector_entry(cc7: dict[str, Any]) -> None:
    data = copy.deepcopy(cc7)
    entry = data["eigenvector"]["entries"][3]
    entry["re"] = shift_ball(entry["re"], "1/10")
    failed(data, "eigenvector")


def test_changed_bezier_coefficient(cc7: dict[str, Any]) -> None:
    data = copy.deepcopy(cc7)
    coefficient = data["characteristic_map"]["patches"][1]["bezier"][5]
    coefficient["re"] = shift_ball(coefficient["re"], "1/1000")
    failed(data, "Bézier coefficients of patch 1")


def test_changed_scheme_weight(loop5: dict[str, Any]) -> None:
    data = copy.deepcopy(loop5)
    data["scheme"]["definition"]["steps"][0]["edge"]["wing"] = "1/9"
    failed(data, "SHA-256")
    data["scheme"]["sha256"] = definition_hash(data["scheme"]["definition"])
    failed(data, "does not sum to 1")
    data = copy.deepcopy(loop5)
    step = data["scheme"]["definition"]["steps"][0]
    step["edge"] = {"endpoint": "5/16", "wing": "3/16"}  # affine and symmetric, but another scheme
    data["scheme"]["sha256"] = definition_hash(data["scheme"]["definition"])
    report = check_certificate(data)
    assert not report.ok, "a certificate for another scheme must not verify"


def test_dropped_patch(cc7: dict[str, Any]) -> None:
    data = copy.deepcopy(cc7)
    del data["characteristic_map"]["patches"][2]
    failed(data, "patches recorded")


def test_unproved_leaf_and_missing_winding_piece(loop5: dict[str, Any]) -> None:
    data = copy.deepcopy(loop5)
    data["characteristic_map"]["regularity"]["trees"][0] = "?"
    data["characteristic_map"]["cor_4_3"]["truth"] = "unknown"
    failed(data, "not proved")
    data = copy.deepcopy(loop5)
    data["characteristic_map"]["cor_4_3"]["truth"] = "unknown"
    data["characteristic_map"]["winding"]["pieces"].pop()
    failed(data, "do not cover")


def test_claimed_verdict_is_never_trusted(loop5: dict[str, Any]) -> None:
    data = copy.deepcopy(loop5)
    data["claim"]["verdict"] = "refuted"
    failed(data, "not re-derivable")
    midpoint = certify("midpoint", 3).certificate
    assert midpoint is not None
    data = copy.deepcopy(midpoint)
    data["claim"]["verdict"] = "certified"
    data["claim"]["checks"]["spectrum"]["verdict"] = "certified"
    failed(data, "lambda")


def test_schema_version_truncation_and_garbage(loop5: dict[str, Any]) -> None:
    data = copy.deepcopy(loop5)
    data["schema_version"] = 99
    failed(data, "unsupported schema version 99")
    text = dumps(loop5)
    failed(text[: len(text) // 2], "not JSON")
    failed("this is not a certificate", "not JSON")
    failed(json.dumps({"schema": "something else"}), "not a rigsub certificate")
    data = copy.deepcopy(loop5)
    del data["spectrum"]["blocks"]
    failed(data, "missing field blocks")


# -- forgeries found by review: each must be rejected with its reason ---------------------------------------------


def test_forged_tie_with_lambda_itself_is_rejected() -> None:
    # lambda trivially appears in block n-1 (and again as itself): not a second occurrence
    data = copy.deepcopy(certify("loop", 6).certificate)
    assert data is not None
    data["claim"]["verdict"] = "refuted"
    data["claim"]["checks"]["spectrum"]["verdict"] = "refuted"
    data["spectrum"]["exact_witness"] = [{"block": 1, "value": "1/2"}, {"block": 5, "value": "1/2"}]
    failed(data, "block 5, not one of")
    data["spectrum"]["exact_witness"] = [{"block": 1, "value": "1/2"}, {"block": 1, "value": "1/2"}]
    failed(data, "without a second occurrence")


def test_ring_cells_must_be_the_segment_domain(loop5: dict[str, Any]) -> None:
    data = copy.deepcopy(loop5)
    cells = data["scheme"]["definition"]["patches"]["ring_cells"]
    del cells[2]
    data["characteristic_map"]["patches"].pop(2)
    data["scheme"]["sha256"] = definition_hash(data["scheme"]["definition"])
    failed(data, "segment domain Omega")


def test_sign_witness_outside_its_patch_is_rejected() -> None:
    r = certify("doo-sabin", 3, **{"lambda": "9/10"})
    data = copy.deepcopy(r.certificate)
    assert data is not None and check(data).ok
    data["characteristic_map"]["regularity"]["witnesses"][0]["point"] = ["30", "1"]
    failed(data, "does not lie in patch")


def test_curvature_claims_are_re_derived() -> None:
    data = copy.deepcopy(certify("loop", 7).certificate)
    assert data is not None and data["spectrum"]["curvature"] == "divergent"
    data["spectrum"]["curvature"] = "flat"
    data["spectrum"]["p_star"] = "inf"
    failed(data, "curvature class is divergent")
    data = copy.deepcopy(certify("loop", 7).certificate)
    data["spectrum"]["mu_blocks"] = [3, 4]  # type: ignore[index]
    failed(data, "not the recorded")
    data = copy.deepcopy(certify("loop", 7).certificate)
    data["spectrum"]["p_star"]["mid"] = "1*2^1"  # type: ignore[index]
    failed(data, "p*")
    bounded = copy.deepcopy(certify("catmull-clark", 4).certificate)
    assert bounded is not None and bounded["spectrum"]["curvature"] == "bounded"
    assert check(bounded).ok
    bounded["spectrum"]["curvature"] = "divergent"
    failed(bounded, "curvature class is bounded")
    bounded["spectrum"]["curvature"] = "bounded"
    bounded["spectrum"]["mu_witness"] = []
    failed(bounded, "no exact witness")


def test_unknown_verdict_strings_are_rejected(loop5: dict[str, Any]) -> None:
    data = copy.deepcopy(loop5)
    data["claim"]["verdict"] = "Certified"
    failed(data, "unknown verdict 'Certified'")


def test_tuned_lambda_cannot_be_certified_through_its_map() -> None:
    # lambda = 7/10 is the value tuning put into block 1: its map is not the scheme's characteristic map
    tuned = Tuned(get_scheme("loop"), [ReplaceEigenvalue(1, fmpq(1, 8), fmpq(7, 10))])
    honest = certify(tuned, 6)
    assert honest.verdict == "inconclusive"
    forged = copy.deepcopy(certify("loop", 6).certificate)
    assert forged is not None
    forged["scheme"]["definition"]["tuning"] = [{"block": 1, "target": ["-1/2", "1"], "image": ["1/2"]}]
    forged["scheme"]["sha256"] = definition_hash(forged["scheme"]["definition"])
    failed(forged, "put into block 1 by tuning")


def test_certificate_bound_to_its_scheme_name(loop5: dict[str, Any]) -> None:
    report = check(loop5)
    assert report.ok and any("rigsub's 'loop' at valence 5" in v for v in report.verified)
    data = copy.deepcopy(certify("loop-warren", 5).certificate)
    assert data is not None
    data["scheme"]["name"] = "loop"
    report = check(data)
    assert check_certificate(data).ok and not report.ok
    assert "not rigsub's 'loop'" in report.reasons[0]


# -- the cone test's data ---------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def midpoint5() -> dict[str, Any]:
    return certify("midpoint", 5).certificate  # type: ignore[return-value]


def test_cone_certificate_passes_and_needs_its_cones(midpoint5: dict[str, Any]) -> None:
    report = check(midpoint5)
    assert report.ok and report.verdict == "certified"
    assert any("cone test re-proved" in v for v in report.verified)
    assert midpoint5["characteristic_map"] is None
    data = copy.deepcopy(midpoint5)
    data["cones"]["truth"] = "unknown"
    failed(data, "not both re-derived")


def test_altered_difference_scheme_is_rejected(midpoint5: dict[str, Any]) -> None:
    data = copy.deepcopy(midpoint5)
    mask = data["cones"]["difference_schemes"][0]["mask"]
    mask[0][2] = "1/17"
    failed(data, "does not factor the regular mask")
    data = copy.deepcopy(midpoint5)
    data["cones"]["difference_schemes"][0]["contractions"][0]["steps"] = 0
    failed(data, "not contractive")
    data = copy.deepcopy(midpoint5)
    data["cones"]["difference_schemes"][1]["contractions"] = data["cones"]["difference_schemes"][1]["contractions"][:1]
    failed(data, "two independent directions")


def test_altered_nets_are_rejected(midpoint5: dict[str, Any]) -> None:
    data = copy.deepcopy(midpoint5)
    shape = data["cones"]["nets"][0]["shapes"][0]
    shape["bases"] = shape["bases"][1:]
    failed(data, "net of shape")
    data = copy.deepcopy(midpoint5)
    data["cones"]["nets"].pop()
    failed(data, "both axis directions")


def test_altered_differences_and_cones_are_rejected(midpoint5: dict[str, Any]) -> None:
    data = copy.deepcopy(midpoint5)
    value = data["cones"]["differences"][0]["values"][2]
    value["im"] = shift_ball(value["im"], "1/10")
    failed(data, "∇(1, 0)-difference at")
    data = copy.deepcopy(midpoint5)
    data["cones"]["differences"][1]["cone"][0] = {"mid": "0*2^0", "rad": "1*2^-40"}
    failed(data, "recorded cone")
    data = copy.deepcopy(midpoint5)
    data["cones"]["differences"][0]["bases"].pop()
    data["cones"]["differences"][0]["values"].pop()
    failed(data, "not those of the segment net")
    data = copy.deepcopy(midpoint5)
    data["cones"]["trees"][1] = "?"
    failed(data, "not proved")
    data = copy.deepcopy(midpoint5)
    data["cones"]["normalisation"]["re"] = shift_ball(data["cones"]["normalisation"]["re"], "1/10")
    failed(data, "cone normalisation")


def test_forged_refutation_with_an_undecided_spectrum_is_rejected(loop5: dict[str, Any]) -> None:
    data = copy.deepcopy(loop5)
    data["claim"]["verdict"] = "refuted"
    data["claim"]["checks"]["spectrum"]["verdict"] = "inconclusive"
    failed(data, "refuted verdict with an undecided spectrum")
    data["claim"]["checks"]["spectrum"]["verdict"] = "whatever"
    failed(data, "unknown spectral verdict")


def test_malformed_sections_fail_the_check_without_a_traceback(loop5: dict[str, Any]) -> None:
    data = copy.deepcopy(loop5)
    data["cones"] = []
    data["characteristic_map"]["cor_4_3"]["truth"] = "unknown"
    data["characteristic_map"]["winding"]["truth"] = "unknown"
    report = check_certificate(data)
    assert not report.ok and report.reasons[0].startswith("malformed certificate")
    data = copy.deepcopy(loop5)
    deep: Any = "+"
    for _ in range(1500):
        deep = [deep, "+", "+", "+"]
    data["characteristic_map"]["regularity"]["trees"][0] = deep
    report = check_certificate(data)
    assert not report.ok


# -- recorded fields that are false must be rejected, even when the verdict does not depend on them ---------------


@pytest.fixture(scope="module")
def cc5_all() -> dict[str, Any]:
    return certify("catmull-clark", 5, method="all").certificate  # type: ignore[return-value]


@pytest.fixture(scope="module")
def cc5_cones() -> dict[str, Any]:
    return certify("catmull-clark", 5, method="cones").certificate  # type: ignore[return-value]


@pytest.fixture(scope="module")
def loop5_all() -> dict[str, Any]:
    return certify("loop", 5, method="all").certificate  # type: ignore[return-value]


@pytest.fixture(scope="module")
def ds5_all() -> dict[str, Any]:
    return certify("doo-sabin", 5, method="all").certificate  # type: ignore[return-value]


@pytest.fixture(scope="module")
def loop3_all() -> dict[str, Any]:
    """Certified by the Jacobian and the winding number; Cor. 4.3 and the cone test stay undecided."""
    return certify("loop", 3, method="all").certificate  # type: ignore[return-value]


@pytest.fixture(scope="module")
def folding() -> dict[str, Any]:
    """Refuted: the Jacobian changes sign (two witnesses); Cor. 4.3 fails, the winding number is 1."""
    return certify("doo-sabin", 3, method="all", **{"lambda": "9/10"}).certificate  # type: ignore[return-value]


def all_three(cc5_all: dict[str, Any], loop5_all: dict[str, Any], ds5_all: dict[str, Any]) -> list[dict[str, Any]]:
    for data in (cc5_all, loop5_all, ds5_all):
        assert check(data).ok
    return [cc5_all, loop5_all, ds5_all]


def test_recorded_winding_number_is_compared(
    cc5_all: dict[str, Any], loop5_all: dict[str, Any], ds5_all: dict[str, Any]
) -> None:
    for base in all_three(cc5_all, loop5_all, ds5_all):
        data = copy.deepcopy(base)
        data["characteristic_map"]["winding"]["winding"]["mid"] = "1*2^1"  # a winding number 2
        failed(data, "characteristic_map.winding.winding records 2")
        data = copy.deepcopy(base)
        data["characteristic_map"]["winding"]["truth"] = "false"
        failed(data, "characteristic_map.winding.truth is 'false'")
        data = copy.deepcopy(base)
        data["characteristic_map"]["winding"]["winding"] = None
        failed(data, "characteristic_map.winding.winding is not recorded")


def test_a_certified_certificate_carries_no_refutation_witness(
    cc5_all: dict[str, Any], loop5_all: dict[str, Any], ds5_all: dict[str, Any], folding: dict[str, Any]
) -> None:
    witnesses = folding["characteristic_map"]["regularity"]["witnesses"]
    for base in all_three(cc5_all, loop5_all, ds5_all):
        data = copy.deepcopy(base)
        data["characteristic_map"]["regularity"]["witnesses"] = copy.deepcopy(witnesses)
        failed(data, "characteristic_map.regularity.witnesses")
        data = copy.deepcopy(base)
        data["spectrum"]["exact_witness"] = [{"block": 1, "value": "1/2"}]
        failed(data, "spectrum.exact_witness")
        data = copy.deepcopy(base)
        data["characteristic_map"]["exact_zero"] = {
            "patch": 0,
            "point": [6, 0],
            "index": 0,
            "lambda": "1/2",
            "eigenvector": ["1"] * len(base["eigenvector"]["labels"]),
        }
        failed(data, "exact eigenvector")


def test_sign_change_witnesses_are_re_derived_field_by_field(folding: dict[str, Any]) -> None:
    assert check(folding).ok and folding["claim"]["verdict"] == "refuted"
    data = copy.deepcopy(folding)
    data["characteristic_map"]["regularity"]["witnesses"][1]["corner"] = 2
    failed(data, "witnesses[1].point is not corner 2")
    data = copy.deepcopy(folding)
    data["characteristic_map"]["regularity"]["witnesses"][0]["value"]["mid"] = "5*2^-1"
    failed(data, "witnesses[0].value is not the Jacobian's value")
    data = copy.deepcopy(folding)
    data["characteristic_map"]["regularity"]["witnesses"].reverse()
    failed(data, "sign change of the Jacobian does not verify")
    data = copy.deepcopy(folding)
    data["characteristic_map"]["regularity"]["trees"] = ["+"]
    failed(data, "patch 0: the sign at leaf [] does not verify")
    data = copy.deepcopy(folding)
    data["characteristic_map"]["cor_4_3"]["trees"][0][0] = "+"
    failed(data, "does not verify")


def test_eigenvector_block_and_index_are_re_derived(
    cc5_all: dict[str, Any], loop5_all: dict[str, Any], ds5_all: dict[str, Any]
) -> None:
    for base in all_three(cc5_all, loop5_all, ds5_all):
        data = copy.deepcopy(base)
        data["eigenvector"]["block"] = 2
        failed(data, "eigenvector.block is 2")
        data = copy.deepcopy(base)
        data["eigenvector"]["index"] = len(base["eigenvector"]["labels"])
        failed(data, "eigenvector.index must be an integer in 0..")
        data = copy.deepcopy(base)
        data["eigenvector"]["index"] = True
        failed(data, "eigenvector.index must be an integer")
        data = copy.deepcopy(base)
        data["eigenvector"]["entries"].pop()
        failed(data, "eigenvector.entries holds")


def test_recorded_flags_of_the_difference_schemes_are_re_derived(
    cc5_all: dict[str, Any], loop5_all: dict[str, Any], ds5_all: dict[str, Any], cc5_cones: dict[str, Any]
) -> None:
    for base in [*all_three(cc5_all, loop5_all, ds5_all), cc5_cones]:
        data = copy.deepcopy(base)
        data["cones"]["difference_schemes"][0]["convex"] = False
        failed(data, "cones.difference_schemes[0].convex is false")
        data = copy.deepcopy(base)
        data["cones"]["difference_schemes"][1]["contractions"][0]["norm"] = "1/3"
        failed(data, "cones.difference_schemes[1].contractions[0].norm")
        data = copy.deepcopy(base)
        data["cones"]["condition"] = "(4)"
        failed(data, "cones.condition")


def test_cone_bounds_are_the_smallest_and_largest_argument(
    cc5_all: dict[str, Any], loop5_all: dict[str, Any], ds5_all: dict[str, Any], cc5_cones: dict[str, Any]
) -> None:
    for base in [*all_three(cc5_all, loop5_all, ds5_all), cc5_cones]:
        for k in (0, 1):
            data = copy.deepcopy(base)
            cone = data["cones"]["differences"][k]["cone"]
            cone.reverse()
            failed(data, f"cones.differences[{k}].cone[0] is not their smallest argument")
            data = copy.deepcopy(base)
            data["cones"]["differences"][k]["cone"][1] = data["cones"]["differences"][k]["cone"][0]
            failed(data, f"cones.differences[{k}].cone[1] is not their largest argument")


def test_depth_is_validated_and_consistent_with_the_trees(cc5_all: dict[str, Any], loop3_all: dict[str, Any]) -> None:
    for value in (-1, 6.0, "6", True, None):
        data = copy.deepcopy(cc5_all)
        data["depth"] = value
        failed(data, "depth must be an integer")
    # loop n = 3: undecided leaves of Cor. 4.3 and of the cone test stand on the recorded depth 6
    assert check(loop3_all).ok and loop3_all["depth"] == 6
    for value in (5, 7):
        data = copy.deepcopy(loop3_all)
        data["depth"] = value
        failed(data, "the recorded depth")
    data = copy.deepcopy(cc5_all)
    data["depth"] = 0
    data["characteristic_map"]["regularity"]["trees"][0] = ["+", "+", "+", "+"]
    failed(data, "split below the recorded depth 0")


def test_reasons_name_the_field_not_the_internals(cc5_all: dict[str, Any]) -> None:
    data = copy.deepcopy(cc5_all)
    data["cones"]["differences"][0]["values"].pop()
    failed(data, "cones.differences[0].values holds")
    data = copy.deepcopy(cc5_all)
    data["characteristic_map"]["regularity"]["trees"].pop()
    failed(data, "missing field characteristic_map.regularity.trees[2]")
    data = copy.deepcopy(cc5_all)
    data["characteristic_map"]["cor_4_3"]["trees"][0].pop()
    failed(data, "missing field characteristic_map.cor_4_3.trees[0][1]")
    data = copy.deepcopy(cc5_all)
    data["cones"]["trees"].pop()
    failed(data, "missing field cones.trees[2]")
    data = copy.deepcopy(cc5_all)
    data["schema_version"] = "2"
    failed(data, "schema_version must be the integer 2, got '2'")
    for reasons in (check(data).reasons, check_certificate(data).reasons):
        assert not any("zip()" in r or "missing field 2" in r for r in reasons)
    data = copy.deepcopy(cc5_all)
    data["characteristic_map"]["refutation"] = {"truth": "true"}
    failed(data, "unexpected field characteristic_map.refutation")
    data = copy.deepcopy(cc5_all)
    del data["cones"]["nets"]
    failed(data, "missing field nets in cones")
    data = copy.deepcopy(cc5_all)
    data["valence"] = "5"
    failed(data, "valence must be an integer")


def test_recorded_method_claims_are_those_of_the_verified_proofs(
    cc5_all: dict[str, Any], cc5_cones: dict[str, Any], loop3_all: dict[str, Any]
) -> None:
    data = copy.deepcopy(cc5_cones)
    data["claim"]["checks"]["regularity"]["method"] = "bezier-jacobian"
    failed(data, "claim.checks.regularity records 'certified' by 'bezier-jacobian'")
    data = copy.deepcopy(cc5_all)
    data["claim"]["checks"]["injectivity"]["method"] = "zorin-index"
    failed(data, "claim.checks.injectivity")
    data = copy.deepcopy(loop3_all)  # Cor. 4.3 is undecided at n = 3: it is no method of this certificate
    data["claim"]["checks"]["regularity"]["method"] = "bezier-jacobian + cor-4.3"
    failed(data, "claim.checks.regularity")
    data = copy.deepcopy(cc5_all)
    data["claim"]["checks"]["spectrum"]["method"] = "guessed"
    failed(data, "claim.checks.spectrum.method")
    data = copy.deepcopy(cc5_all)
    data["spectrum"]["verdict"] = "refuted"
    failed(data, "spectrum.verdict is 'refuted'")


def test_recorded_spectral_details_are_re_derived(ds5_all: dict[str, Any]) -> None:
    # doo-sabin n = 5: mu = lambda^2 exactly, with a Jordan block (divergent; exact witness)
    assert ds5_all["spectrum"]["mu_defective"] is True and check(ds5_all).ok
    data = copy.deepcopy(ds5_all)
    data["spectrum"]["mu_defective"] = False
    failed(data, "spectrum.mu_defective is False")
    data = copy.deepcopy(ds5_all)
    data["spectrum"]["mu_witness"][1]["block"] = 3  # block n - 2 holds the conjugate, not the recorded value
    failed(data, "spectrum.mu_witness[1] names block 3")
    data = copy.deepcopy(ds5_all)
    data["spectrum"]["mu_blocks"] = [2]  # the conjugate block 3 attains mu as well
    failed(data, "not the recorded [2]")
    flat = copy.deepcopy(certify("catmull-clark", 3).certificate)
    assert flat is not None and flat["spectrum"]["curvature"] == "flat" and flat["spectrum"]["mu_defective"] is False
    flat["spectrum"]["mu_defective"] = True
    failed(flat, "spectrum.mu_defective is True")
    flat["spectrum"]["mu_defective"] = False
    flat["spectrum"]["mu_witness"] = [{"block": 1, "value": "1/2"}]
    failed(flat, "spectrum.mu_witness")


def test_a_refuted_spectrum_records_nothing_of_a_certified_one(cc5_all: dict[str, Any]) -> None:
    midpoint = certify("midpoint", 3).certificate
    assert midpoint is not None and check(midpoint).ok and midpoint["claim"]["verdict"] == "refuted"
    data = copy.deepcopy(midpoint)
    data["spectrum"]["mu"] = data["spectrum"]["lambda"]
    failed(data, "spectrum.mu records")
    data = copy.deepcopy(midpoint)
    data["spectrum"]["curvature"] = "flat"
    failed(data, "spectrum.curvature records 'flat'")
    data = copy.deepcopy(midpoint)
    data["eigenvector"] = copy.deepcopy(cc5_all["eigenvector"])
    failed(data, "eigenvector is recorded, but the spectrum is refuted")
    data = copy.deepcopy(midpoint)
    data["spectrum"]["lambda"] = {"mid": "3*2^-3", "rad": "1*2^-60"}
    failed(data, "spectrum.lambda is not an eigenvalue of block 1")
    data = copy.deepcopy(midpoint)
    data["claim"]["checks"]["regularity"]["verdict"] = "certified"
    failed(data, "claim.checks.regularity")


def test_the_data_of_undecided_proofs_is_re_derived(loop3_all: dict[str, Any]) -> None:
    # an inconclusive certificate (Cor. 4.3 undecided at loop n = 3) is checked as thoroughly as a certified one
    data = copy.deepcopy(certify("loop", 3, method="bezier").certificate)
    assert data is not None and data["claim"]["verdict"] == "inconclusive" and check(data).ok
    entry = data["eigenvector"]["entries"][3]
    entry["re"] = shift_ball(entry["re"], "1/10")
    failed(data, "eigenvector")
    # undecided Cor. 4.3 and cone test of a certified certificate: their leaves are re-derived
    data = copy.deepcopy(loop3_all)
    assert data["characteristic_map"]["cor_4_3"]["truth"] == "unknown"
    data["characteristic_map"]["cor_4_3"]["trees"][0][1] = "+"
    failed(data, "the sign at leaf [] does not verify")
    data = copy.deepcopy(loop3_all)
    data["characteristic_map"]["cor_4_3"]["trees"][0][1] = "-"
    failed(data, "characteristic_map.cor_4_3.trees[0][1]: the leaf at [] is '-'")
    data = copy.deepcopy(loop3_all)
    assert data["cones"]["truth"] == "unknown" and data["cones"]["condition"] == "(5)"
    data["cones"]["condition"] = "(4)"
    failed(data, "cones.condition is '(4)'")
    data = copy.deepcopy(loop3_all)
    data["cones"]["trees"][2] = "+"
    failed(data, "the cone conditions do not verify on cone tree leaf root")
    data = copy.deepcopy(loop3_all)
    data["cones"]["trees"][2] = "-"
    failed(data, "cones.trees[2]: cone tree leaf root is '-' above the recorded depth")


def test_verdicts_of_undecided_proofs_are_checked(cc5_all: dict[str, Any]) -> None:
    data = copy.deepcopy(cc5_all)
    data["characteristic_map"]["cor_4_3"]["truth"] = "false"
    failed(data, "characteristic_map.cor_4_3.truth is 'false'")
    data = copy.deepcopy(cc5_all)
    data["characteristic_map"]["regularity"]["truth"] = "maybe"
    failed(data, "characteristic_map.regularity.truth must be one of")
    data = copy.deepcopy(cc5_all)
    data["cones"]["truth"] = "false"
    failed(data, "cones.truth must be one of 'true', 'unknown'")


def test_untampered_certificates_of_every_scheme_and_method_pass() -> None:
    for name in ("loop", "loop-warren", "catmull-clark", "doo-sabin", "midpoint"):
        for n in (3, 4, 5, 6):
            for method in ("auto", "all", "bezier", "winding", "cones"):
                r = certify(name, n, method=method)
                if r.certificate is None:
                    continue
                report = check(r.certificate)
                assert report.ok, (name, n, method, report.reasons)
                assert report.verdict == r.verdict
