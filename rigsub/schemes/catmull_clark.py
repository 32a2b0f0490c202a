"""Catmull–Clark's scheme on quadrilateral nets (reif-schroeder2001 §2, Fig. 4)."""

from __future__ import annotations

from fractions import Fraction

from flint import fmpq

from rigsub.schemes.base import Parameter, Scheme
from rigsub.subdivision.lattice import CENTER, CenterKind, LatticeKind
from rigsub.subdivision.patches import QUAD_RING, PatchLayout, Template
from rigsub.subdivision.rules import Rules, stated, stencils, vertex_row

REGULAR = stencils(
    {
        "vertex": {"center": fmpq(9, 16), "edge": fmpq(3, 32), "diagonal": fmpq(1, 64)},
        "edge": {"endpoint": fmpq(3, 8), "wing": fmpq(1, 16)},
        "face": {"corner": fmpq(1, 4)},
    }
)


class CatmullClark(Scheme):
    """Catmull–Clark with vertex weights beta (edge neighbours) and gamma (diagonal neighbours) at the centre."""

    name = "catmull-clark"
    patch_layout = PatchLayout(Template.BICUBIC, (3, 3), QUAD_RING)
    summary = "Catmull-Clark (bicubic B-splines), beta = 3/(2n^2), gamma = 1/(4n^2)"
    parameters = (
        Parameter("beta", "weight of each edge neighbour of the extraordinary vertex", "3/(2n^2)"),
        Parameter("gamma", "weight of each diagonal neighbour of the extraordinary vertex", "1/(4n^2)"),
    )

    def rules(self, n: int) -> Rules:
        beta = self.param("beta")
        gamma = self.param("gamma")
        beta = fmpq(3, 2 * n * n) if beta is None else beta
        gamma = fmpq(1, 4 * n * n) if gamma is None else gamma
        centre = vertex_row(n, 1 - n * beta - n * gamma, beta, gamma)
        return Rules(
            self.label(),
            "primal-quad",
            LatticeKind.QUAD,
            CenterKind.VERTEX,
            n,
            Fraction(3),
            REGULAR,
            stated({CENTER: centre}),
        )


__all__ = ["REGULAR", "CatmullClark"]
