"""Red team, round 5: attacks on what this session added (the n-gon rule in frequency form, spectral claims on
Doo-Sabin certificates, the checker split, the precision-weighted proof budget of boundary certificates).

Boundary separations: BGZ Thm 4.4 (4) is proved by separating lines, one per orbit exponent, patch, mirror and de
Casteljau sub-piece; the checker re-proves each one (its sub-piece subdivided from the whole piece, every control
point compared). They were not counted against the proof-step budget: loop-boundary k = 3's 114 genuine lines, each
split into its 4^5 sub-pieces at depth 5 (116736 lines, all valid), were accepted after about two minutes of
re-proving. The rule: a separation counts SEPARATION_STEPS proof steps, weighted by the recorded precision like every
other proof step, counted while reading (kernel.codec.ProofSteps), so an oversized covering is malformed input and
nothing of it is re-proved; the producer pays for its lines from the same budget."""

from __future__ import annotations

import copy
import itertools
import json
from functools import cache
from typing import Any

from rigsub.analysis.boundary.certify import analyse_rules
from rigsub.certificate.boundary import build_boundary_certificate
from rigsub.check.ring import ring
from rigsub.kernel.limits import MAX_PROOF_STEPS, SEPARATION_STEPS
from rigsub.schemes.boundary import boundary_scheme
from tests.forging import accepted, rejected


@cache
def _loop_boundary_3() -> str:
    scheme = boundary_scheme("loop-boundary", {})
    return json.dumps(build_boundary_certificate(analyse_rules(scheme.boundary_rules(3)), scheme).to_json())


def split_separations(depth: int) -> dict[str, Any]:
    """loop-boundary k = 3 with every separating line recorded again for each of its piece's 4^depth sub-pieces (the
    same line separates every sub-piece: its control points are convex combinations of the piece's)."""
    data = copy.deepcopy(json.loads(_loop_boundary_3()))
    injectivity = data["characteristic_map"]["injectivity"]
    injectivity["separations"] = [
        {**line, "path": list(path)}
        for line in injectivity["separations"]
        for path in itertools.product(range(4), repeat=depth)
    ]
    return data


def test_oversized_separations_are_refused_before_any_is_reproved() -> None:
    data = split_separations(5)
    lines = len(data["characteristic_map"]["injectivity"]["separations"])
    assert lines * SEPARATION_STEPS > MAX_PROOF_STEPS
    rejected(data, "characteristic_map.injectivity.separations", "proof steps")


def test_needless_but_affordable_separations_still_check() -> None:
    accepted(split_separations(1), "certified")  # negative control: a genuine finer covering within the budget


# -- huge coefficients: the definition's digest ---------------------------------------------------------------------
# The checker hashes the definition (scheme.sha256) by writing every weight again. Python's int -> str conversion is
# quadratic in the digits: a forged Doo-Sabin definition whose circulant parts hold 2048 cosines of 19000 digits
# (74 MiB) spent about 47 s in that conversion alone before any proof. The rule: the codec writes big numbers with
# FLINT's quasi-linear decimal conversion. Timing-free: Python's int is a tripwire inside the encoder.


class IntTripwire(Exception):
    """Raised when the encoder converts a number through Python's int (quadratic to print)."""


def test_the_definition_digest_writes_numbers_without_python_int(monkeypatch: Any) -> None:
    from flint import arb, fmpq

    from rigsub.kernel import encoding
    from tests.forging import definition_of, genuine

    definition = definition_of(genuine("doo-sabin", 5))
    before = definition.sha256()

    def trip(*_: Any) -> Any:
        raise IntTripwire

    monkeypatch.setattr(encoding, "int", trip, raising=False)
    assert definition.sha256() == before
    assert encoding.rational(fmpq(-(10**300) - 1, 3)) == f"{-(10**300) - 1}/3"
    assert encoding.dyadic(arb(fmpq(-3, 4)).mid()) == "-3*2^-2"


# -- huge coefficients: exact linear algebra ------------------------------------------------------------------------
# The bound on exact work counted products of degree phi(N), not the size of the numbers multiplied. Doo-Sabin's
# neighbourhood at radius 6 (36 points per sector) with every row the same rank-one rule of 500-digit weights (all
# eigenvalues 0 but one: no ball isolates them, so the checker factors the exact characteristic polynomial) ran
# 145 s before it failed; 2000-digit weights, over 4 minutes (Berkowitz's intermediates grow to 36 x the entries'
# bits). The rule: an exact step's work also counts the bits its numbers grow to (check.algebra.exact_work), so it
# answers 'not decided' at once. Timing-free: the exact characteristic polynomial is a tripwire.


def rank_one_rows(data: dict[str, Any], size: int, digits: int) -> dict[str, Any]:
    """Every sector-0 point of a size x size dual neighbourhood gets the row sum_q v_q (0, q) with v symmetric
    under x <-> y (so S commutes with the reflection), v_q of ``digits`` digits summing to 1."""
    from fractions import Fraction

    from tests.forging import rehash

    definition = data["scheme"]["definition"]
    coords = [3 + 6 * k for k in range(size)]
    definition["radius"] = str(Fraction(coords[-1] + 3, 6))
    points = [(a, b) for a in coords for b in coords]
    big = 10**digits
    raw = {(a, b): Fraction(big + 7 * min(a, b) + 13 * max(a, b), big) for a, b in points}
    total = sum(raw.values())
    row = [{"at": list(q), "sector": 0, "weight": str(raw[q] / total)} for q in points]
    definition["extraordinary"] = [{"point": list(p), "row": row} for p in points]
    # the ring these rows give (4 Omega: their reach), as a forger records it (check_recorded_ring)
    definition["patches"]["ring_cells"] = [[list(q) for q in cell] for cell in ring(definition["lattice"], 2)]
    return rehash(data)


def test_exact_work_counts_the_size_of_the_numbers(monkeypatch: Any) -> None:
    from rigsub.check import algebra
    from tests.forging import genuine

    def trip(*_: Any) -> Any:
        raise AssertionError("an exact characteristic polynomial of huge numbers was computed")

    monkeypatch.setattr(algebra, "berkowitz", trip)
    report = rejected(rank_one_rows(genuine("doo-sabin", 5), 6, 500), "bound on exact work")
    assert "not decided" in " | ".join(report.reasons)
