"""The documentation's README includes find their sections: each marker pair occurs once, in order.

The docs pages include README sections with MyST ``{include}`` between HTML-comment markers
(``<!-- name:start -->`` ... ``<!-- name:end -->``); MyST takes the first occurrence of a marker,
so a repeated or missing marker would include the wrong text or fail only in the docs build.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")
INCLUDE = re.compile(
    r"```\{include\} \.\./README\.md\n:start-after: (<!-- (\w+):start -->)\n"
    r":end-before: (<!-- \2:end -->)\n```"
)


def _includes() -> list[tuple[str, str, str]]:
    out = []
    for page in sorted((ROOT / "docs").glob("*.md")):
        text = page.read_text(encoding="utf-8")
        for start, _name, end in INCLUDE.findall(text):
            out.append((page.name, start, end))
    return out


def test_pages_include_readme_sections() -> None:
    names = {start for _page, start, _end in _includes()}
    assert "<!-- differences:start -->" in names  # the audit's findings page
    assert "<!-- conventions:start -->" in names


@pytest.mark.parametrize(("page", "start", "end"), _includes(), ids=lambda v: str(v))
def test_marker_pair_once_and_in_order(page: str, start: str, end: str) -> None:
    assert README.count(start) == 1, f"{page}: {start} must occur once in README.md"
    assert README.count(end) == 1, f"{page}: {end} must occur once in README.md"
    assert README.index(start) < README.index(end), f"{page}: {end} comes before {start}"
