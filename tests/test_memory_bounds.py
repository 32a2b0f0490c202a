"""Memory that must not grow with the length of a valence range: bounded caches, no results kept per valence.

The peak-memory figures themselves are measured by benchmarks/bench_memory.py (fresh processes); these tests check
the mechanisms without timing or measuring anything.
"""

from __future__ import annotations

import gc
import weakref
from typing import Any

import pytest

import rigsub.cli
from rigsub.cli import main
from rigsub.exact.cyclotomic import FIELDS_KEPT, CyclotomicField


def test_shared_fields_are_bounded() -> None:
    """Asking for 120 fields in turn keeps at most FIELDS_KEPT of them alive (each caches up to N powers of zeta)."""
    orders = range(5000, 5120)
    for order in orders:
        CyclotomicField.of(order).cos2pi(1)
    gc.collect()
    alive = [o for o in gc.get_objects() if isinstance(o, CyclotomicField) and o.order in orders]
    assert 0 < len(alive) <= FIELDS_KEPT
    assert CyclotomicField.of.cache_info().maxsize == FIELDS_KEPT


@pytest.mark.parametrize(("command", "producer"), [("certify", "certify_valence"), ("spectrum", "analyse_spectrum")])
def test_commands_keep_no_result_of_an_earlier_valence(
    command: str, producer: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """While valence k is computed, the results (exact eigenvalues, proofs) of valences < k - 1 are gone: the table
    keeps text only."""
    module = getattr(rigsub.cli, command)
    real = getattr(module, producer)
    earlier: list[weakref.ref[Any]] = []
    alive_at_each_call: list[int] = []

    def tracked(*args: Any, **kwargs: Any) -> Any:
        gc.collect()
        alive_at_each_call.append(sum(ref() is not None for ref in earlier))
        result = real(*args, **kwargs)
        earlier.append(weakref.ref(result.spectrum if command == "certify" else result))
        return result

    monkeypatch.setattr(module, producer, tracked)
    extra = ["--no-certificates"] if command == "certify" else []
    assert main([command, "loop", "--valence", "3..8", *extra]) == 0
    assert "certified" in capsys.readouterr().out
    assert len(alive_at_each_call) == 6
    assert max(alive_at_each_call) <= 1  # at most the previous valence's, until the loop variable is rebound
