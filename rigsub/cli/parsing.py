"""The frame of the command line: exit codes, the parser with one-line errors, global options, error output."""

from __future__ import annotations

import argparse
import json
import re
import sys
import textwrap
from collections.abc import Sequence
from typing import Any, NoReturn

from rigsub.kernel.errors import RigsubError, did_you_mean
from rigsub.ui.output import COLORS, Level

EXIT_OK = 0
EXIT_REFUTED = 1
EXIT_USAGE = 2
EXIT_INCONCLUSIVE = 3
EXIT_PIPE_CLOSED = 141
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143

EXIT_CODES = "Exit codes: 0 all certified, 1 some refuted, 2 usage error, 3 some inconclusive."


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread and handled like Ctrl-C: work stops, what was stored stays."""


class UsageError(RigsubError):
    """An error of the command line itself (an unknown option, a missing argument), found by argparse."""


_INVALID_CHOICE = re.compile(r"invalid choice: '([^']*)' \(choose from (.*)\)")


class LinesFormatter(argparse.RawDescriptionHelpFormatter):
    """Help whose description and epilog keep their line breaks (a legend, a list of exit codes), each line wrapped
    to the terminal's width."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        return "\n".join(
            textwrap.fill(line, width, initial_indent=indent, subsequent_indent=indent) if line.strip() else ""
            for line in text.splitlines()
        )


class Parser(argparse.ArgumentParser):
    """argparse whose errors are UsageError (one line, exit code 2, JSON under --json), with the closest choice, and
    whose help keeps the line breaks of descriptions and epilogs."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", LinesFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        wrong = _INVALID_CHOICE.search(message)
        if wrong is not None:
            hint = did_you_mean(wrong.group(1), re.findall(r"'([^']*)'", wrong.group(2)))
            message = message.replace(f"'{wrong.group(1)}'", f"'{wrong.group(1)}'{hint}", 1)
        where = f"rigsub {self.prog.split()[-1]}" if " " in self.prog else "rigsub"
        raise UsageError(f"{message} (see '{where} --help')")


def add_global_options(p: argparse.ArgumentParser, suppress: bool = False) -> None:
    """--quiet, --verbose and --color: on the main parser with their defaults, and on every command with none
    (``suppress``), so that ``rigsub -q certify ...`` and ``rigsub certify ... -q`` mean the same."""

    def default(value: object) -> object:
        return argparse.SUPPRESS if suppress else value

    group = p.add_argument_group("output")
    loudness = group.add_mutually_exclusive_group()
    loudness.add_argument(
        "--quiet",
        "-q",
        dest="level",
        action="store_const",
        const=Level.QUIET,
        default=default(Level.NORMAL),
        help="print only the final verdict line (and errors); no progress",
    )
    loudness.add_argument(
        "--verbose",
        "-v",
        dest="level",
        action="store_const",
        const=Level.VERBOSE,
        default=default(Level.NORMAL),
        help="print every valence's reason and the detail of every check",
    )
    group.add_argument(
        "--color",
        choices=COLORS,
        default=default("auto"),
        help="colour: auto (default: on a terminal, unless NO_COLOR is set), always, never (no ANSI escapes)",
    )


def wants_json(argv: Sequence[str]) -> bool:
    """Whether the command line asks for JSON (``--json``, or a prefix argparse accepts for it), known before it is
    parsed, so that even argparse's own errors come as JSON."""
    options = argv[: list(argv).index("--")] if "--" in argv else argv
    return any(len(a) >= 4 and "--json".startswith(a) for a in options)


def print_error(message: str, code: int, as_json: bool, prefix: str = "rigsub: error") -> int:
    """Print an error on stderr, one line: ``rigsub: error: ...`` or, under --json, ``{"error": ..., "exit_code":
    ...}``; returns the exit code."""
    if as_json:
        print(json.dumps({"error": message, "exit_code": code}), file=sys.stderr)
    else:
        print(f"{prefix}: {message}", file=sys.stderr)
    return code
