"""The boundary and corner schemes of biermann-grundel-zorin2015 §5 (Loop Fig. 2, Catmull-Clark Fig. 5) as data.

Each scheme names its free weights with the paper's defaults; ``boundary_rules(k)`` gives the exact weights at k
faces around the boundary vertex (k >= 1). Defaults:

- ``loop-boundary`` (Prop. 5.1): alpha = 1/8, beta = 1/2, delta = 1/8, gamma = 1/2 - cos(theta_k)/4, theta_k = pi/k;
- ``loop-corner`` (Prop. 5.2): alpha = 0, beta = 1/2, delta = 1/8, gamma = 1/2 - cos(theta/k)/4 for the corner angle
  theta = pi * ``theta`` (0 < theta < 1 convex, 1 < theta < 2 concave), tension ``s`` (5.2) (default 0);
- ``catmull-clark-boundary`` (§5.2): alpha = 1/8, beta = 1/2, gamma = 3/8 - cos(theta_k)/4, eta1 = eta2 = 1/4,
  delta1 = delta2 = 1/16;
- ``catmull-clark-corner``: alpha = 0, gamma = 3/8 - cos(theta/k)/4, the rest as above, tension ``s``.

The corner cosine takes the angle per face, theta/k: then the corner of the characteristic map has the angle theta
(Table 1: the eigenvectors sin(i phi), sin((i - k) phi) of beta with r = -2 cos(phi), phi = theta/k). Prop. 5.2
prints cos(theta); that literal reading is ``face_angle = theta`` (it gives the claimed corner only for k = 1; see
README, "Boundaries and corners").
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from fractions import Fraction
from typing import ClassVar

from flint import fmpq

from rigsub.exact.cyclotomic import Cyclo, CyclotomicField, Exact, simplify
from rigsub.kernel.errors import RigsubError
from rigsub.kernel.limits import max_order
from rigsub.kernel.vocabulary import BoundaryType
from rigsub.schemes.base import Parameter, Scheme, exact_parameter
from rigsub.subdivision.boundary.rules import CATMULL_CLARK_WEIGHTS, LOOP_WEIGHTS, BoundaryRules
from rigsub.subdivision.lattice import LatticeKind
from rigsub.subdivision.rules import Rules

MAX_FACES = 1000
"""The largest k certified: S has 3k + 3 (Loop) or 6k + 3 (Catmull-Clark) points, and a tension makes it dense."""


def cos_pi(angle: Fraction) -> Exact:
    """cos(pi * angle) exactly, in Q(zeta_N) with N = 2 * denominator (rational where it is: cos(pi/3) = 1/2)."""
    q = Fraction(angle)
    order = 2 * q.denominator
    return simplify(CyclotomicField.of(order).cos2pi(q.numerator))


class BoundaryScheme(Scheme):
    """A rule set for a boundary vertex with k faces (biermann-grundel-zorin2015 §3): ``boundary_rules(k)``.

    ``vertex`` is 'boundary' (a smooth boundary vertex) or 'corner'; the valence of a boundary scheme is k >= 1.
    """

    vertex = "boundary"
    lattice = LatticeKind.TRIANGLE
    minimum_valence = 1
    maximum_valence = MAX_FACES
    weight_names: tuple[str, ...] = ()
    base_gamma = fmpq(1, 2)
    """gamma = base_gamma - cos(angle)/4 by default (Loop 1/2, Catmull-Clark 3/8)."""
    defaults: ClassVar[dict[str, fmpq]] = {}

    def check_valence(self, n: int) -> None:
        """k (the number of faces at the boundary vertex) must lie in 1..MAX_FACES."""
        if not 1 <= n <= MAX_FACES:
            raise RigsubError(
                f"valence {n} is not allowed for '{self.name}' (accepted: k = faces at the boundary vertex, "
                f"integers 1..{MAX_FACES})"
            )

    def rules(self, n: int) -> Rules:
        """Not defined: a boundary scheme has rules at a boundary vertex only (``boundary_rules``)."""
        raise RigsubError(f"'{self.name}' is a boundary scheme: it has no rules at an interior vertex")

    @property
    def corner(self) -> bool:
        """Whether the rule is for a corner (alpha = 0 by default, a corner angle theta) rather than a smooth
        boundary vertex."""
        return self.vertex == "corner"

    def validate_params(self) -> None:
        theta = self.param("theta")
        if theta is not None and not (0 < theta < 2 and theta != 1):
            raise RigsubError(f"'{self.name}': theta (the corner angle / pi) must lie in (0, 1) or (1, 2), got {theta}")
        s = self.param("s")
        if s is not None and not 0 <= s < 1:
            raise RigsubError(f"'{self.name}': the tension s must lie in [0, 1), got {s}")
        alpha = self.param("alpha")
        if s is not None and s != 0 and alpha is not None and alpha != 0:
            raise RigsubError(
                f"'{self.name}': the tension s of BGZ (5.2) is defined for corner rules with alpha = 0, got alpha = "
                f"{alpha} (accepted: alpha = 0 with s in [0, 1), or s = 0)"
            )
        face = self.param("face_angle")
        if face is not None and not 0 < face < 2:
            raise RigsubError(f"'{self.name}': face_angle (/ pi) must lie in (0, 2), got {face}")

    def corner_angle(self) -> fmpq | None:
        """The corner angle / pi (default 1/2), or None at a smooth boundary vertex."""
        if not self.corner:
            return None
        theta = self.param("theta")
        return fmpq(1, 2) if theta is None else theta

    def claim(self) -> BoundaryType:
        """The boundary the rule is meant to produce."""
        if not self.corner:
            return BoundaryType.SMOOTH
        theta = self.param("theta")
        return BoundaryType.CONVEX if theta is None or theta < 1 else BoundaryType.CONCAVE

    def gamma_angle(self, k: int) -> Fraction:
        """The angle / pi whose cosine enters the default gamma: 1/k (boundary), theta/k or face_angle (corners)."""
        if not self.corner:
            return Fraction(1, k)
        face = self.param("face_angle")
        if face is not None:
            return Fraction(int(face.p), int(face.q))
        theta = self.param("theta")
        corner = Fraction(1, 2) if theta is None else Fraction(int(theta.p), int(theta.q))
        return corner / k

    def boundary_rules(self, k: int) -> BoundaryRules:
        """The exact rules at k faces (k >= 1), with every default of the module docstring."""
        if k < 1:
            raise RigsubError(f"'{self.name}': k (the number of faces at the boundary vertex) must be >= 1, got {k}")
        weights: dict[str, Exact] = {}
        for name in self.weight_names:
            given = self.param(name)
            if given is not None:
                weights[name] = given
            elif name == "gamma":
                angle = self.gamma_angle(k)
                if angle.denominator // 2 > max_order(max(k, 3)):  # cos(pi p/q) lies in no field below Q(zeta_(q/2))
                    _refuse(self.name, name, k, f"cos(pi*{angle})")
                weights[name] = simplify(self.base_gamma - cos_pi(angle) / 4)
            elif name == "alpha" and self.corner:
                weights[name] = fmpq(0)
            else:
                weights[name] = self.defaults[name]
        _checkable(self.name, k, weights)
        tension = self.param("s") or fmpq(0)
        return BoundaryRules(self.label(), self.name, k, self.lattice, weights, tension, self.claim())


def _checkable(scheme: str, k: int, weights: Mapping[str, Exact]) -> None:
    """RigsubError before any work when the weights need a cyclotomic field beyond the one the checker accepts at k
    faces (kernel.limits.max_order(max(k, 3)), for the least common multiple of every order with the valence, as
    check.field does): a corner angle with a large denominator (theta = 999/1000 at k = 3 puts gamma in
    Q(zeta_6000); theta = 1/1000003 took minutes) would otherwise be certified into a certificate no check accepts."""
    valence = max(k, 3)
    bound = max_order(valence)
    order = valence
    for name, value in weights.items():
        if isinstance(value, Cyclo):
            order = math.lcm(order, value.field.order)
            if order > bound:
                _refuse(scheme, name, k, f"Q(zeta_{value.field.order}) (with the valence: Q(zeta_{order}))")


def _refuse(scheme: str, name: str, k: int, where: str) -> None:
    raise RigsubError(
        f"'{scheme}': {name} at k = {k} needs {where}, beyond the cyclotomic field the checker accepts at k = {k} "
        f"(Q(zeta_N) with N at most {max_order(max(k, 3))}): choose an angle with a smaller denominator"
    )


_CORNER_PARAMETERS = (
    Parameter("theta", "corner angle / pi: (0, 1) convex, (1, 2) concave", "1/2"),
    Parameter("s", "tension of BGZ (5.2): eigenvalues other than 1 and beta scaled by 1 - s", "0"),
    Parameter("face_angle", "angle / pi in the default gamma (literal Prop. 5.2: face_angle = theta)", "theta/k"),
)


def _weights(names: tuple[str, ...], meaning: dict[str, str], defaults: dict[str, str]) -> tuple[Parameter, ...]:
    return tuple(Parameter(name, meaning[name], defaults[name]) for name in names)


_MEANING = {
    "alpha": "boundary vertex: 1 - 2 alpha on itself, alpha on its two boundary neighbours",
    "beta": "boundary edge at the vertex: beta on the far end",
    "gamma": "interior edge at the vertex: gamma on the far end",
    "delta": "interior edge at the vertex: delta on each wing",
    "delta1": "interior edge at the vertex: delta1 on each neighbouring edge point",
    "delta2": "interior edge at the vertex: delta2 on each face-diagonal point",
    "eta1": "face at the vertex: eta1 on the opposite corner",
    "eta2": "face at the vertex: eta2 on each corner next to the vertex",
}


class LoopBoundary(BoundaryScheme):
    """Loop's rules at a smooth boundary vertex, biermann-grundel-zorin2015 Fig. 2 with the defaults of Prop. 5.1."""

    name = "loop-boundary"
    summary = "Loop at a smooth boundary vertex (BGZ Fig. 2, Prop. 5.1): gamma = 1/2 - cos(pi/k)/4"
    weight_names = LOOP_WEIGHTS
    defaults: ClassVar[dict[str, fmpq]] = {"alpha": fmpq(1, 8), "beta": fmpq(1, 2), "delta": fmpq(1, 8)}
    parameters = _weights(
        LOOP_WEIGHTS, _MEANING, {"alpha": "1/8", "beta": "1/2", "gamma": "1/2 - cos(pi/k)/4", "delta": "1/8"}
    )


class LoopCorner(BoundaryScheme):
    """Loop's rules at a corner, biermann-grundel-zorin2015 Fig. 2 with alpha = 0 and the defaults of Prop. 5.2
    (the tension s of (5.2) for concave corners)."""

    name = "loop-corner"
    vertex = "corner"
    summary = "Loop at a corner of angle theta (BGZ Prop. 5.2): alpha = 0, gamma = 1/2 - cos(theta/k)/4, tension s"
    weight_names = LOOP_WEIGHTS
    defaults: ClassVar[dict[str, fmpq]] = {"beta": fmpq(1, 2), "delta": fmpq(1, 8)}
    parameters = (
        *_weights(
            LOOP_WEIGHTS, _MEANING, {"alpha": "0", "beta": "1/2", "gamma": "1/2 - cos(theta/k)/4", "delta": "1/8"}
        ),
        *_CORNER_PARAMETERS,
    )


_CC_DEFAULTS = {
    "alpha": fmpq(1, 8),
    "beta": fmpq(1, 2),
    "delta1": fmpq(1, 16),
    "delta2": fmpq(1, 16),
    "eta1": fmpq(1, 4),
    "eta2": fmpq(1, 4),
}
_CC_SHOWN = {"alpha": "1/8", "beta": "1/2", "delta1": "1/16", "delta2": "1/16", "eta1": "1/4", "eta2": "1/4"}


class CatmullClarkBoundary(BoundaryScheme):
    """Catmull-Clark's rules at a smooth boundary vertex, biermann-grundel-zorin2015 Fig. 5 with the defaults of
    §5.2."""

    name = "catmull-clark-boundary"
    summary = "Catmull-Clark at a smooth boundary vertex (BGZ Fig. 5, §5.2): gamma = 3/8 - cos(pi/k)/4"
    lattice = LatticeKind.QUAD
    base_gamma = fmpq(3, 8)
    weight_names = CATMULL_CLARK_WEIGHTS
    defaults = _CC_DEFAULTS
    parameters = _weights(CATMULL_CLARK_WEIGHTS, _MEANING, {**_CC_SHOWN, "gamma": "3/8 - cos(pi/k)/4"})


class CatmullClarkCorner(BoundaryScheme):
    """Catmull-Clark's rules at a corner, biermann-grundel-zorin2015 Fig. 5 with alpha = 0, gamma = 3/8 -
    cos(theta/k)/4 and the tension s of (5.2)."""

    name = "catmull-clark-corner"
    vertex = "corner"
    summary = "Catmull-Clark at a corner of angle theta (BGZ §5.2): alpha = 0, gamma = 3/8 - cos(theta/k)/4, tension s"
    lattice = LatticeKind.QUAD
    base_gamma = fmpq(3, 8)
    weight_names = CATMULL_CLARK_WEIGHTS
    defaults = _CC_DEFAULTS
    parameters = (
        *_weights(CATMULL_CLARK_WEIGHTS, _MEANING, {**_CC_SHOWN, "alpha": "0", "gamma": "3/8 - cos(theta/k)/4"}),
        *_CORNER_PARAMETERS,
    )


BOUNDARY_SCHEMES: tuple[type[BoundaryScheme], ...] = (
    LoopBoundary,
    LoopCorner,
    CatmullClarkBoundary,
    CatmullClarkCorner,
)


def boundary_scheme(kind: str, params: Mapping[str, object] | None = None) -> BoundaryScheme:
    """The boundary scheme called ``kind`` with exact parameters (strings like '3/8', ints, Fractions or fmpq)."""
    by_name = {cls.name: cls for cls in BOUNDARY_SCHEMES}
    cls = by_name.get(kind)
    if cls is None:
        raise RigsubError(f"unknown boundary scheme '{kind}' (accepted: {', '.join(sorted(by_name))})")
    return cls({key: exact_parameter(value, f"parameter '{key}'") for key, value in (params or {}).items()})


def boundary_rules(kind: str, k: int, params: Mapping[str, object] | None = None) -> BoundaryRules:
    """The exact rules of the boundary scheme ``kind`` at k >= 1 faces (``BoundaryScheme.boundary_rules``)."""
    return boundary_scheme(kind, params).boundary_rules(k)
