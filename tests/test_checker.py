"""The independent checker: untampered certificates pass, every kind of tampering is rejected with a reason that
names the field (certificate schema 3)."""

from __future__ import annotations

import json
from typing import Any

import pytest

from rigsub.api import check
from rigsub.check import check_certificate
from rigsub.kernel.model import dumps
from tests.forging import (
    TUNED,
    Data,
    accepted,
    ball,
    claim_spectrum,
    genuine,
    producer_verdict,
    refuted_by_spectrum,
    rehash,
    rejected,
    shifted,
)


@pytest.fixture(scope="module")
def loop5() -> Data:
    return genuine("loop", 5)


@pytest.fixture(scope="module")
def cc7() -> Data:
    return genuine("catmull-clark", 7)


def fresh(data: Data) -> Data:
    return json.loads(json.dumps(data))  # type: ignore[no-any-return]


@pytest.mark.parametrize(
    ("name", "n", "params"),
    [
        ("loop", 4, {}),
        ("loop-warren", 9, {}),
        ("catmull-clark", 3, {}),
        ("midpoint", 3, {}),
        ("midpoint", 6, {}),
        ("doo-sabin", 5, {}),
        ("doo-sabin", 3, {"lambda": "9/10"}),
        ("catmull-clark-swap", 5, {}),
        ("loop-1/8-to-1/10", 6, {}),
    ],
)
def test_untampered_certificates_pass_and_bind(name: str, n: int, params: dict[str, str]) -> None:
    data = genuine(name, n, **params)
    report = check(data)
    assert report.ok, (name, n, report.reasons)
    assert report.verdict == producer_verdict(name, n, **params)
    assert report.bound is (None if name in TUNED else True)  # a tuned scheme is not a shipped one


def test_changed_eigenvalue(loop5: Data) -> None:
    data = fresh(loop5)
    entries = data["spectrum"]["blocks"][2]["eigenvalues"]
    i = next(k for k, e in enumerate(entries) if e["multiplicity"] == 1 and e["exact"] is None)
    entries[i]["value"]["re"] = shifted(entries[i]["value"]["re"], "1/1000")
    rejected(data, f"spectrum.blocks[2].eigenvalues[{i}].value")


def test_changed_lambda(loop5: Data) -> None:
    data = fresh(loop5)
    data["spectrum"]["lambda"] = shifted(data["spectrum"]["lambda"], "1/100000")
    rejected(data, "spectrum.lambda")


def test_changed_eigenvector_entry(cc7: Data) -> None:
    data = fresh(cc7)
    entry = data["eigenvector"]["entries"][3]
    entry["re"] = shifted(entry["re"], "1/10")
    rejected(data, "eigenvector.entries[3]")


def test_changed_bezier_coefficient(cc7: Data) -> None:
    data = fresh(cc7)
    coefficient = data["characteristic_map"]["patches"][1]["bezier"][5]
    coefficient["re"] = shifted(coefficient["re"], "1/1000")
    rejected(data, "characteristic_map.patches[1].bezier[5]")


def test_changed_scheme_weight(loop5: Data) -> None:
    data = fresh(loop5)
    data["scheme"]["definition"]["regular"]["edge"]["wing"] = "1/9"
    rejected(data, "scheme.sha256")
    rejected(rehash(data), "does not sum to 1")
    data = fresh(loop5)
    data["scheme"]["definition"]["regular"]["edge"] = {"endpoint": "5/16", "wing": "3/16"}  # affine, symmetric
    rejected(rehash(data))  # a certificate of another scheme
    data = fresh(loop5)
    data["scheme"]["definition"]["extraordinary"][0]["row"][0]["weight"] = "1/2"
    rejected(rehash(data), "does not sum to 1")


def test_dropped_patch(cc7: Data) -> None:
    data = fresh(cc7)
    del data["characteristic_map"]["patches"][2]
    rejected(data, "patches recorded")


def test_unproved_leaf_and_missing_winding_piece(loop5: Data) -> None:
    data = fresh(loop5)
    data["characteristic_map"]["regularity"]["trees"][0] = "?"
    rejected(data, "not proved")
    # every recorded proof is re-derived, also when another one decides the verdict (here Cor. 4.3)
    data = fresh(loop5)
    assert data["characteristic_map"]["cor_4_3"]["truth"] == "true"
    data["characteristic_map"]["winding"]["pieces"].pop()
    rejected(data, "do not cover boundary edge")
    data["characteristic_map"]["cor_4_3"]["truth"] = "unknown"
    rejected(data, "do not cover boundary edge")


def test_claimed_verdict_is_never_trusted(loop5: Data) -> None:
    data = fresh(loop5)
    data["claim"]["verdict"] = "refuted"
    rejected(data, "claim.verdict is 'refuted'")
    data["claim"]["verdict"] = "inconclusive"
    rejected(data, "claim.verdict is 'inconclusive'")
    midpoint = genuine("midpoint", 3)
    assert midpoint["claim"]["verdict"] == "refuted"
    rejected(claim_spectrum(midpoint, "certified"), "spectrum.verdict is 'certified'")


def test_schema_version_truncation_and_garbage(loop5: Data) -> None:
    data = fresh(loop5)
    data["schema_version"] = 99
    rejected(data, "unsupported schema version 99")
    data["schema_version"] = 2
    rejected(data, "unsupported schema version 2")
    text = dumps(loop5)
    rejected(text[: len(text) // 2], "not JSON")
    rejected("this is not a certificate", "not JSON")
    rejected(json.dumps({"schema": "something else"}), "not a rigsub certificate")
    rejected(text.replace('"precision":', '"precision":NaN,"x":', 1), "NaN")
    data = fresh(loop5)
    del data["spectrum"]["blocks"]
    rejected(data, "missing field spectrum.blocks")


def test_forged_tie_with_lambda_itself_is_rejected() -> None:
    """lambda appears in blocks 1 and n-1 of every scheme: naming it twice does not make it double."""
    data = genuine("loop", 6)
    lam = {"re": data["spectrum"]["lambda"], "im": ball(0)}
    for witnesses in (
        [{"block": 1, "value": lam, "exact": "1/2"}, {"block": 5, "value": lam, "exact": "1/2"}],
        [{"block": 1, "value": lam, "exact": "1/2"}, {"block": 1, "value": lam, "exact": "1/2"}],
    ):
        forged = refuted_by_spectrum(fresh(data), "double", witnesses)
        rejected(forged, "spectrum.verdict is 'refuted', the re-derived spectrum is 'certified'")


def test_ring_cells_must_be_the_segment_domain(loop5: Data) -> None:
    data = fresh(loop5)
    del data["scheme"]["definition"]["patches"]["ring_cells"][2]
    data["characteristic_map"]["patches"].pop(2)
    rejected(rehash(data), "segment domain Omega")


def test_sign_witness_outside_its_patch_is_rejected() -> None:
    data = genuine("doo-sabin", 3, **{"lambda": "9/10"})
    accepted(data, "refuted")
    data["characteristic_map"]["regularity"]["witnesses"][0]["point"] = ["30", "1"]
    rejected(data, "characteristic_map.regularity.witnesses[0]", "does not lie in patch")


def test_curvature_claims_are_re_derived() -> None:
    base = genuine("loop", 7)
    assert base["spectrum"]["curvature"] == "divergent"
    data = fresh(base)
    data["spectrum"]["curvature"] = "flat"
    data["spectrum"]["p_star"] = "inf"
    rejected(data, "curvature class is divergent", "spectrum.curvature")
    data = fresh(base)
    data["spectrum"]["mu_blocks"] = [3, 4]
    rejected(data, "spectrum.mu_blocks")
    data = fresh(base)
    data["spectrum"]["p_star"]["mid"] = "1*2^1"
    rejected(data, "spectrum.p_star")
    bounded = genuine("catmull-clark", 4)
    assert bounded["spectrum"]["curvature"] == "bounded"
    accepted(bounded)
    data = fresh(bounded)
    data["spectrum"]["curvature"] = "divergent"
    rejected(data, "curvature class is bounded")


def test_mu_is_derived_by_the_checker_not_read_from_a_witness() -> None:
    """Schema 2 recorded the eigenvalue attaining mu (mu_witness); schema 3 records mu only as a ball that must hold
    the checker's own mu, and an exact point must be |mu's eigenvalue| exactly."""
    bounded = genuine("catmull-clark", 4)  # mu = lambda^2 = 1/4 exactly (bounded class)
    data = fresh(bounded)
    data["spectrum"]["mu"] = ball("1/4")  # the exact point 1/4
    accepted(data, "certified")
    data["spectrum"]["mu"] = ball("1/4", "1/2")  # any ball that holds mu is true
    accepted(data, "certified")
    data["spectrum"]["mu"] = ball("1/4", 0, 1000) | {"mid": "1*2^-2", "rad": "1*2^-1000"}
    accepted(data, "certified")
    data["spectrum"]["mu"] = {"mid": "2305843009213693953*2^-63", "rad": "0*2^0"}  # 1/4 + 2^-63
    rejected(data, "spectrum.mu")
    data["spectrum"]["mu"] = {"mid": "1*2^-1", "rad": "1*2^-3"}
    rejected(data, "spectrum.mu")


def test_unknown_verdict_strings_are_rejected(loop5: Data) -> None:
    data = fresh(loop5)
    data["claim"]["verdict"] = "Certified"
    rejected(data, "claim.verdict must be one of", "got Certified")


def test_tuned_lambda_cannot_be_certified_through_its_map() -> None:
    # lambda = 7/10 is the value tuning put into block 1: its map is not the scheme's characteristic map
    assert producer_verdict("loop-1/8-to-7/10", 6) == "inconclusive"
    accepted(genuine("loop-1/8-to-7/10", 6), "inconclusive")
    forged = genuine("loop", 6)
    forged["scheme"]["definition"]["tuning"] = [{"block": 1, "target": ["-1/2", "1"], "image": ["1/2"]}]
    rejected(rehash(forged), "scheme.definition.tuning[0]", "put into block 1 by tuning")


def test_certificate_bound_to_its_scheme_name(loop5: Data) -> None:
    report = check(loop5)
    assert report.ok and report.bound is True and "rigsub's 'loop' at valence 5" in str(report.binding)
    data = genuine("loop-warren", 5)
    data["scheme"]["name"] = "loop"
    report = check(data)
    assert check_certificate(data).ok and not report.ok and report.bound is False
    assert "not rigsub's 'loop'" in report.reasons[0]


# -- the cone test's data ---------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def midpoint5() -> Data:
    return genuine("midpoint", 5)


def test_cone_certificate_passes_and_needs_its_cones(midpoint5: Data) -> None:
    report = accepted(midpoint5, "certified")
    assert any("cone test re-proved" in v for v in report.verified)
    assert midpoint5["characteristic_map"] is None
    data = fresh(midpoint5)
    data["cones"]["truth"] = "unknown"
    rejected(data, "cones.condition")
    data = fresh(midpoint5)
    data["cones"] = None
    rejected(data, "without characteristic-map or cone data")


def test_altered_difference_scheme_is_rejected(midpoint5: Data) -> None:
    data = fresh(midpoint5)
    data["cones"]["difference_schemes"][0]["mask"][0]["weight"] = "1/17"
    rejected(data, "does not factor the regular mask")
    data = fresh(midpoint5)
    data["cones"]["difference_schemes"][0]["contractions"][0]["steps"] = 0
    rejected(data, "cones.difference_schemes[0].contractions[0].steps must be an integer in 1..6")
    data = fresh(midpoint5)
    contraction = data["cones"]["difference_schemes"][0]["contractions"][0]
    contraction["steps"] = contraction["steps"] + 1
    rejected(data, "cones.difference_schemes[0].contractions[0].norm")
    data = fresh(midpoint5)
    data["cones"]["difference_schemes"][1]["contractions"] = data["cones"]["difference_schemes"][1]["contractions"][:1]
    rejected(data, "two independent directions")


def test_altered_nets_are_rejected(midpoint5: Data) -> None:
    data = fresh(midpoint5)
    shape = data["cones"]["nets"][0]["shapes"][0]
    shape["bases"] = shape["bases"][1:]
    rejected(data, "net of shape")
    data = fresh(midpoint5)
    data["cones"]["nets"].pop()
    rejected(data, "both axis directions")


def test_altered_differences_and_cones_are_rejected(midpoint5: Data) -> None:
    data = fresh(midpoint5)
    value = data["cones"]["differences"][0]["values"][2]
    value["im"] = shifted(value["im"], "1/10")
    rejected(data, "cones.differences[0].values[2]")
    data = fresh(midpoint5)
    data["cones"]["differences"][1]["cone"][0] = {"mid": "0*2^0", "rad": "1*2^-40"}
    rejected(data, "cones.differences[1].cone[0]")
    data = fresh(midpoint5)
    data["cones"]["differences"][0]["bases"].pop()
    data["cones"]["differences"][0]["values"].pop()
    rejected(data, "not those of the segment net")
    data = fresh(midpoint5)
    data["cones"]["trees"][1] = "?"
    rejected(data, "not proved")
    data = fresh(midpoint5)
    data["cones"]["normalisation"]["re"] = shifted(data["cones"]["normalisation"]["re"], "1/10")
    rejected(data, "cone normalisation")


def test_forged_refutation_with_an_undecided_spectrum_is_rejected(loop5: Data) -> None:
    data = fresh(loop5)
    data["claim"]["verdict"] = "refuted"
    data["claim"]["checks"]["spectrum"]["verdict"] = "inconclusive"
    rejected(data, "claim.checks.spectrum")
    data["spectrum"]["verdict"] = "inconclusive"
    rejected(data, "spectrum")
    data["claim"]["checks"]["spectrum"]["verdict"] = "whatever"
    rejected(data, "claim.checks.spectrum.verdict must be one of")


def test_malformed_sections_fail_the_check_without_a_traceback(loop5: Data) -> None:
    data = fresh(loop5)
    data["cones"] = []
    report = rejected(data, "cones must be an object")
    assert report.reasons[0].startswith("malformed certificate")
    data = fresh(loop5)
    deep: Any = "+"
    for _ in range(1500):
        deep = [deep, "+", "+", "+"]
    data["characteristic_map"]["regularity"]["trees"][0] = deep
    rejected(data, "characteristic_map.regularity.trees[0]", "deeper than")


# -- recorded fields that are false must be rejected, even when the verdict does not depend on them ---------------


@pytest.fixture(scope="module")
def cc5_all() -> Data:
    return genuine("catmull-clark", 5, "all")


@pytest.fixture(scope="module")
def cc5_cones() -> Data:
    return genuine("catmull-clark", 5, "cones")


@pytest.fixture(scope="module")
def loop5_all() -> Data:
    return genuine("loop", 5, "all")


@pytest.fixture(scope="module")
def ds5_all() -> Data:
    return genuine("doo-sabin", 5, "all")


@pytest.fixture(scope="module")
def loop3_all() -> Data:
    """Certified by the Jacobian and the winding number; Cor. 4.3 and the cone test stay undecided."""
    return genuine("loop", 3, "all")


@pytest.fixture(scope="module")
def loop3_trees() -> Data:
    """Loop n = 3 with Cor. 4.3's undecided sign trees recorded: made without the producer's exact look first (which
    finds Y_v = 0 at a corner and records no tree), so that the checker's replay of undecided leaves is tested."""
    import rigsub
    import rigsub.analysis.certify as producer

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(producer, "v_derivative_may_vanish_at_a_corner", lambda cmap: False)
        certificate = rigsub.certify("loop", 3, method="all").certificate
    assert certificate is not None
    return json.loads(json.dumps(certificate))


@pytest.fixture(scope="module")
def folding() -> Data:
    """Refuted: the Jacobian changes sign (two witnesses); Cor. 4.3 fails, the winding number is 1."""
    return genuine("doo-sabin", 3, "all", **{"lambda": "9/10"})


@pytest.fixture(scope="module")
def all_three(cc5_all: Data, loop5_all: Data, ds5_all: Data) -> list[Data]:
    for data in (cc5_all, loop5_all, ds5_all):
        accepted(data, "certified")
    return [cc5_all, loop5_all, ds5_all]


def test_recorded_winding_number_is_compared(all_three: list[Data]) -> None:
    for base in all_three:
        data = fresh(base)
        data["characteristic_map"]["winding"]["winding"]["mid"] = "1*2^1"  # a winding number 2
        rejected(data, "characteristic_map.winding.winding does not contain")
        data = fresh(base)
        data["characteristic_map"]["winding"]["truth"] = "false"
        rejected(data, "characteristic_map.winding.truth is 'false'")
        data = fresh(base)
        data["characteristic_map"]["winding"]["winding"] = None
        rejected(data, "characteristic_map.winding.winding is not recorded")


def test_a_certified_certificate_carries_no_refutation_witness(all_three: list[Data], folding: Data) -> None:
    witnesses = folding["characteristic_map"]["regularity"]["witnesses"]
    for base in all_three:
        data = fresh(base)
        data["characteristic_map"]["regularity"]["witnesses"] = fresh({"w": witnesses})["w"]
        rejected(data, "characteristic_map.regularity.witnesses")
        data = fresh(base)
        lam = {"re": data["spectrum"]["lambda"], "im": ball(0)}
        data["spectrum"]["refutation"] = {"condition": "gap", "witnesses": [{"block": 1, "value": lam, "exact": None}]}
        rejected(data, "spectrum.refutation is recorded, but the spectrum is certified")
        data = fresh(base)
        data["characteristic_map"]["exact_zero"] = {
            "patch": 0,
            "point": [6, 0],
            "index": 0,
            "eigenvalue": "1/2",
            "eigenvector": ["1"] * len(base["eigenvector"]["labels"]),
        }
        rejected(data, "characteristic_map.exact_zero")


def test_sign_change_witnesses_are_re_derived_field_by_field(folding: Data) -> None:
    accepted(folding, "refuted")
    data = fresh(folding)
    data["characteristic_map"]["regularity"]["witnesses"][1]["corner"] = 2
    rejected(data, "witnesses[1].point is not corner 2")
    data = fresh(folding)
    data["characteristic_map"]["regularity"]["witnesses"][0]["value"]["mid"] = "5*2^-1"
    rejected(data, "characteristic_map.regularity.witnesses[0].value")
    data = fresh(folding)
    data["characteristic_map"]["regularity"]["witnesses"].reverse()
    rejected(data, "sign change of the Jacobian does not verify")
    data = fresh(folding)
    data["characteristic_map"]["regularity"]["trees"] = ["+"]
    rejected(data, "characteristic_map.regularity.trees[0]: the sign at leaf [] (patch 0) does not verify")
    data = fresh(folding)
    data["characteristic_map"]["cor_4_3"]["trees"][0][0] = "+"
    rejected(data, "does not verify")


def test_eigenvector_block_and_index_are_re_derived(all_three: list[Data]) -> None:
    for base in all_three:
        data = fresh(base)
        data["eigenvector"]["block"] = 2
        rejected(data, "eigenvector.block is 2")
        data = fresh(base)
        data["eigenvector"]["index"] = len(base["eigenvector"]["labels"])
        rejected(data, "eigenvector.index")
        data = fresh(base)
        data["eigenvector"]["index"] = True
        rejected(data, "eigenvector.index must be an integer")
        data = fresh(base)
        data["eigenvector"]["entries"].pop()
        rejected(data, "eigenvector.entries holds")


def test_recorded_flags_of_the_difference_schemes_are_re_derived(all_three: list[Data], cc5_cones: Data) -> None:
    for base in [*all_three, cc5_cones]:
        data = fresh(base)
        data["cones"]["difference_schemes"][0]["convex"] = False
        rejected(data, "cones.difference_schemes[0].convex is false")
        data = fresh(base)
        data["cones"]["difference_schemes"][1]["contractions"][0]["norm"] = "1/3"
        rejected(data, "cones.difference_schemes[1].contractions[0].norm")
        data = fresh(base)
        data["cones"]["condition"] = "(4)"
        rejected(data, "cones.condition")


def test_cone_bounds_are_the_smallest_and_largest_argument(all_three: list[Data], cc5_cones: Data) -> None:
    for base in [*all_three, cc5_cones]:
        for k in (0, 1):
            data = fresh(base)
            data["cones"]["differences"][k]["cone"].reverse()
            rejected(data, f"cones.differences[{k}].cone[0] (the smallest argument")
            data = fresh(base)
            data["cones"]["differences"][k]["cone"][1] = data["cones"]["differences"][k]["cone"][0]
            rejected(data, f"cones.differences[{k}].cone[1] (the largest argument")


def test_depth_is_validated_and_consistent_with_the_trees(cc5_all: Data, loop3_all: Data) -> None:
    for value in (-1, 6.0, "6", True, None, 17, 2**40):
        data = fresh(cc5_all)
        data["depth"] = value
        rejected(data, "depth must be")
    # loop n = 3: undecided leaves of Cor. 4.3 and of the cone test stand on the recorded depth 6
    accepted(loop3_all, "certified")
    assert loop3_all["depth"] == 6
    for value in (5, 7):
        data = fresh(loop3_all)
        data["depth"] = value
        rejected(data, "the recorded depth")
    data = fresh(cc5_all)
    data["depth"] = 0
    data["characteristic_map"]["regularity"]["trees"][0] = ["+", "+", "+", "+"]
    rejected(data, "split below the recorded depth 0")


def test_reasons_name_the_field_not_the_internals(cc5_all: Data) -> None:
    data = fresh(cc5_all)
    data["cones"]["differences"][0]["values"].pop()
    rejected(data, "cones.differences[0].values holds")
    data = fresh(cc5_all)
    data["characteristic_map"]["regularity"]["trees"].pop()
    rejected(data, "characteristic_map.regularity.trees: 2 trees recorded for 3 patches")
    data = fresh(cc5_all)
    data["characteristic_map"]["cor_4_3"]["trees"][0].pop()
    rejected(data, "characteristic_map.cor_4_3.trees[0] holds 1 trees")
    data = fresh(cc5_all)
    data["cones"]["trees"].pop()
    rejected(data, "cones.trees")
    data = fresh(cc5_all)
    data["schema_version"] = "3"
    rejected(data, "schema_version must be the integer 3, got 3")
    for reasons in (check(data).reasons, check_certificate(data).reasons):
        assert not any("zip()" in r or "KeyError" in r for r in reasons)
    data = fresh(cc5_all)
    data["characteristic_map"]["refutation"] = {"truth": "true"}
    rejected(data, "unexpected field characteristic_map.refutation")
    data = fresh(cc5_all)
    del data["cones"]["nets"]
    rejected(data, "missing field cones.nets")
    data = fresh(cc5_all)
    data["valence"] = "5"
    rejected(data, "valence must be an integer")


def test_recorded_method_claims_are_those_of_the_verified_proofs(
    cc5_all: Data, cc5_cones: Data, loop3_all: Data
) -> None:
    data = fresh(cc5_cones)
    data["claim"]["checks"]["regularity"]["methods"] = ["bezier-jacobian"]
    rejected(data, "claim.checks.regularity records 'certified' by 'bezier-jacobian'")
    data = fresh(cc5_all)
    data["claim"]["checks"]["injectivity"]["methods"] = ["zorin-index"]
    rejected(data, "claim.checks.injectivity")
    data = fresh(cc5_all)
    methods = data["claim"]["checks"]["injectivity"]["methods"]
    data["claim"]["checks"]["injectivity"]["methods"] = [*methods, methods[0]]  # listed twice
    rejected(data, "claim.checks.injectivity")
    data = fresh(loop3_all)  # Cor. 4.3 is undecided at n = 3: it is no method of this certificate
    data["claim"]["checks"]["regularity"]["methods"] = ["bezier-jacobian", "cor-4.3"]
    rejected(data, "claim.checks.regularity")
    data = fresh(cc5_all)
    data["claim"]["checks"]["spectrum"]["methods"] = ["guessed"]
    rejected(data, "claim.checks.spectrum.methods[0] must be one of")
    data = fresh(cc5_all)
    data["spectrum"]["verdict"] = "refuted"
    rejected(data, "spectrum.verdict is 'refuted'")
    data = fresh(cc5_all)
    data["claim"]["routes"]["cones"] = "inconclusive"
    rejected(data, "claim.routes")


def test_recorded_spectral_details_are_re_derived(ds5_all: Data) -> None:
    # doo-sabin n = 5: mu = lambda^2 exactly, with a Jordan block (divergent), attained in blocks 0..4
    assert ds5_all["spectrum"]["mu_defective"] is True and ds5_all["spectrum"]["curvature"] == "divergent"
    accepted(ds5_all, "certified")
    data = fresh(ds5_all)
    data["spectrum"]["mu_defective"] = False
    rejected(data, "spectrum.mu_defective is False")
    data["spectrum"]["mu_defective"] = None
    rejected(data, "spectrum.mu_defective is None")
    data = fresh(ds5_all)
    data["spectrum"]["curvature"] = "bounded"  # what mu = lambda^2 would give without the Jordan block
    rejected(data, "spectrum.curvature")
    data = fresh(ds5_all)
    data["spectrum"]["mu_blocks"] = [2]  # the conjugate block 3 attains mu as well
    rejected(data, "spectrum.mu_blocks")
    flat = genuine("catmull-clark", 3)
    assert flat["spectrum"]["curvature"] == "flat" and flat["spectrum"]["mu_defective"] is False
    flat["spectrum"]["mu_defective"] = True
    rejected(flat, "spectrum.mu_defective is True")
    flat["spectrum"]["mu_defective"] = False
    flat["spectrum"]["subdominance"] = "weak"
    rejected(flat, "spectrum.subdominance")


def test_a_refuted_spectrum_records_nothing_of_a_certified_one(cc5_all: Data) -> None:
    midpoint = genuine("midpoint", 3)
    accepted(midpoint, "refuted")
    data = fresh(midpoint)
    data["spectrum"]["mu"] = data["spectrum"]["lambda"] or ball("1/4")
    rejected(data, "spectrum.mu is recorded")
    data = fresh(midpoint)
    data["spectrum"]["curvature"] = "flat"
    rejected(data, "curvature class is recorded")
    data = fresh(midpoint)
    data["eigenvector"] = fresh(cc5_all["eigenvector"])
    rejected(data, "eigenvector is recorded, but the spectrum is refuted")
    data = fresh(midpoint)
    data["spectrum"]["lambda"] = {"mid": "3*2^-3", "rad": "1*2^-60"}
    rejected(data, "spectrum.lambda")
    data = fresh(midpoint)
    data["claim"]["checks"]["regularity"]["verdict"] = "certified"
    rejected(data, "claim.checks.regularity")
    data = fresh(midpoint)
    data["claim"]["routes"] = {"winding": "refuted"}
    rejected(data, "claim.routes")


def test_the_data_of_undecided_proofs_is_re_derived(loop3_all: Data, loop3_trees: Data) -> None:
    # an inconclusive certificate (the cone test undecided at loop n = 3) is checked as thoroughly as a certified one
    data = genuine("loop", 3, "cones")
    assert data["claim"]["verdict"] == "inconclusive"
    accepted(data, "inconclusive")
    entry = data["eigenvector"]["entries"][3]
    entry["re"] = shifted(entry["re"], "1/10")
    rejected(data, "eigenvector.entries[3]")
    # undecided Cor. 4.3 and cone test of a certified certificate: their leaves are re-derived
    accepted(fresh(loop3_trees), "certified")
    data = fresh(loop3_trees)
    assert data["characteristic_map"]["cor_4_3"]["truth"] == "unknown"
    data["characteristic_map"]["cor_4_3"]["trees"][0][1] = "+"
    rejected(data, "characteristic_map.cor_4_3.trees[0][1]: the sign at leaf []")
    data = fresh(loop3_trees)
    data["characteristic_map"]["cor_4_3"]["trees"][0][1] = "-"
    rejected(data, "characteristic_map.cor_4_3.trees[0][1]: the leaf at [] is '-'")
    data = fresh(loop3_all)
    assert data["cones"]["truth"] == "unknown" and data["cones"]["condition"] == "(5)"
    data["cones"]["condition"] = "(4)"
    rejected(data, "cones.condition is '(4)'")
    data = fresh(loop3_all)
    data["cones"]["trees"][2] = "+"
    rejected(data, "the cone conditions do not verify on cone tree leaf root")
    data = fresh(loop3_all)
    data["cones"]["trees"][2] = "-"
    rejected(data, "cones.trees[2]: cone tree leaf root is '-' above the recorded depth")


def test_verdicts_of_undecided_proofs_are_checked(cc5_all: Data) -> None:
    data = fresh(cc5_all)
    data["characteristic_map"]["cor_4_3"]["truth"] = "false"
    rejected(data, "characteristic_map.cor_4_3.truth is 'false'")
    data = fresh(cc5_all)
    data["characteristic_map"]["regularity"]["truth"] = "maybe"
    rejected(data, "characteristic_map.regularity.truth must be one of")
    data = fresh(cc5_all)
    data["cones"]["truth"] = "false"
    rejected(data, "cones.truth is 'false'")
