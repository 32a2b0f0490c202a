"""Red team: the recorded proofs' volume is bounded before any of it is re-proved.

Each node of a sign or cone tree and each winding piece is re-proved by the checker (a de Casteljau step, a cone
leaf with its refined nets, a piece's Bézier control points), at up to 2048 + 64 bits and again at every escalation.
Forged certificates with genuine but needlessly fine proofs made one check run for many minutes: 2^15 winding
pieces (2^20 per edge were allowed) took 18 s at 2048 bits and twice that with a forced escalation, a cone tree of
4k nodes 8 s (0.5M nodes were allowed at any precision). The rule: trees and winding pieces together are at most
MAX_PROOF_STEPS steps, each weighted by its cost and by the recorded precision, counted while reading, so an
oversized proof is malformed input and nothing is re-proved. Timing-free: the
rejection names the budget, and the budget is far above what genuine certificates use."""

from __future__ import annotations

import json
from fractions import Fraction
from typing import Any

import pytest

from rigsub.kernel.limits import CONE_NODE_STEPS, MAX_PROOF_STEPS, STEP_PRECISION, WINDING_PIECE_STEPS
from rigsub.kernel.model import read_certificate
from tests.forging import Data, accepted, genuine, rejected


@pytest.fixture(scope="module")
def loop5() -> Data:
    return genuine("loop", 5, "all")


def copy_of(data: Data) -> Data:
    return json.loads(json.dumps(data))  # type: ignore[no-any-return]


def full(depth: int) -> Any:
    """A tree split everywhere down to ``depth``, every leaf '+' (a genuine, needlessly fine proof)."""
    return "+" if depth == 0 else [full(depth - 1)] * 4


def pieces(*halvings: int) -> list[Data]:
    """Boundary edge e cut into 2^halvings[e] dyadic pieces (a genuine, needlessly fine winding proof)."""
    return [
        {"edge": e, "start": str(Fraction(i, 2**h)), "end": str(Fraction(i + 1, 2**h))}
        for e, h in enumerate(halvings)
        for i in range(2**h)
    ]


def steps(tree: Any) -> int:
    return 1 if isinstance(tree, str) else 1 + sum(steps(t) for t in tree)


def test_winding_pieces_count_against_the_budget(loop5: Data) -> None:
    data = copy_of(loop5)
    data["depth"] = 16
    data["characteristic_map"]["winding"]["pieces"] = pieces(18, 18)  # 2^19 pieces (depth + 4 = 20 halvings allowed)
    assert WINDING_PIECE_STEPS * 2**19 > MAX_PROOF_STEPS
    rejected(data, "malformed certificate", "characteristic_map.winding.pieces", f"more than {MAX_PROOF_STEPS}")


def test_trees_and_pieces_together_count_against_one_budget(loop5: Data) -> None:
    data = copy_of(loop5)
    data["depth"] = 16
    tree = full(8)  # 87381 nodes per patch
    data["characteristic_map"]["regularity"]["trees"] = [tree] * 3
    data["characteristic_map"]["winding"]["pieces"] = pieces(17, 14)
    trees, winding = 3 * steps(tree), WINDING_PIECE_STEPS * (2**17 + 2**14)
    assert trees < MAX_PROOF_STEPS and winding < MAX_PROOF_STEPS < trees + winding
    rejected(data, "malformed certificate", f"more than {MAX_PROOF_STEPS} proof steps")


def test_steps_cost_more_at_a_higher_recorded_precision(loop5: Data) -> None:
    data = copy_of(loop5)
    data["depth"] = 16
    tree = full(8)  # 3 x 87381 nodes: within the budget at 128 bits, 5 times the cost at 2048
    data["characteristic_map"]["regularity"]["trees"] = [tree] * 3
    assert 3 * steps(tree) < MAX_PROOF_STEPS < 3 * steps(tree) * (1 + 2048 // STEP_PRECISION)
    read_certificate(copy_of(data))  # within the budget: read (its check would re-prove every node)
    data["precision"] = 2048
    rejected(data, "malformed certificate", "at 2048 bits", f"more than {MAX_PROOF_STEPS} proof steps")


def test_cone_trees_count_against_the_budget() -> None:
    data = genuine("midpoint", 5)
    data["depth"] = 16
    data["cones"]["trees"] = [full(8)] * len(data["cones"]["trees"])  # 3 x 87381 nodes, each re-proving its nets
    assert len(data["cones"]["trees"]) * steps(full(8)) < MAX_PROOF_STEPS < CONE_NODE_STEPS * 3 * steps(full(8))
    rejected(data, "malformed certificate", "cones.trees", f"more than {MAX_PROOF_STEPS} proof steps")


def test_a_finer_proof_within_the_budget_checks(loop5: Data) -> None:
    data = copy_of(loop5)
    data["characteristic_map"]["winding"]["pieces"] = pieces(3, 3)
    data["characteristic_map"]["regularity"]["trees"] = [full(2)] * 3
    accepted(data, "certified")
