"""The small, documented set of LaTeX normalisations applied before parsing.

SymPy's LaTeX parser (ANTLR backend, ``strict=True``) reads plain formulas but not every
construct of a physics manuscript.  Each normalisation below is a named function on a list of
tokens (see :func:`tokenize`) with one job, tested on its own; :data:`NORMALISATIONS` lists them
in the order :func:`normalize` applies them.  Nothing else is rewritten.

========================================  ===================================================
normalisation                             what it does
========================================  ===================================================
:func:`expand_f_macro`                    ``\\f`` -> ``\\frac`` (the paper's
                                          ``\\newcommand{\\f}{\\frac}``)
:func:`tg_to_tan`                         the Russian ``tg`` -> ``\\tan``
:func:`strip_spacing`                     drop ``\\,`` ``\\;`` ``\\:`` ``\\!`` ``\\ `` ``~``
                                          ``\\quad`` ``\\qquad``
:func:`leading_zero`                      ``.65`` -> ``0.65`` (the grammar needs a digit
                                          before the point)
:func:`strip_limits`                      drop ``\\limits`` / ``\\nolimits``
:func:`brace_delimiters`                  ``\\{`` -> ``(``, ``\\}`` -> ``)``: braces as
                                          delimiters (SymPy reads ``\\left\\{`` not at all)
:func:`strip_left_right`                  ``\\left(`` -> ``(``, ``\\right)`` -> ``)``
:func:`tilde_names`                       ``\\tilde{h}`` -> the symbol ``htilde``
:func:`index_subscripts`                  ``\\mu_{i,i+1}``, ``\\sigma_k``, ``\\mu_w`` -> one
                                          placeholder symbol each (resolved after parsing:
                                          an indexed quantity or a named scalar)
:func:`bare_function_arguments`           ``\\tan\\alpha\\,\\mu`` -> ``\\tan(\\alpha)\\mu``: a
                                          function written without parentheses takes the
                                          next atom only (SymPy would take the whole product)
:func:`explicit_product_before_paren`     ``\\lambda(1 - x)`` -> ``\\lambda \\cdot (1 - x)``:
                                          juxtaposition before a parenthesis is a product
                                          (SymPy would read a function call)
========================================  ===================================================

Accepted by the grammar unchanged (and tested as such): ``\\cdot``, ``\\times``, ``\\exp``,
``\\ln``, ``\\frac``/``\\dfrac``/``\\tfrac``, extra braces such as ``{\\frac{{g}}{{x}}}``.

Unicode letters that a user may paste (η, ϑ, θ, ζ, μ, σ, α, ρ, λ, π, ·, ×, −) are mapped to
their commands by :func:`unicode_to_commands` before tokenising.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

__all__ = [
    "FUNCTION_COMMANDS",
    "NORMALISATIONS",
    "SLOT_PREFIX",
    "Normalized",
    "bare_function_arguments",
    "brace_delimiters",
    "detokenize",
    "expand_f_macro",
    "explicit_product_before_paren",
    "group_end",
    "index_subscripts",
    "leading_zero",
    "normalize",
    "strip_left_right",
    "strip_limits",
    "strip_spacing",
    "tg_to_tan",
    "tilde_names",
    "tokenize",
    "unicode_to_commands",
]

Tokens = list[str]

FUNCTION_COMMANDS = frozenset(
    {"\\sin", "\\cos", "\\tan", "\\sec", "\\csc", "\\cot", "\\exp", "\\ln", "\\log"}
)
"""Functions that may be written without parentheses (``\\sin\\alpha``)."""

STRUCTURAL_COMMANDS = frozenset(
    {"\\frac", "\\dfrac", "\\tfrac", "\\sqrt", "\\sum", "\\prod", "\\cdot", "\\times", "\\div"}
)

SLOT_PREFIX = "\\mmslot"
"""Prefix of the placeholder commands made by :func:`index_subscripts` (letters only)."""

_TOKEN = re.compile(r"\\[A-Za-z]+|\\.|\d*\.\d+|\d+|\s+|.", re.DOTALL)

_UNICODE = {
    "η": "\\eta ",
    "ϑ": "\\vartheta ",
    "θ": "\\theta ",
    "ζ": "\\zeta ",
    "μ": "\\mu ",
    "µ": "\\mu ",
    "σ": "\\sigma ",
    "α": "\\alpha ",
    "ρ": "\\rho ",
    "λ": "\\lambda ",
    "π": "\\pi ",
    "τ": "\\tau ",
    "·": "\\cdot ",
    "⋅": "\\cdot ",
    "×": "\\times ",
    "−": "-",
    "–": "-",
}


def unicode_to_commands(text: str) -> str:
    """Replace the Greek letters and operators a user may paste by LaTeX commands.

    Examples
    --------
    >>> unicode_to_commands("η + μ_w")
    '\\\\eta  + \\\\mu _w'
    """
    return "".join(_UNICODE.get(ch, ch) for ch in text)


def tokenize(text: str) -> Tokens:
    """Split LaTeX into tokens: commands, control symbols, numbers, single characters.

    Whitespace is dropped (a command is always a token of its own, so ``\\alpha x`` stays two
    tokens).

    Examples
    --------
    >>> tokenize(r"\\mu_{i,i+1} 0.65\\,x")
    ['\\\\mu', '_', '{', 'i', ',', 'i', '+', '1', '}', '0.65', '\\\\,', 'x']
    """
    return [t for t in _TOKEN.findall(text) if not t.isspace()]


def detokenize(tokens: Sequence[str]) -> str:
    """Join tokens with single spaces (always re-tokenises to the same list).

    Examples
    --------
    >>> detokenize(["\\\\frac", "{", "a", "}", "{", "b", "}"])
    '\\\\frac { a } { b }'
    """
    return " ".join(tokens)


def group_end(tokens: Sequence[str], start: int) -> int:
    """Index one past the group starting at ``start``: a braced group or a single token.

    Examples
    --------
    >>> group_end(list("{a{b}}c"), 0)
    6
    >>> group_end(list("abc"), 1)
    2
    """
    if start >= len(tokens):
        return start
    if tokens[start] != "{":
        return start + 1
    depth = 0
    for j in range(start, len(tokens)):
        if tokens[j] == "{":
            depth += 1
        elif tokens[j] == "}":
            depth -= 1
            if depth == 0:
                return j + 1
    raise ValueError("unbalanced braces")


def _is_name(tok: str) -> bool:
    if len(tok) == 1:
        return tok.isalpha()
    return (
        tok.startswith("\\")
        and tok[1:].isalpha()
        and tok not in FUNCTION_COMMANDS
        and tok not in STRUCTURAL_COMMANDS
        and tok not in ("\\left", "\\right", "\\limits", "\\nolimits", "\\tilde")
    )


# -- the normalisations ------------------------------------------------------------------------


def expand_f_macro(tokens: Tokens) -> Tokens:
    """``\\f`` -> ``\\frac``: the paper defines ``\\newcommand{\\f}{\\frac}``.

    Examples
    --------
    >>> expand_f_macro(tokenize(r"\\f{R}{2}"))
    ['\\\\frac', '{', 'R', '}', '{', '2', '}']
    """
    return ["\\frac" if t == "\\f" else t for t in tokens]


def tg_to_tan(tokens: Tokens) -> Tokens:
    """The two letters ``tg`` standing alone (not inside a longer word) -> ``\\tan``.

    Examples
    --------
    >>> tg_to_tan(tokenize(r"1 + \\mu tg\\alpha"))
    ['1', '+', '\\\\mu', '\\\\tan', '\\\\alpha']
    """
    out: Tokens = []
    j = 0
    while j < len(tokens):
        if (
            tokens[j] == "t"
            and j + 1 < len(tokens)
            and tokens[j + 1] == "g"
            and not (j > 0 and tokens[j - 1].isalpha() and len(tokens[j - 1]) == 1)
            and not (j + 2 < len(tokens) and len(tokens[j + 2]) == 1 and tokens[j + 2].isalpha())
        ):
            out.append("\\tan")
            j += 2
            continue
        out.append(tokens[j])
        j += 1
    return out


_SPACING = frozenset({"\\,", "\\;", "\\:", "\\!", "\\ ", "~", "\\quad", "\\qquad"})


def strip_spacing(tokens: Tokens) -> Tokens:
    """Drop the spacing commands ``\\, \\; \\: \\! \\ ~ \\quad \\qquad``.

    Examples
    --------
    >>> strip_spacing(tokenize(r"e^{-\\,0.5\\, i}"))
    ['e', '^', '{', '-', '0.5', 'i', '}']
    """
    return [t for t in tokens if t not in _SPACING]


def leading_zero(tokens: Tokens) -> Tokens:
    """Write a number with no digit before its point with a ``0``: SymPy's grammar reads
    ``0.65`` but not ``.65``.

    Examples
    --------
    >>> leading_zero(tokenize(r"-.1 e^{-.5 i} + 2.5"))
    ['-', '0.1', 'e', '^', '{', '-', '0.5', 'i', '}', '+', '2.5']
    """
    return ["0" + tok if tok[0] == "." and tok[1:].isdigit() else tok for tok in tokens]


def strip_limits(tokens: Tokens) -> Tokens:
    """Drop ``\\limits`` and ``\\nolimits`` (placement of sum limits, no meaning).

    Examples
    --------
    >>> strip_limits(tokenize(r"\\sum\\limits_{k=0}^{i}"))
    ['\\\\sum', '_', '{', 'k', '=', '0', '}', '^', '{', 'i', '}']
    """
    return [t for t in tokens if t not in ("\\limits", "\\nolimits")]


def brace_delimiters(tokens: Tokens) -> Tokens:
    """The delimiters ``\\{`` and ``\\}`` -> ``(`` and ``)``.

    Examples
    --------
    >>> brace_delimiters(tokenize(r"\\left\\{ a + b \\right\\} c"))
    ['\\\\left', '(', 'a', '+', 'b', '\\\\right', ')', 'c']
    """
    return [{"\\{": "(", "\\}": ")"}.get(tok, tok) for tok in tokens]


def strip_left_right(tokens: Tokens) -> Tokens:
    """Drop ``\\left`` and ``\\right`` (and the invisible delimiter ``.`` after them).

    Examples
    --------
    >>> strip_left_right(tokenize(r"\\left( x \\right)"))
    ['(', 'x', ')']
    """
    out: Tokens = []
    j = 0
    while j < len(tokens):
        if tokens[j] in ("\\left", "\\right"):
            j += 1
            if j < len(tokens) and tokens[j] == ".":
                j += 1
            continue
        out.append(tokens[j])
        j += 1
    return out


def tilde_names(tokens: Tokens) -> Tokens:
    """``\\tilde{h}`` or ``\\tilde h`` -> the single symbol command ``\\htilde``.

    Examples
    --------
    >>> tilde_names(tokenize(r"\\tilde {h} / \\lambda"))
    ['\\\\htilde', '/', '\\\\lambda']
    """
    out: Tokens = []
    j = 0
    while j < len(tokens):
        if tokens[j] == "\\tilde" and j + 1 < len(tokens):
            end = group_end(tokens, j + 1)
            inner = tokens[j + 1 : end]
            if inner and inner[0] == "{":
                inner = inner[1:-1]
            if len(inner) == 1 and len(inner[0]) == 1 and inner[0].isalpha():
                out.append(f"\\{inner[0]}tilde")
                j = end
                continue
        out.append(tokens[j])
        j += 1
    return out


@dataclass
class Normalized:
    """Result of :func:`normalize`: the parser input and the placeholder table."""

    text: str
    slots: dict[str, tuple[str, str]] = field(default_factory=dict)
    """placeholder symbol name -> (base name, subscript LaTeX), e.g. ``('mu', 'i,i+1')``."""


def _slot_name(n: int) -> str:
    letters = ""
    n += 1
    while n:
        n, r = divmod(n - 1, 26)
        letters = chr(ord("a") + r) + letters
    return SLOT_PREFIX + letters


def index_subscripts(tokens: Tokens, slots: dict[str, tuple[str, str]]) -> Tokens:
    """Replace every subscripted name ``X_{...}`` (or ``X_y``) by a placeholder symbol.

    SymPy cannot read ``\\mu_{i,i+1}`` (a comma in a subscript) and reads ``\\sigma_k`` as an
    opaque name; the placeholder keeps the base name and the subscript text in ``slots`` so that
    the converter can turn it into ``mu[i]`` (an :class:`~sympy.Indexed`) or a named scalar
    (``mu_w``), or reject it.  Operators with limits (``\\sum_``, ``\\prod_``, ``\\log_``) are
    left alone.

    Examples
    --------
    >>> slots = {}
    >>> index_subscripts(tokenize(r"\\mu_{i,i+1} + \\mu_w"), slots)
    ['\\\\mmslota', '+', '\\\\mmslotb']
    >>> slots
    {'mmslota': ('mu', 'i , i + 1'), 'mmslotb': ('mu', 'w')}
    """
    out: Tokens = []
    j = 0
    while j < len(tokens):
        tok = tokens[j]
        if _is_name(tok) and j + 2 <= len(tokens) - 1 and tokens[j + 1] == "_":
            end = group_end(tokens, j + 2)
            sub = tokens[j + 2 : end]
            if sub and sub[0] == "{":
                sub = sub[1:-1]
            name = _slot_name(len(slots))
            base = tok[1:] if tok.startswith("\\") else tok
            slots[name[1:]] = (base, detokenize(sub))
            out.append(name)
            j = end
            continue
        out.append(tok)
        j += 1
    return out


def _atom_end(tokens: Sequence[str], start: int) -> int:
    """End of the argument of a bare function: a braced group, or [number] name, or number."""
    if start >= len(tokens):
        return start
    tok = tokens[start]
    if tok == "{":
        return group_end(tokens, start)
    j = start
    if tok[0].isdigit() or tok[0] == ".":
        j += 1
        if j < len(tokens) and _is_name(tokens[j]):
            j += 1
        return j
    if _is_name(tok):
        return j + 1
    return start


def bare_function_arguments(tokens: Tokens) -> Tokens:
    """Parenthesise the argument of a function written without parentheses.

    ``\\tan\\alpha\\,\\mu`` means ``\\tan(\\alpha)\\,\\mu`` to a reader, but SymPy's grammar
    would take the whole product ``\\alpha\\mu`` as the argument.  The argument is the next atom
    only: a braced group, a name (with its subscript placeholder), or a number optionally
    followed by a name (``\\sin 2\\alpha``).  Powers (``\\sin^2``) and log bases (``\\log_2``)
    between the function and its argument are kept.

    Examples
    --------
    >>> bare_function_arguments(tokenize(r"\\tan\\alpha\\mu"))
    ['\\\\tan', '(', '\\\\alpha', ')', '\\\\mu']
    >>> bare_function_arguments(tokenize(r"\\sin(\\alpha)"))
    ['\\\\sin', '(', '\\\\alpha', ')']
    """
    out: Tokens = []
    j = 0
    while j < len(tokens):
        tok = tokens[j]
        out.append(tok)
        j += 1
        if tok not in FUNCTION_COMMANDS:
            continue
        while j < len(tokens) and tokens[j] in ("^", "_"):
            end = group_end(tokens, j + 1)
            out.extend(tokens[j:end])
            j = end
        if j >= len(tokens) or tokens[j] == "(":
            continue
        end = _atom_end(tokens, j)
        if end == j:
            continue
        arg = tokens[j:end]
        if arg[0] == "{":
            arg = arg[1:-1]
        out.extend(["(", *arg, ")"])
        j = end
    return out


def explicit_product_before_paren(tokens: Tokens) -> Tokens:
    """Insert ``\\cdot`` between a name and a following ``(``.

    In the paper (and in physics) ``\\rho g\\lambda(1 - e^{-x})`` is a product; SymPy's grammar
    reads ``\\lambda(\\ldots)`` as a call of an undefined function ``lambda``.

    Examples
    --------
    >>> explicit_product_before_paren(tokenize(r"\\lambda(1-x)"))
    ['\\\\lambda', '\\\\cdot', '(', '1', '-', 'x', ')']
    >>> explicit_product_before_paren(tokenize(r"\\ln(x)"))
    ['\\\\ln', '(', 'x', ')']
    """
    out: Tokens = []
    for tok in tokens:
        if tok == "(" and out and _is_name(out[-1]):
            out.append("\\cdot")
        out.append(tok)
    return out


_PASSES: tuple[Callable[..., Tokens], ...] = (
    expand_f_macro,
    tg_to_tan,
    strip_spacing,
    leading_zero,
    strip_limits,
    brace_delimiters,
    strip_left_right,
    tilde_names,
    index_subscripts,  # also given the slots it fills
    bare_function_arguments,
    explicit_product_before_paren,
)

NORMALISATIONS: tuple[str, ...] = tuple(step.__name__ for step in _PASSES)
"""The normalisations, in the order :func:`normalize` applies them."""


def normalize(text: str) -> Normalized:
    """Apply :data:`NORMALISATIONS` in order to LaTeX ``text``.

    Examples
    --------
    >>> n = normalize(r"\\rho g\\lambda \\left( 1 - e^{-\\tilde{h}/\\lambda} \\right)")
    >>> n.text
    '\\\\rho g \\\\lambda \\\\cdot ( 1 - e ^ { - \\\\htilde / \\\\lambda } )'
    >>> normalize(r"tg\\alpha_{i,i+1}").text
    '\\\\tan ( \\\\mmslota )'
    """
    tokens = tokenize(text)
    slots: dict[str, tuple[str, str]] = {}
    for step in _PASSES:
        tokens = index_subscripts(tokens, slots) if step is index_subscripts else step(tokens)
    return Normalized(detokenize(tokens), slots)
