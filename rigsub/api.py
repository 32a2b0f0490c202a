"""The library entry points: ``spectrum`` (and, later, ``certify`` and ``check``)."""

from __future__ import annotations

from rigsub.analysis.spectrum import SpectrumResult, analyse_spectrum
from rigsub.core.balls import DEFAULT_PRECISION
from rigsub.schemes import Scheme, get_scheme


def resolve_scheme(scheme: str | Scheme, params: dict[str, object]) -> Scheme:
    """A Scheme from a name and parameters, or the Scheme itself (then no parameters may be given)."""
    if isinstance(scheme, Scheme):
        if params:
            raise TypeError("parameters are part of a Scheme object; pass them to get_scheme instead")
        return scheme
    return get_scheme(scheme, params)


def spectrum(scheme: str | Scheme, n: int, *, prec: int = DEFAULT_PRECISION, **params: object) -> SpectrumResult:
    """Certify or refute the spectral conditions of Reif's theorem for ``scheme`` at valence ``n``.

    Parameters are exact rationals (``alpha="3/8"``, ``beta=fmpq(1, 12)``).
    The result is immutable; balls enclose the true values.

    >>> from flint import fmpq
    >>> r = spectrum("loop", 5)
    >>> r.verdict, r.lambda_blocks, r.curvature
    ('certified', (1, 4), 'bounded')
    >>> from flint import arb
    >>> from rigsub.core.balls import precision
    >>> with precision(256):
    ...     closed_form = arb(3) / 8 + arb.cos_pi_fmpq(fmpq(2, 5)) / 4     # 3/8 + cos(2 pi/5)/4
    >>> bool(r.lambda_ball.contains(closed_form)), float(r.lambda_ball.rad()) < 1e-30
    (True, True)
    >>> spectrum("loop", 5, alpha="2").verdict        # alpha outside umlauf2000 (5.1)
    'refuted'
    >>> spectrum("midpoint", 3).reason[:39]
    'lambda = 5/18 is not double: block 0 al'
    """
    return analyse_spectrum(resolve_scheme(scheme, params), n, prec=prec)
