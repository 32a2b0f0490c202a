"""Certificate files: bounded, readable names and atomic writes."""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

from rigsub.kernel.model import Certificate, dumps

NAME_LIMIT = 120
"""Longest file name written; parameters that do not fit are replaced by a hash of the canonical parameters."""


def certificate_filename(scheme: str, params: dict[str, str], valence: int) -> str:
    """'loop-n7.json', 'loop-alpha=1_2-n7.json' (one file per scheme, parameters and valence), at most NAME_LIMIT
    characters: long parameter values are replaced by the first 16 hex digits of their SHA-256."""
    safe = re.sub(r"[^0-9A-Za-z.+-]", "_", scheme)[:40]
    parts = [safe]
    for key in sorted(params):
        parts.append(f"{re.sub(r'[^0-9A-Za-z_]', '_', key)[:20]}={re.sub(r'[^0-9A-Za-z.-]', '_', params[key])}")
    name = "-".join([*parts, f"n{valence}"]) + ".json"
    if len(name) <= NAME_LIMIT:
        return name
    digest = hashlib.sha256(dumps(dict(sorted(params.items()))).encode()).hexdigest()[:16]
    return f"{safe}-params={digest}-n{valence}.json"


def write_certificate(certificate: Certificate, directory: Path) -> Path:
    """Write atomically (a temporary file, then a rename) and return the path."""
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / certificate_filename(certificate.scheme.name, certificate.scheme.params, certificate.valence)
    temporary = path.with_suffix(".json.tmp")
    temporary.write_text(dumps(certificate.to_json()))
    temporary.replace(path)
    return path
