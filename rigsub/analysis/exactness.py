"""Exact tie-breaking between eigenvalues whose balls overlap: moduli, realness, signs."""

from __future__ import annotations

from flint import acb, fmpq

from rigsub.exact.algebraic import AlgebraicNumber
from rigsub.exact.cyclotomic import Cyclo, Exact, exact_is_zero, simplify
from rigsub.exact.eigen import Eigenvalue
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.errors import Undecided
from rigsub.kernel.truth import Truth


def conjugate(x: Exact) -> Exact:
    """The complex conjugate of an exact number: rationals are their own conjugates, elements of Q(zeta_N) are
    conjugated exactly."""
    return x.conjugate() if isinstance(x, Cyclo) else x


def squared_modulus(x: Exact) -> Exact:
    """|x|^2 = x conj(x), exactly (an element of the same field)."""
    return simplify(x * conjugate(x))


def negated(x: AlgebraicNumber) -> AlgebraicNumber:
    """-x exactly: the exact value negated, or the root of p(-z) (made monic) isolated by the negated ball."""
    if x.exact is not None:
        return AlgebraicNumber.of_exact(simplify(-x.exact))
    flipped = FieldPoly([c if k % 2 == 0 else -c for k, c in enumerate(x.poly.coeffs)]).monic()
    return AlgebraicNumber(flipped, -x.ball)


def provably_real(x: AlgebraicNumber) -> Truth:
    """Realness of an algebraic number from its own definition.

    Field elements: conj(x) == x exactly. Otherwise, for a polynomial with
    real coefficients: if x lies in a disc symmetric about the real axis that
    isolates it among the roots, conj(x) (also a root) lies there too, so
    conj(x) = x.
    """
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


def real_value_sign(x: AlgebraicNumber) -> int | None:
    """The sign of a real algebraic number when its ball decides it or it is exactly zero."""
    if x.exact is not None and exact_is_zero(x.exact):
        return 0
    re = x.ball.real
    if re > 0:
        return 1
    if re < 0:
        return -1
    return None


def modulus_equals(value: AlgebraicNumber, target: AlgebraicNumber) -> bool | None:
    """Exactly: |value| == target, for a positive real ``target``; None when no exact route applies."""
    if value.exact is not None:
        m2 = squared_modulus(value.exact)
        if target.exact is not None:
            return exact_is_zero(simplify(m2 - target.exact * target.exact))
        return target.is_root_of(FieldPoly([-m2, fmpq(0), fmpq(1)]))
    if provably_real(value) is Truth.TRUE:
        return target.equals(value) or target.equals(negated(value))
    return None


def absolute(value: AlgebraicNumber) -> AlgebraicNumber | None:
    """|value| as an algebraic number, when value is provably real with a decided sign."""
    if provably_real(value) is not Truth.TRUE:
        return None
    sign = real_value_sign(value)
    if sign is None:
        return None
    return value if sign >= 0 else negated(value)


def moduli_equal(a: Eigenvalue, b: Eigenvalue) -> bool | None:
    """Exactly: |a| == |b|; None when no exact route applies."""
    x, y = a.exact(), b.exact()
    if x.exact is not None and y.exact is not None:
        return exact_is_zero(simplify(squared_modulus(x.exact) - squared_modulus(y.exact)))
    for value, other in ((x, y), (y, x)):
        target = absolute(other)
        if target is not None:
            if target.exact is not None and exact_is_zero(target.exact):
                return value.exact is not None and exact_is_zero(value.exact)
            return modulus_equals(value, target)
    return None


__all__ = [
    "absolute",
    "conjugate",
    "moduli_equal",
    "modulus_equals",
    "negated",
    "provably_real",
    "real_value_sign",
    "squared_modulus",
]
