"""The proof-step budget of one certificate: the producer never records more proof steps than the checker reads
(rigsub.kernel.limits.MAX_PROOF_STEPS, weighted as there), so it never writes a proof that its checker must refuse.

A search (de Casteljau splits of a sign proof, cone-test refinements, winding pieces) pays for the steps it records
before it records them and stops when the budget is spent; the roots of the trees (at most one per patch, method and
ring cell, a few hundred steps) are paid from a reserve. A stopped search is not recorded: the proofs are made again
one level shallower (``deepest_within_budget``), so every undecided leaf stands on the recorded depth, as the checker
requires.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import TypeVar

from rigsub.kernel.limits import MAX_PROOF_STEPS, step_cost

ROOT_RESERVE = 4096
"""Steps kept back for the roots of the trees, which exist even when nothing is left to split (64 patches of two
sign trees each and 64 cone cells of CONE_NODE_STEPS take fewer)."""


class ProofBudget:
    """The steps one certificate's proofs may still record at ``precision`` bits."""

    def __init__(self, precision: int) -> None:
        self.limit = MAX_PROOF_STEPS // step_cost(precision) - ROOT_RESERVE
        self.left = self.limit
        self.spent_out = False
        """Whether a search was stopped because the budget was spent."""

    def pay(self, steps: int) -> bool:
        """Record ``steps`` more steps, if the budget still holds them (else nothing is recorded: False)."""
        if steps > self.left:
            self.spent_out = True
            return False
        self.left -= steps
        return True


_CURRENT: ContextVar[ProofBudget | None] = ContextVar("proof_budget", default=None)


@contextmanager
def spending(budget: ProofBudget) -> Iterator[ProofBudget]:
    """Inside the block, the proofs made pay from ``budget`` (one certificate's proofs)."""
    token = _CURRENT.set(budget)
    try:
        yield budget
    finally:
        _CURRENT.reset(token)


T = TypeVar("T")


def deepest_within_budget(run: Callable[[int], T], depth: int, precision: int) -> tuple[T, int, str | None]:
    """``run(d)`` for the largest d <= ``depth`` whose proofs fit one certificate's budget at ``precision`` bits (each
    try pays from a fresh budget; a search that outgrows it is made again one level shallower, where its trees are
    about half as large). Returns the result, d, and when d < ``depth`` the note that says why."""
    level = depth
    while True:
        budget = ProofBudget(precision)
        with spending(budget):
            result = run(level)
        if not budget.spent_out or level == 0:
            break
        level -= 1
    if level == depth:
        return result, level, None
    note = (
        f"the proofs at depth {depth} hold more than the {budget.limit} proof steps a certificate may hold at "
        f"{precision} bits (the checker's limit of {MAX_PROOF_STEPS} weighted steps): made at depth {level}"
    )
    return result, level, note


def pay(steps: int) -> bool:
    """Pay ``steps`` from the current certificate's budget; True outside any budget (a proof made on its own)."""
    budget = _CURRENT.get()
    return True if budget is None else budget.pay(steps)


__all__ = ["ROOT_RESERVE", "ProofBudget", "deepest_within_budget", "pay", "spending"]
