"""Loop's scheme on triangular nets (umlauf2000 Fig. 5.1; reif-schroeder2001 §2), and Warren's weights."""

from __future__ import annotations

from fractions import Fraction

from flint import fmpq

from rigsub.exact.cyclotomic import CyclotomicField, Exact, simplify
from rigsub.schemes.base import Parameter, Scheme
from rigsub.subdivision.lattice import CENTER, CenterKind, LatticeKind
from rigsub.subdivision.patches import LOOP_RING, PatchLayout, Template
from rigsub.subdivision.rules import Rules, stated, stencils, vertex_row

REGULAR = stencils(
    {"vertex": {"center": fmpq(5, 8), "edge": fmpq(1, 16)}, "edge": {"endpoint": fmpq(3, 8), "wing": fmpq(1, 8)}}
)
QUARTIC_BOX_SPLINE = PatchLayout(Template.BOX_222, 4, LOOP_RING)


def loop_alpha(n: int) -> Exact:
    """Loop's centre weight alpha = 3/8 + (3/8 + cos(2 pi/n)/4)^2, exactly in Q(zeta_n) (umlauf2005 Fig. 1)."""
    c = CyclotomicField.of(n).cos2pi(1)
    inner = fmpq(3, 8) + c * fmpq(1, 4)
    return simplify(fmpq(3, 8) + inner * inner)


def loop_rules(name: str, n: int, alpha: Exact) -> Rules:
    """Loop's quadrisection with centre weight ``alpha`` and neighbour weight (1 - alpha)/n at the centre."""
    beta = simplify((1 - alpha) * fmpq(1, n))
    centre = vertex_row(n, alpha, beta)
    return Rules(
        name,
        "primal-triangle",
        LatticeKind.TRIANGLE,
        CenterKind.VERTEX,
        n,
        Fraction(3),
        REGULAR,
        stated({CENTER: centre}),
    )


class Loop(Scheme):
    """Loop's scheme; the centre weight alpha defaults to Loop's original choice."""

    name = "loop"
    patch_layout = QUARTIC_BOX_SPLINE
    summary = "Loop's scheme (quartic box splines), alpha = 3/8 + (3/8 + cos(2pi/n)/4)^2"
    parameters = (
        Parameter("alpha", "centre weight at the extraordinary vertex (1 - n*beta)", "Loop's original choice"),
    )

    def rules(self, n: int) -> Rules:
        alpha = self.param("alpha")
        return loop_rules(self.label(), n, loop_alpha(n) if alpha is None else alpha)


class LoopWarren(Scheme):
    """Loop's scheme with Warren's weights beta = 3/(8n) for n > 3, 3/16 for n = 3 (reif-schroeder2001 §2)."""

    name = "loop-warren"
    patch_layout = QUARTIC_BOX_SPLINE
    summary = "Loop's scheme with Warren's weights beta = 3/(8n) (n > 3), 3/16 (n = 3)"

    def rules(self, n: int) -> Rules:
        beta = fmpq(3, 16) if n == 3 else fmpq(3, 8 * n)
        return loop_rules(self.label(), n, 1 - n * beta)


__all__ = ["QUARTIC_BOX_SPLINE", "REGULAR", "Loop", "LoopWarren", "loop_alpha", "loop_rules"]
