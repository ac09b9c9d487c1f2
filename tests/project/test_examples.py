"""The gallery: the docs build runs every example and fails on an error, and the examples cite
the paper's numbers from its table.

The docs build executes the examples through sphinx-gallery (``docs/conf.py``); ``.ci/run``
also runs each as a user does, ``python -W error SCRIPT`` in a fresh process and an empty
folder (outside this suite, whose time budget the examples' 30 s of CPU would break).
"""

from __future__ import annotations

import re
import runpy
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))


def _gallery_conf() -> dict[str, Any]:
    conf = runpy.run_path(str(ROOT / "docs" / "conf.py"))
    return dict(conf["sphinx_gallery_conf"])


def test_examples_found() -> None:
    assert len(EXAMPLES) >= 6


def test_docs_build_executes_every_example_and_fails_on_an_error() -> None:
    conf = _gallery_conf()
    assert (ROOT / "docs" / conf["examples_dirs"]).resolve() == ROOT / "examples"
    pattern = re.compile(conf["filename_pattern"])
    # sphinx-gallery matches the pattern against the script's path
    assert [p.name for p in EXAMPLES if not pattern.search(str(p))] == []
    assert conf["abort_on_example_error"] is True


def test_generated_gallery_is_git_ignored() -> None:
    ignored = (ROOT / ".gitignore").read_text(encoding="utf-8").splitlines()
    assert f"/docs/{_gallery_conf()['gallery_dirs']}/" in ignored
    assert "/docs/sg_execution_times.rst" in ignored


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_equation_numbers_come_from_the_paper_table(path: Path) -> None:
    """An example cites the paper's equations through ``EQUATION_NUMBERS``, never by a number
    typed into its text."""
    source = path.read_text(encoding="utf-8")
    assert "EQUATION_NUMBERS[" in source
    assert re.findall(r"eqs?\. ?\(\d", source, flags=re.IGNORECASE) == []
