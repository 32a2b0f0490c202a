"""The checker's own analysis of a boundary vertex (biermann-grundel-zorin2015): it re-derives every claim of a
boundary certificate (rigsub.kernel.boundary_model) from the recorded rules alone.

complex (charts of R_k), rules (exact S from Fig. 2 / Fig. 5 and the tension (5.2)), reflection (the symmetric and
antisymmetric parts), spectrum (exact characteristic polynomials, rational factors by FLINT, validated roots, the
dominant pair decided exactly), charmap (exact or Krawczyk eigenvectors on N_5, mirror-extended regular pieces,
Bézier coefficients), tangents (exact boundary facts, Thm 4.3), injectivity (Thm 4.4 (1), (4)), verify (the check).
"""
