"""The checker's inclusion test for the eigenvector: Krawczyk's operator on the normalised eigen-equations."""

from __future__ import annotations

from flint import acb, acb_mat, arb

from rigsub.kernel.errors import Undecided


def _inflate(z: acb, amount: arb) -> acb:
    return acb(arb(z.real.mid(), z.real.rad() * 2 + amount), arb(z.imag.mid(), z.imag.rad() * 2 + amount))


def verified_eigenvector(block: acb_mat, eigenvalue: acb, index: int, start: list[acb]) -> list[acb]:
    """An enclosure (with v[index] = 1) proved by Krawczyk: K(X) inside X for the system with one row dropped.

    For A(lambda) v = b(lambda) (the eigen-equations with v[index] = 1 and the
    row ``index`` dropped) and every lambda in the ball, K(X) = x~ - C(A x~ - b)
    + (I - C A)(X - x~) inside X proves a unique solution in X; at the true
    eigenvalue this solution is the eigenvector. ``start`` (the recorded
    enclosure) only proposes X.
    """
    m = block.nrows()
    others = [k for k in range(m) if k != index]
    shifted = block - eigenvalue * acb_mat(m, m, [acb(1) if i == j else acb(0) for i in range(m) for j in range(m)])
    for dropped in [index, *others]:
        rows = [r for r in range(m) if r != dropped]
        a = acb_mat([[shifted[r, c] for c in others] for r in rows])
        b = acb_mat([[-shifted[r, index]] for r in rows])
        mid = acb_mat([[acb(a[i, j].real.mid(), a[i, j].imag.mid()) for j in range(m - 1)] for i in range(m - 1)])
        try:
            approx_inverse = mid.inv()
        except ZeroDivisionError:
            continue
        c = acb_mat(
            [
                [acb(approx_inverse[i, j].real.mid(), approx_inverse[i, j].imag.mid()) for j in range(m - 1)]
                for i in range(m - 1)
            ]
        )
        x_mid = acb_mat([[acb(start[k].real.mid(), start[k].imag.mid())] for k in others])
        residual = c * (a * x_mid - b)
        contraction = acb_mat(m - 1, m - 1, [acb(int(i == j)) for i in range(m - 1) for j in range(m - 1)]) - c * a
        width = (
            max((abs(residual[i, 0]).abs_upper() for i in range(m - 1)), key=lambda v: float(v)) * 4 + arb(2) ** -200
        )
        ball = acb_mat([[_inflate(start[k], arb(width))] for k in others])
        image = x_mid - residual + contraction * (ball - x_mid)
        if all(
            ball[i, 0].real.contains_interior(image[i, 0].real) and ball[i, 0].imag.contains_interior(image[i, 0].imag)
            for i in range(m - 1)
        ):
            vector = [acb(1)] * m
            for i, k in enumerate(others):
                vector[k] = image[i, 0]
            return vector
    raise Undecided("the eigenvector enclosure does not verify (Krawczyk inclusion fails) at this precision")
