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
from rigsub.kernel.errors import SchemaError, brief
from rigsub.kernel.limits import MAX_DEPTH, MAX_ITEMS, MAX_PROOF_STEPS, MAX_TEXT


@dataclass(frozen=True)
class Range:
    """Bounds of an integer field (inclusive; None: unbounded on that side)."""

    low: int | None = None
    high: int | None = None


@dataclass(frozen=True)
class MaxItems:
    """The most entries a list or mapping field may hold."""

    count: int


@dataclass(frozen=True)
class ProofSteps:
    """Entries of a recorded proof that the checker re-proves, each counting ``weight`` steps against the
    certificate's MAX_PROOF_STEPS: the entries of a list, or, for a list of trees, every node of every tree."""

    weight: int


class Tree(tuple[Any, ...]):
    """A recorded subdivision tree: a leaf is '+', '-' or '?'; a node is a list of its subtrees (4 for a split cell,
    fewer where a search that found a sign change stopped).

    Held as nested tuples of strings; at most MAX_DEPTH deep; its nodes are proof steps (at most MAX_PROOF_STEPS per
    certificate, with the other steps).
    """

    LEAVES = ("+", "-", "?")


def json_name(name: str) -> dict[str, str]:
    """Field metadata: the field's name in JSON differs from its Python name (``lambda``, ``python-flint``)."""
    return {"json": name}


def omitted_when_empty() -> dict[str, bool]:
    """Field metadata of a field added to the layout later, with an empty default: the writer leaves it out when it
    is empty (so data written before it existed keeps its JSON, and its SHA-256), the reader takes its absence as
    empty. Every other field must be present."""
    return {"omitted": True}


def _omitted(f: dataclasses.Field[Any]) -> bool:
    return bool(f.metadata.get("omitted"))


T = TypeVar("T")


def _key(f: dataclasses.Field[Any]) -> str:
    return str(f.metadata.get("json", f.name))


def _path(where: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{where}[{key}]"
    return f"{where}.{key}" if where else key


ReadFn = typing.Callable[["Reader", Any, str], Any]
_READERS: dict[Any, ReadFn] = {}


class Reader:
    """Reads JSON data into model objects; counts proof steps (tree nodes, winding pieces) across one certificate.

    Each layout type is compiled once into a reading function (dispatch on the type hints happens at compile
    time, not per value)."""

    def __init__(self) -> None:
        self.proof_steps = 0
        self._node_weight = 1
        self.orders: dict[int, str] = {}
        """The order N of every Q(zeta_N) an exact value was read in, with the path of its first value."""

    def read(self, cls: type[T], data: Any, where: str = "") -> T:
        """An instance of the dataclass ``cls`` from ``data`` (a SchemaError naming the field on any mismatch)."""
        return typing.cast(T, _reader_for(cls)(self, data, where))

    def count_steps(self, count: int, where: str) -> None:
        """Count ``count`` proof steps read at ``where`` against the certificate's budget."""
        self.proof_steps += count
        if self.proof_steps > MAX_PROOF_STEPS:
            raise SchemaError(
                f"{where}: the certificate's proofs (tree nodes and winding pieces) hold more than {MAX_PROOF_STEPS} "
                "proof steps"
            )

    def _tree(self, data: Any, where: str, depth: int) -> Any:
        self.count_steps(self._node_weight, where)
        if isinstance(data, str):
            if data not in Tree.LEAVES:
                raise SchemaError(f"{where}: a tree leaf is '+', '-' or '?', got {data[:10]!r}")
            return data
        if not isinstance(data, list) or not 1 <= len(data) <= 4:
            raise SchemaError(f"{where}: a tree node is a list of 1 to 4 subtrees, got {brief(data)}")
        if depth >= MAX_DEPTH:
            raise SchemaError(f"{where}: a tree deeper than {MAX_DEPTH} levels")
        return Tree(self._tree(item, _path(where, i), depth + 1) for i, item in enumerate(data))


def _reader_for(tp: Any) -> ReadFn:
    """The compiled reader of a layout type (memoised; a dataclass is registered before its fields are compiled,
    so a layout may refer to itself)."""
    fn = _READERS.get(tp)
    if fn is None:
        fn = _compile(tp)
        _READERS[tp] = fn
    return fn


def _compile(tp: Any) -> ReadFn:
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        base, *extras = typing.get_args(tp)
        inner = _reader_for(base)

        steps = next((extra for extra in extras if isinstance(extra, ProofSteps)), None)
        of_trees = typing.get_origin(base) is tuple and typing.get_args(base)[0] is Tree

        def annotated(reader: Reader, data: Any, where: str) -> Any:
            for extra in extras:  # a list's length before its contents
                if isinstance(extra, MaxItems) and isinstance(data, (list, dict)):
                    _bound(extra, data, where)
            if steps is not None and not of_trees and isinstance(data, list):
                reader.count_steps(steps.weight * len(data), where)
            saved = reader._node_weight
            if steps is not None and of_trees:
                reader._node_weight = steps.weight
            try:
                value = inner(reader, data, where)
            finally:
                reader._node_weight = saved
            for extra in extras:
                _bound(extra, value, where)
            return value

        return annotated
    if origin in (Union, types.UnionType):
        return _compile_union(typing.get_args(tp))
    if origin is Literal:
        allowed = typing.get_args(tp)
        options = ", ".join(repr(o) for o in allowed)

        def literal(reader: Reader, data: Any, where: str) -> Any:
            if not isinstance(data, (str, int)) or data not in allowed:
                raise SchemaError(f"{where} must be one of {options}, got {brief(data)}")
            return data

        return literal
    if origin is tuple:
        return _compile_tuple(typing.get_args(tp))
    if origin is dict:
        value_reader = _reader_for(typing.get_args(tp)[1])

        def mapping(reader: Reader, data: Any, where: str) -> Any:
            if not isinstance(data, dict):
                raise SchemaError(f"{where} must be an object, got {_kind(data)}")
            if len(data) > MAX_ITEMS:
                raise SchemaError(f"{where} holds more than {MAX_ITEMS} entries")
            out = {}
            for key, item in data.items():
                if not isinstance(key, str) or len(key) > MAX_TEXT:
                    raise SchemaError(f"{where} has a malformed key")
                out[key] = value_reader(reader, item, _path(where, key))
            return out

        return mapping
    if tp is Tree:
        return lambda reader, data, where: reader._tree(data, where, 0)
    if tp is ExactValue:
        return _read_exact
    if dataclasses.is_dataclass(tp):
        return _compile_object(typing.cast(type, tp))
    if isinstance(tp, type) and issubclass(tp, enum.Enum):
        members = {m.value: m for m in tp}
        shown = ", ".join(map(repr, members))

        def member(reader: Reader, data: Any, where: str) -> Any:
            if not isinstance(data, str) or data not in members:
                raise SchemaError(f"{where} must be one of {shown}, got {brief(data)}")
            return members[data]

        return member
    scalar = _scalar_reader(tp)
    return lambda reader, data, where: scalar(data, where)


def _read_exact(reader: Reader, data: Any, where: str) -> ExactValue:
    value = ExactValue.read(data, where)
    reader.orders.setdefault(value.order, where)
    return value


def _compile_object(cls: type) -> ReadFn:
    fields: list[tuple[str, str, ReadFn]] = []
    keys: set[str] = set()
    defaults: dict[str, Any] = {}
    # a plain frozen dataclass (no __post_init__, no slots) is filled in directly: the reader supplies every field,
    # so this is what its __init__ would do, without one object.__setattr__ call per field
    direct = not hasattr(cls, "__post_init__") and not hasattr(cls, "__slots__")
    new = object.__new__

    def read_object(reader: Reader, data: Any, where: str) -> Any:
        if not isinstance(data, dict):
            raise SchemaError(f"{where or 'the certificate'} must be an object, got {_kind(data)}")
        if not keys.issuperset(data):
            for key in data:
                if key not in keys:
                    where_key = _path(where, brief(key, 200))
                    raise SchemaError(f"unexpected field {where_key} (this schema has no such field)")
        prefix = f"{where}." if where else ""
        values = {}
        for name, key, fn in fields:
            if key not in data:
                if key not in defaults:
                    raise SchemaError(f"missing field {_path(where, key)}")
                values[name] = defaults[key]
                continue
            values[name] = fn(reader, data[key], prefix + key)
        if direct:
            obj: Any = new(cls)
            obj.__dict__.update(values)
            return obj
        return cls(**values)

    _READERS[cls] = read_object
    hints = typing.get_type_hints(cls, include_extras=True)
    for f in dataclasses.fields(cls):
        fields.append((f.name, _key(f), _reader_for(hints[f.name])))
        keys.add(_key(f))
        if _omitted(f):
            defaults[_key(f)] = f.default
    return read_object


def _compile_union(options: tuple[Any, ...]) -> ReadFn:
    nullable = type(None) in options
    literal_values = [v for o in options if typing.get_origin(o) is Literal for v in typing.get_args(o)]
    others = [o for o in options if o is not type(None) and typing.get_origin(o) is not Literal]
    inner = _reader_for(others[0]) if len(others) == 1 else None

    def union(reader: Reader, data: Any, where: str) -> Any:
        if data is None:
            if nullable:
                return None
            raise SchemaError(f"{where} must not be null")
        if isinstance(data, (str, int)) and data in literal_values:
            return data
        if inner is None:
            raise SchemaError(f"{where}: ambiguous layout")
        return inner(reader, data, where)

    return union


def _compile_tuple(args: tuple[Any, ...]) -> ReadFn:
    if len(args) == 2 and args[1] is Ellipsis:
        item_reader = _reader_for(args[0])

        def sequence(reader: Reader, data: Any, where: str) -> Any:
            if not isinstance(data, list):
                raise SchemaError(f"{where} must be a list, got {_kind(data)}")
            if len(data) > MAX_ITEMS:
                raise SchemaError(f"{where} holds more than {MAX_ITEMS} entries")
            return tuple(item_reader(reader, item, f"{where}[{i}]") for i, item in enumerate(data))

        return sequence
    readers = [_reader_for(a) for a in args]

    def fixed(reader: Reader, data: Any, where: str) -> Any:
        if not isinstance(data, list):
            raise SchemaError(f"{where} must be a list, got {_kind(data)}")
        if len(data) != len(readers):
            raise SchemaError(f"{where} must be a list of {len(readers)} entries, got {len(data)}")
        return tuple(fn(reader, item, f"{where}[{i}]") for i, (fn, item) in enumerate(zip(readers, data, strict=True)))

    return fixed


def _kind(data: Any) -> str:
    return "null" if data is None else type(data).__name__


def _bound(extra: Any, value: Any, where: str) -> None:
    if isinstance(extra, Range):
        low, high = extra.low, extra.high
        if (low is not None and value < low) or (high is not None and value > high):
            bounds = f">= {low}" if high is None else f"<= {high}" if low is None else f"in {low}..{high}"
            raise SchemaError(f"{where} must be an integer {bounds}, got {brief(value)}")
    elif isinstance(extra, MaxItems) and len(value) > extra.count:
        raise SchemaError(f"{where} holds {len(value)} entries, at most {extra.count} are allowed")


def _read_bool(data: Any, where: str) -> bool:
    if type(data) is not bool:
        raise SchemaError(f"{where} must be true or false, got {brief(data)}")
    return data


def _read_int(data: Any, where: str) -> int:
    if type(data) is not int:
        shown = f"the string {data[:20]!r}" if isinstance(data, str) else brief(data)
        raise SchemaError(f"{where} must be an integer, got {shown}")
    return data


def _read_str(data: Any, where: str) -> str:
    if not isinstance(data, str):
        raise SchemaError(f"{where} must be a string, got {_kind(data)}")
    if len(data) > MAX_TEXT:
        raise SchemaError(f"{where} is longer than {MAX_TEXT} characters")
    return data


def _read_fraction(data: Any, where: str) -> Fraction:
    q = read_rational(data, where)
    return Fraction(int(q.p), int(q.q))


_SCALARS: dict[Any, typing.Callable[[Any, str], Any]] = {
    bool: _read_bool,
    int: _read_int,
    str: _read_str,
    fmpq: read_rational,
    Fraction: _read_fraction,
    arb: read_real_ball,
    acb: read_complex_ball,
}


def _scalar_reader(tp: Any) -> typing.Callable[[Any, str], Any]:
    fn = _SCALARS.get(tp)
    if fn is None:
        raise TypeError(f"the layout has no reader for {tp!r}")
    return fn


WriteFn = typing.Callable[[Any], Any]
_WRITERS: dict[type, WriteFn] = {}


def write(value: Any) -> Any:
    """The JSON form of a model object (dataclasses, tuples, enums, numbers and balls)."""
    fn = _WRITERS.get(type(value))
    if fn is None:
        fn = _writer_for(type(value))
        _WRITERS[type(value)] = fn
    return fn(value)


def _write_str(value: str) -> str:
    """Text as written; longer than a reader accepts (MAX_TEXT) is refused, so no certificate is written that its
    checker must reject as malformed."""
    if len(value) > MAX_TEXT:
        raise SchemaError(f"a text of {len(value)} characters is longer than a certificate holds ({MAX_TEXT})")
    return value


def _writer_for(cls: type) -> WriteFn:
    """The writer of one runtime type (memoised by ``write``)."""
    if cls is ExactValue:
        return lambda value: value.to_json()
    if dataclasses.is_dataclass(cls):
        names = [(_key(f), f.name) for f in dataclasses.fields(cls)]
        optional = [(_key(f), f.name) for f in dataclasses.fields(cls) if _omitted(f)]
        if optional:
            required = [(k, name) for k, name in names if (k, name) not in optional]

            def with_optional(value: Any) -> Any:
                out = {key: write(getattr(value, name)) for key, name in required}
                out.update({key: write(getattr(value, name)) for key, name in optional if getattr(value, name)})
                return out

            return with_optional
        if hasattr(cls, "__slots__"):
            return lambda value: {key: write(getattr(value, name)) for key, name in names}
        return lambda value: {key: write(value.__dict__[name]) for key, name in names}
    if issubclass(cls, enum.Enum):
        return lambda value: value.value
    if cls is str:
        return _write_str
    if cls in (bool, int, type(None)):
        return lambda value: value
    if issubclass(cls, tuple):
        return lambda value: [write(v) for v in value]
    if issubclass(cls, dict):
        return lambda value: {k: write(v) for k, v in value.items()}
    if cls is fmpq:
        return rational
    if cls is Fraction:
        return lambda value: rational(fmpq(value.numerator, value.denominator))
    if cls is arb:
        return real_ball
    if cls is acb:
        return complex_ball
    raise TypeError(f"no JSON form for {cls.__name__}")


__all__ = ["MaxItems", "ProofSteps", "Range", "Reader", "T", "Tree", "json_name", "omitted_when_empty", "write"]
