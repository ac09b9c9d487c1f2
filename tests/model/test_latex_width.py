"""The width estimator against the widths pdflatex measures (needs TeX; never skipped in CI)."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from mumodel.symbolic.document import render_document
from mumodel.symbolic.latex.builder import SAFETY
from mumodel.symbolic.latex.config import DEFAULT
from mumodel.symbolic.latex.width import math_width


def _rows(text: str) -> list[str]:
    rows = []
    for block in re.findall(r"\\begin\{align\}\n(.*?)\n\\end\{align\}", text, flags=re.S):
        for row in block.split("\\\\\n"):
            row = re.sub(r"\\label\{[^}]*\}|\\notag", "", row).replace("&", "")
            rows.append(row.strip())
    return rows


def _measure(rows: list[str], work: Path) -> list[float]:
    boxes = "\n".join(
        f"\\setbox0\\hbox{{$\\displaystyle {r}$}}\\typeout{{WIDTH {j} \\the\\wd0}}"
        for j, r in enumerate(rows)
    )
    (work / "m.tex").write_text(
        f"\\documentclass[{DEFAULT.font_size_pt}pt]{{article}}\\usepackage{{amsmath,amssymb}}"
        f"\\begin{{document}}\n{boxes}\n\\end{{document}}\n"
    )
    out = subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "m.tex"],
        cwd=work,
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    ).stdout
    widths = {int(j): float(w) for j, w in re.findall(r"WIDTH (\d+) ([\d.]+)pt", out)}
    assert len(widths) == len(rows), out[-2000:]
    return [widths[j] for j in range(len(rows))]


@pytest.mark.tex
def test_estimate_is_close_and_errs_wide(tmp_path: Path) -> None:
    """Every displayed row: the estimate (with the builder's safety factor) is at least the
    measured width minus 3 pt, and never more than twice it."""
    if shutil.which("pdflatex") is None:
        if os.environ.get("CI") == "true":
            pytest.fail("pdflatex is required in CI")
        pytest.skip("pdflatex not installed")
    rows = [r for r in _rows(render_document(use_audit=False)) if r]
    assert len(rows) > 40
    measured = _measure(rows, tmp_path)
    too_narrow = []
    for row, real in zip(rows, measured, strict=True):
        estimate = SAFETY * math_width(row) * DEFAULT.font_size_pt
        if estimate < real - 3.0:
            too_narrow.append((round(estimate, 1), real, row[:80]))
        assert estimate <= 2 * real + 10, row
    assert too_narrow == []
