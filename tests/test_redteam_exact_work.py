"""Red team: exact linear algebra in Q(zeta_N) is bounded before it starts.

Tuning (scheme.definition.tuning) and kept eigenvectors (scheme.definition.keeps) make the checker compute exact
characteristic polynomials and matrix polynomials of Fourier blocks: Berkowitz costs about size^4 products in
Q(zeta_N), each of degree phi(N). The valence was bounded for tuned definitions (1000) but not the block size: a
forged Loop definition at n = 1000 with radius 8 (36 points per sector) took 19 s for one characteristic polynomial
before the checker found its tuning item invalid, Catmull-Clark's rules at radius 8 (72 points) about 16 times that
per item, and 64 items were allowed. The rule: the exact work that tuning and kept rules need (size^4 phi(N) per
characteristic or matrix polynomial) is validated against MAX_EXACT_WORK from the definition alone, and any other
exact characteristic polynomial, rank or matrix polynomial the checker would compute beyond it answers 'not decided'
instead of running. Timing-free: the expensive steps are tripwires."""

from __future__ import annotations

import json
from typing import Any

import pytest

from rigsub.check import algebra, kept, tuning
from rigsub.kernel.limits import MAX_EXACT_WORK
from tests.forging import Data, accepted, genuine, rehash, rejected


class Tripwire(Exception):
    """Raised by an exact step that the bound must keep from running."""


def trip(*_: Any, **__: Any) -> Any:
    raise Tripwire("an exact characteristic polynomial was computed beyond the bound")


def forged_tuned(base: Data, n: int, radius: str, items: int) -> Data:
    """Loop's rules with rational centre weights at valence n, a larger neighbourhood and ``items`` tuning items."""
    data = json.loads(json.dumps(base))
    definition = data["scheme"]["definition"]
    data["valence"] = definition["valence"] = n
    definition["radius"] = radius
    definition["extraordinary"] = [
        {
            "point": "centre",
            "row": [
                {"at": "centre", "sector": None, "weight": "1/2"},
                {"at": [6, 0], "sector": None, "weight": f"1/{2 * n}"},
            ],
        }
    ]
    definition["tuning"] = [{"block": 1 + k, "target": ["0", "1"], "image": ["0", "1"]} for k in range(items)]
    return rehash(data)


@pytest.fixture(scope="module")
def loop5() -> Data:
    return genuine("loop", 5)


@pytest.mark.parametrize(("n", "radius", "items"), [(1000, "8", 1), (1000, "6", 64), (997, "8", 1)])
def test_tuning_beyond_the_exact_work_bound_is_refused_before_any_polynomial(
    loop5: Data, monkeypatch: pytest.MonkeyPatch, n: int, radius: str, items: int
) -> None:
    monkeypatch.setattr(tuning, "charpoly", trip)
    rejected(forged_tuned(loop5, n, radius, items), "scheme.definition", f"at most {MAX_EXACT_WORK:.0e}")


def test_kept_rules_beyond_the_bound_are_refused_before_any_polynomial(
    loop5: Data, monkeypatch: pytest.MonkeyPatch
) -> None:
    data = forged_tuned(loop5, 1000, "8", 0)
    definition = data["scheme"]["definition"]
    definition["keeps"] = json.loads(json.dumps(definition))
    data["eigenvector"]["kept"] = True
    monkeypatch.setattr(kept, "charpoly", trip)
    rejected(rehash(data), "scheme.definition", f"at most {MAX_EXACT_WORK:.0e}")


def test_an_exact_fallback_beyond_the_bound_is_not_decided(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(algebra, "MAX_EXACT_WORK", 10)
    monkeypatch.setattr(algebra, "berkowitz", trip)
    with pytest.raises(algebra.Undecided, match="exact work"):
        algebra.charpoly([[algebra.Num.zeta(7)] * 3] * 3)


def test_tuned_certificates_within_the_bound_still_check() -> None:
    accepted(genuine("loop-1/8-to-1/10", 5), "certified")
