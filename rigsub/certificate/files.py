"""Certificate files: bounded, readable names and atomic writes."""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path

from rigsub.kernel.model import Certificate, dumps

MAX_FILENAME = 120
"""Certificate file names stay within this many characters (file systems allow 255 bytes)."""


def certificate_filename(scheme: str, params: dict[str, str], valence: int) -> str:
    """'loop-n7.json', 'loop-alpha=1_2-n7.json' (one file per scheme, parameters and valence).

    When the readable name would exceed ``MAX_FILENAME`` characters (a 300-digit parameter), the parameters are
    replaced by the first 16 hex digits of the SHA-256 of the scheme and its canonical parameters:
    'loop-p3f9c...-n7.json'.
    """
    name = re.sub(r"[^0-9A-Za-z.+_-]", "_", scheme)
    parts = [name]
    for key in sorted(params):
        parts.append(f"{key}={re.sub(r'[^0-9A-Za-z.-]', '_', params[key])}")
    parts.append(f"n{valence}")
    readable = "-".join(parts) + ".json"
    if len(readable) <= MAX_FILENAME:
        return readable
    canonical = json.dumps(dict(sorted(params.items())), separators=(",", ":"))
    digest = hashlib.sha256(f"{scheme}\n{canonical}".encode()).hexdigest()[:16]
    return f"{name[:48]}-p{digest}-n{valence}.json"


def write_certificate(certificate: Certificate, directory: Path) -> Path:
    """Write atomically (a temporary file, then a rename) and return the path."""
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / certificate_filename(certificate.scheme.name, certificate.scheme.params, certificate.valence)
    temporary = path.with_suffix(".json.tmp")
    temporary.write_text(dumps(certificate.to_json()), encoding="utf-8")
    temporary.replace(path)
    return path


__all__ = ["MAX_FILENAME", "certificate_filename", "write_certificate"]
