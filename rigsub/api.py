"""The library entry points: ``spectrum``, ``shape``, ``tune``, ``certify`` and ``check``, and the intermediate
objects of a proof.

``subdivision_matrix``, ``fourier_blocks``, ``block_spectra`` and ``characteristic_map`` return what the proof is
built from: the exact subdivision matrix, its exact Fourier blocks over Q(zeta_n), certified enclosures of every
block's eigenvalues as python-flint balls, and the Bézier pieces of the normalised characteristic map.

Bad input (an unknown scheme or parameter, a valence, precision, depth or method out of range, an unreadable
certificate file) raises ``rigsub.RigsubError`` with a one-line message saying what is wrong and what is accepted,
before any work starts; the checks are those of the command line (``rigsub.options``).
"""

from __future__ import annotations

import keyword
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from rigsub.analysis.blocks import block_spectra as _block_spectra
from rigsub.analysis.certify import DEFAULT_DEPTH, CertifyResult, certify_valence, map_not_defined
from rigsub.analysis.characteristic import CharacteristicMap
from rigsub.analysis.characteristic import characteristic_map as _characteristic_map
from rigsub.analysis.shape import ShapeResult, analyse_shape
from rigsub.analysis.spectrum import ListedEigenvalue, SpectrumResult, analyse_matrix, analyse_spectrum
from rigsub.analysis.tune import TuneResult, parse_setting, tune_scheme
from rigsub.certificate import bind_to_scheme, build_certificate
from rigsub.certificate.binding import bind_boundary, bind_to_file
from rigsub.check.report import CheckReport
from rigsub.check.verify import check_and_read
from rigsub.exact.linalg import ExactMatrix
from rigsub.kernel.balls import DEFAULT_PRECISION, MAX_PRECISION, precision
from rigsub.kernel.boundary_model import BoundaryCertificate
from rigsub.kernel.errors import RigsubError, SchemaError, Undecided
from rigsub.kernel.model import Certificate
from rigsub.kernel.vocabulary import Verdict
from rigsub.options import checked_depth, checked_method, checked_precision, checked_valence
from rigsub.schemes import FileScheme, Scheme, load_scheme, scheme_by_name_or_file
from rigsub.subdivision.matrix import SubdivisionMatrix, build_subdivision_matrix
from rigsub.subdivision.patches import derive_patch_basis, ring_is_regular
from rigsub.subdivision.symmetry.rotation import RotationSymmetry

__all__ = [
    "block_spectra",
    "certify",
    "characteristic_map",
    "check",
    "check_and_bind",
    "fourier_blocks",
    "resolve_scheme",
    "spectrum",
    "subdivision_matrix",
]


def resolve_scheme(scheme: str | Path | Scheme, params: dict[str, object]) -> Scheme:
    """A Scheme from a shipped name or a scheme file (a path, or the file's text) and parameters, or the Scheme
    itself (a FileScheme takes parameters, which override its file's; other Scheme objects take none).

    A parameter named by a Python keyword may be passed with a trailing underscore (``lambda_="1/3"``).
    """
    named = {(k[:-1] if k.endswith("_") and keyword.iskeyword(k[:-1]) else k): v for k, v in params.items()}
    if not isinstance(scheme, (str, Path, Scheme)):
        kind = type(scheme).__name__
        raise RigsubError(f"a scheme is a shipped name, a scheme file's path or text, or a Scheme object, not a {kind}")
    if isinstance(scheme, FileScheme):
        return scheme.with_params({**scheme.overrides_text(), **named}) if named else scheme
    if isinstance(scheme, Scheme):
        if params:
            raise RigsubError("parameters are part of a Scheme object: pass them to get_scheme instead")
        return scheme
    return scheme_by_name_or_file(scheme, named)


def spectrum(
    scheme: str | Path | Scheme,
    n: int,
    *,
    prec: int = DEFAULT_PRECISION,
    max_prec: int | None = None,
    **params: object,
) -> SpectrumResult:
    """Certify or refute the spectral conditions of Reif's theorem for ``scheme`` at valence ``n``.

    Parameters are exact rationals (``alpha="3/8"``, ``beta=fmpq(1, 12)``). ``prec`` is the starting precision,
    raised up to ``max_prec`` (default max(4 prec, 1024)) where undecided. The result is immutable; balls enclose
    the true values. Bad input raises RigsubError (see the module docstring).

    >>> from flint import fmpq
    >>> r = spectrum("loop", 5)
    >>> r.verdict, r.lambda_blocks, r.curvature
    (<Verdict.CERTIFIED: 'certified'>, (1, 4), 'bounded')
    >>> r.verdict == "certified"          # a StrEnum: equal to its string
    True
    >>> from flint import arb
    >>> from rigsub.kernel.balls import precision
    >>> with precision(256):
    ...     closed_form = arb(3) / 8 + arb.cos_pi_fmpq(fmpq(2, 5)) / 4     # 3/8 + cos(2 pi/5)/4
    >>> bool(r.lambda_ball.contains(closed_form)), float(r.lambda_ball.rad()) < 1e-30
    (True, True)
    >>> spectrum("loop", 5, alpha="2").verdict        # alpha outside umlauf2000 (5.1)
    <Verdict.REFUTED: 'refuted'>
    >>> spectrum("doo-sabin", 5, lambda_="1/3", mu="1/9").reason[:16]     # lambda_ for the keyword lambda
    '1 > lambda = 1/3'
    >>> spectrum("midpoint", 3).reason[:39]
    'lambda = 5/18 is not double: block 0 al'
    >>> spectrum("loop", 10**6)
    Traceback (most recent call last):
    ...
    rigsub.kernel.errors.RigsubError: valence 1000000 is not allowed for 'loop' (accepted: integers 3..100000)
    """
    chosen = resolve_scheme(scheme, params)
    bits, top = checked_precision(prec, max_prec)
    return analyse_spectrum(chosen, checked_valence(chosen, n), prec=bits, max_prec=top)


def shape(
    scheme: str | Path | Scheme,
    n: int,
    *,
    prec: int = DEFAULT_PRECISION,
    max_prec: int | None = None,
    **params: object,
) -> ShapeResult:
    """The shape claims of umlauf2005 §5-6 for ``scheme`` at valence ``n``, from its certified spectrum: Constraint
    6.1 (mu = lambda^2, exactly), Constraint 6.2 (mu in blocks 0, 2, n-2 only, simple), the necessary condition for
    C2 (Thm 5.3, Remark 5.4), the shapes Thm 5.6 allows, and the polar-artifact ratio 2 lambda (lambda against the
    regular 1/2). ``result.shape`` is None when the spectrum is not certified (``result.reason`` says why).

    >>> r = shape("loop", 6)
    >>> f = r.shape
    >>> f.constraint_6_1, f.constraint_6_2, f.shapes.value, f.polar.value
    (True, True, 'convex-and-saddle', 'none')
    >>> shape("catmull-clark", 5).shape.mu_blocks_text()      # mu from blocks 2 and n-2 only: no convex points
    '2, 3'
    """
    chosen = resolve_scheme(scheme, params)
    bits, top = checked_precision(prec, max_prec)
    return analyse_shape(chosen, checked_valence(chosen, n), prec=bits, max_prec=top)


def tune(
    scheme: str | Path | Scheme,
    n: int,
    *,
    goal: str | None = None,
    settings: Sequence[str] = (),
    name: str | None = None,
    prec: int = DEFAULT_PRECISION,
    max_prec: int | None = None,
    **params: object,
) -> TuneResult:
    """Tune ``scheme`` at valence ``n`` by umlauf2005 Procedure 6.4, for a ``goal`` ('flat': mu < lambda^2;
    'bounded': Constraint 6.1; 'shape': Constraints 6.1 and 6.2) or by explicit ``settings`` ('BLOCK:OLD=NEW', OLD an
    exact eigenvalue or ~DECIMAL, NEW an exact expression or lambda^2). lambda and its eigenvector are kept (proved
    exactly); ``result.text`` is the tuned rules as a scheme file with exact weights, ``result.scheme`` that file
    loaded, ``result.shape`` its shape claims. RigsubError with the reason when the tuning cannot be done.

    >>> r = tune("loop", 5, goal="shape")
    >>> r.blocks[0].replaced, r.shape.shape.constraint_6_2
    (('0.172746 -> lambda^2',), True)
    >>> certify(r.scheme, 5).verdict
    <Verdict.CERTIFIED: 'certified'>
    """
    chosen = resolve_scheme(scheme, params)
    bits, top = checked_precision(prec, max_prec)
    parsed = [parse_setting(s) for s in settings]
    return tune_scheme(chosen, checked_valence(chosen, n), goal, parsed, name, prec=bits, max_prec=top)


def certify(
    scheme: str | Path | Scheme,
    n: int,
    *,
    prec: int = DEFAULT_PRECISION,
    max_prec: int | None = None,
    depth: int = DEFAULT_DEPTH,
    method: str = "auto",
    **params: object,
) -> CertifyResult:
    """Prove (or refute) that ``scheme`` is C1 at valence ``n``; the result carries its certificate.

    Precision and depth escalate from ``prec`` and ``depth`` up to ``max_prec`` where undecided; ``method`` is one
    of auto, all, bezier, winding, cones (as ``rigsub certify --method``). Bad input raises RigsubError.

    >>> r = certify("catmull-clark", 5)
    >>> r.verdict, r.checks["injectivity"].method
    (<Verdict.CERTIFIED: 'certified'>, 'bezier-x_v + zorin-index')
    >>> check(r.certificate).ok
    True
    """
    chosen = resolve_scheme(scheme, params)
    valence = checked_valence(chosen, n)
    bits, top = checked_precision(prec, max_prec)
    levels, how = checked_depth(depth), checked_method(method)
    result = certify_valence(chosen, valence, prec=bits, max_prec=top, depth=levels, method=how)
    if result.proofs is None:
        return result
    return replace(result, certificate=build_certificate(result, chosen.patch_layout).to_json())


def check(certificate: dict[str, Any] | str | Path, *, scheme: FileScheme | str | Path | None = None) -> CheckReport:
    """Re-verify a certificate (a dict, a JSON text or a file path) with the independent checker, then bind it: are
    its rules those of the shipped scheme it names? (``bound``/``binding``; ok is False when they differ.) With
    ``scheme`` (a scheme file, its path or text) the certificate is bound to that file instead: ok only when its
    rules are the file's, with the certificate's parameters, at its valence."""
    if not isinstance(certificate, (dict, str, bytes, Path)):
        raise RigsubError(f"a certificate is a dict, its JSON text or a file path, not a {type(certificate).__name__}")
    if isinstance(certificate, Path) or (isinstance(certificate, str) and not certificate.lstrip().startswith("{")):
        try:
            certificate = Path(certificate).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as err:
            raise RigsubError(f"cannot read the certificate '{certificate}': {err}") from None
    chosen = scheme if isinstance(scheme, FileScheme) or scheme is None else load_scheme(scheme)
    return check_and_bind(certificate, chosen)


def check_and_bind(certificate: dict[str, Any] | str, scheme: FileScheme | None = None) -> CheckReport:
    """The checker's report on a certificate (parsed or JSON text) and its binding to rigsub's shipped rules, or to
    the scheme file ``scheme`` when given."""
    return check_bind_and_read(certificate, scheme)[0]


def check_bind_and_read(
    certificate: dict[str, Any] | str, scheme: FileScheme | None = None
) -> tuple[CheckReport, Certificate | BoundaryCertificate | None]:
    """``check_and_bind``'s report and the certificate as the checker read it (None when unreadable): the
    certificate is parsed once, by the checker, and the binding reads the checker's parse."""
    report, parsed = check_and_read(certificate)
    if not report.ok or parsed is None:
        return replace(report, binding=None), parsed  # not bound: the checker's own note is for the checker alone
    try:
        if isinstance(parsed, BoundaryCertificate):
            if scheme is not None:
                raise SchemaError("a boundary certificate binds to rigsub's boundary schemes, not to a scheme file")
            binding = bind_boundary(parsed)
        else:
            binding = bind_to_scheme(parsed) if scheme is None else bind_to_file(parsed, scheme)
    except SchemaError as err:
        return replace(report, ok=False, bound=False, binding=f"not bound: {err}", reasons=(f"binding: {err}",)), parsed
    if binding.bound is False:
        failed = replace(report, ok=False, bound=False, binding=binding.note, reasons=(f"binding: {binding.note}",))
        return failed, parsed
    return replace(report, bound=binding.bound, binding=binding.note), parsed


def subdivision_matrix(scheme: str | Path | Scheme, n: int, **params: object) -> SubdivisionMatrix:
    """The exact subdivision matrix S of ``scheme`` at valence ``n`` (umlauf2000 §2; reif-schroeder2001 (2)).

    Entries are exact: python-flint ``fmpq`` rationals, or elements of Q(zeta_n) (``rigsub.exact.cyclotomic.Cyclo``)
    where the scheme's weights are irrational (Loop's centre weight, Doo–Sabin's n-gon rule). S is checked exactly
    before it is returned: every row sums to 1 and S commutes with the rotation and the reflection of the sectors
    (a failure raises RigsubError naming the property). ``labels`` lists the points (the centre ``(-1, 0, 0)``
    first, then ``(sector, x, y)`` sector after sector, chart coordinates in units of 1/6), ``row(label)`` gives one
    row as {column label: weight}, ``rows`` all rows by index, ``entry(row, column)`` one weight.

    Loop's regular valence: the centre keeps 5/8 of itself and takes 1/16 from each of its six neighbours.

    >>> S = subdivision_matrix("loop", 6)
    >>> S.size, S.entry((-1, 0, 0), (-1, 0, 0)), S.entry((-1, 0, 0), (0, 6, 0))
    (37, 5/8, 1/16)
    >>> all(sum(row.values()) == 1 for row in S.rows)
    True

    At n = 5 the centre weight is Loop's alpha = 3/8 + (3/8 + cos(2 pi/5)/4)^2, an element of Q(zeta_5):

    >>> from flint import arb, fmpq
    >>> alpha = subdivision_matrix("loop", 5).entry((-1, 0, 0), (-1, 0, 0))
    >>> with precision(256):
    ...     closed_form = arb(3) / 8 + (arb(3) / 8 + arb.cos_pi_fmpq(fmpq(2, 5)) / 4) ** 2
    ...     bool(alpha.ball().real.contains(closed_form)), alpha.is_real()      # is_real: decided exactly
    (True, True)
    """
    chosen = resolve_scheme(scheme, params)
    return build_subdivision_matrix(chosen.rules(checked_valence(chosen, n)))


def fourier_blocks(scheme: str | Path | Scheme, n: int, **params: object) -> dict[int, ExactMatrix]:
    """The exact Fourier blocks S^_j of the subdivision matrix, j = 0..n/2, over Q(zeta_n) (umlauf2000 §3).

    S^_j[p, q] = sum_k S[(0,p), (k,q)] zeta_n^(jk) acts on the mode-j vectors x_(k,p) = zeta_n^(jk) y_p; block 0
    carries the centre as its first row and column. S is real, so S^_(n-j) is the complex conjugate of S^_j and the
    spectrum of S is that of the returned blocks, blocks 1..(n-1)/2 counted twice. Each block is an
    ``rigsub.exact.linalg.ExactMatrix`` (``entry(i, j)``, ``dense()``, ``charpoly()``, exactly).

    Loop at n = 5: block 1's characteristic polynomial vanishes at lambda = 3/8 + cos(2 pi/5)/4 (umlauf2000 §5):

    >>> from flint import acb, fmpq
    >>> blocks = fourier_blocks("loop", 5)
    >>> sorted(blocks), [blocks[j].size for j in sorted(blocks)]
    ([0, 1, 2], [7, 6, 6])
    >>> with precision(256):
    ...     lam = acb(3) / 8 + acb.cos_pi(acb(fmpq(2, 5))) / 4
    ...     bool(blocks[1].charpoly().ball_eval(lam).contains(0)), bool(blocks[2].charpoly().ball_eval(lam).contains(0))
    (True, False)
    """
    symmetry = RotationSymmetry(subdivision_matrix(scheme, n, **params))
    return {j: symmetry.exact_block(j) for j in symmetry.blocks()}


def block_spectra(
    scheme: str | Path | Scheme,
    n: int,
    *,
    prec: int = DEFAULT_PRECISION,
    max_prec: int | None = None,
    **params: object,
) -> dict[int, tuple[ListedEigenvalue, ...]]:
    """Every eigenvalue of every Fourier block j = 0..n/2, as a python-flint ``acb`` ball with its exact algebraic
    multiplicity in the block (``ListedEigenvalue(block, value, multiplicity)``).

    Each ball contains exactly one eigenvalue, the balls of a block are disjoint and the multiplicities are exact
    (rigsub.exact.eigen.certified_spectrum: exact characteristic polynomials, square-free factors, validated
    isolation; or the exact factorisation of the sector symbol). The precision starts at ``prec`` bits and is
    doubled up to ``max_prec`` (default max(4 prec, 1024)) while the isolation is not decided; past that,
    RigsubError.

    Loop at n = 5: block 0 holds 1, block 1 the subdominant lambda = 3/8 + cos(2 pi/5)/4 (umlauf2000 §5), here
    checked against the closed form evaluated with Arb at 256 bits:

    >>> from flint import acb, fmpq
    >>> spectra = block_spectra("loop", 5)
    >>> [(e.multiplicity, bool(e.value.contains(1))) for e in spectra[0] if e.value.overlaps(acb(1))]
    [(1, True)]
    >>> with precision(256):
    ...     lam = acb(3) / 8 + acb.cos_pi(acb(fmpq(2, 5))) / 4
    >>> [e.multiplicity for e in spectra[1] if e.value.contains(lam)]
    [1]
    >>> sum(e.multiplicity for e in spectra[1]) == fourier_blocks("loop", 5)[1].size
    True
    """
    matrix = subdivision_matrix(scheme, n, **params)
    bits, top = _precision_range(prec, max_prec)
    symmetry = RotationSymmetry(matrix)
    reason = ""
    while True:
        with precision(bits):
            try:
                spectra = _block_spectra(symmetry)
                return {
                    j: tuple(ListedEigenvalue(j, ev.ball, ev.multiplicity) for ev in spectra.spectra[j])
                    for j in symmetry.blocks()
                }
            except Undecided as err:
                reason = err.reason
        if bits * 2 > top:
            raise RigsubError(f"the eigenvalues are not isolated at {bits} bits: {reason} (try a larger max_prec)")
        bits *= 2


def characteristic_map(
    scheme: str | Path | Scheme,
    n: int,
    *,
    prec: int = DEFAULT_PRECISION,
    max_prec: int | None = None,
    **params: object,
) -> CharacteristicMap:
    """The normalised segment of the characteristic map (umlauf2000 §3): a proved enclosure of the subdominant
    eigenvector and the Bézier pieces of the segment over sector 0, with python-flint ``acb`` coefficients.

    The map is the planar ring [Re x, Im x] of the control net x_(k,p) = zeta_n^k v_p of the eigenvector v of
    lambda in block 1, normalised by a complex factor that makes its value at the bisector point (1, 1) real and
    positive (so the segment is symmetric about the 1-axis). ``patches`` holds one piece per ring cell
    (``cell``: its corners in chart units of 1/6; ``bezier``: a ``TriBezier`` of degree 4 for Loop, a
    ``TensorBezier`` of degree (3, 3) for Catmull–Clark, (2, 2) for Doo–Sabin); ``control`` the normalised control
    points; ``eigenvalue`` lambda. Every coefficient ball contains the true coefficient.

    RigsubError when the scheme has no polynomial pieces (the midpoint scheme: its map is certified by the cone test
    from the control net), when the spectral conditions are not certified (then there is no characteristic map),
    when a stated row or a tuning makes the regular-part pieces differ from the map, or when the enclosure stays
    undecided up to ``max_prec``.

    Loop at n = 5, against closed forms evaluated with Arb at 256 bits. The map's values at the corners of the
    ring cells are corner coefficients of the pieces. The characteristic map satisfies x(u/2) = lambda x(u)
    (umlauf2000 §3: subdivision maps ring m to ring m + 1), so x(1, 0) = lambda x(2, 0) with lambda = 3/8 +
    cos(2 pi/5)/4; the rotation of sectors gives x(0, 1) = zeta_5 x(1, 0); and the normalised segment is symmetric
    about the 1-axis, so x(1, 0) has argument -pi/5:

    >>> from flint import acb, arb, fmpq
    >>> cmap = characteristic_map("loop", 5)
    >>> x = {p.cell[k]: value for p in cmap.patches for k, value in enumerate(p.bezier.corner_values())}
    >>> with precision(256):
    ...     lam = arb(3) / 8 + arb.cos_pi_fmpq(fmpq(2, 5)) / 4
    ...     zeta, angle = acb(fmpq(2, 5)).exp_pi_i(), -arb.pi() / 5
    ...     edge = (x[(6, 0)] / x[(12, 0)], x[(0, 6)] / x[(6, 0)], x[(6, 0)].arg())
    >>> bool(cmap.eigenvalue.contains(lam)), bool(edge[0].contains(lam)), bool(edge[1].contains(zeta))
    (True, True, True)
    >>> bool(edge[2].contains(angle)), float(edge[2].rad()) < 1e-30
    (True, True)
    >>> characteristic_map("midpoint", 5)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    rigsub.kernel.errors.RigsubError: 'midpoint' has no polynomial pieces: its characteristic map has no Bézier form...
    """
    chosen = resolve_scheme(scheme, params)
    matrix = subdivision_matrix(chosen, n)
    bits, top = _precision_range(prec, max_prec)
    layout = chosen.patch_layout
    if layout is None:
        raise RigsubError(
            f"'{chosen.name}' has no polynomial pieces: its characteristic map has no Bézier form (certify it with "
            "the cone test, method='cones')"
        )
    if not ring_is_regular(matrix.rules, layout):
        raise RigsubError(
            f"a stated row of '{chosen.name}' reaches the ring's control points one level down: the Bézier pieces of "
            "the regular part are not its characteristic map"
        )
    basis = derive_patch_basis(matrix.rules, layout)
    reason = ""
    while True:
        with precision(bits):
            try:
                found, spectra = analyse_matrix(chosen, matrix, bits)
                lam = found.lambda_eigenvalue
                if found.verdict != Verdict.CERTIFIED or lam is None:
                    raise RigsubError(
                        f"the spectral conditions are not certified ({found.reason}): no characteristic map"
                    )
                blocked = map_not_defined(matrix, lam.ball)
                if blocked is not None:
                    raise RigsubError(blocked)
                return _characteristic_map(matrix, spectra, lam, basis)
            except Undecided as err:
                reason = err.reason
        if bits * 2 > top:
            raise RigsubError(
                f"the characteristic map is not enclosed at {bits} bits: {reason} (try a larger max_prec)"
            )
        bits *= 2


def _precision_range(prec: int, max_prec: int | None) -> tuple[int, int]:
    """The starting and the largest precision, validated; the largest defaults to max(4 prec, 1024) as in certify."""
    bits, top = checked_precision(prec, max_prec)
    return bits, min(max(4 * bits, 1024), MAX_PRECISION) if top is None else top
