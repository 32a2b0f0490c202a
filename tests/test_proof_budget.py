"""The producer never records more proof steps than its checker reads (rigsub.analysis.budget against
kernel.limits.MAX_PROOF_STEPS): a search that would outgrow the budget stops with undecided cells, the verdict says
why, and the certificate it writes is one the checker accepts."""

from __future__ import annotations

from typing import Any

import pytest

import rigsub.analysis.budget as budget
import rigsub.analysis.certify as producer
import rigsub.kernel.codec as codec
import rigsub.kernel.model as model
from rigsub import certify, check
from rigsub.kernel.codec import Reader
from rigsub.kernel.limits import step_cost
from rigsub.kernel.model import read_certificate

NOTE = "proof steps a certificate may hold at 128 bits"


def recorded_steps(certificate: dict[str, Any]) -> int:
    """The weighted proof steps the checker's reader counts in a certificate."""
    reader = Reader()
    read_certificate(certificate, reader)
    return reader.proof_steps


def limit_both_sides(monkeypatch: pytest.MonkeyPatch, limit: int) -> None:
    """MAX_PROOF_STEPS = ``limit`` for the producer's budget and for the checker's reader alike."""
    for module in (budget, codec, model):
        monkeypatch.setattr(module, "MAX_PROOF_STEPS", limit)


@pytest.fixture
def growing_search(monkeypatch: pytest.MonkeyPatch) -> None:
    """Cor. 4.3's sign trees built without the exact look first: at Loop n = 3, where Y_v = 0 exactly at a corner and
    along an edge, they double with every level (the search the budget must stop; the producer normally finds the
    exact zero first and builds none, tests/test_exact_facts_first.py)."""
    monkeypatch.setattr(producer, "v_derivative_may_vanish_at_a_corner", lambda cmap: False)


def test_the_budget_is_the_checkers_limit_at_the_certificates_precision() -> None:
    assert budget.ProofBudget(128).limit == budget.MAX_PROOF_STEPS - budget.ROOT_RESERVE
    assert step_cost(511) == 1 and step_cost(512) == 2 and step_cost(2048) == 5
    assert budget.ProofBudget(2048).limit == budget.MAX_PROOF_STEPS // 5 - budget.ROOT_RESERVE


def test_a_growing_sign_search_stops_at_the_budget(monkeypatch: pytest.MonkeyPatch, growing_search: None) -> None:
    """Loop n = 3 by Cor. 4.3: Y_v = 0 along an edge, so its sign trees double with every level (510 steps at
    depth 6, 1022 at 7, 8190 at 10). With 1000 steps beyond the reserve the proofs are made at depth 6, the deepest
    that fits, the verdict says why, and the checker, reading with the same limit, accepts the certificate; the
    unbounded one it refuses (the negative control: the limit is real)."""
    unbounded = certify("loop", 3, method="bezier", depth=10)
    assert unbounded.verdict == "inconclusive" and recorded_steps(unbounded.certificate) == 8190
    limit_both_sides(monkeypatch, budget.ROOT_RESERVE + 1000)
    bounded = certify("loop", 3, method="bezier", depth=10)
    assert bounded.verdict == "inconclusive" and NOTE in bounded.reason and "made at depth 6" in bounded.reason
    assert bounded.depth == 6 and bounded.certificate is not None and bounded.certificate["depth"] == 6
    assert recorded_steps(bounded.certificate) == 510
    assert check(bounded.certificate).ok
    refused = check(unbounded.certificate)
    assert not refused.ok and "proof steps" in refused.reasons[0]


def test_a_proof_that_needs_more_than_the_budget_is_not_certified(monkeypatch: pytest.MonkeyPatch) -> None:
    """Midpoint n = 4 is certified by the cone test on refined cells (60 weighted steps). With 30 steps the cone
    trees cannot be recorded at any depth that decides: inconclusive, saying why, never certified on a cut proof;
    the checker accepts what is written."""
    genuine = certify("midpoint", 4)
    assert genuine.verdict == "certified" and recorded_steps(genuine.certificate) == 60
    limit_both_sides(monkeypatch, budget.ROOT_RESERVE + 30)
    cut = certify("midpoint", 4)
    assert cut.verdict == "inconclusive" and NOTE in cut.reason and "made at depth 0" in cut.reason
    assert recorded_steps(cut.certificate) <= budget.ROOT_RESERVE + 30
    assert check(cut.certificate).ok


def test_a_shallower_proof_that_fits_still_certifies(monkeypatch: pytest.MonkeyPatch, growing_search: None) -> None:
    """Loop n = 3 at the default depth 6 records 517 steps, almost all in Cor. 4.3's undecided trees (Y_v = 0 on an
    edge); its Jacobian and winding proofs need no split. With 10 steps the proofs are made at depth 0 and certify
    C1 by those, and the checker accepts the certificate."""
    genuine = certify("loop", 3)
    assert genuine.verdict == "certified" and recorded_steps(genuine.certificate) == 517
    limit_both_sides(monkeypatch, budget.ROOT_RESERVE + 10)
    shallow = certify("loop", 3)
    assert shallow.verdict == "certified" and shallow.depth == 0
    assert recorded_steps(shallow.certificate) <= budget.ROOT_RESERVE + 10
    assert check(shallow.certificate).ok


def test_no_budget_outside_a_certificate() -> None:
    """A proof made on its own (a library call outside certify) is not limited."""
    assert budget.pay(10**9)


@pytest.mark.slow
def test_the_deepest_sign_search_writes_a_certificate_the_checker_reads(growing_search: None) -> None:
    """Loop n = 3 by Cor. 4.3 at --depth 16 (the most allowed) would record about 524 000 steps (8190 at depth 10,
    doubling per level), more than the checker reads: it is made at depth 15 and the checker accepts it (before
    the budget, the checker refused this certificate)."""
    result = certify("loop", 3, method="bezier", depth=16)
    assert result.verdict == "inconclusive" and "made at depth 15" in result.reason and result.depth == 15
    assert result.certificate is not None and recorded_steps(result.certificate) <= budget.MAX_PROOF_STEPS
    assert check(result.certificate).ok
