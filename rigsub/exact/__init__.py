"""Producer-only exact algebra: Q(zeta_N), polynomials, algebraic numbers, exact matrices, certified spectra."""
