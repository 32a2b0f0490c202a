"""One layout for the certificate: frozen dataclasses whose type hints are read and written by this codec.

The writer (producer) and the reader (checker) use the same classes, so the layout is defined once. The reader
is strict and bounded: every field must be present and of its type (an integer is an integer, not a float,
a bool or a string), no unknown field is accepted (a field nobody verifies would be a statement nobody
proved), every integer, string, list and tree is bounded (rigsub.kernel.limits), and each rejection names
the field's path ('spectrum.blocks[2].eigenvalues[0].multiplicity must be an integer >= 1, got 0').
"""

from __future__ import annotations

import dataclasses
import enum
import types
import typing
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Literal, TypeVar, Union

from flint import acb, arb, fmpq

from rigsub.kernel.encoding import (
    ExactValue,
    complex_ball,
    rational,
    read_complex_ball,
    read_rational,
    read_real_ball,
    real_ball,
)
from rigsub.kernel.errors import SchemaError
from rigsub.kernel.limits import MAX_DEPTH, MAX_ITEMS, MAX_TEXT, MAX_TREE_NODES


@dataclass(frozen=True)
class Range:
    """Bounds of an integer field (inclusive; None: unbounded on that side)."""

    low: int | None = None
    high: int | None = None


@dataclass(frozen=True)
class MaxItems:
    """The most entries a list or mapping field may hold."""

    count: int


class Tree(tuple[Any, ...]):
    """A recorded subdivision tree: a leaf is '+', '-' or '?'; a node is a list of its subtrees (4 for a split cell,
    fewer where a search that found a sign change stopped).

    Held as nested tuples of strings; at most MAX_DEPTH deep, at most MAX_TREE_NODES nodes per certificate.
    """

    LEAVES = ("+", "-", "?")


def json_name(name: str) -> dict[str, str]:
    """Field metadata: the field's name in JSON differs from its Python name (``lambda``, ``python-flint``)."""
    return {"json": name}


T = TypeVar("T")


def _key(f: dataclasses.Field[Any]) -> str:
    return str(f.metadata.get("json", f.name))


def _path(where: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{where}[{key}]"
    return f"{where}.{key}" if where else key


class Reader:
    """Reads JSON data into model objects; counts tree nodes across one certificate."""

    def __init__(self) -> None:
        self.tree_nodes = 0
        self._hints: dict[type, dict[str, Any]] = {}

    def read(self, cls: type[T], data: Any, where: str = "") -> T:
        """An instance of the dataclass ``cls`` from ``data`` (a SchemaError naming the field on any mismatch)."""
        return typing.cast(T, self._value(cls, data, where))

    def _object(self, cls: type, data: Any, where: str) -> Any:
        if not isinstance(data, dict):
            raise SchemaError(f"{where or 'the certificate'} must be an object, got {_kind(data)}")
        fields = dataclasses.fields(cls)
        keys = {_key(f) for f in fields}
        for key in data:
            if key not in keys:
                raise SchemaError(f"unexpected field {_path(where, str(key))[:200]} (this schema has no such field)")
        hints = self._hints.get(cls)
        if hints is None:
            hints = typing.get_type_hints(cls, include_extras=True)
            self._hints[cls] = hints
        values = {}
        for f in fields:
            key = _key(f)
            if key not in data:
                raise SchemaError(f"missing field {_path(where, key)}")
            values[f.name] = self._value(hints[f.name], data[key], _path(where, key))
        return cls(**values)

    def _value(self, tp: Any, data: Any, where: str) -> Any:
        origin = typing.get_origin(tp)
        if origin is typing.Annotated:
            base, *extras = typing.get_args(tp)
            value = self._value(base, data, where)
            for extra in extras:
                _bound(extra, value, where)
            return value
        if origin in (Union, types.UnionType):
            return self._union(typing.get_args(tp), data, where)
        if origin is Literal:
            if data not in typing.get_args(tp) or not isinstance(data, (str, int)):
                options = ", ".join(repr(o) for o in typing.get_args(tp))
                raise SchemaError(f"{where} must be one of {options}, got {str(data)[:40]}")
            return data
        if origin is tuple:
            return self._tuple(typing.get_args(tp), data, where)
        if origin is dict:
            _, value_type = typing.get_args(tp)
            if not isinstance(data, dict):
                raise SchemaError(f"{where} must be an object, got {_kind(data)}")
            if len(data) > MAX_ITEMS:
                raise SchemaError(f"{where} holds more than {MAX_ITEMS} entries")
            out = {}
            for key, item in data.items():
                if not isinstance(key, str) or len(key) > MAX_TEXT:
                    raise SchemaError(f"{where} has a malformed key")
                out[key] = self._value(value_type, item, _path(where, key))
            return out
        if tp is Tree:
            return self._tree(data, where, 0)
        if tp is ExactValue:
            return ExactValue.read(data, where)
        if dataclasses.is_dataclass(tp):
            return self._object(typing.cast(type, tp), data, where)
        if isinstance(tp, type) and issubclass(tp, enum.Enum):
            allowed = [m.value for m in tp]
            if not isinstance(data, str) or data not in allowed:
                raise SchemaError(f"{where} must be one of {', '.join(map(repr, allowed))}, got {str(data)[:40]}")
            return tp(data)
        return _scalar(tp, data, where)

    def _union(self, options: tuple[Any, ...], data: Any, where: str) -> Any:
        if data is None:
            if type(None) in options:
                return None
            raise SchemaError(f"{where} must not be null")
        literals = [o for o in options if typing.get_origin(o) is Literal]
        for literal in literals:
            if data in typing.get_args(literal) and isinstance(data, (str, int)):
                return data
        others = [o for o in options if o is not type(None) and typing.get_origin(o) is not Literal]
        if len(others) != 1:
            raise SchemaError(f"{where}: ambiguous layout")
        return self._value(others[0], data, where)

    def _tuple(self, args: tuple[Any, ...], data: Any, where: str) -> tuple[Any, ...]:
        if not isinstance(data, list):
            raise SchemaError(f"{where} must be a list, got {_kind(data)}")
        if len(args) == 2 and args[1] is Ellipsis:
            if len(data) > MAX_ITEMS:
                raise SchemaError(f"{where} holds more than {MAX_ITEMS} entries")
            return tuple(self._value(args[0], item, _path(where, i)) for i, item in enumerate(data))
        if len(data) != len(args):
            raise SchemaError(f"{where} must be a list of {len(args)} entries, got {len(data)}")
        return tuple(self._value(a, item, _path(where, i)) for i, (a, item) in enumerate(zip(args, data, strict=True)))

    def _tree(self, data: Any, where: str, depth: int) -> Any:
        self.tree_nodes += 1
        if self.tree_nodes > MAX_TREE_NODES:
            raise SchemaError(f"{where}: the certificate's trees hold more than {MAX_TREE_NODES} nodes")
        if isinstance(data, str):
            if data not in Tree.LEAVES:
                raise SchemaError(f"{where}: a tree leaf is '+', '-' or '?', got {data[:10]!r}")
            return data
        if not isinstance(data, list) or not 1 <= len(data) <= 4:
            raise SchemaError(f"{where}: a tree node is a list of 1 to 4 subtrees, got {str(data)[:40]}")
        if depth >= MAX_DEPTH:
            raise SchemaError(f"{where}: a tree deeper than {MAX_DEPTH} levels")
        return Tree(self._tree(item, _path(where, i), depth + 1) for i, item in enumerate(data))


def _kind(data: Any) -> str:
    return "null" if data is None else type(data).__name__


def _bound(extra: Any, value: Any, where: str) -> None:
    if isinstance(extra, Range):
        low, high = extra.low, extra.high
        if (low is not None and value < low) or (high is not None and value > high):
            bounds = f">= {low}" if high is None else f"<= {high}" if low is None else f"in {low}..{high}"
            raise SchemaError(f"{where} must be an integer {bounds}, got {value}")
    elif isinstance(extra, MaxItems) and len(value) > extra.count:
        raise SchemaError(f"{where} holds {len(value)} entries, at most {extra.count} are allowed")


def _scalar(tp: Any, data: Any, where: str) -> Any:
    if tp is bool:
        if type(data) is not bool:
            raise SchemaError(f"{where} must be true or false, got {str(data)[:40]}")
        return data
    if tp is int:
        if type(data) is not int:
            raise SchemaError(f"{where} must be an integer, got {str(data)[:40]}")
        return data
    if tp is str:
        if not isinstance(data, str):
            raise SchemaError(f"{where} must be a string, got {_kind(data)}")
        if len(data) > MAX_TEXT:
            raise SchemaError(f"{where} is longer than {MAX_TEXT} characters")
        return data
    if tp is fmpq:
        return read_rational(data, where)
    if tp is Fraction:
        q = read_rational(data, where)
        return Fraction(int(q.p), int(q.q))
    if tp is arb:
        return read_real_ball(data, where)
    if tp is acb:
        return read_complex_ball(data, where)
    raise TypeError(f"the layout has no reader for {tp!r} ({where})")


def write(value: Any) -> Any:
    """The JSON form of a model object (dataclasses, tuples, enums, numbers and balls)."""
    if isinstance(value, ExactValue):
        return value.to_json()
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {_key(f): write(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, (bool, int, str)) or value is None:
        return value
    if isinstance(value, tuple):
        return [write(v) for v in value]
    if isinstance(value, dict):
        return {k: write(v) for k, v in value.items()}
    if isinstance(value, fmpq):
        return rational(value)
    if isinstance(value, Fraction):
        return rational(fmpq(value.numerator, value.denominator))
    if isinstance(value, arb):
        return real_ball(value)
    if isinstance(value, acb):
        return complex_ball(value)
    raise TypeError(f"no JSON form for {type(value).__name__}")


__all__ = ["MaxItems", "Range", "Reader", "T", "Tree", "json_name", "write"]
