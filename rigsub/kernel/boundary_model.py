"""The boundary certificate model (schema 'rigsub-boundary-certificate' version 1): biermann-grundel-zorin2015.

One certificate for one boundary or corner rule at k faces around its boundary vertex (BGZ §3: the k-regular
complex with boundary R_k). The producer builds these objects (rigsub.certificate.boundary) and writes them; the
checker (rigsub.check.boundary) reads them with ``read_boundary_certificate`` and re-derives every claim from the
definition alone. As in rigsub.kernel.model: enclosures are claims the checker accepts only when its own enclosure
lies inside the recorded one; verdicts, kinds, parts, signs and outcomes are claims compared with what the checker
derives; trees, indices, exponents, normals and points are hints that can only make a check fail.

Labels of R_k are (s, x, y): the point x E_s + y E_(s+1) of sector s (0 <= s < k, x >= 1, y >= 0, integers at
level 0), (k, x, 0) on spoke k, and ``CENTRE_LABEL`` = (-1, 0, 0) for the boundary vertex. Cells are integer chart
points (x, y) of their sector in lattice units (not the 1/6 units of interior certificates).
"""

from __future__ import annotations

import datetime
import hashlib
from dataclasses import dataclass
from fractions import Fraction
from typing import Annotated, Any, Literal

from flint import acb, arb

from rigsub.kernel.codec import MaxItems, ProofSteps, Range, Reader, Tree, write
from rigsub.kernel.encoding import ExactValue
from rigsub.kernel.errors import SchemaError, brief
from rigsub.kernel.limits import MAX_DEPTH, MAX_PRECISION, MIN_PRECISION, SEPARATION_STEPS
from rigsub.kernel.model import (
    Eigen,
    Regularity,
    Versions,
    affordable_proofs,
    canonical_text,
    canonical_value,
    certificate_json,
    dumps,
)
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import (
    BoundaryCondition,
    BoundaryDerivative,
    BoundaryStep,
    BoundaryType,
    CheckVerdict,
    Lattice,
    PairKind,
    Part,
    Verdict,
)

BOUNDARY_SCHEMA = "rigsub-boundary-certificate"
BOUNDARY_SCHEMA_VERSION = 1
MAX_FACES = 1000
"""The largest k a boundary certificate holds (S has 3k + 3 or 6k + 3 points and a tension makes it dense)."""
CENTRE_LABEL = (-1, 0, 0)
"""The label of the boundary vertex."""

Label = tuple[int, int, int]
"""(s, x, y) of R_k, or CENTRE_LABEL."""
Point = tuple[int, int]
"""An integer chart point of one sector (lattice units)."""
Count = Annotated[int, Range(0, None)]
Path = Annotated[tuple[Annotated[int, Range(0, 3)], ...], MaxItems(MAX_DEPTH)]
"""Split indices of de Casteljau subdivision into four (rigsub.analysis.signs.subcell), from the whole piece."""


# -- the definition -----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BoundaryDefinition:
    """The exact rules at one boundary vertex: what the checker rebuilds S from (BGZ Fig. 2, Fig. 5, (5.2)).

    ``scheme`` names the rule family; ``weights`` its free weights exactly (Loop: alpha, beta, gamma, delta;
    Catmull-Clark: alpha, beta, gamma, delta1, delta2, eta1, eta2), ``derived`` the weights affine invariance fixes
    (Catmull-Clark: eps1 = 1 - gamma - 2 delta1 - 2 delta2, eps2 = 1 - eta1 - 2 eta2; Loop: none); every other
    weight is the regular rule (Loop or Catmull-Clark inside, the cubic B-spline along the boundary). ``theta`` is
    the corner angle / pi (None at a smooth boundary vertex), ``tension`` s of (5.2) (0: none), ``radius`` the
    neighbourhood N_radius on which S is built, ``claim`` the boundary the rule is meant to produce.
    """

    name: str
    scheme: Literal["loop-boundary", "loop-corner", "catmull-clark-boundary", "catmull-clark-corner"]
    lattice: Lattice
    faces: Annotated[int, Range(1, MAX_FACES)]
    theta: Fraction | None
    weights: Annotated[dict[str, ExactValue], MaxItems(7)]
    derived: Annotated[dict[str, ExactValue], MaxItems(2)]
    tension: Fraction
    radius: Literal[2]
    claim: BoundaryType

    def sha256(self) -> str:
        """The SHA-256 of the definition's canonical JSON."""
        return hashlib.sha256(dumps(write(self)).encode()).hexdigest()


@dataclass(frozen=True)
class BoundarySchemeRecord:
    """The scheme as the user named it (name, canonical parameters) and its exact definition with its hash."""

    name: str
    params: dict[str, str]
    definition: BoundaryDefinition
    sha256: str


# -- the claims -----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BoundaryClaim:
    """The verdict, the reason, the boundary type found (``outcome``, None where the analysis stopped before
    Thm 4.3), the verdict of each step that ran (keys: BoundaryStep) and, for a refutation, the step whose
    witness refutes (its section of the certificate holds the witness)."""

    verdict: Verdict
    reason: str
    outcome: BoundaryType | None
    checks: Annotated[dict[str, CheckVerdict], MaxItems(len(BoundaryStep))]
    refuted_by: BoundaryStep | None


# -- the spectrum (BGZ §4.1, Thm 4.2) ---------------------------------------------------------------------------


@dataclass(frozen=True)
class PartSpectrum:
    """Every distinct eigenvalue of one reflection part (its exact algebraic multiplicity in the part)."""

    part: Part
    size: Count
    eigenvalues: tuple[Eigen, ...]


@dataclass(frozen=True)
class PairMember:
    """lambda_a or lambda_c: its part, an enclosure (real), and its exact value when it lies in Q(zeta_N)."""

    part: Part
    value: arb
    exact: ExactValue | None


@dataclass(frozen=True)
class DominantPair:
    """BGZ Thm 4.2: lambda_a >= lambda_c > 0, each simple in its part, in different parts; ``kind`` DISTINCT
    (lambda_a > lambda_c) or EQUAL (exactly equal); ``bound`` encloses the largest modulus of every eigenvalue other
    than 1, lambda_a, lambda_c, and lies strictly below lambda_c."""

    kind: PairKind
    a: PairMember
    c: PairMember
    bound: arb


@dataclass(frozen=True)
class PartWitness:
    """An eigenvalue of one part that shows a spectral hypothesis fails; ``defective``: it has a Jordan block in
    its part (None: not examined)."""

    part: Part
    value: acb
    exact: ExactValue | None
    multiplicity: Annotated[int, Range(1, None)]
    defective: bool | None


@dataclass(frozen=True)
class BoundaryRefutation:
    """The spectral hypothesis that fails (refuted) or could not be decided (inconclusive), and its eigenvalues."""

    condition: BoundaryCondition
    witnesses: Annotated[tuple[PartWitness, ...], MaxItems(8)]


@dataclass(frozen=True)
class BoundarySpectrum:
    """Both reflection parts' spectra (symmetric first), the spectral verdict and the dominant pair."""

    verdict: Verdict
    reason: str
    parts: tuple[PartSpectrum, PartSpectrum]
    pair: DominantPair | None
    refutation: BoundaryRefutation | None


# -- the exact boundary structure (BGZ §5: the boundary curve scheme) -------------------------------------------


@dataclass(frozen=True)
class BoundaryData:
    """Exact facts on B = the centre and spokes 0 and k: ``boundary_invariant`` (rows of B depend on B only),
    ``half_line_invariant`` (likewise for the centre and spoke 0), ``zero`` (f_a, f_c vanish on the whole boundary:
    lambda is not an eigenvalue of the part of S_BB holding its boundary data), ``rank_one`` (lambda simple in the
    boundary curve scheme: the boundary data on spoke 0 of every eigenvector of lambda are one vector's multiples)."""

    boundary_invariant: bool
    half_line_invariant: bool
    zero: tuple[bool, bool]
    rank_one: bool


# -- the characteristic map (BGZ Def. 4.1, §4.2) -----------------------------------------------------------------


@dataclass(frozen=True)
class BoundaryEigenvector:
    """The eigenvector of lambda_a or lambda_c on N_5 (extended outwards by its own rows), the entry at
    ``normalised`` fixed to 1; exact zeros where the boundary data vanish."""

    part: Part
    normalised: Label
    labels: tuple[Label, ...]
    entries: tuple[arb, ...]


@dataclass(frozen=True)
class BoundaryPatch:
    """One Bézier piece of Phi = (f_a, f_c) over a ring cell of sector ``sector`` (only sectors 0..k/2 are recorded:
    Phi(rho t) = D Phi(t)); triangles: degree 4 in rigsub.exact.bernstein.tri_indices order; squares: bicubic, row
    i = index along the chart's x. ``boundary``: the cell lies on spoke 0."""

    sector: Count
    cell: Annotated[tuple[Point, ...], MaxItems(4)]
    boundary: bool
    f_a: Annotated[tuple[arb, ...], MaxItems(16)]
    f_c: Annotated[tuple[arb, ...], MaxItems(16)]


@dataclass(frozen=True)
class CurveWitness:
    """A boundary edge of the ring (index into the boundary patches, in order) and a parameter where the outward
    derivative provably has the other sign."""

    edge: Count
    parameter: Fraction
    value: arb


@dataclass(frozen=True)
class ComponentBoundary:
    """The outward derivative of f_a or f_c along spoke 0 on the ring (BGZ Thm 4.3): ZERO (exactly: boundary data
    vanish), POSITIVE / NEGATIVE (halving trees on the ring's boundary edges), CHANGES (witness), UNDECIDED."""

    derivative: BoundaryDerivative
    trees: Annotated[tuple[Tree, ...], MaxItems(8)]
    witness: CurveWitness | None


@dataclass(frozen=True)
class Tangents:
    """BGZ Thm 4.3 and Thm 4.4 (3): the outward tangent u_1 of spoke 0's image (``signs``: its component signs;
    ``ball``: (d f_a, d f_c) at the ring's inner boundary point for a corner with lambda_a = lambda_c), u_2 = D u_1,
    the boundary type (smooth: u_2 = -u_1; convex / concave: sign(J) det(u_1, u_2) > 0 / < 0) or FALSE for a cusp."""

    truth: Truth
    outcome: BoundaryType | None
    reason: str
    components: tuple[ComponentBoundary, ComponentBoundary]
    signs: tuple[Annotated[int, Range(-1, 1)], Annotated[int, Range(-1, 1)]]
    ball: tuple[arb, arb] | None


@dataclass(frozen=True)
class Separation:
    """T^-m y0 is separated from the control points of piece ``patch`` (mirrored by rho when ``mirror``) or of its
    sub-piece at ``path`` by the line with normal ``normal``: <n, b> < <n, T^-m y0>."""

    exponent: int
    patch: Count
    mirror: bool
    path: Path
    normal: tuple[Fraction, Fraction]


@dataclass(frozen=True)
class Injectivity:
    """BGZ Thm 4.4: (1) ``nonvanishing`` trees per patch (a leaf: one of f_a, f_c has a strict sign there) and
    ``r0_squared`` below f_a^2 + f_c^2 on the ring; (2) is ``regularity``; (3) is ``tangents``; (4) the point
    ``point`` = y0 outside the image: its orbit exponents in the annulus ``radii`` = (r0, R0) holding Phi(Omega),
    each separated from every piece (each separation counts SEPARATION_STEPS proof steps against the certificate's
    budget, kernel.limits.MAX_PROOF_STEPS)."""

    preimage: Truth
    nonvanishing: tuple[Tree, ...]
    r0_squared: arb | None
    image: Truth
    point: tuple[Fraction, Fraction] | None
    orbit: Annotated[tuple[int, ...], MaxItems(256)]
    radii: tuple[arb, arb] | None
    separations: Annotated[tuple[Separation, ...], ProofSteps(SEPARATION_STEPS)]


@dataclass(frozen=True)
class BoundaryMap:
    """The dominant characteristic map (BGZ Def. 4.1) on the ring Omega = {2 <= |t| <= 4} (|t| = x + y on
    triangles, max(x, y) on squares) and the proofs about it (those that ran)."""

    eigenvectors: tuple[BoundaryEigenvector, BoundaryEigenvector]
    patches: Annotated[tuple[BoundaryPatch, ...], MaxItems(4096)]
    regularity: Regularity | None
    tangents: Tangents | None
    injectivity: Injectivity | None


# -- the certificate --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BoundaryCertificate:
    """One C1 certificate (certified, refuted or inconclusive) for one boundary rule at k faces."""

    schema: Literal["rigsub-boundary-certificate"]
    schema_version: Literal[1]
    versions: Versions
    created: str
    scheme: BoundarySchemeRecord
    faces: Annotated[int, Range(1, MAX_FACES)]
    precision: Annotated[int, Range(MIN_PRECISION, MAX_PRECISION)]
    depth: Annotated[int, Range(0, MAX_DEPTH)]
    claim: BoundaryClaim
    spectrum: BoundarySpectrum
    boundary_data: BoundaryData | None
    characteristic_map: BoundaryMap | None

    def to_json(self) -> dict[str, Any]:
        """The certificate as the JSON value the schema describes (every ball lossless as "M*2^E")."""
        data: dict[str, Any] = write(self)
        return data


def is_boundary_certificate(data: Any) -> bool:
    """Whether parsed JSON names the boundary schema (so a reader dispatches to ``read_boundary_certificate``)."""
    return isinstance(data, dict) and data.get("schema") == BOUNDARY_SCHEMA


def read_boundary_certificate(
    source: str | bytes | dict[str, Any], reader: Reader | None = None
) -> BoundaryCertificate:
    """Parse and validate a boundary certificate (its text, or the parsed JSON), schema name and version first.

    Raises SchemaError naming the field for anything malformed, oversized or of an unknown version.
    """
    data = certificate_json(source)
    if data.get("schema") != BOUNDARY_SCHEMA:
        raise SchemaError(f"not a rigsub boundary certificate (schema {brief(data.get('schema'))!r})")
    version = data.get("schema_version")
    if type(version) is not int or version != BOUNDARY_SCHEMA_VERSION:
        raise SchemaError(f"unsupported boundary schema version {brief(version, 20)} (reads {BOUNDARY_SCHEMA_VERSION})")
    reader = reader or Reader()
    certificate = reader.read(BoundaryCertificate, data)
    _canonical_definition(certificate.scheme.definition, data["scheme"]["definition"])
    affordable_proofs(reader, certificate.precision)
    try:
        datetime.datetime.fromisoformat(certificate.created)
    except ValueError:
        raise SchemaError(f"created must be an ISO 8601 date and time, got {certificate.created[:40]!r}") from None
    if certificate.faces != certificate.scheme.definition.faces:
        raise SchemaError("faces differs from scheme.definition.faces")
    return certificate


def _canonical_definition(definition: BoundaryDefinition, data: Any) -> None:
    """A boundary definition has exactly one encoding (one SHA-256 per scheme): its text is what the writer writes
    and its weights are exact values in normal form (rigsub.kernel.model.canonical_value); SchemaError otherwise."""
    where = "scheme.definition"
    canonical_text(definition, data, where)
    for group in ("weights", "derived"):
        for name, value in getattr(definition, group).items():
            canonical_value(value, f"{where}.{group}.{name}")


__all__ = [
    "BOUNDARY_SCHEMA",
    "BOUNDARY_SCHEMA_VERSION",
    "CENTRE_LABEL",
    "MAX_FACES",
    "BoundaryCertificate",
    "BoundaryClaim",
    "BoundaryData",
    "BoundaryDefinition",
    "BoundaryEigenvector",
    "BoundaryMap",
    "BoundaryPatch",
    "BoundaryRefutation",
    "BoundarySchemeRecord",
    "BoundarySpectrum",
    "ComponentBoundary",
    "CurveWitness",
    "DominantPair",
    "Injectivity",
    "PairMember",
    "PartSpectrum",
    "PartWitness",
    "Separation",
    "Tangents",
    "dumps",
    "is_boundary_certificate",
    "read_boundary_certificate",
]
