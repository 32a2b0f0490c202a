"""The library entry points: ``spectrum``, ``shape``, ``tune``, ``certify`` and ``check``.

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

from rigsub.analysis.certify import DEFAULT_DEPTH, CertifyResult, certify_valence
from rigsub.analysis.shape import ShapeResult, analyse_shape
from rigsub.analysis.spectrum import SpectrumResult, analyse_spectrum
from rigsub.analysis.tune import TuneResult, parse_setting, tune_scheme
from rigsub.certificate import bind_to_scheme, build_certificate
from rigsub.certificate.binding import bind_to_file
from rigsub.check.report import CheckReport
from rigsub.check.verify import check_certificate
from rigsub.kernel.balls import DEFAULT_PRECISION
from rigsub.kernel.errors import RigsubError, SchemaError
from rigsub.kernel.model import read_certificate
from rigsub.options import checked_depth, checked_method, checked_precision, checked_valence
from rigsub.schemes import FileScheme, Scheme, load_scheme, scheme_by_name_or_file


def resolve_scheme(scheme: str | Path | Scheme, params: dict[str, object]) -> Scheme:
    """A Scheme from a shipped name or a scheme file (a path, or the file's text) and parameters, or the Scheme
    itself (a FileScheme takes parameters, which override its file's; other Scheme objects take none).

    A parameter named by a Python keyword may be passed with a trailing underscore (``lambda_="1/3"``).
    """
    named = {(k[:-1] if k.endswith("_") and keyword.iskeyword(k[:-1]) else k): v for k, v in params.items()}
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
    ('certified', (1, 4), 'bounded')
    >>> from flint import arb
    >>> from rigsub.kernel.balls import precision
    >>> with precision(256):
    ...     closed_form = arb(3) / 8 + arb.cos_pi_fmpq(fmpq(2, 5)) / 4     # 3/8 + cos(2 pi/5)/4
    >>> bool(r.lambda_ball.contains(closed_form)), float(r.lambda_ball.rad()) < 1e-30
    (True, True)
    >>> spectrum("loop", 5, alpha="2").verdict        # alpha outside umlauf2000 (5.1)
    'refuted'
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
    'certified'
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
    ('certified', 'bezier-x_v + zorin-index')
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
    report = check_certificate(certificate)
    if not report.ok:
        return report
    try:
        parsed = read_certificate(certificate)
        binding = bind_to_scheme(parsed) if scheme is None else bind_to_file(parsed, scheme)
    except SchemaError as err:
        return replace(report, ok=False, bound=False, binding=f"not bound: {err}")
    if binding.bound is False:
        return replace(report, ok=False, bound=False, binding=binding.note, reasons=(f"binding: {binding.note}",))
    return replace(report, bound=binding.bound, binding=binding.note)
