"""The shared vocabularies of producer, certificate and checker: verdicts, methods, conditions, classes."""

from __future__ import annotations

import enum


class Verdict(enum.StrEnum):
    """The answer for one scheme and valence: proved, disproved with a rigorous witness, or not decided."""

    CERTIFIED = "certified"
    REFUTED = "refuted"
    INCONCLUSIVE = "inconclusive"


class CheckVerdict(enum.StrEnum):
    """The answer of one part of a proof (spectrum, regularity, injectivity, or one injectivity method)."""

    CERTIFIED = "certified"
    REFUTED = "refuted"
    INCONCLUSIVE = "inconclusive"
    NOT_APPLICABLE = "not-applicable"


class Method(enum.StrEnum):
    """How a part of the proof was decided (the certificate's ``claim.checks.*.methods``)."""

    CERTIFIED_EIGENVALUES = "certified-eigenvalues"
    """Certified enclosures of every eigenvalue with exact multiplicities (umlauf2000 Thm 3.1, Lemma 3.2)."""
    BEZIER_JACOBIAN = "bezier-jacobian"
    """One strict sign of the Jacobian's Bernstein coefficients (subdivided where undecided)."""
    COR_4_3 = "cor-4.3"
    """umlauf2000 Cor. 4.3: x_v > 0 componentwise on the normalised segment (regular and injective)."""
    BEZIER_X_V = "bezier-x_v"
    """Injectivity by umlauf2000 Cor. 4.3."""
    ZORIN_INDEX = "zorin-index"
    """Injectivity by the winding number +-1 of the ring's boundary together with regularity (Zorin)."""
    CONE_TEST = "cone-test"
    """umlauf2003 Thm 1 on the ∇-differences of the control net."""
    EXACT_JACOBIAN = "exact-jacobian"
    """An exact zero of the Jacobian: the map is provably not regular."""
    BGZ_THM_4_4 = "bgz-thm-4.4"
    """Injectivity at a boundary vertex by biermann-grundel-zorin2015 Thm 4.4: Phi^-1(0) = {0}, a Jacobian of one sign,
    a boundary image without self-intersections, an image that is not the whole plane."""
    BGZ_THM_4_3 = "bgz-thm-4.3"
    """The boundary at a boundary vertex by biermann-grundel-zorin2015 Thm 4.3: its tangents, C1 or a nondegenerate
    (convex or concave) corner."""


class InjectivityRoute(enum.StrEnum):
    """The injectivity methods a certificate reports separately (``claim.injectivity_methods``)."""

    COR_4_3 = "cor-4.3"
    WINDING = "winding"
    CONES = "cones"
    THM_4_4 = "thm-4.4"


class Curvature(enum.StrEnum):
    """umlauf2005 Thm 5.2 (reif-schroeder2001 Thm 1-2): mu < lambda^2 flat, = bounded, > (or defective) divergent."""

    FLAT = "flat"
    BOUNDED = "bounded"
    DIVERGENT = "divergent"
    UNDECIDED = "undecided"


class Shapes(enum.StrEnum):
    """What shapes a scheme can produce at the extraordinary point for data that excite mu (umlauf2005 Thm 5.6)."""

    CONVEX_AND_SADDLE = "convex-and-saddle"
    """mu is the triple eigenvalue of blocks 0, 2 and n-2 (Constraint 6.2): convex points and saddles."""
    CONVEX_ONLY = "convex-only"
    """mu is an eigenvalue of block 0 only: every such point is convex, no saddles (Thm 5.6.2)."""
    NOT_CONVEX = "not-convex"
    """mu is not an eigenvalue of block 0: no such point is convex (Thm 5.6.1)."""
    UNGUARANTEED = "unguaranteed"
    """mu is an eigenvalue of block 0 and of other blocks, not the triple of blocks 0, 2, n-2: neither is
    guaranteed."""
    NOT_APPLICABLE = "not-applicable"
    """Thm 5.6 does not apply: no nonzero subsubdominant eigenvalue, or one of modulus mu that is not mu itself
    (Assumption 5.1)."""


class PolarArtifact(enum.StrEnum):
    """lambda against the regular lattice's subdominant eigenvalue 1/2 (umlauf2005 §5): how the facets next to the
    extraordinary vertex shrink against the regular ones."""

    NONE = "none"
    """lambda = 1/2: the same rate, no polar artifact."""
    SLOWER = "slower"
    """lambda > 1/2: the facets shrink slower near the vertex (the polar artifact of Loop and Catmull-Clark)."""
    FASTER = "faster"
    """lambda < 1/2: they shrink faster."""


class SpectralCondition(enum.StrEnum):
    """Reif's spectral conditions (umlauf2000 Thm 3.1 and Lemma 3.2), each certified or refuted separately."""

    DOMINANT = "dominant"
    """1 is a simple eigenvalue and every other eigenvalue has modulus < 1."""
    REAL = "real"
    """The eigenvalue lambda of largest modulus of the subdominant block is real."""
    POSITIVE = "positive"
    """lambda > 0."""
    DOUBLE = "double"
    """lambda is simple in its block, so double in S with geometric multiplicity 2."""
    BLOCKS = "blocks"
    """No other block has an eigenvalue of modulus >= lambda (umlauf2000 Lemma 3.2)."""
    GAP = "gap"
    """Every other eigenvalue has modulus < lambda."""


class Subdominance(enum.StrEnum):
    """Whether lambda's eigenvalue is non-defective (strong) or carries a Jordan block (weak)."""

    STRONG = "strong"
    WEAK = "weak"


class Symmetry(enum.StrEnum):
    """The symmetry whose blocks a spectrum lists."""

    ROTATION = "rotation"
    """Rotation of sectors with the reflection (dihedral): Fourier blocks 0..n/2 over Q(zeta_n)."""
    REFLECTION = "reflection"
    """The reflection of a boundary vertex's sectors only (biermann-grundel-zorin2015 §3): block 0 the symmetric
    part, block 1 the antisymmetric part."""


class Part(enum.StrEnum):
    """A part of S under the reflection of a boundary vertex (its blocks 0 and 1)."""

    SYMMETRIC = "symmetric"
    ANTISYMMETRIC = "antisymmetric"


class BoundaryType(enum.StrEnum):
    """What a boundary vertex of a C1 surface looks like (biermann-grundel-zorin2015 Def. 2.1): a C1 boundary curve,
    or a nondegenerate corner whose neighbourhood is a quarter (convex) or three quarters (concave) of a disk."""

    SMOOTH = "smooth"
    CONVEX = "convex"
    CONCAVE = "concave"


class PairKind(enum.StrEnum):
    """The dominant pair of a boundary vertex (biermann-grundel-zorin2015 Thm 4.2, Thm 4.3): lambda_a > lambda_c
    (asymmetric scaling) or lambda_a = lambda_c (symmetric scaling), one eigenvector in each reflection part."""

    DISTINCT = "distinct"
    EQUAL = "equal"


class BoundaryDerivative(enum.StrEnum):
    """The outward derivative of one component of the dominant characteristic map along a boundary ray (Thm 4.3)."""

    ZERO = "zero"
    """The component vanishes on the whole boundary (exactly: its boundary data are zero)."""
    POSITIVE = "positive"
    NEGATIVE = "negative"
    CHANGES = "changes"
    """It provably takes both signs (a witness point of the other sign)."""
    UNDECIDED = "undecided"


class BoundaryCondition(enum.StrEnum):
    """The spectral hypotheses at a boundary vertex (biermann-grundel-zorin2015 §4.1, Thm 4.2), each a refutation
    kind of a boundary certificate's spectrum."""

    UNIT = "unit"
    """1 is a simple eigenvalue (of the symmetric part) and every other eigenvalue has modulus < 1."""
    POSITIVE_REAL = "positive-real"
    """The two largest remaining eigenvalues lambda_a >= lambda_c are positive real."""
    TIE = "tie"
    """No exact tie: lambda_a and lambda_c are each simple in their parts (or lambda_a = lambda_c, one in each part)
    and every other eigenvalue has modulus strictly below lambda_c."""
    JORDAN = "jordan"
    """No Jordan block among the dominant pair (Thm 4.3 (3) cannot occur with the reflection symmetry)."""
    SAME_PART = "same-part"
    """lambda_a and lambda_c lie in different reflection parts (else Phi(rho t) = +-Phi(t): not injective)."""
    PAIR = "pair"
    """There are two eigenvalues besides 1 at all."""


class BoundaryStep(enum.StrEnum):
    """The steps of a boundary certificate's proof (``claim.checks`` keys), in the order of
    biermann-grundel-zorin2015 Thm 4.2-4.4."""

    SPECTRUM = "spectrum"
    BOUNDARY_DATA = "boundary-data"
    """Phi does not vanish on the whole boundary (exact boundary structure, Thm 4.4 (1))."""
    MAP = "map"
    """The dominant eigenvectors enclosed and the Bézier pieces built."""
    REGULARITY = "regularity"
    """Thm 4.4 (2): the Jacobian has one strict sign."""
    TANGENTS = "tangents"
    """Thm 4.3 and Thm 4.4 (3): the boundary tangents, the boundary type, no self-intersection of the boundary."""
    PREIMAGE = "preimage-of-0"
    """Thm 4.4 (1): Phi^-1(0) = {0}."""
    IMAGE = "image-not-plane"
    """Thm 4.4 (4): a point outside the image."""
    CLAIM = "claim"
    """The boundary type found is the one the rule claims."""


class Lattice(enum.StrEnum):
    """The lattice a scheme refines: triangles (Loop, the midpoint scheme) or quadrilaterals (Catmull–Clark,
    Doo–Sabin)."""

    TRIANGLE = "triangle"
    QUAD = "quad"


class Centre(enum.StrEnum):
    """The extraordinary element: a vertex (primal schemes) or a face (dual schemes)."""

    VERTEX = "vertex"
    FACE = "face"


class Template(enum.StrEnum):
    """Which control points determine the polynomial piece over a lattice cell."""

    BOX_222 = "box-222"
    """Quartic three-direction box spline: the cell's corners and their six neighbours."""
    BICUBIC = "bicubic"
    """Bicubic B-spline: the 4 x 4 grid around a unit square."""
    BIQUADRATIC_DUAL = "biquadratic-dual"
    """Biquadratic B-spline on the dual grid: the 3 x 3 face centres around a square."""


class ConeCondition(enum.StrEnum):
    """Where the cone test (umlauf2003 Thm 1) stopped, or the condition it proved."""

    DIFFERENCE_SCHEMES = "1"
    """The ∇-differences obey convex, convergent scalar schemes (umlauf2005 Assumption 4.7)."""
    NET = "net"
    """The derivative nets are closed and refine regularly."""
    EIGENVECTOR = "eigenvector"
    NORMALISATION = "normalisation"
    NONZERO = "2"
    """No difference vanishes."""
    HALF_PLANE = "(4)"
    """B1 ∪ B3 lies in an open half-plane."""
    DISJOINT = "(5)"
    """The cones B1 and B3 are disjoint."""


SPECTRUM_CHECKS = ("spectrum", "regularity", "injectivity")
"""The parts of a C1 proof, in the order the certificate lists them."""


__all__ = [
    "SPECTRUM_CHECKS",
    "BoundaryCondition",
    "BoundaryDerivative",
    "BoundaryStep",
    "BoundaryType",
    "Centre",
    "CheckVerdict",
    "ConeCondition",
    "Curvature",
    "InjectivityRoute",
    "Lattice",
    "Method",
    "PairKind",
    "Part",
    "PolarArtifact",
    "Shapes",
    "SpectralCondition",
    "Subdominance",
    "Symmetry",
    "Template",
    "Verdict",
]
