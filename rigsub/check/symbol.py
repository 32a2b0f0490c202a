"""Eigenvalues shared by every Fourier block: the checker's test that a rational x is an eigenvalue of a diagonal
block of S^_j = B(zeta_n^j) for every j at once, from the sector symbol B(omega) (umlauf2000 §3).

B's entries are Laurent polynomials in omega with rational coefficients (rigsub.check.rotation). With s the
largest negative exponent of a component's entries, A(omega) = omega^s (x I - B(omega)) has polynomial entries
and det(x I - B) = omega^(-s m) det A. When det A is the zero polynomial of Q[omega], x is an eigenvalue of that
diagonal block at every omega, in particular at every root of unity: an exact identity, computed once per
component and x (Berkowitz over Q[omega]). A nonzero det A proves nothing either way (it may vanish at some
roots of unity) and the caller falls back to the block's own exact arithmetic.
"""

from __future__ import annotations

from flint import acb, arb, ctx, fmpq, fmpq_poly

from rigsub.kernel.structure import berkowitz

Laurent = tuple[tuple[int, fmpq], ...]
"""sum c_e omega^e with rational c_e (sorted by e): an exact value at omega = zeta_n^j for every n and j."""

Symbol = dict[tuple[int, int], Laurent]
"""B(omega) entry by entry (row, column) -> Laurent polynomial."""


_COSINES: dict[tuple[int, int, int], arb] = {}
_COSINES_LIMIT = 1 << 16


def cos_2pi(k: int, n: int) -> arb:
    """cos(2 pi k / n) enclosed by Arb at the working precision (remembered per precision: every block of a valence
    reads the same few cosines; bounded)."""
    key = (k, n, int(ctx.prec))
    value = _COSINES.get(key)
    if value is None:
        if len(_COSINES) >= _COSINES_LIMIT:
            _COSINES.clear()
        value = _COSINES[key] = arb.cos_pi_fmpq(fmpq(2 * k, n))
    return value


_ZETA_POWERS: dict[tuple[int, int, int], acb] = {}


def zeta_power(k: int, n: int) -> acb:
    """zeta_n^k = exp(2 pi i k / n) enclosed by Arb at the working precision (remembered per precision; bounded)."""
    key = (k, n, int(ctx.prec))
    value = _ZETA_POWERS.get(key)
    if value is None:
        if len(_ZETA_POWERS) >= _COSINES_LIMIT:
            _ZETA_POWERS.clear()
        value = _ZETA_POWERS[key] = acb(fmpq(2 * k, n)).exp_pi_i()
    return value


class LaurentValue:
    """One Laurent polynomial sum c_e omega^e prepared for evaluation at many roots of unity: whether its
    coefficients are symmetric (c_-e = c_e, then the value is real: c_0 + sum_{e > 0} 2 c_e cos(2 pi j e / n)) is
    decided once, exactly, not once per block."""

    __slots__ = ("constant", "doubled", "symmetric", "terms")

    def __init__(self, terms: Laurent) -> None:
        self.terms = terms
        coefficients = dict(terms)
        self.symmetric = all(coefficients.get(-e) == c for e, c in terms)
        self.constant = coefficients.get(0, fmpq(0))
        self.doubled = tuple((e, 2 * c) for e, c in terms if e > 0)

    def ball(self, n: int, j: int) -> acb:
        """sum c_e zeta_n^(j e) enclosed at the working precision; with symmetric coefficients by cosines, real."""
        if self.symmetric:
            total = arb(self.constant)
            for e, c2 in self.doubled:
                total += c2 * cos_2pi(j * e % n, n)
            return acb(total)
        value = acb(0)
        for e, c in self.terms:
            value += c * zeta_power(j * e % n, n)
        return value


class SharedEigenvalues:
    """Cached identity tests det(x I - B_part(omega)) == 0 for the diagonal blocks ``part`` of one symbol."""

    def __init__(self, symbol: Symbol) -> None:
        self.symbol = symbol
        self._known: dict[tuple[tuple[int, ...], int, int], bool] = {}

    def everywhere(self, part: list[int], x: fmpq) -> bool:
        """Whether x is an eigenvalue of the diagonal block on ``part`` of B(omega) for every omega, exactly."""
        key = (tuple(part), int(x.p), int(x.q))  # python-flint hashes an fmpq through fractions.Fraction (slow)
        known = self._known.get(key)
        if known is None:
            known = self._vanishes(part, x)
            self._known[key] = known
        return known

    def _vanishes(self, part: list[int], x: fmpq) -> bool:
        terms = [[self.symbol.get((a, b), ()) for b in part] for a in part]
        shift = max((-e for row in terms for entry in row for e, _ in entry), default=0)
        shift = max(shift, 0)
        entries: list[list[fmpq_poly]] = []
        for i, row in enumerate(terms):
            line = []
            for k, entry in enumerate(row):
                coefficients: dict[int, fmpq] = {}
                for e, c in entry:
                    coefficients[e + shift] = coefficients.get(e + shift, fmpq(0)) - c
                if i == k:
                    coefficients[shift] = coefficients.get(shift, fmpq(0)) + x
                top = max(coefficients, default=-1)
                line.append(fmpq_poly([coefficients.get(d, fmpq(0)) for d in range(top + 1)]))
            entries.append(line)
        constant = berkowitz(entries, fmpq_poly([]), fmpq_poly([1]))[-1]  # det(0 I - A) = (-1)^m det A
        return bool(constant.is_zero())
