"""The Python examples of the README and docs/ run, and give what they show.

Each Markdown file is run as a doctest (its ``>>>`` lines, in order, sharing one namespace),
from the repository's root, as a reader of a checkout would run them; none writes a file. The
examples use small sizes; the few that need a display or a robot say so and are marked
``+SKIP``. A link to a file of the repository must point at one that exists, so that nothing
sends a reader outside it.
"""

from __future__ import annotations

import doctest
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
EXAMPLES = [p for p in PAGES if ">>> " in p.read_text(encoding="utf-8")]
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
#: Pages linked before they are written: a missing one is allowed, an existing one is checked.
PENDING = {"docs/learning.md", "docs/gymnasium.md", "docs/limits.md"}
#: Markdown links: [text](target).
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


@pytest.mark.parametrize("page", EXAMPLES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_examples_run(page: Path, monkeypatch) -> None:
    monkeypatch.chdir(ROOT)
    failed, tried = doctest.testfile(
        str(page), module_relative=False, optionflags=FLAGS, verbose=False, report=True
    )
    assert tried > 0
    assert failed == 0, f"{failed} of {tried} examples in {page.name} failed (output above)"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_links_stay_in_the_repository(page: Path) -> None:
    text = page.read_text(encoding="utf-8")
    assert "../shared" not in text
    for target in LINK.findall(text):
        if "://" in target or target.startswith("mailto:"):
            continue
        path = (page.parent / target).resolve()
        if path.relative_to(ROOT).as_posix() in PENDING:
            continue
        assert path.exists(), f"{page.name} links to a missing {target}"
