"""How two exact rule sets differ, in a scheme designer's words: which rule or stencil, which weight, both values."""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from flint import arb, fmpq

from rigsub.kernel.balls import precision
from rigsub.kernel.boundary_model import BoundaryDefinition
from rigsub.kernel.encoding import ExactValue
from rigsub.kernel.model import Centred, Definition, RowEntry, StatedRow
from rigsub.schemes.file import NAMED_RULES, RULE_POINTS, WEIGHT_POINTS
from rigsub.subdivision.lattice import CENTER, UNIT

RULE_WORDS = {
    "vertex": "the extraordinary vertex rule",
    "edge": "the edge rule next to the extraordinary vertex",
    "face": "the face rule next to the extraordinary vertex",
    "ngon": "the n-gon rule",
}
"""The named rules of [extraordinary] (rigsub.schemes.file.NAMED_RULES) in words."""

NEIGHBOUR_WORDS = {"edge": "edge neighbour", "diagonal": "diagonal neighbour", "corner": "corner"}
"""The old points a named rule's weight multiplies (rigsub.schemes.file.WEIGHT_POINTS), in words."""

SCALARS = {
    "operator": "the refinement operator",
    "lattice": "the lattice",
    "centre": "the extraordinary element",
    "radius": "the radius of the neighbourhood",
}


def difference(recorded: Definition, built: Definition, source: str) -> str:
    """The first difference between the rules a certificate records and those ``source`` builds ('the file',
    "rigsub's rules"), named as a scheme file names it: '[extraordinary.vertex] (the extraordinary vertex rule)
    differs: its weight at the centre is 29/64 in the certificate, 5/8 in the file'. Exact values are compared;
    an irrational one is shown by a few digits of its real part (for reading only)."""
    for field, words in SCALARS.items():
        mine, theirs = getattr(recorded, field), getattr(built, field)
        if mine != theirs:
            return f"{words} differs: {_text(mine)} in the certificate, {_text(theirs)} in {source}"
    for stencil in sorted(set(recorded.regular) | set(built.regular)):
        mine_weights, theirs_weights = recorded.regular.get(stencil, {}), built.regular.get(stencil, {})
        if mine_weights != theirs_weights:
            key, mine, theirs = _first_difference(mine_weights, theirs_weights)
            return (
                f"the regular stencil [regular.{stencil}] differs: its weight '{key}' is {mine} in the certificate, "
                f"{theirs} in {source}"
            )
    if recorded.extraordinary != built.extraordinary:
        return _row_difference(recorded.extraordinary, built.extraordinary, built.operator, source)
    if recorded.tuning != built.tuning:
        blocks = sorted({t.block for t in set(recorded.tuning) ^ set(built.tuning)})
        return (
            f"the eigenvalue replacement (umlauf2005 Procedure 6.4) differs in block {', '.join(map(str, blocks))}: "
            f"{len(recorded.tuning)} replacement(s) in the certificate, {len(built.tuning)} in {source}"
        )
    if recorded.patches != built.patches:
        mine_patches = "none" if recorded.patches is None else recorded.patches.template.value
        theirs_patches = "none" if built.patches is None else built.patches.template.value
        return f"the polynomial pieces differ: {mine_patches} in the certificate, {theirs_patches} in {source}"
    if recorded.keeps != built.keeps:
        if recorded.keeps is None or built.keeps is None:
            having = "the certificate" if recorded.keeps is not None else source
            return f"the kept rules [keeps] differ: only {having} names rules whose eigenvectors are kept"
        return f"the kept rules [keeps] differ: {difference(recorded.keeps, built.keeps, source)}"
    if recorded.name != built.name:  # last: a name carries the parameters, whose rules are compared above
        return f"the scheme's name differs: {recorded.name} in the certificate, {built.name} in {source}"
    return "their canonical forms differ"


def boundary_difference(recorded: BoundaryDefinition, built: BoundaryDefinition, source: str) -> str:
    """The first difference between a boundary certificate's rules and those ``source`` builds: the rule family,
    the number of faces k, the corner angle, a weight of the family by its name (biermann-grundel-zorin2015 Fig. 2,
    Fig. 5), the tension s of (5.2) or the boundary claimed."""
    words = {
        "scheme": "the boundary rule family",
        "faces": "the number of faces k",
        "theta": "the corner angle / pi",
        "tension": "the tension s of (5.2)",
        "radius": "the radius of the neighbourhood",
        "claim": "the boundary claimed",
    }
    for field in ("scheme", "faces", "theta"):
        mine, theirs = getattr(recorded, field), getattr(built, field)
        if mine != theirs:
            return f"{words[field]} differs: {_text(mine)} in the certificate, {_text(theirs)} in {source}"
    for field in ("weights", "derived"):
        mine_weights, theirs_weights = getattr(recorded, field), getattr(built, field)
        if mine_weights != theirs_weights:
            key, mine, theirs = _first_difference(mine_weights, theirs_weights)
            return f"the weight '{key}' differs: {mine} in the certificate, {theirs} in {source}"
    for field in ("tension", "radius", "claim"):
        mine, theirs = getattr(recorded, field), getattr(built, field)
        if mine != theirs:
            return f"{words[field]} differs: {_text(mine)} in the certificate, {_text(theirs)} in {source}"
    return "their canonical forms differ"


def rule_words(point: Centred, operator: str) -> str:
    """The rule a stated row gives, as a scheme file names it: '[extraordinary.vertex] (the extraordinary vertex
    rule)' for the row of a named rule's point (rigsub.schemes.file.RULE_POINTS), else the [[extraordinary.rows]]
    entry of that point."""
    label = CENTER if point == "centre" else (0, *point)
    for rule in NAMED_RULES.get(operator, {}):
        if RULE_POINTS[rule] == label:
            return f"[extraordinary.{rule}] ({RULE_WORDS[rule]})"
    assert point != "centre"  # the centre's row is always a named rule's (vertex)
    return f"the row of the new point ({_lattice(point[0])}, {_lattice(point[1])}) ([[extraordinary.rows]])"


def _row_difference(recorded: tuple[StatedRow, ...], built: tuple[StatedRow, ...], operator: str, source: str) -> str:
    mine_rows, theirs_rows = {r.point: r for r in recorded}, {r.point: r for r in built}
    for point in [*theirs_rows, *(p for p in mine_rows if p not in theirs_rows)]:
        mine, theirs = mine_rows.get(point), theirs_rows.get(point)
        if mine == theirs:
            continue
        rule = rule_words(point, operator)
        if mine is None or theirs is None:
            having = "the certificate" if mine is not None else source
            return f"{rule}: only {having} states it (elsewhere the operator's regular rule applies)"
        if mine.row != theirs.row:
            where, mine_value, theirs_value = _first_difference(_weights(mine.row), _weights(theirs.row))
            return (
                f"{rule} differs: its weight at {where} is {mine_value} in the certificate, {theirs_value} in {source}"
            )
        return f"{rule} differs: its Fourier eigenvalues (the frequency form 'eigenvalues') differ"
    return "the stated rows differ"


def _weights(row: tuple[RowEntry, ...]) -> dict[str, ExactValue]:
    """A stated row's weights keyed by the old point each multiplies, in words."""
    return {_old_point(entry): entry.weight for entry in row}


def _old_point(entry: RowEntry) -> str:
    if entry.at == "centre":
        return "the centre"
    at = entry.at
    named = next((NEIGHBOUR_WORDS[k] for k, p in WEIGHT_POINTS.items() if p == at and k in NEIGHBOUR_WORDS), None)
    if named is not None:
        return f"every {named}" if entry.sector is None else f"{named} {entry.sector}"
    place = f"({_lattice(at[0])}, {_lattice(at[1])})"
    return f"{place} of every sector" if entry.sector is None else f"{place} of sector {entry.sector}"


def _first_difference(mine: Mapping[str, ExactValue], theirs: Mapping[str, ExactValue]) -> tuple[str, str, str]:
    """The first key whose value differs (a missing weight is 0) with both values as text."""
    zero = ExactValue.of_rational(fmpq(0))
    for key in [*theirs, *(k for k in mine if k not in theirs)]:
        if mine.get(key, zero) != theirs.get(key, zero):
            return key, _value(mine.get(key)), _value(theirs.get(key))
    raise ValueError("the weights do not differ")  # the callers compare them first


def _value(value: ExactValue | None) -> str:
    """An exact value for reading: a rational as it is, an element of Q(zeta_N) by its real part to 10 digits."""
    if value is None:
        return "absent (0)"
    rational = value.rational_value()
    if rational is not None:
        return str(rational)
    with precision(64):
        real = sum((arb(c) * (arb.pi() * 2 * k / value.order).cos() for k, c in enumerate(value.coeffs)), start=arb(0))
    return f"{real.mid().str(10, radius=False)}... (in Q(ζ_{value.order}))"


def _text(value: Any) -> str:
    if value is None:
        return "none"
    return str(getattr(value, "value", value))


def _lattice(units: int) -> str:
    return str(Fraction(units, UNIT))


__all__ = ["boundary_difference", "difference", "rule_words"]
