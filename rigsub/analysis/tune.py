"""Tuning as a design tool (umlauf2005 Procedure 6.4): replace eigenvalues of the Fourier blocks of S, keep the
dominant and subdominant eigenvectors, and write the tuned rules as a scheme file with exact weights.

Goals (lambda = the subdominant eigenvalue, kept; L = lambda^2):

* ``flat`` (Prautzsch-Umlauf): every eigenvalue other than 1 and lambda of modulus >= L is lowered below L;
* ``bounded`` (Constraint 6.1, mu = L): every eigenvalue of modulus > L (or of modulus L but not L) becomes L, or is
  lowered when it cannot (a simple one, L outside Q(zeta_n)); with no L left, the largest eigenvalue of block 0 is
  raised to L;
* ``shape`` (Constraints 6.1 and 6.2): L with the multiplicities of the quadratic modes 0, 2, n-2
  (rigsub.kernel.shapes: once in blocks 0 and 2, twice in block 2 at n = 4), every other eigenvalue below L --
  impossible at n = 3, where Constraint 6.2 cannot hold;
* explicit ``BLOCK:OLD=NEW`` replacements (OLD an exact eigenvalue, or ~DECIMAL naming the one nearest; NEW an exact
  expression, or lambda^2).

A replacement acts on the generalised eigenspace of a set of roots (rigsub.subdivision.replacement): to one value of
Q(zeta_n) with every eigenvector kept (Procedure 6.4 proper), or, where L lies outside Q(zeta_n) (Catmull-Clark) or
the roots of one factor must part, to the roots of a new real polynomial on the same invariant subspace (every
eigenvector outside it kept). Lowered eigenvalues become the simplest rationals below L/2 that are no eigenvalue of
their block. The tuned rules are then read back as a scheme file (every load-time check), and the tuned spectrum is
certified again: lambda must be unchanged and subdominant, its eigenvector exactly the base's (rigsub.analysis.kept),
and the goal must hold (rigsub.analysis.shape); otherwise the tuning is refused with the reason.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from flint import acb, arb, fmpq

from rigsub.analysis.blocks import BlockSpectra
from rigsub.analysis.exactness import modulus_equals
from rigsub.analysis.kept import keeps_eigenvector
from rigsub.analysis.shape import ShapeResult, analyse_shape
from rigsub.analysis.spectrum import CERTIFIED, SpectrumResult, analyse_matrix, describe, show
from rigsub.exact.algebraic import AlgebraicNumber
from rigsub.exact.cyclotomic import Cyclo, Exact, exact_ball, exact_is_zero, simplify
from rigsub.exact.eigen import Eigenvalue, has_jordan_block
from rigsub.exact.linalg import ExactMatrix
from rigsub.exact.polynomial import FieldPoly
from rigsub.kernel.balls import DEFAULT_PRECISION, MAX_PRECISION, ball_to_json, complex_to_json, precision
from rigsub.kernel.errors import RigsubError, SchemeError, Undecided
from rigsub.kernel.limits import MAX_TUNED_VALENCE
from rigsub.kernel.shapes import quadratic_blocks
from rigsub.schemes.base import Scheme
from rigsub.schemes.expressions import ExpressionError, parse_expression
from rigsub.schemes.file import NAME, FileScheme, load_scheme, point_text
from rigsub.schemes.writing import rules_file
from rigsub.subdivision.lattice import CENTER, Label
from rigsub.subdivision.matrix import SubdivisionMatrix, build_subdivision_matrix
from rigsub.subdivision.replacement import (
    BlockReflection,
    keep_eigenvectors,
    projector,
    rebuilt,
    replace_on_subspace,
)
from rigsub.subdivision.rules import Row, Rules, stated
from rigsub.subdivision.symmetry.rotation import RotationSymmetry, representative_block

GOALS = ("flat", "bounded", "shape")
LAMBDA_SQUARED = ("lambda^2", "lambda**2")
Z = FieldPoly([fmpq(0), fmpq(1)])
_SETTING = re.compile(r"\s*([0-9]{1,6})\s*:(.+?)=(.+)")


@dataclass(frozen=True)
class Setting:
    """One explicit replacement BLOCK:OLD=NEW."""

    block: int
    old: str
    new: str


def parse_setting(text: str) -> Setting:
    """'2:1/8=1/16' -> Setting(2, '1/8', '1/16'); RigsubError naming what is accepted.

    >>> parse_setting("2: ~0.3401 = lambda^2")
    Setting(block=2, old='~0.3401', new='lambda^2')
    """
    match = _SETTING.fullmatch(text)
    if match is None:
        raise RigsubError(
            f"--set '{text[:40]}' is not a replacement (accepted: BLOCK:OLD=NEW, e.g. 2:1/8=1/16, 2:~0.3401=lambda^2; "
            "OLD an exact eigenvalue or ~DECIMAL, NEW an exact expression or lambda^2)"
        )
    return Setting(int(match.group(1)), match.group(2).strip(), match.group(3).strip())


# ---------------------------------------------------------------------------------------------------- the result


@dataclass(frozen=True)
class BlockChange:
    """One analysed block's eigenvalues (ball, multiplicity) before and after, and what was replaced."""

    block: int
    before: tuple[tuple[acb, int], ...]
    after: tuple[tuple[acb, int], ...]
    replaced: tuple[str, ...]


@dataclass(frozen=True)
class StencilChange:
    """One changed row of S (a new point of sector 0, or the centre): nonzero weights before and after, how many
    are negative, and the smallest weight."""

    point: Label
    before: int
    after: int
    negative: int
    smallest: arb


@dataclass(frozen=True)
class TuneResult:
    """The tuned rules of one scheme at one valence: the scheme file, what changed, and the tuned file's shape."""

    base: str
    valence: int
    goal: str
    settings: tuple[Setting, ...]
    text: str
    scheme: FileScheme
    blocks: tuple[BlockChange, ...]
    stencils: tuple[StencilChange, ...]
    shape: ShapeResult = field(repr=False)
    precision: int = DEFAULT_PRECISION

    def to_json(self) -> dict[str, Any]:
        """The JSON object of ``rigsub tune --json`` without the file: the base, valence, goal and settings, the
        tuned scheme's name, each changed block's eigenvalues before and after (complex balls), each changed stencil,
        and the tuned rules' shape (ShapeResult.to_json); balls as {"mid", "rad"} at the result's precision."""
        with precision(self.precision):
            return {
                "scheme": self.base,
                "valence": self.valence,
                "goal": self.goal,
                "settings": [f"{s.block}:{s.old}={s.new}" for s in self.settings],
                "name": self.scheme.name,
                "blocks": [
                    {
                        "block": b.block,
                        "replaced": list(b.replaced),
                        "before": [{**complex_to_json(v), "multiplicity": m} for v, m in b.before],
                        "after": [{**complex_to_json(v), "multiplicity": m} for v, m in b.after],
                    }
                    for b in self.blocks
                ],
                "stencils": [
                    {
                        "point": point_text(s.point),
                        "before": s.before,
                        "after": s.after,
                        "negative": s.negative,
                        "smallest": ball_to_json(s.smallest),
                    }
                    for s in self.stencils
                ],
                "shape": self.shape.to_json(),
            }


# ---------------------------------------------------------------------------------------------------- planning


@dataclass
class _Group:
    """The eigenvalues of one block that are the roots of one square-free factor, each of the same multiplicity."""

    block: int
    factor: FieldPoly
    roots: list[Eigenvalue]
    multiplicity: int
    locked: str | None = None

    @property
    def slots(self) -> int:
        return self.factor.degree * self.multiplicity

    def largest(self) -> arb:
        return max((abs(r.ball) for r in self.roots), key=lambda m: m.mid())

    def words(self) -> str:
        shown = ", ".join(describe(r) for r in self.roots)
        return shown + (f" (x{self.multiplicity})" if self.multiplicity > 1 else "")


@dataclass
class _Change:
    """Replace groups of one block: a single group's roots all by ``constant`` (eigenvectors kept), or the
    characteristic polynomial on the groups' eigenspace by the product of ``new``."""

    groups: list[_Group]
    constant: Exact | None = None
    new: list[FieldPoly] = field(default_factory=list)
    words: str = ""


class _Planner:
    """The replacements a goal needs, block by block (the module docstring)."""

    def __init__(self, spectrum: SpectrumResult, spectra: BlockSpectra, matrix: SubdivisionMatrix) -> None:
        self.n = spectrum.valence
        lam = spectrum.lambda_eigenvalue
        assert lam is not None
        self.lam = lam
        self.square = lam.exact().squared()
        self.degree = self.square.poly.degree
        """How many eigenvalues one copy of L takes: 1 in Q(zeta_n), else its minimal polynomial's degree."""
        self.spectra = spectra
        self.matrix = matrix
        self.groups = {j: _groups(j, evs, lam) for j, evs in spectra.spectra.items()}
        self.changes: dict[int, list[_Change]] = {j: [] for j in spectra.spectra}
        self.used: dict[int, list[acb]] = {j: [ev.ball for ev in evs] for j, evs in spectra.spectra.items()}
        self.created = 0
        """Copies of L the changes create."""
        self._parities: dict[int, int] = {}

    # -- what a group is ------------------------------------------------------------------------------------------
    def relation(self, root: Eigenvalue) -> str:
        """'below', 'at' (exactly L), 'tie' (modulus L, not L) or 'above'."""
        modulus, target = abs(root.ball), self.square.ball.real
        if modulus < target:
            return "below"
        if modulus > target:
            return "above"
        equal = modulus_equals(root.exact(), self.square)
        if equal is None:
            raise Undecided("an eigenvalue is not separated from lambda^2")
        if not equal:
            raise Undecided("an eigenvalue's modulus is not separated from lambda^2")
        return "at" if root.exact().equals(self.square) else "tie"

    def count_at(self, group: _Group) -> int:
        return group.multiplicity * sum(self.relation(r) == "at" for r in group.roots)

    def offending(self, group: _Group, flat: bool) -> bool:
        bad = {"above", "tie", "at"} if flat else {"above", "tie"}
        return any(self.relation(r) in bad for r in group.roots)

    def defective(self, group: _Group) -> bool:
        """Whether the group's eigenvalues carry a Jordan block (undecided counts as defective)."""
        if group.multiplicity == 1:
            return False
        flag = has_jordan_block(self.spectra.exact_block(group.block), group.roots[0].exact(), group.multiplicity)
        return flag is not False

    def parity(self, group: _Group) -> int:
        """In the real blocks 0 and n/2: +1 (-1) when the group's eigenspace is fixed (negated) by the reflection, 0
        when mixed; elsewhere 1 (any basis can be made reflection-compatible)."""
        reflection = BlockReflection(self.matrix, group.block)
        if not reflection.real:
            return 1
        key = id(group)
        if key not in self._parities:
            e = projector(self.spectra.exact_block(group.block), [group.factor]).matrix
            columns = [[e.entry(i, k) for i in range(e.size)] for k in range(e.size)]
            signs = {_sign(c, reflection.reflect(c)) for c in columns if any(not exact_is_zero(x) for x in c)}
            self._parities[key] = signs.pop() if len(signs) == 1 else 0
        return self._parities[key]

    def free(self, j: int) -> list[_Group]:
        changed = {id(g) for c in self.changes[j] for g in c.groups}
        return [g for g in self.groups[j] if g.locked is None and id(g) not in changed]

    # -- the changes ----------------------------------------------------------------------------------------------
    def low(self, j: int) -> fmpq:
        """The simplest rational in [L/4, L/2] (then lower halves) that is no eigenvalue of block j yet."""
        top = self.square.ball.real / 2
        for _ in range(64):
            value = simplest_between(_lower(top / 2), _upper(top))
            ball = acb(value)
            if not (arb(value) < self.square.ball.real):
                raise Undecided("a lowered eigenvalue is not separated from lambda^2")
            if all(not ball.overlaps(u) for u in self.used[j]):
                self.used[j].append(ball)
                return value
            top = top / 2
        raise RigsubError(f"no free value below lambda^2 for block {j}")

    def lower(self, group: _Group) -> None:
        value = self.low(group.block)
        self.changes[group.block].append(_Change([group], value, words=f"{group.words()} -> {value}"))

    def replace(self, groups: list[_Group], copies: int, note: str = "") -> None:
        """``copies`` copies of L on the eigenspace of ``groups``, the other eigenvalues there lowered: one value with
        every eigenvector kept when L lies in Q(zeta_n) and fills a single group, else a new characteristic polynomial
        on the groups' eigenspace (L's minimal polynomial over Q(zeta_n) per copy)."""
        j = groups[0].block
        slots = sum(g.slots for g in groups)
        words = ", ".join(g.words() for g in groups)
        if self.square.exact is not None and len(groups) == 1 and slots == copies:
            self.changes[j].append(_Change(groups, self.square.exact, words=f"{words} -> lambda^2{note}"))
            return
        lows = [self.low(j) for _ in range(slots - copies * self.degree)]
        new = [self.square.poly] * copies + [Z - FieldPoly([y]) for y in lows]
        shown = f"{words} -> lambda^2" + (f" x{copies}" if copies > 1 else "") + "".join(f", {y}" for y in lows)
        self.changes[j].append(_Change(groups, None, new, shown + note))

    def component(self, group: _Group) -> int:
        """The diagonal block (strongly connected component) of its block that the group's first root comes from."""
        block = self.spectra.exact_block(group.block)
        for k, part in enumerate(block.block_triangular_components()):
            if group.roots[0].exact().is_root_of(block.submatrix(part).charpoly()):
                return k
        return -1

    def bundle(self, candidates: list[_Group], need: int) -> list[_Group] | None:
        """Groups that take copies of L: the first that can hold them alone with every eigenvector kept (L in
        Q(zeta_n), no more eigenvalues than copies needed); else the first of one parity that hold one copy,
        partners from the same diagonal block of S^_j first (the change stays in its rows); None if none."""
        for g in candidates:
            if self.square.exact is not None and g.slots <= need:
                return [g]
        for first in candidates:
            sign = self.parity(first)
            if sign == 0:
                continue
            home = self.component(first)
            partners = sorted(
                (g for g in candidates if g is not first and self.parity(g) == sign),
                key=lambda g: self.component(g) != home,
            )
            chosen = [first]
            for g in partners:
                if sum(c.slots for c in chosen) >= self.degree:
                    break
                chosen.append(g)
            if sum(c.slots for c in chosen) >= self.degree:
                return chosen
        return None

    def ensure(self, j: int, copies: int, flat: bool) -> None:
        """Block j ends with exactly ``copies`` copies of L (semisimple) and every other eigenvalue below L."""
        for g in self.groups[j]:
            for r in g.roots if g.locked is not None else ():
                if r is not self.lam and not _is_one(r) and self.relation(r) != "below":
                    raise RigsubError(
                        f"block {j}: the eigenvalue {describe(r)} shares its polynomial with {g.locked} and has "
                        "modulus >= lambda^2; it cannot be replaced without changing lambda"
                    )
        present = sum(self.count_at(g) for g in self.free(j))
        at_groups = [g for g in self.free(j) if self.count_at(g)]
        while present > copies and at_groups:
            g = at_groups.pop()
            present -= self.count_at(g)
            self.lower(g)
        while present < copies:
            candidates = sorted(
                (g for g in self.free(j) if not self.count_at(g)),
                key=lambda g: (not self.offending(g, flat), _is_zero_group(g), -g.largest().mid()),
            )
            chosen = self.bundle(candidates, copies - present)
            if chosen is None:
                raise RigsubError(f"block {j}: too few eigenvalues to replace by lambda^2 ({copies} copies needed)")
            take = min(copies - present, sum(g.slots for g in chosen) // self.degree)
            self.replace(chosen, take)
            self.created += take
            present += take
        for g in self.free(j):
            if self.count_at(g) and self.defective(g):
                self.replace([g], self.count_at(g), " (semisimple)")
            elif not self.count_at(g) and self.offending(g, flat=True):
                self.lower(g)

    def bounded(self) -> None:
        """Every eigenvalue of modulus > L (or of modulus L, not L) to L where it can, else below; at least one L."""
        for j in self.changes:
            for g in self.free(j):
                if self.count_at(g) and self.defective(g):
                    self.replace([g], self.count_at(g), " (semisimple)")
                elif self.offending(g, flat=False):
                    copies = g.slots // self.degree
                    if copies and self.parity(g):
                        self.replace([g], copies)
                        self.created += copies
                    else:
                        self.lower(g)
        if not self.created and not any(self.count_at(g) for gs in self.groups.values() for g in gs):
            self.ensure(0, 1, flat=False)

    def flat(self) -> None:
        for j in self.changes:
            self.ensure(j, 0, flat=True)

    def shape(self) -> None:
        if self.n == 3:
            raise RigsubError(
                "Constraint 6.2 cannot hold at valence 3 (blocks 2 and n-2 are blocks n-1 and 1, which it excludes): "
                "tune for 'bounded' or give the replacements with --set"
            )
        wanted = quadratic_blocks(self.n)
        for j in self.changes:
            self.ensure(j, wanted.get(j, 0), flat=False)

    def explicit(self, settings: Sequence[Setting]) -> None:
        for setting in settings:
            self.setting(setting)

    def setting(self, s: Setting) -> None:
        n = self.n
        if not 0 <= s.block < n:
            raise RigsubError(f"--set {s.block}:...: block {s.block} is not a block at n = {n} (accepted: 0..{n - 1})")
        j = representative_block(n, s.block)
        conjugated = j != s.block
        group, root = self.named(j, s.old, conjugated, s)
        if group.locked is not None:
            raise RigsubError(f"--set {s.block}:{s.old}: that eigenvalue is {group.locked}, which tuning keeps")
        if all(g is not group for g in self.free(j)):
            raise RigsubError(f"--set {s.block}:{s.old}: that eigenvalue is replaced twice")
        if s.new.replace(" ", "") in LAMBDA_SQUARED:
            copies = group.slots // self.degree
            if not copies:
                raise RigsubError(
                    f"--set {s.block}:{s.old}=lambda^2: lambda^2 is not in Q(zeta_{n}); it needs {self.degree} "
                    f"replaced eigenvalues of one polynomial, and {describe(root)} is a root of {group.factor}"
                )
            self.replace([group], copies)
            return
        value = _expression(s.new, n, f"--set {s.block}:{s.old}={s.new}")
        if conjugated:
            value = simplify(value.conjugate()) if isinstance(value, Cyclo) else value
        self.changes[j].append(_Change([group], value, words=f"{group.words()} -> {s.new}"))
        self.used[j].append(exact_ball(value))

    def named(self, j: int, old: str, conjugated: bool, s: Setting) -> tuple[_Group, Eigenvalue]:
        """The group holding the eigenvalue OLD of block j (exact, or ~DECIMAL: the one nearest)."""
        roots = [(g, r) for g in self.groups[j] for r in g.roots]
        where = f"--set {s.block}:{old}"
        listing = "; ".join(describe(r) for _, r in roots)
        if old.startswith("~"):
            try:
                target = Fraction(old[1:].strip())
            except (ValueError, ZeroDivisionError):
                raise RigsubError(f"{where}: '{old}' is not ~DECIMAL") from None
            digits = len(old[1:].strip().partition(".")[2])
            width = arb(fmpq(1, 10**digits))
            point = acb(fmpq(target.numerator, target.denominator))
            near = [(g, r) for g, r in roots if abs((r.ball.conjugate() if conjugated else r.ball) - point) < width]
            if len(near) != 1:
                raise RigsubError(
                    f"{where}: {len(near)} eigenvalues of block {s.block} lie within {width.mid().str(3)} of "
                    f"{old[1:]} (the block's: {listing})"
                )
            return near[0]
        value = _expression(old, self.n, where)
        if conjugated and isinstance(value, Cyclo):
            value = simplify(value.conjugate())
        exact = AlgebraicNumber.of_exact(value)
        for g, r in roots:
            if r.ball.overlaps(exact.ball) and r.exact().equals(exact):
                return g, r
        raise RigsubError(f"{where}: {old} is not an eigenvalue of block {s.block} (its eigenvalues: {listing})")

    # -- the tuned blocks -----------------------------------------------------------------------------------------
    def tuned_blocks(self) -> dict[int, ExactMatrix]:
        """Each changed block: its constant changes (eigenvectors kept), then its new characteristic polynomials."""
        out: dict[int, ExactMatrix] = {}
        for j, changes in self.changes.items():
            if not changes:
                continue
            block = self.spectra.exact_block(j)
            try:
                constants = [(c.groups[0].factor, c.constant) for c in changes if c.constant is not None]
                if constants:
                    block = keep_eigenvectors(block, constants)
                for c in changes:
                    if c.constant is None:
                        factors = [g.factor for g in c.groups]
                        block = replace_on_subspace(block, BlockReflection(self.matrix, j), factors, c.new)
            except SchemeError as err:
                raise RigsubError(f"block {j}: {err}") from None
            out[j] = block
        return out

    def replaced(self, j: int) -> tuple[str, ...]:
        return tuple(c.words for c in self.changes[j])


def _groups(j: int, evs: list[Eigenvalue], lam: Eigenvalue) -> list[_Group]:
    """The block's eigenvalues grouped by pairwise coprime square-free factors (a common factor of two exact
    polynomials is split off), each group locked when it holds 1 (block 0) or lambda."""
    factors: list[FieldPoly] = []
    for ev in evs:
        pending = [ev.exact().poly.monic()]
        while pending:
            p = pending.pop()
            for k, f in enumerate(factors):
                g = p.gcd(f)
                if g.degree > 0:
                    factors[k] = g
                    rest_f, rest_p = f.divmod(g)[0], p.divmod(g)[0]
                    if rest_f.degree > 0:
                        factors.append(rest_f.monic())
                    if rest_p.degree > 0:
                        pending.append(rest_p.monic())
                    break
            else:
                factors.append(p)
    out = []
    for f in factors:
        roots = [ev for ev in evs if ev.exact().is_root_of(f)]
        multiplicities = {r.multiplicity for r in roots}
        if len(roots) != f.degree or len(multiplicities) != 1:
            raise RigsubError(f"block {j}: the roots of {f} have different multiplicities; they cannot be replaced")
        group = _Group(j, f, roots, multiplicities.pop())
        if any(r is lam for r in roots):
            group.locked = "lambda" if len(roots) == 1 else "a conjugate of lambda over Q(zeta_n)"
        elif j == 0 and any(_is_one(r) for r in roots):
            group.locked = "the dominant eigenvalue 1"
        out.append(group)
    return out


def _sign(v: list[Exact], image: list[Exact]) -> int:
    """1 if the reflection fixes v, -1 if it negates it, else 0."""
    if image == v:
        return 1
    return -1 if all(exact_is_zero(simplify(x + y)) for x, y in zip(image, v, strict=True)) else 0


def _is_one(r: Eigenvalue) -> bool:
    return r.ball.contains(1) and r.exact().equals(AlgebraicNumber.of_exact(fmpq(1)))


def _is_zero_group(g: _Group) -> bool:
    return g.factor.degree == 1 and exact_is_zero(g.factor.coeffs[0])


def _expression(text: str, n: int, where: str) -> Exact:
    try:
        return parse_expression(text, where).value_in(n, n, None, {})
    except ExpressionError as err:
        raise RigsubError(str(err)) from None


def _lower(x: arb) -> fmpq:
    return _dyadic(x.lower())


def _upper(x: arb) -> fmpq:
    return _dyadic(x.upper())


def _dyadic(x: arb) -> fmpq:
    man, exp = x.mid().man_exp()
    return fmpq(int(man)) * fmpq(2) ** int(exp)


def simplest_between(low: fmpq, high: fmpq) -> fmpq:
    """The rational of least denominator in [low, high] (0 < low < high; the Stern-Brocot descent)."""
    lo, hi = Fraction(int(low.p), int(low.q)), Fraction(int(high.p), int(high.q))
    a, b, c, d = 0, 1, 1, 0  # the mediants a/b < x < c/d
    while True:
        p, q = a + c, b + d
        if p * hi.denominator > hi.numerator * q:  # mediant > hi
            k = _steps(c, d, a, b, hi, above=True)
            c, d = c + k * a, d + k * b
        elif p * lo.denominator < lo.numerator * q:  # mediant < lo
            k = _steps(a, b, c, d, lo, above=False)
            a, b = a + k * c, b + k * d
        else:
            return fmpq(p, q)


def _steps(p: int, q: int, r: int, s: int, bound: Fraction, above: bool) -> int:
    """How far (p + k r)/(q + k s) moves towards ``bound`` while staying on its side (at least 1)."""
    k = 1
    while True:
        x, y = p + 2 * k * r, q + 2 * k * s
        beyond = x * bound.denominator > bound.numerator * y if above else x * bound.denominator < bound.numerator * y
        if not beyond:
            return k
        k *= 2


# ---------------------------------------------------------------------------------------------------- the command


def tune_scheme(
    scheme: Scheme,
    n: int,
    goal: str | None = None,
    settings: Sequence[Setting] = (),
    name: str | None = None,
    prec: int = DEFAULT_PRECISION,
    max_prec: int | None = None,
) -> TuneResult:
    """Tune ``scheme`` at valence ``n`` for ``goal`` (flat, bounded, shape) or by explicit ``settings``; the tuned
    rules as a scheme file, checked (the module docstring). RigsubError with the reason when it cannot be done."""
    if (goal is None) == (not settings):
        raise RigsubError("give a goal (--goal flat|bounded|shape) or replacements (--set BLOCK:OLD=NEW), not both")
    if goal is not None and goal not in GOALS:
        raise RigsubError(f"unknown goal '{goal}' (accepted: {', '.join(GOALS)})")
    scheme.check_valence(n)
    if n > MAX_TUNED_VALENCE:
        raise RigsubError(f"valence {n}: tuned rules are certified and checked up to valence {MAX_TUNED_VALENCE}")
    base_rules = scheme.rules(n)
    if base_rules.tuning or base_rules.keeps is not None:
        raise RigsubError(f"'{scheme.name}' is tuned already: tune the rules it keeps instead")
    matrix = build_subdivision_matrix(base_rules)
    label = goal if goal is not None else "tuned"
    chosen = name if name is not None else f"{scheme.name}-{label}-n{n}"
    if not NAME.fullmatch(chosen):
        raise RigsubError(f"--name '{chosen[:40]}' is not a scheme name (up to 64 letters, digits and . _ + -)")
    limit = min(max_prec if max_prec is not None else max(4 * prec, 1024), MAX_PRECISION)
    bits, last = prec, ""
    while bits <= limit:
        with precision(bits):
            try:
                return _tune(scheme, matrix, goal, tuple(settings), chosen, bits)
            except Undecided as err:
                last = str(err)
        bits *= 2
    raise RigsubError(f"tuning undecided up to {limit} bits: {last}; try a larger --max-prec")


def _tune(
    scheme: Scheme, matrix: SubdivisionMatrix, goal: str | None, settings: tuple[Setting, ...], name: str, bits: int
) -> TuneResult:
    n = matrix.valence
    spectrum, spectra = analyse_matrix(scheme, matrix, bits)
    if spectrum.verdict != CERTIFIED:
        raise RigsubError(f"'{scheme.label()}' at n = {n} has no certified subdominant eigenvalue: {spectrum.reason}")
    planner = _Planner(spectrum, spectra, matrix)
    if goal == "flat":
        planner.flat()
    elif goal == "bounded":
        planner.bounded()
    elif goal == "shape":
        planner.shape()
    else:
        planner.explicit(settings)
    tuned = rebuilt(matrix, planner.tuned_blocks())
    rules = _tuned_rules(matrix, tuned, name)
    what = f"for {goal}" if goal else "by " + ", ".join(f"{s.block}:{s.old}={s.new}" for s in settings)
    description = f"{scheme.label()} tuned at n = {n} {what} (umlauf2005 Procedure 6.4; rigsub tune)"
    try:
        text = rules_file(name, description, rules, scheme.patch_layout is not None)
    except SchemeError as err:
        raise RigsubError(f"the tuned rules are not a scheme: {err}") from None
    tuned_scheme = load_scheme(text)
    shape = analyse_shape(tuned_scheme, n, prec=bits)
    _refuse_unless_kept(tuned_scheme, n, spectrum, shape)
    _refuse_unless_reached(goal, shape)
    return TuneResult(
        scheme.label(),
        n,
        goal or "set",
        settings,
        text,
        tuned_scheme,
        _block_changes(planner, spectra, shape),
        _stencil_changes(matrix, tuned),
        shape,
        bits,
    )


def _tuned_rules(base: SubdivisionMatrix, tuned: SubdivisionMatrix, name: str) -> Rules:
    """The tuned rules: every row that differs from the base's, and the base's own stated rows; the base's rules
    kept (``keeps``)."""
    rules = base.rules
    rows: dict[Label, Row] = dict(rules.stated_rows())
    for (x, y), old, new in zip(base.sector_labels, base.sector_rows, tuned.sector_rows, strict=True):
        if old != new or (0, x, y) in rows:
            rows[(0, x, y)] = new
    if tuned.centre_row is not None:
        rows[CENTER] = tuned.centre_row
    base_name = rules.name.split("(")[0]
    kept = dataclasses.replace(rules, name=base_name if NAME.fullmatch(base_name) else "base")
    return dataclasses.replace(rules, name=name, stated=stated(rows), circulant=(), keeps=kept)


def _refuse_unless_kept(scheme: FileScheme, n: int, base: SpectrumResult, shape: ShapeResult) -> None:
    """Refuse tunings whose spectrum is not certified, or that change lambda or its eigenvector."""
    spectrum = shape.spectrum
    if spectrum.verdict != CERTIFIED or spectrum.lambda_eigenvalue is None:
        raise RigsubError(f"refused: the tuned rules' spectrum is {spectrum.verdict}: {spectrum.reason}")
    assert base.lambda_eigenvalue is not None
    lam, old = spectrum.lambda_eigenvalue, base.lambda_eigenvalue
    if not (lam.ball.overlaps(old.ball) and lam.exact().equals(old.exact())):
        raise RigsubError(
            f"refused: the tuning changes the subdominant eigenvalue ({show(old.ball)} -> {show(lam.ball)}), so its "
            "characteristic map would not be the base's"
        )
    rules = scheme.rules(n)
    assert rules.keeps is not None
    tuned = RotationSymmetry(build_subdivision_matrix(rules))
    kept = RotationSymmetry(build_subdivision_matrix(rules.keeps))
    if not keeps_eigenvector(tuned.exact_block(1), kept.exact_block(1), lam):
        raise RigsubError("refused: the tuning changes lambda's eigenvector")


def _refuse_unless_reached(goal: str | None, shape: ShapeResult) -> None:
    facts, spectrum = shape.shape, shape.spectrum
    if goal is None:
        return
    if facts is None:
        raise RigsubError(f"the tuned rules' shape is undecided: {spectrum.reason}")
    reached = {
        "flat": spectrum.curvature == "flat",
        "bounded": spectrum.curvature == "bounded" and facts.constraint_6_1,
        "shape": facts.constraint_6_1 and facts.constraint_6_2,
    }[goal]
    if not reached:
        raise RigsubError(
            f"the tuning did not reach the goal '{goal}' (a defect in rigsub; please report): {spectrum.reason}"
        )


def _block_changes(planner: _Planner, spectra: BlockSpectra, shape: ShapeResult) -> tuple[BlockChange, ...]:
    after = dict(shape.spectrum.block_eigenvalues)
    out = []
    for j, evs in spectra.spectra.items():
        replaced = planner.replaced(j)
        if not replaced:
            continue
        before = tuple((ev.ball, ev.multiplicity) for ev in evs)
        out.append(BlockChange(j, before, tuple(after.get(j, ())), replaced))
    return tuple(out)


def _stencil_changes(base: SubdivisionMatrix, tuned: SubdivisionMatrix) -> tuple[StencilChange, ...]:
    pairs: list[tuple[Label, Row, Row]] = []
    if base.centre_row is not None and tuned.centre_row is not None:
        pairs.append((CENTER, base.centre_row, tuned.centre_row))
    pairs += [
        ((0, *p), old, new) for p, old, new in zip(base.sector_labels, base.sector_rows, tuned.sector_rows, strict=True)
    ]
    out = []
    for label, old, new in pairs:
        if old == new:
            continue
        balls = [exact_ball(w).real for w in new.values()]
        negative = sum(1 for b in balls if b < 0)
        smallest = min(balls, key=lambda b: b.mid())
        out.append(StencilChange(label, len(old), len(new), negative, smallest))
    return tuple(out)
