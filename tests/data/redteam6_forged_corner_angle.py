"""Reproduction (red team round 6, not a test): a boundary certificate's ``scheme.definition.theta`` (the corner angle
/ pi) is checked only for its side of 1 (convex below, concave above); the angle itself is not bound to the rules.

loop-corner k = 3 is certified for theta = 1/2 (gamma = 1/2 - cos(pi/6)/4). Its definition edited to theta = 1/16 and
re-hashed is accepted by the standalone checker as certified ("a convex corner of angle pi/16"); only `rigsub check`'s
binding to the shipped rules notices ("the recorded rules are not rigsub's 'loop-corner' at k = 3").

    .venv/bin/python tests/data/redteam6_forged_corner_angle.py
"""

import json

from rigsub.analysis.boundary.certify import analyse_rules
from rigsub.certificate.boundary import build_boundary_certificate
from rigsub.check import check_certificate
from rigsub.kernel.boundary_model import BoundaryDefinition
from rigsub.kernel.codec import Reader
from rigsub.schemes.boundary import boundary_scheme

scheme = boundary_scheme("loop-corner", {})
data = json.loads(json.dumps(build_boundary_certificate(analyse_rules(scheme.boundary_rules(3)), scheme).to_json()))
data["scheme"]["definition"]["theta"] = "1/16"
data["scheme"]["sha256"] = Reader().read(BoundaryDefinition, data["scheme"]["definition"], "scheme.definition").sha256()
report = check_certificate(data)
print("standalone checker:", "ok" if report.ok else "rejected", report.verdict, report.reasons)
