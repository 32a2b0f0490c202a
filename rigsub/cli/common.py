"""What every command shares: the verdicts' exit code, parsing of valences, parameters and precision, output paths."""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

from rigsub.cli.parsing import EXIT_CODES as EXIT_CODES  # the exit codes, re-exported for every command
from rigsub.cli.parsing import EXIT_INCONCLUSIVE as EXIT_INCONCLUSIVE
from rigsub.cli.parsing import EXIT_OK as EXIT_OK
from rigsub.cli.parsing import EXIT_REFUTED as EXIT_REFUTED
from rigsub.kernel.balls import DEFAULT_PRECISION
from rigsub.kernel.errors import RigsubError
from rigsub.options import MAX_VALENCE, checked_depth, checked_precision, checked_valence
from rigsub.schemes import FileScheme, Scheme, all_scheme_names, load_scheme_file, scheme_by_name_or_file
from rigsub.schemes.base import parse_rational
from rigsub.ui.progress import MODES


def parse_valences(text: str) -> list[int]:
    """'7', '3..50' or '3..10,12,20..25' -> sorted distinct valences.

    >>> parse_valences("3..5,9,4")
    [3, 4, 5, 9]
    """
    accepted = "accepted: N, A..B or a comma-separated list such as 3..10,12,20..25"
    values: set[int] = set()
    for part in text.split(","):
        item = part.strip()
        if not item:
            raise RigsubError(f"malformed valence range '{text}': empty item ({accepted})")
        if ".." in item:
            lo_text, _, hi_text = item.partition("..")
            lo, hi = _valence(lo_text, text, accepted), _valence(hi_text, text, accepted)
            if lo > hi:
                raise RigsubError(f"malformed valence range '{item}': {lo} > {hi} ({accepted})")
            values.update(range(lo, hi + 1))
        else:
            values.add(_valence(item, text, accepted))
    return sorted(values)


def _valence(token: str, text: str, accepted: str) -> int:
    token = token.strip()
    if not (token.isascii() and token.isdigit()):
        raise RigsubError(f"malformed valence range '{text}': '{token}' is not a positive integer ({accepted})")
    if len(token) > len(str(MAX_VALENCE)) or int(token) > MAX_VALENCE:
        raise RigsubError(f"valence {token[:12]} is too large (at most {MAX_VALENCE})")
    return int(token)


def parse_params(items: Sequence[str] | None) -> dict[str, str]:
    """['alpha=3/8'] -> {'alpha': '3/8'} (values are checked by the scheme).

    >>> parse_params(["alpha=3/8"])
    {'alpha': '3/8'}
    """
    grid = parse_param_grid(items)
    for name, values in grid.items():
        if len(values) != 1 or _RANGE in values[0]:
            raise RigsubError(f"parameter '{name}': a range of values is accepted only by 'rigsub sweep'")
    return {name: values[0] for name, values in grid.items()}


_RANGE = ".."
MAX_GRID = 10_000
"""Values of one parameter range, and tasks of a whole grid (valences times parameter values)."""


def parse_param_grid(items: Sequence[str] | None) -> dict[str, list[str]]:
    """['a=1/4..3/4:3', 'b=2'] -> {'a': ['1/4', '1/2', '3/4'], 'b': ['2']}: A..B:K is K exact, evenly spaced
    rationals from A to B (both included); other values are kept as given (the scheme checks them).

    >>> parse_param_grid(["a=0..1:5"])
    {'a': ['0', '1/4', '1/2', '3/4', '1']}
    """
    grid: dict[str, list[str]] = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        name, value = name.strip(), value.strip()
        if not sep or not name or not value:
            raise RigsubError(f"malformed parameter '{item}' (accepted: NAME=VALUE, e.g. alpha=3/8, or NAME=A..B:K)")
        if name in grid:
            raise RigsubError(f"parameter '{name}' given twice")
        grid[name] = _range_values(name, value) if _RANGE in value and ":" in value else [value]
    return grid


def _range_values(name: str, text: str) -> list[str]:
    accepted = "accepted: A..B:K with exact rationals A < B and an integer K >= 2, e.g. 1/4..3/4:51"
    span, _, count_text = text.rpartition(":")
    low_text, _, high_text = span.partition(_RANGE)
    low = parse_rational(low_text, f"parameter '{name}'")
    high = parse_rational(high_text, f"parameter '{name}'")
    if not (count_text.isascii() and count_text.strip().isdigit()) or len(count_text.strip()) > 6:
        raise RigsubError(f"parameter '{name}': '{text}' has no count K ({accepted})")
    count = int(count_text)
    if count < 2 or not low < high:
        raise RigsubError(f"parameter '{name}': '{text}' is not a range ({accepted})")
    if count > MAX_GRID:
        raise RigsubError(f"parameter '{name}': {count} values (at most {MAX_GRID} are accepted)")
    return [str(low + (high - low) * i / (count - 1)) for i in range(count)]


def scheme_source(args: argparse.Namespace) -> str:
    """The scheme argument: a shipped name, a path (in place of the name), or --scheme-file (exactly one)."""
    name, path = getattr(args, "scheme", None), getattr(args, "scheme_file", None)
    if (name is None) == (path is None):
        raise RigsubError(
            "give a scheme: a shipped name (" + ", ".join(all_scheme_names()) + "), a scheme file's path, or "
            "--scheme-file FILE (one of them)"
        )
    return str(path) if path is not None else str(name)


def scheme_from_args(args: argparse.Namespace) -> Scheme:
    """The scheme named by the arguments (shipped, or a file) with --param overrides."""
    source = scheme_source(args)
    params = parse_params(args.param)
    if getattr(args, "scheme_file", None) is not None:
        return load_scheme_file(Path(source), params)
    return scheme_by_name_or_file(source, params)


def schemes_from_args(args: argparse.Namespace) -> list[Scheme]:
    """One scheme per point of the --param grid (the product of every parameter's values), in grid order."""
    source = scheme_source(args)
    grid = parse_param_grid(args.param)
    points: list[dict[str, str]] = [{}]
    for name, values in grid.items():
        points = [{**point, name: value} for point in points for value in values]
    if len(points) > MAX_GRID:
        raise RigsubError(f"the parameter grid has {len(points)} points (at most {MAX_GRID} are accepted)")
    first: Scheme = (
        load_scheme_file(Path(source), points[0])
        if getattr(args, "scheme_file", None) is not None
        else scheme_by_name_or_file(source, points[0])
    )
    if isinstance(first, FileScheme):
        return [first, *(first.with_params(point) for point in points[1:])]
    return [first, *(scheme_by_name_or_file(source, point) for point in points[1:])]


def precision_from_args(args: argparse.Namespace) -> tuple[int, int | None]:
    """(--prec, --max-prec), checked."""
    return checked_precision(args.prec, getattr(args, "max_prec", None), ("--prec", "--max-prec"))


def valences_from_args(args: argparse.Namespace, scheme: Scheme) -> list[int]:
    """--valence, every valence checked against the scheme."""
    return [checked_valence(scheme, n) for n in parse_valences(args.valence)]


def certify_options(args: argparse.Namespace) -> tuple[Scheme, list[int], int, int | None]:
    """(scheme, valences, --prec, --max-prec) of certify and sweep, every value checked."""
    scheme = scheme_from_args(args)
    valences = valences_from_args(args, scheme)
    bits, top = precision_from_args(args)
    checked_depth(args.depth, "--depth")
    return scheme, valences, bits, top


def exit_code(verdicts: Sequence[str]) -> int:
    """The exit code of a run from its verdicts: 1 when one is refuted, else 3 when one is inconclusive, else 0."""
    if "refuted" in verdicts:
        return EXIT_REFUTED
    if "inconclusive" in verdicts:
        return EXIT_INCONCLUSIVE
    return EXIT_OK


def workers_option(text: str) -> int:
    """--workers N|auto as a count; more workers than this machine's cores get a warning on stderr (they share the
    cores: no faster, more memory)."""
    from rigsub.sweep.engine import workers_from

    workers = workers_from(text)
    cores = os.cpu_count() or 1
    if workers > cores:
        print(
            f"rigsub: warning: --workers {workers} is more than the {cores} cores here: the extra workers share "
            "cores (no faster, more memory)",
            file=sys.stderr,
        )
    return workers


def output_directory(text: str, option: str = "--out") -> Path:
    """The directory an option names, created if missing; a file is written into it and removed before any work
    starts, so that no work is lost to an output that cannot be written (certificate names are bounded too)."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise RigsubError(f"{option} '{text}' is a file; give a directory (created if missing)")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise RigsubError(f"{option} '{text}': cannot create the directory ({err.strerror})") from None
    writable(path, f"{option} '{text}'")
    return path


def writable(folder: Path, what: str) -> None:
    """Write a file into ``folder`` and remove it: permissions, a read-only file system, a full disk (os.access
    misses some of them, and says yes to root)."""
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".rigsub-write-test-"):
            pass
    except OSError as err:
        raise RigsubError(f"{what}: cannot write into the directory '{folder}' ({err.strerror})") from None


def output_file(text: str) -> Path:
    """The file --out names: not a directory, in an existing directory that takes files (checked before any work)."""
    path = Path(text)
    if path.is_dir():
        raise RigsubError(f"--out '{text}' is a directory; give a file name")
    if not path.parent.is_dir():
        raise RigsubError(f"--out '{text}': the directory '{path.parent}' does not exist")
    writable(path.parent, f"--out '{text}'")
    return path


IMAGE_FORMATS = (".png", ".pdf", ".svg")


def image_path(text: str) -> Path:
    """An output image: a known format in an existing, writable directory, with a name the file system takes."""
    path = Path(text)
    if path.suffix.lower() not in IMAGE_FORMATS:
        raise RigsubError(f"--out '{text}': unknown image format (accepted: {', '.join(IMAGE_FORMATS)})")
    folder = path.parent
    if not folder.is_dir():
        raise RigsubError(f"--out '{text}': the directory '{folder}' does not exist")
    writable(folder, f"--out '{text}'")
    if len(path.name.encode()) > os.pathconf(folder, "PC_NAME_MAX"):
        raise RigsubError(f"--out: the file name is too long ({len(path.name.encode())} bytes)")
    return path


SCHEME_HELP = (
    f"a shipped scheme ({', '.join(all_scheme_names())}; case ignored) or the path of a scheme file (TOML; README, "
    "'Verify your own scheme')"
)


def complete_scheme(prefix: str, **kwargs: object) -> list[str]:
    """Shell completion of a scheme argument: the shipped names (case ignored) and the scheme files (*.toml) that
    start with ``prefix``."""
    names = [name for name in all_scheme_names() if name.startswith(prefix.lower())]
    try:
        from argcomplete.completers import FilesCompleter
    except ImportError:
        return names
    return names + list(FilesCompleter(allowednames=("toml",))(prefix))


def add_scheme_choice(p: argparse.ArgumentParser, param_help: str | None = None) -> None:
    """The scheme (a name or a path, or --scheme-file) and its --param overrides."""
    scheme = p.add_argument("scheme", nargs="?", help=SCHEME_HELP)
    scheme.completer = complete_scheme  # type: ignore[attr-defined]  # argcomplete reads it
    p.add_argument("--scheme-file", metavar="FILE", help="a scheme file (TOML), in place of the scheme name")
    p.add_argument(
        "--param",
        "-p",
        action="append",
        metavar="NAME=VALUE",
        help=param_help
        or (
            "parameter override (repeatable): an exact rational such as alpha=3/8; for a scheme file an exact "
            "expression in n and its other parameters (see 'rigsub schemes')"
        ),
    )


def add_scheme_arguments(p: argparse.ArgumentParser, param_help: str | None = None) -> None:
    """The scheme, its valences and parameters, the precision and the progress mode."""
    add_scheme_choice(p, param_help)
    p.add_argument(
        "--valence",
        "-n",
        required=True,
        metavar="RANGE",
        help=(
            f"valences: N, A..B, or a list like 3..10,12,20..25 (n = 3..{MAX_VALENCE} at an interior vertex; for a "
            "boundary scheme k = 1..1000 faces at the boundary vertex, certified where the checker can re-verify it: "
            "see 'rigsub certify --help')"
        ),
    )
    p.add_argument(
        "--prec",
        type=int,
        default=DEFAULT_PRECISION,
        metavar="BITS",
        help=f"starting precision in bits, 32..2048 (default {DEFAULT_PRECISION}; raised automatically when undecided)",
    )
    p.add_argument(
        "--max-prec",
        type=int,
        default=None,
        metavar="BITS",
        help="largest precision tried before answering inconclusive, up to 2048 (default max(4*prec, 1024))",
    )
    add_progress_argument(p)


def add_progress_argument(p: argparse.ArgumentParser) -> None:
    """Add ``--progress auto|always|never`` (progress on stderr) to a subcommand."""
    p.add_argument(
        "--progress",
        choices=MODES,
        default="auto",
        help="progress on stderr: auto (a bar on a terminal, a plain line every 10 s in logs), always (a bar, or one "
        "line per item in logs), never",
    )
