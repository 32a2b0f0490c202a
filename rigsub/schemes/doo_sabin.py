"""Doo–Sabin's dual scheme on quadrilateral nets: one new point per (face, corner); biquadratic B-splines."""

from __future__ import annotations

from fractions import Fraction

from flint import fmpq

from rigsub.exact.cyclotomic import CyclotomicField, Exact, simplify
from rigsub.schemes.base import Parameter, Scheme
from rigsub.subdivision.lattice import UNIT, CenterKind, LatticeKind
from rigsub.subdivision.patches import QUAD_RING, PatchLayout, Template
from rigsub.subdivision.rules import Rules, ngon_row, stated, stencils

REGULAR = stencils({"face": {"corner": fmpq(9, 16), "adjacent": fmpq(3, 16), "opposite": fmpq(1, 16)}})
H = UNIT // 2
LAMBDA = fmpq(1, 2)
MU = fmpq(1, 4)


def doo_sabin_weights(n: int, lam: fmpq = LAMBDA, mu: fmpq = MU) -> tuple[Exact, ...]:
    """The weight of corner i+m for the new point of corner i of an n-gon, exactly in Q(zeta_n):
    alpha_m = (1 - mu + 2 (lam - mu) cos(2 pi m/n))/n + mu [m = 0], the n-gon rule whose Fourier eigenvalues are
    1 (j = 0), lam (j = +-1) and mu (otherwise). lam = 1/2, mu = 1/4 are Doo and Sabin's weights
    alpha_0 = 1/4 + 5/(4n), alpha_m = (3 + 2 cos(2 pi m/n))/(4n)."""
    field = CyclotomicField.of(n)
    weights: list[Exact] = []
    for m in range(n):
        weight = (1 - mu + 2 * (lam - mu) * field.cos2pi(m)) * fmpq(1, n)
        weights.append(simplify(weight + mu if m == 0 else weight))
    return tuple(weights)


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
        weights = doo_sabin_weights(n, LAMBDA if lam is None else lam, MU if mu is None else mu)
        rows = stated({(0, H, H): ngon_row(weights)})
        return Rules(self.label(), "dual-quad", LatticeKind.QUAD, CenterKind.FACE, n, Fraction(5, 2), REGULAR, rows)


__all__ = ["LAMBDA", "MU", "REGULAR", "DooSabin", "H", "doo_sabin_weights"]
