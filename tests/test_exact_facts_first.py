"""The cheap exact facts come first: where a component of x_v is exactly 0 at a corner (Loop n = 3: Y_v at (1, 0)),
umlauf2000 Cor. 4.3 cannot hold, so its sign trees are not built at all, the reason says so, and the certificate
still checks."""

from __future__ import annotations

import json

from rigsub.analysis.certify import certify_valence
from rigsub.analysis.regularity import v_derivative_may_vanish_at_a_corner
from rigsub.api import check
from rigsub.certificate.writer import build_certificate
from rigsub.kernel.model import dumps, write
from rigsub.schemes import get_scheme


def _certified(n: int, depth: int) -> tuple[object, dict[str, object]]:
    scheme = get_scheme("loop", {})
    result = certify_valence(scheme, n, depth=depth, method="bezier")
    certificate = json.loads(dumps(write(build_certificate(result, scheme.patch_layout))))
    return result, certificate


def test_an_exact_zero_of_x_v_is_found_before_any_sign_tree() -> None:
    """Loop n = 3 at depth 16: no tree at all (before: ~77 s of trees, all undecided near (1, 0))."""
    result, certificate = _certified(3, 16)
    assert result.verdict == "inconclusive" and not result.escalate  # type: ignore[attr-defined]
    assert result.proofs.derivative.proofs == ()  # type: ignore[attr-defined]
    reason = result.reason  # type: ignore[attr-defined]
    assert "Y_v = 0 exactly at (1, 0) (patch 0)" in reason and "no sign tree was built" in reason
    assert "proof-step budget" not in reason and "try a larger" not in reason
    assert certificate["characteristic_map"]["cor_4_3"] is None  # type: ignore[index]
    assert "cor-4.3" not in certificate["claim"]["routes"]  # type: ignore[index]
    report = check(certificate)
    assert report.ok, report.reasons


def test_where_x_v_is_positive_at_every_corner_the_trees_prove_cor_4_3() -> None:
    """The control: Loop n = 5 (x_v > 0, umlauf2000 §5) is certified by Cor. 4.3 with its trees recorded."""
    result, certificate = _certified(5, 6)
    assert result.verdict == "certified"  # type: ignore[attr-defined]
    assert result.proofs.derivative.proofs  # type: ignore[attr-defined]
    assert certificate["characteristic_map"]["cor_4_3"]["truth"] == "true"  # type: ignore[index]
    assert check(certificate).ok


def test_the_corner_filter_flags_only_a_corner_that_may_vanish() -> None:
    """Loop n = 3 has Y_v = 0 at a corner (so its ball there holds 0); n = 5 has x_v > 0 at every corner."""
    for n, expected in ((3, True), (5, False)):
        result = certify_valence(get_scheme("loop", {}), n, depth=2, method="bezier")
        assert v_derivative_may_vanish_at_a_corner(result.proofs.cmap) is expected  # type: ignore[union-attr, arg-type]
