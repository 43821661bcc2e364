"""The README's service and reliability sections are copies of docs/service.md and
docs/reliability.md: headings one level down, links between the docs pointing inside the
README, nothing else different."""

from __future__ import annotations

from pathlib import Path

import pytest

from scripts.publish import as_in_readme as _as_in_readme

ROOT = Path(__file__).resolve().parents[2]

#: docs page → (README heading of its copy, the README heading after the copy)
COPIES = {
    "docs/service.md": ("## The service", "## Clients"),
    "docs/reliability.md": ("## Reliability and access control", "## Measured"),
}


def _readme_section(start: str, stop: str) -> str:
    readme = (ROOT / "README.md").read_text()
    begin = readme.index(start + "\n")
    return readme[begin : readme.index("\n" + stop + "\n", begin) + 1]


@pytest.mark.parametrize("page", sorted(COPIES))
def test_the_readme_copy_is_the_docs_page(page):
    start, stop = COPIES[page]
    docs = _as_in_readme((ROOT / page).read_text()).strip().splitlines()
    copy = _readme_section(start, stop).strip().splitlines()
    # the copy's first heading is the README's name for the section
    assert copy[0] == start
    assert copy[1:] == docs[1:], f"README.md's copy of {page} differs; copy the page again"
