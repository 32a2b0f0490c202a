"""Regression (found while tuning the midpoint scheme at n = 4): the exact value of an eigenvalue that the sector
symbol gives as a Laurent polynomial in omega must merge the terms omega^e and omega^e' that coincide at the root of
unity (e = -e' at omega = -1); it gave 5/18 for the eigenvalue 1/6 of block 2. Every exact eigenvalue of every block
lies in its own ball, for every shipped scheme at n = 3..12."""

from __future__ import annotations

import pytest

from rigsub.analysis.spectrum import analyse_matrix
from rigsub.exact.cyclotomic import exact_ball
from rigsub.kernel.balls import precision
from rigsub.schemes import get_scheme, scheme_names
from rigsub.subdivision.matrix import build_subdivision_matrix


@pytest.mark.parametrize("name", scheme_names())
def test_every_exact_eigenvalue_lies_in_its_ball(name: str) -> None:
    scheme = get_scheme(name)
    for n in range(3, 13):
        with precision(128):
            _, spectra = analyse_matrix(scheme, build_subdivision_matrix(scheme.rules(n)), 128)
            for j, evs in spectra.spectra.items():
                for ev in evs:
                    value = ev.exact().exact
                    if value is not None:
                        assert ev.ball.overlaps(exact_ball(value)), (name, n, j, ev.ball, value)


def test_the_midpoint_scheme_at_4_has_the_eigenvalue_1_6_in_block_2() -> None:
    scheme = get_scheme("midpoint")
    with precision(128):
        _, spectra = analyse_matrix(scheme, build_subdivision_matrix(scheme.rules(4)), 128)
        values = {str(ev.exact().exact) for ev in spectra.spectra[2]}
    assert values == {"0", "1/18", "1/9", "1/6"} and spectra.routes[2] == "symbol"
