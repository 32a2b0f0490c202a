"""A report written into a directory: report.md, report.json (UTF-8, whatever the locale) and its figures."""

from __future__ import annotations

import importlib.util
import json
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from rigsub.sweep.report import Report, markdown


def write_report(report: Report, out: Path, formats: Sequence[str]) -> Report:
    """Write the report's figures (in each of ``formats``; none without matplotlib, the extra rigsub[plot]), then
    report.md and report.json into ``out``; the report with the figures it names."""
    out.mkdir(parents=True, exist_ok=True)
    figures: list[str] = []
    if importlib.util.find_spec("matplotlib") is not None:
        from rigsub.sweep.figures import write_figures

        figures = write_figures(report, out, formats)
    done = replace(report, figures=figures)
    (out / "report.md").write_text(markdown(done), encoding="utf-8")
    (out / "report.json").write_text(json.dumps(done.to_json(), indent=1, ensure_ascii=False), encoding="utf-8")
    return done
