"""Tuned rows recomputed by the checker: umlauf2005 Procedure 6.4 applied exactly to its own Fourier blocks.

With chi = q Q the characteristic polynomial of S^_j and q (the roots to replace) coprime to Q, the idempotent
e = Q (Q^-1 mod q) gives the spectral projector E = e(B), and B' = p(B) with p = z + (r - z) e keeps every
(generalised) eigenvector while each root x of q becomes r(x). Block n - j receives the conjugate change, so the
sector couplings change by (2/n) Re(omega^(-jm) (B' - B)) for every offset m.
"""

from __future__ import annotations

from flint import fmpq

from rigsub.check.algebra import add, charpoly, divmod_poly, inverse_mod, matrix_poly, mul, sub
from rigsub.check.lattice import Label
from rigsub.check.neighbourhood import exact
from rigsub.check.numbers import ONE, ZERO, Num
from rigsub.check.operators import Row
from rigsub.check.report import CheckFailure
from rigsub.check.rotation import RotationBlocks
from rigsub.kernel.model import Tuning


def apply_tuning(
    rows: dict[Label, Row], n: int, order: list[tuple[int, int]], tuning: tuple[Tuning, ...]
) -> dict[Label, Row]:
    """The rows after the recorded eigenvalue replacements, recomputed exactly."""
    for i, item in enumerate(tuning):
        where = f"scheme.definition.tuning[{i}]"
        j = item.block % n
        if j == 0 or 2 * j == n:
            raise CheckFailure(f"{where}: tuning is only defined for blocks j != 0, n/2")
        target = [exact(c, n, f"{where}.target") for c in item.target]
        image = [exact(c, n, f"{where}.image") for c in item.image]
        if not target or len(target) > len(order) + 1 or len(image) > len(order) + 1:
            raise CheckFailure(f"{where}: the replaced polynomial's degree is out of range")
        block = RotationBlocks(rows, n, order).exact(j)
        chi = charpoly(block)
        rest, remainder = divmod_poly(chi, target)
        if remainder:
            raise CheckFailure(f"{where}: the replaced roots are not eigenvalues of block {j}")
        inverse = inverse_mod(rest, target)
        if inverse is None:
            raise CheckFailure(f"{where}: the replaced eigenvalues are not simple")
        idempotent = divmod_poly(mul(rest, inverse), chi)[1]
        z = [ZERO, ONE]
        p = divmod_poly(add(z, mul(sub(image, z), idempotent)), chi)[1]
        tuned = matrix_poly(block, p)
        new_rows = {label: dict(row) for label, row in rows.items()}
        one_nth = Num.rational(fmpq(1, n))
        for pi, (px, py) in enumerate(order):
            for qi, (qx, qy) in enumerate(order):
                delta = tuned[pi][qi] - block[pi][qi]
                if delta.is_zero():
                    continue
                for m in range(n):
                    term = delta * Num.zeta(n, -j * m)
                    coupling = (term + term.conjugate()) * one_nth
                    if coupling.is_zero():
                        continue
                    row = new_rows[(0, px, py)]
                    key = (m, qx, qy)
                    total = row[key] + coupling if key in row else coupling
                    if total.is_zero():
                        row.pop(key, None)
                    else:
                        row[key] = total
        rows = new_rows
    return rows
