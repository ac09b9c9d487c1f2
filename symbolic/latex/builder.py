"""A small LaTeX builder: documents, environments, escaped text and broken display equations.

The derivation document is assembled from calls on :class:`LatexDocument` instead of string
concatenation, and long display equations are broken by :func:`align_block`: the right side is
split at its top-level ``+``/``-`` signs into rows that fit the configured width (estimated by
:func:`~mumodel.symbolic.latex.width.math_width`), continuation rows indented; when the left
sides are too wide for a two-column ``align``, every row is set in one left-aligned column.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field

from mumodel.symbolic.latex.config import DEFAULT, LatexConfig
from mumodel.symbolic.latex.width import math_width

__all__ = [
    "DisplayLine",
    "LatexDocument",
    "align_block",
    "escape_text",
    "pdf_safe_title",
]

_SPECIALS = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
    "°": r"$^\circ$",
}
# a row's estimate is multiplied by this before it is compared with the width (estimator error)
SAFETY = 1.06


def escape_text(text: str) -> str:
    """Plain text with LaTeX's special characters escaped.

    Examples
    --------
    >>> escape_text("50% of P_0 & more")
    '50\\\\% of P\\\\_0 \\\\& more'
    """
    return "".join(_SPECIALS.get(ch, ch) for ch in text)


def pdf_safe_title(title: str) -> str:
    """A title whose inline math is wrapped for PDF bookmarks (``\\texorpdfstring``).

    Examples
    --------
    >>> pdf_safe_title("The ratio $\\\\eta$")
    'The ratio \\\\texorpdfstring{$\\\\eta$}{eta}'
    """

    def plain(match: re.Match[str]) -> str:
        inner = match.group(1)
        text = re.sub(r"\\([A-Za-z]+)", r"\1", inner)
        text = re.sub(r"[{}_^\\]", "", text)
        return "\\texorpdfstring{$" + inner + "$}{" + text + "}"

    return re.sub(r"\$([^$]+)\$", plain, title)


@dataclass
class LatexDocument:
    """A LaTeX document built piece by piece.

    Examples
    --------
    >>> doc = LatexDocument("article", ["11pt"])
    >>> doc.use("amsmath")
    >>> doc.section("Intro", label="sec:intro")
    >>> doc.paragraph("Text.")
    >>> print(doc.render())
    \\documentclass[11pt]{article}
    \\usepackage{amsmath}
    <BLANKLINE>
    \\begin{document}
    <BLANKLINE>
    \\section{Intro}\\label{sec:intro}
    <BLANKLINE>
    Text.
    <BLANKLINE>
    \\end{document}
    <BLANKLINE>
    """

    documentclass: str
    options: list[str] = field(default_factory=list)
    preamble: list[str] = field(default_factory=list)
    body: list[str] = field(default_factory=list)

    def use(self, package: str, options: str = "") -> None:
        """``\\usepackage[options]{package}``."""
        opt = f"[{options}]" if options else ""
        self.preamble.append(f"\\usepackage{opt}{{{package}}}")

    def define(self, line: str) -> None:
        """A preamble line (``\\newcommand``, ``\\title``, ...)."""
        self.preamble.append(line)

    def raw(self, text: str) -> None:
        """LaTeX appended to the body as it is."""
        self.body.append(text)

    def paragraph(self, text: str) -> None:
        """A paragraph of LaTeX text (separated by blank lines)."""
        self.body.append("\n" + text.strip() + "\n")

    def section(self, title: str, label: str = "", level: str = "section") -> None:
        """``\\section`` (or ``level``) with an optional label."""
        lab = f"\\label{{{label}}}" if label else ""
        self.body.append(f"\n\\{level}{{{pdf_safe_title(title)}}}{lab}")

    def render(self) -> str:
        """The whole document."""
        opts = f"[{','.join(self.options)}]" if self.options else ""
        head = [f"\\documentclass{opts}{{{self.documentclass}}}", *self.preamble]
        return "\n".join([*head, "", "\\begin{document}", *self.body, "", "\\end{document}", ""])


@dataclass(frozen=True)
class DisplayLine:
    """One numbered line of a display: ``lhs = terms...`` (``lhs`` None continues a chain).

    Attributes
    ----------
    lhs : str or None
        LaTeX of the left side.
    terms : tuple of (str, str)
        The right side's top-level terms as ``(sign, latex)``, sign ``"+"`` or ``"-"``.
    label : str
        ``\\label`` of the line's equation number (``""``: unnumbered).
    """

    lhs: str | None
    terms: tuple[tuple[str, str], ...]
    label: str = ""


def _w(tex: str, config: LatexConfig) -> float:
    return SAFETY * math_width(tex) * config.font_size_pt


def _pack(
    terms: Sequence[tuple[str, str]], first_budget: float, budget: float, config: LatexConfig
) -> list[str] | None:
    """Terms packed greedily into rows; ``None`` when one term is wider than its row."""
    op = _w("{}+{}", config)
    rows: list[list[str]] = [[]]
    used = 0.0
    limit = first_budget
    for sign, tex in terms:
        width = _w(tex, config)
        start = not rows[-1]
        extra = width + (0.0 if start and sign == "+" else op if not start else _w("-", config))
        if not start and used + extra > limit:
            rows.append([])
            used, limit, start = 0.0, budget, True
            extra = width + op
        if extra > limit:
            return None
        if start and len(rows) == 1:
            rows[-1].append(f"- {tex}" if sign == "-" else tex)
        elif start:
            rows[-1].append(f"{{}}{sign} {tex}")
        else:
            rows[-1].append(f"{sign} {tex}")
        used += extra
    return [" ".join(r) for r in rows]


def align_block(lines: Sequence[DisplayLine], config: LatexConfig = DEFAULT) -> str:
    """An ``align`` environment with every line fitted to ``config.row_width_pt``.

    Examples
    --------
    >>> print(align_block([DisplayLine("x", (("+", "a"), ("-", "b")), "eq:x")]))
    \\begin{align}
    x &= a - b\\label{eq:x}
    \\end{align}
    """
    width = config.row_width_pt
    rel = _w("{}={}", config)
    indent = _w(r"\quad", config)
    lefts = [_w(line.lhs, config) for line in lines if line.lhs is not None]
    left = max(lefts, default=0.0)
    rows: list[str] | None = None
    if left <= 0.45 * width:
        rows = _two_columns(lines, width - left - rel, width - left - indent, config)
    if rows is None:
        rows = _one_column(lines, width, rel, indent, config)
    return "\\begin{align}\n" + "\\\\\n".join(rows) + "\n\\end{align}"


def _finish(rows: list[str], label: str) -> list[str]:
    """Every row but the last unnumbered; the last carries the label (or no number)."""
    out = [r + r"\notag" for r in rows[:-1]]
    tail = f"\\label{{{label}}}" if label else r"\notag"
    return [*out, rows[-1] + tail]


def _two_columns(
    lines: Sequence[DisplayLine], first: float, cont: float, config: LatexConfig
) -> list[str] | None:
    out: list[str] = []
    for line in lines:
        packed = _pack(line.terms, first, cont, config)
        if packed is None:
            return None
        lhs = line.lhs or ""
        rows = [f"{lhs} &= {packed[0]}".lstrip()]
        rows += [f"&{config.continuation} {p}" for p in packed[1:]]
        out += _finish(rows, line.label)
    return out


def _one_column(
    lines: Sequence[DisplayLine], width: float, rel: float, indent: float, config: LatexConfig
) -> list[str]:
    out: list[str] = []
    for line in lines:
        rows: list[str] = []
        lhs_w = _w(line.lhs, config) if line.lhs is not None else 0.0
        if line.lhs is not None and lhs_w + rel < 0.6 * width:
            packed = _pack(line.terms, width - lhs_w - rel, width - 2 * indent, config)
            if packed is not None:
                rows = [f"& {line.lhs} = {packed[0]}"]
                rows += [f"&\\qquad {p}" for p in packed[1:]]
        if not rows:
            if line.lhs is not None:
                rows.append(f"& {line.lhs}")
            packed = _pack(line.terms, width - indent - rel, width - 2 * indent, config)
            if packed is None:  # a single term wider than the page: set it on its own row
                packed = [
                    f"- {t}" if s == "-" and j == 0 else (t if j == 0 else f"{{}}{s} {t}")
                    for j, (s, t) in enumerate(line.terms)
                ]
            rows.append(f"&{config.continuation} = {packed[0]}")
            rows += [f"&\\qquad {p}" for p in packed[1:]]
        out += _finish(rows, line.label)
    return out
