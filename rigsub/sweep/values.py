"""The stored enclosures of a row (λ, μ, p*) as decimal balls, the spectral gap λ − μ as an exact decimal ball, balls
rounded outward to a readable length, and which rows were the first task of their worker (their time includes the
worker's start-up)."""

from __future__ import annotations

import json
from decimal import ROUND_CEILING, ROUND_HALF_EVEN, Decimal, Inexact, localcontext

from rigsub.kernel.errors import RigsubError
from rigsub.sweep.store import Row

Ball = dict[str, str]
"""A decimal ball {"mid", "rad"}: the value lies in [mid − rad, mid + rad] (kernel.balls.ball_to_json)."""

Value = Ball | str | None
"""A stored enclosure: a ball, "inf" (p* of bounded curvature) or None (not computed)."""

Key = tuple[str, str, int]
"""(scheme, parameters, valence): a row of the newest results."""


def stored(row: Row, name: str) -> Value:
    """The stored ``lambda``, ``mu`` or ``p_star`` of a row, as written by the sweep (decimal strings, exact);
    RigsubError naming the row and the column when the store holds anything else (a damaged store)."""
    text = {"lambda": row.lambda_, "mu": row.mu, "p_star": row.p_star}[name]
    if text is None:
        return None
    try:
        data = json.loads(text)
        if data is None or data == "inf":
            return data
        if isinstance(data, dict) and set(data) == {"mid", "rad"} and all(isinstance(v, str) for v in data.values()):
            mid, rad = Decimal(data["mid"]), Decimal(data["rad"])
            if mid.is_finite() and rad.is_finite() and rad >= 0:
                return data
    except (ValueError, ArithmeticError):
        pass
    params = f" {row.params}" if row.params not in ("", "{}") else ""
    raise RigsubError(
        f"the store's row {row.scheme}{params} n={row.valence} holds a malformed {name} ({text[:40]!r}; a ball "
        '{"mid", "rad"} of decimals, "inf" or null is accepted): the store is damaged'
    )


def gap(row: Row) -> Ball | None:
    """An enclosure of λ − μ from the stored balls: midpoint mid(λ) − mid(μ), radius rad(λ) + rad(μ), both computed
    exactly in decimal (an inexact step raises), so it contains every difference of the two enclosed values
    (umlauf2000 Thm 3.1 asks λ > μ). None where either is not computed."""
    lam, mu = stored(row, "lambda"), stored(row, "mu")
    if not isinstance(lam, dict) or not isinstance(mu, dict):
        return None
    digits = sum(len(s) for b in (lam, mu) for s in b.values())
    with localcontext() as context:
        context.prec = 2 * digits + 10
        context.traps[Inexact] = True
        mid = Decimal(lam["mid"]) - Decimal(mu["mid"])
        rad = Decimal(lam["rad"]) + Decimal(mu["rad"])
        return {"mid": _text(mid), "rad": _text(rad)}


READABLE_DIGITS = 40
"""Significant digits of a midpoint in the report (the store keeps every digit)."""


def readable(value: Value, digits: int = READABLE_DIGITS) -> Value:
    """A ball with its midpoint rounded to ``digits`` significant digits and its radius widened by the rounding
    error, then rounded up to two significant digits: the new ball contains the old one (|x − m'| ≤ |x − m| +
    |m − m'|), so it still encloses the value. "inf" and None are returned as they are."""
    if not isinstance(value, dict):
        return value
    mid, rad = Decimal(value["mid"]), Decimal(value["rad"])
    if len(mid.as_tuple().digits) <= digits:
        return value
    with localcontext() as context:
        context.prec = digits
        context.rounding = ROUND_HALF_EVEN
        short = +mid
    with localcontext() as context:
        context.prec = 2 * len(value["mid"]) + len(value["rad"]) + 10
        context.traps[Inexact] = True
        wide = rad + abs(mid - short)
        with localcontext() as upward:
            upward.prec = 2
            upward.rounding = ROUND_CEILING
            upward.traps[Inexact] = False
            wide = +wide
        return {"mid": _text(short), "rad": _text(wide)}


def _text(value: Decimal) -> str:
    """A decimal in Python's shortest exact spelling ('0.125', '2.2e-39'), normalised in the caller's context (whose
    precision must hold every digit)."""
    if value == 0:
        return "0"
    text = str(value.normalize()).lower()
    return text.replace("e+", "e")


def warm_ups(rows: dict[Key, Row]) -> set[Key]:
    """The rows that were the first task of their worker process: its earliest result, ties broken by the largest
    valence (the sweep starts the largest valences first, sweep.engine.pending), so their time includes the worker's
    start-up (imports, caches). Rows of tasks whose worker died (worker '-') are none."""
    first: dict[str, tuple[str, int, Key]] = {}
    for key, row in rows.items():
        if row.worker == "-":
            continue
        rank = (row.created, -row.valence, key)
        if row.worker not in first or rank < first[row.worker]:
            first[row.worker] = rank
    return {key for _, _, key in first.values()}


def as_float(value: Value) -> tuple[float | None, float, bool]:
    """(midpoint, radius, infinite) of a stored value, as floats for drawing only."""
    if value is None:
        return None, 0.0, False
    if isinstance(value, str):
        return None, 0.0, value == "inf"
    return float(Decimal(value["mid"])), float(Decimal(value["rad"])), False
