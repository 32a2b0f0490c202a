"""MkDocs hook: pages take their guides from README.md and CHANGELOG.md, so the docs never drift from them.

A line ``<!-- readme: HEADING -->`` is replaced by the README section under ``## HEADING`` (without the heading
itself, up to the next ``## `` heading); ``<!-- readme: intro -->`` by the text before the first section;
``<!-- include: FILE -->`` by a whole file of the repository (its first ``# `` title dropped). A section or file
that does not exist fails the build. Links into ``docs/`` (the README's images) are made relative to the page.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from mkdocs.exceptions import PluginError

ROOT = Path(__file__).resolve().parents[2]
DIRECTIVE = re.compile(r"^<!-- (readme|include): (.+?) -->$", re.MULTILINE)


def readme_section(heading: str) -> str:
    """The README text under ``## heading`` (or before the first ``## `` for ``intro``), without the heading."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    parts = re.split(r"^## (.+)$", text, flags=re.MULTILINE)
    if heading == "intro":
        return "\n".join(line for line in parts[0].splitlines() if not line.startswith("# ")).strip()
    for title, body in zip(parts[1::2], parts[2::2], strict=True):
        if title.strip() == heading:
            return body.strip()
    raise PluginError(f"README.md has no section '## {heading}'")


def whole_file(name: str) -> str:
    """A file of the repository, without its first '# ' title line."""
    path = ROOT / name
    if not path.is_file():
        raise PluginError(f"no file {name} to include")
    lines = path.read_text(encoding="utf-8").splitlines()
    if lines and lines[0].startswith("# "):
        lines = lines[1:]
    return "\n".join(lines).strip()


def on_page_markdown(markdown: str, page: Any, **_: Any) -> str:
    """Replace each directive of a page by the text it names."""
    up = "../" * page.file.src_uri.count("/")

    def expand(match: re.Match[str]) -> str:
        kind, name = match.group(1), match.group(2).strip()
        text = readme_section(name) if kind == "readme" else whole_file(name)
        return text.replace("](docs/", f"]({up}")

    return DIRECTIVE.sub(expand, markdown)
