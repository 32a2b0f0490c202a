"""Whether tuned rules keep the subdominant eigenvector of the rules they were tuned from, proved exactly.

umlauf2005 §6: "Because Procedure 6.4 does not change the dominant and subdominant eigenvectors, the subdivision
algorithm corresponding to the new subdivision matrix S~ satisfies all conditions of Section 4 if the subdivision
algorithm corresponding to S does." Here it is proved, not assumed: with B~ and B block 1 of the tuned and of the
kept rules, lambda a simple eigenvalue of B~, f a polynomial over Q(zeta_n) with f(lambda) = 0 dividing
chi = det(z - B~), and q = chi / gcd(f, chi), the columns of q(B~) span a space that contains lambda's eigenvector v
(q(lambda) != 0, as lambda is simple); (B~ - B) q(B~) = 0, exactly, then gives B v = B~ v = lambda v. S~ and S agree
on the mode-1 vectors of v, so every net S~^m v = lambda^m v = S^m v, and the limit surface of v -- the
characteristic map -- is the same for both rule sets: its proof on the kept rules (their regular rows around the
ring) is a proof for the tuned ones.
"""

from __future__ import annotations

from rigsub.exact.eigen import Eigenvalue
from rigsub.exact.linalg import ExactMatrix


def keeps_eigenvector(tuned: ExactMatrix, kept: ExactMatrix, lam: Eigenvalue) -> bool:
    """Exactly: the eigenvector of the simple eigenvalue ``lam`` of block ``tuned`` is an eigenvector of block
    ``kept`` for the same eigenvalue (the module docstring)."""
    if lam.multiplicity != 1:
        return False
    chi = tuned.charpoly()
    f = lam.exact().poly.gcd(chi)
    q = chi.divmod(f)[0]
    return ((tuned - kept) @ tuned.evaluate_poly(q)).is_zero()
