"""Red team: Reif's criterion (umlauf2000 Thm 3.1) presumes the scheme is C1 away from the extraordinary vertex; the
pieces of the regular part must be proved C1, not assumed.

A scheme file with the linear (triangles) or bilinear (quads) regular rules -- their limit surfaces are piecewise
linear, only C0 -- and an extraordinary vertex rule with lambda = 1/2 passed every test at n = 3: certified
spectrum, positive Jacobian on every piece, x_v > 0, winding number 1. The producer certified them C1 and the
checker accepted the certificates once the eigenvector's recorded balls were widened. The pieces fitted through the
limit mask satisfy the refinement relation (they are the limit surface), so the gap was the join: nothing proved
that neighbouring pieces meet with one tangent plane. The rule: the checker's pieces are accepted only when, for
every cell shape handed out and every edge of it, the pieces of the two cells sharing the edge agree exactly in
value and in both chart derivatives along the edge, for every control point (the regular part is C1). The producer
likewise certifies by the Bézier methods only when Dyn's criterion proves the regular part C1."""

from __future__ import annotations

from typing import Any

import pytest

import rigsub
import rigsub.analysis.certify
from rigsub.check import check_certificate
from rigsub.schemes.file import scheme_from_source
from tests.forging import Data, accepted, genuine, rejected

LINEAR = """
name = "linear-ev"
description = "linear regular rules (C0) on triangles, an extraordinary vertex rule"
lattice = "triangle"
refinement = "primal"

[regular]
vertex = { center = "1", edge = "0" }
edge = { endpoint = "1/2", wing = "0" }

[extraordinary.vertex]
center = "1/2"
edge = "1/(2*n)"
"""

BILINEAR = """
name = "bilinear-ev"
description = "bilinear regular rules (C0) on quads, an extraordinary vertex rule"
lattice = "quad"
refinement = "primal"

[regular]
vertex = { center = "1", edge = "0", diagonal = "0" }
edge = { endpoint = "1/2", wing = "0" }
face = { corner = "1/4" }

[extraordinary.vertex]
center = "1/2"
edge = "1/(2*n)"
diagonal = "0"
"""


def widened(data: Data) -> Data:
    """The eigenvector's recorded balls widened (any forger can: a wider ball that holds the value is a true
    enclosure), so that only the regular part's smoothness can stop the certificate."""
    vector = data["eigenvector"]
    for i, entry in enumerate(vector["entries"]):
        if i != vector["index"]:
            for part in ("re", "im"):
                entry[part]["rad"] = "1*2^-20"
    return data


@pytest.mark.parametrize("text", [LINEAR, BILINEAR], ids=["linear", "bilinear"])
@pytest.mark.parametrize("method", ["auto", "bezier", "all"])
def test_the_producer_never_certifies_a_scheme_whose_regular_part_is_only_c0(text: str, method: str) -> None:
    result = rigsub.certify(scheme_from_source(text, {}), 3, method=method)
    assert result.verdict == "inconclusive"
    assert result.certificate is not None
    report = check_certificate(result.certificate)  # type: ignore[arg-type]
    assert report.verdict != "certified"
    assert "checker error" not in " ".join(report.reasons)


@pytest.mark.parametrize("text", [LINEAR, BILINEAR], ids=["linear", "bilinear"])
def test_the_checker_rejects_their_certificate_from_a_producer_without_the_test(
    text: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(rigsub.analysis.certify, "regular_part_c1", lambda rules: True)
    result = rigsub.certify(scheme_from_source(text, {}), 3, method="bezier")
    data: Any = result.certificate
    assert result.verdict == "certified" and data["claim"]["verdict"] == "certified"  # the false claim
    rejected(widened(data), "the regular stencils' pieces are not C1")


@pytest.mark.parametrize("name", ["loop", "loop-warren", "catmull-clark", "doo-sabin"])
def test_the_shipped_box_spline_schemes_still_check(name: str) -> None:
    accepted(genuine(name, 5), "certified")
