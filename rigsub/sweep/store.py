"""The result store of sweeps: one SQLite database (WAL mode), one row per (scheme, parameters, valence, version).

Every result is written in its own transaction with INSERT OR IGNORE on the
primary key, so a sweep killed at any moment (kill -9 included) leaves only
whole rows, a rerun skips what is stored, and two sweeps writing the same
store at once neither corrupt it nor duplicate a row (SQLite serialises the
writers; the busy timeout makes the loser wait).
"""

from __future__ import annotations

import json
import sqlite3
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, fields
from fractions import Fraction
from pathlib import Path
from typing import Any

from rigsub.kernel.errors import RigsubError
from rigsub.kernel.limits import MAX_FILE_BYTES, MAX_VALENCE

STORE_VERSION = 1

SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS results (
    scheme TEXT NOT NULL,
    params TEXT NOT NULL,
    valence INTEGER NOT NULL,
    version TEXT NOT NULL,
    verdict TEXT NOT NULL,
    reason TEXT NOT NULL,
    method TEXT NOT NULL,
    lambda TEXT,
    mu TEXT,
    p_star TEXT,
    curvature TEXT,
    precision INTEGER,
    depth INTEGER,
    seconds REAL NOT NULL,
    attempts INTEGER NOT NULL,
    worker TEXT NOT NULL,
    created TEXT NOT NULL,
    certificate BLOB,
    traceback TEXT,
    PRIMARY KEY (scheme, params, valence, version)
);
CREATE TABLE IF NOT EXISTS schemes (key TEXT PRIMARY KEY, text TEXT NOT NULL);
"""
"""``schemes`` holds the canonical text of every scheme file swept into the store, by its key NAME@DIGEST, so that
``check --store`` binds each row of a file scheme to the file its key names (a store written before it has none)."""


@dataclass(frozen=True)
class Row:
    """One stored result. Balls (lambda, mu, p_star) are JSON text of {"mid", "rad"} decimals; ``certificate`` is
    the certificate's JSON text (rows read from a store), or its zlib compression (a worker's result, stored as it
    is); an ``error`` verdict carries the traceback; ``attempts`` is the attempt on which the task finished (1
    unless a worker process died while it was running)."""

    scheme: str
    params: str
    valence: int
    version: str
    verdict: str
    reason: str
    method: str
    lambda_: str | None
    mu: str | None
    p_star: str | None
    curvature: str | None
    precision: int | None
    depth: int | None
    seconds: float
    attempts: int
    worker: str
    created: str
    certificate: str | bytes | None
    traceback: str | None

    @property
    def key(self) -> tuple[str, str, int, str]:
        """(scheme, parameters, valence, rigsub version): what identifies a row (a store holds one row per key)."""
        return (self.scheme, self.params, self.valence, self.version)

    def order(self) -> tuple[str, ParamsOrder, int, str]:
        """The row's place in every table: by scheme, parameters as exact rationals (``params_order``), valence as an
        integer, version."""
        return (self.scheme, params_order(self.params), self.valence, self.version)

    def label(self) -> str:
        """The scheme with its parameters, e.g. ``loop(alpha=1/2)``."""
        params = json.loads(self.params)
        inner = ", ".join(f"{k}={v}" for k, v in params.items())
        return f"{self.scheme}({inner})" if inner else self.scheme

    def ball(self, name: str) -> dict[str, str] | None:
        """The stored enclosure of ``lambda``, ``mu`` or ``p_star`` as a JSON ball {"mid", "rad"}, or None (not
        computed, or p* = inf)."""
        value = {"lambda": self.lambda_, "mu": self.mu, "p_star": self.p_star}[name]
        if value is None:
            return None
        data = json.loads(value)
        return data if isinstance(data, dict) else None


COLUMNS = [f.name.rstrip("_") for f in fields(Row)]


def scheme_name(key: str) -> str:
    """The scheme name of a store's scheme key: a shipped scheme's name, or 'NAME@DIGEST' for a scheme file (the
    first 12 hex digits of the SHA-256 of its canonical text, so two files with one name are two keys)."""
    return key.partition("@")[0]


ParamsOrder = tuple[tuple[str, tuple[int, Fraction, str]], ...]


def params_order(params: str) -> ParamsOrder:
    """A sort key of canonical parameters (JSON): per name, its value as an exact rational ('1/10' < '1/8' < '1/3'),
    and a value that is no rational number (a scheme file's expression) after them, by its text.

    >>> sorted(['{"a":"1/3"}', '{"a":"1/10"}', '{"a":"1/8"}', '{"a":"n/8"}'], key=params_order)
    ['{"a":"1/10"}', '{"a":"1/8"}', '{"a":"1/3"}', '{"a":"n/8"}']
    """
    return tuple((name, _value_order(str(value))) for name, value in json.loads(params).items())


def _value_order(text: str) -> tuple[int, Fraction, str]:
    try:
        return (0, Fraction(text), text)
    except (ValueError, ZeroDivisionError):
        return (1, Fraction(0), text)


def canonical_params(params: dict[str, str]) -> str:
    """Parameters as canonical JSON (sorted keys): part of a row's key."""
    return json.dumps(dict(sorted(params.items())), separators=(",", ":"))


class Store:
    """A sweep store. Opened for writing (the default), it is created with its schema if it does not exist; opened
    ``read_only`` (report, check --store) it is never written, so archived stores in read-only directories, on
    read-only media or owned by someone else can be read."""

    def __init__(self, path: str | Path, create: bool = True, *, read_only: bool = False) -> None:
        self.path = Path(path)
        self.read_only = read_only
        if (read_only or not create) and not self.path.exists():
            raise RigsubError(f"no store at '{self.path}'")
        try:
            self.db = self._connect_read_only() if read_only else self._connect_for_writing()
            try:
                self._check_version()
            except BaseException:
                self.db.close()
                raise
        except sqlite3.OperationalError as err:
            action = "read" if read_only else "open for writing"
            raise RigsubError(f"cannot {action} the store '{self.path}' (SQLite: {err})") from None
        except sqlite3.DatabaseError as err:
            raise RigsubError(f"'{self.path}' is not a rigsub store (SQLite: {err})") from None

    def _connect_for_writing(self) -> sqlite3.Connection:
        db = sqlite3.connect(self.path, timeout=120, isolation_level=None)
        db.execute("PRAGMA busy_timeout = 120000")
        db.execute("PRAGMA journal_mode = WAL")
        db.execute("PRAGMA synchronous = NORMAL")
        with _Transaction(db):
            for statement in _statements(SCHEMA):
                db.execute(statement)
            if db.execute("SELECT value FROM meta WHERE key = 'store_version'").fetchone() is None:
                db.execute("INSERT INTO meta VALUES ('store_version', ?)", (str(STORE_VERSION),))
        return db

    def _connect_read_only(self) -> sqlite3.Connection:
        """SQLite's read-only mode (URI mode=ro: no write to the database, its journal or its schema). A reader of a
        WAL database needs its shared-memory file (-shm) beside it; where that cannot be created (a read-only
        directory) and no write-ahead log holds unmerged changes, the file is opened as immutable, which needs
        nothing beside it."""
        uri = self.path.resolve().as_uri()
        db = sqlite3.connect(f"{uri}?mode=ro", uri=True, timeout=120, isolation_level=None)
        try:
            db.execute("SELECT COUNT(*) FROM sqlite_master").fetchone()
            return db
        except sqlite3.OperationalError:
            db.close()
            log = Path(f"{self.path}-wal")
            if log.exists() and log.stat().st_size > 0:
                raise RigsubError(
                    f"cannot read the store '{self.path}': its write-ahead log '{log}' holds changes and its directory "
                    "is not writable (copy the store with its -wal file somewhere writable)"
                ) from None
        return sqlite3.connect(f"{uri}?mode=ro&immutable=1", uri=True, isolation_level=None)

    def _check_version(self) -> None:
        try:
            found = self.db.execute("SELECT value FROM meta WHERE key = 'store_version'").fetchone()
            self.db.execute("SELECT COUNT(*) FROM results").fetchone()
        except sqlite3.OperationalError as err:  # no such table: some other SQLite database
            raise sqlite3.DatabaseError(str(err)) from None
        if found is None or found[0] != str(STORE_VERSION):
            version = "no version" if found is None else f"version {found[0]}"
            raise RigsubError(f"'{self.path}' is a store of {version}, this rigsub reads {STORE_VERSION}")

    def transaction(self) -> _Transaction:
        """A context manager for one SQLite transaction: BEGIN IMMEDIATE (the writer holds the lock throughout), COMMIT
        on success, ROLLBACK on an exception."""
        return _Transaction(self.db)

    def close(self) -> None:
        """Close the database connection."""
        self.db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def done(self, scheme: str, params: str, version: str) -> set[int]:
        """The valences already stored for this scheme, parameters and rigsub version."""
        cursor = self.db.execute(
            "SELECT valence FROM results WHERE scheme = ? AND params = ? AND version = ?", (scheme, params, version)
        )
        return {int(v) for (v,) in cursor}

    def add(self, row: Row) -> bool:
        """Store one result atomically; False (and nothing changed) when its key is already stored.

        The certificate is stored zlib-compressed (its JSON repeats long dyadic numbers); a worker sends it
        compressed already.
        """
        values = [getattr(row, f.name) for f in fields(Row)]
        if isinstance(row.certificate, str):
            values[COLUMNS.index("certificate")] = zlib.compress(row.certificate.encode())
        placeholders = ", ".join("?" for _ in values)
        with self.transaction():
            cursor = self.db.execute(
                f"INSERT OR IGNORE INTO results ({', '.join(COLUMNS)}) VALUES ({placeholders})", values
            )
        return cursor.rowcount == 1

    def rows(self, scheme: str | None = None) -> Iterator[Row]:
        """Rows in (scheme, params, version, valence) order."""
        query = f"SELECT {', '.join(COLUMNS)} FROM results"
        args: tuple[Any, ...] = ()
        if scheme is not None:
            query += " WHERE scheme = ?"
            args = (scheme,)
        query += " ORDER BY scheme, params, version, valence"
        position = COLUMNS.index("certificate")
        for values in self.db.execute(query, args):
            _well_typed(values)
            text = _certificate_text(values[position])
            yield Row(*(text if k == position else v for k, v in enumerate(values)))  # type: ignore[arg-type]

    def add_scheme(self, key: str, text: str) -> None:
        """Keep the canonical text of the scheme file whose store key is ``key`` (once; a second sweep adds nothing)."""
        with self.transaction():
            self.db.execute("INSERT OR IGNORE INTO schemes (key, text) VALUES (?, ?)", (key, text))

    def scheme_text(self, key: str) -> str | None:
        """The canonical text stored for a scheme file's key, or None (not stored, or a store without the table)."""
        try:
            found = self.db.execute("SELECT text FROM schemes WHERE key = ?", (key,)).fetchone()
        except sqlite3.OperationalError:  # a store written before the table existed, opened read-only
            return None
        return found[0] if found is not None and isinstance(found[0], str) else None

    def count(self) -> int:
        """The number of rows stored."""
        return int(self.db.execute("SELECT COUNT(*) FROM results").fetchone()[0])

    def integrity(self) -> str:
        """SQLite's integrity check (``ok`` for a sound database)."""
        return str(self.db.execute("PRAGMA integrity_check").fetchone()[0])


_SQLITE_TYPES = {str: "TEXT", int: "INTEGER", float: "REAL", bytes: "BLOB", type(None): "NULL"}
_TEXT = (str,)
_OPTIONAL_TEXT = (str, type(None))
_OPTIONAL_INTEGER = (int, type(None))
COLUMN_TYPES: dict[str, tuple[type, ...]] = {
    "scheme": _TEXT,
    "params": _TEXT,
    "valence": (int,),
    "version": _TEXT,
    "verdict": _TEXT,
    "reason": _TEXT,
    "method": _TEXT,
    "lambda": _OPTIONAL_TEXT,
    "mu": _OPTIONAL_TEXT,
    "p_star": _OPTIONAL_TEXT,
    "curvature": _OPTIONAL_TEXT,
    "precision": _OPTIONAL_INTEGER,
    "depth": _OPTIONAL_INTEGER,
    "seconds": (float, int),
    "attempts": (int,),
    "worker": _TEXT,
    "created": _TEXT,
    "certificate": (bytes, str, type(None)),
    "traceback": _OPTIONAL_TEXT,
}
"""The SQLite type every column of a row must hold (SQLite itself stores any type in any column)."""


def _well_typed(values: tuple[Any, ...]) -> None:
    """RigsubError naming the row and the column when a stored value is not what a sweep writes: a column of another
    type, parameters that are not a JSON object of strings, a valence outside 1..MAX_VALENCE, a negative or
    non-finite time, an attempt count below 1 (a damaged store)."""
    row = dict(zip(COLUMNS, values, strict=True))
    problem = next(
        (
            f"{name} holds a value of SQLite type {_SQLITE_TYPES.get(type(row[name]), 'unknown')}"
            for name, kinds in COLUMN_TYPES.items()
            if type(row[name]) not in kinds
        ),
        None,
    )
    if problem is None:
        if not 1 <= row["valence"] <= MAX_VALENCE:
            problem = f"valence is {row['valence']} (accepted: 1..{MAX_VALENCE})"
        elif not 0 <= row["seconds"] < float("inf"):
            problem = f"seconds is {row['seconds']} (accepted: a finite time >= 0)"
        elif row["attempts"] < 1:
            problem = f"attempts is {row['attempts']} (accepted: >= 1)"
        elif not _parameters(row["params"]):
            problem = f"params is {row['params'][:60]!r} (accepted: a JSON object of strings)"
    if problem is not None:
        raise RigsubError(
            f"the store's row {str(row['scheme'])[:60]} n={str(row['valence'])[:20]}: {problem}: the store is damaged"
        )


def _parameters(text: str) -> bool:
    try:
        data = json.loads(text)
    except ValueError:
        return False
    return isinstance(data, dict) and all(isinstance(v, str) for v in data.values())


def _certificate_text(stored: bytes | str | None) -> str | None:
    """A stored certificate's JSON text (stored as text, or zlib-compressed as sweeps store it), of at most
    MAX_FILE_BYTES (the bound of a certificate file): a row whose data is larger or expands further (a compression
    bomb), or is not zlib data of UTF-8 text, reads as a marker text, which fails the check."""
    too_large = f"<the stored certificate is not readable: it expands beyond {MAX_FILE_BYTES} bytes>"
    if stored is None or isinstance(stored, str):
        return too_large if stored is not None and len(stored) > MAX_FILE_BYTES else stored
    inflater = zlib.decompressobj()
    try:
        data = inflater.decompress(stored, MAX_FILE_BYTES + 1)
        if len(data) > MAX_FILE_BYTES or inflater.unconsumed_tail:
            return too_large
        return data.decode()
    except (zlib.error, UnicodeDecodeError):
        return "<the stored certificate is not readable: corrupt compressed data>"


class _Transaction:
    """BEGIN IMMEDIATE ... COMMIT (ROLLBACK on error): a writer holds the lock for the whole transaction."""

    def __init__(self, db: sqlite3.Connection) -> None:
        self.db = db

    def __enter__(self) -> None:
        self.db.execute("BEGIN IMMEDIATE")

    def __exit__(self, exc_type: type[BaseException] | None, *rest: object) -> None:
        self.db.execute("COMMIT" if exc_type is None else "ROLLBACK")


def _statements(script: str) -> list[str]:
    return [s.strip() for s in script.split(";") if s.strip()]
