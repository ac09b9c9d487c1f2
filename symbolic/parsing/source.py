"""Reading the paper's LaTeX source: displayed equations by label, captions, prose.

The audit reads the *printed* paper, so that a changed paper gives a changed audit.  This
module only cuts the source into pieces (no parsing of formulas, which is
:mod:`~mumodel.symbolic.parsing.safeparse`'s job):

* :attr:`Paper.equations` -- every ``equation`` environment with a ``\\label`` (and every
  labelled row of an ``align``, ``eqnarray``, ``gather``, ``multline`` or ``flalign``: the
  rows LaTeX numbers, :func:`~mumodel.numeric.paper.display_rows`), split into its
  relations (rows of an ``array``, pieces separated by ``\\quad``), together with the
  unlabelled ``\\[...\\]`` displays that follow it (the definitions printed after eq. (4) and
  eq. (6));
* :attr:`Paper.captions` -- the caption of every figure, by the figure's label;
* :attr:`Paper.sections` -- the prose of every (sub)section, by its label.
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass, field
from pathlib import Path

from mumodel.numeric.errors import DataError
from mumodel.numeric.limits import PAPER_MAX_BYTES
from mumodel.numeric.paper import (
    NUMBERED_ENVIRONMENTS,
    UNNUMBERED,
    VENDORED_PAPER,
    display_rows,
    vendored_paper_path,
)

__all__ = [
    "BRACE_SPAN_MAX",
    "PAPER_MAX_BYTES",
    "VENDORED_PAPER",
    "Equation",
    "Paper",
    "default_paper_path",
    "read_paper",
    "split_relations",
    "squeeze",
    "strip_comments",
]


def default_paper_path() -> Path:
    """The vendored copy of the paper (``mumodel/numeric/mu-model.tex``)."""
    return vendored_paper_path()


def strip_comments(text: str) -> str:
    """Remove LaTeX comments (``%`` to the end of the line, unless escaped as ``\\%``).

    Examples
    --------
    >>> strip_comments("a % note\\nb \\\\% c")
    'a \\nb \\\\% c'
    """
    return re.sub(r"(?<!\\)%[^\n]*", "", text)


def squeeze(text: str) -> str:
    """Prose with whitespace and spacing commands removed, for robust pattern matching.

    Examples
    --------
    >>> squeeze(r"$\\sigma_{i}~\\in~ [0.25, 0.27]$ and 100 configurations")
    '$\\\\sigma_{i}\\\\in[0.25,0.27]$and100configurations'
    >>> squeeze(r"$m_{i} = 10\\,\\mathrm{g}$ and $80.8$~{\\rm g}")
    '$m_{i}=10g$and$80.8$g'
    >>> squeeze(r"$0.65 - 0.1 \\cdot e^{-0.5 i}$")
    '$0.65-0.1\\\\cdot e^{-0.5i}$'
    """
    out = re.sub(r"\\[,;:! ]|~", "", text)
    # the unit gram however it is set: \mathrm{g}, \text{g}, \textrm{g}, {\rm g}
    out = re.sub(r"\\(?:mathrm|textrm|text|mbox)\s*\{\s*g\s*\}|\{\s*\\rm\s*g\s*\}", "g", out)
    # one space stays between a command and a letter: \cdot e is not \cdote
    return re.sub(r"(\\[A-Za-z]+)\s+(?=[A-Za-z])|\s+", lambda m: f"{m[1]} " if m[1] else "", out)


BRACE_SPAN_MAX = 20_000
"""Longest braced group (a caption, a heading) the reader follows, in characters."""


def _matching_brace(text: str, open_at: int) -> int:
    depth = 0
    for j in range(open_at, min(len(text), open_at + BRACE_SPAN_MAX)):
        c = text[j]
        if c == "\\":
            continue
        if c == "{" and (j == 0 or text[j - 1] != "\\"):
            depth += 1
        elif c == "}" and (j == 0 or text[j - 1] != "\\"):
            depth -= 1
            if depth == 0:
                return j
    raise ValueError(
        f"unbalanced braces (or a group longer than {BRACE_SPAN_MAX} characters) after "
        f"offset {open_at}"
    )


def _top_level_split(text: str, separators: tuple[str, ...]) -> list[str]:
    parts: list[str] = []
    depth = 0
    start = 0
    j = 0
    while j < len(text):
        c = text[j]
        if c == "{" and (j == 0 or text[j - 1] != "\\"):
            depth += 1
        elif c == "}" and (j == 0 or text[j - 1] != "\\"):
            depth -= 1
        if depth == 0:
            for sep in separators:
                if text.startswith(sep, j) and not (
                    sep[-1].isalpha() and j + len(sep) < len(text) and text[j + len(sep)].isalpha()
                ):
                    parts.append(text[start:j])
                    j += len(sep)
                    start = j
                    break
            else:
                j += 1
                continue
            continue
        j += 1
    parts.append(text[start:])
    return parts


def split_relations(body: str) -> list[str]:
    """Cut a display into relations: ``array`` rows and pieces separated by ``\\quad``.

    Trailing punctuation (``,`` ``.`` and spacing before them) is removed.

    Examples
    --------
    >>> split_relations(r"p = a\\,,\\quad \\lambda = b")
    ['p = a', '\\\\lambda = b']
    >>> split_relations(r"\\begin{array}{l} x = 0 \\\\ y = 0 \\,. \\end{array}")
    ['x = 0', 'y = 0']
    """
    text = re.sub(r"\\begin\{array\}\{[^}]*\}|\\end\{array\}", " ", body)
    out = []
    for part in _top_level_split(text, ("\\\\", "\\qquad", "\\quad")):
        piece = part.strip()
        while True:
            new = re.sub(r"(\\[,;:!]|\s)*[,.]?(\\[,;:!]|\s)*$", "", piece).strip()
            if new == piece:
                break
            piece = new
        if piece:
            out.append(piece)
    return out


@dataclass(frozen=True)
class Equation:
    """A labelled display of the paper.

    Attributes
    ----------
    label : str
        The ``\\label`` (e.g. ``"eq3"``).
    relations : list of str
        The relations of the display (LaTeX, trailing punctuation removed).
    following : list of str
        Relations of the unlabelled ``\\[...\\]`` displays between this and the next
        labelled display (the definitions that follow it).
    line : int
        Line number of ``\\begin{equation}`` in the source.
    """

    label: str
    relations: list[str]
    following: list[str]
    line: int


@dataclass(frozen=True)
class Paper:
    """The pieces of the paper the audit reads (see the module docstring)."""

    path: Path
    sha256: str
    text: str
    equations: dict[str, Equation] = field(default_factory=dict)
    captions: dict[str, str] = field(default_factory=dict)
    sections: dict[str, str] = field(default_factory=dict)

    def prose_after(self, label: str) -> str:
        """Source text between the display ``label`` and the next labelled display."""
        m = re.search(r"\\label\{" + re.escape(label) + r"\}", self.text)
        if m is None:
            return ""
        end = _NUMBERED_BEGIN.search(self.text, m.end())
        return self.text[m.end() : end.start() if end else len(self.text)]


_ENVIRONMENTS = "|".join((*NUMBERED_ENVIRONMENTS, "figure"))
_TOKENS = re.compile(rf"\\begin\{{({_ENVIRONMENTS})\}}|\\end\{{({_ENVIRONMENTS})\}}|\\\[|\\\]")
_NUMBERED_BEGIN = re.compile(rf"\\begin\{{(?:{'|'.join(NUMBERED_ENVIRONMENTS)})\}}")


def _blocks(text: str, figures: bool = False) -> list[tuple[str, int, int, int]]:
    """``(kind, start, body_start, body_end)`` of every display, or every figure, in one pass.

    ``kind`` is the environment (one of :data:`~mumodel.numeric.paper.NUMBERED_ENVIRONMENTS`)
    or ``"display"`` (``\\[...\\]``); with ``figures`` only
    ``"figure"`` environments are returned.  Linear in the text: every token is seen once,
    so an unclosed environment costs nothing extra (the non-greedy regular expressions this
    replaces rescanned the rest of the text for each one).
    """
    out: list[tuple[str, int, int, int]] = []
    open_kind: str | None = None
    open_at = body = 0
    for m in _TOKENS.finditer(text):
        tok = m.group(0)
        is_fig = "figure" in (m.group(1), m.group(2))
        if is_fig != figures:
            continue
        if open_kind is None:
            if m.group(1):
                open_kind, open_at, body = m.group(1), m.start(), m.end()
            elif tok == "\\[":
                open_kind, open_at, body = "display", m.start(), m.end()
        elif (open_kind == "display" and tok == "\\]") or m.group(2) == open_kind:
            out.append((open_kind, open_at, body, m.start()))
            open_kind = None
    return out


_LABEL = re.compile(r"\\label\{([^}]*)\}")
_HEADING = re.compile(r"\\(?:sub)*section\*?\{")


def _captions(text: str, blocks: list[tuple[str, int, int, int]]) -> dict[str, str]:
    out: dict[str, str] = {}
    for kind, _start, body, end in blocks:
        if kind != "figure":
            continue
        fig = text[body:end]
        c = fig.find("\\caption{")
        if c < 0:
            continue
        open_at = c + len("\\caption")
        close = _matching_brace(fig, open_at)
        caption = fig[open_at + 1 : close]
        label = _LABEL.search(fig)
        if label:
            out[label.group(1)] = _LABEL.sub("", caption).strip()
    return out


def _sections(text: str) -> dict[str, str]:
    heads = list(_HEADING.finditer(text))
    out: dict[str, str] = {}
    for j, h in enumerate(heads):
        close = _matching_brace(text, h.end() - 1)
        end = heads[j + 1].start() if j + 1 < len(heads) else len(text)
        body = text[close + 1 : end]
        label = re.match(r"\s*\\label\{([^}]*)\}", body)
        if label:
            out[label.group(1)] = body[label.end() :]
    return out


def read_paper(path: Path | None = None) -> Paper:
    """Read and cut the paper (default: the vendored copy).

    Examples
    --------
    >>> p = read_paper()
    >>> sorted(p.equations)[:4]
    ['eq1', 'eq2', 'eq3', 'janss']
    >>> p.equations["eq3"].following[0][:17]
    'T_{i_{1},i_{2}} ='
    """
    source = Path(path) if path is not None else default_paper_path()
    try:
        with source.open("rb") as fh:
            raw = fh.read(PAPER_MAX_BYTES + 1)
    except OSError as exc:
        raise DataError(f"cannot read the paper {source}: {exc.strerror or exc}") from None
    if len(raw) > PAPER_MAX_BYTES:
        raise DataError(f"the paper is larger than {PAPER_MAX_BYTES} bytes (the limit)")
    text = strip_comments(raw.decode("utf-8", errors="replace"))
    blocks = _blocks(text)
    equations: dict[str, Equation] = {}
    current: str | None = None
    line, counted = 1, 0
    for kind, _start, body, end in blocks:
        if kind == "display":
            if current is not None:
                equations[current].following.extend(split_relations(text[body:end]))
            continue
        # each numbered row is an equation of its own (an align's rows without their &)
        for offset, row, _numbered in display_rows(kind, text[body:end]):
            label = _LABEL.search(row)
            current = None
            if label is None:
                continue
            current = label.group(1)
            line += text.count("\n", counted, body + offset)
            counted = body + offset
            content = UNNUMBERED.sub("", _LABEL.sub("", row)).replace("&", " ")
            equations[current] = Equation(current, split_relations(content), [], line)
    return Paper(
        source,
        hashlib.sha256(raw).hexdigest(),
        text,
        equations,
        _captions(text, _blocks(text, figures=True)),
        _sections(text),
    )
