"""A paper whose equations cannot be read or evaluated gives entries that say so, not an
internal error and not a NaN in the text."""

from __future__ import annotations

from pathlib import Path

import pytest

from mumodel.symbolic.audit.context import AuditContext
from mumodel.symbolic.audit.entry import MissingError
from mumodel.symbolic.audit.janssen import eq_ph
from mumodel.symbolic.parsing.source import default_paper_path, read_paper


def _with_equation(tmp_path: Path, label: str, body: str) -> AuditContext:
    """The vendored paper with the body of equation ``label`` replaced by ``body``."""
    text = default_paper_path().read_text(encoding="utf-8")
    start = text.index(f"\\label{{{label}}}")
    end = text.index("\\end{equation}", start)
    path = tmp_path / "paper.tex"
    path.write_text(text[:start] + f"\\label{{{label}}} {body}\n" + text[end:], encoding="utf-8")
    return AuditContext(read_paper(path))


def test_an_equation_without_a_relation_is_not_read(tmp_path: Path) -> None:
    ctx = _with_equation(tmp_path, "kj", "")
    with pytest.raises(MissingError, match=r"^eq\. \(9\) holds no relation to read$"):
        ctx.equation("kj")


@pytest.mark.parametrize("lam", [r"\lambda = \frac{d}{0}", r"\lambda = \sqrt{-1}"])
def test_a_printed_formula_without_a_finite_real_value_is_not_read(
    tmp_path: Path, lam: str
) -> None:
    ctx = _with_equation(tmp_path, "lambda", lam)
    with pytest.raises(MissingError, match=r"as printed has no finite real value here"):
        eq_ph(ctx)
