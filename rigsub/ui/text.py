"""Text for streams that may not be UTF-8: Unicode where the encoding has the character, ASCII words where not."""

from __future__ import annotations

import codecs
import io
import sys
from typing import TextIO

ASCII = {
    "λ": "lambda",
    "μ": "mu",
    "γ": "gamma",
    "ζ": "zeta",
    "π": "pi",
    "θ": "theta",
    "ω": "omega",
    "Ω": "Omega",
    "∇": "nabla",
    "∞": "inf",
    "✓": "ok",
    "✗": "x",
    "±": "+-",
    "−": "-",
    "–": "-",
    "—": "-",
    "…": "...",
    "²": "^2",
    "≤": "<=",
    "≥": ">=",
    "≠": "!=",
    "→": "->",
    "×": "x",
    "é": "e",
    "·": "|",
    "₃": "3",
}
"""What a character becomes on a stream whose encoding lacks it (anything else becomes '?')."""

ERRORS = "rigsub-ascii"
"""The codec error handler that writes ``ASCII`` words for characters an encoding lacks."""


def _ascii_words(error: UnicodeError) -> tuple[str | bytes, int]:
    if not isinstance(error, UnicodeEncodeError):
        raise error
    lacking = error.object[error.start : error.end]
    if all(0xDC80 <= ord(c) <= 0xDCFF for c in lacking):  # bytes a C locale read in (file names): give them back
        return codecs.lookup_error("surrogateescape")(error)
    return "".join(ASCII.get(c, "?") for c in lacking), error.end


codecs.register_error(ERRORS, _ascii_words)


def for_stream(text: str, stream: TextIO | None = None) -> str:
    """``text`` as ``stream`` (default: stdout) can show it: unchanged where its encoding has every character, with
    ASCII words (λ -> lambda, ✓ -> ok) for the characters it lacks. Tables apply this to their cells before
    measuring them, so columns stay aligned."""
    encoding = getattr(stream or sys.stdout, "encoding", None) or "utf-8"
    try:
        return text.encode(encoding, ERRORS).decode(encoding)
    except LookupError:  # an encoding Python does not know: ASCII is safe
        return text.encode("ascii", ERRORS).decode("ascii")


def degrade_standard_streams() -> None:
    """Make stdout and stderr write ASCII words instead of raising UnicodeEncodeError for characters their encoding
    lacks (PYTHONIOENCODING=cp1252, a C locale): the safety net behind ``for_stream``."""
    for stream in (sys.stdout, sys.stderr):
        lenient = stream.errors not in ("strict", "surrogateescape")  # e.g. stderr's backslashreplace: never fails
        if isinstance(stream, io.TextIOWrapper) and not lenient and not _unicode(stream.encoding):
            stream.reconfigure(errors=ERRORS)


def _unicode(encoding: str) -> bool:
    try:
        return codecs.lookup(encoding).name.startswith("utf")
    except LookupError:
        return False
