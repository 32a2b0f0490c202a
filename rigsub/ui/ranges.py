"""Valences written as ranges of consecutive integers: [3, 4, 5, 9] is '3..5, 9'."""

from __future__ import annotations

from collections.abc import Iterable


def ranges(valences: Iterable[int]) -> list[tuple[int, int]]:
    """Consecutive valences as (first, last) runs: [3, 4, 5, 9] -> [(3, 5), (9, 9)]."""
    runs: list[tuple[int, int]] = []
    for n in sorted(set(valences)):
        if runs and runs[-1][1] == n - 1:
            runs[-1] = (runs[-1][0], n)
        else:
            runs.append((n, n))
    return runs


def ranges_text(valences: Iterable[int]) -> str:
    """'3..7, 9, 12..13' ('-' for none)."""
    parts = [str(a) if a == b else f"{a}..{b}" for a, b in ranges(valences)]
    return ", ".join(parts) if parts else "-"
