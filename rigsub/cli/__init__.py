"""Commands: parsing, readable tables, progress, JSON lines and exit codes. No mathematics here.

One module per command (``add_parser`` and ``run``); adding a command is adding a module and naming it in
COMMANDS.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import stat
import sys
from collections.abc import Callable, Sequence
from typing import Any

from rigsub.cli import certify, check, differences, plot, report, schemes, shape, spectrum, sweep, tune
from rigsub.cli.common import (
    EXIT_INTERRUPTED,
    EXIT_PIPE_CLOSED,
    EXIT_TERMINATED,
    EXIT_USAGE,
    Parser,
    Terminated,
    parse_params,
    parse_valences,
)
from rigsub.kernel.errors import RigsubError
from rigsub.ui.text import degrade_standard_streams
from rigsub.version import __version__, versions

COMMANDS = (spectrum, shape, tune, certify, check, sweep, report, plot, differences, schemes)


def build_parser() -> argparse.ArgumentParser:
    """The ``rigsub`` argument parser: the global ``--version`` and one subcommand per module of rigsub.cli (each adds
    its own parser)."""
    parser = Parser(
        prog="rigsub",
        description=(
            "Rigorous verification of C1 smoothness of subdivision surfaces at extraordinary vertices. "
            "Every decision is exact or made with Arb balls (python-flint); verdicts are certified, refuted "
            "(with a witness) or inconclusive (with the reason)."
        ),
        epilog="Exit codes: 0 all certified / ok, 1 some refuted or a check failed, 2 usage error, 3 inconclusive.",
    )
    parser.add_argument("--version", action="version", version=" ".join(f"{k} {v}" for k, v in versions().items()))
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; returns its exit code. Output degrades to ASCII on streams that are not UTF-8; a reader that
    goes away (``| head``) ends the command quietly with 141 (128 + SIGPIPE, what a shell reports for a pipe)."""
    degrade_standard_streams()
    previous = _terminate_like_interrupt()
    try:
        code = _run(argv)
        sys.stdout.flush()  # a closed pipe shows here, not in the interpreter's last flush
        return code
    except BrokenPipeError:
        if not _writes_to_pipe(sys.stdout):
            print("rigsub: error: broken pipe", file=sys.stderr)
            return EXIT_USAGE
        _discard_stdout()
        return EXIT_PIPE_CLOSED
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _run(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code) if isinstance(exc.code, int) else EXIT_USAGE
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    handler: Callable[[argparse.Namespace], int] = args.handler
    try:
        return handler(args)
    except RigsubError as err:
        print(f"rigsub: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:
        raise
    except OSError as err:
        print(f"rigsub: error: {err.strerror or err}: {err.filename or ''}".rstrip(": "), file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt as stop:
        what = "terminated (SIGTERM)" if isinstance(stop, Terminated) else "interrupted"
        print(f"rigsub: {what}" + (f": {stop}" if str(stop) else ""), file=sys.stderr)
        return EXIT_TERMINATED if isinstance(stop, Terminated) else EXIT_INTERRUPTED


def _writes_to_pipe(stream: Any) -> bool:
    try:
        mode = os.fstat(stream.fileno()).st_mode
    except (OSError, ValueError, AttributeError):  # no file descriptor (captured, replaced)
        return False
    return stat.S_ISFIFO(mode) or stat.S_ISSOCK(mode)


def _discard_stdout() -> None:
    """Point stdout at /dev/null, so that what is still buffered does not fail again when Python exits."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


def _terminate_like_interrupt() -> signal.Handlers | Callable[..., Any] | int | None:
    """Make SIGTERM raise ``Terminated`` in the main thread (as Ctrl-C raises KeyboardInterrupt); the previous
    handler, to restore, or None when not in the main thread (where no handler can be installed)."""

    def terminate(signum: int, frame: object) -> None:
        raise Terminated()

    try:
        return signal.signal(signal.SIGTERM, terminate)
    except ValueError:
        return None


__all__ = ["__version__", "build_parser", "main", "parse_params", "parse_valences"]
