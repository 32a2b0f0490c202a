"""Certified spectrum of a boundary subdivision matrix and its dominant pair (biermann-grundel-zorin2015 §4.1, Thm 4.2).

Both reflection parts are exact matrices; ``certified_spectrum`` (rational eigenvalues split off exactly) gives every
eigenvalue with an isolating ball and its exact algebraic multiplicity
(``eigenvalues``). Equal eigenvalues of the two parts, ties of moduli and
Jordan blocks are decided exactly, never by overlapping balls.

The configurations certified here (BGZ Thm 4.2 with Thm 4.3 (1)): 1 is a
simple eigenvalue and every other has modulus < 1; the two largest
remaining eigenvalues lambda_a >= lambda_c are positive real, every other
eigenvalue is strictly smaller in modulus, and either lambda_a > lambda_c
(each simple) or lambda_a = lambda_c with one eigenvector in each part. A
Jordan block on top of the spectrum, or a dominant eigenspace inside one
part, is refuted by the reflection: the map (f_a, f_c) then satisfies
Phi(rho t) = +-Phi(t) and cannot be injective (see ``same_part_reason``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from flint import acb, arb, fmpq

from rigsub.exact.algebraic import AlgebraicNumber
from rigsub.exact.cyclotomic import Cyclo, exact_is_zero
from rigsub.exact.eigen import Eigenvalue, certified_spectrum, has_jordan_block
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.balls import precision
from rigsub.kernel.errors import Undecided
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import BoundaryCondition, Part
from rigsub.subdivision.symmetry.reflection import PARTS, ReflectionSymmetry, block_of

CERTIFIED = "certified"
REFUTED = "refuted"
INCONCLUSIVE = "inconclusive"

DISTINCT = "distinct"
EQUAL = "equal"


@dataclass(frozen=True)
class PartEigenvalue:
    """An eigenvalue of one reflection part with its exact algebraic multiplicity in that part."""

    part: Part
    value: Eigenvalue
    multiplicity: int

    def describe(self) -> str:
        """The exact value, the part and the multiplicity."""
        return f"{exact_text(self.value)} ({self.part}, x{self.multiplicity})"


@dataclass(frozen=True)
class DominantPair:
    """lambda_a >= lambda_c > |every other eigenvalue except 1| (``bound`` encloses the largest other modulus).

    ``kind`` is DISTINCT (lambda_a > lambda_c, scaling diag(lambda_a, lambda_c))
    or EQUAL (lambda_a = lambda_c exactly, one eigenvector in each part).
    """

    kind: str
    a: PartEigenvalue
    c: PartEigenvalue
    bound: arb


@dataclass(frozen=True)
class SpectralResult:
    """The spectral verdict, every eigenvalue (by part), the dominant pair and the exact witness of a refutation."""

    verdict: str
    reason: str
    eigenvalues: tuple[PartEigenvalue, ...]
    pair: DominantPair | None
    precision: int
    witness: dict[str, Any] = field(default_factory=dict)
    condition: BoundaryCondition | None = None
    """The hypothesis that fails (refuted) or was not decided (inconclusive), when one does."""
    shown: tuple[PartEigenvalue, ...] = ()
    """The eigenvalues that show it."""
    jordan: tuple[bool | None, ...] = ()
    """For each of ``shown``: whether it has a Jordan block in its part (None: not examined)."""


def exact_text(ev: Eigenvalue | AlgebraicNumber) -> str:
    """An exact description: the field value, or 'root of p near ball'."""
    number = ev.exact() if isinstance(ev, Eigenvalue) else ev
    if number.exact is not None:
        value = number.exact
        if isinstance(value, Cyclo):
            return f"{value.poly} at zeta = exp(2 pi i/{value.field.order}) (= {value.ball().real.mid().str(12)})"
        return f"{value}"
    return f"root of {number.poly} near {number.ball.real.mid().str(12)}"


def provably_real(x: AlgebraicNumber) -> Truth:
    """Realness from the exact definition: a field element with conj(x) = x, or a root of a real polynomial in a
    disc symmetric about the real axis that isolates it (the conjugate root lies there too, so it is x)."""
    if x.exact is not None:
        return Truth.of(not isinstance(x.exact, Cyclo) or x.exact.is_real())
    if not x.ball.imag.contains(0):
        return Truth.FALSE
    if not all(not isinstance(c, Cyclo) or c.is_real() for c in x.poly.coeffs):
        return Truth.UNKNOWN
    try:
        centre, radius = x.isolation_disc()
    except Undecided:
        return Truth.UNKNOWN
    inner = radius - abs(centre.imag)
    if inner > 0 and abs(x.ball - acb(centre.real)) < inner:
        return Truth.TRUE
    return Truth.UNKNOWN


def negated(x: AlgebraicNumber) -> AlgebraicNumber:
    """-x as an algebraic number (the polynomial p(-z))."""
    if x.exact is not None:
        return AlgebraicNumber.of_exact(-x.exact)
    flipped = FieldPoly([c if k % 2 == 0 else -c for k, c in enumerate(x.poly.coeffs)]).monic()
    return AlgebraicNumber(flipped, -x.ball)


def conjugated(x: AlgebraicNumber) -> AlgebraicNumber:
    """The complex conjugate of a root of a real polynomial (same polynomial)."""
    if x.exact is not None:
        value = x.exact.conjugate() if isinstance(x.exact, Cyclo) else x.exact
        return AlgebraicNumber.of_exact(value)
    return AlgebraicNumber(x.poly, x.ball.conjugate())


def same_modulus(x: AlgebraicNumber, y: AlgebraicNumber) -> Truth:
    """|x| = |y|, decided exactly when the modulus balls overlap (real: x = +-y; non-real: y = x or conj x)."""
    if not abs(x.ball).overlaps(abs(y.ball)):
        return Truth.FALSE
    rx, ry = provably_real(x), provably_real(y)
    if rx is Truth.TRUE and ry is Truth.TRUE:
        return Truth.of(x.equals(y) or x.equals(negated(y)))
    if rx is Truth.FALSE and ry is Truth.FALSE and (x.equals(y) or x.equals(conjugated(y))):
        return Truth.TRUE
    return Truth.UNKNOWN


def positive_real(x: AlgebraicNumber) -> Truth:
    """x real and > 0 (realness from the exact definition, the sign from the ball or exact zero)."""
    real = provably_real(x)
    if real is not Truth.TRUE:
        return real
    if x.ball.real > 0:
        return Truth.TRUE
    if x.ball.real < 0 or (x.exact is not None and exact_is_zero(x.exact)):
        return Truth.FALSE
    return Truth.UNKNOWN


def _jordan(split: ReflectionSymmetry, member: PartEigenvalue) -> bool | None:
    return has_jordan_block(split.exact_block(block_of(member.part)), member.value.exact(), member.multiplicity)


def same_part_reason(part: Part) -> str:
    """Why a dominant eigenspace inside one part cannot give an injective characteristic map."""
    sign = "+" if part is Part.SYMMETRIC else "-"
    return (
        f"both components of the dominant characteristic map are {part}, so Phi(rho t) = {sign}Phi(t) "
        "for the reflection rho of R_k: Phi is not injective"
        + (" (it vanishes on the bisector)" if part is Part.ANTISYMMETRIC else "")
    )


def analyse_spectrum(split: ReflectionSymmetry, bits: int = 128, max_bits: int = 1024) -> SpectralResult:
    """Certify, refute or leave open the spectral hypotheses of BGZ Thm 4.2 (with Thm 4.3 (1)).

    Refutations carry exact witnesses: the exact multiplicity of 1, an
    eigenvalue provably of modulus > 1, a dominant eigenvalue provably
    negative or non-real, an exact tie (an eigenvalue of multiplicity >= 2
    without Jordan block where only one may be), or a dominant eigenspace
    within one reflection part. Undecided comparisons are retried at higher
    precision up to ``max_bits``.
    """
    current = bits
    while True:
        with precision(current):
            try:
                result = _attempt(split, current)
            except Undecided:
                result = None
        if result is not None or current >= max_bits:
            break
        current *= 2
    if result is None:
        return SpectralResult(
            INCONCLUSIVE, f"moduli not separated at {current} bits", (), None, current, condition=BoundaryCondition.TIE
        )
    return result


def _attempt(split: ReflectionSymmetry, bits: int) -> SpectralResult | None:
    listing: list[PartEigenvalue] = []
    for part in PARTS:
        for ev in certified_spectrum(split.exact_block(block_of(part)), split_rational=True):
            listing.append(PartEigenvalue(part, ev, ev.multiplicity))
    listed = tuple(listing)
    ones = [e for e in listing if e.value.field_value() is not None and e.value.field_value() == fmpq(1)]
    count = sum(e.multiplicity for e in ones)
    if count != 1 or ones[0].part is not Part.SYMMETRIC:
        where = ", ".join(f"{e.part} x{e.multiplicity}" for e in ones) or "none"
        return SpectralResult(
            REFUTED,
            f"1 is not a simple eigenvalue (exact multiplicity {count}: {where})",
            listed,
            None,
            bits,
            {"one_multiplicity": count},
            BoundaryCondition.UNIT,
            tuple(ones),
        )
    rest = [e for e in listing if e not in ones]
    for e in rest:
        modulus = abs(e.value.ball)
        if modulus > 1:
            return SpectralResult(
                REFUTED,
                f"eigenvalue {e.describe()} has modulus > 1 (not convergent)",
                listed,
                None,
                bits,
                {"eigenvalue": exact_text(e.value), "part": e.part},
                BoundaryCondition.UNIT,
                (e,),
            )
        if not modulus < 1:
            if same_modulus(e.value.exact(), AlgebraicNumber.of_exact(fmpq(1))) is Truth.TRUE:
                return SpectralResult(
                    REFUTED,
                    f"eigenvalue {e.describe()} has modulus 1 exactly: 1 is not dominant",
                    listed,
                    None,
                    bits,
                    {"eigenvalue": exact_text(e.value), "part": e.part},
                    BoundaryCondition.UNIT,
                    (e,),
                )
            return None
    if not rest:
        return SpectralResult(
            REFUTED, "no subdominant eigenvalue", listed, None, bits, condition=BoundaryCondition.PAIR
        )
    classes = _top_classes(rest)
    if classes is None:
        return None
    top, second, others = classes
    return _classify(split, listed, top, second, others, bits)


def _top_classes(
    rest: list[PartEigenvalue],
) -> tuple[list[PartEigenvalue], list[PartEigenvalue], list[PartEigenvalue]] | None:
    """The class of largest modulus, the next class (when the first has multiplicity 1) and the rest, each class
    of exactly equal modulus and strictly (provably) above the rest; None when balls do not separate."""
    remaining = sorted(rest, key=lambda e: -float(abs(e.value.ball).mid()))
    found: list[list[PartEigenvalue]] = []
    while remaining and len(found) < 2:
        lead = remaining[0]
        members: list[PartEigenvalue] = []
        others: list[PartEigenvalue] = []
        for e in remaining:
            verdict = same_modulus(lead.value.exact(), e.value.exact()) if e is not lead else Truth.TRUE
            if verdict is Truth.UNKNOWN:
                return None
            (members if verdict is Truth.TRUE else others).append(e)
        lower = abs(lead.value.ball)
        if any(not abs(e.value.ball) < lower for e in others):
            return None
        found.append(members)
        remaining = others
        if sum(e.multiplicity for e in members) >= 2:
            break
    top = found[0]
    second = found[1] if len(found) > 1 else []
    return top, second, remaining


def _classify(
    split: ReflectionSymmetry,
    listed: tuple[PartEigenvalue, ...],
    top: list[PartEigenvalue],
    second: list[PartEigenvalue],
    others: list[PartEigenvalue],
    bits: int,
) -> SpectralResult:
    bound = arb(0)
    for e in others:
        bound = bound.union(abs(e.value.ball)) if bound != 0 else abs(e.value.ball)
    for cls in (top, second):
        for e in cls:
            sign = positive_real(e.value.exact())
            if sign is Truth.FALSE:
                kind = "negative" if provably_real(e.value.exact()) is Truth.TRUE else "not real"
                return SpectralResult(
                    REFUTED,
                    f"the subdominant eigenvalue {e.describe()} is {kind}: the dominant "
                    "pair is not positive real (BGZ Thm 4.2, Thm 4.3 (1))",
                    listed,
                    None,
                    bits,
                    {"eigenvalue": exact_text(e.value), "part": e.part},
                    BoundaryCondition.POSITIVE_REAL,
                    (e,),
                )
            if sign is Truth.UNKNOWN:
                return SpectralResult(
                    INCONCLUSIVE,
                    f"realness or sign of {e.describe()} not decided",
                    listed,
                    None,
                    bits,
                    condition=BoundaryCondition.POSITIVE_REAL,
                    shown=(e,),
                )
    m1 = sum(e.multiplicity for e in top)
    if m1 >= 2:
        return _multiple_top(split, listed, top, m1, bound, bits)
    a = top[0]
    if not second:
        return SpectralResult(
            REFUTED,
            "only one eigenvalue besides 1: no dominant pair",
            listed,
            None,
            bits,
            condition=BoundaryCondition.PAIR,
            shown=(a,),
        )
    m2 = sum(e.multiplicity for e in second)
    if m2 >= 2:
        return _tie(split, listed, a, second, m2, bits)
    c = second[0]
    if a.part == c.part:
        return SpectralResult(
            REFUTED,
            f"lambda_a = {a.describe()} and lambda_c = {c.describe()}: " + same_part_reason(a.part),
            listed,
            None,
            bits,
            {"parts": [a.part, c.part]},
            BoundaryCondition.SAME_PART,
            (a, c),
        )
    pair = DominantPair(DISTINCT, a, c, bound)
    return SpectralResult(
        CERTIFIED, f"lambda_a = {a.describe()} > lambda_c = {c.describe()} > |others|", listed, pair, bits
    )


def _multiple_top(
    split: ReflectionSymmetry,
    listed: tuple[PartEigenvalue, ...],
    top: list[PartEigenvalue],
    m1: int,
    bound: arb,
    bits: int,
) -> SpectralResult:
    text = ", ".join(e.describe() for e in top)
    jordan = [_jordan(split, e) for e in top if e.multiplicity >= 2]
    if m1 >= 3:
        if any(j is None for j in jordan):
            return SpectralResult(
                INCONCLUSIVE,
                f"subdominant eigenvalue of multiplicity {m1} ({text}); Jordan structure undecided",
                listed,
                None,
                bits,
                condition=BoundaryCondition.JORDAN,
                shown=tuple(top),
            )
        if any(jordan):
            return SpectralResult(
                INCONCLUSIVE,
                f"subdominant eigenvalue of multiplicity {m1} with a Jordan block "
                f"({text}): outside the configurations of BGZ §5 supported here (BGZ §5.1 excludes "
                "it)",
                listed,
                None,
                bits,
                _jordan_witness(top, jordan),
                BoundaryCondition.JORDAN,
                *_jordan_shown(top, jordan),
            )
        return SpectralResult(
            REFUTED,
            f"exact tie: the subdominant eigenvalue has multiplicity {m1} without Jordan "
            f"blocks ({text}); no dominant pair (BGZ §4.1)",
            listed,
            None,
            bits,
            {
                "tie": [exact_text(e.value) for e in top],
                "parts": [e.part for e in top],
                "multiplicities": [e.multiplicity for e in top],
            },
            BoundaryCondition.TIE,
            *_jordan_shown(top, jordan),
        )
    if len(top) == 2:
        a, c = (top[0], top[1]) if top[0].part is Part.ANTISYMMETRIC else (top[1], top[0])
        return SpectralResult(
            CERTIFIED,
            f"lambda_a = lambda_c = {exact_text(a.value)} exactly (one eigenvector in each part) > |others|",
            listed,
            DominantPair(EQUAL, a, c, bound),
            bits,
        )
    member = top[0]
    j = jordan[0]
    if j is None:
        return SpectralResult(
            INCONCLUSIVE,
            f"Jordan structure of {member.describe()} undecided",
            listed,
            None,
            bits,
            condition=BoundaryCondition.JORDAN,
            shown=(member,),
        )
    what = "a Jordan block of size 2" if j else "a two-dimensional eigenspace"
    return SpectralResult(
        REFUTED,
        f"the dominant eigenvalue {member.describe()} has {what} inside one part: " + same_part_reason(member.part),
        listed,
        None,
        bits,
        {"eigenvalue": exact_text(member.value), "part": member.part, "jordan": bool(j)},
        BoundaryCondition.JORDAN if j else BoundaryCondition.SAME_PART,
        (member,),
        (bool(j),),
    )


def _tie(
    split: ReflectionSymmetry,
    listed: tuple[PartEigenvalue, ...],
    a: PartEigenvalue,
    second: list[PartEigenvalue],
    m2: int,
    bits: int,
) -> SpectralResult:
    text = ", ".join(e.describe() for e in second)
    jordan = [_jordan(split, e) for e in second if e.multiplicity >= 2]
    if any(j is None for j in jordan):
        return SpectralResult(
            INCONCLUSIVE,
            f"Jordan structure of lambda_c ({text}) undecided",
            listed,
            None,
            bits,
            condition=BoundaryCondition.JORDAN,
            shown=tuple(second),
        )
    if any(jordan):
        return SpectralResult(
            INCONCLUSIVE,
            f"lambda_c ({text}) carries a Jordan block: the pair (lambda_a, Jordan "
            "block) is outside the configurations supported here",
            listed,
            None,
            bits,
            _jordan_witness(second, jordan),
            BoundaryCondition.JORDAN,
            *_jordan_shown(second, jordan),
        )
    return SpectralResult(
        REFUTED,
        f"exact tie: lambda_a = {a.describe()} is followed by {m2} eigenvalues of equal "
        f"modulus without Jordan blocks ({text}); no dominant pair (BGZ §4.1)",
        listed,
        None,
        bits,
        {
            "tie": [exact_text(e.value) for e in second],
            "parts": [e.part for e in second],
            "multiplicities": [e.multiplicity for e in second],
        },
        BoundaryCondition.TIE,
        *_jordan_shown(second, jordan),
    )


def _jordan_shown(
    members: list[PartEigenvalue], jordan: list[bool | None]
) -> tuple[tuple[PartEigenvalue, ...], tuple[bool | None, ...]]:
    """The members and whether each has a Jordan block (examined for the multiple ones only)."""
    decided = iter(jordan)
    return tuple(members), tuple(next(decided) if e.multiplicity >= 2 else False for e in members)


def _jordan_witness(members: list[PartEigenvalue], jordan: list[bool | None]) -> dict[str, Any]:
    multiple = [e for e in members if e.multiplicity >= 2]
    return {
        "jordan": [
            {"eigenvalue": exact_text(e.value), "part": e.part, "multiplicity": e.multiplicity, "defective": j}
            for e, j in zip(multiple, jordan, strict=True)
        ]
    }
