"""A scheme at one valence as the certificate's definition: its refinement operator, regular stencils, and the
stated rows of S at the new points whose rules are not the regular ones (rigsub.kernel.model.Definition)."""

from __future__ import annotations

from fractions import Fraction

from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, Exact
from rigsub.kernel.encoding import ExactValue
from rigsub.kernel.model import Circulant, Definition, Patches, RowEntry, StatedRow, Tuning
from rigsub.kernel.vocabulary import Centre, Lattice, Template
from rigsub.subdivision.lattice import CENTER
from rigsub.subdivision.patches import PatchLayout, ring_scale
from rigsub.subdivision.rules import Row, Rules


def exact_value(x: Exact) -> ExactValue:
    """A rational or an element of Q(zeta_N) in the certificate's exchange form."""
    if isinstance(x, Cyclo):
        return ExactValue(x.field.order, tuple(fmpq(c) for c in x.poly.coeffs()))
    return ExactValue(1, (x if type(x) is fmpq else fmpq(x),))


def _row_entries(row: Row, n: int) -> tuple[RowEntry, ...]:
    """A stated row, with a weight shared by every sector at one chart point written once."""
    by_point: dict[tuple[int, int], dict[int, Exact]] = {}
    entries: list[RowEntry] = []
    for old, w in row.items():
        if old == CENTER:
            entries.append(RowEntry("centre", None, exact_value(w)))
        else:
            by_point.setdefault((old[1], old[2]), {})[old[0]] = w
    for point in sorted(by_point):
        weights = by_point[point]
        values = list(weights.values())
        if len(weights) == n and all(v == values[0] for v in values[1:]):
            entries.append(RowEntry(point, None, exact_value(values[0])))
        else:
            entries.extend(RowEntry(point, k, exact_value(weights[k])) for k in sorted(weights))
    return tuple(entries)


def _trimmed(cosines: tuple[fmpq, ...]) -> tuple[fmpq, ...]:
    """Cosine coefficients without trailing zeros beyond the first (their canonical form: the same rule)."""
    end = len(cosines)
    while end > 1 and cosines[end - 1] == 0:
        end -= 1
    return cosines[:end]


def _stated_rows(rules: Rules, compact: bool) -> tuple[StatedRow, ...]:
    """The stated rows in their canonical order (the centre, then by point; rigsub.kernel.model.canonical_definition),
    circulant parts in frequency form (``compact``: O(d) rationals each, ordered by point) or as their n weights."""
    n = rules.valence
    if not compact:
        rows = rules.stated_rows()
        stated = [
            StatedRow("centre" if p == CENTER else (p[1], p[2]), _row_entries(rows[p], n)) for p, _ in rules.stated
        ]
    else:
        parts: dict[object, list[Circulant]] = {}
        for part in rules.circulant:
            parts.setdefault(part.point, []).append(Circulant(part.at, part.rule.fixed, _trimmed(part.rule.cosines)))
        stated = [
            StatedRow(
                "centre" if p == CENTER else (p[1], p[2]),
                _row_entries(dict(row), n),
                tuple(sorted(parts.get(p, ()), key=lambda c: c.at)),
            )
            for p, row in rules.stated
        ]
    return tuple(sorted(stated, key=lambda r: (0, 0, 0) if r.point == "centre" else (1, *r.point)))


def compact_form(rules: Rules) -> bool:
    """Whether the definition records the rules' circulant parts in frequency form: when there are any, and no tuning
    or kept rules (the checker recomputes a tuned definition's rows densely, so it reads them densely)."""
    return bool(rules.circulant) and not rules.tuning and rules.keeps is None


def scheme_definition(
    rules: Rules, layout: PatchLayout | None, scale: int | None = None, compact: bool | None = None
) -> Definition:
    """The exact rule set at one valence: what the checker rebuilds S from (operator, regular stencils, stated
    rows, the tuning applied on top, and the rules whose eigenvectors they keep), with the pieces' layout over the
    ring 2^k Omega of the smallest k whose refined templates have regular rows (rigsub.subdivision.patches.ring_scale)
    for the rules the map is proved on: the kept rules' when there are any (the kept definition records the same
    ring); Omega when there is none. Circulant parts of stated rows are recorded in frequency form when ``compact``
    (by default ``compact_form(rules)``), else as their n weights (the form of certificates written before it)."""
    stated = _stated_rows(rules, compact_form(rules) if compact is None else compact and compact_form(rules))
    regular = {name: {k: exact_value(w) for k, w in weights} for name, weights in rules.regular}
    patches = None
    if layout is not None:
        degree = (layout.degree,) if isinstance(layout.degree, int) else tuple(layout.degree)
        if scale is None:
            scale = ring_scale(rules if rules.keeps is None else rules.keeps, layout)
        ring = layout.at_scale(scale).ring_cells if scale is not None else layout.ring_cells
        patches = Patches(Template(layout.template.value), degree, tuple(ring), 6)
    return Definition(
        name=rules.name,
        lattice=Lattice(rules.lattice.value),
        centre=Centre(rules.center.value),
        valence=rules.valence,
        radius=Fraction(rules.radius),
        operator=rules.operator,
        regular=regular,
        extraordinary=stated,
        tuning=tuple(
            Tuning(t.block, tuple(exact_value(c) for c in t.target), tuple(exact_value(c) for c in t.image))
            for t in rules.tuning
        ),
        patches=patches,
        keeps=None if rules.keeps is None else scheme_definition(rules.keeps, layout, scale, compact=False),
    )


__all__ = ["compact_form", "exact_value", "scheme_definition"]
