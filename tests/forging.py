"""Helpers for the checker's tests: genuine certificates (built once per session), edits that forge them, and the
assertions that a forgery is rejected with a reason naming the field."""

from __future__ import annotations

import copy
import os
from functools import cache
from typing import Any

from flint import fmpq

from rigsub import certify
from rigsub.check import CheckReport, check_certificate
from rigsub.kernel.codec import Reader
from rigsub.kernel.model import Definition
from rigsub.schemes import get_scheme
from rigsub.schemes.base import Scheme
from rigsub.schemes.tuned import ReplaceEigenvalue, SwapRoots, Tuned

Data = dict[str, Any]

TUNED: dict[str, Scheme] = {
    "loop-1/8-to-1/10": Tuned(get_scheme("loop"), [ReplaceEigenvalue(1, fmpq(1, 8), fmpq(1, 10))]),
    "loop-1/8-to-3/8": Tuned(get_scheme("loop"), [ReplaceEigenvalue(1, fmpq(1, 8), fmpq(3, 8))]),
    "loop-1/8-to-7/10": Tuned(get_scheme("loop"), [ReplaceEigenvalue(1, fmpq(1, 8), fmpq(7, 10))]),
    "loop-3/8-to-3/8+2^-60": Tuned(get_scheme("loop"), [ReplaceEigenvalue(1, fmpq(3, 8), fmpq(3, 8) + fmpq(1, 2**60))]),
    "loop-1/16-to-1/2-2^-60": Tuned(
        get_scheme("loop"), [ReplaceEigenvalue(1, fmpq(1, 16), fmpq(1, 2) - fmpq(1, 2**60))]
    ),
    "catmull-clark-swap": Tuned(get_scheme("catmull-clark"), [SwapRoots(1, (1, 0))]),
}
"""Tuned schemes the tests use, by a short name (umlauf2005 Procedure 6.4)."""


@cache
def _certificate(name: str, n: int, method: str, params: tuple[tuple[str, str], ...]) -> tuple[str, Data]:
    scheme: str | Scheme = TUNED.get(name, name)
    result = certify(scheme, n, method=method, **dict(params))
    assert result.certificate is not None, (name, n, method, params)
    return result.verdict, result.certificate


def genuine(name: str, n: int, method: str = "auto", **params: str) -> Data:
    """A fresh copy of the producer's certificate (built once per test session). ``name`` is a shipped scheme or a
    key of TUNED."""
    return copy.deepcopy(_certificate(name, n, method, tuple(sorted(params.items())))[1])


def producer_verdict(name: str, n: int, method: str = "auto", **params: str) -> str:
    return _certificate(name, n, method, tuple(sorted(params.items())))[0]


def definition_of(data: Data) -> Definition:
    """The scheme definition of a certificate, read by the kernel's codec."""
    return Reader().read(Definition, data["scheme"]["definition"], "scheme.definition")


def rehash(data: Data) -> Data:
    """Recompute scheme.sha256 after editing the definition (a forger can always do this)."""
    data["scheme"]["sha256"] = definition_of(data).sha256()
    return data


def rejected(data: Data | str | bytes, *fragments: str) -> CheckReport:
    """The checker rejects the certificate, and its reason holds every fragment (the field it names); never as a
    defect of the checker. SHOW_REASONS=1 prints each reason."""
    report = check_certificate(data)
    assert not report.ok, f"accepted a forgery: {report.verified}"
    reason = " | ".join(report.reasons)
    if os.environ.get("SHOW_REASONS"):
        print("REASON:", fragments, "=>", reason[:300])
    assert "checker error" not in reason, reason
    for fragment in fragments:
        assert fragment in reason, f"{fragment!r} not in {reason!r}"
    return report


def accepted(data: Data | str | bytes, verdict: str | None = None) -> CheckReport:
    report = check_certificate(data)
    assert report.ok, report.reasons
    if verdict is not None:
        assert report.verdict == verdict
    return report


def claim_spectrum(data: Data, verdict: str) -> Data:
    """Set every spectral verdict of the certificate (the claim, the spectrum check and the spectrum section)."""
    data["claim"]["verdict"] = verdict
    data["claim"]["checks"]["spectrum"]["verdict"] = verdict
    data["spectrum"]["verdict"] = verdict
    return data


def refuted_by_spectrum(data: Data, condition: str, witnesses: list[Data]) -> Data:
    """Turn a certificate into one that claims a spectral refutation (nothing of the map recorded)."""
    claim_spectrum(data, "refuted")
    spectrum = data["spectrum"]
    spectrum.update(mu=None, mu_blocks=[], curvature="undecided", p_star=None, subdominance=None, mu_defective=None)
    spectrum["refutation"] = {"condition": condition, "witnesses": witnesses}
    for key in ("eigenvector", "characteristic_map", "cones"):
        data[key] = None
    checks = data["claim"]["checks"]
    checks["regularity"] = {"verdict": "not-applicable", "methods": [], "reason": "-"}
    checks["injectivity"] = {"verdict": "not-applicable", "methods": [], "reason": "-"}
    data["claim"]["routes"] = {}
    return data


# -- balls --------------------------------------------------------------------------------------------------------


def dyadic(q: fmpq, bits: int = 200) -> str:
    """q rounded to a dyadic M*2^-bits (exact when q is dyadic with a smaller denominator)."""
    scaled = q * 2**bits
    return f"{int(scaled.p // scaled.q)}*2^{-bits}"


def ball(mid: fmpq | int | str, rad: fmpq | int | str = 0, bits: int = 200) -> dict[str, str]:
    """A real JSON ball of midpoint ``mid`` (rounded to a dyadic) and radius ``rad`` (rounded up)."""
    m, r = fmpq(mid) if not isinstance(mid, fmpq) else mid, fmpq(rad) if not isinstance(rad, fmpq) else rad
    up = r * 2**bits
    radius = f"{-(-int(up.p) // int(up.q))}*2^{-bits}"
    return {"mid": dyadic(m, bits), "rad": radius}


def complex_ball(re: Any, im: Any = 0, rad: Any = 0) -> dict[str, dict[str, str]]:
    return {"re": ball(re, rad), "im": ball(im, rad)}


def value_of(json_ball: dict[str, str]) -> tuple[fmpq, fmpq]:
    """(mid, rad) of a JSON ball as exact rationals."""

    def read(text: str) -> fmpq:
        man, exp = (int(v) for v in text.split("*2^"))
        return fmpq(man) * fmpq(2) ** exp

    return read(json_ball["mid"]), read(json_ball["rad"])


def moved(json_ball: dict[str, str], amount: fmpq, radius: fmpq | None = None) -> dict[str, str]:
    """The ball with its midpoint moved by ``amount`` (and its radius replaced when given), exactly."""
    mid, rad = value_of(json_ball)
    return ball_exact(mid + amount, rad if radius is None else radius)


def ball_exact(mid: fmpq, rad: fmpq) -> dict[str, str]:
    """A JSON ball with exactly this dyadic midpoint and the radius rounded up (exact when it is dyadic)."""
    return {"mid": _exact_dyadic(mid), "rad": _dyadic_above(rad)}


def _exact_dyadic(q: fmpq) -> str:
    bits = 0
    while (q * 2**bits).q != 1:
        bits += 1
        assert bits < 4000, "not a dyadic number"
    return f"{int((q * 2**bits).p)}*2^{-bits}"


def _dyadic_above(q: fmpq, bits: int = 256) -> str:
    """The least M * 2^-b >= q with b the bits of q's denominator if it is a power of 2, else ``bits``."""
    if int(q.q) & (int(q.q) - 1) == 0:
        return _exact_dyadic(q)
    up = q * 2**bits
    return f"{-(-int(up.p) // int(up.q))}*2^{-bits}"


def shifted(json_ball: dict[str, str], relative: str) -> dict[str, str]:
    """The ball with its midpoint moved by about ``relative`` times itself (to 2^-10 if it is 0), radius kept."""
    mid, rad = value_of(json_ball)
    if mid == 0:
        return ball_exact(fmpq(1, 1024), rad)
    bits = 64 + max(0, -int(json_ball["mid"].split("*2^")[1]))
    target = (mid * (1 + fmpq(relative))) * 2**bits
    return ball_exact(fmpq(int(target.p // target.q), 2**bits), rad)
