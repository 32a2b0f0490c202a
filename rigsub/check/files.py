"""Reading certificate files safely: regular files only (never a FIFO or a device), with a size cap."""

from __future__ import annotations

import os
import re
import stat
from pathlib import Path

from rigsub.kernel.limits import MAX_FILE_BYTES


class Unreadable(Exception):
    """A path that is not read (not a regular file, too large, unreadable), with the reason."""


def read_bounded(path: Path, limit: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes (Unreadable otherwise, with the reason).

    The file is opened without blocking and checked to be regular before anything is read, so a FIFO or a device
    (also behind a symbolic link) is refused at once rather than read forever.
    """
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except OSError as err:
        raise Unreadable(f"cannot open: {err.strerror}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise Unreadable("not a regular file (a FIFO, device or directory is never read)")
        if info.st_size > limit:
            raise Unreadable(f"larger than {limit} bytes")
        chunks = []
        total = 0
        while True:
            chunk = os.read(fd, 1 << 20)
            if not chunk:
                break
            total += len(chunk)
            if total > limit:
                raise Unreadable(f"larger than {limit} bytes")
            chunks.append(chunk)
        return b"".join(chunks)
    except OSError as err:
        raise Unreadable(f"cannot read: {err.strerror}") from None
    finally:
        os.close(fd)


def natural_key(path: Path) -> list[str | int]:
    """Sort key that puts loop-n9 before loop-n10."""
    return [int(part) if k % 2 else part for k, part in enumerate(re.split(r"([0-9]+)", path.name))]


def certificate_paths(arguments: list[str]) -> list[tuple[Path, str | None]]:
    """Every certificate named (directories expanded to their *.json entries, in natural order), each with None or
    the reason it is skipped (not a regular file); a name that does not exist is skipped with its reason too."""
    out: list[tuple[Path, str | None]] = []
    for text in arguments:
        path = Path(text)
        if path.is_dir():
            entries = sorted(path.glob("*.json"), key=natural_key)
            if not entries:
                out.append((path, "the directory holds no certificates (*.json)"))
            for entry in entries:
                try:
                    mode = entry.stat().st_mode
                except OSError as err:
                    out.append((entry, f"cannot open: {err.strerror}"))
                    continue
                out.append((entry, None if stat.S_ISREG(mode) else "not a regular file (skipped)"))
        elif path.exists():
            out.append((path, None))
        else:
            out.append((path, "no such file or directory"))
    return out
