"""``rigsub certify``: the whole C1 proof per valence, and one certificate file each."""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path
from typing import Any

from rigsub.analysis.boundary.certify import BoundaryAnalysis, analyse_rules
from rigsub.analysis.certify import CertifyResult, certify_valence
from rigsub.certificate import build_certificate, write_certificate
from rigsub.certificate.boundary import build_boundary_certificate, write_boundary_certificate
from rigsub.cli.commands import SUMMARIES
from rigsub.cli.common import EXIT_CODES, add_scheme_arguments, certify_options, exit_code, output_directory
from rigsub.options import DEFAULT_DEPTH, METHODS
from rigsub.schemes.boundary import BoundaryScheme
from rigsub.ui.progress import Reporter
from rigsub.ui.tables import CERTIFY_COLUMNS, CERTIFY_LEGEND, MARK, TableRows, directory_note, short, show_results

METHOD_HELP = (
    "'auto' (default: the Bézier methods where the scheme has polynomial pieces, the cone test where it has none or "
    "where they leave the map undecided), 'all' (every method, to cross-validate), 'bezier' (Cor. 4.3 on the Bézier "
    "pieces), 'winding' (Bézier Jacobian + Zorin's index) or 'cones' (the cone test on the ∇-differences of the "
    "control net). Certificates record which method proved what."
)


BOUNDARY_STEPS = (
    "spectrum",
    "boundary data",
    "regularity",
    "boundary",
    "preimage of 0",
    "image not the plane",
    "claim",
)
"""The steps of a boundary proof a certify table marks (rigsub.analysis.boundary.certify conditions)."""
BOUNDARY_COLUMNS = (
    "k",
    "λ_a",
    "λ_c",
    "pair",
    "spec",
    "bdry",
    "reg",
    "4.3",
    "4.4(1)",
    "4.4(4)",
    "claim",
    "type",
    "verdict",
)
"""The columns of ``certify`` for a boundary scheme."""
BOUNDARY_LEGEND = (
    "λ_a ≥ λ_c: the dominant pair (biermann-grundel-zorin2015 Thm 4.2) · pair: distinct (λ_a > λ_c) or equal · spec: "
    "the dominant pair is subdominant · bdry: the boundary data (BGZ §4.2)",
    "reg: the map's Jacobian has one sign · 4.3: the boundary's tangents (Thm 4.3) · 4.4(1): f⁻¹(0) = {0} · "
    "4.4(4): the image is not the whole plane · claim: the boundary type matches the claim · type: smooth, convex "
    "or concave",
    "✓ proved · ✗ refuted (with a witness) · ? not decided · - not reached",
)
"""The legend under the boundary table."""


BOUNDARY_TIME = (
    "A boundary vertex is certified only where its certificate can be re-verified: the checker computes the exact "
    "characteristic polynomial of every part of S (about k/2 x k/2 over Q(zeta_2k) for Loop's rules, k x k for "
    "Catmull-Clark's) within its bound on exact work. With the default weights that is k <= 66 at a Loop boundary "
    "vertex, k <= 60 at a Loop corner, k <= 36 and k <= 33 for Catmull-Clark's; beyond, the verdict is "
    "inconclusive at once, with the reason. Within the bound a k takes a few seconds."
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
        help=SUMMARIES["certify"],
        description=(
            "The whole proof per valence: certified spectrum; the normalised characteristic map from a proved "
            "eigenvector enclosure; regularity (Jacobian's Bézier coefficients, subdivided where needed); "
            "injectivity by umlauf2000 Cor. 4.3 (x_v > 0) and by Zorin's index (winding number of the ring's "
            "boundary); and, for every scheme whose difference schemes are scalar and convex, the cone test on "
            "the control net (umlauf2003 Thm 1), the only method for schemes without polynomial pieces (midpoint). "
            "Precision and depth escalate automatically. One certificate file per valence."
        ),
        epilog="\n".join((EXIT_CODES, "", BOUNDARY_TIME, "", "The table's columns and marks:", *CERTIFY_LEGEND)),
    )
    add_scheme_arguments(p)
    add_method_arguments(p)
    p.add_argument(
        "--out", default="certificates", metavar="DIR", help="directory for certificates (default ./certificates)"
    )
    p.add_argument("--no-certificates", action="store_true", help="do not write certificate files")
    p.add_argument(
        "--json", action="store_true", help="one JSON object per valence per line (an error: one JSON object on stderr)"
    )
    p.set_defaults(handler=run)


def details(r: CertifyResult) -> list[str]:
    """Every check of one valence with its verdict, method and reason (what --verbose prints under the table)."""
    lines = [f"{name}: {check.verdict} ({check.method}): {check.reason}" for name, check in r.checks.items()]
    lines += [
        f"injectivity by {name}: {m.verdict} ({m.method}): {m.reason}" for name, m in r.injectivity_methods.items()
    ]
    return lines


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
    if isinstance(scheme, BoundaryScheme):
        return run_boundary(args, scheme, valences, bits, top, out)
    rows = TableRows()
    written: Path | None = None
    with Reporter(valences, f"certify {scheme.label()}", args.progress) as reporter:
        for n in valences:
            result = certify_valence(scheme, n, prec=bits, max_prec=top, depth=args.depth, method=args.method)
            if out is not None and result.proofs is not None:
                path = write_certificate(build_certificate(result, scheme.patch_layout), out)
                result = replace(result, certificate_path=str(path))
                written = path.parent
            rows.add(n, result.verdict, result.reason, cells(result), details(result))
            reporter.finished(f"n={n}", result.verdict, size=n)
            if args.json:
                print(json.dumps(result.to_json()), flush=True)
    if not args.json:
        title = f"C1 certificates for {scheme.label()}"
        show_results(rows, title, CERTIFY_COLUMNS, directory_note(written), CERTIFY_LEGEND)
    return exit_code(rows.verdicts)


def boundary_cells(r: BoundaryAnalysis) -> tuple[str, ...]:
    """lambda_a, lambda_c, the pair's kind, each step's mark, and the boundary type found, for one k."""
    pair = r.pair
    marks = tuple(MARK.get(r.conditions[name][0], "-") if name in r.conditions else "-" for name in BOUNDARY_STEPS)
    return (
        "-" if pair is None else short(pair.a.value.ball.real, 6),
        "-" if pair is None else short(pair.c.value.ball.real, 6),
        "-" if pair is None else str(pair.kind),
        *marks,
        "-" if r.outcome is None else str(r.outcome),
    )


def run_boundary(
    args: argparse.Namespace, scheme: BoundaryScheme, faces: list[int], bits: int, top: int | None, out: Path | None
) -> int:
    """``certify`` for a boundary scheme (biermann-grundel-zorin2015): per k the analysis of
    rigsub.analysis.boundary.certify, a boundary certificate (rigsub.kernel.boundary_model) per k, the table or one
    JSON object per k; exit codes as for interior schemes."""
    rows = TableRows()
    written: Path | None = None
    with Reporter(len(faces), f"certify {scheme.label()}", args.progress) as reporter:
        for k in faces:
            result = analyse_rules(scheme.boundary_rules(k), depth=args.depth, bits=bits, max_bits=top or 1024)
            if out is not None:
                path = write_boundary_certificate(build_boundary_certificate(result, scheme), out)
                result = replace(result, certificate_path=str(path))
                written = path.parent
            rows.add(k, result.verdict, result.reason, boundary_cells(result), key="k")
            reporter.finished(f"k={k}", result.verdict)
            if args.json:
                print(json.dumps(result.to_json()), flush=True)
    if not args.json:
        title = f"C1 certificates for {scheme.label()} (claim: {scheme.claim()} boundary vertex)"
        show_results(rows, title, BOUNDARY_COLUMNS, directory_note(written), BOUNDARY_LEGEND)
    return exit_code(rows.verdicts)
