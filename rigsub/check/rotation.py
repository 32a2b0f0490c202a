"""The rotation symmetry's Fourier blocks, for the checker: S^_j = sum_k S[(0,p),(k,q)] omega^(jk), exact and in
balls (umlauf2000 §3); block 0 carries the centre as its first row and column.

S commutes with the rotation (by construction of the rows) and with the reflection (checked exactly), so S is
similar to the direct sum of S^_0, ..., S^_(n-1) with S^_(n-j) = conj(S^_j), and each S^_j is similar to a real
matrix (the reflection composed with complex conjugation maps mode j to itself): its characteristic polynomial is
real. Blocks 0 and n/2 occur once in S, every other block j <= n/2 twice (j and n - j).

The coupling pattern (p depends on q in some sector) is the same for every j, so its strongly connected
components order every block triangularly at once: the eigenvalues of S^_j are those of its diagonal blocks.

A row's circulant part (an n-gon rule in frequency form, rigsub.check.circulant) couples p to q in every sector; its
entry of S^_j is a rational read from the rule's folded exponents, O(1) per block, not a sum over n sectors.
"""

from __future__ import annotations

from flint import acb, acb_mat, ctx, fmpq

from rigsub.check.circulant import NgonRule
from rigsub.check.lattice import CENTRE, Label
from rigsub.check.numbers import ZERO, Num
from rigsub.check.operators import Row
from rigsub.check.symbol import Laurent


class RotationBlocks:
    """The Fourier blocks of the rows of the centre and sector 0. Block 0 holds the eigenvalue 1; block 1 must hold
    lambda, which it shares with its conjugate block n - 1."""

    unit_block = 0
    subdominant_block = 1

    def __init__(
        self, rows: dict[Label, Row], n: int, order: list[tuple[int, int]], circulants: list[NgonRule] | None = None
    ) -> None:
        self.n = n
        self.order = order
        self.has_centre = CENTRE in rows
        position = {p: i for i, p in enumerate(order)}
        self.circulants = [(position[rule.row[1:]], position[rule.at], rule) for rule in circulants or ()]
        """(p, q, rule): S^_j[p, q] = rule.entry(j) (``rows`` leave these couplings out)."""
        self.terms: list[list[tuple[int, int, Num]]] = []
        self.to_centre: list[Num] = []
        for x, y in order:
            terms, centre = [], ZERO
            for (s, cx, cy), w in rows[(0, x, y)].items():
                if (s, cx, cy) == CENTRE:
                    centre = centre + w
                else:
                    terms.append((position[(cx, cy)], s, w))
            self.terms.append(terms)
            self.to_centre.append(centre)
        self.centre_row = [ZERO] * (len(order) + 1)
        if self.has_centre:
            for label, w in rows[CENTRE].items():
                k = 0 if label == CENTRE else 1 + position[(label[1], label[2])]
                self.centre_row[k] = self.centre_row[k] + w
        self._powers: tuple[int, list[acb]] | None = None
        self._symbol: tuple[dict[tuple[int, int], Laurent] | None] | None = None

    def symbol(self) -> dict[tuple[int, int], Laurent] | None:
        """The sector symbol: for blocks j != 0 that do not ``depart``, S^_j[p, q] = sum_e c_e omega^e at
        omega = zeta_n^j, with the sector offset s of a coupling as the exponent e = s (s <= n/2) or s - n, and a
        circulant's coupling the constant ``fixed``; None when a sector weight is irrational. (The same Laurent
        polynomials serve every such j, so an eigenvalue that is an entry of a triangular block is known exactly for
        every j at once.)"""
        if self._symbol is None:
            entries: dict[tuple[int, int], dict[int, fmpq]] = {}
            for r, terms in enumerate(self.terms):
                for q, s, w in terms:
                    rational = w.as_rational()
                    if rational is None:
                        self._symbol = (None,)
                        return None
                    e = s if 2 * s <= self.n else s - self.n
                    coefficients = entries.setdefault((r, q), {})
                    coefficients[e] = coefficients.get(e, fmpq(0)) + rational
            for p, q, rule in self.circulants:
                coefficients = entries.setdefault((p, q), {})
                coefficients[0] = coefficients.get(0, fmpq(0)) + rule.fixed
            self._symbol = (
                {key: tuple(sorted((e, c) for e, c in cs.items() if c != 0)) for key, cs in entries.items()},
            )
        return self._symbol[0]

    def departs(self, j: int) -> bool:
        """Whether block j is not the ``symbol`` at zeta_n^j: a circulant's entry there differs from its constant."""
        return any(rule.departs(j) for _, _, rule in self.circulants)

    def indices(self) -> range:
        """The blocks that represent the spectrum: 0..n/2 (block n - j is the conjugate of block j)."""
        return range(self.n // 2 + 1)

    def copies(self, j: int) -> int:
        """How often block j's eigenvalues occur in S: once for j = 0 and j = n/2, else twice (j and n - j)."""
        return 1 if j == 0 or 2 * j == self.n else 2

    def orbit(self, j: int) -> tuple[int, ...]:
        """Block j and its conjugate block n - j."""
        return tuple(sorted({j % self.n, (self.n - j) % self.n}))

    def offset(self, j: int) -> int:
        """1 when block j carries the centre as its first row and column (j = 0 of a primal scheme), else 0."""
        return 1 if self.has_centre and j % self.n == 0 else 0

    def size(self, j: int) -> int:
        """The order of block j: the sector-0 points, plus the centre in block 0 of a primal scheme."""
        return len(self.order) + self.offset(j)

    def pattern(self, j: int) -> list[set[int]]:
        """The coupling pattern of block j (structural nonzeros, the same for every j != 0)."""
        offset = self.offset(j)
        out: list[set[int]] = [set() for _ in range(self.size(j))]
        for r, terms in enumerate(self.terms):
            out[r + offset] |= {q + offset for q, _, _ in terms}
            if offset and not self.to_centre[r].is_zero():
                out[r + offset].add(0)
        for p, q, _ in self.circulants:
            out[p + offset].add(q + offset)
        if offset:
            out[0] = {k for k, w in enumerate(self.centre_row) if not w.is_zero()}
        return out

    def exact(self, j: int, rows: list[int] | None = None, columns: list[int] | None = None) -> list[list[Num]]:
        """S^_j (or its submatrix on ``rows`` x ``columns``) exactly, over Q(zeta_n) and the weights' fields."""
        n, offset = self.n, self.offset(j)
        size = self.size(j)
        rows = list(range(size)) if rows is None else rows
        columns = list(range(size)) if columns is None else columns
        where = {c: i for i, c in enumerate(columns)}
        out = [[ZERO] * len(columns) for _ in rows]
        for i, r in enumerate(rows):
            if offset and r == 0:
                for c in columns:
                    out[i][where[c]] = self.centre_row[c]
                continue
            sums: dict[int, list[tuple[Num, int]]] = {}
            for q, s, w in self.terms[r - offset]:
                c = q + offset
                if c in where:
                    sums.setdefault(where[c], []).append((w, j * s))
            for k, terms in sums.items():
                out[i][k] = Num.monomial_sum(terms, n)
            for p, q, rule in self.circulants:
                if p == r - offset and q + offset in where:
                    k = where[q + offset]
                    out[i][k] = out[i][k] + Num.rational(rule.entry(j))
            if offset and 0 in where:
                out[i][where[0]] = self.to_centre[r - offset]
        return out

    def ball(self, j: int) -> acb_mat:
        """S^_j in balls at the working precision."""
        n, offset = self.n, self.offset(j)
        powers = self._zeta_powers()
        size = self.size(j)
        entries = [[acb(0)] * size for _ in range(size)]
        for r, terms in enumerate(self.terms):
            row = entries[r + offset]
            for q, s, w in terms:
                row[q + offset] += w.ball() * powers[(j * s) % n]
            for p, q, rule in self.circulants:
                if p == r:
                    row[q + offset] += acb(rule.entry(j))
            if offset:
                row[0] = self.to_centre[r].ball()
        if offset:
            entries[0] = [w.ball() for w in self.centre_row]
        return acb_mat(entries)

    def _zeta_powers(self) -> list[acb]:
        prec = int(ctx.prec)
        if self._powers is None or self._powers[0] != prec:
            self._powers = (prec, [acb(fmpq(2 * k, self.n)).exp_pi_i() if k else acb(1) for k in range(self.n)])
        return self._powers[1]
