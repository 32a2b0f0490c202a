"""The four boundary scheme kinds of biermann-grundel-zorin2015 §5 with their exact parameters and defaults."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction

from flint import fmpq

from rigsub.boundary.angles import AngleField, rational, to_fmpq
from rigsub.exact.cyclotomic import Exact, simplify
from rigsub.kernel.errors import RigsubError

LOOP_BOUNDARY = "loop-boundary"
LOOP_CORNER = "loop-corner"
CC_BOUNDARY = "catmull-clark-boundary"
CC_CORNER = "catmull-clark-corner"
KINDS = (LOOP_BOUNDARY, LOOP_CORNER, CC_BOUNDARY, CC_CORNER)

TRIANGLE = "triangle"
QUAD = "quad"

SMOOTH = "smooth"
CONVEX = "convex"
CONCAVE = "concave"

_LOOP_NAMES = ("alpha", "beta", "gamma", "delta")
_CC_NAMES = ("alpha", "beta", "gamma", "delta1", "delta2", "eta1", "eta2")
_CORNER_NAMES = ("theta", "s", "sector_theta")


@dataclass(frozen=True)
class BoundaryRules:
    """One scheme kind at one number k of faces around the boundary vertex, with exact weights.

    ``weights`` holds the parameters of BGZ Fig. 2 (Loop: alpha, beta, gamma,
    delta) or Fig. 5 (Catmull–Clark: alpha, beta, gamma, delta1, delta2, eta1,
    eta2 and, from affine invariance, eps1 = 1 - gamma - 2 delta1 - 2 delta2,
    eps2 = 1 - eta1 - 2 eta2), as rationals or elements of Q(zeta_N), N =
    ``field.order``. ``tension`` is s of BGZ (5.2) (corners only; 0: the
    unmodified rule). ``claim`` is what the rule is meant to produce: a smooth
    boundary, a convex or a concave corner.
    """

    kind: str
    k: int
    lattice: str
    weights: dict[str, Exact]
    tension: fmpq
    claim: str
    params: tuple[tuple[str, str], ...]
    field: AngleField

    @property
    def corner(self) -> bool:
        """A corner rule (alpha = 0 by default, tension allowed)."""
        return self.kind in (LOOP_CORNER, CC_CORNER)

    def describe(self) -> str:
        """One line: kind, k and the parameters given."""
        return f"{self.kind} k={self.k} " + " ".join(f"{n}={v}" for n, v in self.params)


def boundary_rules(kind: str, k: int, params: Mapping[str, object] | None = None) -> BoundaryRules:
    """The exact rules of ``kind`` for k faces at the boundary vertex; RigsubError (one line) on bad input.

    Defaults (BGZ §5.1, Prop. 5.1, Prop. 5.2, §5.2): Loop boundary alpha = 1/8,
    beta = 1/2, delta = 1/8, gamma = 1/2 - cos(theta_k)/4 with theta_k = pi/k;
    Loop corner alpha = 0, gamma = 1/2 - cos(theta/k)/4 for the corner angle
    theta (parameter ``theta`` = theta/pi, 0 < theta < 1 convex, 1 < theta < 2
    concave); Catmull–Clark boundary alpha = 1/8, beta = 1/2, gamma = 3/8 -
    cos(theta_k)/4, eta1 = eta2 = 1/4, delta1 = delta2 = 1/16; Catmull–Clark
    corner alpha = 0, gamma = 3/8 - cos(theta/k)/4. The corner cosine takes
    the angle per face theta/k (the convention of BGZ's reference [1], under
    which the char. map's corner angle is theta; BGZ Prop. 5.2 prints cos(theta),
    which is ``sector_theta`` = theta, see the report). ``gamma`` overrides
    the formula with a rational; ``s`` is the tension of (5.2).
    """
    if kind not in KINDS:
        raise RigsubError(f"unknown boundary scheme {kind!r}; accepted: {', '.join(KINDS)}")
    if isinstance(k, bool) or not isinstance(k, int) or k < 1:
        raise RigsubError(f"k (the number of faces at the boundary vertex) must be an integer >= 1, got {k!r}")
    given = dict(params or {})
    loop = kind in (LOOP_BOUNDARY, LOOP_CORNER)
    corner = kind in (LOOP_CORNER, CC_CORNER)
    allowed = (_LOOP_NAMES if loop else _CC_NAMES) + (_CORNER_NAMES if corner else ())
    unknown = sorted(set(given) - set(allowed))
    if unknown:
        raise RigsubError(f"{kind}: unknown parameter {unknown[0]!r}; accepted: {', '.join(allowed)}")
    try:
        values = {name: rational(v, name) for name, v in given.items()}
    except ValueError as err:
        raise RigsubError(f"{kind}: {err}") from None
    claim = SMOOTH
    tension = Fraction(0)
    if corner:
        theta = values.get("theta", Fraction(1, 2))
        if not 0 < theta < 2 or theta == 1:
            raise RigsubError(f"{kind}: theta (corner angle / pi) must lie in (0, 1) or (1, 2), got {theta}")
        claim = CONVEX if theta < 1 else CONCAVE
        tension = values.get("s", Fraction(0))
        if not 0 <= tension < 1:
            raise RigsubError(f"{kind}: the tension s must lie in [0, 1), got {tension}")
        sector = values.get("sector_theta", theta / k)
        if not 0 < sector < 2:
            raise RigsubError(f"{kind}: sector_theta must lie in (0, 2), got {sector}")
        angle = sector
    else:
        angle = Fraction(1, k)
    field = AngleField([angle])
    cosine = field.cos_pi(angle)
    base = fmpq(1, 2) if loop else fmpq(3, 8)
    default_gamma = simplify(base - cosine / 4)
    defaults: dict[str, Exact] = {"alpha": fmpq(0) if corner else fmpq(1, 8), "beta": fmpq(1, 2)}
    if loop:
        defaults["delta"] = fmpq(1, 8)
    else:
        defaults.update(delta1=fmpq(1, 16), delta2=fmpq(1, 16), eta1=fmpq(1, 4), eta2=fmpq(1, 4))
    weights: dict[str, Exact] = {}
    for name in _LOOP_NAMES if loop else _CC_NAMES:
        if name in values:
            weights[name] = to_fmpq(values[name])
        elif name == "gamma":
            weights[name] = default_gamma
        else:
            weights[name] = defaults[name]
    if not loop:
        weights["eps1"] = simplify(1 - weights["gamma"] - 2 * weights["delta1"] - 2 * weights["delta2"])
        weights["eps2"] = simplify(1 - weights["eta1"] - 2 * weights["eta2"])
    shown = tuple((name, str(values[name])) for name in allowed if name in values)
    return BoundaryRules(
        kind=kind,
        k=k,
        lattice=TRIANGLE if loop else QUAD,
        weights=weights,
        tension=to_fmpq(tension),
        claim=claim,
        params=shown,
        field=field,
    )
