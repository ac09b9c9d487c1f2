"""Estimated typeset width of a LaTeX math string, without running TeX.

Line breaking needs to know how wide a formula will be before it is written; running TeX for
that would make ``mumodel derive`` depend on a TeX installation.  :func:`math_width` walks the
LaTeX (groups, ``\\frac``, sub- and superscripts, big operators, delimiters, matrices) with the
widths of Computer Modern's glyphs in em, the TeX rules for display/text/script styles and the
spacing around binary operators and relations.  It errs on the wide side; a TeX test compares
it with the widths pdflatex measures for every displayed row of the derivation.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["DISPLAY", "SCRIPT", "TEXT", "math_width"]

DISPLAY, TEXT, SCRIPT, SCRIPTSCRIPT = 0, 1, 2, 3
_SIZE = {DISPLAY: 1.0, TEXT: 1.0, SCRIPT: 0.7, SCRIPTSCRIPT: 0.5}

# Computer Modern math italic (cmmi) advance widths in em, rounded up a little
_ITALIC = {
    "a": 0.53, "b": 0.43, "c": 0.44, "d": 0.53, "e": 0.47, "f": 0.50, "g": 0.48, "h": 0.58,
    "i": 0.35, "j": 0.42, "k": 0.53, "l": 0.30, "m": 0.88, "n": 0.61, "o": 0.49, "p": 0.51,
    "q": 0.45, "r": 0.46, "s": 0.47, "t": 0.37, "u": 0.58, "v": 0.49, "w": 0.72, "x": 0.58,
    "y": 0.50, "z": 0.47,
}  # fmt: skip
_UPPER = 0.78
_GREEK = {
    "alpha": 0.65, "beta": 0.57, "gamma": 0.52, "delta": 0.45, "epsilon": 0.47, "zeta": 0.51,
    "eta": 0.50, "theta": 0.47, "vartheta": 0.60, "iota": 0.35, "kappa": 0.58, "lambda": 0.59,
    "mu": 0.61, "nu": 0.53, "xi": 0.44, "pi": 0.58, "rho": 0.52, "sigma": 0.58, "tau": 0.44,
    "phi": 0.60, "varphi": 0.66, "chi": 0.63, "psi": 0.66, "omega": 0.63, "Gamma": 0.63,
    "Delta": 0.84, "Theta": 0.78, "Lambda": 0.70, "Sigma": 0.73, "Pi": 0.76, "Phi": 0.73,
    "Psi": 0.78, "Omega": 0.73, "infty": 1.0, "partial": 0.57, "ell": 0.42, "nabla": 0.84,
}  # fmt: skip
_FUNCTIONS = {
    "sin": 1.25, "cos": 1.36, "tan": 1.45, "ln": 0.84, "log": 1.34, "exp": 1.53, "lim": 1.25,
    "cot": 1.36, "sec": 1.34, "csc": 1.34, "sinh": 1.81, "cosh": 1.92, "tanh": 2.01,
    "max": 1.75, "min": 1.36,
}  # fmt: skip
_SPACES = {",": 0.167, ":": 0.222, ";": 0.278, "!": -0.167, " ": 0.333, "quad": 1.0,
           "qquad": 2.0}  # fmt: skip
_BINARY = {"+": 0.78, "-": 0.78, "cdot": 0.28, "times": 0.78, "pm": 0.78, "mp": 0.78}
_RELATION = {"=": 0.78, "<": 0.78, ">": 0.78, "to": 1.0, "le": 0.78, "ge": 0.78,
             "leq": 0.78, "geq": 0.78, "approx": 0.78, "equiv": 0.78, "ne": 0.78,
             "rightarrow": 1.0, "mapsto": 1.0}  # fmt: skip
_MED, _THICK, _THIN = 0.222, 0.278, 0.167
_DELIM = 0.39
_IGNORED = {"notag", "nonumber", "displaystyle", "limits", "nolimits", "left.", "right."}
_ARGLESS_ZERO = {"label", "tag", "hspace*"}


@dataclass
class _Cursor:
    text: str
    pos: int = 0

    def peek(self) -> str:
        return self.text[self.pos] if self.pos < len(self.text) else ""

    def take(self) -> str:
        ch = self.peek()
        self.pos += 1
        return ch

    def skip_spaces(self) -> None:
        while self.peek() in (" ", "\n", "\t"):
            self.pos += 1

    def group(self) -> str:
        """The next argument: a braced group's content, a command or one character."""
        self.skip_spaces()
        ch = self.peek()
        if ch == "{":
            depth, start = 0, self.pos
            while self.pos < len(self.text):
                c = self.take()
                if c == "\\":
                    self.pos += 1
                elif c == "{":
                    depth += 1
                elif c == "}":
                    depth -= 1
                    if depth == 0:
                        return self.text[start + 1 : self.pos - 1]
            return self.text[start + 1 :]
        if ch == "\\":
            return self.command_name(raw=True)
        return self.take()

    def command_name(self, raw: bool = False) -> str:
        start = self.pos
        self.pos += 1  # backslash
        if self.peek().isalpha():
            while self.peek().isalpha():
                self.pos += 1
            if self.peek() == "*":
                self.pos += 1
        else:
            self.pos += 1
        name = self.text[start : self.pos]
        return name if raw else name[1:]


def _is_tall(text: str, pos: int) -> bool:
    """Whether the ``\\left`` ... ``\\right`` group starting at ``pos`` holds tall material."""
    depth, j = 1, pos
    while j < len(text):
        if text.startswith("\\left", j):
            depth += 1
        elif text.startswith("\\right", j):
            depth -= 1
            if depth == 0:
                break
        j += 1
    inner = text[pos:j]
    return any(key in inner for key in ("\\frac", "matrix", "\\sum", "\\prod"))


def _script_style(style: int) -> int:
    return SCRIPT if style in (DISPLAY, TEXT) else SCRIPTSCRIPT


def _frac_style(style: int) -> int:
    return {DISPLAY: TEXT, TEXT: SCRIPT, SCRIPT: SCRIPTSCRIPT}.get(style, SCRIPTSCRIPT)


def _matrix(body: str, style: int) -> float:
    rows = [row for row in body.split("\\\\") if row.strip()]
    cols: list[float] = []
    for row in rows:
        for j, cell in enumerate(row.split("&")):
            w = math_width(cell, TEXT if style in (DISPLAY, TEXT) else style)
            if j < len(cols):
                cols[j] = max(cols[j], w)
            else:
                cols.append(w)
    return sum(cols) + 0.91 * max(len(cols) - 1, 0)


def _big_operator(cur: _Cursor, style: int, glyph: float) -> float:
    """``\\sum`` and ``\\prod`` with their limits (below/above in display style)."""
    size = _SIZE[style]
    sub = sup = 0.0
    while True:
        cur.skip_spaces()
        if cur.peek() == "_":
            cur.take()
            sub = math_width(cur.group(), _script_style(style))
        elif cur.peek() == "^":
            cur.take()
            sup = math_width(cur.group(), _script_style(style))
        else:
            break
    if style == DISPLAY:
        return max(glyph * size, sub, sup) + _THIN
    return 1.0 * size + max(sub, sup) + _THIN * size


def math_width(tex: str, style: int = DISPLAY) -> float:
    """Estimated width of the math-mode LaTeX ``tex`` in em of the body font.

    Parameters
    ----------
    tex : str
        Math-mode LaTeX (no ``$``).
    style : int
        ``DISPLAY`` (default), ``TEXT`` or ``SCRIPT``.

    Examples
    --------
    >>> round(math_width("x"), 2)
    0.58
    >>> math_width(r"\\frac{a+b}{c}") < math_width("a+b+c")
    True
    >>> math_width("x_{i}") < math_width("x i")
    True
    """
    cur = _Cursor(tex)
    size = _SIZE[style]
    spaced = style in (DISPLAY, TEXT)
    width = 0.0
    tall: list[bool] = []  # per open \left: does its content hold a fraction or a matrix?
    prev = "start"  # start | ord | bin | rel | open | op
    while cur.pos < len(cur.text):
        ch = cur.peek()
        if ch in " \n\t&":
            cur.take()
            continue
        if ch == "{":
            width += math_width(cur.group(), style)
            prev = "ord"
            continue
        if ch in "_^":
            cur.take()
            width += math_width(cur.group(), _script_style(style)) + 0.05 * size
            continue
        if ch == "\\":
            name = cur.command_name()
            if name in ("left", "right"):
                if name == "left":
                    tall.append(_is_tall(cur.text, cur.pos))
                is_tall = (tall[-1] if tall else False) and style in (DISPLAY, TEXT)
                if name == "right" and tall:
                    tall.pop()
                cur.skip_spaces()
                delim = cur.group()
                if delim in (".", "\\."):
                    width += 0.12 * size
                else:
                    width += ((0.76 if style == DISPLAY else 0.6) if is_tall else _DELIM) * size
                prev = "open" if name == "left" else "ord"
                continue
            if name in ("bigl", "bigr", "Bigl", "Bigr", "biggl", "biggr"):
                cur.group()
                width += {"b": 0.47, "B": 0.6}.get(name[0], 0.75) * size
                prev = "open" if name.endswith("l") else "ord"
                continue
            if name == "frac":
                inner = _frac_style(style)
                num, den = cur.group(), cur.group()
                width += max(math_width(num, inner), math_width(den, inner)) + 0.24 * size
                prev = "ord"
                continue
            if name in ("sum", "prod"):
                width += _big_operator(cur, style, 1.44 if name == "sum" else 1.28)
                prev = "op"
                continue
            if name == "lim":
                width += _big_operator(cur, style, _FUNCTIONS["lim"]) + 0.1
                prev = "op"
                continue
            if name in ("begin", "end"):
                env = cur.group()
                if name == "begin" and env.endswith("matrix"):
                    end = cur.text.find("\\end{" + env + "}", cur.pos)
                    end = len(cur.text) if end < 0 else end
                    width += _matrix(cur.text[cur.pos : end], style) * size
                    cur.pos = end
                elif name == "begin" and env in ("array", "aligned"):
                    cur.group()  # column spec (array) or nothing harmful
                prev = "ord"
                continue
            if name in _ARGLESS_ZERO:
                cur.group()
                continue
            if name in ("eqref", "ref"):
                cur.group()
                width += 1.8 * size
                prev = "ord"
                continue
            if name in ("text", "mathrm", "textrm", "operatorname", "mathit", "textit"):
                body = cur.group()
                width += 0.5 * len(body.replace("\\", "")) * size
                prev = "ord"
                continue
            if name in ("mathbf", "boldsymbol", "mathcal"):
                width += 1.1 * math_width(cur.group(), style)
                prev = "ord"
                continue
            if name in ("tilde", "hat", "bar", "vec", "dot", "ddot", "widetilde", "overline"):
                width += math_width(cur.group(), style)
                prev = "ord"
                continue
            if name in ("sqrt",):
                width += math_width(cur.group(), style) + 0.85 * size
                prev = "ord"
                continue
            if name in ("substack",):
                width += max(math_width(row, style) for row in cur.group().split("\\\\"))
                continue
            if name in _SPACES:
                width += _SPACES[name] * (size if name in ("quad", "qquad") else 1.0)
                continue
            if name in _IGNORED or name in ("displaystyle", "textstyle"):
                continue
            if name in _GREEK:
                width += _GREEK[name] * size
                prev = "ord"
                continue
            if name in _FUNCTIONS:
                width += (_FUNCTIONS[name] + (_THIN if spaced else 0.0)) * size
                prev = "op"
                continue
            if name in _BINARY:
                unary = prev in ("start", "bin", "rel", "open")
                space = 0.0 if (unary or not spaced) else 2 * _MED
                width += (
                    (_BINARY[name] + space) * size
                    if name != "cdot"
                    else ((0.28 + (0.0 if not spaced else 2 * _MED)) * size)
                )
                prev = "bin"
                continue
            if name in _RELATION:
                width += (_RELATION[name] + (2 * _THICK if spaced else 0.0)) * size
                prev = "rel"
                continue
            if name in ("{", "}", "|"):
                width += 0.5 * size
                prev = "ord"
                continue
            width += 0.7 * size  # an unknown symbol
            prev = "ord"
            continue
        cur.take()
        if ch.isalpha():
            width += (_ITALIC.get(ch, 0.55) if ch.islower() else _UPPER) * size
            prev = "ord"
        elif ch.isdigit():
            width += 0.5 * size
            prev = "ord"
        elif ch in "+-":
            unary = prev in ("start", "bin", "rel", "open")
            width += (_BINARY[ch] + (0.0 if (unary or not spaced) else 2 * _MED)) * size
            prev = "bin"
        elif ch in "=<>":
            width += (_RELATION[ch] + (2 * _THICK if spaced else 0.0)) * size
            prev = "rel"
        elif ch in "()[]":
            width += _DELIM * size
            prev = "open" if ch in "([" else "ord"
        elif ch == ",":
            width += (0.28 + (_THIN if spaced else 0.0)) * size
            prev = "open"
        elif ch in "./|;:!'":
            width += 0.5 * size if ch == "/" else 0.28 * size
            prev = "ord"
        else:
            width += 0.5 * size
            prev = "ord"
    return width
