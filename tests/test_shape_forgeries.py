"""Forged shape claims and kept eigenvectors (issue 13): the checker re-derives every shape claim from its own
spectrum and proves a kept eigenvector exactly, so each edit of a genuine certificate below is rejected with a
reason naming what it got wrong."""

from __future__ import annotations

import copy
from functools import cache
from typing import Any

import pytest
from flint import fmpq

import rigsub
from rigsub.check.ring import ring as ring_of
from tests.forging import Data, accepted, ball, genuine, moved, rehash, rejected


@cache
def _tuned(name: str, n: int, goal: str) -> Data:
    result = rigsub.certify(rigsub.tune(name, n, goal=goal).scheme, n)
    assert result.certificate is not None and result.verdict == "certified"
    return result.certificate


def tuned(name: str = "loop", n: int = 5, goal: str = "shape") -> Data:
    return copy.deepcopy(_tuned(name, n, goal))


@pytest.fixture(params=[("loop", 6), ("catmull-clark", 4), ("loop", 7), ("catmull-clark", 5)], ids=str)
def shaped(request: pytest.FixtureRequest) -> Data:
    data = genuine(*request.param)
    assert data["shape"] is not None
    accepted(data, "certified")
    return data


FLIPS = ["constraint_6_1", "constraint_6_2", "c2_necessary"]


@pytest.mark.parametrize("key", FLIPS)
def test_a_flipped_constraint_is_rejected(shaped: Data, key: str) -> None:
    shaped["shape"][key] = not shaped["shape"][key]
    rejected(shaped, f"shape.{key} records")


@pytest.mark.parametrize(
    "key, values",
    [
        ("shapes", ["convex-only", "not-convex", "convex-and-saddle", "unguaranteed", "not-applicable"]),
        ("polar_artifact", ["none", "slower", "faster"]),
    ],
)
def test_another_class_is_rejected(shaped: Data, key: str, values: list[str]) -> None:
    others = [v for v in values if v != shaped["shape"][key]]
    assert len(others) == len(values) - 1
    for value in others:
        data = copy.deepcopy(shaped)
        data["shape"][key] = value
        rejected(data, f"shape.{key} records")


def test_forged_multiplicities_of_mu_are_rejected(shaped: Data) -> None:
    listed = shaped["shape"]["mu_multiplicities"]
    for forged in (
        [*listed, {"block": 1, "multiplicity": 1}],
        listed[1:],
        [{**listed[0], "multiplicity": listed[0]["multiplicity"] + 1}, *listed[1:]],
    ):
        data = copy.deepcopy(shaped)
        data["shape"]["mu_multiplicities"] = forged
        rejected(data, "shape.mu_multiplicities records")
    shaped["shape"]["mu_others"] = [0]
    rejected(shaped, "shape.mu_others records")


def test_a_shrink_ratio_that_misses_2_lambda_is_rejected(shaped: Data) -> None:
    shaped["shape"]["shrink_ratio"] = moved(shaped["shape"]["shrink_ratio"], fmpq(1, 2**20))
    rejected(shaped, "shape.shrink_ratio")


def test_an_exact_ratio_other_than_2_lambda_is_rejected() -> None:
    data = genuine("loop", 6)
    assert data["shape"]["shrink_ratio"]["rad"].startswith("0")  # 2 lambda = 1 exactly
    data["shape"]["shrink_ratio"] = ball(fmpq(1) + fmpq(1, 2**100))
    rejected(data, "shape.shrink_ratio")


def test_shape_claims_on_a_refuted_spectrum_are_rejected() -> None:
    data = genuine("midpoint", 3)
    assert data["claim"]["verdict"] == "refuted" and data["shape"] is None
    data["shape"] = genuine("loop", 6)["shape"]
    rejected(data, "only a certified spectrum has shape claims")


def test_a_certificate_without_shape_claims_checks() -> None:
    data = genuine("loop", 5)
    data["shape"] = None
    accepted(data, "certified")


# -- kept eigenvectors ----------------------------------------------------------------------------------------------


def test_a_genuine_tuned_certificate_checks() -> None:
    for name in ("loop", "catmull-clark"):
        report = accepted(tuned(name), "certified")
        assert any("exactly that of the kept rules" in v for v in report.verified)


def test_kept_claimed_without_kept_rules_is_rejected() -> None:
    data = genuine("loop", 5)
    data["eigenvector"]["kept"] = True
    rejected(data, "the definition keeps no rules")


def test_a_tuned_map_claimed_as_its_own_is_rejected() -> None:
    """kept false: the map is then checked on the tuned rows, whose stated rows reach the recorded ring (the kept
    rules' Omega)."""
    data = tuned()
    data["eigenvector"]["kept"] = False
    rejected(data, "is not beyond the stated rows", "not the characteristic map")


def test_kept_rules_whose_eigenvector_differs_are_rejected() -> None:
    """The kept rules given another edge rule (symmetric, affine): block 1 differs on lambda's eigenvector."""
    data = tuned()
    keeps = data["scheme"]["definition"]["keeps"]
    keeps["extraordinary"].append(
        {
            "point": [6, 0],
            "row": [
                {"at": "centre", "sector": None, "weight": "7/16"},
                {"at": [6, 0], "sector": 0, "weight": "7/16"},
                {"at": [6, 0], "sector": 1, "weight": "1/16"},
                {"at": [6, 0], "sector": 4, "weight": "1/16"},
            ],
        }
    )
    ring = [[list(p) for p in cell] for cell in ring_of(data["scheme"]["definition"]["lattice"], 1)]
    for definition in (data["scheme"]["definition"], keeps):  # the ring the kept rules' edge row gives: 2 Omega
        definition["patches"]["ring_cells"] = ring
    rejected(rehash(data), "eigenvector.kept is true, but lambda's eigenvector is not that of scheme.definition.keeps")


@pytest.mark.parametrize(
    "key, value, fragment",
    [
        ("radius", "5/2", "scheme.definition.keeps.radius differs"),
        ("operator", "primal-quad", "operator"),
        ("valence", 6, "keeps.valence differs"),
    ],
)
def test_kept_rules_of_another_kind_are_rejected(key: str, value: Any, fragment: str) -> None:
    data = tuned()
    data["scheme"]["definition"]["keeps"][key] = value
    rejected(rehash(data), fragment)


def test_kept_rules_that_keep_rules_themselves_are_rejected() -> None:
    data = tuned()
    keeps = data["scheme"]["definition"]["keeps"]
    keeps["keeps"] = copy.deepcopy(keeps)
    rejected(rehash(data), "kept rules keep nothing themselves")


def test_a_tuned_spectrum_claimed_for_the_kept_rules_is_rejected() -> None:
    """The definition's rows replaced by the kept ones: the recorded (tuned) spectrum is not theirs."""
    data = tuned()
    definition = data["scheme"]["definition"]
    definition["extraordinary"] = definition["keeps"]["extraordinary"]
    rejected(rehash(data), "spectrum.blocks[2]")
