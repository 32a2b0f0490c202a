"""The documented bounds on every size a certificate can state, validated before any work that grows with it."""

from __future__ import annotations

MAX_VALENCE = 100_000
"""Largest valence the producer certifies and the checker checks."""
MAX_DEPTH = 16
"""Largest subdivision depth of a Bézier patch or a difference net (trees are at most this deep)."""
MIN_PRECISION = 32
MAX_PRECISION = 2048
"""Working precision in bits: the producer's range, and the range of a certificate's recorded precision."""
MAX_CHECK_PRECISION = 8192
"""The checker escalates its own precision up to max(4 * recorded, 1024) bits, never beyond this."""
MAX_TUNED_VALENCE = 1000
"""Largest valence of a tuned definition (tuning, and kept eigenvectors, are checked with exact characteristic
polynomials in Q(zeta_n)); rigsub tune tunes up to it."""
MAX_EXACT_WORK = 10**9
"""Largest exact work of one check in Q(zeta_N), counted as size^4 phi(N) per characteristic or matrix polynomial of
a size x size block (Berkowitz: about size^4 products of degree phi(N)) and size^3 phi(N) per rank: the polynomials
that tuning and kept eigenvectors need are validated against it from the definition before any is computed; any other
exact step beyond it is 'not decided' (Euclid's gcds and Yun's square-free factoring: check.algebra.euclid_work).
(Loop's block at radius 8 and n = 1000, 36 x 36 in a field of degree 400, costs 6.7e8.)"""
MAX_RADIUS = 8
"""Largest neighbourhood radius, in lattice steps."""
MAX_COSINES = 64
"""Most coefficients c_0..c_d of an n-gon rule in frequency form (a stated row's circulant): its transform at one
Fourier block costs O(d) rationals, and its frequencies +-k are tested against every block once."""
MAX_CIRCULANTS = 4
"""Most circulant parts of one stated row."""
MAX_EXPANDED_WEIGHTS = 10**7
"""Most rationals (n weights of degree phi(n)) the checker builds to expand a circulant part into a whole row, where a
stage needs the row itself rather than its Fourier blocks; beyond it that stage is 'not decided'."""
MAX_RING_SCALE = 2
"""Largest k of the ring 2^k Omega over which the characteristic map is proved (3 * 4^k cells per segment)."""
MAX_ORDER = 4 * MAX_VALENCE
"""Largest order N of a cyclotomic field Q(zeta_N) holding a weight; it must also be at most ORDER_PER_VALENCE * n
(or MIN_ORDER_BOUND) for a definition at valence n."""
ORDER_PER_VALENCE = 16
MIN_ORDER_BOUND = 4096
MAX_DIGITS = 20_000
"""Largest number of decimal digits of an integer (a numerator, denominator, mantissa or exponent)."""
MAX_DYADIC_EXPONENT = 10**6
HEIGHT_UNIT = 16
"""Bits of an intermediate coefficient counted as one unit of a product's cost (``exact_work``; fitted to a 36 x 36
rational characteristic polynomial of 500-digit weights, about 3 units per 64-bit word)."""


def exact_work(size: int, field_degree: int, power: int = 4, height: int = 0) -> int:
    """The exact work of a characteristic or matrix polynomial (power 4) or a rank (power 3) of a size x size matrix
    over a field of degree ``field_degree`` (phi(N) for Q(zeta_N)) whose entries' coefficients have at most
    ``height`` bits, in the units of MAX_EXACT_WORK: size^power products of that degree, each of numbers that grow to
    about size * height bits (counted in HEIGHT_UNIT-bit words: 20000-digit weights would otherwise pass as cheap).
    The checker bounds its exact steps by it; the producer uses it to write only certificates the checker affords."""
    return size**power * max(field_degree, 1) * max(1, size * height // HEIGHT_UNIT)


MAX_TEXT = 10_000
"""Longest free text (a reason, a name, a version)."""
MAX_ITEMS = 1_000_000
"""Longest list of any kind."""
MAX_PROOF_STEPS = 500_000
"""Most recorded proof steps of one certificate together, re-proved by the checker at every precision it tries (the
steps of all its attempts together stay within this bound: rigsub.check.run.escalating), weighted by its cost: a node of
a sign tree (a de Casteljau step) counts 1, a winding piece WINDING_PIECE_STEPS, a node of a cone tree (a leaf refines
the derivative nets) CONE_NODE_STEPS, a separating line of a boundary certificate's injectivity proof (its sub-piece
subdivided from the whole piece, up to MAX_DEPTH de Casteljau steps, and every control point compared) SEPARATION_STEPS,
all times 1 + precision // STEP_PRECISION (a step costs more at a higher recorded precision). Genuine certificates use
far fewer: Loop n = 3, whose Cor. 4.3 stays undecided along an edge, about 1500 nodes at depth 6 (doubling with each
level); an undecided cone test at depth 6 on three cells 16383 nodes."""
MAX_WITNESSES = 4
"""Most eigenvalues a spectral refutation records (enough to show its condition fails: lambda and three others)."""
WINDING_PIECE_STEPS = 2
CONE_NODE_STEPS = 4
SEPARATION_STEPS = 16
STEP_PRECISION = 512
MAX_FILE_BYTES = 256 * 2**20
"""Largest certificate file read (bytes)."""


def step_cost(precision: int) -> int:
    """What one recorded proof step costs at ``precision`` bits, in steps at STEP_PRECISION: 1 + precision //
    STEP_PRECISION (a certificate's weighted steps times this are at most MAX_PROOF_STEPS)."""
    return 1 + precision // STEP_PRECISION


def max_order(valence: int) -> int:
    """The largest cyclotomic order a weight of a definition at this valence may have."""
    return min(MAX_ORDER, max(ORDER_PER_VALENCE * valence, MIN_ORDER_BOUND))


__all__ = [
    "CONE_NODE_STEPS",
    "HEIGHT_UNIT",
    "MAX_CHECK_PRECISION",
    "MAX_CIRCULANTS",
    "MAX_COSINES",
    "MAX_DEPTH",
    "MAX_DIGITS",
    "MAX_DYADIC_EXPONENT",
    "MAX_EXACT_WORK",
    "MAX_EXPANDED_WEIGHTS",
    "MAX_FILE_BYTES",
    "MAX_ITEMS",
    "MAX_ORDER",
    "MAX_PRECISION",
    "MAX_PROOF_STEPS",
    "MAX_RADIUS",
    "MAX_TEXT",
    "MAX_TUNED_VALENCE",
    "MAX_VALENCE",
    "MAX_WITNESSES",
    "MIN_ORDER_BOUND",
    "MIN_PRECISION",
    "ORDER_PER_VALENCE",
    "SEPARATION_STEPS",
    "STEP_PRECISION",
    "WINDING_PIECE_STEPS",
    "exact_work",
    "max_order",
    "step_cost",
]
