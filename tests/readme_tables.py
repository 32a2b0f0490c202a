"""The README's table of the tuned Loop n = 5 stencils (goal shape), generated from the tuned scheme file."""

from __future__ import annotations

import tomllib

from flint import arb

import rigsub
from rigsub.kernel.balls import precision
from rigsub.schemes.expressions import parse_expression

NEIGHBOURS = 5


def _cell(text: str) -> str:
    with precision(64):
        value = arb(parse_expression(text, "weight").value_in(NEIGHBOURS, NEIGHBOURS, None, {}).ball().real)
    return f"`{text}` ({value.mid().str(4, radius=False)})"


def loop_5_shape_table() -> str:
    """One line per stated row of sector 0 (the mirror image (1, 2) of (2, 1) is implied): its weight at the centre,
    at the centre's neighbours v_0..v_4 (old point 'k: 1, 0'), and its other weights (the regular ones, unchanged)."""
    text = rigsub.tune("loop", NEIGHBOURS, goal="shape").text
    rows = tomllib.loads(text)["extraordinary"]["rows"]
    head = "| new point | centre | " + " | ".join(f"v{k}" for k in range(NEIGHBOURS)) + " | other old points |"
    lines = [head, "|" + "---|" * (NEIGHBOURS + 3)]
    for row in rows:
        weights = dict(row["weights"])
        centre = weights.pop("center", "0")
        every = weights.pop("1, 0", "0")
        ring = [weights.pop(f"{k}: 1, 0", every) for k in range(NEIGHBOURS)]
        rest = ", ".join(f"`{v}` at ({k})" for k, v in weights.items()) or "-"
        cells = [f"({row['point']})", _cell(centre) if centre != "0" else "0", *map(_cell, ring), rest]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
