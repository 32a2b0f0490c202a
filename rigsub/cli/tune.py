"""``rigsub tune``: umlauf2005 Procedure 6.4 -- replace eigenvalues at one valence for a goal or explicitly, keep
lambda and its eigenvector, and write the tuned rules as a scheme file with exact weights."""

from __future__ import annotations

import argparse
import json
from typing import Any

from rigsub.analysis.tune import GOALS, TuneResult, parse_setting, tune_scheme
from rigsub.cli.commands import SUMMARIES
from rigsub.cli.common import (
    EXIT_OK,
    add_scheme_choice,
    output_file,
    precision_from_args,
    scheme_from_args,
    valences_from_args,
)
from rigsub.kernel.balls import DEFAULT_PRECISION, precision
from rigsub.kernel.errors import RigsubError
from rigsub.schemes.file import point_text
from rigsub.ui.output import quiet
from rigsub.ui.tables import console, plain_table, short


def add_parser(sub: Any) -> None:
    """Add ``tune`` (umlauf2005 Procedure 6.4 at one valence, for a goal or explicit replacements) to the
    subcommands."""
    p = sub.add_parser(
        "tune",
        help=SUMMARIES["tune"],
        description=(
            "Diagonalise the relevant parts of the Fourier blocks exactly, replace eigenvalues, rebuild the blocks and "
            "the stencils exactly (umlauf2005 Procedure 6.4), keeping 1, lambda and their eigenvectors. Goals: flat "
            "(every subsubdominant eigenvalue below lambda^2), bounded (mu = lambda^2, Constraint 6.1), shape "
            "(Constraints 6.1 and 6.2); or explicit --set BLOCK:OLD=NEW. The tuned rules are checked again (lambda and "
            "its eigenvector kept, exactly; the goal reached) and written as a scheme file that 'rigsub certify' "
            "proves like any other, its characteristic map on the rules it keeps."
        ),
        epilog="Exit codes: 0 tuned, 2 usage error or a tuning that cannot be done (the reason on stderr).",
    )
    add_scheme_choice(p)
    p.add_argument("--valence", "-n", required=True, metavar="N", help="the valence to tune (one)")
    group = p.add_mutually_exclusive_group(required=True)
    group.add_argument("--goal", choices=GOALS, help="flat, bounded (Constraint 6.1) or shape (Constraints 6.1, 6.2)")
    group.add_argument(
        "--set",
        dest="settings",
        action="append",
        metavar="BLOCK:OLD=NEW",
        help="replace an eigenvalue (repeatable): OLD exact (1/8, 3/8+cos(4*pi/5)/4) or ~DECIMAL (the one nearest), "
        "NEW an exact expression or lambda^2",
    )
    p.add_argument("--name", metavar="NAME", help="the tuned scheme's name (default NAME-GOAL-nN)")
    p.add_argument("--out", metavar="FILE", help="write the tuned rules as a scheme file (TOML)")
    p.add_argument(
        "--prec",
        type=int,
        default=DEFAULT_PRECISION,
        metavar="BITS",
        help=f"starting precision in bits, 32..2048 (default {DEFAULT_PRECISION}; raised when undecided)",
    )
    p.add_argument("--max-prec", type=int, default=None, metavar="BITS", help="largest precision tried (<= 2048)")
    p.add_argument("--json", action="store_true", help="one JSON object: the changes, the shape and the file's text")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Tune one valence, write the tuned scheme file when --out names one, print the tables (or one JSON object
    with the file's text); exit code 0 -- a tuning that cannot be done is a RigsubError (exit code 2)."""
    scheme = scheme_from_args(args)
    valences = valences_from_args(args, scheme)
    if len(valences) != 1:
        raise RigsubError(f"--valence '{args.valence}': tune one valence at a time (the tuned rules hold at one)")
    bits, top = precision_from_args(args)
    settings = [parse_setting(s) for s in args.settings or ()]
    path = output_file(args.out) if args.out is not None else None
    result = tune_scheme(scheme, valences[0], args.goal, settings, args.name, prec=bits, max_prec=top)
    if path is not None:
        path.write_text(result.text, encoding="utf-8")
    if args.json:
        print(json.dumps({**result.to_json(), "file": None if path is None else str(path), "text": result.text}))
        return EXIT_OK
    if not quiet():
        show(result)
    print(f"wrote {path}" if path is not None else "give --out FILE to write the tuned rules as a scheme file")
    return EXIT_OK


def _spectrum(values: tuple[tuple[Any, int], ...]) -> str:
    """A block's eigenvalues, largest modulus first, with multiplicities."""
    ordered = sorted(values, key=lambda item: -abs(item[0]).mid())
    return ", ".join(short(v.real if v.imag.contains(0) else v, 5) + (f" x{m}" if m > 1 else "") for v, m in ordered)


def show(result: TuneResult) -> None:
    """The tables of a tuning: eigenvalues per block before and after, the changed stencils, the tuned shape."""
    with precision(result.precision):
        blocks = [(str(b.block), "; ".join(b.replaced), _spectrum(b.before), _spectrum(b.after)) for b in result.blocks]
        stencils = [
            (
                point_text(s.point),
                str(s.before),
                str(s.after),
                str(s.negative) if s.negative else "-",
                short(s.smallest, 5),
            )
            for s in result.stencils
        ]
    title = f"{result.base} at n = {result.valence}: {result.goal}, eigenvalues replaced (umlauf2005 Procedure 6.4)"
    out = console()
    if blocks:
        out.print(plain_table(title, ("block", "replaced", "eigenvalues before", "after"), blocks))
    else:
        out.print(f"{result.base} at n = {result.valence} already meets the goal '{result.goal}': nothing replaced")
    if stencils:
        columns = ("point", "weights before", "after", "negative", "smallest weight")
        out.print(plain_table("Changed stencils (rows of S; the centre and sector 0)", columns, stencils))
    facts = result.shape.shape
    assert facts is not None
    spectrum = result.shape.spectrum
    out.print(
        f"{result.scheme.name}: {spectrum.reason}; Constraint 6.1 {_holds(facts.constraint_6_1)}, 6.2 "
        f"{_holds(facts.constraint_6_2)}, C2-necessary {_holds(facts.c2_necessary)}, shapes {facts.shapes.value}; "
        "lambda and its eigenvector are exactly the base's"
    )


def _holds(value: bool) -> str:
    return "holds" if value else "fails"
