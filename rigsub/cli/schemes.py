"""``rigsub schemes``: the shipped schemes, the refinement operators, a scheme file's summary, and exports."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rigsub.cli.commands import SUMMARIES
from rigsub.cli.common import EXIT_OK, complete_scheme, output_file, parse_params
from rigsub.options import MAX_VALENCE
from rigsub.schemes import BOUNDARY, OPERATORS, SCHEMES, all_scheme_names, export_scheme, load_scheme_file
from rigsub.schemes.boundary import BoundaryScheme
from rigsub.schemes.file import NAMED_RULES, PATCHES, FileScheme
from rigsub.ui.output import quiet
from rigsub.ui.tables import console, plain_table


def add_parser(sub: Any) -> None:
    """Add ``schemes`` (the shipped schemes and operators; ``show`` a scheme file; ``export`` a shipped scheme as a
    file) to the subcommands."""
    p = sub.add_parser(
        "schemes",
        help=SUMMARIES["schemes"],
        description=(
            "Without an action: the shipped schemes and their parameters (--operators: the refinement operators "
            "with the keys of their regular stencils and extraordinary rules). 'show FILE' reads a scheme file with "
            "every load-time check and summarises it; 'export NAME' writes a shipped scheme as a scheme file."
        ),
    )
    p.add_argument("--operators", action="store_true", help="list the refinement operators and their stencil keys")
    p.add_argument(
        "--json",
        action="store_true",
        help="JSON only on stdout: the shipped schemes as one JSON list (name, summary, parameters (name, meaning, "
        "default), valences (minimum, maximum, only), patches, source); with --operators, 'show' or 'export' their "
        "rows, summary or file as one JSON object",
    )
    actions = p.add_subparsers(dest="action", metavar="ACTION")
    show = actions.add_parser("show", help="read a scheme file (every load-time check) and summarise it")
    show.add_argument("file", metavar="FILE", help="the scheme file (TOML)")
    show.add_argument("--param", "-p", action="append", metavar="NAME=VALUE", help="parameter override")
    export = actions.add_parser("export", help="write a shipped scheme as a scheme file")
    name = export.add_argument("name", metavar="NAME", help=f"a shipped scheme ({', '.join(all_scheme_names())})")
    name.completer = complete_scheme  # argcomplete reads it
    export.add_argument(
        "--param", "-p", action="append", metavar="NAME=VALUE", help="replace a parameter's default (renames it)"
    )
    export.add_argument("--name", dest="new_name", metavar="NEW", help="the exported scheme's name")
    export.add_argument("--out", metavar="FILE", help="write here instead of standard output")
    for action in (show, export):  # also after the action: 'rigsub schemes show FILE --json'
        action.add_argument("--json", action="store_true", default=argparse.SUPPRESS, help="one JSON object")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Export a shipped scheme as a scheme file, show a scheme file (after every load-time check), list the
    operators with their stencil keys, or list the shipped schemes with their parameters and descriptions."""
    if args.action == "export":
        return _export(args)
    if args.action == "show":
        return _show(args)
    if args.operators:
        return _operators(args.json)
    names = all_scheme_names()
    if args.json:
        print(json.dumps([describe(name) for name in names], indent=2))
        return EXIT_OK
    if quiet():
        print(f"{len(names)} shipped schemes: {', '.join(names)}")
        return EXIT_OK
    rows = []
    for name in names:
        cls = SCHEMES.get(name) or BOUNDARY[name]
        params = ", ".join(f"{p.name} (default {p.default})" for p in cls.parameters) or "-"
        rows.append((name, params, cls.summary))
    console().print(plain_table("Shipped schemes", ("name", "parameters", "description"), rows))
    print("Scheme files: 'rigsub schemes export NAME' writes one; README, 'Verify your own scheme'.")
    return EXIT_OK


def _print_rows(title: str, columns: Sequence[str], rows: Sequence[Sequence[str]], as_json: bool, line: str) -> int:
    """Print a listing as a table, one JSON object (``--json``: its title and one object per row, keyed by the
    columns) or its one summary ``line`` (``--quiet``)."""
    if as_json:
        print(json.dumps({"title": title, "rows": [dict(zip(columns, row, strict=True)) for row in rows]}, indent=2))
    elif quiet():
        print(line)
    else:
        console().print(plain_table(title, columns, rows))
    return EXIT_OK


def describe(name: str) -> dict[str, Any]:
    """A shipped scheme as the JSON object of ``rigsub schemes --json``: its name, kind (interior or boundary) and
    summary, its parameters with their meanings and (valence-dependent) defaults, the valences it accepts (n, or k
    faces at a boundary vertex), its polynomial pieces and its source
    (the Python module, and the shipped scheme file that ``rigsub schemes export NAME`` writes)."""
    cls = SCHEMES.get(name) or BOUNDARY[name]
    boundary = name in BOUNDARY
    return {
        "name": name,
        "kind": "boundary" if boundary else "interior",
        "summary": cls.summary,
        "parameters": [{"name": p.name, "meaning": p.meaning, "default": p.default} for p in cls.parameters],
        "valences": {
            "counts": "k" if boundary else "n",
            "minimum": cls.minimum_valence,
            "maximum": getattr(cls, "maximum_valence", MAX_VALENCE),
            "only": cls.valences,
        },
        "patches": cls.patch_layout.template.value if cls.patch_layout is not None else None,
        "source": {
            "kind": "shipped",
            "module": cls.__module__,
            "file": None if boundary else f"rigsub/schemes/files/{name}.toml",  # boundary files are written on export
        },
    }


def _operators(as_json: bool) -> int:
    rows = []
    for name in sorted(OPERATORS):
        op = OPERATORS[name]
        regular = "; ".join(f"{stencil}: {', '.join(keys)}" for stencil, keys in op.layout.items()) or "- (fixed)"
        rules = "; ".join(f"{rule}: {', '.join(keys)}" for rule, keys in NAMED_RULES[name].items())
        layout = PATCHES.get(name)
        rows.append(
            (
                name,
                f"{op.lattice.value} / {op.refinement}",
                op.center.value,
                regular,
                (rules + "; " if rules else "") + "rows",
                str(op.default_radius),
                layout.template.value if layout else "-",
            )
        )
    columns = (
        *("operator", "lattice / refinement", "centre"),
        *("regular stencils", "extraordinary rules", "radius", "patches"),
    )
    line = f"{len(rows)} refinement operators: {', '.join(row[0] for row in rows)}"
    return _print_rows("Refinement operators", columns, rows, as_json, line)


def _valences(minimum: int) -> str:
    return "every valence" if minimum <= 3 else f"every valence >= {minimum} (its n-gon rule's frequencies need it)"


def _show(args: argparse.Namespace) -> int:
    loaded = load_scheme_file(Path(args.file), parse_params(args.param))
    if isinstance(loaded, BoundaryScheme):
        return _show_boundary(args.file, loaded, args.json)
    assert isinstance(loaded, FileScheme)
    scheme = loaded
    spec = scheme.spec
    rows = [
        ("name", scheme.label()),
        ("operator", spec.operator),
        ("radius", str(spec.radius)),
        ("patches", scheme.patch_layout.template.value if scheme.patch_layout else "none (the cone test only)"),
        ("parameters", "; ".join(f"{p.name} = {p.default}" for p in scheme.parameters) or "-"),
        ("valence", _valences(scheme.minimum_valence) if spec.valence is None else f"{spec.valence} only"),
        ("stated rows", ", ".join(rule.key for rule in spec.rules) or "-"),
        (
            "keeps",
            "-" if spec.keeps is None else f"the eigenvectors of '{spec.keeps.name}' (its rows in [keeps])",
        ),
        ("store key", scheme.store_name),
    ]
    title = f"Scheme file {spec.origin}: every load-time check passed"
    return _print_rows(title, ("key", "value"), rows, args.json, f"{title} ({scheme.label()})")


def _show_boundary(origin: str, scheme: BoundaryScheme, as_json: bool) -> int:
    """A boundary scheme file's summary: its rule family, its exact weights and the k it accepts."""
    rows = [
        ("name", scheme.label()),
        ("rule family", f"{scheme.name} ({scheme.summary})"),
        ("weights", "; ".join(f"{p.name} = {scheme.params.get(p.name, p.default)}" for p in scheme.parameters) or "-"),
        ("valence", f"k = 1..{scheme.maximum_valence} faces at the boundary vertex"),
    ]
    title = f"Boundary scheme file {origin}: every load-time check passed"
    return _print_rows(title, ("key", "value"), rows, as_json, f"{title} ({scheme.label()})")


def _export(args: argparse.Namespace) -> int:
    text = export_scheme(args.name, parse_params(args.param), args.new_name)
    path = None if args.out is None else output_file(args.out)
    if path is not None:
        path.write_text(text, encoding="utf-8")
    if args.json:
        file = None if path is None else str(path)
        print(json.dumps({"name": args.new_name or args.name, "file": file, "text": text}))
    elif path is None:
        sys.stdout.write(text)  # the file itself: what the command is for, also with --quiet
    else:
        print(f"wrote {path}")
    return EXIT_OK
