"""The certificate schema shared by producer and checker: version, lossless encodings of balls and exact numbers.

A real ball is {"mid": "M*2^E", "rad": "M*2^E"} with integers M, E: the
binary midpoint and radius exactly, so a checker reads back precisely the
ball that was proved. Rationals are "p/q" strings; elements of Q(zeta_N) are
{"order": N, "coeffs": ["p/q", ...]} (coefficients of a polynomial in zeta_N).
"""

from __future__ import annotations

import json
import re
from typing import Any

from flint import acb, arb, arf, fmpq, fmpz

SCHEMA = "rigsub-certificate"
SCHEMA_VERSION = 2
COORDINATE_UNIT = 6
"""Chart coordinates in certificates (labels, cells) are integers in units of 1/6 of a lattice step."""


class SchemaError(ValueError):
    """A certificate that is not well-formed (missing field, wrong type, wrong version)."""


def dyadic(x: arf | arb) -> str:
    """An exact binary number as 'M*2^E'."""
    man, exp = x.man_exp()
    return f"{int(man)}*2^{int(exp)}"


def parse_dyadic(text: Any) -> arb:
    """The exact point M*2^E (an arb with radius 0)."""
    if not isinstance(text, str):
        raise SchemaError(f"expected a dyadic number 'M*2^E', got {text!r}")
    man_text, sep, exp_text = text.partition("*2^")
    try:
        if not sep:
            raise ValueError
        man, exp = int(man_text), int(exp_text)
    except ValueError:
        raise SchemaError(f"malformed dyadic number {text!r}") from None
    if abs(exp) > 10**6:
        raise SchemaError(f"dyadic exponent out of range in {text!r}")
    return arb(arf((fmpz(man), fmpz(exp))))


def real_ball(x: arb) -> dict[str, str]:
    """A real ball, losslessly."""
    return {"mid": dyadic(x.mid()), "rad": dyadic(x.rad())}


def complex_ball(z: acb) -> dict[str, dict[str, str]]:
    return {"re": real_ball(z.real), "im": real_ball(z.imag)}


def read_real(data: Any) -> arb:
    """The ball [mid - rad, mid + rad], exactly as written."""
    if not isinstance(data, dict) or set(data) != {"mid", "rad"}:
        raise SchemaError(f"expected a ball {{'mid', 'rad'}}, got {str(data)[:80]}")
    mid, rad = parse_dyadic(data["mid"]), parse_dyadic(data["rad"])
    if rad < 0:
        raise SchemaError("negative ball radius")
    return mid + arb(0, rad) if not rad.is_zero() else mid


def read_complex(data: Any) -> acb:
    if not isinstance(data, dict) or set(data) != {"re", "im"}:
        raise SchemaError(f"expected a complex ball {{'re', 'im'}}, got {str(data)[:80]}")
    return acb(read_real(data["re"]), read_real(data["im"]))


def rational(q: fmpq) -> str:
    return str(q) if q.q != 1 else str(q.p)


def read_rational(text: Any) -> fmpq:
    if not isinstance(text, str) or not re.match(r"^-?\d+(/\d+)?$", text):
        raise SchemaError(f"expected an exact rational 'p/q', got {text!r}")
    p, _, q = text.partition("/")
    if q and int(q) == 0:
        raise SchemaError("zero denominator")
    return fmpq(int(p), int(q) if q else 1)


def dumps(data: dict[str, Any]) -> str:
    """The canonical JSON text (sorted keys) used for files and hashes."""
    return json.dumps(data, sort_keys=True, separators=(",", ":"))


def loads(text: str) -> dict[str, Any]:
    """Parse a certificate, checking the schema name and version."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise SchemaError(f"not JSON: {err.msg} at line {err.lineno} column {err.colno}") from None
    if not isinstance(data, dict):
        raise SchemaError("a certificate is a JSON object")
    if data.get("schema") != SCHEMA:
        raise SchemaError(f"not a rigsub certificate (schema {data.get('schema')!r})")
    version = data.get("schema_version")
    if type(version) is not int:
        raise SchemaError(f"schema_version must be the integer {SCHEMA_VERSION}, got {version!r}")
    if version != SCHEMA_VERSION:
        raise SchemaError(f"unsupported schema version {version!r} (this checker reads {SCHEMA_VERSION})")
    return data


def field_path(where: str, *path: str | int) -> str:
    """'where.a[2].b': list indices in brackets, object keys after dots."""
    out = where
    for key in path:
        out = f"{out}[{key}]" if isinstance(key, int) else (f"{out}.{key}" if out else str(key))
    return out


def field(data: Any, *path: str | int, at: str = "") -> Any:
    """data[path...] or a SchemaError naming the missing field (``at``: the path of ``data`` in the certificate).

    A missing object key is named with the object that lacks it ('missing field trees in cones'), a missing
    list entry by its full path ('missing field cones.trees[2]').
    """
    current = data
    for depth, key in enumerate(path):
        try:
            if isinstance(key, int) and (not isinstance(current, list) or key < 0):
                raise IndexError(key)
            current = current[key]
        except (KeyError, IndexError, TypeError):
            parent = field_path(at, *path[:depth])
            if isinstance(key, int):
                raise SchemaError(f"missing field {field_path(parent, key)}") from None
            raise SchemaError(f"missing field {key}" + (f" in {parent}" if parent else "")) from None
    return current
