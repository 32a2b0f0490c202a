"""The spectral claims of a certificate, re-derived by the checker: its own eigenvalues of every Fourier block
(check.eigen), matched one to one with the recorded ones (each recorded ball must contain the checker's enclosure,
multiplicities equal, recorded exact values equal exactly); the spectral verdict and its refutation witnesses,
lambda, mu, their blocks, the curvature class, p* and the Jordan flag derived (check.conditions) and compared
(umlauf2000 §3, Thm 3.2)."""

from __future__ import annotations

from collections.abc import Callable
from functools import partial
from typing import Any

from flint import acb, arb, fmpq

from rigsub.check.algebra import Matrix
from rigsub.check.conditions import Located, SpectralFacts, derive
from rigsub.check.eigen import Root, SymbolView, block_roots, equal, modulus_is, provably_real
from rigsub.check.enclosures import inside
from rigsub.check.neighbourhood import exact
from rigsub.check.numbers import Num
from rigsub.check.report import CheckFailure, compare_claim
from rigsub.check.rotation import RotationBlocks
from rigsub.check.symbol import LaurentValue, SharedEigenvalues
from rigsub.kernel.errors import Undecided
from rigsub.kernel.model import Certificate, Spectrum
from rigsub.kernel.vocabulary import CheckVerdict, Curvature, Method, Verdict


class SpectrumClaims:
    """The spectrum stage of one check: ``derive`` the checker's eigenvalues of every block (kept in ``roots``),
    ``facts`` the spectral verdict from them, ``compare`` it with the recorded spectrum. What it verified is
    appended to ``verified``."""

    def __init__(
        self,
        certificate: Certificate,
        blocks: RotationBlocks,
        parts: dict[int, list[list[int]]],
        exact_block: Callable[[int], Matrix],
        exact_part: Callable[[int], Callable[[list[int]], Matrix]],
        verified: list[str],
    ) -> None:
        self.c = certificate
        self.n = certificate.valence
        self.blocks = blocks
        self.parts = parts
        """The triangular components of block 0 and of every block j != 0 (their coupling pattern is the same)."""
        self.exact_block = exact_block
        self.exact_part = exact_part
        self.verified = verified
        self.roots: dict[int, list[Root]] = {}
        """The checker's own eigenvalues of every block (set by ``derive``)."""

    def derive(self, spectrum: Spectrum) -> dict[int, list[Root]]:
        """The checker's own eigenvalues of every block, matched one to one with the recorded ones."""
        n = self.n
        listed = [b.block for b in spectrum.blocks]
        if listed != list(self.blocks.indices()):
            raise CheckFailure(f"spectrum.blocks lists blocks {listed[:12]}, expected 0..{n // 2} in order")
        roots: dict[int, list[Root]] = {}
        symbol = self.blocks.symbol()
        shared = None if symbol is None else SharedEigenvalues(symbol)
        values: dict[tuple[int, int], LaurentValue] = {}
        for j in self.blocks.indices():
            _counts_fit(spectrum.blocks[j].eigenvalues, self.blocks.size(j), j)
        for j in self.blocks.indices():
            parts = self.parts[0 if j == 0 else 1]
            view = None
            if j and symbol is not None and shared is not None and not self.blocks.departs(j):
                view = SymbolView(symbol, shared, n, j, _rational_hints(spectrum.blocks[j].eigenvalues), values)
            ball_block = partial(self.blocks.ball, j)
            mine = block_roots(parts, ball_block, self.exact_part(j), self.blocks.size(j), view)
            self._match(mine, spectrum.blocks[j].eigenvalues, j)
            roots[j] = mine
        self.verified.append(f"every eigenvalue of blocks 0..{n // 2} enclosed by the checker; the recorded ones hold")
        self.roots = roots
        return roots

    def _match(self, mine: list[Root], recorded: tuple[Any, ...], j: int) -> None:
        match_eigenvalues(
            mine, recorded, f"spectrum.blocks[{j}].eigenvalues", f"block {j}", lambda v, at: exact(v, self.n, at)
        )

    def facts(self, roots: dict[int, list[Root]], spectrum: Spectrum) -> SpectralFacts | None:
        """The checker's spectral verdict; None when undecided and the certificate claims it undecided."""
        claimed = self.c.claim.checks.spectrum.verdict
        try:
            return derive(roots, self.blocks, self.exact_block)
        except Undecided:
            if claimed is CheckVerdict.INCONCLUSIVE and spectrum.verdict is Verdict.INCONCLUSIVE:
                self.inconclusive(spectrum)
                return None
            raise

    def inconclusive(self, spectrum: Spectrum) -> None:
        """An undecided spectrum records no lambda, mu, blocks, class, p*, refutation or subdominance."""
        empty = spectrum.mu is None and not spectrum.mu_blocks and spectrum.p_star is None
        empty = empty and spectrum.curvature is Curvature.UNDECIDED and spectrum.mu_defective is None
        if not empty or spectrum.refutation is not None or spectrum.subdominance is not None:
            raise CheckFailure("an undecided spectrum records mu, its blocks, a class, p* or a refutation")
        if spectrum.lambda_ is not None or spectrum.lambda_blocks:
            raise CheckFailure("an undecided spectrum records lambda")
        self.verified.append("the spectrum is undecided at this precision, as recorded")

    def compare(self, spectrum: Spectrum, facts: SpectralFacts) -> None:
        """The recorded spectrum against the checker's facts: the verdict and its claim, then lambda, mu, their
        blocks, the curvature class, p*, the Jordan flag and subdominance, or the refutation and its witnesses."""
        claim = self.c.claim.checks.spectrum
        if spectrum.verdict is not facts.verdict:
            if not (spectrum.verdict is Verdict.INCONCLUSIVE and claim.verdict is CheckVerdict.INCONCLUSIVE):
                raise CheckFailure(
                    f"spectrum.verdict is '{spectrum.verdict.value}', the re-derived spectrum is "
                    f"'{facts.verdict.value}'"
                )
            self.inconclusive(spectrum)
            raise CheckFailure(
                f"the spectrum is recorded undecided, but the checker decides it ({facts.verdict.value}); "
                "the certificate omits the proofs that follow"
            )
        compare_claim(
            claim, CheckVerdict(facts.verdict.value), (Method.CERTIFIED_EIGENVALUES,), "claim.checks.spectrum"
        )
        if facts.verdict is Verdict.REFUTED:
            self._compare_refutation(spectrum, facts)
            return
        assert facts.lam is not None
        if spectrum.refutation is not None:
            raise CheckFailure("spectrum.refutation is recorded, but the spectrum is certified")
        if spectrum.lambda_ is None or spectrum.mu is None:
            raise CheckFailure("a certified spectrum records lambda and mu")
        _inside_root(acb(spectrum.lambda_), facts.lam, self.roots[self.blocks.subdominant_block], "spectrum.lambda")
        if spectrum.lambda_blocks != facts.lambda_blocks:
            raise CheckFailure(
                f"spectrum.lambda_blocks is {list(spectrum.lambda_blocks)}, not {list(facts.lambda_blocks)}"
            )
        assert facts.mu is not None
        self._inside_mu(spectrum.mu, facts)
        if spectrum.mu_blocks != facts.mu_blocks:
            raise CheckFailure(
                f"mu is attained in blocks {list(facts.mu_blocks)}, not the recorded {list(spectrum.mu_blocks)} "
                "(spectrum.mu_blocks)"
            )
        if spectrum.curvature is not facts.curvature:
            raise CheckFailure(
                f"the curvature class is {facts.curvature.value}, not the recorded {spectrum.curvature.value} "
                "(spectrum.curvature)"
            )
        if isinstance(facts.p_star, arb):
            if not isinstance(spectrum.p_star, arb):
                raise CheckFailure(f"spectrum.p_star is {spectrum.p_star!r}, but mu > lambda^2 gives a finite p*")
            inside(spectrum.p_star, facts.p_star, "spectrum.p_star")
        elif spectrum.p_star != facts.p_star:
            raise CheckFailure(f"spectrum.p_star is {spectrum.p_star!r}, the re-derived p* is {facts.p_star!r}")
        if spectrum.mu_defective is not facts.mu_defective:
            decided = "not decided" if facts.mu_defective is None else str(facts.mu_defective).lower()
            raise CheckFailure(
                f"spectrum.mu_defective is {spectrum.mu_defective}, but whether an eigenvalue of modulus mu has a "
                f"Jordan block is {decided}"
            )
        if spectrum.subdominance is not facts.subdominance:
            raise CheckFailure("spectrum.subdominance is not 'strong' (lambda is simple in blocks 1 and n-1)")
        self.verified.append(
            f"lambda, mu (blocks {list(facts.mu_blocks)}), the class ({facts.curvature.value}) and p* re-derived"
        )

    def _inside_mu(self, recorded: arb, facts: SpectralFacts) -> None:
        """The recorded mu holds the checker's; a recorded exact point must be |mu's eigenvalue| exactly."""
        assert facts.mu is not None
        try:
            inside(recorded, facts.mu, "spectrum.mu")
        except Undecided:
            if not recorded.rad().is_zero() or not facts.attaining:
                raise
            j, top = facts.attaining[0]
            point = Root(acb(recorded), 1, Num.rational(_dyadic(recorded)))
            if not modulus_is(top, point, self.roots[j]):
                raise CheckFailure("spectrum.mu records an exact value that is not mu") from None

    def _compare_refutation(self, spectrum: Spectrum, facts: SpectralFacts) -> None:
        refutation = spectrum.refutation
        if refutation is None:
            raise CheckFailure("a refuted spectrum records no spectrum.refutation")
        if refutation.condition is not facts.condition:
            assert facts.condition is not None
            raise CheckFailure(
                f"spectrum.refutation.condition is '{refutation.condition.value}', but the first condition that "
                f"fails is '{facts.condition.value}'"
            )
        if not refutation.witnesses:
            raise CheckFailure("spectrum.refutation records no witness")
        lam = facts.lam
        others = [(j, r) for j, r in facts.witnesses if r is not lam]
        named_other = False
        for i, w in enumerate(refutation.witnesses):
            place = f"spectrum.refutation.witnesses[{i}]"
            found = self._witness(w, facts.witnesses, place)
            named_other = named_other or found[1] is not lam
        if others and not named_other:
            raise CheckFailure("spectrum.refutation names only lambda, not the eigenvalue that breaks the condition")
        for key in ("mu", "p_star", "mu_defective", "subdominance"):
            if getattr(spectrum, key) is not None:
                raise CheckFailure(f"spectrum.{key} is recorded, but only a certified spectrum has it")
        if spectrum.mu_blocks or spectrum.curvature is not Curvature.UNDECIDED:
            raise CheckFailure("spectrum.mu_blocks or a curvature class is recorded, but the spectrum is refuted")
        if spectrum.lambda_ is not None:
            if lam is None:
                raise CheckFailure("spectrum.lambda is recorded, but the refutation comes before lambda is defined")
            _inside_root(acb(spectrum.lambda_), lam, self.roots[self.blocks.subdominant_block], "spectrum.lambda")
        pair = self.blocks.orbit(self.blocks.subdominant_block)
        if spectrum.lambda_blocks != (pair if spectrum.lambda_ is not None else ()):
            raise CheckFailure("spectrum.lambda_blocks does not go with spectrum.lambda")
        assert facts.condition is not None
        self.verified.append(f"refuted: condition '{facts.condition.value}' fails, shown by the recorded eigenvalues")

    def _witness(self, w: Any, witnesses: tuple[Located, ...], place: str) -> Located:
        matches = [(j, r) for j, r in witnesses if j == w.block and w.value.overlaps(r.ball)]
        if len(matches) != 1:
            raise CheckFailure(f"{place} is not an eigenvalue that shows the condition fails")
        j, r = matches[0]
        _inside_root(w.value, r, self.roots[j], f"{place}.value")
        if w.exact is not None:
            value = exact(w.exact, self.n, f"{place}.exact")
            if not equal(Root(value.ball(), 1, value), r):
                raise CheckFailure(f"{place}.exact is not the eigenvalue's exact value")
        return matches[0]


def match_eigenvalues(
    mine: list[Root], recorded: tuple[Any, ...], where: str, whose: str, exact_of: Callable[[Any, str], Num]
) -> None:
    """The recorded distinct eigenvalues of one block (``whose``) are the checker's ``mine``, one to one: each
    recorded ball meets exactly one of them and holds its enclosure (``_inside_root``), multiplicities are equal, and
    a recorded exact value (``exact_of`` reads it into the checker's numbers) is the eigenvalue, exactly."""
    if len(recorded) != len(mine):
        raise CheckFailure(f"{where} lists {len(recorded)} distinct eigenvalues, {whose} has {len(mine)}")
    used: set[int] = set()
    for i, item in enumerate(recorded):
        place = f"{where}[{i}]"
        hits = [k for k, r in enumerate(mine) if item.value.overlaps(r.ball)]
        if not hits:
            raise CheckFailure(f"{place}.value holds no eigenvalue of {whose}")
        if len(hits) > 1:
            raise Undecided(f"{place}.value meets several eigenvalues of {whose}")
        k = hits[0]
        if k in used:
            raise CheckFailure(f"{place}: an eigenvalue of {whose} is listed twice")
        used.add(k)
        _inside_root(item.value, mine[k], mine, f"{place}.value")
        if item.multiplicity != mine[k].multiplicity:
            raise CheckFailure(
                f"{place}.multiplicity is {item.multiplicity}, the eigenvalue's multiplicity in {whose} is "
                f"{mine[k].multiplicity}"
            )
        if item.exact is not None:
            value = exact_of(item.exact, f"{place}.exact")
            if not equal(Root(value.ball(), 1, value), mine[k]):
                raise CheckFailure(f"{place}.exact is not the eigenvalue's exact value")


def _counts_fit(recorded: tuple[Any, ...], size: int, j: int) -> None:
    """A block's recorded eigenvalues are at most its size: checked for every block before any recorded value is used
    (their rationals are hints, each tested exactly)."""
    if len(recorded) > size:
        raise CheckFailure(
            f"spectrum.blocks[{j}].eigenvalues lists {len(recorded)} eigenvalues, but block {j} is {size} x {size}"
        )


def _rational_hints(recorded: tuple[Any, ...]) -> tuple[fmpq, ...]:
    """The distinct rationals a block's recorded eigenvalues name (exact values, or real points of radius 0), in
    their order: candidates the checker proves or ignores, never assumes."""
    hints: dict[tuple[int, int], fmpq] = {}  # keyed by numerator and denominator: python-flint hashes fmpq slowly
    for item in recorded:
        q = None if item.exact is None else item.exact.rational_value()
        if q is None and item.value.imag.is_zero() and item.value.real.rad().is_zero():
            q = _dyadic(item.value.real)
        if q is not None:
            hints.setdefault((int(q.p), int(q.q)), q)
    return tuple(hints.values())


def _dyadic(x: arb) -> fmpq:
    man, exp = x.mid().man_exp()
    return fmpq(int(man)) * fmpq(2) ** int(exp)


def _inside_root(recorded: acb, root: Root, block: list[Root], what: str) -> None:
    """The recorded ball holds the checker's enclosure of an eigenvalue. A recorded imaginary part that is exactly 0
    claims the eigenvalue is real (proved from the block's real characteristic polynomial), and a recorded exact
    point (radius 0) claims its exact value (checked exactly, never by balls)."""
    if recorded.contains(root.ball):
        return
    real_claim = recorded.imag.is_zero()
    if real_claim:
        if not provably_real(root, block):
            raise CheckFailure(f"{what} records a real value, but the eigenvalue is not real")
        if recorded.real.contains(root.ball.real):
            return
    if real_claim and recorded.real.rad().is_zero():
        point = Root(recorded, 1, Num.rational(_dyadic(recorded.real)))
        if equal(point, root):
            return
        raise CheckFailure(f"{what} records an exact value that is not the eigenvalue")
    inside(recorded.real if real_claim else recorded, root.ball.real if real_claim else root.ball, what)


__all__ = ["SpectrumClaims", "match_eigenvalues"]
