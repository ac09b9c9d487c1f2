"""The LaTeX builder: escaping, width estimates and the breaking of long display lines."""

from __future__ import annotations

import re

import pytest

from mumodel.symbolic.latex.builder import (
    SAFETY,
    DisplayLine,
    LatexDocument,
    align_block,
    escape_text,
    pdf_safe_title,
)
from mumodel.symbolic.latex.config import LatexConfig
from mumodel.symbolic.latex.width import TEXT, math_width


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("a_b", r"a\_b"),
        ("50%", r"50\%"),
        ("x & y", r"x \& y"),
        ("#1", r"\#1"),
        ("{}", r"\{\}"),
        ("a~b^c", r"a\textasciitilde{}b\textasciicircum{}c"),
        ("back\\slash", r"back\textbackslash{}slash"),
    ],
)
def test_escape_text(text: str, expected: str) -> None:
    assert escape_text(text) == expected


def test_pdf_safe_title_wraps_math_only() -> None:
    assert pdf_safe_title("plain") == "plain"
    assert (
        pdf_safe_title(r"At $\tan\alpha=\mu$")
        == r"At \texorpdfstring{$\tan\alpha=\mu$}{tanalpha=mu}"
    )


@pytest.mark.parametrize(
    ("narrow", "wide"),
    [
        ("x", "xx"),
        ("x_{i}", "x i"),  # subscripts are set smaller
        (r"\frac{a}{b}", "a+b"),  # a fraction is as wide as its wider part
        ("a+b", "a+b+c"),
        (r"\left(x\right)", r"\left(\frac{x}{y}\right)"),  # delimiters grow around fractions
        (r"\sin {x}", r"\sin {x} \cos {x}"),
    ],
)
def test_width_is_monotone(narrow: str, wide: str) -> None:
    assert math_width(narrow) < math_width(wide)


def test_width_styles() -> None:
    # a fraction's parts are in text style in a display; text-style fractions shrink further
    assert math_width(r"\frac{\frac{a}{b}}{c}") < math_width(r"\frac{a}{b}") + math_width("c")
    # limits below the sum in a display, beside it in text style
    assert math_width(r"\sum_{k=0}^{i} x") < math_width(r"\sum_{k=0}^{i} x", TEXT)
    # binary operators lose their spacing in scripts
    assert math_width("x^{a+b}") < math_width("x") + 0.7 * math_width("a+b")


def _terms(
    n: int, tex: str = r"\mu_{i,i + 1} P_{i,i + 1} \cos {\alpha_{i,i + 1}}"
) -> tuple[tuple[str, str], ...]:
    return tuple(("+" if j % 2 else "-", tex) for j in range(n))


def _rows(block: str) -> list[str]:
    body = block.split("\n", 1)[1].rsplit("\n", 1)[0]
    return body.split("\\\\\n")


def test_short_line_is_one_row() -> None:
    block = align_block([DisplayLine("F_{x}", _terms(2), "eq:a")])
    assert block.count("\\\\") == 0
    assert block.endswith("\\label{eq:a}\n\\end{align}")


def test_long_line_is_broken_at_signs_and_every_row_fits() -> None:
    config = LatexConfig()
    block = align_block([DisplayLine("F_{x}", _terms(9), "eq:a")], config)
    rows = _rows(block)
    assert len(rows) > 2
    # only the last row is numbered, the others are \notag
    assert all(r.endswith("\\notag") for r in rows[:-1])
    assert rows[-1].endswith("\\label{eq:a}")
    # continuation rows are indented and start with a binary sign
    assert all(re.match(r"&\\quad \{\}[+-] ", r) for r in rows[1:])
    for r in rows:
        visible = r.replace("\\notag", "").replace("\\label{eq:a}", "").replace("&", "")
        assert SAFETY * math_width(visible) * config.font_size_pt <= config.row_width_pt + 1
    # nothing is lost: the nine terms are all there
    assert block.count(r"\cos {\alpha_{i,i + 1}}") == 9


def test_narrower_page_gives_more_rows() -> None:
    line = [DisplayLine("F_{x}", _terms(9), "eq:a")]
    wide = _rows(align_block(line, LatexConfig()))
    narrow = _rows(align_block(line, LatexConfig(text_width_pt=300.0)))
    assert len(narrow) > len(wide)


def test_wide_left_side_sets_one_column() -> None:
    lhs = " + ".join([r"\mu_{i,i + 1} P_{i,i + 1} \cos {\alpha_{i,i + 1}}"] * 4)
    block = align_block([DisplayLine(lhs, _terms(3), "eq:b")])
    rows = _rows(block)
    # every row starts with the alignment point: one left-aligned column
    assert all(r.startswith("&") for r in rows)
    assert rows[0].startswith("& " + lhs)


def test_chain_lines_share_the_alignment() -> None:
    block = align_block(
        [DisplayLine("x", (("+", "a"),), "eq:c"), DisplayLine(None, (("+", "b"),), "eq:c:2")]
    )
    assert _rows(block) == ["x &= a\\label{eq:c}", "&= b\\label{eq:c:2}"]


def test_document_builder_renders_in_order() -> None:
    doc = LatexDocument("article")
    doc.use("geometry", "margin=2cm")
    doc.section("A $x$ title", "sec:a")
    doc.raw("\\item one")
    text = doc.render()
    assert text.index("\\usepackage[margin=2cm]{geometry}") < text.index("\\begin{document}")
    assert "\\section{A \\texorpdfstring{$x$}{x} title}\\label{sec:a}" in text
    assert text.index("\\section{A") < text.index("\\item one")
    assert text.rstrip().endswith("\\end{document}")
