"""Red team: a recorded proof is not repeated to multiply the checker's work.

Each recorded contraction of a difference scheme (umlauf2003: Dyn's criterion for the divided scheme) makes the
checker refine an impulse up to six times to recompute its norm. Repeating the genuine contractions cost 1.6 s per
1000 copies on the midpoint scheme at n = 5, and a list may hold 10^6. The rule: a scheme's contractions name
distinct directions (so only the few directions along which the divided mask factors reach the norm), checked
before any is recomputed."""

from __future__ import annotations

import copy

import pytest

from rigsub.check import masks
from tests.forging import Data, accepted, genuine, rejected


@pytest.fixture(scope="module")
def midpoint5() -> Data:
    return genuine("midpoint", 5)


def test_a_repeated_contraction_is_refused_before_any_norm(midpoint5: Data, monkeypatch: pytest.MonkeyPatch) -> None:
    data = copy.deepcopy(midpoint5)
    scheme = next(s for s in data["cones"]["difference_schemes"] if s["contractions"])
    scheme["contractions"] = scheme["contractions"] * 3

    def trip(*_: object) -> object:
        raise AssertionError("a norm was recomputed before the repetition was refused")

    monkeypatch.setattr(masks, "impulse_norm", trip)
    rejected(data, "contractions", "twice")


def test_the_genuine_contractions_still_check(midpoint5: Data) -> None:
    accepted(midpoint5, "certified")
