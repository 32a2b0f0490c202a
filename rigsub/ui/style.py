"""The one look of rigsub's figures: a matplotlib style, a marker and colour per verdict, saving in several formats."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from rigsub.kernel.errors import RigsubError

FORMATS = ("png", "svg", "pdf")
"""The image formats written: PNG for screens, SVG and PDF (vector) for papers."""

STYLE: dict[str, Any] = {
    "font.family": "DejaVu Sans",
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "axes.grid": True,
    "grid.color": "#e0e0e0",
    "grid.linewidth": 0.5,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.prop_cycle": "cycler(color=['#1f77b4', '#ff7f0e', '#2ca02c', '#9467bd', '#8c564b', '#e377c2', '#17becf', "
    "'#bcbd22', '#7f7f7f'])",  # matplotlib's tab10 without its red, which marks refuted valences
    "legend.fontsize": 8,
    "legend.frameon": False,
    "lines.linewidth": 1.0,
    "lines.markersize": 5,
    "errorbar.capsize": 2,
    "figure.dpi": 110,
    "savefig.dpi": 150,
    "savefig.bbox": "tight",
    "svg.fonttype": "none",  # text stays text in SVG: searchable, editable in a paper
    "pdf.fonttype": 42,  # TrueType in PDF: embeddable, editable
}
"""The rc parameters every rigsub figure is drawn with (matplotlib.rc_context)."""

VERDICT_MARKERS: dict[str, dict[str, Any]] = {
    "certified": {"marker": "o", "fillstyle": "full"},
    "refuted": {"marker": "X", "fillstyle": "full", "markeredgecolor": "#c62828"},
    "inconclusive": {"marker": "D", "fillstyle": "none"},
    "error": {"marker": "s", "fillstyle": "none", "markeredgecolor": "#616161"},
}
"""How a valence's verdict shows on a curve: certified a filled disc, refuted a cross edged red, inconclusive a
hollow diamond, error a hollow grey square (the curve's colour says the scheme)."""

VERDICT_COLOURS = {
    "certified": "#2e7d32",
    "refuted": "#c62828",
    "inconclusive": "#f9a825",
    "error": "#616161",
    "missing": "#ffffff",
}
"""The fill of a verdict in a C1 map's grid."""


@contextmanager
def figures() -> Iterator[Any]:
    """matplotlib.pyplot drawing to files (Agg) in rigsub's style; a one-line error without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise RigsubError("plotting needs matplotlib: pip install 'rigsub[plot]'") from None
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]
        yield plt


def save(figure: Any, stem: Path, formats: Sequence[str]) -> list[Path]:
    """Write ``figure`` as ``stem.<format>`` for every format (in the order given) and close it; the paths written."""
    import matplotlib.pyplot as plt

    paths = []
    for kind in formats:
        path = stem.parent / f"{stem.name}.{kind}"
        figure.savefig(path, format=kind, metadata=_metadata(kind))
        paths.append(path)
    plt.close(figure)
    return paths


def _metadata(kind: str) -> dict[str, Any]:
    """No creation date in vector files, so the same data give the same bytes."""
    if kind == "svg":
        return {"Date": None}
    if kind == "pdf":
        return {"CreationDate": None}
    return {}


def formats_from(text: str) -> tuple[str, ...]:
    """A comma-separated list of image formats (``png,svg``), each one of FORMATS."""
    kinds = tuple(dict.fromkeys(k.strip().lower().lstrip(".") for k in text.split(",") if k.strip()))
    unknown = [k for k in kinds if k not in FORMATS]
    if unknown or not kinds:
        raise RigsubError(f"--format '{text}': unknown image format (accepted: {', '.join(FORMATS)}, comma-separated)")
    return kinds
