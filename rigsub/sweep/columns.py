"""The store columns a certificate determines (verdict, reason, lambda, mu, p*, curvature, precision, depth): the
sweep writes them from the certificate, and checking a store recomputes them from the verified certificate."""

from __future__ import annotations

import json
from typing import Any

from rigsub.kernel.balls import ball_to_json, decimal_digits
from rigsub.kernel.boundary_model import BoundaryCertificate
from rigsub.kernel.encoding import read_real_ball, real_ball
from rigsub.kernel.model import Certificate

BOUND = ("verdict", "reason", "lambda_", "mu", "p_star", "curvature", "precision", "depth")
"""The Row fields that must agree with the row's certificate."""


def certificate_columns(certificate: Certificate, written: bool = False) -> dict[str, Any]:
    """The bound columns of a store row, from its certificate (balls as decimal JSON at the certificate's
    precision; exact and repeatable, so a recomputation gives the same text).

    ``written``: the certificate is the producer's object, not one read from its text; each ball is then taken as
    a reader of the text gets it back (its radius rounded up to Arb's radius precision), so the columns are those
    a check of the stored text recomputes, without parsing the whole certificate again."""
    spectrum = certificate.spectrum
    digits = decimal_digits(certificate.precision)

    def ball(x: Any) -> str | None:
        if x is None:
            return None
        if isinstance(x, str):
            return json.dumps(x)
        if written:
            x = read_real_ball(real_ball(x), "a store column")
        return json.dumps(ball_to_json(x, digits))

    return {
        "verdict": certificate.claim.verdict.value,
        "reason": certificate.claim.reason,
        "lambda_": None if spectrum is None else ball(spectrum.lambda_),
        "mu": None if spectrum is None else ball(spectrum.mu),
        "p_star": None if spectrum is None else ball(spectrum.p_star),
        "curvature": None if spectrum is None else spectrum.curvature.value,
        "precision": certificate.precision,
        "depth": certificate.depth,
    }


def boundary_certificate_columns(certificate: BoundaryCertificate) -> dict[str, Any]:
    """The bound columns of a boundary scheme's row (biermann-grundel-zorin2015), from its boundary certificate:
    lambda_a of the dominant pair as the row's lambda; mu, p* and curvature do not apply (None)."""
    pair = certificate.spectrum.pair
    lambda_ = None if pair is None else json.dumps(ball_to_json(pair.a.value, decimal_digits(certificate.precision)))
    return {
        "verdict": certificate.claim.verdict.value,
        "reason": certificate.claim.reason,
        "lambda_": lambda_,
        "mu": None,
        "p_star": None,
        "curvature": None,
        "precision": certificate.precision,
        "depth": certificate.depth,
    }
