# PYTHON_ARGCOMPLETE_OK
"""Commands: parsing, readable tables, progress, JSON lines and exit codes. No mathematics here.

One module per command (``add_parser`` and ``run``); adding a command is adding a module and naming it in
rigsub.cli.commands.SUMMARIES. A run imports only the module of its command.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import signal
import stat
import sys
from collections.abc import Callable, Collection, Sequence
from typing import Any

from rigsub.cli.commands import SUMMARIES
from rigsub.cli.parsing import (
    EXIT_INTERRUPTED,
    EXIT_PIPE_CLOSED,
    EXIT_TERMINATED,
    EXIT_USAGE,
    Parser,
    Terminated,
    UsageError,
    add_global_options,
    print_error,
    wants_json,
)
from rigsub.kernel.errors import RigsubError
from rigsub.ui.output import configure
from rigsub.ui.text import degrade_standard_streams
from rigsub.version import __version__

EPILOG = """\
Exit codes: 0 all certified / ok, 1 some refuted or a check failed, 2 usage error, 3 inconclusive.
With --json, an error is one JSON object on stderr: {"error": "...", "exit_code": N}.
Shell completion (argcomplete): eval "$(register-python-argcomplete rigsub)"."""


class _Version(argparse.Action):
    """--version: rigsub's, python-flint's and FLINT's (FLINT is imported only when asked)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: Any) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, help="show the versions and exit")

    def __call__(self, parser: argparse.ArgumentParser, *args: Any, **kwargs: Any) -> None:
        from rigsub.version import versions

        print(" ".join(f"{k} {v}" for k, v in versions().items()))
        parser.exit()


def build_parser(commands: Collection[str] | None = None) -> argparse.ArgumentParser:
    """The ``rigsub`` argument parser: the global options and one subcommand per module of rigsub.cli (each adds its
    own parser). Only the ``commands`` given (default: all) are imported and get their full parsers; the others are
    listed by their summaries, so that ``rigsub --help`` and ``rigsub schemes`` load none of the proof machinery."""
    parser = Parser(
        prog="rigsub",
        description=(
            "Rigorous verification of C1 smoothness of subdivision surfaces at extraordinary vertices.\n"
            "Every decision is exact or made with Arb balls (python-flint); verdicts are certified, "
            "refuted (with a witness) or inconclusive (with the reason)."
        ),
        epilog=EPILOG,
    )
    parser.add_argument("--version", action=_Version)
    add_global_options(parser)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for name, summary in SUMMARIES.items():
        if commands is None or name in commands:
            importlib.import_module(f"rigsub.cli.{name}").add_parser(sub)
            for command in _with_actions(sub.choices[name]):
                add_global_options(command, suppress=True)
        else:
            sub.add_parser(name, help=summary)
    return parser


def _with_actions(command: argparse.ArgumentParser) -> list[argparse.ArgumentParser]:
    """A command's parser and those of its actions ('schemes show', 'schemes export'), so that the global options
    are accepted after any of them."""
    nested = [
        parser
        for action in command._actions
        if isinstance(action, argparse._SubParsersAction)
        for parser in action.choices.values()
    ]
    return [command, *nested]


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; returns its exit code. Output degrades to ASCII on streams that are not UTF-8; a reader that
    goes away (``| head``) ends the command quietly with 141 (128 + SIGPIPE, what a shell reports for a pipe)."""
    degrade_standard_streams()
    previous = _terminate_like_interrupt()
    try:
        code = _run(list(sys.argv[1:] if argv is None else argv))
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


def _run(argv: list[str]) -> int:
    as_json = wants_json(argv)
    if "_ARGCOMPLETE" in os.environ:
        _complete(build_parser())
    command = _command_in(argv)
    parser = build_parser(() if command is None else (command,))
    try:
        args = parser.parse_args(argv)
    except UsageError as err:
        return print_error(str(err), EXIT_USAGE, as_json)
    except SystemExit as exc:  # --help, --version
        return int(exc.code) if isinstance(exc.code, int) else EXIT_USAGE
    configure(args.level, args.color)
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    as_json = as_json or bool(getattr(args, "json", False))
    handler: Callable[[argparse.Namespace], int] = args.handler
    try:
        return handler(args)
    except RigsubError as err:
        return print_error(str(err), EXIT_USAGE, as_json)
    except BrokenPipeError:
        raise
    except OSError as err:
        return print_error(f"{err.strerror or err}: {err.filename or ''}".rstrip(": "), EXIT_USAGE, as_json)
    except KeyboardInterrupt as stop:
        what = "terminated (SIGTERM)" if isinstance(stop, Terminated) else "interrupted"
        code = EXIT_TERMINATED if isinstance(stop, Terminated) else EXIT_INTERRUPTED
        return print_error(what + (f": {stop}" if str(stop) else ""), code, as_json, prefix="rigsub")


def _command_in(argv: Sequence[str]) -> str | None:
    """The command an argument list names (its first word that is not an option or the value of --color), or None:
    the one command whose parser is built in full."""
    words = iter(argv)
    for word in words:
        if word == "--":
            return None
        if word.startswith("--col") and "=" not in word:
            next(words, None)
        elif not word.startswith("-"):
            return word if word in SUMMARIES else None
    return None


def _complete(parser: argparse.ArgumentParser) -> None:
    """Shell completion by argcomplete (``eval "$(register-python-argcomplete rigsub)"``); without it, nothing."""
    try:
        import argcomplete
    except ImportError:
        return
    argcomplete.autocomplete(parser)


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


def __getattr__(name: str) -> Any:
    """The command modules and ``parse_params``, ``parse_valences`` (rigsub.cli.common), loaded when first used."""
    if name in SUMMARIES:
        return importlib.import_module(f"rigsub.cli.{name}")
    if name in ("parse_params", "parse_valences"):
        return getattr(importlib.import_module("rigsub.cli.common"), name)
    raise AttributeError(f"module 'rigsub.cli' has no attribute '{name}'")


__all__ = ["__version__", "build_parser", "main", "parse_params", "parse_valences"]
