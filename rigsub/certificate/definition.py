"""A scheme at one valence as the certificate's definition: its refinement operator, regular stencils, and the
stated rows of S at the new points whose rules are not the regular ones (rigsub.kernel.model.Definition)."""

from __future__ import annotations

import dataclasses
from fractions import Fraction

from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, Exact
from rigsub.kernel.encoding import ExactValue
from rigsub.kernel.model import Definition, Patches, RowEntry, StatedRow, Tuning
from rigsub.kernel.vocabulary import Centre, Lattice, Template
from rigsub.subdivision.lattice import CENTER, UNIT, CenterKind, Label, LatticeKind
from rigsub.subdivision.matrix import SubdivisionMatrix, build_subdivision_matrix
from rigsub.subdivision.patches import PatchLayout
from rigsub.subdivision.rules import DualCentroid, DualSplit, Operator, PrimalSplit, SchemeRules

H = UNIT // 2


def exact_value(x: Exact) -> ExactValue:
    """A rational or an element of Q(zeta_N) in the certificate's exchange form."""
    if isinstance(x, Cyclo):
        return ExactValue(x.field.order, tuple(fmpq(c) for c in x.poly.coeffs()))
    return ExactValue.of_rational(fmpq(x))


def operator_of(rules: SchemeRules) -> tuple[str, dict[str, dict[str, ExactValue]]]:
    """The certificate's operator name and regular stencils for a rule set."""
    steps = rules.steps
    first = steps[0]
    if isinstance(first, PrimalSplit) and all(isinstance(s, DualCentroid) for s in steps[1:]) and len(steps) == 3:
        return "midpoint-triangle", {}
    if len(steps) != 1:
        raise ValueError(f"{rules.name}: no certificate operator for the steps {steps}")
    if isinstance(first, PrimalSplit) and rules.lattice is LatticeKind.TRIANGLE:
        vertex, edge = first.regular_vertex, first.edge
        return "primal-triangle", {
            "vertex": {"center": exact_value(vertex.center), "edge": exact_value(vertex.edge)},
            "edge": {"endpoint": exact_value(edge.endpoint), "wing": exact_value(edge.wing)},
        }
    if isinstance(first, PrimalSplit):
        vertex, edge = first.regular_vertex, first.edge
        assert first.face_corner is not None
        return "primal-quad", {
            "vertex": {
                "center": exact_value(vertex.center),
                "edge": exact_value(vertex.edge),
                "diagonal": exact_value(vertex.diagonal),
            },
            "edge": {"endpoint": exact_value(edge.endpoint), "wing": exact_value(edge.wing)},
            "face": {"corner": exact_value(first.face_corner)},
        }
    assert isinstance(first, DualSplit)
    w = first.regular_face.weights
    if w[1] != w[3]:
        raise ValueError(f"{rules.name}: the regular face rule is not reflection symmetric")
    return "dual-quad", {
        "face": {"corner": exact_value(w[0]), "adjacent": exact_value(w[1]), "opposite": exact_value(w[2])}
    }


def _regularised(rules: SchemeRules) -> SchemeRules | None:
    """The same rules with the regular rule also at the extraordinary element, when the operator defines one at any
    valence (primal and composite midpoint steps); None for dual faces (an n-gon has no regular face rule)."""
    steps: list[Operator] = []
    for op in rules.steps:
        if isinstance(op, PrimalSplit):
            steps.append(dataclasses.replace(op, extraordinary_vertex=op.regular_vertex))
        elif isinstance(op, DualSplit):
            return None
        else:
            steps.append(op)
    return dataclasses.replace(rules, steps=tuple(steps), tuning=())


def _stated_points(matrix: SubdivisionMatrix) -> list[Label]:
    """The new points of sector 0 (and the centre) whose rows of S are not those of the regular rules."""
    rules = matrix.rules
    if rules.center is CenterKind.FACE:
        return [(0, H, H)]
    points: list[Label] = [CENTER]
    regular = _regularised(rules)
    if regular is None or len(rules.steps) == 1:
        return points
    plain = build_subdivision_matrix(regular)
    for x, y in matrix.sector_labels:
        label = (0, x, y)
        mine = {matrix.labels[c]: w for c, w in matrix.rows[matrix.index[label]].items()}
        theirs = {plain.labels[c]: w for c, w in plain.rows[plain.index[label]].items()}
        if mine != theirs:
            points.append(label)
    return points


def _row_entries(matrix: SubdivisionMatrix, label: Label) -> tuple[RowEntry, ...]:
    """A row of S, with a weight shared by every sector at one chart point written once."""
    n = matrix.valence
    by_point: dict[tuple[int, int], dict[int, Exact]] = {}
    entries: list[RowEntry] = []
    for c, w in matrix.rows[matrix.index[label]].items():
        old = matrix.labels[c]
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


def scheme_definition(matrix: SubdivisionMatrix, layout: PatchLayout | None) -> Definition:
    """The exact rule set at one valence: what the checker rebuilds S from (the untuned rows plus the tuning)."""
    rules = matrix.rules
    base = matrix if not rules.tuning else build_subdivision_matrix(dataclasses.replace(rules, tuning=()))
    operator, regular = operator_of(rules)
    stated = tuple(
        StatedRow("centre" if p == CENTER else (p[1], p[2]), _row_entries(base, p)) for p in _stated_points(base)
    )
    patches = None
    if layout is not None:
        degree = (layout.degree,) if isinstance(layout.degree, int) else tuple(layout.degree)
        patches = Patches(Template(layout.template.value), degree, tuple(layout.ring_cells), 6)
    return Definition(
        name=rules.name,
        lattice=Lattice(rules.lattice.value),
        centre=Centre(rules.center.value),
        valence=rules.valence,
        radius=Fraction(rules.radius),
        operator=operator,
        regular=regular,
        extraordinary=stated,
        tuning=tuple(
            Tuning(t.block, tuple(exact_value(c) for c in t.target), tuple(exact_value(c) for c in t.image))
            for t in rules.tuning
        ),
        patches=patches,
    )


__all__ = ["exact_value", "operator_of", "scheme_definition"]
