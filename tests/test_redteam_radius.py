"""Red team: S must act on every control point of the surface over the ring Omega.

Reif's analysis (umlauf2000 §2-3) reads the spectrum of the subdivision matrix of the control points that determine
the surface over Omega. A scheme file (or a forged definition) may state a smaller radius: Loop at n = 3 with radius
1 acts on the centre and its n neighbours only, and its spectrum lost the eigenvalue 1/8 of the 2- and 3-rings:
mu came out 1/16 = lambda^2 ('bounded', p* = inf, Constraint 6.1 holds) where the truth is mu = 1/8 > lambda^2
('divergent', p* = 4, reif-schroeder2001 Thm 2), and the checker accepted the certificate. The rule: the checker
derives the control points of its own pieces over Omega and requires every one to be a point of the neighbourhood
(for schemes with polynomial pieces); the producer refuses a scheme-file radius below the operator's own."""

from __future__ import annotations

from fractions import Fraction

import pytest

import rigsub
import rigsub.schemes.file as file
from rigsub.check import check_certificate
from rigsub.kernel.errors import SchemeError
from rigsub.schemes.file import scheme_from_source
from tests.forging import Data, accepted, genuine, rehash, rejected

LOOP = """
name = "loop-small"
description = "Loop's rules on a neighbourhood of radius {radius}"
lattice = "triangle"
refinement = "primal"
radius = "{radius}"

[regular]
vertex = {{ center = "5/8", edge = "1/16" }}
edge = {{ endpoint = "3/8", wing = "1/8" }}

[extraordinary.vertex]
center = "3/8 + (3/8 + cos(2*pi/n)/4)**2"
edge = "(1 - (3/8 + (3/8 + cos(2*pi/n)/4)**2))/n"
"""


@pytest.mark.parametrize("radius", ["1", "2", "5/2"])
def test_the_producer_refuses_a_radius_below_the_operators(radius: str) -> None:
    with pytest.raises(SchemeError, match="radius"):
        scheme_from_source(LOOP.format(radius=radius), {})


def test_the_checker_rejects_a_neighbourhood_without_the_rings_control_points(monkeypatch: pytest.MonkeyPatch) -> None:
    """The certificate of a producer that accepts radius 1 (its bound lifted): a false curvature class."""
    monkeypatch.setattr(file, "radius_floor", lambda op: Fraction(0))
    result = rigsub.certify(scheme_from_source(LOOP.format(radius="1"), {}), 3)
    data: Data = result.certificate  # type: ignore[assignment]
    assert data["spectrum"]["curvature"] == "bounded"  # the false claim: mu = 1/16 on the 1-ring
    rejected(data, "scheme.definition.radius", "control point")


@pytest.mark.parametrize("radius", ["1", "2"])
def test_a_forged_smaller_radius_is_rejected_naming_the_point(radius: str) -> None:
    data = genuine("loop", 5)
    data["scheme"]["definition"]["radius"] = radius
    rejected(rehash(data), "scheme.definition.radius", "control point")


@pytest.mark.parametrize("name", ["loop", "catmull-clark", "doo-sabin", "midpoint"])
def test_the_operators_own_radius_still_checks(name: str) -> None:
    accepted(genuine(name, 5), "certified")
    assert check_certificate(genuine(name, 4)).ok
