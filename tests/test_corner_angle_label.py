"""A corner's exact angle (scheme.definition.theta) is a label the standalone checker names as unverified: it proves
the corner's kind (convex below 1, concave above), which is what the claim names, and `rigsub check` binds the angle
to the shipped rules. Red team round 6: theta edited from 1/2 to 1/16 and re-hashed was accepted with no word."""

from __future__ import annotations

import json

from rigsub.analysis.boundary.certify import analyse_rules
from rigsub.api import check
from rigsub.certificate.boundary import build_boundary_certificate
from rigsub.check import check_certificate
from rigsub.check.report import UNBOUND
from rigsub.kernel.boundary_model import BoundaryDefinition
from rigsub.kernel.codec import Reader
from rigsub.schemes.boundary import boundary_scheme


def forged_angle(theta: str) -> dict[str, object]:
    scheme = boundary_scheme("loop-corner", {})
    certificate = build_boundary_certificate(analyse_rules(scheme.boundary_rules(3)), scheme)
    data = json.loads(json.dumps(certificate.to_json()))
    data["scheme"]["definition"]["theta"] = theta
    definition = Reader().read(BoundaryDefinition, data["scheme"]["definition"], "scheme.definition")
    data["scheme"]["sha256"] = definition.sha256()
    return data


def test_the_standalone_checker_names_the_angle_a_label() -> None:
    report = check_certificate(forged_angle("1/16"))
    assert report.ok  # the rules recorded are proved: a convex corner
    assert report.binding == UNBOUND and "scheme.definition.theta" in UNBOUND and "convex or concave" in UNBOUND


def test_rigsub_check_binds_the_angle_to_the_rules() -> None:
    report = check(forged_angle("1/16"))
    assert not report.ok and report.bound is False


def test_the_other_side_of_1_is_refused_by_the_standalone_checker() -> None:
    report = check_certificate(forged_angle("3/2"))  # claims convex, theta says concave
    assert not report.ok
