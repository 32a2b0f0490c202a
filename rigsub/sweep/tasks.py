"""One unit of sweep work: certify a scheme at one valence in a worker process, return plain data (never raise)."""

from __future__ import annotations

import datetime
import os
import socket
import time
import traceback
from dataclasses import dataclass
from typing import Any

from rigsub.analysis.certify import certify_valence
from rigsub.certificate import build_certificate
from rigsub.kernel.model import dumps, read_certificate
from rigsub.schemes import get_scheme
from rigsub.sweep.columns import certificate_columns
from rigsub.sweep.store import Row, canonical_params
from rigsub.version import __version__

ERROR = "error"


@dataclass(frozen=True)
class Task:
    """Certify ``scheme`` (a shipped scheme with exact parameters) at ``valence`` with these options."""

    scheme: str
    params: tuple[tuple[str, str], ...]
    valence: int
    prec: int
    max_prec: int | None
    depth: int
    method: str

    def label(self) -> str:
        """A short name of the task for progress and error messages, e.g. ``loop n=7``."""
        return f"{self.scheme} n={self.valence}"


def run_task(task: Task) -> dict[str, Any]:
    """Certify one valence and return the result's fields (an exception becomes an 'error' with its traceback)."""
    start = time.perf_counter()
    worker = f"{socket.gethostname()}:{os.getpid()}"
    try:
        scheme = get_scheme(task.scheme, dict(task.params))
        result = certify_valence(
            scheme, task.valence, prec=task.prec, max_prec=task.max_prec, depth=task.depth, method=task.method
        )
        columns: dict[str, Any] = {
            "verdict": result.verdict,
            "reason": result.reason,
            "lambda_": None,
            "mu": None,
            "p_star": None,
            "curvature": result.spectrum.curvature,
            "precision": result.precision,
            "depth": result.depth,
        }
        text = None
        if result.proofs is not None:
            text = dumps(build_certificate(result, scheme.patch_layout).to_json())
            columns = certificate_columns(read_certificate(text))
        return {
            **columns,
            "seconds": time.perf_counter() - start,
            "worker": worker,
            "certificate": text,
            "traceback": None,
        }
    except Exception as err:  # a defect or an unexpected input: recorded, the sweep goes on
        return failure(f"{type(err).__name__}: {err}", traceback.format_exc(), time.perf_counter() - start, worker)


def failure(reason: str, trace: str, seconds: float = 0.0, worker: str = "-") -> dict[str, Any]:
    """The fields of an 'error' result."""
    return {
        "verdict": ERROR,
        "reason": reason,
        "lambda_": None,
        "mu": None,
        "p_star": None,
        "curvature": None,
        "precision": None,
        "depth": None,
        "seconds": seconds,
        "worker": worker,
        "certificate": None,
        "traceback": trace,
    }


def make_row(task: Task, outcome: dict[str, Any], attempts: int) -> Row:
    """The store row of a task's outcome (keyed by scheme, canonical parameters, valence, rigsub version)."""
    return Row(
        scheme=task.scheme,
        params=canonical_params(dict(task.params)),
        valence=task.valence,
        version=__version__,
        method=task.method,
        attempts=attempts,
        created=datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        **outcome,
    )
