"""Archived stores are readable: report and check --store open a store read-only and never write it."""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import sqlite3
import subprocess
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from rigsub.cli import main
from rigsub.kernel.errors import RigsubError
from rigsub.sweep.store import Store


@contextlib.contextmanager
def read_only(folder: Path) -> Iterator[None]:
    """``folder`` made read-only for this process: by its mode, or for root (whom modes do not stop) by a read-only
    bind mount onto itself. Skips where neither makes it read-only."""
    if os.geteuid() != 0:
        folder.chmod(0o555)
        undo = ["chmod", "755", str(folder)]
    else:
        done = subprocess.run(["mount", "--bind", "-o", "ro", str(folder), str(folder)], capture_output=True)
        if done.returncode != 0:
            pytest.skip(f"root cannot make a read-only directory here (mount: {done.stderr.decode().strip()})")
        undo = ["umount", str(folder)]
    try:
        with pytest.raises(OSError):
            tempfile.NamedTemporaryFile(dir=folder).close()
        yield
    finally:
        if subprocess.run(undo).returncode != 0:  # something still holds a file open in it: detach it anyway
            subprocess.run(["umount", "--lazy", str(folder)], check=True)
            pytest.fail(f"a file in {folder} was still open after the test")


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _swept(folder: Path) -> Path:
    folder.mkdir()
    store = folder / "s.db"
    assert main(["sweep", "loop", "-n", "3..5", "--store", str(store), "--workers", "1", "--progress", "never"]) == 0
    return store


def test_report_and_check_read_a_store_in_a_read_only_directory(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    store = _swept(tmp_path / "archive")
    before = _digest(store)
    assert sorted(p.name for p in store.parent.iterdir()) == ["s.db"]  # closed cleanly: no write-ahead log left
    capsys.readouterr()
    with read_only(store.parent):
        assert main(["report", str(store), "--against", str(store)]) == 0
        out = capsys.readouterr().out
        assert "3..5" in out and "no verdict or enclosure changed" in out
        assert main(["check", "--store", str(store), "--all", "--workers", "1"]) == 0
        assert "3 of 3 certificates check" in capsys.readouterr().out
        with Store(store, read_only=True) as opened:
            assert opened.count() == 3
    assert _digest(store) == before


def test_a_read_only_copy_with_unmerged_changes_is_refused_not_read_stale(tmp_path: Path) -> None:
    """A store copied while a sweep was writing it has changes only in its -wal file; read as immutable, those rows
    would silently be missing: the reader says why it cannot read it instead."""
    live = _swept(tmp_path / "live")
    writer = sqlite3.connect(live)
    writer.execute("PRAGMA wal_autocheckpoint = 0")
    writer.execute("UPDATE results SET reason = 'changed' WHERE valence = 3")
    writer.commit()
    copy = tmp_path / "copy"
    copy.mkdir()
    for name in ("s.db", "s.db-wal"):
        shutil.copy(live.parent / name, copy / name)
    writer.close()
    assert (copy / "s.db-wal").stat().st_size > 0
    with read_only(copy), pytest.raises(RigsubError, match=r"write-ahead log .* holds changes"):
        Store(copy / "s.db", read_only=True)


def test_readers_open_sqlite_read_only(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Wherever the store lives (also where permissions are not enforced, as for root): report and check --store
    connect with SQLite's mode=ro, and the database file is not written."""
    store = _swept(tmp_path / "store")
    before = _digest(store)
    opened: list[tuple[Any, ...]] = []
    real = sqlite3.connect

    def recording(*args: Any, **kwargs: Any) -> sqlite3.Connection:
        opened.append((*args, kwargs.get("uri", False)))
        return real(*args, **kwargs)

    monkeypatch.setattr(sqlite3, "connect", recording)
    assert main(["report", str(store)]) == 0
    assert main(["check", "--store", str(store), "--workers", "1"]) == 0
    assert len(opened) == 2
    assert all(uri and str(target).endswith("/s.db?mode=ro") for target, *_, uri in opened)
    assert _digest(store) == before


def test_a_sweep_into_an_unwritable_directory_is_refused_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "archive"
    folder.mkdir()
    with read_only(folder):
        assert main(["sweep", "loop", "-n", "3..5", "--store", str(folder / "s.db"), "--progress", "never"]) == 2
    err = capsys.readouterr().err
    assert "cannot write into the directory" in err and err.count("\n") == 1
