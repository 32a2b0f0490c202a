"""The spectrum's summary of mu = |lambda_3| (SpectrumResult.mu_eigenvalues, mu_is_lambda_squared), which the shape
facts read instead of rescanning every block: checked against the whole certified spectrum and Loop's closed forms.

Reference (umlauf2005 §5, Loop): block j's ring-1 eigenvalue is 3/8 + cos(2 pi j/n)/4 and block 0 holds
alpha - 3/8 = lambda^2 (Loop's alpha), so mu = lambda^2 from blocks 0 and 2 only where block 2's eigenvalue is not
larger; Loop-Warren's centre weight breaks mu = lambda^2.
"""

from __future__ import annotations

import mpmath
import pytest
from flint import fmpq

import rigsub
from rigsub.analysis.spectrum import analyse_matrix, scheme_matrix
from rigsub.kernel.balls import precision
from rigsub.kernel.truth import Truth
from rigsub.schemes import get_scheme
from tests.conftest import cos2pi


@pytest.mark.parametrize("name", ["loop", "catmull-clark", "midpoint", "loop-warren"])
@pytest.mark.parametrize("n", [3, 4, 5, 6, 7, 12])
def test_mu_eigenvalues_are_exactly_those_of_modulus_mu(name: str, n: int) -> None:
    """Every eigenvalue of every analysed block other than 1, lambda and exact zeros is either in the summary (its
    modulus ball meets mu's) or provably smaller than mu; the summary's realness agrees with the exact value."""
    scheme = get_scheme(name)
    with precision(128):
        spectrum, spectra = analyse_matrix(scheme, scheme_matrix(scheme, n), 128)
        if spectrum.verdict != "certified":  # midpoint at n = 3: refuted, and then no summary
            assert spectrum.mu_eigenvalues == () and spectrum.mu_is_lambda_squared is False
            return
        assert spectrum.mu_ball is not None
        listed = {id(m.eigenvalue) for m in spectrum.mu_eigenvalues}
        assert len(listed) == len(spectrum.mu_eigenvalues)
        for m in spectrum.mu_eigenvalues:
            assert m.eigenvalue in spectra.spectra[m.block]
            assert abs(m.eigenvalue.ball).overlaps(spectrum.mu_ball)
            value = m.eigenvalue.exact().exact
            if value is not None:
                assert m.real is Truth.of(not hasattr(value, "is_real") or value.is_real())
        for j, evs in spectra.spectra.items():
            for ev in evs:
                if id(ev) in listed or ev is spectrum.lambda_eigenvalue or ev.ball.contains(1):
                    continue
                assert abs(ev.ball) < spectrum.mu_ball or ev.exact().exact == 0, (j, ev)


@pytest.mark.parametrize("n", [5, 7, 9, 12])
def test_loop_mu_against_closed_forms(n: int) -> None:
    """Loop: mu = max(lambda^2, block 2's 3/8 + cos(4 pi/n)/4, 1/8) from mpmath; the summary says mu = lambda^2
    exactly where lambda^2 is that maximum, and names block 0 there; Loop-Warren (another alpha) never has
    mu = lambda^2 at these valences (negative control)."""
    lam = mpmath.mpf(3) / 8 + cos2pi(1, n) / 4
    block2 = mpmath.mpf(3) / 8 + cos2pi(2, n) / 4
    mu = max(lam**2, block2, mpmath.mpf(1) / 8)
    spectrum = rigsub.spectrum("loop", n)
    assert spectrum.mu_ball is not None and spectrum.mu_ball.contains(fmpq(0)) is False
    assert abs(float(spectrum.mu_ball.mid()) - float(mu)) < 1e-12
    squared = abs(mu - lam**2) < mpmath.mpf(10) ** -30
    assert spectrum.mu_is_lambda_squared is squared
    assert (0 in {m.block for m in spectrum.mu_eigenvalues}) is squared
    warren = rigsub.spectrum("loop-warren", n)
    assert warren.mu_is_lambda_squared is False
