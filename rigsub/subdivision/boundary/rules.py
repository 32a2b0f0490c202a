"""The exact rules of one boundary or corner scheme at k faces: what S on the k-regular complex is built from."""

from __future__ import annotations

from dataclasses import dataclass

from flint import fmpq

from rigsub.exact.cyclotomic import Exact
from rigsub.kernel.vocabulary import BoundaryType
from rigsub.subdivision.lattice import LatticeKind

LOOP_WEIGHTS = ("alpha", "beta", "gamma", "delta")
"""biermann-grundel-zorin2015 Fig. 2: the boundary vertex (alpha), its boundary edges (beta), its interior edges
(gamma on the edge's other end, delta on the two wings, 1 - gamma - 2 delta on the vertex)."""
CATMULL_CLARK_WEIGHTS = ("alpha", "beta", "gamma", "delta1", "delta2", "eta1", "eta2")
"""biermann-grundel-zorin2015 Fig. 5: as for Loop, and the interior edges' wings (delta1 at edge neighbours, delta2
at face-diagonal points) and the faces at the vertex (eta1 opposite, eta2 next to it); eps1 = 1 - gamma - 2 delta1 -
2 delta2 and eps2 = 1 - eta1 - 2 eta2 by affine invariance."""


@dataclass(frozen=True)
class BoundaryRules:
    """One boundary scheme at k >= 1 faces around its boundary vertex, exactly.

    ``weights`` holds the scheme's free weights (``LOOP_WEIGHTS`` or ``CATMULL_CLARK_WEIGHTS``) as rationals or
    elements of Q(zeta_N); the regular rules (interior Loop or Catmull-Clark stencils, the cubic B-spline along the
    boundary) are fixed by the lattice. ``tension`` is s of biermann-grundel-zorin2015 (5.2) (0: none). ``claim`` is
    the boundary the rule is meant to produce.
    """

    name: str
    kind: str
    k: int
    lattice: LatticeKind
    weights: dict[str, Exact]
    tension: fmpq
    claim: BoundaryType

    @property
    def triangular(self) -> bool:
        """Loop's triangular lattice (else Catmull-Clark's square lattice)."""
        return self.lattice is LatticeKind.TRIANGLE

    def weight(self, name: str) -> Exact:
        """A free weight, or eps1 / eps2 (Catmull-Clark) from affine invariance."""
        w = self.weights
        if name == "eps1":
            return 1 - w["gamma"] - 2 * w["delta1"] - 2 * w["delta2"]
        if name == "eps2":
            return 1 - w["eta1"] - 2 * w["eta2"]
        return w[name]
