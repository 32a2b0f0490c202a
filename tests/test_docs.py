"""The examples of the README and the documentation guides run as written (their ``>>>`` lines are doctests)."""

from __future__ import annotations

import doctest
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
BLOCK = re.compile(r"^```python\n(.*?)^```$", re.MULTILINE | re.DOTALL)


def examples(page: Path) -> list[tuple[int, str]]:
    """The python code blocks of a page that hold doctest examples, with their line numbers."""
    text = page.read_text(encoding="utf-8")
    found = []
    for match in BLOCK.finditer(text):
        if ">>>" in match.group(1):
            found.append((text[: match.start()].count("\n") + 2, match.group(1)))
    return found


@pytest.mark.parametrize("page", [p for p in PAGES if examples(p)], ids=lambda p: str(p.relative_to(ROOT)))
def test_examples_run_as_written(page: Path) -> None:
    parser, runner = doctest.DocTestParser(), doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    globs: dict[str, object] = {}
    for line, block in examples(page):
        test = parser.get_doctest(block, globs, f"{page.name}:{line}", str(page), line)
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.attempted > 0 and result.failed == 0, f"{result.failed} of {result.attempted} examples fail"


def test_the_readme_has_examples() -> None:
    """Negative control: the extraction finds the README's library example (a broken pattern would test nothing)."""
    assert any("rigsub.spectrum" in block for _, block in examples(ROOT / "README.md"))
