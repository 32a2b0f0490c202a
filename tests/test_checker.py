"""The independent checker: untampered certificates pass, every kind of tampering is rejected with its reason."""

from __future__ import annotations

import copy
import json
from typing import Any

import pytest
from flint import fmpq

from rigsub import certify, check
from rigsub.certificate import definition_hash
from rigsub.check import check_certificate
from rigsub.core.schema import dumps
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
        certify(Tuned(get_scheme("catmull-clark"), [SwapRoots(1, (1, 0))]), 5),
        certify(Tuned(get_scheme("loop"), [ReplaceEigenvalue(1, fmpq(1, 16), fmpq(7, 10))]), 5),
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
    entry = data["characteristic_map"]["eigenvector"]["entries"][3]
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
