"""``rigsub certify``: the whole C1 proof per valence, and one certificate file each."""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path
from typing import Any

from rigsub.analysis.certify import DEFAULT_DEPTH, METHODS, CertifyResult, certify_valence
from rigsub.certificate import build_certificate, write_certificate
from rigsub.cli.common import EXIT_CODES, add_scheme_arguments, certify_options, exit_code, output_directory
from rigsub.ui.progress import Reporter
from rigsub.ui.tables import CERTIFY_COLUMNS, MARK, TableRows, console, directory_note, results_table, short

METHOD_HELP = (
    "'auto' (default: the Bézier methods where the scheme has polynomial pieces, the cone test where it has none or "
    "where they leave the map undecided), 'all' (every method, to cross-validate), 'bezier' (Cor. 4.3 on the Bézier "
    "pieces), 'winding' (Bézier Jacobian + Zorin's index) or 'cones' (the cone test on the ∇-differences of the "
    "control net). Certificates record which method proved what."
)


def add_method_arguments(p: argparse.ArgumentParser) -> None:
    """--depth and --method (certify and sweep)."""
    p.add_argument(
        "--depth",
        type=int,
        default=DEFAULT_DEPTH,
        metavar="D",
        help=(
            "largest subdivision depth, 0..16, of a Bézier patch or a difference net when a test is undecided "
            f"(default {DEFAULT_DEPTH})"
        ),
    )
    p.add_argument("--method", choices=METHODS, default="auto", help=METHOD_HELP)


def add_parser(sub: Any) -> None:
    """Add ``certify`` (the C1 proof per valence, one certificate each) to the subcommands."""
    p = sub.add_parser(
        "certify",
        help="prove (or refute) C1 at a range of valences and write certificates",
        description=(
            "The whole proof per valence: certified spectrum; the normalised characteristic map from a proved "
            "eigenvector enclosure; regularity (Jacobian's Bézier coefficients, subdivided where needed); "
            "injectivity by umlauf2000 Cor. 4.3 (x_v > 0) and by Zorin's index (winding number of the ring's "
            "boundary); and, for every scheme whose difference schemes are scalar and convex, the cone test on "
            "the control net (umlauf2003 Thm 1), the only method for schemes without polynomial pieces (midpoint). "
            "Precision and depth escalate automatically. One certificate file per valence."
        ),
        epilog=EXIT_CODES,
    )
    add_scheme_arguments(p)
    add_method_arguments(p)
    p.add_argument(
        "--out", default="certificates", metavar="DIR", help="directory for certificates (default ./certificates)"
    )
    p.add_argument("--no-certificates", action="store_true", help="do not write certificate files")
    p.add_argument("--json", action="store_true", help="one JSON object per valence per line")
    p.set_defaults(handler=run)


def cells(r: CertifyResult) -> tuple[str, ...]:
    """λ, μ and the mark of every check and injectivity method of one valence, as the certify table prints them."""
    methods = r.injectivity_methods
    return (
        short(r.spectrum.lambda_ball, 6),
        short(r.spectrum.mu_ball, 6),
        MARK.get(r.checks["spectrum"].verdict, "-"),
        MARK.get(r.checks["regularity"].verdict, "-"),
        *(MARK.get(methods[m].verdict, "-") if m in methods else "-" for m in ("cor-4.3", "winding", "cones")),
    )


def run(args: argparse.Namespace) -> int:
    """Certify every valence of the range, write a certificate for each that has proofs, print the table (or one JSON
    object per valence); the exit code says the worst verdict (0 certified, 1 refuted, 3 inconclusive)."""
    scheme, valences, bits, top = certify_options(args)
    out = None if args.no_certificates else output_directory(args.out)
    rows = TableRows()
    written: Path | None = None
    with Reporter(len(valences), f"certify {scheme.label()}", args.progress) as reporter:
        for n in valences:
            result = certify_valence(scheme, n, prec=bits, max_prec=top, depth=args.depth, method=args.method)
            if out is not None and result.proofs is not None:
                path = write_certificate(build_certificate(result, scheme.patch_layout), out)
                result = replace(result, certificate_path=str(path))
                written = path.parent
            rows.add(n, result.verdict, result.reason, cells(result))
            reporter.finished(f"n={n}", result.verdict)
            if args.json:
                print(json.dumps(result.to_json()), flush=True)
    if not args.json:
        title = f"C1 certificates for {scheme.label()}"
        console().print(results_table(rows, title, CERTIFY_COLUMNS, directory_note(written)))
    return exit_code(rows.verdicts)
