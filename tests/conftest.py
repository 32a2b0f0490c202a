"""Shared test helpers: independent high-precision references (mpmath) and interval checks on JSON balls."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import mpmath
import pytest

from rigsub.check.pieces import RegularPieces
from rigsub.kernel.balls import precision
from rigsub.kernel.model import Definition

mpmath.mp.dps = 60


REFERENCE_ERROR = mpmath.mpf(10) ** -50
"""Bound on the error of a closed form evaluated by mpmath at 60 digits."""


def contains_exact(ball: Any, exact: Any) -> bool:
    """Does a ball contain an exact rational? The rational is converted at a precision far above the ball's
    radius, so the answer does not depend on how it happens to round at the working precision (which differs
    between FLINT builds and CPUs). Exact values compare exactly."""
    if not hasattr(ball, "contains"):
        return bool(ball == exact)
    with precision(4096):
        return bool(ball.contains(exact))


def json_number(text: str) -> mpmath.mpf:
    """A number of a JSON ball: the dyadic 'M*2^E' of certificates (exactly), or a decimal."""
    if "*2^" in text:
        man, exp = text.split("*2^")
        return mpmath.ldexp(mpmath.mpf(int(man)), int(exp))
    return mpmath.mpf(text)


def in_interval(value: mpmath.mpf, ball: dict[str, str]) -> bool:
    """Is ``value`` (known to 1e-50) in [mid - rad, mid + rad] of a JSON ball, judged by mpmath at 60 digits."""
    mid = json_number(ball["mid"])
    rad = json_number(ball["rad"])
    return bool(abs(value - mid) <= rad + REFERENCE_ERROR)


def complex_in(value: mpmath.mpc, entry: dict) -> bool:
    return in_interval(mpmath.re(value), entry["re"]) and in_interval(mpmath.im(value), entry["im"])


def cos2pi(k: int, n: int) -> mpmath.mpf:
    return mpmath.cos(2 * mpmath.pi * k / n)


def merge_expected(values: Iterable[tuple[mpmath.mpc, int]]) -> list[tuple[mpmath.mpc, int]]:
    """Merge numerically identical reference values (closed forms that coincide algebraically)."""
    merged: list[tuple[mpmath.mpc, int]] = []
    for v, m in values:
        for i, (w, k) in enumerate(merged):
            if abs(v - w) < mpmath.mpf(10) ** -45:
                merged[i] = (w, k + m)
                break
        else:
            merged.append((mpmath.mpc(v), m))
    return merged


def assert_block_spectrum(listing: list[dict], block: int, expected: list[tuple[mpmath.mpc, int]]) -> None:
    """The listed eigenvalues of ``block`` are exactly the expected values with their multiplicities."""
    entries = [e for e in listing if e["block"] == block]
    assert sum(e["multiplicity"] for e in entries) == sum(m for _, m in expected)
    for value, multiplicity in merge_expected(expected):
        found = [e for e in entries if complex_in(value, e)]
        assert sum(e["multiplicity"] for e in found) == multiplicity, (block, value, found)


@pytest.fixture(autouse=True)
def _mp_precision() -> None:
    mpmath.mp.dps = 60


Cell = tuple[tuple[int, int], ...]


def ring_cells(definition: Definition) -> list[Cell]:
    """The ring cells recorded in a scheme definition."""
    assert definition.patches is not None
    return [tuple((int(x), int(y)) for x, y in cell) for cell in definition.patches.ring_cells]


def derive_all(definition: Definition) -> RegularPieces:
    """A fresh (uncached) derivation of the checker's pieces over every ring cell."""
    pieces = RegularPieces(definition)
    for cell in ring_cells(definition):
        pieces.basis(cell)
    return pieces
