"""Checking many certificates at once: files and directories, or every row of a sweep store, in parallel worker
processes; each checked by the independent checker, bound to rigsub's shipped rules, and (for a store) bound to
its row: every column the report shows must be what the verified certificate says."""

from __future__ import annotations

import functools
import json
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path

from rigsub.api import check_bind_and_read
from rigsub.check.files import Unreadable, certificate_paths, read_bounded
from rigsub.check.report import CheckReport
from rigsub.kernel.boundary_model import BoundaryCertificate
from rigsub.kernel.errors import RigsubError
from rigsub.kernel.model import Certificate
from rigsub.schemes.file import FileScheme, scheme_from_source
from rigsub.sweep.columns import BOUND, boundary_certificate_columns, certificate_columns
from rigsub.sweep.lifeline import bind_to_coordinator, stop_pool, worker_binding
from rigsub.sweep.store import Row, Store, scheme_name
from rigsub.sweep.tasks import ERROR


@dataclass(frozen=True)
class SchemeFileSource:
    """A scheme file to bind certificates to, as text (worker processes rebuild it) and where it came from."""

    text: str
    origin: str

    def scheme(self) -> FileScheme:
        """The scheme file rebuilt from its text (with every load-time check), as in the process that read it."""
        return scheme_from_source(self.text, {}, self.origin)


@dataclass(frozen=True)
class Item:
    """One certificate to check: its name (a path, or a store row), its text (None: unreadable, see ``reason``),
    the store row it comes from and, for a row of a scheme file, that file (its text as the store keeps it)."""

    name: str
    text: bytes | str | None
    reason: str | None = None
    row: Row | None = None
    source: SchemeFileSource | None = None


def file_items(arguments: list[str]) -> list[Item]:
    """The certificates named on the command line, directories expanded (FIFOs, devices and oversized files become
    unreadable items with the reason; a name that does not exist, or a directory without certificates, is a usage
    error)."""
    for text in arguments:
        path = Path(text)
        if not path.exists():
            raise RigsubError(f"no such file or directory: '{text}'")
        if path.is_dir() and not any(path.glob("*.json")):
            raise RigsubError(f"directory '{text}' holds no certificates (*.json)")
    items = []
    for path, skipped in certificate_paths(arguments):
        if skipped is not None:
            items.append(Item(str(path), None, f"unreadable file: {skipped}"))
            continue
        try:
            items.append(Item(str(path), read_bounded(Path(path))))
        except Unreadable as err:
            items.append(Item(str(path), None, f"unreadable file: {err}"))
    return items


def store_items(path: str) -> list[Item]:
    """Every row of a store: rows with a certificate, and rows without one (an error or a missing certificate),
    which fail the check (a store is verified only when every row is). A row of a scheme file (key NAME@DIGEST) is
    bound to the file its key names: the store's text of it must hash to DIGEST, else the row fails, since its key
    claims that file's rules and a genuine certificate of other rules must not check under it."""
    items = []
    with Store(path, read_only=True) as store:
        files: dict[str, SchemeFileSource | str] = {}
        for row in sorted(store.rows(), key=Row.order):  # parameters as exact rationals, valences as integers
            name = f"{row.label()} n={row.valence} ({row.version})"
            file = _scheme_file(store, row.scheme, files) if "@" in row.scheme else None
            if isinstance(file, str):
                items.append(Item(name, None, file, row))
            elif row.certificate is not None:
                items.append(Item(name, row.certificate, None, row, file))
            elif row.verdict == ERROR:
                items.append(Item(name, None, f"the row is an error, not a checked result: {row.reason}", row))
            else:
                items.append(Item(name, None, f"the store row says {row.verdict} but holds no certificate", row))
    return items


def _scheme_file(store: Store, key: str, known: dict[str, SchemeFileSource | str]) -> SchemeFileSource | str:
    """The scheme file a store key NAME@DIGEST names, from the store's text of it, or why its rows cannot be bound."""
    if key not in known:
        text = store.scheme_text(key)
        if text is None:
            known[key] = (
                f"the store holds no text of the scheme file {key}, so its rows cannot be bound to that file "
                "(check them with --scheme-file FILE)"
            )
        else:
            source = SchemeFileSource(text, scheme_name(key))
            try:
                found = source.scheme().store_name
            except RigsubError as err:
                found = f"a text that does not load ({str(err)[:120]})"
            known[key] = (
                source if found == key else f"the store's text of the scheme file {key} is {found}, not that file"
            )
    return known[key]


def _check_one(item: Item, source: SchemeFileSource | None = None) -> tuple[str, CheckReport]:
    """The unit of parallel work (runs in a worker process); ``source`` (--scheme-file) binds every item to one
    file, else a store row of a scheme file is bound to its own."""
    assert item.text is not None
    text = item.text if isinstance(item.text, str) else item.text.decode("utf-8", "replace")
    bound = source or item.source
    report, certificate = check_bind_and_read(text, None if bound is None else bound.scheme())
    if item.row is not None and report.ok and certificate is not None:
        report = bind_row(report, item.row, certificate)
    return item.name, report


def bind_row(report: CheckReport, row: Row, certificate: Certificate | BoundaryCertificate) -> CheckReport:
    """A verified certificate (as the checker read it) must say what its store row says: scheme, parameters,
    valence (a boundary certificate's k), and every bound column (verdict, reason, lambda, mu, p*, curvature,
    precision, depth), recomputed from the certificate."""
    if isinstance(certificate, BoundaryCertificate):
        expected = boundary_certificate_columns(certificate)
        claimed = (certificate.scheme.name, dict(certificate.scheme.params), certificate.faces)
    else:
        expected = certificate_columns(certificate)
        claimed = (certificate.scheme.name, dict(certificate.scheme.params), certificate.valence)
    stored = (scheme_name(row.scheme), json.loads(row.params), row.valence)
    if stored != claimed:
        return replace(
            report,
            ok=False,
            reasons=(f"the store row is for {stored}, its certificate for {claimed}",),
        )
    for column in BOUND:
        value = getattr(row, column)
        if value != expected[column]:
            name = column.rstrip("_")
            return replace(
                report,
                ok=False,
                reasons=(
                    f"the store row's {name} is {str(value)[:80]!r}, its certificate says "
                    f"{str(expected[column])[:80]!r}",
                ),
            )
    return report


def check_items(
    items: list[Item],
    workers: int,
    on_result: Callable[[str, CheckReport], None],
    source: SchemeFileSource | None = None,
) -> dict[str, CheckReport]:
    """Check every readable item (in ``workers`` processes when there are several), unreadable ones fail with their
    reason; ``on_result`` is called as each finishes. With ``source`` each is bound to that scheme file."""
    reports: dict[str, CheckReport] = {}
    readable = [item for item in items if item.text is not None]
    pool = ProcessPoolExecutor(max_workers=workers, initializer=bind_to_coordinator, initargs=worker_binding())
    with pool:
        one = functools.partial(_check_one, source=source)
        results: Iterator[tuple[str, CheckReport]] = (
            map(one, readable)
            if workers == 1 or len(readable) < 2
            else pool.map(one, readable, chunksize=max(1, len(readable) // (8 * workers)))
        )
        try:
            for name, report in results:
                reports[name] = report
                on_result(name, report)
        except BaseException:  # interrupted: end the checker processes now
            stop_pool(pool)
            raise
    for item in items:
        if item.text is None:
            report = CheckReport(False, None, None, item.row.valence if item.row else None, (item.reason or "",))
            reports[item.name] = report
            on_result(item.name, report)
    return reports
