"""How much a run says and whether in colour (``--quiet``, ``--verbose``, ``--color``), set once per run."""

from __future__ import annotations

import enum
import os
import sys
from dataclasses import dataclass
from typing import TYPE_CHECKING, TextIO

if TYPE_CHECKING:
    from rich.console import Console

COLORS = ("auto", "always", "never")
"""``--color``: auto (on a terminal when NO_COLOR is unset), always, never (no ANSI escape at all)."""


class Level(enum.IntEnum):
    """How much the commands print: the final verdict line and errors, the tables, or every reason and check too."""

    QUIET = 0
    NORMAL = 1
    VERBOSE = 2


@dataclass
class Settings:
    """The output settings of this run."""

    level: Level = Level.NORMAL
    color: str = "auto"


SETTINGS = Settings()


def configure(level: Level, color: str) -> None:
    """Set the output level and colour mode of this run (the command line does, from its global options)."""
    if color not in COLORS:
        raise ValueError(f"unknown colour mode {color!r}")
    SETTINGS.level, SETTINGS.color = level, color


def quiet() -> bool:
    """Whether only the final verdict line and errors are printed (``--quiet``)."""
    return SETTINGS.level is Level.QUIET


def verbose() -> bool:
    """Whether every reason and per-check detail is printed (``--verbose``)."""
    return SETTINGS.level is Level.VERBOSE


def escapes_allowed() -> bool:
    """Whether any ANSI escape may be written (not with ``--color never``: then a terminal gets plain progress lines
    instead of a live bar, which moves the cursor)."""
    return SETTINGS.color != "never"


def coloured(stream: TextIO) -> bool:
    """Whether output on ``stream`` is coloured: always, never, or (auto) when it is a terminal and NO_COLOR is unset
    or empty (https://no-color.org)."""
    if SETTINGS.color != "auto":
        return SETTINGS.color == "always"
    return is_terminal(stream) and not os.environ.get("NO_COLOR")


def console(stderr: bool = False) -> Console:
    """A rich console on stdout (or stderr) that follows ``--color``: a terminal's own width; piped into a file or a
    log, wide enough that no table cell is cut; without colour, no ANSI escape at all."""
    from rich.console import Console  # here: ``rigsub --help`` needs no rich

    stream = sys.stderr if stderr else sys.stdout
    terminal = is_terminal(stream)
    width = None if terminal else 240
    if not coloured(stream):
        return Console(stderr=stderr, width=width, color_system=None, force_terminal=False if not terminal else None)
    return Console(stderr=stderr, width=width, force_terminal=True, color_system="auto" if terminal else "standard")


def is_terminal(stream: TextIO) -> bool:
    """Whether ``stream`` is a terminal (False for a replaced or closed stream)."""
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # replaced or closed
        return False
