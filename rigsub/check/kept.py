"""Kept eigenvectors, re-derived by the checker: tuned rules whose subdominant eigenvector is exactly that of the rules
they keep (scheme.definition.keeps), so that their characteristic map is proved on the kept rules (umlauf2005 §6,
Procedure 6.4 "does not change the dominant and subdominant eigenvectors").

The checker's own block 1 of each rule set, B~ (tuned) and B (kept), and its own lambda, a simple eigenvalue of B~
with an exact polynomial f (f(lambda) = 0): with chi = det(z - B~) and q = chi / gcd(f, chi), q(lambda) != 0, so
lambda's eigenvector v lies in the column space of q(B~); (B~ - B) q(B~) = 0, exactly, gives B v = lambda v. Then S~
and S agree on the mode-1 net of v, S~^m v = S^m v = lambda^m v at every level, and the limit surfaces of v coincide:
the map, with its proofs, is the kept rules' (their regular rows around the ring, their cone-test model).
"""

from __future__ import annotations

from rigsub.check.algebra import Matrix, charpoly, divmod_poly, gcd_poly, matrix_poly
from rigsub.check.eigen import Root
from rigsub.check.numbers import ZERO
from rigsub.check.report import CheckFailure
from rigsub.kernel.model import Definition

SAME = ("lattice", "centre", "valence", "radius", "operator", "regular", "patches")
"""What kept rules share with the rules that keep their eigenvectors: everything but the stated rows."""


def check_kept_definition(definition: Definition) -> Definition:
    """The kept definition, validated: one level deep, untuned, and the same operator, stencils, radius, valence and
    pieces as the definition that keeps it."""
    kept = definition.keeps
    assert kept is not None
    if kept.keeps is not None:
        raise CheckFailure("scheme.definition.keeps.keeps: kept rules keep nothing themselves")
    if kept.tuning or definition.tuning:
        raise CheckFailure("scheme.definition.keeps: kept eigenvectors are checked for stated rows only, not tuning")
    for what in SAME:
        if getattr(kept, what) != getattr(definition, what):
            raise CheckFailure(f"scheme.definition.keeps.{what} differs from the definition's")
    return kept


def keeps_eigenvector(tuned: Matrix, kept: Matrix, lam: Root) -> bool:
    """Exactly: lambda's eigenvector of block ``tuned`` is an eigenvector of block ``kept`` (the module docstring)."""
    if lam.multiplicity != 1:
        return False
    chi = charpoly(tuned)
    common = gcd_poly(lam.poly(), chi)
    image = matrix_poly(tuned, divmod_poly(chi, common)[0])
    size = len(tuned)
    for i in range(size):
        difference = [tuned[i][k] - kept[i][k] for k in range(size)]
        if all(d.is_zero() for d in difference):
            continue
        for c in range(size):
            total = ZERO
            for k in range(size):
                if not difference[k].is_zero():
                    total = total + difference[k] * image[k][c]
            if not total.is_zero():
                return False
    return True
