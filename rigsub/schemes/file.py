"""Scheme files: a subdivision scheme as TOML data of exact expressions, checked completely when it is read.

The format (README, "Verify your own scheme", has the reference of every key) names a lattice and a kind of
refinement (together: a refinement operator of rigsub.subdivision.operators), its regular stencils, exact
parameters, and the rules at the new points next to the extraordinary vertex or face. Every number is an exact
expression (rigsub.schemes.expressions) in the valence n, the neighbour index j (in per-neighbour weights) and the
parameters; a weight may take other expressions at some valences ("n=3") or neighbours ("j=0").

Reading a file checks, before any work, each failure a one-line ``SchemeError`` naming the key: the TOML (line and
column), every key (unknown ones are listed with the accepted ones), every expression (key and column), the
operator, that the regular weights are rational and the same at every valence, that each stencil's weights sum to
1 (affine invariance), that every rule is symmetric under the rotation and the reflection of the neighbourhood,
that the regular stencils converge (``regular_convergence``: contractive difference schemes, umlauf2005 Thm 2.3),
and, at the valences ``CHECKED_VALENCES``, that the rules build an exact subdivision matrix (invariant
neighbourhood, rows summing to 1, rotation and reflection symmetric). Every other valence is checked the same way
when its rules are built, before its matrix is.
"""

from __future__ import annotations

import hashlib
import re
import tomllib
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache
from pathlib import Path
from typing import Any

import tomli_w
from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, Exact, exact_is_zero, simplify
from rigsub.kernel.errors import RigsubError, SchemeError, did_you_mean
from rigsub.schemes.base import Parameter, Scheme, exact_parameter
from rigsub.schemes.expressions import RESERVED, Expression, ExpressionError, dependency_order, parse_expression
from rigsub.subdivision.circulant import Circulant, CirculantRule
from rigsub.subdivision.differences import regular_convergence
from rigsub.subdivision.lattice import CENTER, UNIT, CenterKind, Charts, Label, in_units
from rigsub.subdivision.matrix import build_subdivision_matrix
from rigsub.subdivision.operators import OPERATORS, Operator
from rigsub.subdivision.patches import LOOP_RING, QUAD_RING, PatchLayout, Template, derive_patch_basis
from rigsub.subdivision.rules import Row, Rules, Stencils, stated, stencils

MAX_FILE_BYTES = 64 << 20
"""A scheme file is read only up to this size."""
MAX_ROWS = 64
"""Stated rows in [[extraordinary.rows]]."""
MAX_CASES = 64
"""Cases ("n=K", "j=K") of one value."""
MAX_VALENCE = 100_000
"""The largest valence a file may restrict itself to (rigsub.options.MAX_VALENCE)."""
MAX_RADIUS = Fraction(6)
"""The largest neighbourhood radius (lattice units): S has about 2 radius^2 n rows."""
CHECKED_VALENCES = range(3, 9)
"""The valences at which reading a file builds and checks the exact subdivision matrix."""

H = UNIT // 2
NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._+-]{0,63}")
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_VALENCE_CASE = re.compile(r"n\s*=\s*([0-9]{1,6})")
_NEIGHBOUR_CASE = re.compile(r"j\s*=\s*(-?[0-9]{1,6})")
_POINT = re.compile(r"\s*(?:(-?[0-9]{1,6})\s*:\s*)?([^,:]+?)\s*,\s*([^,:]+?)\s*")
_COORDINATE = re.compile(r"[0-9]{1,4}(?:/[0-9]{1,4})?|[0-9]{0,4}\.[0-9]{1,4}")

PATCHES: dict[str, PatchLayout] = {
    "primal-triangle": PatchLayout(Template.BOX_222, 4, LOOP_RING),
    "primal-quad": PatchLayout(Template.BICUBIC, (3, 3), QUAD_RING),
    "dual-quad": PatchLayout(Template.BIQUADRATIC_DUAL, (2, 2), QUAD_RING),
}
"""The polynomial pieces of each operator's box-spline stencils (Loop, Catmull–Clark, Doo–Sabin): used by the
Bézier methods when the regular stencils are those pieces' (``patches = "auto"``)."""

NAMED_RULES: dict[str, dict[str, tuple[str, ...]]] = {
    "primal-triangle": {"vertex": ("center", "edge"), "edge": ("center", "edge")},
    "primal-quad": {
        "vertex": ("center", "edge", "diagonal"),
        "edge": ("center", "edge", "diagonal"),
        "face": ("center", "edge", "diagonal"),
    },
    "dual-quad": {"ngon": ("corner", "eigenvalues")},
    "midpoint-triangle": {},
}
"""The tables of [extraordinary] per operator and the weights each reads (besides ``rows``). The n-gon rule takes
either its weights (``corner``, per corner j) or, in frequency form, its Fourier eigenvalues (``eigenvalues``: 'j=K'
the eigenvalue at the frequencies +-K, ``default`` at every other; rational, rigsub.subdivision.circulant)."""

FREQUENCY_RULES = {"eigenvalues": "corner"}
"""Keys stating a named rule in frequency form, with the key of the weights they replace."""

RULE_POINTS: dict[str, Label] = {"vertex": CENTER, "edge": (0, UNIT, 0), "face": (0, UNIT, UNIT), "ngon": (0, H, H)}
"""The new point each named rule gives the row of: the extraordinary vertex, the new point on the edge from it to
neighbour 0, the new point of its face 0 (between neighbours 0 and 1), the n-gon's new point next to corner 0."""

WEIGHT_POINTS: dict[str, tuple[int, int] | None] = {
    "center": None,
    "edge": (UNIT, 0),
    "diagonal": (UNIT, UNIT),
    "corner": (H, H),
}
"""The old points a named rule's weight multiplies: the centre, edge neighbour j, diagonal neighbour j (the far
corner of face j, between edge neighbours j and j + 1), corner j of the n-gon."""

REQUIRED_RULE = {"primal": "vertex", "dual": "ngon"}
"""The rule a refinement needs at the extraordinary element (the operator has none there)."""

TOP_KEYS = (
    "name",
    "description",
    "lattice",
    "refinement",
    "radius",
    "patches",
    "parameters",
    "regular",
    "extraordinary",
    "valence",
    "keeps",
)


def radius_floor(op: Operator) -> Fraction:
    """The smallest radius a scheme file may state for an operator: its own, whose neighbourhood holds every control
    point of the pieces over the ring Omega (umlauf2000 §2-3: S must act on all of them)."""
    return op.default_radius


class _Float:
    """A TOML float, kept as its text only to say where it is: floats are refused (their exact spelling is not
    part of TOML's data model, so other tools would not keep it)."""

    def __init__(self, text: str) -> None:
        self.text = text


# ---------------------------------------------------------------------------------------------------- values


@dataclass(frozen=True)
class Value:
    """An exact value of a scheme file: an expression, replaced by other expressions at some valences ('n=K') or,
    in a per-neighbour weight, at some neighbours ('j=K', K mod n; a valence case replaces the whole value)."""

    key: str
    default: Expression
    valences: tuple[tuple[int, Expression], ...] = ()
    neighbours: tuple[tuple[int, Expression], ...] = ()

    def names(self) -> frozenset[str]:
        """The variables any of its expressions uses (n, j, parameters)."""
        out = set(self.default.names())
        for _, expression in (*self.valences, *self.neighbours):
            out |= expression.names()
        return frozenset(out)

    def expression(self, n: int, j: int | None) -> Expression:
        """The expression that applies at valence n and neighbour j."""
        for valence, expression in self.valences:
            if valence == n:
                return expression
        if j is not None:
            chosen = [(k, e) for k, e in self.neighbours if k % n == j % n]
            if len({e.canonical() for _, e in chosen}) > 1:
                first, second = chosen[0][0], chosen[1][0]
                raise SchemeError(
                    f"{self.key}: the cases 'j={first}' and 'j={second}' both name neighbour {j % n} at n = {n} "
                    "with different expressions"
                )
            if chosen:
                return chosen[0][1]
        return self.default

    def evaluate(self, n: int, j: int | None, parameters: Mapping[str, Exact]) -> Exact:
        """The exact value at valence n (neighbour j), with the parameters' values at n."""
        return simplify(self.expression(n, j).evaluate(n, j, parameters))

    def weight(self, n: int, j: int | None, parameters: Mapping[str, Exact]) -> Exact:
        """The value as a weight of S at valence n: exactly an element of Q(zeta_n) (rational or not), the field
        of S's Fourier blocks; SchemeError naming the key when it is not in that field."""
        return simplify(self.expression(n, j).value_in(n, n, j, parameters))

    def data(self) -> str | dict[str, str]:
        """The canonical TOML value: the expression's canonical text, or a table of cases."""
        if not self.valences and not self.neighbours:
            return self.default.canonical()
        table = {"default": self.default.canonical()}
        table.update({f"n={k}": e.canonical() for k, e in self.valences})
        table.update({f"j={k}": e.canonical() for k, e in self.neighbours})
        return table

    def text(self) -> str:
        """One line for tables and parameter lists."""
        data = self.data()
        if isinstance(data, str):
            return data
        return ", ".join(f"{k}: {v}" for k, v in data.items())


# ---------------------------------------------------------------------------------------------------- rows


@dataclass(frozen=True)
class Term:
    """One weight of a stated row: at the centre (``point`` None), at ``point`` of every sector j (``sector``
    None; the value may use j), or at ``point`` of one sector (taken mod n)."""

    key: str
    point: tuple[int, int] | None
    sector: int | None
    value: Value


@dataclass(frozen=True)
class RowRule:
    """The row of S at one new point of sector 0 (or the centre), from its terms."""

    key: str
    point: Label
    terms: tuple[Term, ...]
    eigenvalues: Value | None = None
    """The rule in frequency form (an n-gon rule: its Fourier eigenvalues), its weights at the corners (H, H)."""

    def circulant(self, n: int, parameters: Mapping[str, Exact]) -> Circulant | None:
        """The rule's part in frequency form at valence n: the cosine series whose transform is the 'j=K' case at
        the frequencies +-K and ``default`` elsewhere; SchemeError when a value is not rational or two frequencies
        coincide modulo n (n <= 2K)."""
        value = self.eigenvalues
        if value is None:
            return None
        where = value.key
        if "j" in value.names():
            raise SchemeError(f"{where}: an eigenvalue is a number for each frequency, not an expression in j")
        generic = _rational_eigenvalue(value, n, None, parameters)
        cases = {k: _rational_eigenvalue(value, n, k, parameters) for k, _ in value.neighbours}
        if any(k < 0 for k in cases):
            raise SchemeError(f"{where}: the frequencies 'j=K' are K >= 0 (K names the frequencies +-K)")
        top = max(cases, default=0)
        if n <= 2 * top:
            raise SchemeError(f"{where}: the frequencies +-{top} coincide with others modulo n = {n} (n > {2 * top})")
        return Circulant(self.point, (H, H), CirculantRule.from_eigenvalues(generic, cases))

    def row(self, n: int, parameters: Mapping[str, Exact]) -> tuple[Row, dict[Label, str]]:
        """The exact row at valence n and which key gave each old point its weight (zero weights dropped);
        SchemeError when two terms name the same old point."""
        row: Row = {}
        origin: dict[Label, str] = {}
        for term in self.terms:
            if term.point is None:
                placed = [(CENTER, term.value.weight(n, None, parameters))]
            elif term.sector is None:
                placed = [((j, *term.point), term.value.weight(n, j, parameters)) for j in range(n)]
            else:
                placed = [((term.sector % n, *term.point), term.value.weight(n, None, parameters))]
            for label, weight in placed:
                if label in origin:
                    raise SchemeError(
                        f"{self.key}: '{origin[label]}' and '{term.key}' both give a weight to {describe(label)} "
                        f"at n = {n}"
                    )
                origin[label] = term.key
                if not exact_is_zero(weight):
                    row[label] = weight
        return row, origin


def _rational_eigenvalue(value: Value, n: int, j: int | None, parameters: Mapping[str, Exact]) -> fmpq:
    x = value.evaluate(n, j, parameters)
    if not isinstance(x, fmpq):
        shown = "default" if j is None else f"j={j}"
        raise SchemeError(f"{value.key}: the eigenvalue '{shown}' is {_show(x)} at n = {n}, not rational")
    return x


def describe(label: Label) -> str:
    """An old point in the words of the format: the centre, (sector: x, y) in lattice units."""
    if label == CENTER:
        return "the centre"
    s, x, y = label
    return f"({s}: {_unit(x)}, {_unit(y)})"


def _unit(v: int) -> str:
    return str(Fraction(v, UNIT))


def _show(x: Exact) -> str:
    if isinstance(x, Cyclo):
        return f"{x.ball().real.mid().str(8, radius=False)} (irrational)"
    return str(x)


# ---------------------------------------------------------------------------------------------------- the spec


@dataclass(frozen=True)
class KeptRules:
    """[keeps]: the rules (same lattice, refinement, regular stencils, radius and parameters) whose dominant and
    subdominant eigenvectors the file's rules keep -- the rules a tuning started from (umlauf2005 Procedure 6.4)."""

    name: str
    named: tuple[tuple[str, tuple[tuple[str, Value], ...]], ...]
    rows: tuple[tuple[Label, tuple[tuple[str, Value], ...]], ...]
    rules: tuple[RowRule, ...] = field(compare=False)

    def data(self) -> dict[str, Any]:
        """The canonical TOML table [keeps]: the kept rules' name, named stencils and rows (what reading gives back)."""
        return {"name": self.name, **_extraordinary_data(self.named, self.rows)}


def _extraordinary_data(
    named: tuple[tuple[str, tuple[tuple[str, Value], ...]], ...],
    rows: tuple[tuple[Label, tuple[tuple[str, Value], ...]], ...],
) -> dict[str, Any]:
    data: dict[str, Any] = {name: {k: v.data() for k, v in weights} for name, weights in named}
    if rows:
        data["rows"] = [
            {"point": point_text(point), "weights": {k: v.data() for k, v in weights}} for point, weights in rows
        ]
    return data


@dataclass(frozen=True)
class SchemeSpec:
    """A scheme file read and checked: its keys' values, exact and parsed (valence-independent checks done)."""

    origin: str
    name: str
    description: str
    operator: str
    radius: Fraction
    radius_given: bool
    patches: str
    parameters: tuple[tuple[str, Value], ...]
    regular: tuple[tuple[str, tuple[tuple[str, Value], ...]], ...]
    named: tuple[tuple[str, tuple[tuple[str, Value], ...]], ...]
    rows: tuple[tuple[Label, tuple[tuple[str, Value], ...]], ...]
    rules: tuple[RowRule, ...] = field(compare=False)
    valence: int | None = None
    """The only valence the rules hold at (a tuned file's), or None."""
    keeps: KeptRules | None = None

    @property
    def op(self) -> Operator:
        """The refinement operator the file names (its ``refinement``), from the producer's registry."""
        return OPERATORS[self.operator]

    def data(self) -> dict[str, Any]:
        """The canonical TOML data: what ``text`` writes and reading it gives back."""
        op = self.op
        data: dict[str, Any] = {"name": self.name}
        if self.description:
            data["description"] = self.description
        data["lattice"] = op.lattice.value
        data["refinement"] = op.refinement
        if self.valence is not None:
            data["valence"] = self.valence
        if self.radius_given:
            data["radius"] = str(self.radius)
        if self.patches != "auto":
            data["patches"] = self.patches
        if self.parameters:
            data["parameters"] = {name: value.data() for name, value in self.parameters}
        if self.regular:
            data["regular"] = {name: {k: v.data() for k, v in weights} for name, weights in self.regular}
        extraordinary = _extraordinary_data(self.named, self.rows)
        if extraordinary:
            data["extraordinary"] = extraordinary
        if self.keeps is not None:
            data["keeps"] = self.keeps.data()
        return data

    def text(self) -> str:
        """The canonical text of the file (comments, spacing, key order and expression spelling normalised)."""
        return tomli_w.dumps(self.data())


def point_text(label: Label) -> str:
    """'center' or 'x, y' (lattice units) of a sector-0 point."""
    if label == CENTER:
        return "center"
    return f"{_unit(label[1])}, {_unit(label[2])}"


class _Reader:
    """Reads the TOML data of one file into a SchemeSpec; every error names the file and the key."""

    def __init__(self, origin: str) -> None:
        self.origin = origin

    def fail(self, message: str) -> SchemeError:
        return SchemeError(f"{self.origin}: {message}")

    def table(self, raw: object, key: str, accepted: Collection[str] | None) -> dict[str, Any]:
        if not isinstance(raw, dict):
            raise self.fail(f"{key}: expected a table, got {_kind(raw)}")
        if accepted is not None:
            for name in raw:
                if name not in accepted:
                    listed = ", ".join(accepted) if accepted else "none"
                    raise self.fail(f"{key}: unknown key '{name}' (accepted: {listed})")
        return raw

    def string(self, raw: object, key: str) -> str:
        if isinstance(raw, _Float):
            raise self.fail(self.float_message(key, raw))
        if not isinstance(raw, str):
            raise self.fail(f"{key}: expected a string, got {_kind(raw)}")
        return raw

    def float_message(self, key: str, raw: _Float) -> str:
        return (
            f"{key}: {raw.text} is a TOML float, whose exact value TOML does not keep "
            f'(accepted: an exact expression in a string, e.g. "{raw.text}", or an integer)'
        )

    def expression(self, raw: object, key: str, parameters: Collection[str], per_neighbour: bool) -> Expression:
        if isinstance(raw, _Float):
            raise self.fail(self.float_message(key, raw))
        if isinstance(raw, bool) or not isinstance(raw, (str, int)):
            raise self.fail(f"{key}: expected an exact expression (a string) or an integer, got {_kind(raw)}")
        try:
            return parse_expression(str(raw), key, parameters, allow_j=per_neighbour)
        except ExpressionError as err:
            raise self.fail(str(err)) from None

    def value(self, raw: object, key: str, parameters: Collection[str], per_neighbour: bool) -> Value:
        if not isinstance(raw, dict):
            return Value(key, self.expression(raw, key, parameters, per_neighbour))
        accepted = "default, n=K (K >= 3)" + (", j=K" if per_neighbour else "")
        if "default" not in raw:
            raise self.fail(f"{key}: a table of cases needs 'default' (accepted keys: {accepted})")
        if len(raw) > MAX_CASES + 1:
            raise self.fail(f"{key}: {len(raw) - 1} cases (at most {MAX_CASES} are accepted)")
        valences: list[tuple[int, Expression]] = []
        neighbours: list[tuple[int, Expression]] = []
        for name, item in raw.items():
            if name == "default":
                continue
            at_valence = _VALENCE_CASE.fullmatch(name)
            at_neighbour = _NEIGHBOUR_CASE.fullmatch(name)
            if at_valence and int(at_valence.group(1)) >= 3:
                case = (int(at_valence.group(1)), self.expression(item, f"{key}.{name}", parameters, per_neighbour))
                if any(k == case[0] for k, _ in valences):
                    raise self.fail(f"{key}: the case n={case[0]} is given twice")
                valences.append(case)
            elif at_neighbour and per_neighbour:
                k = int(at_neighbour.group(1))
                if any(m == k for m, _ in neighbours):
                    raise self.fail(f"{key}: the case j={k} is given twice")
                neighbours.append((k, self.expression(item, f"{key}.{name}", parameters, per_neighbour)))
            else:
                if at_neighbour:
                    raise self.fail(
                        f"{key}: the case '{name}' names a neighbour, but this value is not a per-neighbour weight "
                        f"(accepted keys: {accepted})"
                    )
                raise self.fail(f"{key}: unknown case '{name}' (accepted keys: {accepted})")
        default = self.expression(raw["default"], f"{key}.default", parameters, per_neighbour)
        return Value(key, default, tuple(sorted(valences)), tuple(sorted(neighbours)))

    def read(self, data: dict[str, Any]) -> SchemeSpec:
        self.table(data, "the file", TOP_KEYS)
        for required in ("name", "lattice", "refinement"):
            if required not in data:
                raise self.fail(f"'{required}' is missing (required keys: name, lattice, refinement)")
        name = self.string(data["name"], "name")
        if not NAME.fullmatch(name):
            raise self.fail(
                f"name: '{name[:40]}' is not a scheme name (accepted: up to 64 letters, digits and . _ + -, "
                "not first . _ + -)"
            )
        description = self.string(data.get("description", ""), "description")
        if len(description) > 500 or "\n" in description:
            raise self.fail("description: one line of at most 500 characters is accepted")
        op = self.operator(data)
        radius, radius_given = self.radius(data, op)
        patches = self.string(data.get("patches", "auto"), "patches")
        own = PATCHES.get(op.name)
        accepted_patches = ["auto", "none", *([own.template.value] if own else [])]
        if patches not in accepted_patches:
            raise self.fail(f"patches: '{patches}' (accepted for operator {op.name}: {', '.join(accepted_patches)})")
        parameters = self.parameters(data.get("parameters", {}))
        names = [name for name, _ in parameters]
        regular = self.regular(data.get("regular", {}), op, names)
        named, rows = self.extraordinary(data.get("extraordinary", {}), op, names, radius)
        rules = self.row_rules(named, rows)
        valence = self.valence(data.get("valence"))
        keeps = self.keeps(data["keeps"], op, names, radius) if "keeps" in data else None
        spec = SchemeSpec(
            self.origin,
            name,
            description,
            op.name,
            radius,
            radius_given,
            patches,
            parameters,
            regular,
            named,
            rows,
            rules,
            valence,
            keeps,
        )
        self.required_rules(spec.op, spec.rules, "extraordinary")
        if keeps is not None:
            self.required_rules(spec.op, keeps.rules, "keeps")
        return spec

    def valence(self, raw: object) -> int | None:
        if raw is None:
            return None
        text = str(raw) if isinstance(raw, int) and not isinstance(raw, bool) else self.string(raw, "valence")
        if not (text.isascii() and text.strip().isdigit()) or not 3 <= int(text) <= MAX_VALENCE:
            raise self.fail(f"valence: '{text[:40]}' is not a valence (accepted: an integer 3..{MAX_VALENCE})")
        return int(text)

    def keeps(self, raw: object, op: Operator, names: list[str], radius: Fraction) -> KeptRules:
        table = dict(self.table(raw, "keeps", ("name", *NAMED_RULES[op.name], "rows")))
        if "name" not in table:
            raise self.fail("keeps: 'name' is missing (the name of the rules whose eigenvectors these keep)")
        name = self.string(table.pop("name"), "keeps.name")
        if not NAME.fullmatch(name):
            raise self.fail(f"keeps.name: '{name[:40]}' is not a scheme name")
        named, rows = self.extraordinary(table, op, names, radius, "keeps")
        return KeptRules(name, named, rows, self.row_rules(named, rows, "keeps"))

    def operator(self, data: dict[str, Any]) -> Operator:
        lattice = self.string(data["lattice"], "lattice")
        if lattice not in ("triangle", "quad"):
            raise self.fail(f"lattice: unknown lattice '{lattice[:40]}' (accepted: triangle, quad)")
        refinement = self.string(data["refinement"], "refinement")
        known = ", ".join(
            f"{o.refinement} ({o.lattice.value}: {o.name})" for o in sorted(OPERATORS.values(), key=lambda o: o.name)
        )
        for op in OPERATORS.values():
            if op.lattice.value == lattice and refinement in (op.refinement, op.name):
                return op
        raise self.fail(
            f"refinement: no refinement operator '{refinement[:40]}' on {lattice} lattices (known: {known}; "
            "rigsub schemes --operators lists them)"
        )

    def radius(self, data: dict[str, Any], op: Operator) -> tuple[Fraction, bool]:
        if "radius" not in data:
            return op.default_radius, False
        raw = data["radius"]
        if isinstance(raw, _Float):
            raise self.fail(self.float_message("radius", raw))
        text = str(raw) if isinstance(raw, int) and not isinstance(raw, bool) else self.string(raw, "radius")
        try:
            value = Fraction(text.strip())
        except (ValueError, ZeroDivisionError):
            raise self.fail(f"radius: '{text[:40]}' is not a rational number of lattice units") from None
        if not 0 < value <= MAX_RADIUS or (value * UNIT).denominator != 1:
            raise self.fail(f"radius: {value} is not accepted (accepted: multiples of 1/{UNIT} in (0, {MAX_RADIUS}])")
        floor = radius_floor(op)
        if value < floor:
            raise self.fail(
                f"radius: {value} is below the {op.name} operator's {floor}, the neighbourhood holding every control "
                "point of the surface over the ring (a smaller S loses eigenvalues that govern it); raise it, never "
                "lower it"
            )
        return value, True

    def parameters(self, raw: object) -> tuple[tuple[str, Value], ...]:
        table = self.table(raw, "parameters", None)
        for name in table:
            if not _IDENTIFIER.fullmatch(name):
                raise self.fail(
                    f"parameters: '{name[:40]}' is not a parameter name (letters, digits and _, not first a digit)"
                )
            if name in RESERVED:
                raise self.fail(
                    f"parameters: '{name}' is reserved and cannot name a parameter "
                    f"(reserved: {', '.join(sorted(RESERVED))})"
                )
        values = {name: self.value(item, f"parameters.{name}", table.keys(), False) for name, item in table.items()}
        try:
            order = dependency_order({name: value.names() for name, value in values.items()})
        except ExpressionError as err:
            raise self.fail(str(err)) from None
        return tuple((name, values[name]) for name in order)

    def regular(
        self, raw: object, op: Operator, names: list[str]
    ) -> tuple[tuple[str, tuple[tuple[str, Value], ...]], ...]:
        if not op.layout:
            table = self.table(raw, "regular", ())
            return ()
        table = self.table(raw, "regular", tuple(op.layout))
        out = []
        for stencil, keys in op.layout.items():
            if stencil not in table:
                raise self.fail(
                    f"regular.{stencil}: missing (operator {op.name} reads the regular stencils {', '.join(op.layout)})"
                )
            weights = self.table(table[stencil], f"regular.{stencil}", keys)
            for key in keys:
                if key not in weights:
                    raise self.fail(f"regular.{stencil}: missing weight '{key}' (it has the weights {', '.join(keys)})")
            out.append(
                (
                    stencil,
                    tuple((key, self.value(weights[key], f"regular.{stencil}.{key}", names, False)) for key in keys),
                )
            )
        return tuple(out)

    def extraordinary(
        self, raw: object, op: Operator, names: list[str], radius: Fraction, section: str = "extraordinary"
    ) -> tuple[
        tuple[tuple[str, tuple[tuple[str, Value], ...]], ...], tuple[tuple[Label, tuple[tuple[str, Value], ...]], ...]
    ]:
        rules = NAMED_RULES[op.name]
        table = self.table(raw, section, (*rules, "rows"))
        named = []
        for rule, keys in rules.items():
            if rule not in table:
                continue
            weights = self.table(table[rule], f"{section}.{rule}", keys)
            if not weights:
                raise self.fail(f"{section}.{rule}: the table is empty (its weights: {', '.join(keys)})")
            values = []
            for key in keys:
                if key in weights:
                    per_neighbour = rule != "vertex" and key != "center"
                    value = self.value(weights[key], f"{section}.{rule}.{key}", names, per_neighbour)
                    values.append((key, value))
            named.append((rule, tuple(values)))
        rows_raw = table.get("rows", [])
        if not isinstance(rows_raw, list):
            raise self.fail(f"{section}.rows: expected an array of tables ([[{section}.rows]]), got {_kind(rows_raw)}")
        if len(rows_raw) > MAX_ROWS:
            raise self.fail(f"{section}.rows: {len(rows_raw)} rows (at most {MAX_ROWS} are accepted)")
        points = self.neighbourhood(op, radius)
        rows = []
        for index, item in enumerate(rows_raw):
            key = f"{section}.rows[{index}]"
            entry = self.table(item, key, ("point", "weights"))
            if "point" not in entry or "weights" not in entry:
                raise self.fail(f"{key}: needs 'point' and 'weights'")
            point = self.new_point(self.string(entry["point"], f"{key}.point"), f"{key}.point", op, points)
            weights = self.table(entry["weights"], f"{key}.weights", None)
            if not weights:
                raise self.fail(f"{key}.weights: the table is empty")
            values = []
            for text, item_value in weights.items():
                where = self.old_point(text, f"{key}.weights", op, points)
                per_neighbour = where[0] is not None and where[1] is None
                values.append((text, self.value(item_value, f"{key}.weights.{text}", names, per_neighbour)))
            rows.append((point, tuple(values)))
        return tuple(named), tuple(rows)

    def neighbourhood(self, op: Operator, radius: Fraction) -> frozenset[tuple[int, int]]:
        """The chart points of sector 0 in the neighbourhood S acts on (old and new points alike)."""
        labels = Charts(op.lattice, CHECKED_VALENCES[-1]).labels_within(in_units(radius), op.center)
        return frozenset((x, y) for s, x, y in labels if s == 0)

    def new_point(self, text: str, key: str, op: Operator, points: frozenset[tuple[int, int]]) -> Label:
        if text.strip() == "center":
            if op.center is not CenterKind.VERTEX:
                raise self.fail(f"{key}: operator {op.name} has no centre point (the extraordinary element is a face)")
            return CENTER
        sector, x, y = self.coordinates(text, key)
        if sector is not None:
            raise self.fail(f"{key}: '{text}' names a sector; a stated row is given at a point of sector 0 ('x, y')")
        if (x, y) not in points:
            raise self.fail(
                f"{key}: ({_unit(x)}, {_unit(y)}) is not a point of sector 0 of the neighbourhood "
                f"({_points_hint(points)})"
            )
        return (0, x, y)

    def old_point(
        self, text: str, key: str, op: Operator, points: frozenset[tuple[int, int]]
    ) -> tuple[tuple[int, int] | None, int | None]:
        """(chart point or None for the centre, sector or None for every sector)."""
        if text.strip() == "center":
            if op.center is not CenterKind.VERTEX:
                raise self.fail(f"{key}: operator {op.name} has no centre point (the extraordinary element is a face)")
            return None, None
        sector, x, y = self.coordinates(text, key)
        if (x, y) not in points:
            raise self.fail(f"{key}: '{text}' is not a point of the neighbourhood ({_points_hint(points)})")
        return (x, y), sector

    def coordinates(self, text: str, key: str) -> tuple[int | None, int, int]:
        match = _POINT.fullmatch(text)
        accepted = (
            "accepted: 'center', 'x, y' (every sector j) or 'k: x, y' (sector k), x > 0 and y >= 0 in lattice units"
        )
        if match is None:
            raise self.fail(f"{key}: '{text[:40]}' is not a point ({accepted})")
        sector = None if match.group(1) is None else int(match.group(1))
        values = []
        for part in (match.group(2), match.group(3)):
            if not _COORDINATE.fullmatch(part):
                raise self.fail(f"{key}: '{text[:40]}' is not a point ({accepted})")
            scaled = Fraction(part) * UNIT
            if scaled.denominator != 1:
                raise self.fail(f"{key}: '{text[:40]}' is not a point of the lattice charts (multiples of 1/{UNIT})")
            values.append(int(scaled))
        x, y = values
        if x <= 0 or y < 0:
            raise self.fail(f"{key}: '{text[:40]}' is not in its sector's canonical form ({accepted})")
        return sector, x, y

    def row_rules(
        self,
        named: tuple[tuple[str, tuple[tuple[str, Value], ...]], ...],
        rows: tuple[tuple[Label, tuple[tuple[str, Value], ...]], ...],
        section: str = "extraordinary",
    ) -> tuple[RowRule, ...]:
        out: list[RowRule] = []
        for rule, weights in named:
            frequency = [value for key, value in weights if key in FREQUENCY_RULES]
            if frequency and len(weights) > 1:
                keys = ", ".join(f"'{k}'" for k, _ in weights)
                raise self.fail(
                    f"{section}.{rule}: {keys}: the rule is stated by its weights or its eigenvalues, not both"
                )
            terms = tuple(
                Term(value.key, WEIGHT_POINTS[key], None, value) for key, value in weights if key not in FREQUENCY_RULES
            )
            out.append(RowRule(f"{section}.{rule}", RULE_POINTS[rule], terms, frequency[0] if frequency else None))
        for index, (point, weights) in enumerate(rows):
            terms_list = []
            for text, value in weights:
                if text.strip() == "center":
                    terms_list.append(Term(value.key, None, None, value))
                    continue
                sector, x, y = self.coordinates(text, value.key)
                terms_list.append(Term(value.key, (x, y), sector, value))
            out.append(RowRule(f"{section}.rows[{index}]", point, tuple(terms_list)))
        seen: dict[Label, str] = {}
        for stated_rule in out:
            if stated_rule.point in seen:
                raise self.fail(
                    f"{stated_rule.key}: the row of {_point_words(stated_rule.point)} is already stated by "
                    f"{seen[stated_rule.point]}"
                )
            seen[stated_rule.point] = stated_rule.key
        return tuple(out)

    def required_rules(self, op: Operator, rules: tuple[RowRule, ...], section: str) -> None:
        rule = REQUIRED_RULE.get(op.refinement)
        if rule is None:
            return
        point = RULE_POINTS[rule]
        if not any(r.point == point for r in rules):
            words = "the extraordinary vertex" if rule == "vertex" else "the n-gon's new points"
            keys = ", ".join(NAMED_RULES[op.name][rule])
            raise self.fail(
                f"{section}.{rule} is missing: {op.name} has no regular rule for {words} at valences other than "
                f"{op.regular_valence} (its weights: {keys}; or a row at its point in {section}.rows)"
            )


def _point_words(label: Label) -> str:
    return "the centre" if label == CENTER else f"the point ({_unit(label[1])}, {_unit(label[2])})"


def _points_hint(points: frozenset[tuple[int, int]]) -> str:
    shown = sorted(points, key=lambda p: (p[0] + p[1], p[1], p[0]))[:6]
    return "points such as " + "; ".join(f"{_unit(x)}, {_unit(y)}" for x, y in shown)


def _kind(raw: object) -> str:
    if isinstance(raw, _Float):
        return f"the float {raw.text}"
    names = {bool: "a boolean", int: "an integer", str: "a string", list: "an array", dict: "a table"}
    return names.get(type(raw), f"a {type(raw).__name__}")


def parse_toml(text: str, origin: str) -> dict[str, Any]:
    """The TOML data of a scheme file; SchemeError with the line and column of a syntax error, or when arrays and
    inline tables nest deeper than the parser's recursion reaches (no scheme file nests more than three levels)."""
    try:
        return tomllib.loads(text, parse_float=_Float)
    except tomllib.TOMLDecodeError as err:
        raise SchemeError(f"{origin}: malformed TOML: {err}") from None
    except RecursionError:
        raise SchemeError(f"{origin}: malformed TOML: arrays or inline tables nested too deeply") from None


@lru_cache(maxsize=64)
def read_spec(text: str, origin: str = "<scheme text>") -> SchemeSpec:
    """Parse and check the valence-independent parts of a scheme file's text."""
    return _Reader(origin).read(parse_toml(text, origin))


# ---------------------------------------------------------------------------------------------------- the scheme


def _frequencies(spec: SchemeSpec) -> list[int]:
    """The largest frequency K each rule in frequency form names ('j=K'; 0 when it names none)."""
    return [
        max((k for k, _ in rule.eigenvalues.neighbours), default=0)
        for rule in spec.rules
        if rule.eigenvalues is not None
    ]


class FileScheme(Scheme):
    """A scheme read from a file (or its text), with the file's parameters overridden by ``params``.

    ``params`` values are exact expressions in n and the other parameters (strings such as '1/2' or
    '3/8 + cos(2*pi/n)/4'), or exact numbers (int, Fraction, fmpq). Constructing it runs every load-time check
    (the module docstring); ``rules(n)`` checks valence n before building anything.
    """

    def __init__(self, spec: SchemeSpec, params: Mapping[str, object] | None = None) -> None:
        self.spec = spec
        self.name = spec.name
        self.summary = spec.description or f"scheme file {spec.origin}"
        self.parameters = tuple(
            Parameter(name, "a parameter of the scheme file", value.text()) for name, value in spec.parameters
        )
        self.params = {}
        known = [name for name, _ in spec.parameters]
        self.overrides: dict[str, Value] = {}
        for key, raw in (params or {}).items():
            if key not in known:
                accepted = ", ".join(known) if known else "none"
                hint = did_you_mean(key, known)
                raise RigsubError(f"scheme '{self.name}' has no parameter '{key}'{hint} (accepted: {accepted})")
            self.overrides[key] = _override(key, raw, known)
        values = {name: self.overrides.get(name, value) for name, value in spec.parameters}
        try:
            order = dependency_order({name: value.names() for name, value in values.items()}, "--param")
        except ExpressionError as err:
            raise RigsubError(str(err)) from None
        self.definitions: tuple[tuple[str, Value], ...] = tuple((name, values[name]) for name in order)
        self.valences = None if spec.valence is None else (spec.valence,)
        self.minimum_valence = max([3, *(2 * top + 1 for top in _frequencies(spec))])
        self.regular = self._regular()
        self.patch_layout = self._patches()
        self._check_shipped_name()
        for n in self.checked_valences():
            rules = self.rules(n)
            build_subdivision_matrix(rules)
            if rules.keeps is not None:
                build_subdivision_matrix(rules.keeps)

    def checked_valences(self) -> Sequence[int]:
        """The valences at which loading builds and checks the exact matrices: the file's, or as many as
        CHECKED_VALENCES from the smallest the rules hold at (an n-gon rule naming the frequencies +-K needs
        n > 2K)."""
        if self.valences is not None:
            return self.valences
        return range(self.minimum_valence, self.minimum_valence + len(CHECKED_VALENCES))

    # -- identity ---------------------------------------------------------------------------------------------

    @property
    def source(self) -> str:
        """The canonical text of the scheme file (what a worker rebuilds it from, and what ``digest`` hashes)."""
        return self.spec.text()

    @property
    def digest(self) -> str:
        """SHA-256 of the canonical text: two files with the same name but different rules differ here."""
        return hashlib.sha256(self.source.encode()).hexdigest()

    @property
    def store_name(self) -> str:
        """The scheme's key in sweep stores: its name and the first 12 hex digits of ``digest``."""
        return f"{self.name}@{self.digest[:12]}"

    def canonical_params(self) -> dict[str, str]:
        return {k: _override_text(self.overrides[k]) for k in sorted(self.overrides)}

    def label(self) -> str:
        params = self.canonical_params()
        if not params:
            return self.name
        return self.name + "(" + ", ".join(f"{k}={v}" for k, v in params.items()) + ")"

    def overrides_text(self) -> dict[str, str]:
        """The overrides as the expression texts they were given as (canonical)."""
        return {k: v.default.canonical() for k, v in self.overrides.items()}

    def with_params(self, params: Mapping[str, object]) -> FileScheme:
        """The same file with other parameter overrides."""
        return FileScheme(self.spec, params)

    # -- values -----------------------------------------------------------------------------------------------

    def parameter_values(self, n: int) -> dict[str, Exact]:
        """Every parameter's exact value at valence n (overrides applied), in dependency order."""
        values: dict[str, Exact] = {}
        for name, value in self.definitions:
            try:
                values[name] = value.evaluate(n, None, values)
            except ExpressionError as err:
                raise self._fail(str(err)) from None
        return values

    def _fail(self, message: str) -> SchemeError:
        return SchemeError(f"{self.spec.origin}: {message}")

    def _depends_on_valence(self, names: frozenset[str]) -> str | None:
        """Why a value with these names depends on n ('n' itself or the parameter through which), or None."""
        if "n" in names:
            return "n"
        lookup = dict(self.definitions)
        pending = [name for name in names if name in lookup]
        seen: set[str] = set()
        while pending:
            name = pending.pop()
            if name in seen:
                continue
            seen.add(name)
            value = lookup[name]
            if value.valences or "n" in value.names():
                return f"the parameter '{name}'"
            pending.extend(other for other in value.names() if other in lookup)
        return None

    def _regular(self) -> Stencils:
        op = self.spec.op
        if not self.spec.regular:
            return ()
        values = self.parameter_values(3)
        table: dict[str, dict[str, fmpq]] = {}
        for stencil, weights in self.spec.regular:
            total = fmpq(0)
            table[stencil] = {}
            for key, value in weights:
                why = "n-cases" if value.valences else self._depends_on_valence(value.names())
                if why is not None:
                    raise self._fail(
                        f"{value.key}: depends on the valence (through {why}); the regular stencils are the same at "
                        "every valence"
                    )
                try:
                    weight = value.evaluate(3, None, values)
                except ExpressionError as err:
                    raise self._fail(str(err)) from None
                if not isinstance(weight, fmpq):
                    raise self._fail(f"{value.key}: the regular weights must be rational, this one is {_show(weight)}")
                table[stencil][key] = weight
                total += weight * op.multiplicity[stencil][key]
            if total != 1:
                terms = " + ".join(
                    f"{op.multiplicity[stencil][k]}*{k}" if op.multiplicity[stencil][k] != 1 else k for k, _ in weights
                )
                raise self._fail(
                    f"regular.{stencil}: {terms} = {total}, not 1 (affine invariance: the stencil's weights sum to 1)"
                )
        regular = stencils(table)
        probe = Rules("regular", op.name, op.lattice, op.center, op.regular_valence, self.spec.radius, regular)
        convergence = regular_convergence(probe)
        if convergence.proof() is None:
            raise self._fail(f"regular: the regular stencils are {convergence.reason()} (umlauf2005 Thm 2.3)")
        return regular

    def _patches(self) -> PatchLayout | None:
        op = self.spec.op
        layout = PATCHES.get(op.name)
        if self.spec.patches == "none" or layout is None:
            return None
        probe = Rules("regular", op.name, op.lattice, op.center, op.regular_valence, self.spec.radius, self.regular)
        try:
            derive_patch_basis(probe, layout)
        except SchemeError as err:
            if self.spec.patches == "auto":
                return None
            raise self._fail(
                f"patches: the regular stencils are not those of the {layout.template.value} pieces ({err})"
            ) from None
        return layout

    def _check_shipped_name(self) -> None:
        """A file may take a shipped scheme's name only with that scheme's rules (certificates name the scheme)."""
        from rigsub.schemes import SCHEMES, get_scheme

        if self.name not in SCHEMES:
            return
        try:
            shipped = get_scheme(self.name, self.canonical_params())
        except RigsubError as err:
            raise self._fail(
                f"name: '{self.name}' is a shipped scheme, which does not take these parameters ({err}); "
                "rename the scheme"
            ) from None
        for n in self.checked_valences():
            ours, theirs = self.rules(n), shipped.rules(n)
            if (
                ours != theirs
                or ours.stated_rows() != theirs.stated_rows()
                or self.patch_layout != shipped.patch_layout
                or ours.keeps is not None
            ):
                raise self._fail(
                    f"name: '{self.name}' is a shipped scheme, and these rules are not its rules at n = {n}; rename "
                    "the scheme (its certificates would name rules they do not hold)"
                )

    # -- rules ------------------------------------------------------------------------------------------------

    def rules(self, n: int) -> Rules:
        """The exact rules at valence n, every stated row checked (sums, symmetry) with a message naming its key; with
        [keeps], the kept rules alongside (their rows checked the same way)."""
        self.check_valence(n)
        op = self.spec.op
        parameters = self.parameter_values(n)
        rows, parts = self._stated_rows(self.spec.rules, n, parameters)
        keeps = None
        if self.spec.keeps is not None:
            kept, kept_parts = self._stated_rows(self.spec.keeps.rules, n, parameters)
            keeps = Rules(
                self.spec.keeps.name,
                op.name,
                op.lattice,
                op.center,
                n,
                self.spec.radius,
                self.regular,
                stated(kept),
                circulant=kept_parts,
            )
        return Rules(
            self.label(),
            op.name,
            op.lattice,
            op.center,
            n,
            self.spec.radius,
            self.regular,
            stated(rows),
            circulant=parts,
            keeps=keeps,
        )

    def _stated_rows(
        self, rules: tuple[RowRule, ...], n: int, parameters: Mapping[str, Exact]
    ) -> tuple[dict[Label, Row], tuple[Circulant, ...]]:
        """The stated rows at valence n (mirror images added), each checked: sums, rotation and reflection; and the
        rules stated in frequency form (their rows' weights at the n-gon's corners: a cosine series, symmetric under
        the reflection that fixes the n-gon's point, with the sum hat w_0)."""
        charts = Charts(self.spec.op.lattice, n)
        rows: dict[Label, Row] = {}
        origins: dict[Label, tuple[str, dict[Label, str]]] = {}
        parts: list[Circulant] = []
        for rule in rules:
            try:
                row, origin = rule.row(n, parameters)
                part = rule.circulant(n, parameters)
            except ExpressionError as err:
                raise self._fail(str(err)) from None
            except SchemeError as err:
                raise self._fail(str(err)) from None
            if part is not None:
                parts.append(part)
            _check_sum(rule.key, row, n, self._fail, part.rule.transform(n, 0) if part is not None else fmpq(0))
            rows[rule.point] = row
            origins[rule.point] = (rule.key, origin)
        for point in list(rows):
            key, origin = origins[point]
            row = rows[point]
            if point == CENTER:
                rotated = {charts.rotate(k, 1): w for k, w in row.items()}
                _compare(key, row, rotated, origin, n, "rotation of the neighbours", self._fail)
                reflected = {charts.reflect(k): w for k, w in row.items()}
                _compare(key, row, reflected, origin, n, "reflection", self._fail)
                continue
            reflection = _mirror(charts, point)
            image = reflection(point)
            mirrored = {reflection(k): w for k, w in row.items()}
            if image == point:
                _compare(key, row, mirrored, origin, n, "reflection that fixes its point", self._fail)
            elif image in rows:
                other_key = origins[image][0]
                if rows[image] != mirrored:
                    raise self._fail(
                        f"{key} and {other_key}: the rows of mirror-image points must be mirror images of each other "
                        f"(reflection symmetry), and at n = {n} they are not"
                    )
            else:
                rows[image] = mirrored
                origins[image] = (f"the mirror image of {key}", {})
        return rows, tuple(parts)


def _mirror(charts: Charts, point: Label) -> Callable[[Label], Label]:
    """The reflection that maps the sector-0 point ``point`` to a sector-0 point: the reflection R in the ray E_0
    for points on it (they are fixed), else R followed by the rotation by one sector ((x, y) -> (y, x), fixing the
    bisector). S commutes with both (umlauf2000 §3), so the row of the image point is the row mapped by it."""
    if point == CENTER or point[2] == 0:
        return charts.reflect

    def across_bisector(label: Label) -> Label:
        return label if label == CENTER else charts.rotate(charts.reflect(label), 1)

    return across_bisector


def _check_sum(key: str, row: Row, n: int, fail: Any, start: fmpq) -> None:
    total: Exact = start
    for weight in row.values():
        total = total + weight
    total = simplify(total)
    if not exact_is_zero(simplify(total - 1)):
        raise fail(f"{key}: the weights sum to {_show(total)} at n = {n}, not 1 (affine invariance)")


def _compare(key: str, row: Row, image: Row, origin: dict[Label, str], n: int, what: str, fail: Any) -> None:
    """Raise naming the first old point whose weight differs from its image's."""
    if row == image:
        return
    for label in sorted(set(row) | set(image)):
        if row.get(label, fmpq(0)) != image.get(label, fmpq(0)):
            weight, mirrored = row.get(label, fmpq(0)), image.get(label, fmpq(0))
            source = origin.get(label, key)
            raise fail(
                f"{source}: not symmetric under the {what} (n = {n}): {describe(label)} has weight {_show(weight)}, "
                f"its image {_show(mirrored)} (a per-neighbour weight must satisfy w(j) = w(-j) about its point)"
            )


def _override(key: str, raw: object, known: list[str]) -> Value:
    """A --param override: an exact expression in n and the other parameters, or an exact number."""
    where = f"--param {key}"
    text = raw if isinstance(raw, str) else str(exact_parameter(raw, where))
    try:
        return Value(where, parse_expression(text, where, [k for k in known if k != key]))
    except ExpressionError as err:
        raise RigsubError(str(err)) from None


def _override_text(value: Value) -> str:
    """The canonical text of an override: a rational as P/Q (as the shipped schemes write parameters), else the
    expression's canonical text."""
    expression = value.default
    if not expression.names():
        try:
            exact = expression.evaluate(3)
        except ExpressionError:
            return expression.canonical()
        if isinstance(exact, fmpq):
            return str(exact)
    return expression.canonical()


# ---------------------------------------------------------------------------------------------------- loading


def read_text(path: Path) -> str:
    """A scheme file's text (UTF-8, at most MAX_FILE_BYTES); RigsubError saying why it cannot be read."""
    try:
        if not path.is_file():
            what = "no such file" if not path.exists() else "not a regular file"
            raise RigsubError(f"cannot read the scheme file '{path}': {what}")
        with path.open("rb") as handle:
            data = handle.read(MAX_FILE_BYTES + 1)
    except OSError as err:
        raise RigsubError(f"cannot read the scheme file '{path}': {err.strerror}") from None
    if len(data) > MAX_FILE_BYTES:
        raise RigsubError(f"the scheme file '{path}' is larger than {MAX_FILE_BYTES} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise RigsubError(f"the scheme file '{path}' is not UTF-8 text (byte {err.start})") from None


def looks_like_text(source: str) -> bool:
    """Whether a string is a scheme file's text rather than a path (it has a line break or an '=')."""
    return "\n" in source or "=" in source


def load_scheme(source: str | Path, params: Mapping[str, object] | None = None) -> FileScheme:
    """The scheme of a scheme file: a path (str or Path) or the file's TOML text, with parameters overridden by
    ``params`` (exact expressions or numbers). Every load-time check runs first; bad input raises
    ``rigsub.RigsubError`` (a ``SchemeError``) with one line naming the file and the key.

    >>> scheme = load_scheme('''
    ... name = "my-loop"
    ... lattice = "triangle"
    ... refinement = "primal"
    ... [parameters]
    ... a = "3/8 + (3/8 + cos(2*pi/n)/4)**2"
    ... [regular]
    ... vertex = { center = "5/8", edge = "1/16" }
    ... edge = { endpoint = "3/8", wing = "1/8" }
    ... [extraordinary.vertex]
    ... center = "a"
    ... edge = "(1 - a)/n"
    ... ''')
    >>> scheme.rules(6).stated_rows()[(-1, 0, 0)][(-1, 0, 0)]      # Loop's alpha at n = 6
    5/8
    >>> scheme.with_params({"a": "1/2"}).label()
    'my-loop(a=1/2)'
    >>> load_scheme('name = "x"\\nlattice = "hexagon"\\nrefinement = "primal"\\n')
    Traceback (most recent call last):
    ...
    rigsub.kernel.errors.SchemeError: <scheme text>: lattice: unknown lattice 'hexagon' (accepted: triangle, quad)
    """
    if not isinstance(source, (str, Path)):
        raise RigsubError(f"a scheme file is a path or its TOML text, not a {type(source).__name__}")
    if isinstance(source, Path) or not looks_like_text(source):
        path = Path(source)
        text, origin = read_text(path), str(path)
    else:
        text, origin = source, "<scheme text>"
    return FileScheme(read_spec(text, origin), params)


@lru_cache(maxsize=16)
def _cached(text: str, params: tuple[tuple[str, str], ...], origin: str) -> FileScheme:
    return FileScheme(read_spec(text, origin), dict(params))


def scheme_from_source(text: str, params: Mapping[str, str], origin: str = "<scheme text>") -> FileScheme:
    """A file scheme rebuilt from its text (a worker process's way: sweep tasks carry the canonical text), cached
    per process."""
    return _cached(text, tuple(sorted(params.items())), origin)


__all__ = [
    "CHECKED_VALENCES",
    "MAX_CASES",
    "MAX_FILE_BYTES",
    "MAX_RADIUS",
    "MAX_ROWS",
    "NAME",
    "NAMED_RULES",
    "PATCHES",
    "REQUIRED_RULE",
    "RULE_POINTS",
    "TOP_KEYS",
    "WEIGHT_POINTS",
    "FileScheme",
    "H",
    "RowRule",
    "SchemeSpec",
    "Term",
    "Value",
    "describe",
    "load_scheme",
    "looks_like_text",
    "parse_toml",
    "point_text",
    "read_spec",
    "read_text",
    "scheme_from_source",
]
