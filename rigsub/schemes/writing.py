"""Scheme files written from exact rules at one valence (``rigsub tune --out``): every weight an exact expression,
every stated row a table, the kept rules in [keeps]; the text is read back, so it passes every load-time check.

A real weight x of Q(zeta_N), held as sum_e a_e zeta^e (e < phi(N)), is written as sum_e a_e cos(2 pi e/N) (x is
its own real part), the terms of one angle merged: exact, and parsed back to x by rigsub.schemes.expressions.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from math import gcd
from typing import Any

import tomli_w
from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, Exact
from rigsub.kernel.errors import SchemeError
from rigsub.schemes.file import FileScheme, point_text, read_spec
from rigsub.subdivision.lattice import CENTER, UNIT, Label
from rigsub.subdivision.operators import OPERATORS
from rigsub.subdivision.rules import Row, Rules


def exact_text(x: Exact) -> str:
    """A real exact value as an expression of the scheme-file format (rationals as P/Q, cyclotomic elements as sums
    of rational multiples of cos(2 pi k/N))."""
    if not isinstance(x, Cyclo):
        return str(x)
    if not x.is_real():
        raise SchemeError(f"the weight {x.ball()} is not real")
    order = x.field.order
    terms: dict[int, fmpq] = {}
    for e, c in enumerate(x.poly.coeffs()):
        if c != 0:
            k = min(e % order, -e % order)
            terms[k] = terms.get(k, fmpq(0)) + fmpq(c)
    parts = []
    for k in sorted(terms):
        c = terms[k]
        if c == 0:
            continue
        if k == 0:
            parts.append(str(c))
            continue
        g = gcd(2 * k, order)
        angle = f"{2 * k // g}*pi/{order // g}" if 2 * k // g != 1 else f"pi/{order // g}"
        parts.append(f"{c}*cos({angle})" if c != 1 else f"cos({angle})")
    return " + ".join(parts).replace("+ -", "- ") or "0"


def _units(v: int) -> str:
    return str(Fraction(v, UNIT))


def _weights(row: Row, n: int, centre_row: bool) -> dict[str, str]:
    """A row as the weights table of a stated row: a weight the same at a point of every sector once ('x, y'), the
    others per sector ('k: x, y')."""
    by_point: dict[tuple[int, int], dict[int, Exact]] = {}
    out: dict[str, str] = {}
    for label, w in row.items():
        if label == CENTER:
            out["center"] = exact_text(w)
        else:
            by_point.setdefault((label[1], label[2]), {})[label[0]] = w
    for (x, y), weights in sorted(by_point.items(), key=lambda item: (item[0][0] + item[0][1], item[0][1])):
        values = list(weights.values())
        point = f"{_units(x)}, {_units(y)}"
        if len(weights) == n and all(v == values[0] for v in values[1:]):
            out[point] = exact_text(values[0])
        elif centre_row:
            raise SchemeError("the centre's row is not rotation invariant")
        else:
            out.update({f"{k}: {point}": exact_text(weights[k]) for k in sorted(weights)})
    return out


def _rows(rows: Mapping[Label, Row], n: int) -> list[dict[str, Any]]:
    """The stated rows, one of each mirror pair (x >= y): the reader states the mirror image (y, x) itself."""
    out = []
    for label in sorted(rows, key=lambda p: (-1, 0) if p == CENTER else (p[1] + p[2], p[2])):
        if label != CENTER and label[1] < label[2]:
            continue
        out.append({"point": point_text(label), "weights": _weights(rows[label], n, label == CENTER)})
    return out


def rules_file(name: str, description: str, rules: Rules, pieces: bool) -> str:
    """The canonical text of a scheme file holding ``rules`` at their valence only, with their kept rules in
    [keeps]; ``pieces``: whether the Bézier pieces of the regular stencils are used (else ``patches = "none"``)."""
    op = OPERATORS[rules.operator]
    data: dict[str, Any] = {
        "name": name,
        "description": description,
        "lattice": op.lattice.value,
        "refinement": op.refinement,
        "valence": rules.valence,
    }
    if Fraction(rules.radius) != op.default_radius:
        data["radius"] = str(Fraction(rules.radius))
    if not pieces:
        data["patches"] = "none"
    if rules.regular:
        data["regular"] = {stencil: {k: str(w) for k, w in weights} for stencil, weights in rules.regular}
    data["extraordinary"] = {"rows": _rows(rules.stated_rows(), rules.valence)}
    if rules.keeps is not None:
        data["keeps"] = {"name": rules.keeps.name, "rows": _rows(rules.keeps.stated_rows(), rules.valence)}
    spec = read_spec(tomli_w.dumps(data), f"the tuned rules '{name}'")
    FileScheme(spec)
    return spec.text()
