"""The worked examples run as plain scripts.

Each script in ``examples/`` as a user runs it, ``python SCRIPT``, in a fresh
process and an empty working folder, with warnings as errors.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))


def test_examples_found() -> None:
    assert len(EXAMPLES) >= 6


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_equation_numbers_come_from_the_paper_table(path: Path) -> None:
    """An example cites the paper's equations through ``EQUATION_NUMBERS``, never by a number
    typed into its text."""
    source = path.read_text(encoding="utf-8")
    assert "EQUATION_NUMBERS[" in source
    assert re.findall(r"eqs?\. ?\(\d", source, flags=re.IGNORECASE) == []


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_example_runs_as_a_script(path: Path, tmp_path: Path) -> None:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    proc = subprocess.run(
        [sys.executable, "-W", "error", str(path)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert proc.stdout.strip()  # the numbers a user reads
    assert list(tmp_path.iterdir()) == []  # nothing left in the working folder
