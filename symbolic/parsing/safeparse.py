"""Safe reading of LaTeX formulas: screening, strict parsing and a whitelisting converter.

Untrusted text (a user's formula, or a paper file given with ``--paper``) is never executed:
no ``sympify``, ``eval`` or ``parse_expr``.  The path is

1. :func:`screen`: size cap, no control characters, a character whitelist, a whitelist of
   LaTeX commands, bounded nesting, short number literals, no nested or huge exponents;
2. :func:`~mumodel.symbolic.parsing.normalize.normalize` (documented normalisations);
3. ``sympy.parsing.latex.parse_latex(text, strict=True)`` (ANTLR backend);
4. :func:`convert`: rebuilds the expression node by node from a whitelist (numbers, the
   names of a :class:`SymbolTable`, ``+ * ^``, ``sin cos tan exp log``, finite sums and
   products over index variables) and rejects everything else with a one-line message.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache

import sympy as sp

from mumodel.numeric.errors import MuModelError
from mumodel.symbolic import symbols as _symbols
from mumodel.symbolic.parsing.normalize import (
    FUNCTION_COMMANDS,
    Normalized,
    group_end,
    normalize,
    tokenize,
    unicode_to_commands,
)

I_SYM = _symbols.i

__all__ = [
    "ALLOWED_COMMANDS",
    "INDEX_TABLE",
    "MAX_CHARS",
    "FormulaError",
    "Relation",
    "SymbolTable",
    "convert",
    "load_parser",
    "parse_expression",
    "parse_relation",
    "screen",
    "split_relation",
]

MAX_CHARS = 2000
"""Longest accepted formula (characters)."""
MAX_NESTING = 30
"""Deepest accepted nesting of braces and parentheses."""
MAX_EXPONENT = 100
"""Largest accepted absolute value of a numeric exponent."""
MAX_LITERAL_DIGITS = 15
"""Longest accepted number literal (digits)."""
MAX_TREE_DEPTH = 200
"""Deepest accepted expression tree after parsing."""

ALLOWED_COMMANDS = frozenset(
    {
        "frac",
        "dfrac",
        "tfrac",
        "f",
        "cdot",
        "times",
        "div",
        "left",
        "right",
        "limits",
        "nolimits",
        "sum",
        "prod",
        "sin",
        "cos",
        "tan",
        "sec",
        "csc",
        "cot",
        "exp",
        "ln",
        "log",
        "sqrt",
        "tilde",
        "quad",
        "qquad",
        "alpha",
        "mu",
        "sigma",
        "vartheta",
        "theta",
        "eta",
        "zeta",
        "rho",
        "lambda",
        "pi",
        "tau",
    }
)
"""LaTeX commands a formula may use (anything else is rejected before parsing)."""

_CONTROL_SYMBOLS = frozenset({"\\,", "\\;", "\\:", "\\!", "\\ ", "\\{", "\\}"})
_ALLOWED_CHARS = re.compile(r"[A-Za-z0-9\s\\{}()\[\]+\-*/^_=,.!;:~]*")


class FormulaError(MuModelError):
    """The formula is not acceptable input; the message says why, on one line."""


@dataclass(frozen=True)
class SymbolTable:
    """What the names of a formula mean.

    Attributes
    ----------
    scalars : mapping
        Canonical name -> expression.  Canonical names are the bare name (``"mu"``, ``"g"``,
        ``"htilde"``) or name and subscript joined by ``_`` (``"mu_w"``, ``"P_0"``, ``"k_J"``).
    contact : mapping
        Quantities of a contact, written with two indices ``X_{a,a+1}``: name -> function of
        ``a``.
    grain : mapping
        Quantities of a grain, written with one index ``X_a``: name -> function of ``a``.
    pair : mapping
        Quantities with two free indices ``X_{a,b}`` (the paper's ``T``): name -> function.
    """

    scalars: Mapping[str, sp.Expr]
    contact: Mapping[str, Callable[[sp.Expr], sp.Expr]] = field(default_factory=dict)
    grain: Mapping[str, Callable[[sp.Expr], sp.Expr]] = field(default_factory=dict)
    pair: Mapping[str, Callable[[sp.Expr, sp.Expr], sp.Expr]] = field(default_factory=dict)

    def describe(self) -> str:
        """The accepted names, for error messages."""
        names = sorted(k for k in self.scalars if k not in ("e", "pi"))
        names += [f"{c}_{{a,a+1}}" for c in sorted(self.contact)]
        names += [f"{c}_{{a}}" for c in sorted(self.grain)]
        names += [f"{c}_{{a,b}}" for c in sorted(self.pair)]
        return ", ".join(names)


I1 = sp.Symbol("i_1", integer=True)
I2 = sp.Symbol("i_2", integer=True)
INDEX_TABLE = SymbolTable(
    {
        "i": I_SYM,
        "j": _symbols.j,
        "k": _symbols.k,
        "l": _symbols.ell,
        "n": _symbols.n,
        "i_1": I1,
        "i_2": I2,
    }
)
"""Names allowed inside subscripts: the integer index variables."""

_INDICES = frozenset(INDEX_TABLE.scalars.values())
"""The index variables, which alone may run over a sum or product and bound it."""

_STANDARD = {"e": sp.E, "pi": sp.pi}


# -- screening ---------------------------------------------------------------------------------


def _strip_math_delimiters(text: str) -> str:
    s = text.strip()
    for lo, hi in (("$$", "$$"), ("$", "$"), ("\\[", "\\]"), ("\\(", "\\)")):
        if len(s) >= len(lo) + len(hi) and s.startswith(lo) and s.endswith(hi):
            return s[len(lo) : len(s) - len(hi)].strip()
    return s


_UPRIGHT_COMMANDS = ("mathrm", "text", "textrm", "textnormal", "mathit", "mathsf")
_UPRIGHT = r"(?<!\\)\\(?:" + "|".join(_UPRIGHT_COMMANDS) + r")\{([A-Za-z]+)\}"
r"""An upright or text-mode name of plain letters (``\mathrm{w}``, ``\text{w}``), not after a
backslash: ``\\mathrm{p}`` rewritten would be the control symbol ``\{`` the user never typed,
and left alone it is refused for its ``\\``."""


def _upright_letters(s: str) -> str:
    r"""``\mathrm{w}`` as ``{w}`` (one letter: the same symbol set upright), and in a subscript
    any name of letters, ``\mu_{\mathrm{max}}`` as ``\mu_{max}``; anything else is left
    to the command check (a name of several letters outside a subscript would be read as
    their product, so it stays refused)."""
    s = re.sub(r"_\{[ \t\r\n]*" + _UPRIGHT + r"[ \t\r\n]*\}", r"_{\1}", s)
    s = re.sub(r"_" + _UPRIGHT, r"_{\1}", s)
    # braced: a letter spliced in bare would join a backslash or a command before it
    # (\\mathrm{p}\mathrm{i} made \pi, \cdot\mathrm{g} made \cdotg)
    return re.sub(
        _UPRIGHT, lambda m: f"{{{m.group(1)}}}" if len(m.group(1)) == 1 else m.group(0), s
    )


def screen(text: object, *, max_chars: int = MAX_CHARS) -> str:
    """Check that ``text`` is a plain formula; return it with Unicode letters mapped.

    Raises
    ------
    FormulaError
        With a one-line message naming the first problem found.

    Examples
    --------
    >>> screen(r"\\frac{m g}{2 \\mu_w \\vartheta}")
    '\\\\frac{m g}{2 \\\\mu_w \\\\vartheta}'
    >>> screen(r"\\input{/etc/passwd}")
    Traceback (most recent call last):
    ...
    mumodel.symbolic.parsing.safeparse.FormulaError: unknown LaTeX command \\input (allowed: ...)
    """
    if not isinstance(text, str):
        raise FormulaError("the formula must be a string")
    if len(text) > max_chars:
        raise FormulaError(f"the formula is too long ({len(text)} characters; at most {max_chars})")
    bad = next((c for c in text if (ord(c) < 32 and c not in "\t\n\r") or ord(c) == 127), None)
    if bad is not None:
        raise FormulaError(f"control character U+{ord(bad):04X} is not allowed in a formula")
    s = _strip_math_delimiters(unicode_to_commands(text))
    if not s:
        raise FormulaError("the formula is empty")
    nonascii = next((c for c in s if ord(c) > 126), None)
    if nonascii is not None:
        raise FormulaError(f"character {nonascii!r} (U+{ord(nonascii):04X}) is not allowed")
    if not _ALLOWED_CHARS.fullmatch(s):
        ch = next(c for c in s if not _ALLOWED_CHARS.fullmatch(c))
        raise FormulaError(f"character {ch!r} is not allowed in a formula")
    s = _upright_letters(s)  # on checked characters; the commands are checked after it
    for cmd in re.findall(r"\\[A-Za-z]+|\\.", s, flags=re.DOTALL):
        if cmd[1:] in _UPRIGHT_COMMANDS:  # left by _upright_letters: a name of letters
            raise FormulaError(
                f"{cmd} is taken only around one letter ({cmd}{{w}}) or around a name of "
                f"letters in a subscript (\\mu_{{{cmd}{{max}}}}); outside a subscript a name of "
                "several letters would read as the product of its letters"
            )
        if cmd[1:].isalpha():
            if cmd[1:] not in ALLOWED_COMMANDS:
                raise FormulaError(
                    f"unknown LaTeX command {cmd} (allowed: "
                    f"{', '.join(chr(92) + c for c in sorted(ALLOWED_COMMANDS))})"
                )
        elif cmd not in _CONTROL_SYMBOLS:
            raise FormulaError(f"LaTeX control symbol {cmd!r} is not allowed")
    # \left\{ ... \right. (a case distinction) leaves one delimiter without its partner
    hint = (
        ": a one-sided delimiter (\\left. or \\right.) is not read; write both sides"
        if re.search(r"\\(?:left|right)\s*\.", s) is not None
        else ""
    )
    depth = 0
    pairs = {"}": "{", ")": "(", "]": "["}
    stack: list[str] = []
    for c in s:
        if c in "{([":
            stack.append(c)
            depth = max(depth, len(stack))
        elif c in "})]" and (not stack or stack.pop() != pairs[c]):
            raise FormulaError(f"unbalanced {c!r} in the formula{hint}")
    if stack:
        raise FormulaError(f"unclosed {stack[-1]!r} in the formula{hint}")
    if depth > MAX_NESTING:
        raise FormulaError(
            f"the formula is nested too deeply ({depth} levels; at most {MAX_NESTING})"
        )
    tokens = tokenize(s)
    for tok in tokens:
        digits = sum(ch.isdigit() for ch in tok)
        if digits > MAX_LITERAL_DIGITS:
            raise FormulaError(
                f"number literal with {digits} digits is too long (at most {MAX_LITERAL_DIGITS})"
            )
    for j, tok in enumerate(tokens):
        if tok == "_" and j + 1 < len(tokens):
            after = group_end(tokens, j + 1)
            if after < len(tokens) and tokens[after] == "_":
                raise FormulaError(
                    "double subscript (as LaTeX says of a_b_c): write a_{bc} or a_{b,c}"
                )
        if tok != "^":
            continue
        end = group_end(tokens, j + 1)
        exponent = tokens[j + 1 : end]
        if end < len(tokens) and tokens[end] == "^":
            raise FormulaError(
                "double superscript (as LaTeX says of a^b^c): write a^{bc} or {a^b}^c"
            )
        if "^" in exponent:
            raise FormulaError(
                "a superscript (an exponent or an upper limit) must not hold a power: "
                "a^{b^{c}} and \\sum_{k=1}^{10^{9}} are not supported"
            )
        inner = [t for t in exponent if t not in "{}"]
        if inner and inner[-1].isdigit() and int(inner[-1]) > MAX_EXPONENT:
            raise FormulaError(
                f"superscript {inner[-1]} (an exponent or an upper limit) is too large "
                f"(at most {MAX_EXPONENT})"
            )
    return s


def _one_argument(tokens: Sequence[str]) -> None:
    """Refuse a function with a subscript (but ``\\log``'s base) or with a comma at the top
    of its parentheses: SymPy's parser keeps the first argument and drops the rest without a
    word (``\\cot(\\alpha, 3)`` is read as ``\\cot\\alpha``, ``\\sec_{2}`` as ``\\sec``).

    ``tokens`` are the normalised ones (:func:`~.normalize.normalize`): spacing, ``\\limits``
    and ``\\left`` are gone, ``\\{`` is ``(``, ``tg`` is ``\\tan`` and a bare argument is
    parenthesised, so none of them can stand between a function and what it takes.
    """
    for j, tok in enumerate(tokens):
        if tok not in FUNCTION_COMMANDS:
            continue
        k = j + 1
        while k < len(tokens) and tokens[k] in ("^", "_"):  # a power, or log's base
            if tokens[k] == "_" and tok != "\\log":
                raise FormulaError(f"{tok} takes no subscript (only \\log has a base, \\log_{{2}})")
            k = group_end(tokens, k + 1)
        if k >= len(tokens) or tokens[k] != "(":
            continue
        depth = 0
        for t in tokens[k:]:
            depth += t in ("(", "{", "[")
            depth -= t in (")", "}", "]")
            if depth == 0:
                break
            if depth == 1 and t == ",":
                raise FormulaError(
                    f"{tok} takes one argument (got a comma in its parentheses: SymPy would "
                    "keep the first and drop the rest)"
                )


# -- conversion --------------------------------------------------------------------------------


def _canonical_sub(sub: str) -> str:
    return "".join(tokenize(sub)).replace("\\", "").replace("{", "").replace("}", "")


def _parse_indices(sub: str) -> list[sp.Expr]:
    """The comma-separated index expressions of a subscript (integer, linear in i, k, n)."""
    parts: list[str] = []
    depth = 0
    cur: list[str] = []
    for tok in tokenize(sub):
        if tok in "{(":
            depth += 1
        elif tok in "})":
            depth -= 1
        if tok == "," and depth == 0:
            parts.append(" ".join(cur))
            cur = []
        else:
            cur.append(tok)
    parts.append(" ".join(cur))
    out = []
    for part in parts:
        if not part.strip():
            raise FormulaError(f"empty index in the subscript {{{sub}}}")
        expr = parse_expression(part, INDEX_TABLE)
        if not expr.is_integer or any(sp.degree(expr, s) > 1 for s in expr.free_symbols):
            raise FormulaError(f"the subscript {{{sub}}} is not an integer index expression")
        out.append(expr)
    return out


def _resolve_slot(base: str, sub: str, table: SymbolTable) -> sp.Expr:
    key = f"{base}_{_canonical_sub(sub)}"
    if key in table.scalars:
        return table.scalars[key]
    shown = f"{'' if len(base) == 1 else chr(92)}{base}_{{{sub.replace(' ', '')}}}"
    if base in table.contact or base in table.grain or base in table.pair:
        idx = _parse_indices(sub)
        if base in table.contact:
            if len(idx) != 2 or sp.simplify(idx[1] - idx[0] - 1) != 0:
                raise FormulaError(
                    f"{shown}: a contact quantity takes two indices a,a+1 (like {base}_{{i,i+1}})"
                )
            return table.contact[base](idx[0])
        if base in table.grain:
            if len(idx) != 1:
                raise FormulaError(f"{shown}: a grain quantity takes one index (like {base}_{{i}})")
            return table.grain[base](idx[0])
        if len(idx) != 2:
            raise FormulaError(f"{shown} takes two indices")
        return table.pair[base](idx[0], idx[1])
    raise FormulaError(f"unknown symbol {shown} (allowed: {table.describe()})")


def _number_ok(value: sp.Expr, what: str) -> sp.Expr:
    if value.is_Rational:
        p, q = int(value.p), int(value.q)
        if max(abs(p), q).bit_length() > 20000:
            raise FormulaError(f"{what} is too large")
    return value


def _bounded_exponent(exponent: sp.Expr) -> None:
    if not exponent.is_number:
        for q in exponent.atoms(sp.Rational):
            if abs(int(q.p)) > MAX_EXPONENT or int(q.q) > 10_000:
                raise FormulaError(f"the number {q} in an exponent is too large")
        return
    if exponent.is_Rational:
        value = Fraction(int(exponent.p), int(exponent.q))
        if abs(value) > MAX_EXPONENT or value.denominator > MAX_EXPONENT:
            raise FormulaError(f"exponent {exponent} is too large (at most {MAX_EXPONENT})")
        return
    try:
        approx = complex(sp.N(exponent, 15))
    except (TypeError, ValueError):
        raise FormulaError("the exponent is not a number") from None
    if abs(approx) > MAX_EXPONENT:
        raise FormulaError(f"exponent {exponent} is too large (at most {MAX_EXPONENT})")


class _Converter:
    def __init__(self, table: SymbolTable, slots: Mapping[str, tuple[str, str]]) -> None:
        self.table = table
        self.slots = slots

    def symbol(self, name: str) -> sp.Expr:
        if name in self.slots:
            base, sub = self.slots[name]
            return _resolve_slot(base, sub, self.table)
        if name in self.table.scalars:
            return self.table.scalars[name]
        if name in _STANDARD:
            return _STANDARD[name]
        shown = name if len(name) == 1 else "\\" + name
        raise FormulaError(f"unknown symbol {shown} (allowed: {self.table.describe()})")

    def __call__(self, node: sp.Basic, depth: int = 0) -> sp.Expr:
        if depth > MAX_TREE_DEPTH:
            raise FormulaError(f"the formula is nested too deeply (more than {MAX_TREE_DEPTH})")
        d = depth + 1
        if isinstance(node, sp.Float):
            return sp.Rational(str(node))
        if isinstance(node, sp.Rational):
            return _number_ok(node, "a number")
        if node is sp.E or node is sp.pi:
            return node
        if isinstance(node, sp.Symbol):
            return self.symbol(node.name)
        if isinstance(node, sp.Add):
            return sp.Add(*[self(a, d) for a in node.args])
        if isinstance(node, sp.Mul):
            out = sp.Mul(*[self(a, d) for a in node.args])
            return _number_ok(out, "a product of numbers") if out.is_Rational else out
        if isinstance(node, sp.Pow):
            base, exponent = self(node.base, d), self(node.exp, d)
            if base is not sp.E:
                _bounded_exponent(exponent)
            if base.is_Rational and exponent.is_Rational:
                bits = max(abs(int(base.p)), int(base.q)).bit_length()
                if bits * abs(Fraction(int(exponent.p), int(exponent.q))) > 20000:
                    raise FormulaError("a power of numbers is too large")
            out = sp.Pow(base, exponent)
            if isinstance(out, sp.Pow) and out.base is not sp.E:
                _bounded_exponent(out.exp)  # {a^b}^c is a^{bc}: the product is bounded too
            return out
        if isinstance(node, sp.exp):
            return sp.exp(self(node.args[0], d))
        if isinstance(node, sp.log):
            arg = self(node.args[0], d)
            if len(node.args) == 1 or node.args[1] is sp.E:
                return sp.log(arg)
            return sp.log(arg) / sp.log(self(node.args[1], d))
        if isinstance(node, (sp.sin, sp.cos, sp.tan)):
            return type(node)(self(node.args[0], d))
        if isinstance(node, (sp.sec, sp.csc, sp.cot)):  # as the model writes them
            arg = self(node.args[0], d)
            return {sp.sec: 1 / sp.cos(arg), sp.csc: 1 / sp.sin(arg), sp.cot: 1 / sp.tan(arg)}[
                type(node)
            ]
        if isinstance(node, (sp.Sum, sp.Product)):
            return self.sum_or_product(node, d)
        if isinstance(node, sp.core.function.AppliedUndef):
            raise FormulaError(
                f"{node.func.__name__}(...) reads as a call of an unknown function; "
                "write a product with \\cdot"
            )
        if isinstance(node, sp.Derivative):
            raise FormulaError("derivatives are not supported in formulas")
        if isinstance(node, sp.Integral):
            raise FormulaError("integrals are not supported in formulas")
        if isinstance(node, sp.core.relational.Relational):
            raise FormulaError("a relation (=, <, >) is only allowed once, as 'NAME = formula'")
        name = getattr(getattr(node, "func", None), "__name__", type(node).__name__)
        raise FormulaError(f"unsupported construct {name} in the formula")

    def sum_or_product(self, node: sp.Basic, d: int) -> sp.Expr:
        """A sum or product with every one of its limits.

        SymPy's parser merges ``\\prod_{k}\\prod_{n} f`` into one ``Product`` with two
        limits (innermost first); each limit is checked and kept, none dropped.
        """
        limits = []
        for var, lo, hi in node.limits:
            v = self(var, d)
            if v not in _INDICES:
                raise FormulaError(
                    "the summation/product variable must be one of "
                    f"{', '.join(sorted(INDEX_TABLE.scalars))} (got {var})"
                )
            bounds = []
            for b in (lo, hi):
                e = self(b, d)
                free = e.free_symbols
                if not free <= _INDICES or not e.is_integer:
                    raise FormulaError(f"the limit {b} of a sum/product is not an integer index")
                const = e.subs({s: 0 for s in free})
                if abs(int(const)) > 1000:
                    raise FormulaError(f"the limit {b} of a sum/product is too large")
                bounds.append(e)
            limits.append((v, bounds[0], bounds[1]))
        body = self(node.function, d)
        cls = sp.Sum if isinstance(node, sp.Sum) else sp.Product
        for lim in limits:  # innermost first, as in node.limits
            body = cls(body, lim)
        return body


def _parse(normalized: Normalized, original: str) -> sp.Basic:
    from sympy.parsing.latex.errors import LaTeXParsingError

    try:
        return _parsed(normalized.text)
    except LaTeXParsingError as exc:
        first = str(exc).splitlines()[0] if str(exc) else "invalid LaTeX"
        raise FormulaError(f"cannot parse {original.strip()[:80]!r}: {first}") from None
    except RecursionError:
        raise FormulaError("the formula is nested too deeply to parse") from None
    except (TypeError, ValueError, AttributeError, IndexError) as exc:
        raise FormulaError(f"cannot parse {original.strip()[:80]!r}: {exc}") from None


def load_parser() -> None:
    """Load SymPy's LaTeX parser now (ANTLR and its generated tables take about 0.6 s).

    A process that forks workers which parse calls it first: they share the loaded parser
    instead of each loading it again.
    """
    _parsed("0")


@lru_cache(maxsize=256)
def _parsed(text: str) -> sp.Basic:
    """SymPy's strict LaTeX parse of normalised ``text`` (a pure function of the text, kept
    per process: the audit reads the same printed equations several times, and the parser
    takes about 10 ms an expression)."""
    from sympy.parsing.latex import parse_latex

    return parse_latex(text, strict=True)


def convert(node: sp.Basic, table: SymbolTable, slots: Mapping[str, tuple[str, str]]) -> sp.Expr:
    """Rebuild a parsed expression from the whitelist, mapping names through ``table``."""
    try:
        return _Converter(table, slots)(node)
    except RecursionError:
        raise FormulaError("the formula is nested too deeply") from None


def parse_expression(text: str, table: SymbolTable, *, max_chars: int = MAX_CHARS) -> sp.Expr:
    """Screen, normalise, parse (strict) and convert one expression (no ``=``).

    Examples
    --------
    >>> t = SymbolTable({"mu": sp.Symbol("mu"), "alpha": sp.Symbol("alpha")})
    >>> parse_expression(r"\\frac{1 + \\mu tg\\alpha}{tg\\alpha - \\mu}", t)
    (mu*tan(alpha) + 1)/(-mu + tan(alpha))
    >>> parse_expression(r"x", t)
    Traceback (most recent call last):
    ...
    mumodel.symbolic.parsing.safeparse.FormulaError: unknown symbol x (allowed: alpha, mu)
    """
    s = screen(text, max_chars=max_chars)
    if split_relation(s) is not None:
        raise FormulaError("'=' is only allowed once, as 'NAME = formula'")
    normalized = normalize(s)
    _one_argument(tokenize(normalized.text))
    return convert(_parse(normalized, s), table, normalized.slots)


def split_relation(text: str) -> tuple[str, str] | None:
    """Split ``lhs = rhs`` at its single top-level ``=``; ``None`` if there is none.

    Examples
    --------
    >>> split_relation(r"P_{i,i+1} = \\frac{a}{b}")
    ('P_{i,i+1} ', ' \\\\frac{a}{b}')
    """
    depth = 0
    cuts = []
    for j, c in enumerate(text):
        if c in "{(":
            depth += 1
        elif c in "})":
            depth -= 1
        elif c == "=" and depth == 0:
            cuts.append(j)
    if not cuts:
        return None
    if len(cuts) > 1:
        raise FormulaError("more than one '=' in the formula")
    return text[: cuts[0]], text[cuts[0] + 1 :]


@dataclass(frozen=True)
class Relation:
    """A parsed ``lhs = rhs``.

    Attributes
    ----------
    head : str or None
        When the left side is a name (``P_{i,i+1}``, ``\\lambda``, ``k_J``, ``p(z)``): its
        canonical name (``"P"``, ``"lambda"``, ``"k_J"``, ``"p"``); else ``None``.
    indices : tuple
        The indices of an indexed head (``(i, i + 1)`` for ``P_{i,i+1}``).
    argument : str
        The LaTeX of the argument of a head written as a function (``"z"`` for ``p(z)``).
    lhs : sympy.Expr or None
        The converted left side when it is not a head (``N_i - \\ldots = 0``).
    rhs : sympy.Expr
        The converted right side.
    """

    head: str | None
    indices: tuple[sp.Expr, ...]
    argument: str
    lhs: sp.Expr | None
    rhs: sp.Expr


def _head(lhs: str, table: SymbolTable) -> tuple[str, tuple[sp.Expr, ...], str] | None:
    tokens = tokenize(lhs)
    argument = ""
    if tokens and tokens[-1] == ")" and "(" in tokens:
        open_at = tokens.index("(")
        argument = " ".join(tokens[open_at + 1 : -1])
        tokens = tokens[:open_at]
    if not tokens:
        return None
    name = tokens[0][1:] if tokens[0].startswith("\\") else tokens[0]
    if not name.isalpha():
        return None
    if len(tokens) == 1:
        return name, (), argument
    if tokens[1] != "_" or group_end(tokens, 2) != len(tokens):
        if tokens[0] == "\\tilde" and group_end(tokens, 1) == len(tokens):
            inner = [t for t in tokens[1:] if t not in "{}"]
            if len(inner) == 1:
                return inner[0] + "tilde", (), argument
        return None
    sub_tokens = tokens[2:]
    if sub_tokens[0] == "{":
        sub_tokens = sub_tokens[1:-1]
    sub = " ".join(sub_tokens)
    key = f"{name}_{_canonical_sub(sub)}"
    if key in table.scalars or not (
        name in table.contact or name in table.grain or name in table.pair
    ):
        return key, (), argument
    return name, tuple(_parse_indices(sub)), argument


def parse_relation(text: str, table: SymbolTable, *, max_chars: int = MAX_CHARS) -> Relation:
    """Parse ``lhs = rhs`` (or a bare expression, read as ``rhs``).

    Examples
    --------
    >>> t = SymbolTable({"lambda": sp.Symbol("lambda"), "d": sp.Symbol("d")})
    >>> r = parse_relation(r"\\lambda = \\f{d}{2}", t)
    >>> r.head, r.rhs
    ('lambda', d/2)
    """
    s = screen(text, max_chars=max_chars)
    parts = split_relation(s)
    if parts is None:
        return Relation(None, (), "", None, parse_expression(s, table, max_chars=max_chars))
    lhs_text, rhs_text = parts
    if not lhs_text.strip() or not rhs_text.strip():
        raise FormulaError("one side of '=' is empty")
    rhs = parse_expression(rhs_text, table, max_chars=max_chars)
    clean_lhs = " ".join(
        t for t in tokenize(lhs_text) if t not in ("\\,", "\\;", "\\!", "\\:", "\\ ", "~")
    )
    head = _head(clean_lhs, table)
    if head is not None:
        return Relation(head[0], head[1], head[2], None, rhs)
    return Relation(None, (), "", parse_expression(lhs_text, table, max_chars=max_chars), rhs)
