"""Doo–Sabin's dual scheme on quadrilateral nets: one new point per (face, corner); biquadratic B-splines."""

from __future__ import annotations

from fractions import Fraction

from flint import fmpq

from rigsub.exact.cyclotomic import Exact
from rigsub.schemes.base import Parameter, Scheme
from rigsub.subdivision.circulant import Circulant, CirculantRule
from rigsub.subdivision.lattice import UNIT, CenterKind, LatticeKind
from rigsub.subdivision.patches import QUAD_RING, PatchLayout, Template
from rigsub.subdivision.rules import Rules, stated, stencils

REGULAR = stencils({"face": {"corner": fmpq(9, 16), "adjacent": fmpq(3, 16), "opposite": fmpq(1, 16)}})
H = UNIT // 2
LAMBDA = fmpq(1, 2)
MU = fmpq(1, 4)


def doo_sabin_rule(lam: fmpq = LAMBDA, mu: fmpq = MU) -> CirculantRule:
    """The n-gon rule alpha_m = (1 - mu + 2 (lam - mu) cos(2 pi m/n))/n + mu [m = 0] in frequency form (the same
    coefficients at every n): its Fourier eigenvalues are 1 (j = 0), lam (j = +-1) and mu (otherwise)."""
    return CirculantRule.from_eigenvalues(mu, {0: fmpq(1), 1: lam})


def doo_sabin_weights(n: int, lam: fmpq = LAMBDA, mu: fmpq = MU) -> tuple[Exact, ...]:
    """The weight of corner i+m for the new point of corner i of an n-gon, exactly in Q(zeta_n):
    alpha_m = (1 - mu + 2 (lam - mu) cos(2 pi m/n))/n + mu [m = 0], the n-gon rule whose Fourier eigenvalues are
    1 (j = 0), lam (j = +-1) and mu (otherwise). lam = 1/2, mu = 1/4 are Doo and Sabin's weights
    alpha_0 = 1/4 + 5/(4n), alpha_m = (3 + 2 cos(2 pi m/n))/(4n)."""
    return doo_sabin_rule(lam, mu).weights(n)


class DooSabin(Scheme):
    """Doo–Sabin: the extraordinary element is an n-gon face; the subdominant eigenvalue is 1/2 for every n."""

    name = "doo-sabin"
    patch_layout = PatchLayout(Template.BIQUADRATIC_DUAL, (2, 2), QUAD_RING)
    summary = "Doo-Sabin (biquadratic B-splines, dual), alpha_i = (3 + 2cos(2pi i/n))/(4n), alpha_0 = 1/4 + 5/(4n)"
    parameters = (
        Parameter("lambda", "eigenvalue of the n-gon rule in Fourier blocks 1, n-1 (the subdominant one)", "1/2"),
        Parameter("mu", "eigenvalue of the n-gon rule in the other blocks j != 0", "1/4"),
    )

    def rules(self, n: int) -> Rules:
        lam = self.param("lambda")
        mu = self.param("mu")
        rule = doo_sabin_rule(LAMBDA if lam is None else lam, MU if mu is None else mu)
        ngon = Circulant((0, H, H), (H, H), rule)
        rows = stated({(0, H, H): {}})
        return Rules(
            self.label(),
            "dual-quad",
            LatticeKind.QUAD,
            CenterKind.FACE,
            n,
            Fraction(5, 2),
            REGULAR,
            rows,
            circulant=(ngon,),
        )


__all__ = ["LAMBDA", "MU", "REGULAR", "DooSabin", "H", "doo_sabin_rule", "doo_sabin_weights"]
