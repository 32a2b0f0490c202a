"""Red team: a recorded list is bounded by what it describes before any of its entries is used.

The rational exact values a block's recorded eigenvalues name are hints the checker proves or ignores (each costs a
Berkowitz determinant over Q[omega] for every larger diagonal block of the symbol). They were used before the
checker compared the list's length with the block: 2000 invented rational eigenvalues in blocks 1 and 2 of
Catmull-Clark n = 5 cost 5.6 s before the rejection, and a list may hold 10^6 entries per block. The rule: a
block's recorded eigenvalues are at most its size, checked for every block before any block's spectrum is
computed (timing-free: the symbol's identity test is a tripwire)."""

from __future__ import annotations

import copy
from typing import Any

import pytest

from rigsub.check import symbol
from tests.forging import Data, accepted, genuine, rejected


class Tripwire(Exception):
    """Raised when a hint is tested before the recorded list was validated."""


def trip(*_: Any, **__: Any) -> Any:
    raise Tripwire("a recorded hint was used before its list was validated")


@pytest.fixture(scope="module")
def cc5() -> Data:
    return genuine("catmull-clark", 5)


def test_invented_eigenvalues_are_refused_before_any_is_tested(cc5: Data, monkeypatch: pytest.MonkeyPatch) -> None:
    data = copy.deepcopy(cc5)
    listed = data["spectrum"]["blocks"][1]["eigenvalues"]
    extra = []
    for k in range(50):
        item = copy.deepcopy(listed[0])
        item["exact"] = f"{k + 2}/{3 * k + 7}"
        extra.append(item)
    data["spectrum"]["blocks"][1]["eigenvalues"] = listed + extra
    monkeypatch.setattr(symbol.SharedEigenvalues, "_vanishes", trip)
    rejected(data, "spectrum.blocks[1].eigenvalues", "block 1 is")


def test_the_genuine_spectrum_still_checks(cc5: Data) -> None:
    accepted(cc5, "certified")
