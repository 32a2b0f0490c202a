"""Stated rows next to the extraordinary vertex: the Bézier pieces of the regular part are the characteristic map
only where the refined ring's control points have regular rows, so the ring moves out to 2^k Omega; a producer that
keeps Omega anyway is rejected by the checker, and where no ring avoids the stated rows neither uses the pieces."""

from __future__ import annotations

import dataclasses

import pytest
from flint import fmpq

import rigsub.analysis.certify
import rigsub.certificate.definition
from rigsub import certify
from rigsub.check import check_certificate
from rigsub.schemes import get_scheme
from rigsub.schemes.base import Scheme
from rigsub.subdivision.lattice import CENTER, UNIT
from rigsub.subdivision.matrix import build_subdivision_matrix
from rigsub.subdivision.rules import Rules, stated


class _EdgeRuleLoop(Scheme):
    """Loop's scheme with the new edge points next to the extraordinary vertex moved by 1/32 towards it."""

    name = "edge-rule-loop-test"
    patch_layout = get_scheme("loop").patch_layout

    def rules(self, n: int) -> Rules:
        base = get_scheme("loop").rules(n)
        point = (0, UNIT, 0)
        row = dict(build_subdivision_matrix(base).row(point))
        row[CENTER] = row[CENTER] + fmpq(1, 32)
        row[(0, UNIT, 0)] = row[(0, UNIT, 0)] - fmpq(1, 32)
        return dataclasses.replace(base, name=self.name, stated=(*base.stated, *stated({point: row})))


@pytest.mark.parametrize("n", [4, 5, 7])
def test_an_edge_rule_moves_the_bezier_ring_to_2_omega(n: int) -> None:
    r = certify(_EdgeRuleLoop(), n, method="bezier")
    assert r.verdict == "certified", r.reason
    assert r.proofs is not None and r.proofs.cmap is not None
    assert len(r.proofs.cmap.patches) == 12
    assert min(p[0] + p[1] for patch in r.proofs.cmap.patches for p in patch.cell) == 2 * UNIT
    assert check_certificate(r.certificate).ok  # type: ignore[arg-type]


def test_checker_rejects_a_bezier_proof_over_omega_with_a_stated_row(monkeypatch: pytest.MonkeyPatch) -> None:
    for module in (rigsub.analysis.certify, rigsub.certificate.definition):
        monkeypatch.setattr(module, "ring_scale", lambda *_: 0)  # a producer that keeps Omega
    forged = certify(_EdgeRuleLoop(), 5, method="bezier")
    assert forged.verdict == "certified"
    report = check_certificate(forged.certificate)  # type: ignore[arg-type]
    assert not report.ok
    assert (
        "scheme.definition.patches.ring_cells is Omega: a control point of the ring refined once" in report.reasons[0]
    )
    assert "is not beyond the stated rows" in report.reasons[0]
    assert "the smallest ring that avoids them is 2 Omega" in report.reasons[0]


def test_without_a_ring_that_avoids_the_stated_rows_the_bezier_methods_are_refused(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    for module in (rigsub.analysis.certify, rigsub.certificate.definition):
        monkeypatch.setattr(module, "ring_scale", lambda *_: None)  # as if no ring 2^k Omega avoided the row
    r = certify(_EdgeRuleLoop(), 5, method="bezier")
    assert r.verdict == "inconclusive"
    assert "stated row reaches the ring's control points" in r.reason
    assert r.proofs is None or r.proofs.cmap is None
    r = certify(_EdgeRuleLoop(), 5)
    assert r.proofs is not None and r.proofs.cmap is None
    assert r.verdict != "certified" or r.checks["injectivity"].method == "cone-test"
    report = check_certificate(r.certificate)  # type: ignore[arg-type]
    assert not report.ok  # the checker derives the ring whatever the proofs: these rules give 2 Omega, not Omega
    assert "scheme.definition.patches.ring_cells is Omega" in report.reasons[0]
