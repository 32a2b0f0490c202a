"""``rigsub plot``: draw the characteristic map (control net and a few rings)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from rigsub.analysis.boundary.certify import analyse_rules
from rigsub.analysis.certify import certify_valence
from rigsub.cli.commands import SUMMARIES
from rigsub.cli.common import (
    add_scheme_choice,
    exit_code,
    image_path,
    precision_from_args,
    scheme_from_args,
    valences_from_args,
)
from rigsub.kernel.balls import DEFAULT_PRECISION
from rigsub.kernel.errors import RigsubError
from rigsub.schemes import SCHEMES, scheme_names
from rigsub.schemes.boundary import BoundaryScheme


def add_parser(sub: Any) -> None:
    """Add ``plot`` (the characteristic map's control net and rings as a PNG, SVG or PDF image) to the subcommands."""
    p = sub.add_parser(
        "plot",
        help=SUMMARIES["plot"],
        description="Certifies one valence, then draws, left, the control net of the normalised segment 0 (red) "
        "with its n - 1 rotations (grey) and, right, --rings rings of the characteristic map, ring m scaled by "
        "lambda^m, segment 0 orange (umlauf2000 Fig. 3.1). The title names the scheme, n, the verdict and lambda. "
        "The format follows the suffix of --out (.png; .svg and .pdf are vector). Needs matplotlib "
        "(pip install 'rigsub[plot]').",
    )
    add_scheme_choice(p)
    p.add_argument("--valence", "-n", required=True, metavar="N", help="one valence")
    p.add_argument("--out", required=True, metavar="FILE.png", help="output image (.png, .pdf or .svg)")
    p.add_argument("--rings", type=int, default=4, help="number of rings drawn (default 4)")
    p.add_argument("--prec", type=int, default=DEFAULT_PRECISION, metavar="BITS", help="precision in bits")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Certify one valence and draw its normalised characteristic map (needs matplotlib); the exit code is the
    verdict's."""
    scheme = scheme_from_args(args)
    valences = valences_from_args(args, scheme)
    if len(valences) != 1:
        raise RigsubError("plot takes one valence (e.g. --valence 7)")
    n = valences[0]
    bits, _ = precision_from_args(args)
    if args.rings < 1:
        raise RigsubError(f"--rings {args.rings}: draw at least one ring (accepted: 1 or more)")
    image = image_path(args.out)
    if isinstance(scheme, BoundaryScheme):
        return _plot_boundary(scheme, n, bits, image, args.rings)
    if scheme.patch_layout is None:
        drawable = [name for name in scheme_names() if SCHEMES[name].patch_layout is not None]
        raise RigsubError(
            f"'{scheme.name}' has no polynomial pieces to draw (accepted: {', '.join(drawable)}, or a scheme file "
            "whose regular stencils are its operator's box-spline pieces)"
        )
    result = certify_valence(scheme, n, prec=bits)
    if result.proofs is None or result.proofs.cmap is None:
        raise RigsubError(f"no characteristic map at valence {n}: {result.reason}")
    from rigsub.ui.plot import plot_characteristic_map

    title = f"characteristic map of {scheme.label()}, n = {n} ({result.verdict})"
    path = plot_characteristic_map(result.proofs.cmap, scheme.patch_layout, image, title, rings=args.rings)
    print(f"wrote {path} ({result.verdict}: {result.reason})")
    return exit_code([result.verdict])


def _plot_boundary(scheme: BoundaryScheme, k: int, bits: int, image: Path, rings: int) -> int:
    """Analyse k faces of a boundary scheme and draw its dominant characteristic map (half, quarter or three
    quarters of a disk); the exit code is the verdict's."""
    result = analyse_rules(scheme.boundary_rules(k), bits=bits)
    pair = result.pair
    if result.characteristic_map is None or pair is None:
        raise RigsubError(f"no characteristic map at k = {k}: {result.reason}")
    from rigsub.ui.plot import plot_boundary_map

    scaling = (float(pair.a.value.ball.real.mid()), float(pair.c.value.ball.real.mid()))
    title = f"characteristic map of {scheme.label()}, k = {k} ({result.verdict}, {result.outcome})"
    path = plot_boundary_map(result.characteristic_map, scaling, image, title, rings=rings)
    print(f"wrote {path} ({result.verdict}: {result.reason})")
    return exit_code([result.verdict])
