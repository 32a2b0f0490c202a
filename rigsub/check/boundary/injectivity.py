"""The checker's re-derivation of BGZ Thm 4.4 (1) and (4) for a boundary certificate, from the recorded hints.

(1) Phi^-1(0) = {0}: on every recorded leaf of every piece's 4-way subdivision tree one of f_a, f_c has all its
Bernstein coefficients of one strict sign (the checker finds which), so f_a^2 + f_c^2 >= m^2 > 0 there with m the
smallest such |coefficient|; the recorded r0^2 must lie below every leaf's m^2. By Phi(t/2) = T Phi(t) with T =
diag(lambda_a, lambda_c) (positive), Phi != 0 on all of R_k \\ {0}.

(4) Phi(R_k) is not the plane: R_k \\ {0} is the union of the rings 2^-m Omega, so y0 lies in the image iff some
T^-m y0 lies in Phi(Omega), which lies in the annulus r0 <= |y| <= R0 (r0^2 <= the proved lower bound, R0 above every
control point: the convex hull property). The checker proves that every exponent outside the recorded orbit puts
T^-m y0 outside the annulus (|T^-m y| >= lambda_a^-m |y| for m >= 0, <= lambda_a^|m| |y| for m < 0), and that each
orbit point is separated from every piece (and its mirror image D Phi(rho t)) by the recorded lines: the sub-pieces
named by the paths partition the piece and every control point b of each has <n, b> < <n, T^-m y0>.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from flint import arb, fmpq

from rigsub.check.boundary.spectrum import Pair
from rigsub.check.charmap import MapClaims
from rigsub.check.report import CheckFailure
from rigsub.kernel.errors import Undecided
from rigsub.kernel.limits import MAX_DEPTH
from rigsub.kernel.truth import Truth

MAX_EXPONENT = 4096


def _coefficients(claims: MapClaims, j: int, path: tuple[int, ...]) -> tuple[list[arb], list[arb]]:
    x, y = claims.components(j)
    return claims.bernstein(j, x, path), claims.bernstein(j, y, path)


def verify_preimage(inj: Any, claims: MapClaims, depth: int) -> tuple[Truth, arb | None]:
    """Thm 4.4 (1) replayed: the recorded truth and, when true, r0^2 (checked to lie below every leaf's bound)."""
    where = "characteristic_map.injectivity"
    if inj.preimage is Truth.FALSE:
        raise CheckFailure(f"{where}.preimage is 'false', but a boundary certificate records no zero of Phi")
    if inj.preimage is Truth.UNKNOWN:
        if inj.r0_squared is not None:
            raise CheckFailure(f"{where}.r0_squared is recorded, but Phi^-1(0) = {{0}} is not proved")
        return Truth.UNKNOWN, None
    if len(inj.nonvanishing) != len(claims.cells):
        raise CheckFailure(f"{where}.nonvanishing holds {len(inj.nonvanishing)} trees for {len(claims.cells)} patches")
    if inj.r0_squared is None:
        raise CheckFailure(f"{where}.r0_squared is missing")
    bounds: list[arb] = []
    for j, tree in enumerate(inj.nonvanishing):
        _leaves(claims, j, tree, (), depth, f"{where}.nonvanishing[{j}]", bounds)
    r0 = arb(inj.r0_squared.lower())
    for low in bounds:
        if not r0 <= low:  # the proof gives f^2 >= low on the leaf; r0^2 above it is not proved (nor refuted)
            raise Undecided(f"{where}.r0_squared is not proved to lie below a leaf's bound at this precision")
    if not r0 > 0:
        raise CheckFailure(f"{where}.r0_squared is not positive")
    return Truth.TRUE, r0


def _leaves(
    claims: MapClaims, j: int, tree: Any, path: tuple[int, ...], depth: int, where: str, out: list[arb]
) -> None:
    if isinstance(tree, tuple):
        if len(tree) != 4 or len(path) >= min(depth, MAX_DEPTH):
            raise CheckFailure(f"{where}: a split node at {list(path)} needs four subtrees above the recorded depth")
        for i, sub in enumerate(tree):
            _leaves(claims, j, sub, (*path, i), depth, where, out)
        return
    if tree != "+":
        raise CheckFailure(f"{where}: the leaf at {list(path)} is {tree!r}, not proved")
    best: arb | None = None
    for coefficients in _coefficients(claims, j, path):
        for sign in (1, -1):
            if all(c * sign > 0 for c in coefficients):
                low = min(float(c.lower()) * sign if sign > 0 else -float(c.upper()) for c in coefficients)
                exact_low = arb(min((c * sign).lower() for c in coefficients))
                if best is None or low > float(best.mid()):
                    best = exact_low
    if best is None:
        raise CheckFailure(f"{where}: at the leaf {list(path)} neither f_a nor f_c has one strict sign")
    out.append(best * best)


def _low(a: arb, b: arb) -> arb:
    return arb(a.lower()) if a.lower() < b.lower() else arb(b.lower())


def verify_image(inj: Any, claims: MapClaims, parities: tuple[int, int], pair: Pair, r0_squared: arb) -> Truth:
    """Thm 4.4 (4) replayed: the point outside the image, its finite orbit and the separating lines."""
    where = "characteristic_map.injectivity"
    if inj.image is Truth.FALSE:
        raise CheckFailure(f"{where}.image is 'false', but a boundary certificate records no covering of the plane")
    if inj.image is Truth.UNKNOWN:
        return Truth.UNKNOWN
    if inj.point is None or inj.radii is None:
        raise CheckFailure(f"{where}: a proved exterior point records point and radii")
    assert pair.a is not None and pair.c is not None
    la, lc = pair.a.root.ball.real, pair.c.root.ball.real
    y = (fmpq(inj.point[0].numerator, inj.point[0].denominator), fmpq(inj.point[1].numerator, inj.point[1].denominator))
    if y[0] == 0 and y[1] == 0:
        raise CheckFailure(f"{where}.point is 0 = Phi(0), which lies in the image")
    r_in, r_out = inj.radii
    inner, outer = arb(r_in.lower()), arb(r_out.upper())
    if not inner > 0 or not inner * inner <= r0_squared:
        raise CheckFailure(f"{where}.radii[0] is not a positive radius below |Phi| on the ring")
    for j in range(len(claims.cells)):
        for a, c in zip(*_coefficients(claims, j, ()), strict=True):
            if not a * a + c * c <= outer * outer:
                raise CheckFailure(f"{where}.radii[1] is not above every control point of patch {j}")
    orbit = set(inj.orbit)
    norm = arb(y[0] * y[0] + y[1] * y[1])
    for m in _exponents(la, norm, inner, outer, where):
        if m in orbit:
            continue
        square = arb(y[0] * y[0]) * la ** (-2 * m) + arb(y[1] * y[1]) * lc ** (-2 * m)
        if not (square > outer * outer or square < inner * inner):
            if square >= inner * inner and square <= outer * outer:
                raise CheckFailure(
                    f"{where}.orbit misses the exponent m = {m}: T^-m y0 lies in the annulus of Phi(Omega)"
                )
            raise Undecided(f"{where}.orbit: T^-m y0 for m = {m} is not separated from the annulus at this precision")
    covered: dict[tuple[int, int, bool], list[tuple[int, ...]]] = {}
    control: dict[tuple[int, tuple[int, ...]], tuple[list[arb], list[arb]]] = {}
    for i, sep in enumerate(inj.separations):
        place = f"{where}.separations[{i}]"
        if sep.exponent not in orbit or sep.patch >= len(claims.cells):
            raise CheckFailure(f"{place} names no orbit exponent or patch")
        target = (arb(y[0]) * la ** (-sep.exponent), arb(y[1]) * lc ** (-sep.exponent))
        n = (
            fmpq(sep.normal[0].numerator, sep.normal[0].denominator),
            fmpq(sep.normal[1].numerator, sep.normal[1].denominator),
        )
        level = target[0] * n[0] + target[1] * n[1]
        key = (sep.patch, tuple(sep.path))
        if key not in control:
            control[key] = _coefficients(claims, *key)
        ca, cc = control[key]
        da, dc = parities if sep.mirror else (1, 1)
        for a, c in zip(ca, cc, strict=True):
            value = a * (da * n[0]) + c * (dc * n[1])
            if not value < level:
                if value >= level:
                    raise CheckFailure(f"{place}: a control point is not on the near side of the separating line")
                raise Undecided(f"{place}: a control point is not separated at this precision")
        covered.setdefault((sep.exponent, sep.patch, bool(sep.mirror)), []).append(tuple(sep.path))
    for m in orbit:
        for j in range(len(claims.cells)):
            for mirror in (False, True):
                if not _partition(covered.get((m, j, mirror), [])):
                    raise CheckFailure(
                        f"{where}.separations do not cover patch {j}{' mirrored' if mirror else ''} for exponent {m}"
                    )
    return Truth.TRUE


def _exponents(la: arb, norm: arb, inner: arb, outer: arb, where: str) -> list[int]:
    """Every exponent m for which T^-m y0 may lie in the annulus: m from the last one below the inner radius (m < 0:
    |T^-m y| <= lambda_a^|m| |y|) to the first one beyond the outer radius (m >= 0: |T^-m y| >= lambda_a^-m |y|)."""
    out = []
    m = 0
    while True:
        if norm * la ** (-2 * m) > outer * outer:
            break
        out.append(m)
        m += 1
        if m > MAX_EXPONENT:
            raise CheckFailure(f"{where}: the orbit of the exterior point does not leave the annulus")
    m = -1
    while True:
        if norm * la ** (-2 * m) < inner * inner:
            break
        out.append(m)
        m -= 1
        if -m > MAX_EXPONENT:
            raise CheckFailure(f"{where}: the orbit of the exterior point does not leave the annulus")
    return out


def _partition(paths: list[tuple[int, ...]]) -> bool:
    """Whether the sub-pieces at ``paths`` partition the piece (a complete prefix code of 4-way splits)."""
    if paths == [()]:
        return True
    if not paths or () in paths or len(paths) != len(set(paths)):
        return False
    return all(_partition([p[1:] for p in paths if p[0] == i]) for i in range(4))


def _fraction(x: Fraction) -> fmpq:
    return fmpq(x.numerator, x.denominator)
