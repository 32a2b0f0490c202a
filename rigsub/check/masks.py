"""The regular mask of a definition and its exact difference schemes (umlauf2005 §2: Thm 2.3, after Dyn 1992).

A mask a on Z^2 refines a net by S p_i = sum_j a_(i - 2j) p_j. Where (1 + z^-e) divides a(z), the ∇_e-difference
scheme b = a / (1 + z^-e) maps the differences of a net along e to those of its refinement; when some power of S_b
has infinity norm below 1, those differences tend to 0 geometrically. Along both axes, that is umlauf2005 Thm 2.3's
condition for the nets to converge uniformly (every edge direction of either lattice is a sum of at most two axis
steps, so its differences are sums of two axis differences). Everything here is exact (fmpq).
"""

from __future__ import annotations

from flint import fmpq

from rigsub.check.geometry import Point
from rigsub.check.lattice import Grid, U
from rigsub.check.neighbourhood import exact
from rigsub.check.operators import operator_for
from rigsub.check.report import CheckFailure
from rigsub.kernel.model import Definition

Mask = dict[Point, fmpq]
AXES: tuple[Point, Point] = ((1, 0), (0, 1))

MAX_POWER = 6
"""The largest power of a difference scheme whose norm is computed (the bound a certificate's contractions have)."""


def times_factor(mask: Mask, e: Point) -> Mask:
    """(1 + z^-e) m(z): entry k is m_k + m_(k+e)."""
    keys = set(mask) | {(k[0] - e[0], k[1] - e[1]) for k in mask}
    out = {k: mask.get(k, fmpq(0)) + mask.get((k[0] + e[0], k[1] + e[1]), fmpq(0)) for k in keys}
    return {k: v for k, v in out.items() if v != 0}


def divided(mask: Mask, e: Point) -> Mask | None:
    """The exact quotient b with (1 + z^-e) b = mask for an axis e, or None when 1 + z^-e does not divide.

    On each line along e, a_t = b_t + b_(t+1) is solved from the line's far end down; the quotient is accepted only
    when multiplying back gives the mask exactly."""
    along = 0 if e == (1, 0) else 1
    lines: dict[int, dict[int, fmpq]] = {}
    for k, w in mask.items():
        lines.setdefault(k[1 - along], {})[k[along]] = w
    out: Mask = {}
    for across, line in lines.items():
        later = fmpq(0)
        for t in range(max(line), min(line), -1):
            later = line.get(t, fmpq(0)) - later
            if later != 0:
                out[(t, across) if along == 0 else (across, t)] = later
    return out if times_factor(out, e) == mask else None


def impulse_norm(mask: Mask, steps: int) -> fmpq:
    """||S^steps||_inf: refine a unit impulse ``steps`` times and take the largest absolute stencil sum."""
    values: dict[Point, fmpq] = {(0, 0): fmpq(1)}
    for _ in range(steps):
        refined: dict[Point, fmpq] = {}
        for (jx, jy), c in values.items():
            for (kx, ky), w in mask.items():
                target = (2 * jx + kx, 2 * jy + ky)
                refined[target] = refined.get(target, fmpq(0)) + w * c
        values = refined
    modulus = 2**steps
    sums: dict[Point, fmpq] = {}
    for (x, y), w in values.items():
        key = (x % modulus, y % modulus)
        sums[key] = sums.get(key, fmpq(0)) + abs(w)
    return max(sums.values())


def coset_sums(mask: Mask) -> dict[Point, fmpq]:
    """The sums of the mask over the four cosets of 2 Z^2 (all 1: the scheme reproduces constants)."""
    sums = {(a, b): fmpq(0) for a in (0, 1) for b in (0, 1)}
    for (x, y), w in mask.items():
        sums[(x % 2, y % 2)] += w
    return sums


def regular_mask(definition: Definition) -> tuple[Mask, int]:
    """The mask of the regular stencils, from the operator's own rows at the regular valence; and the lattice offset
    (half a step for face-centred nets)."""
    kind = operator_for(definition.operator)
    grid = Grid(kind.lattice, kind.regular_valence)
    regular = {
        name: {key: exact(w, kind.regular_valence, f"scheme.definition.regular.{name}.{key}") for key, w in ws.items()}
        for name, ws in definition.regular.items()
    }
    operator = kind(regular, grid)
    offset = U // 2 if kind.centre == "face" else 0
    mask: Mask = {}
    for gx in (0, 1):
        for gy in (0, 1):
            p = (2 * U + gx * U + offset, 2 * U + gy * U + offset)
            for label, weight in operator.row(grid.canon(0, *p)).items():
                w = weight.as_rational()
                if w is None:
                    raise CheckFailure("the regular stencils are not rational")
                q = grid.regular_coordinates(label)
                kx, ky = (p[0] - offset) - 2 * (q[0] - offset), (p[1] - offset) - 2 * (q[1] - offset)
                mask[(kx // U, ky // U)] = w
    return mask, offset


def convergence(mask: Mask) -> str:
    """Prove that the regular scheme converges uniformly (umlauf2005 Thm 2.3): its stencils reproduce constants, and
    along both axes the ∇_e-difference scheme exists and some power <= MAX_POWER has infinity norm < 1. Returns
    what was proved; CheckFailure (with what fails) otherwise."""
    sums = coset_sums(mask)
    if any(s != 1 for s in sums.values()):
        shown = ", ".join(str(sums[k]) for k in sorted(sums))
        raise CheckFailure(
            f"the regular stencils do not reproduce constants (their sums over the four cosets are {shown}, not 1): "
            "the regular scheme does not converge"
        )
    proved = []
    for e in AXES:
        b = divided(mask, e)
        if b is None:
            raise CheckFailure(f"the regular mask has no ∇{_axis(e)}-difference scheme (1 + z^-e does not divide it)")
        norms = []
        for steps in range(1, MAX_POWER + 1):
            norm = impulse_norm(b, steps)
            norms.append(norm)
            if norm < 1:
                proved.append(f"||S_∇{_axis(e)}^{steps}|| = {norm}")
                break
        else:
            raise CheckFailure(
                f"the regular scheme is not proved convergent: the norms of the first {MAX_POWER} powers of its "
                f"∇{_axis(e)}-difference scheme are {', '.join(str(x) for x in norms)}, none below 1 "
                "(umlauf2005 Thm 2.3)"
            )
    return "the regular scheme converges uniformly (umlauf2005 Thm 2.3: " + ", ".join(proved) + ")"


def _axis(e: Point) -> str:
    return f"({e[0]},{e[1]})"


__all__ = ["AXES", "MAX_POWER", "Mask", "convergence", "coset_sums", "divided", "impulse_norm", "regular_mask"]
