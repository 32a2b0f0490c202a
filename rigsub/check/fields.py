"""Strict readers of recorded fields and the field layout of schema version 2; each rejection names its field.

A certificate may hold only the fields its schema version defines: a field
the checker does not know would be a statement it never verifies, so it is
rejected. Scalars are read with their JSON type (an integer is an integer,
not a string, a float or a boolean).
"""

from __future__ import annotations

import datetime
from typing import Any

from rigsub.kernel.balls import acb, arb
from rigsub.kernel.schema import SCHEMA_VERSION, SchemaError, read_complex, read_real

TRUTHS = ("true", "false", "unknown")


def at(where: str, key: str | int) -> str:
    """The path of ``key`` below ``where``: 'a.b', 'a[2]'."""
    if isinstance(key, int):
        return f"{where}[{key}]"
    return f"{where}.{key}" if where else key


def integer(value: Any, where: str, low: int | None = None, high: int | None = None) -> int:
    """An integer (not a bool, float or string) in [low, high]."""
    if type(value) is not int:
        raise SchemaError(f"{where} must be an integer, got {value!r}")
    if (low is not None and value < low) or (high is not None and value > high):
        bounds = f"at least {low}" if high is None else f"at most {high}" if low is None else f"in {low}..{high}"
        raise SchemaError(f"{where} must be an integer {bounds}, got {value}")
    return value


def boolean(value: Any, where: str) -> bool:
    if type(value) is not bool:
        raise SchemaError(f"{where} must be true or false, got {value!r}")
    return value


def text(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise SchemaError(f"{where} must be a string, got {value!r}")
    return value


def choice(value: Any, where: str, options: tuple[str, ...]) -> str:
    if value not in options or not isinstance(value, str):
        raise SchemaError(f"{where} must be one of {', '.join(repr(o) for o in options)}, got {value!r}")
    return value


def listing(value: Any, where: str) -> list[Any]:
    if not isinstance(value, list):
        raise SchemaError(f"{where} must be a list, got {type(value).__name__}")
    return value


def real_ball(value: Any, where: str) -> arb:
    """A recorded real ball; a malformed one is rejected with its field."""
    try:
        return read_real(value)
    except SchemaError as err:
        raise SchemaError(f"{where}: {err}") from None


def complex_ball(value: Any, where: str) -> acb:
    """A recorded complex ball; a malformed one is rejected with its field."""
    try:
        return read_complex(value)
    except SchemaError as err:
        raise SchemaError(f"{where}: {err}") from None


def timestamp(value: Any, where: str) -> str:
    try:
        datetime.datetime.fromisoformat(text(value, where))
    except ValueError:
        raise SchemaError(f"{where} must be an ISO 8601 date and time, got {value!r}") from None
    return value


# -- the layout of schema version 2 -----------------------------------------------------------------------------------


class _Object:
    """A JSON object with exactly these fields (``optional`` ones may be absent); ``nullable``: or null."""

    def __init__(self, fields: dict[str, Any], optional: tuple[str, ...] = (), nullable: bool = False) -> None:
        self.fields = fields
        self.optional = frozenset(optional)
        self.nullable = nullable


class _List:
    def __init__(self, item: Any, nullable: bool = False) -> None:
        self.item = item
        self.nullable = nullable


ANY = None
"""A field whose value is read (and validated) where it is used."""

_BALL = ANY
_COMPLEX = ANY
_DIRECTION = ANY
_MASK = ANY

_CHECK = _Object({"verdict": ANY, "method": ANY, "reason": ANY})
_WITNESS = _Object({"block": ANY, "value": ANY})

LAYOUT = _Object(
    {
        "schema": ANY,
        "schema_version": ANY,
        "versions": _Object({"rigsub": ANY, "python-flint": ANY, "flint": ANY}),
        "created": ANY,
        "scheme": _Object({"name": ANY, "params": ANY, "definition": ANY, "sha256": ANY}),
        "valence": ANY,
        "precision": ANY,
        "depth": ANY,
        "claim": _Object(
            {
                "verdict": ANY,
                "reason": ANY,
                "checks": _Object({"spectrum": _CHECK, "regularity": _CHECK, "injectivity": _CHECK}),
            }
        ),
        "spectrum": _Object(
            {
                "verdict": ANY,
                "blocks": _List(
                    _Object({"block": ANY, "eigenvalues": _List(_Object({"value": _COMPLEX, "multiplicity": ANY}))})
                ),
                "lambda": _BALL,
                "mu": _BALL,
                "mu_blocks": ANY,
                "curvature": ANY,
                "p_star": ANY,
                "exact_witness": _List(_WITNESS),
                "mu_defective": ANY,
                "mu_witness": _List(_WITNESS),
            },
            nullable=True,
        ),
        "eigenvector": _Object({"block": ANY, "index": ANY, "labels": ANY, "entries": ANY}, nullable=True),
        "characteristic_map": _Object(
            {
                "normalisation": _COMPLEX,
                "patches": _List(_Object({"cell": ANY, "bezier": ANY})),
                "regularity": _Object(
                    {
                        "sign": ANY,
                        "truth": ANY,
                        "trees": ANY,
                        "witnesses": _List(
                            _Object({"patch": ANY, "path": ANY, "corner": ANY, "point": ANY, "value": _BALL})
                        ),
                    }
                ),
                "cor_4_3": _Object({"truth": ANY, "trees": ANY}),
                "winding": _Object({"truth": ANY, "winding": _BALL, "pieces": ANY}),
                "exact_zero": _Object(
                    {"patch": ANY, "point": ANY, "index": ANY, "lambda": ANY, "eigenvector": ANY}, nullable=True
                ),
            },
            optional=("regularity", "cor_4_3", "winding", "exact_zero"),
            nullable=True,
        ),
        "cones": _Object(
            {
                "truth": ANY,
                "condition": ANY,
                "reason": ANY,
                "difference_schemes": _List(
                    _Object(
                        {
                            "direction": _DIRECTION,
                            "mask": _MASK,
                            "convex": ANY,
                            "contractions": _List(
                                _Object({"direction": _DIRECTION, "mask": _MASK, "steps": ANY, "norm": ANY})
                            ),
                        }
                    )
                ),
                "anchor": ANY,
                "normalisation": _COMPLEX,
                "nets": _List(
                    _Object({"direction": _DIRECTION, "shapes": _List(_Object({"corners": ANY, "bases": ANY}))})
                ),
                "differences": _List(_Object({"direction": _DIRECTION, "bases": ANY, "values": ANY, "cone": ANY})),
                "trees": ANY,
            },
            nullable=True,
        ),
    }
)
"""The fields of a schema-version-2 certificate (the scheme definition is checked by its hash and the rebuild)."""


def check_layout(data: Any, spec: Any = LAYOUT, where: str = "") -> None:
    """Every field the layout defines is present, and no other: else a SchemaError naming the field."""
    if spec is ANY:
        return
    if data is None and spec.nullable:
        return
    name = where or "the certificate"
    if isinstance(spec, _List):
        for i, item in enumerate(listing(data, name)):
            check_layout(item, spec.item, at(where, i))
        return
    if not isinstance(data, dict):
        kind = "an object or null" if spec.nullable else "an object"
        raise SchemaError(f"{name} must be {kind}, got {type(data).__name__}")
    for key in data:
        if key not in spec.fields:
            raise SchemaError(
                f"unexpected field {at(where, str(key))} (schema version {SCHEMA_VERSION} has no such field)"
            )
    for key, sub in spec.fields.items():
        if key not in data:
            if key in spec.optional:
                continue
            raise SchemaError(f"missing field {key}" + (f" in {where}" if where else ""))
        check_layout(data[key], sub, at(where, key))
