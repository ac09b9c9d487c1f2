"""Renderers of the audit: plain-text table, JSON, a LaTeX section body, Markdown.

The fields ``printed``, ``derived`` and ``detail`` of an entry are prose with inline ``$...$``
math.  The ``tex`` renderer escapes the prose and keeps the math; its output is a section body
(no ``\\section``, no preamble) that compiles with pdflatex in an ``article`` with ``amsmath``.
"""

from __future__ import annotations

import json
import re
import textwrap
from collections import Counter
from collections.abc import Sequence

from mumodel.numeric.errors import ParameterError
from mumodel.numeric.formats import AUDIT_FORMATS
from mumodel.symbolic.audit.entries import STATUSES, AuditEntry
from mumodel.symbolic.latex.builder import escape_text

__all__ = ["FORMATS", "render", "tex_prose"]

FORMATS = AUDIT_FORMATS


def _split_math(text: str) -> list[tuple[bool, str]]:
    """``[(is_math, piece), ...]`` for prose with inline ``$...$`` (``\\$`` is not a delimiter)."""
    parts: list[tuple[bool, str]] = []
    buf: list[str] = []
    math = False
    j = 0
    while j < len(text):
        ch = text[j]
        if ch == "\\" and j + 1 < len(text) and text[j + 1] == "$":
            buf.append("$")  # a dollar in the prose, escaped with the rest of it
            j += 2
            continue
        if ch == "$":
            parts.append((math, "".join(buf)))
            buf = []
            math = not math
        else:
            buf.append(ch)
        j += 1
    parts.append((math, "".join(buf)))
    if math:  # unbalanced: treat the tail as prose
        tail = parts.pop()
        parts.append((False, "$" + tail[1]))
    return [p for p in parts if p[1]]


_ID = re.compile(
    r"\b(?:eq|num|claim):[A-Za-z0-9.\-]+[A-Za-z0-9]"  # audit ids
    r"|\b[a-z][a-z0-9]*(?:_[a-z0-9]+)+\b"  # the package's identifiers (mu_profile)
)
_OPENING = re.compile(r"(?<=[\s(\[])'(?=\S)")
"""A quote mark that opens a quotation (LaTeX sets ' as a closing one); one at the start of
the whole text opens too, one right after math closes (``$x$'s``)."""
_ABBREVIATION = re.compile(r"\b(eq|Eq|eqs|Fig|Figs|Sec)\. (?=[(\d])")
"""An abbreviation before its number: a tie, not the space after a sentence."""


_NEGATIVE = re.compile(r"(?<![\w.\-])-(?=\d)")
"""A hyphen that is the sign of a number in prose (not one inside a word, a range such as
1-5, or an exponent such as 2.8e-13)."""


def _minus(text: str) -> str:
    """The sign of a negative number in prose set as a minus, not a hyphen.

    Examples
    --------
    >>> _minus("b from -0.2 to 0, [-0.2, 0], grains 1-5, 2.8e-13 g")
    'b from $-$0.2 to 0, [$-$0.2, 0], grains 1-5, 2.8e-13 g'
    """
    return _NEGATIVE.sub("$-$", text)


def _escape(piece: str, first: bool = False) -> str:
    """Prose ``piece`` for LaTeX; ``first``: it begins the text (a quote there opens)."""
    out = []
    last = 0
    for m in _ID.finditer(piece):
        out.append(_minus(escape_text(piece[last : m.start()])))
        ident = escape_text(m.group(0))
        out.append(
            "\\texttt{" + ident.replace(":", ":\\allowbreak ").replace(".", ".\\allowbreak ") + "}"
        )
        last = m.end()
    out.append(_minus(escape_text(piece[last:])))
    text = _OPENING.sub("`", "".join(out))
    if first and text.startswith("'") and len(text) > 1 and not text[1].isspace():
        text = "`" + text[1:]
    return _ABBREVIATION.sub(r"\1.~", text)


_MARKS = (".", ",", ";", ":")
"""Punctuation a display takes from the prose after it."""

_FRACTION = re.compile(r"\\[dt]?frac(?![A-Za-z])")


def _nested_fraction(tex: str) -> bool:
    """Whether a fraction of ``tex`` holds another in its numerator or denominator.

    Examples
    --------
    >>> _nested_fraction(r"\\frac{1}{\\ln\\frac{a}{b}}")
    True
    >>> _nested_fraction(r"\\frac{a}{b} + \\frac{c}{d}")  # side by side
    False
    """
    for m in _FRACTION.finditer(tex):
        j = m.end()
        for _ in range(2):  # the two argument groups
            while j < len(tex) and tex[j].isspace():
                j += 1
            if j >= len(tex) or tex[j] != "{":
                break
            depth, start = 0, j
            while j < len(tex):
                depth += (tex[j] == "{") - (tex[j] == "}")
                j += 1
                if depth == 0:
                    break
            if _FRACTION.search(tex, start, j):
                return True
    return False


def _visible(tex: str) -> int:
    """Rough printed width of math: commands count as one glyph, braces and spaces as none."""
    return len(re.sub(r"\\(?:left|right)|[{}\s^_]", "", re.sub(r"\\[A-Za-z]+", "x", tex)))


def _split_display(body: str, width: int = 60) -> str:
    """A long formula as ``multline*``, broken before top-level ``+``/``-`` signs."""
    if _visible(body) <= width or "\\begin" in body:
        return f"\\[ {body} \\]"
    cuts: list[int] = []
    depth = 0
    j = 0
    while j < len(body):
        if body.startswith("\\left", j):
            depth += 1
            j += 5
        elif body.startswith("\\right", j):
            depth -= 1
            j += 6
        elif body[j] == "{":
            depth += 1
        elif body[j] == "}":
            depth -= 1
        elif body[j] in "+-" and depth == 0 and j > 0 and body[j - 1] == " ":
            cuts.append(j)
        j += 1
    lines: list[str] = []
    start, prev = 0, 0
    for cut in [*cuts, len(body)]:
        if _visible(body[start:cut]) > 0.7 * width and prev > start:
            lines.append(body[start:prev].strip())
            start = prev
        prev = cut
    lines.append(body[start:].strip())
    if len(lines) == 1:
        return f"\\[ {body} \\]"
    return "\\begin{multline*}\n" + " \\\\\n".join(lines) + "\n\\end{multline*}"


def tex_prose(text: str, display_over: int = 0) -> str:
    """Prose with inline math for LaTeX: escape the prose, keep ``$...$`` as math.

    Math longer than ``display_over`` characters (when > 0) becomes a display, and so does
    math with a fraction inside a fraction, which inline would spread the lines apart.

    Examples
    --------
    >>> tex_prose("50 % of $x_1$ & more")
    '50 \\\\% of $x_1$ \\\\& more'
    >>> tex_prose("'when $x$' and grain $i$'s")
    "`when $x$' and grain $i$'s"
    >>> tex_prose("so $a = \\\\frac{1}{\\\\frac{b}{c}}$. Then", display_over=60)  # (the period)
    'so \\\\[ a = \\\\frac{1}{\\\\frac{b}{c}}. \\\\] Then'
    """
    out = []
    pieces = _split_math(text)
    carried = False  # the previous display took this piece's leading punctuation
    for k, (is_math, piece) in enumerate(pieces):
        if is_math:
            if display_over and (_visible(piece) > display_over or _nested_fraction(piece)):
                follows = pieces[k + 1] if k + 1 < len(pieces) else (True, "")
                after = "" if follows[0] else follows[1]  # prose only
                # one mark inside the display, not below it (an ellipsis stays outside)
                carried = after[:1] in _MARKS and after[1:2] not in _MARKS
                out.append(_split_display(piece + after[:1] if carried else piece))
            else:
                out.append(f"${piece}$")
        else:
            out.append(_escape(piece[1:] if carried else piece, first=k == 0))
            carried = False
    return "".join(out)


def _summary(entries: Sequence[AuditEntry]) -> str:
    counts = Counter(e.status for e in entries)
    return ", ".join(f"{counts.get(s, 0)} {s}" for s in STATUSES)


def _table(entries: Sequence[AuditEntry]) -> str:
    wid = max((len(e.id) for e in entries), default=2)
    wst = max(len(s) for s in STATUSES)
    lines = [f"mumodel audit of the paper: {len(entries)} entries ({_summary(entries)})", ""]
    lines.append(f"{'id'.ljust(wid)}  {'status'.ljust(wst)}  source")
    lines.append(f"{'-' * wid}  {'-' * wst}  {'-' * 6}")
    for e in entries:
        lines.append(f"{e.id.ljust(wid)}  {e.status.ljust(wst)}  {e.source}")
    lines.append("")
    for e in entries:
        lines.append(f"{e.id} [{e.status}] {e.source}")
        for label, value in (("printed", e.printed), ("derived", e.derived), ("detail", e.detail)):
            wrapped = textwrap.wrap(
                value,
                width=98,
                initial_indent=f"  {label}: ",
                subsequent_indent=" " * (len(label) + 4),
                break_long_words=False,
                break_on_hyphens=False,
            )
            lines.extend(wrapped or [f"  {label}:"])
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _markdown(entries: Sequence[AuditEntry]) -> str:
    lines = [
        f"**Audit of the paper**: {len(entries)} entries ({_summary(entries)}).",
        "",
        "| id | status | source |",
        "|---|---|---|",
    ]
    for e in entries:
        lines.append(f"| `{e.id}` | {e.status} | {_md_cell(e.source)} |")
    lines.append("")
    for e in entries:
        lines.append(f"- **`{e.id}`** ({e.status}, {_md_cell(e.source)})")
        lines.append(f"  - printed: {_md_cell(e.printed)}")
        lines.append(f"  - derived: {_md_cell(e.derived)}")
        lines.append(f"  - detail: {_md_cell(e.detail)}")
    return "\n".join(lines) + "\n"


def _tex_field(text: str) -> str:
    """A printed/derived field: long formulas become displays so that lines can break."""
    return tex_prose(text, display_over=40)


def tex(entries: Sequence[AuditEntry]) -> str:
    lines = [
        "% Generated by mumodel verify --format tex: a section body (amsmath).",
        f"The audit compares {len(entries)} printed equations, numbers and claims of the paper "
        f"with the model ({tex_prose(_summary(entries))}). Printed forms are parsed from the "
        "paper's LaTeX source; derived forms come from the verified derivation and the numeric "
        "solvers.",
        "",
        "\\begingroup\\sloppy",
        "\\begin{description}",
    ]
    for e in entries:
        ident = escape_text(e.id)
        lines.append(f"\\item[\\texttt{{{ident}}} ({e.status})] {tex_prose(e.source)}.")
        lines.append(f"\\par\\emph{{Printed:}} {_tex_field(e.printed)}")
        lines.append(f"\\par\\emph{{Derived:}} {_tex_field(e.derived)}")
        lines.append(f"\\par {tex_prose(e.detail, display_over=60)}")
        lines.append("")
    lines.append("\\end{description}")
    lines.append("\\endgroup")
    return "\n".join(lines) + "\n"


def render(entries: Sequence[AuditEntry], fmt: str) -> str:
    """Render ``entries`` as ``table``, ``json``, ``tex`` or ``markdown``.

    Examples
    --------
    >>> e = AuditEntry("num:x", "Sec. 1", "80.8 g", "80.81 g", "agrees", "50 % of $x$")
    >>> print(render([e], "markdown").splitlines()[0])
    **Audit of the paper**: 1 entries (1 agrees, 0 differs, 0 ambiguous).
    """
    if fmt == "json":
        payload = [
            {
                "id": e.id,
                "source": e.source,
                "printed": e.printed,
                "derived": e.derived,
                "status": e.status,
                "detail": e.detail,
            }
            for e in entries
        ]
        return json.dumps(payload, indent=2, ensure_ascii=False) + "\n"
    if fmt == "table":
        return _table(entries)
    if fmt == "markdown":
        return _markdown(entries)
    if fmt == "tex":
        return tex(entries)

    raise ParameterError(f"format must be one of {', '.join(FORMATS)} (got {fmt!r})")
