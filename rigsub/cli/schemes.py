"""``rigsub schemes``: the shipped schemes and their parameters."""

from __future__ import annotations

import argparse
from typing import Any

from rigsub.cli.common import EXIT_OK
from rigsub.schemes import SCHEMES, scheme_names
from rigsub.ui.tables import console, plain_table


def add_parser(sub: Any) -> None:
    """Add ``schemes`` (the shipped schemes and their parameters) to the subcommands."""
    p = sub.add_parser("schemes", help="list the shipped schemes and their parameters")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Print the shipped schemes with their parameters, defaults and descriptions."""
    rows = []
    for name in scheme_names():
        cls = SCHEMES[name]
        params = ", ".join(f"{p.name} (default {p.default})" for p in cls.parameters) or "-"
        rows.append((name, params, cls.summary))
    console().print(plain_table("Shipped schemes", ("name", "parameters", "description"), rows))
    return EXIT_OK
