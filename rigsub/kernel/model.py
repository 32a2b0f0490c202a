"""The certificate model (schema version 3): every claim of a C1 proof and the data that proves it.

The producer builds these objects and writes them (``to_json``); the checker reads them (``read_certificate``)
and re-derives every claim. A recorded number is a hint or a claim, never a premise: enclosures are claims
that the checker accepts only when its own enclosure lies inside the recorded one; verdicts, classes, blocks
and methods are claims compared with what the checker derives; trees and indices are hints that can only
make a check fail, never make a false claim pass.

Coordinates are integers in units of 1/COORDINATE_UNIT of a lattice step (chart coordinates of sector 0).
"""

from __future__ import annotations

import datetime
import hashlib
import json
import typing
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Annotated, Any, Literal

from flint import acb, arb, fmpq, fmpz

from rigsub.kernel.codec import MaxItems, ProofSteps, Range, Reader, Tree, json_name, omitted_when_empty, write
from rigsub.kernel.encoding import ExactValue
from rigsub.kernel.errors import SchemaError, brief
from rigsub.kernel.limits import (
    CONE_NODE_STEPS,
    MAX_CIRCULANTS,
    MAX_COSINES,
    MAX_DEPTH,
    MAX_FILE_BYTES,
    MAX_PRECISION,
    MAX_PROOF_STEPS,
    MAX_VALENCE,
    MAX_WITNESSES,
    MIN_PRECISION,
    STEP_PRECISION,
    WINDING_PIECE_STEPS,
    step_cost,
)
from rigsub.kernel.truth import Truth
from rigsub.kernel.vocabulary import (
    Centre,
    CheckVerdict,
    ConeCondition,
    Curvature,
    Lattice,
    Method,
    PolarArtifact,
    Shapes,
    SpectralCondition,
    Subdominance,
    Symmetry,
    Template,
    Verdict,
)

SCHEMA = "rigsub-certificate"
SCHEMA_VERSION = 3
COORDINATE_UNIT = 6
"""Chart coordinates in certificates are integers in units of 1/6 of a lattice step."""

Point = tuple[int, int]
"""A chart point of sector 0 (units of 1/COORDINATE_UNIT)."""
Centred = Point | Literal["centre"]
"""A chart point of sector 0, or the extraordinary vertex."""
Sector = Annotated[int, Range(0, MAX_VALENCE - 1)]
Count = Annotated[int, Range(0, None)]


# -- the scheme ---------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RowEntry:
    """One weight of a stated row: at the centre, at (k, x, y) for every sector k (``sector`` null), or at one
    sector k."""

    at: Centred
    sector: Sector | None
    weight: ExactValue


@dataclass(frozen=True)
class Circulant:
    """Weights w_m at the point (m, *at) of every sector m in frequency form (an n-gon rule):
    ``w_m = fixed [m = 0] + (1/n) (cosines[0] + sum_{k >= 1} cosines[k] 2 cos(2 pi k m / n))``, with rationals that
    do not depend on n; their Fourier transform is
    ``fixed + cosines[0] [j = 0] + sum_k cosines[k] ([j = k] + [j = -k]) mod n``.
    """

    at: Point
    fixed: fmpq
    cosines: Annotated[tuple[fmpq, ...], MaxItems(MAX_COSINES)]


@dataclass(frozen=True)
class StatedRow:
    """The row of S of one new point near the extraordinary element (sector 0 or the centre), given exactly:
    it replaces the operator's regular rule there (the extraordinary rules of the scheme). ``circulant`` adds weights
    in frequency form at points the listed ``row`` does not name (absent from the JSON when empty)."""

    point: Centred
    row: tuple[RowEntry, ...]
    circulant: Annotated[tuple[Circulant, ...], MaxItems(MAX_CIRCULANTS)] = field(
        default=(), metadata=omitted_when_empty()
    )


@dataclass(frozen=True)
class Tuning:
    """umlauf2005 Procedure 6.4 in block ``block`` (and its conjugate): every root x of ``target`` (monic,
    coefficients low to high) becomes image(x), every eigenvector kept."""

    block: int
    target: tuple[ExactValue, ...]
    image: tuple[ExactValue, ...]


@dataclass(frozen=True)
class Patches:
    """The polynomial pieces of the regular part and the cells of one segment of the ring (umlauf2000 §2)."""

    template: Template
    degree: Annotated[tuple[int, ...], MaxItems(2)]
    """(d,) for the total degree on triangles, (du, dv) on squares."""
    ring_cells: Annotated[tuple[tuple[Point, ...], ...], MaxItems(64)]
    unit: Literal[6]


@dataclass(frozen=True)
class Definition:
    """The exact rule set at one valence: what the checker rebuilds S from.

    ``operator`` names a refinement operator (rigsub.check.operators) with its ``regular`` stencils;
    ``extraordinary`` states the rows of the new points whose rules are not the regular ones; ``keeps`` names the
    rules a tuned definition keeps the eigenvectors of.
    """

    name: str
    lattice: Lattice
    centre: Centre
    valence: Annotated[int, Range(3, MAX_VALENCE)]
    radius: Fraction
    operator: str
    regular: dict[str, dict[str, ExactValue]]
    extraordinary: tuple[StatedRow, ...]
    tuning: Annotated[tuple[Tuning, ...], MaxItems(64)]
    patches: Patches | None
    keeps: Definition | None
    """Rules (same operator, stencils, radius, valence, pieces) whose dominant and subdominant eigenvectors these
    rules claim to keep (umlauf2005 Procedure 6.4): when the checker proves it (eigenvector.kept), the
    characteristic map is proved on them. A kept definition keeps nothing itself."""

    def sha256(self) -> str:
        """The SHA-256 of the definition's canonical JSON."""
        return hashlib.sha256(dumps(write(self)).encode()).hexdigest()


@dataclass(frozen=True)
class SchemeRecord:
    name: str
    params: dict[str, str]
    definition: Definition
    sha256: str


@dataclass(frozen=True)
class Versions:
    rigsub: str
    python_flint: str = field(metadata=json_name("python-flint"))
    flint: str


# -- the claims -------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class CheckClaim:
    """The verdict of one part of the proof, the methods that decided it, and why."""

    verdict: CheckVerdict
    methods: Annotated[tuple[Method, ...], MaxItems(8)]
    reason: str


@dataclass(frozen=True)
class Checks:
    spectrum: CheckClaim
    regularity: CheckClaim
    injectivity: CheckClaim


@dataclass(frozen=True)
class Claim:
    """The verdict, the reason, each part's verdict, and each injectivity route's verdict (cor-4.3, winding,
    cones: those that ran)."""

    verdict: Verdict
    reason: str
    checks: Checks
    routes: dict[str, CheckVerdict]


# -- the spectrum -----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Eigen:
    """A distinct eigenvalue of a block: an enclosure, its exact algebraic multiplicity in the block, and its
    exact value when it lies in a cyclotomic field."""

    value: acb
    multiplicity: Annotated[int, Range(1, None)]
    exact: ExactValue | None


@dataclass(frozen=True)
class BlockSpectrum:
    block: Count
    eigenvalues: tuple[Eigen, ...]


@dataclass(frozen=True)
class Witness:
    """An eigenvalue of block ``block`` that shows a spectral condition fails."""

    block: Count
    value: acb
    exact: ExactValue | None


@dataclass(frozen=True)
class Refutation:
    """The spectral condition that fails and the eigenvalues that show it."""

    condition: SpectralCondition
    witnesses: Annotated[tuple[Witness, ...], MaxItems(MAX_WITNESSES)]


@dataclass(frozen=True)
class Spectrum:
    """Every distinct eigenvalue of every block of the symmetry, and the spectral claims."""

    symmetry: Symmetry
    verdict: Verdict
    blocks: tuple[BlockSpectrum, ...]
    lambda_: arb | None = field(metadata=json_name("lambda"))
    lambda_blocks: tuple[Count, ...] = ()
    mu: arb | None = None
    mu_blocks: tuple[Count, ...] = ()
    curvature: Curvature = Curvature.UNDECIDED
    p_star: arb | Literal["inf"] | None = None
    subdominance: Subdominance | None = None
    mu_defective: bool | None = None
    refutation: Refutation | None = None


# -- the characteristic map -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Eigenvector:
    """The subdominant eigenvector of block ``block``, with entry ``index`` fixed to 1, over sector 0's points;
    ``kept``: it is exactly the eigenvector of lambda of the rules ``scheme.definition.keeps`` (their block 1 equals
    this one on lambda's eigenspace), so the characteristic map is theirs and is proved on their rows."""

    block: Count
    index: Count
    labels: tuple[Point, ...]
    entries: tuple[acb, ...]
    kept: bool


@dataclass(frozen=True)
class BezierPatch:
    cell: tuple[Point, ...]
    bezier: tuple[acb, ...]


@dataclass(frozen=True)
class SignWitness:
    """A corner of a recorded sub-cell (reached by ``path`` of split indices) where the Jacobian has a proved sign."""

    patch: Count
    path: Annotated[tuple[Annotated[int, Range(0, 3)], ...], MaxItems(MAX_DEPTH)]
    corner: Annotated[int, Range(0, 3)]
    point: tuple[Fraction, Fraction]
    value: arb


@dataclass(frozen=True)
class Regularity:
    """The Jacobian's sign proof: one tree per patch (a refuting search may stop early) and, when refuted, the two
    points of opposite sign."""

    sign: Annotated[int, Range(-1, 1)]
    truth: Truth
    trees: tuple[Tree, ...]
    witnesses: Annotated[tuple[SignWitness, ...], MaxItems(2)]


@dataclass(frozen=True)
class Cor43:
    """umlauf2000 Cor. 4.3: per patch, the sign trees of X_v and Y_v."""

    truth: Truth
    trees: tuple[Annotated[tuple[Tree, ...], MaxItems(2)], ...]


@dataclass(frozen=True)
class WindingPiece:
    """The dyadic interval [start, end] of outer boundary edge ``edge``, a Bézier piece in an open half-plane
    through 0."""

    edge: Count
    start: Fraction
    end: Fraction


@dataclass(frozen=True)
class Winding:
    truth: Truth
    winding: arb | None
    pieces: Annotated[tuple[WindingPiece, ...], ProofSteps(WINDING_PIECE_STEPS)]


@dataclass(frozen=True)
class ExactZero:
    """An exact eigenvector of lambda (exact in Q(zeta_N)) and a cell corner where the Jacobian vanishes exactly."""

    patch: Count
    point: Point
    index: Count
    eigenvalue: ExactValue
    eigenvector: tuple[ExactValue, ...]


@dataclass(frozen=True)
class CharacteristicMap:
    """The normalised segment's Bézier pieces and the proofs about the map (those that ran)."""

    normalisation: acb
    patches: Annotated[tuple[BezierPatch, ...], MaxItems(64)]
    regularity: Regularity | None
    cor_4_3: Cor43 | None
    winding: Winding | None
    exact_zero: ExactZero | None


# -- the cone test ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class MaskEntry:
    index: Point
    weight: fmpq


@dataclass(frozen=True)
class Contraction:
    direction: Point
    mask: tuple[MaskEntry, ...]
    steps: Annotated[int, Range(1, 6)]
    norm: fmpq


@dataclass(frozen=True)
class DifferenceScheme:
    """A ∇_e-difference scheme of the regular mask (umlauf2005 Thm 2.3-2.5): its mask (None if 1 + z^-e does
    not divide), convexity, and the contractions that prove convergence."""

    direction: Point
    mask: tuple[MaskEntry, ...] | None
    convex: bool
    contractions: tuple[Contraction, ...]


@dataclass(frozen=True)
class NetShape:
    corners: tuple[Point, ...]
    bases: tuple[Point, ...]


@dataclass(frozen=True)
class Net:
    direction: Point
    shapes: tuple[NetShape, ...]


@dataclass(frozen=True)
class Differences:
    """The ∇_e-differences of the normalised segment net at the base points, and the cone of their arguments."""

    direction: Point
    bases: tuple[Point, ...]
    values: tuple[acb, ...]
    cone: tuple[arb, arb]


@dataclass(frozen=True)
class Cones:
    """The cone test (umlauf2003 Thm 1): difference schemes, derivative nets, level-0 differences, refinement
    trees; ``condition`` names where it stopped (null when proved)."""

    truth: Truth
    condition: ConeCondition | None
    reason: str
    difference_schemes: Annotated[tuple[DifferenceScheme, ...], MaxItems(4)]
    anchor: Point | None
    normalisation: acb | None
    nets: Annotated[tuple[Net, ...], MaxItems(4)]
    differences: Annotated[tuple[Differences, ...], MaxItems(4)]
    trees: Annotated[tuple[Tree, ...], ProofSteps(CONE_NODE_STEPS)]


# -- the shape --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class MuMultiplicity:
    """The algebraic multiplicity of the eigenvalue mu itself (the positive real subsubdominant one) in block
    ``block`` of 0..n/2."""

    block: Count
    multiplicity: Annotated[int, Range(1, None)]


@dataclass(frozen=True)
class Shape:
    """umlauf2005 §5-6 from the certified spectrum (rigsub.kernel.shapes): Constraint 6.1 (mu = lambda^2, exactly),
    the blocks of mu, Constraint 6.2, the necessary condition for C2 (Thm 5.3, Remark 5.4), the shapes of Thm 5.6,
    and lambda against the regular 1/2 (polar artifacts; ``shrink_ratio`` encloses 2 lambda)."""

    constraint_6_1: bool
    mu_multiplicities: Annotated[tuple[MuMultiplicity, ...], MaxItems(MAX_VALENCE // 2 + 1)]
    mu_others: Annotated[tuple[Count, ...], MaxItems(MAX_VALENCE // 2 + 1)]
    constraint_6_2: bool
    c2_necessary: bool
    shapes: Shapes
    polar_artifact: PolarArtifact
    shrink_ratio: arb


# -- the certificate --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Certificate:
    """One C1 certificate (certified, refuted or inconclusive) for one scheme at one valence."""

    schema: Literal["rigsub-certificate"]
    schema_version: Literal[3]
    versions: Versions
    created: str
    scheme: SchemeRecord
    valence: Annotated[int, Range(3, MAX_VALENCE)]
    precision: Annotated[int, Range(MIN_PRECISION, MAX_PRECISION)]
    depth: Annotated[int, Range(0, MAX_DEPTH)]
    claim: Claim
    spectrum: Spectrum | None
    eigenvector: Eigenvector | None
    characteristic_map: CharacteristicMap | None
    cones: Cones | None
    shape: Shape | None

    def to_json(self) -> dict[str, Any]:
        """The certificate as the JSON value the schema describes (every ball lossless as "M*2^E")."""
        return typing.cast(dict[str, Any], write(self))


def dumps(data: Any) -> str:
    """The canonical JSON text (sorted keys, no spaces) used for files and hashes."""
    return json.dumps(data, sort_keys=True, separators=(",", ":"))


def certificate_json(source: str | bytes | dict[str, Any]) -> dict[str, Any]:
    """A certificate's JSON object, parsed strictly (every certificate schema reads its text through this): at most
    MAX_FILE_BYTES, no NaN or Infinity, no key twice in one object (readers differ on which value counts, so one text
    could state two claims), bounded nesting and integer length. SchemaError otherwise."""
    if isinstance(source, (str, bytes)):
        if len(source) > MAX_FILE_BYTES:
            raise SchemaError(f"a certificate larger than {MAX_FILE_BYTES} bytes")
        try:
            data = json.loads(source, parse_constant=_no_constant, object_pairs_hook=_unique_keys)
        except (json.JSONDecodeError, UnicodeDecodeError) as err:
            raise SchemaError(f"not JSON: {err}") from None
        except SchemaError:  # a repeated key or a constant, already named
            raise
        except ValueError as err:  # an integer beyond Python's digit limit for conversions
            raise SchemaError(f"not JSON that this checker reads: {str(err)[:120]}") from None
        except RecursionError:
            raise SchemaError("not JSON that this checker reads: nested too deeply") from None
    else:
        data = source
    if not isinstance(data, dict):
        raise SchemaError("a certificate is a JSON object")
    return data


def canonical_definition(definition: Definition, data: Any, where: str = "scheme.definition") -> None:
    """A definition has exactly one encoding, so that one scheme has one SHA-256: SchemaError naming the first
    non-canonical part and its canonical form. The text must be what the writer writes for the values read (rationals
    in lowest terms, no spelling variants, empty optional lists omitted), and the values must be in normal form: no
    zero weight, row entries ordered (the centre, then by point and sector), a point's weight shared by all n sectors
    written once (sector null), stated rows ordered (the centre, then by point), a row's circulant parts ordered by
    point and each with a nonzero rational and no trailing zero cosine (but the first), exact values reduced (a rational
    as 'p/q'; otherwise at most phi(N) coefficients, the last nonzero), tuning blocks j in 1..(n-1)/2 (block j and
    n - j are one tuning), and the kept rules likewise."""
    canonical_text(definition, data, where)
    n = definition.valence
    for k, stated in enumerate(definition.extraordinary):
        here = f"{where}.extraordinary[{k}]"
        shared: set[tuple[int, int, int]] = set()  # points listed once for every sector
        per_sector: set[tuple[int, int, int]] = set()  # points listed for single sectors
        seen: set[tuple[int, int, int, int]] = set()
        for i, entry in enumerate(stated.row):
            key = _entry_key(entry)
            point = _point_key(entry.at)
            if point in shared or key in seen or (entry.sector is None and point in per_sector):
                raise SchemaError(f"{here}.row[{i}]: the point {_shown(entry)} is listed twice in the row")
            seen.add(key)
            (shared if entry.sector is None else per_sector).add(point)
        keys = [_entry_key(e) for e in stated.row]
        for i, entry in enumerate(stated.row):
            canonical_value(entry.weight, f"{here}.row[{i}].weight", nonzero=True)
        if keys != sorted(keys):
            raise SchemaError(f"{here}.row: entries are canonical in order: the centre, then by point and sector")
        for at in {e.at for e in stated.row if e.at != "centre" and e.sector is not None}:
            weights = [e.weight for e in stated.row if e.at == at]
            if len(weights) == n and all(w == weights[0] for w in weights):
                raise SchemaError(
                    f"{here}.row: the weight at {list(at)} is the same in all {n} sectors: its canonical form is "
                    "one entry with sector null"
                )
        places = [part.at for part in stated.circulant]
        if places != sorted(places):
            raise SchemaError(f"{here}.circulant: its parts are canonical in order of their points")
        for i, part in enumerate(stated.circulant):
            if len(part.cosines) > 1 and part.cosines[-1] == 0:
                raise SchemaError(
                    f"{here}.circulant[{i}].cosines ends in a zero coefficient: its canonical form has none at the end "
                    "(a single '0' when all are zero)"
                )
            if part.fixed == 0 and all(c == 0 for c in part.cosines):
                raise SchemaError(f"{here}.circulant[{i}] is zero: its canonical form is no part at all")
    points = [_point_key(stated.point) for stated in definition.extraordinary]
    if points != sorted(points):
        raise SchemaError(f"{where}.extraordinary: stated rows are canonical in order: the centre, then by point")
    for name, stencil in definition.regular.items():
        for label, value in stencil.items():
            canonical_value(value, f"{where}.regular.{name}.{label}")
    for k, item in enumerate(definition.tuning):
        if not 1 <= item.block <= (n - 1) // 2:
            raise SchemaError(
                f"{where}.tuning[{k}].block is {item.block}: a block is canonical as j in 1..{(n - 1) // 2} (block j "
                "and n - j are one tuning)"
            )
        for i, value in enumerate((*item.target, *item.image)):
            canonical_value(value, f"{where}.tuning[{k}] coefficient {i}")
    if definition.keeps is not None:
        canonical_definition(definition.keeps, data["keeps"], f"{where}.keeps")


def canonical_text(value: Any, data: Any, where: str) -> None:
    """The JSON ``data`` a value was read from is what the writer writes for it (rationals in lowest terms, no
    spelling variants, empty optional lists omitted): SchemaError naming the first difference and its canonical form."""
    written = write(value)
    if written != data:
        path, got, canonical = _first_difference(data, written, where)
        raise SchemaError(
            f"{path} is not canonical: got {brief(got, 60)}, its canonical form is {brief(canonical, 60)}"
        )


def canonical_value(value: ExactValue, where: str, nonzero: bool = False) -> None:
    """An exact value in normal form (a rational as 'p/q'; otherwise at most phi(N) coefficients, the last nonzero):
    SchemaError otherwise; ``nonzero``: a weight, which is omitted when zero."""
    coeffs = value.coeffs
    if nonzero and all(c == 0 for c in coeffs):
        raise SchemaError(f"{where} is zero: the canonical row omits a zero weight")
    if value.order == 1 or len(coeffs) <= 1:
        return
    if coeffs[-1] == 0:
        raise SchemaError(f"{where}.coeffs ends in a zero coefficient: its canonical form has none at the end")
    if len(coeffs) > int(fmpz(value.order).euler_phi()):
        raise SchemaError(
            f"{where}.coeffs: {len(coeffs)} coefficients in Q(zeta_{value.order}), whose degree is "
            f"{int(fmpz(value.order).euler_phi())}: its canonical form is reduced modulo the cyclotomic polynomial"
        )


def _shown(entry: RowEntry) -> str:
    at = "centre" if entry.at == "centre" else str(list(entry.at))
    return at if entry.sector is None else f"{at} of sector {entry.sector}"


def _point_key(point: Centred) -> tuple[int, int, int]:
    return (0, 0, 0) if point == "centre" else (1, *point)


def _entry_key(entry: RowEntry) -> tuple[int, int, int, int]:
    return (*_point_key(entry.at), -1 if entry.sector is None else entry.sector)


def _first_difference(data: Any, written: Any, where: str) -> tuple[str, Any, Any]:
    """The first path where the JSON read differs from the JSON written, with both values there."""
    if isinstance(data, dict) and isinstance(written, dict):
        for key in sorted(set(data) | set(written)):
            if data.get(key, _ABSENT) != written.get(key, _ABSENT):
                return _first_difference(data.get(key, _ABSENT), written.get(key, _ABSENT), f"{where}.{key}")
    if isinstance(data, list) and isinstance(written, list) and len(data) == len(written):
        for i, (a, b) in enumerate(zip(data, written, strict=True)):
            if a != b:
                return _first_difference(a, b, f"{where}[{i}]")
    return where, data, written


_ABSENT = "(absent)"


def affordable_proofs(reader: Reader, precision: int) -> None:
    """The proof steps a reading counted, each re-proved at ``precision`` bits, are within MAX_PROOF_STEPS
    (kernel.limits.step_cost); SchemaError otherwise. The producer records no more (rigsub.analysis.budget)."""
    factor = step_cost(precision)
    if reader.proof_steps * factor > MAX_PROOF_STEPS:
        raise SchemaError(
            f"the certificate's proofs (tree nodes and winding pieces) hold {reader.proof_steps} proof steps, each "
            f"re-proved at {precision} bits ({factor} times the cost at {STEP_PRECISION} bits): more than "
            f"{MAX_PROOF_STEPS} proof steps"
        )


def read_certificate(source: str | bytes | dict[str, Any], reader: Reader | None = None) -> Certificate:
    """Parse and validate a certificate (its text, or the parsed JSON), checking schema name and version first;
    ``reader`` (a fresh one by default) keeps what the reading saw (tree nodes, the fields of the exact values).

    Raises SchemaError naming the field for anything malformed, oversized or of an unknown version.
    """
    data = certificate_json(source)
    if data.get("schema") != SCHEMA:
        raise SchemaError(f"not a rigsub certificate (schema {brief(data.get('schema'))!r})")
    version = data.get("schema_version")
    if type(version) is not int:
        raise SchemaError(f"schema_version must be the integer {SCHEMA_VERSION}, got {brief(version, 20)}")
    if version != SCHEMA_VERSION:
        raise SchemaError(f"unsupported schema version {version} (this checker reads version {SCHEMA_VERSION})")
    reader = reader or Reader()
    certificate = reader.read(Certificate, data)
    canonical_definition(certificate.scheme.definition, data["scheme"]["definition"])
    affordable_proofs(reader, certificate.precision)
    try:
        datetime.datetime.fromisoformat(certificate.created)
    except ValueError:
        raise SchemaError(f"created must be an ISO 8601 date and time, got {certificate.created[:40]!r}") from None
    return certificate


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """A JSON object whose keys are all distinct: a repeated key would let one text state two values (readers differ
    on which one counts), so it is refused."""
    data: dict[str, Any] = {}
    for key, value in pairs:
        if key in data:
            raise SchemaError(
                f"not JSON that this checker reads: the key {brief(key, 40)!r} appears twice in one object"
            )
        data[key] = value
    return data


def _no_constant(name: str) -> None:
    raise SchemaError(f"not JSON: {name} is not a number a certificate may hold")


__all__ = [
    "COORDINATE_UNIT",
    "SCHEMA",
    "SCHEMA_VERSION",
    "BezierPatch",
    "BlockSpectrum",
    "Certificate",
    "CharacteristicMap",
    "CheckClaim",
    "Checks",
    "Circulant",
    "Claim",
    "Cones",
    "Contraction",
    "Cor43",
    "Definition",
    "DifferenceScheme",
    "Differences",
    "Eigen",
    "Eigenvector",
    "ExactValue",
    "ExactZero",
    "MaskEntry",
    "MuMultiplicity",
    "Net",
    "NetShape",
    "Patches",
    "Refutation",
    "Regularity",
    "RowEntry",
    "SchemeRecord",
    "Shape",
    "SignWitness",
    "Spectrum",
    "StatedRow",
    "Tuning",
    "Versions",
    "Winding",
    "WindingPiece",
    "Witness",
    "affordable_proofs",
    "canonical_definition",
    "canonical_text",
    "canonical_value",
    "certificate_json",
    "dumps",
    "read_certificate",
]
