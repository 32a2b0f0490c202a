"""One unit of sweep work: certify a scheme at one valence in a worker process, return plain data (never raise)."""

from __future__ import annotations

import datetime
import os
import socket
import time
import traceback
import zlib
from dataclasses import dataclass
from typing import Any

from rigsub.analysis.boundary.certify import analyse_rules
from rigsub.analysis.certify import certify_valence
from rigsub.certificate import build_certificate
from rigsub.certificate.boundary import build_boundary_certificate
from rigsub.kernel.boundary_model import read_boundary_certificate
from rigsub.kernel.model import dumps
from rigsub.schemes import FileScheme, Scheme, get_scheme
from rigsub.schemes.boundary import BoundaryScheme
from rigsub.schemes.file import scheme_from_source
from rigsub.sweep.columns import boundary_certificate_columns, certificate_columns
from rigsub.sweep.store import Row, canonical_params, scheme_name
from rigsub.version import __version__

ERROR = "error"


@dataclass(frozen=True)
class Task:
    """Certify ``scheme`` at ``valence`` with these options: a shipped scheme by name, or a scheme file whose
    canonical text is ``source`` (the worker rebuilds it; ``scheme`` is then its store key NAME@DIGEST)."""

    scheme: str
    params: tuple[tuple[str, str], ...]
    valence: int
    prec: int
    max_prec: int | None
    depth: int
    method: str
    source: str | None = None

    def build(self) -> Scheme:
        """The scheme with its parameters, in the worker process."""
        if self.source is not None:
            return scheme_from_source(self.source, dict(self.params), scheme_name(self.scheme))
        return get_scheme(self.scheme, dict(self.params))

    def label(self) -> str:
        """A short name of the task for progress and error messages, e.g. ``loop n=7``."""
        return f"{self.scheme} n={self.valence}"


def task_for(scheme: Scheme, valence: int, prec: int, max_prec: int | None, depth: int, method: str) -> Task:
    """The task of certifying ``scheme`` at ``valence`` (a scheme file travels as its canonical text)."""
    params = tuple(sorted(scheme.canonical_params().items()))
    if isinstance(scheme, FileScheme):
        return Task(scheme.store_name, params, valence, prec, max_prec, depth, method, scheme.source)
    return Task(scheme.name, params, valence, prec, max_prec, depth, method)


def run_task(task: Task) -> dict[str, Any]:
    """Certify one valence and return the result's fields (an exception becomes an 'error' with its traceback)."""
    start = time.perf_counter()
    worker = f"{socket.gethostname()}:{os.getpid()}"
    try:
        scheme = task.build()
        if isinstance(scheme, BoundaryScheme):
            return {**boundary_outcome(scheme, task), "seconds": time.perf_counter() - start, "worker": worker}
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
        blob = None
        if result.proofs is not None:
            certificate = build_certificate(result, scheme.patch_layout)
            text = dumps(certificate.to_json())
            columns = certificate_columns(certificate, written=True)
            blob = zlib.compress(text.encode())  # here, in the worker: the coordinator only stores it
        return {
            **columns,
            "seconds": time.perf_counter() - start,
            "worker": worker,
            "certificate": blob,
            "traceback": None,
        }
    except Exception as err:  # a defect or an unexpected input: recorded, the sweep goes on
        return failure(f"{type(err).__name__}: {err}", traceback.format_exc(), time.perf_counter() - start, worker)


def boundary_outcome(scheme: BoundaryScheme, task: Task) -> dict[str, Any]:
    """The row fields of one k of a boundary scheme (biermann-grundel-zorin2015): the bound columns read back from its
    boundary certificate (``boundary_certificate_columns``) and the certificate, compressed."""
    result = analyse_rules(
        scheme.boundary_rules(task.valence), depth=task.depth, bits=task.prec, max_bits=task.max_prec or 1024
    )
    text = dumps(build_boundary_certificate(result, scheme).to_json())
    columns = boundary_certificate_columns(read_boundary_certificate(text))
    return {**columns, "certificate": zlib.compress(text.encode()), "traceback": None}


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
