"""Stated rows next to the extraordinary vertex: the Bézier pieces of the regular part are the characteristic map
only where the refined ring's control points have regular rows; otherwise neither producer nor checker uses them."""

from __future__ import annotations

import dataclasses

import pytest
from flint import fmpq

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
def test_bezier_methods_refuse_a_ring_whose_refined_net_uses_a_stated_row(n: int) -> None:
    r = certify(_EdgeRuleLoop(), n, method="bezier")
    assert r.verdict == "inconclusive"
    assert "stated row reaches the ring's control points" in r.reason
    assert r.proofs is None or r.proofs.cmap is None


def test_checker_rejects_a_bezier_proof_over_a_ring_with_a_stated_row(monkeypatch: pytest.MonkeyPatch) -> None:
    import rigsub.analysis.certify

    monkeypatch.setattr(rigsub.analysis.certify, "ring_is_regular", lambda *_: True)  # a producer that skips it
    forged = certify(_EdgeRuleLoop(), 5, method="bezier")
    assert forged.verdict == "certified"
    report = check_certificate(forged.certificate)
    assert not report.ok
    assert "a control point of the ring refined once" in report.reasons[0]
    assert "has a stated row" in report.reasons[0]


def test_default_method_falls_back_to_the_cone_test() -> None:
    r = certify(_EdgeRuleLoop(), 5)
    assert r.proofs is not None and r.proofs.cmap is None
    assert r.verdict != "certified" or r.checks["injectivity"].method == "cone-test"
    assert check_certificate(r.certificate).ok
