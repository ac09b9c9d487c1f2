"""A SymPy LaTeX printer that speaks the paper's notation.

``P[i]`` prints as :math:`P_{i,i+1}`, ``mu[i]`` as :math:`\\mu_{i,i+1}`, ``sigma[i]`` as
:math:`\\sigma_i`; ``log`` prints as ``\\ln``; ``sin(alpha)`` as ``\\sin\\alpha``; the symbols
``vartheta``, ``theta``, ``eta``, ``zeta``, ``mu_w``, ``htilde`` print as the paper's letters.

Products are ordered as a physicist writes them (numbers, then symbols, then brackets, then
functions, sums and products last, so that ``\\mu\\cos\\alpha`` never reads as
``\\cos(\\alpha\\mu)``), and a sum starts with a positive term when it has one
(``\\sin\\alpha - \\mu\\cos\\alpha``).  :class:`~mumodel.symbolic.latex.nodes.OrderedSum` and
:class:`~mumodel.symbolic.latex.nodes.OrderedProduct` keep the order they were written in.
Exponents use a slash (:math:`e^{-h/\\lambda}`), not a built-up fraction.
"""

from __future__ import annotations

from typing import Any

import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.printing.latex import LatexPrinter
from sympy.printing.precedence import PRECEDENCE

from mumodel.symbolic.latex.config import DEFAULT, LatexConfig
from mumodel.symbolic.latex.nodes import OrderedProduct, OrderedSum

__all__ = ["NAMES", "SUBSCRIPTED_FUNCTIONS", "PaperLatexPrinter", "add_terms", "paper_latex"]

_CONTACT = {"P", "mu", "alpha", "vartheta", "theta", "eta", "F", "C"}

NAMES: dict[str, str] = {
    "mu": r"\mu",
    "alpha": r"\alpha",
    "sigma": r"\sigma",
    "vartheta": r"\vartheta",
    "theta": r"\theta",
    "eta": r"\eta",
    "zeta": r"\zeta",
    "lambda": r"\lambda",
    "lambda_h": r"\lambda_{h}",
    "rho": r"\rho",
    "mu_w": r"\mu_{w}",
    "htilde": r"\tilde{h}",
    "htilde_printed": r"\tilde{h}_{\mathrm{printed}}",
    "P_0": r"P_{0}",
    "P_infty": r"P_{\infty}",
    "N_infty": r"N_{\infty}",
    "k_J": r"k_{J}",
    "k_J_depth": r"k_{J}^{(h)}",
    "tau": r"\tau",
    "tau_i": r"\tau_{i}",
    "kappa": r"\kappa",
    "P_printed": r"P_{\mathrm{printed}}",
    "h_i": r"h_{i}",
    "F_x": r"F_{x}",
    "F_y": r"F_{y}",
    "Cw": r"C^{w}",
    "beta": r"\beta",
    "tau_upper": r"\tau^{\mathrm{upper}}",
    "tau_lower": r"\tau^{\mathrm{lower}}",
    "n_u": r"n_{u}",
    "n_e": r"n_{e}",
    "n_e^mu": r"n_{e}^{\mu}",
    "mu_max": r"\mu_{\max}",
    "M_i": r"M_{i}",
    "R^*": r"R^{*}",
    "C_infty": r"C_{\infty}",
    "F_y_k": r"F_{y,k}",
}
"""LaTeX of named symbols (and of the heads of indexed quantities and functions)."""

SUBSCRIPTED_FUNCTIONS = {"T"}
"""Undefined functions printed with subscripts: ``T(a, b)`` is :math:`T_{a,b}`."""

# rank of a factor in a product: numbers, symbols, named functions, brackets, functions, big
_RANK_NUMBER, _RANK_SYMBOL, _RANK_UNDEF, _RANK_ADD, _RANK_FUNC, _RANK_BIG = range(6)
_PRIORITY = {
    name: j
    for j, name in enumerate(
        [
            "rho",
            "m",
            "g",
            "h",
            "d",
            "D",
            "r",
            "P_0",
            "mu",
            "mu_w",
            "sigma",
            "P",
            "N",
            "Q",
            "vartheta",
            "theta",
        ]
    )
}
_BIG = (sp.Sum, sp.Product, sp.Integral, sp.Derivative, sp.Subs, sp.Limit)


def _is_sum(expr: sp.Basic) -> bool:
    return isinstance(expr, sp.Add | OrderedSum)


def _head_name(expr: sp.Basic) -> str:
    if isinstance(expr, sp.Indexed):
        return str(expr.base)
    if isinstance(expr, sp.Symbol):
        return str(expr.name)
    return ""


def _factor_key(expr: sp.Basic) -> tuple[int, int, str]:
    base = expr.base if isinstance(expr, sp.Pow) else expr
    if expr.is_Number:
        rank = _RANK_NUMBER
    elif isinstance(base, sp.Symbol | sp.Indexed | OrderedProduct):
        rank = _RANK_SYMBOL
    elif isinstance(base, AppliedUndef | sp.exp):
        rank = _RANK_UNDEF
    elif _is_sum(base):
        rank = _RANK_ADD
    elif isinstance(base, _BIG):
        rank = _RANK_BIG
    elif isinstance(base, sp.Function):
        rank = _RANK_FUNC
    else:
        rank = _RANK_ADD
    return rank, _PRIORITY.get(_head_name(base), len(_PRIORITY)), sp.srepr(expr)


class PaperLatexPrinter(LatexPrinter):  # type: ignore[misc]
    """LaTeX printer with the paper's conventions.

    Parameters
    ----------
    settings : dict, optional
        Further settings of :class:`sympy.printing.latex.LatexPrinter`.
    config : LatexConfig, optional
        Multiplication symbol, bracket folding and fraction splitting.
    """

    printmethod = "_latex"

    def __init__(
        self, settings: dict[str, Any] | None = None, config: LatexConfig = DEFAULT
    ) -> None:
        base: dict[str, Any] = {
            "ln_notation": True,
            "mul_symbol": "dot" if config.mul_symbol == "cdot" else None,
            "fold_func_brackets": config.fold_function_brackets,
            "mat_delim": "(",
            "mat_str": "matrix",
            "diff_operator": "rd",
        }
        base.update(settings or {})
        super().__init__(base)
        self.config = config
        self._inline = 0  # > 0 inside exponents: fractions as a/b

    # -- atoms ---------------------------------------------------------------------------
    def _print_Indexed(self, expr: sp.Indexed) -> str:
        name = str(expr.base)
        (idx,) = expr.indices
        head = NAMES.get(name, name)
        if name in _CONTACT:
            sub = f"{self._print(idx)},{self._print(idx + 1)}"
        else:
            sub = str(self._print(idx))
        return f"{head}_{{{sub}}}"

    def _print_Symbol(self, expr: sp.Symbol, style: str = "plain") -> str:
        if expr.name in NAMES:
            return NAMES[expr.name]
        return str(super()._print_Symbol(expr, style=style))

    def _print_Function(self, expr: sp.Function, exp: str | None = None) -> str:
        if isinstance(expr, AppliedUndef):
            name = expr.func.__name__
            args = ",".join(str(self._print(a)) for a in expr.args)
            if name in SUBSCRIPTED_FUNCTIONS:
                tex = f"{name}_{{{args}}}"
            else:
                tex = rf"{NAMES.get(name, name)}\left({args}\right)"
            return f"{tex}^{{{exp}}}" if exp is not None else tex
        return str(super()._print_Function(expr, exp))

    def _print_log(self, expr: sp.Expr, exp: str | None = None) -> str:
        arg = expr.args[0]
        inner = str(self._print(arg))
        if isinstance(arg, sp.Symbol | sp.Indexed) and self.config.fold_function_brackets:
            head, body = r"\ln", f" {{{inner}}}"
        else:
            head, body = r"\ln", rf"\left({inner}\right)"
        return f"{head}^{{{exp}}}{body}" if exp is not None else head + body

    def _print_ExpBase(self, expr: sp.Expr, exp: str | None = None) -> str:
        self._inline += 1
        try:
            arg = self._print(expr.args[0])
        finally:
            self._inline -= 1
        return str(self._do_exponent(f"e^{{{arg}}}", exp))

    def _print_Derivative(self, expr: sp.Derivative) -> str:
        if len(expr.variables) == 1 and isinstance(expr.expr, AppliedUndef):
            (var,) = expr.variables
            head = NAMES.get(expr.expr.func.__name__, expr.expr.func.__name__)
            return rf"\frac{{\mathrm{{d}}{head}}}{{\mathrm{{d}}{self._print(var)}}}"
        return str(super()._print_Derivative(expr))

    def _print_Subs(self, expr: sp.Subs) -> str:
        inner, old, new = expr.args
        at = ",".join(f"{self._print(a)}={self._print(b)}" for a, b in zip(old, new, strict=True))
        return rf"\left.{self._print(inner)}\right|_{{{at}}}"

    # -- sums ------------------------------------------------------------------------------
    def ordered_terms(self, expr: sp.Expr) -> list[sp.Expr]:
        """The terms of a sum in printing order (see the module docstring)."""
        if isinstance(expr, OrderedSum):
            return list(expr.args)
        if not isinstance(expr, sp.Add):
            return [expr]
        terms = list(expr.as_ordered_terms())
        first = next((t for t in terms if not t.could_extract_minus_sign()), None)
        if first is not None and terms[0].could_extract_minus_sign():
            terms.remove(first)
            terms.insert(0, first)
        return terms

    def signed_term(self, term: sp.Expr) -> tuple[str, str]:
        """``("+", latex)`` or ``("-", latex of -term)`` for a term of a sum."""
        if (
            isinstance(term, OrderedProduct)
            and term.args
            and term.args[0].could_extract_minus_sign()
        ):
            sign, term = "-", OrderedProduct(-term.args[0], *term.args[1:])
            if term.args[0] == 1:
                term = OrderedProduct(*term.args[1:])
        elif term.could_extract_minus_sign():
            sign, term = "-", -term
        else:
            sign = "+"
        body = str(self._print(term))
        if _is_sum(term):
            body = rf"\left({body}\right)"
        return sign, body

    def _join_terms(self, terms: list[sp.Expr]) -> str:
        tex = ""
        for j, term in enumerate(terms):
            sign, body = self.signed_term(term)
            if j == 0:
                tex += "- " + body if sign == "-" else body
            else:
                tex += f" {sign} {body}"
        return tex

    def _print_Add(self, expr: sp.Add, order: str | None = None) -> str:
        return self._join_terms(self.ordered_terms(expr))

    def _print_OrderedSum(self, expr: OrderedSum) -> str:
        return self._join_terms(list(expr.args))

    def _print_MatAdd(self, expr: sp.MatAdd) -> str:
        return self._join_terms(list(expr.args))

    # -- products --------------------------------------------------------------------------
    def _factor_tex(self, f: sp.Expr, last: bool) -> str:
        tex = str(self._print(f))
        if _is_sum(f) or (isinstance(f, _BIG) and not last):
            tex = rf"\left({tex}\right)"
        return tex

    def _join_factors(self, factors: list[sp.Expr], bare: bool = False) -> str:
        """Factors joined by the multiplication symbol; ``bare``: a lone sum gets no brackets."""
        if bare and len(factors) == 1 and _is_sum(factors[0]):
            return str(self._print(factors[0]))
        sep = self.config.multiplication
        parts: list[str] = []
        last_number = False
        for j, f in enumerate(factors):
            tex = self._factor_tex(f, last=j == len(factors) - 1)
            if parts:
                parts.append(" \\cdot " if (last_number and f.is_Number) else sep)
            parts.append(tex)
            last_number = bool(f.is_Number)
        return "".join(parts)

    def _print_OrderedProduct(self, expr: OrderedProduct) -> str:
        return self._join_factors(list(expr.args))

    def _fraction(self, num: str, den: str) -> str:
        if self._inline:
            return f"{num}/{den}"
        return rf"\frac{{{num}}}{{{den}}}"

    def _print_Mul(self, expr: sp.Expr) -> str:
        sign = ""
        if expr.could_extract_minus_sign():
            sign, expr = "- ", -expr
        coeff, factors = expr.as_coeff_mul() if isinstance(expr, sp.Mul) else (sp.S.One, (expr,))
        num: list[sp.Expr] = []
        den: list[sp.Expr] = []
        for f in factors:
            b, e = f.as_base_exp()
            if e.is_number and e.is_negative:
                den.append(b if e == -1 else sp.Pow(b, -e))
            else:
                num.append(f)
        if isinstance(coeff, sp.Rational):
            if coeff.p != 1:
                num.append(sp.Integer(coeff.p))
            if coeff.q != 1:
                den.append(sp.Integer(coeff.q))
        elif coeff != 1:
            num.append(coeff)
        num.sort(key=_factor_key)
        den.sort(key=_factor_key)
        if not den:
            return sign + (self._join_factors(num) if num else "1")
        if self._inline:
            snum = self._join_factors(num) if num else "1"
            sden = self._join_factors(den)
            if len(den) == 1 and not _is_sum(den[0]):
                sden = str(self._print(den[0]))
            return sign + f"{snum}/{sden}"
        sden = self._join_factors(den, bare=True)
        big = [f for f in num if isinstance(f, _BIG)]
        if self.config.long_frac_ratio is not None and big:
            small = [f for f in num if not isinstance(f, _BIG)]
            head = self._join_factors(small, bare=True) if small else "1"
            tail = self._join_factors(big)
            return sign + self._fraction(head, sden) + self.config.multiplication + tail
        snum = self._join_factors(num, bare=True) if num else "1"
        return sign + self._fraction(snum, sden)

    def _print_Pow(self, expr: sp.Pow) -> str:
        if expr.exp.is_number and expr.exp.is_negative and expr.exp != -sp.S.Half:
            return self._print_Mul(expr)
        if isinstance(expr.base, OrderedSum | OrderedProduct | sp.Mul):
            self._inline += 1
            try:
                exp = self._print(expr.exp)
            finally:
                self._inline -= 1
            return rf"\left({self._print(expr.base)}\right)^{{{exp}}}"
        if isinstance(expr.base, sp.Function) and not isinstance(expr.base, AppliedUndef):
            return str(super()._print_Pow(expr))
        self._inline += 1
        try:
            exp = self._print(expr.exp)
        finally:
            self._inline -= 1
        base = str(self.parenthesize(expr.base, PRECEDENCE["Pow"]))
        if _is_sum(expr.base) and not base.startswith(r"\left("):
            base = rf"\left({base}\right)"
        return f"{base}^{{{exp}}}"


def paper_latex(expr: sp.Basic, config: LatexConfig = DEFAULT, **settings: Any) -> str:
    """LaTeX of ``expr`` in the paper's notation.

    Examples
    --------
    >>> from mumodel.symbolic.symbols import P, alpha, i, mu
    >>> paper_latex(P[i])
    'P_{i,i + 1}'
    >>> paper_latex(sp.sin(alpha[i]) - mu[i] * sp.cos(alpha[i]))
    '\\\\sin {\\\\alpha_{i,i + 1}} - \\\\mu_{i,i + 1} \\\\cos {\\\\alpha_{i,i + 1}}'
    >>> paper_latex(sp.log(sp.Symbol("x")))
    '\\\\ln {x}'
    >>> paper_latex(sp.Symbol("m") * sp.Symbol("g"), LatexConfig(mul_symbol="cdot"))
    'm \\\\cdot g'
    >>> paper_latex(sp.exp(-sp.Symbol("h") / sp.Symbol("lambda")))
    'e^{- h/\\\\lambda}'
    """
    return str(PaperLatexPrinter(settings, config).doprint(expr))


def add_terms(expr: sp.Expr, config: LatexConfig = DEFAULT) -> list[tuple[str, str]]:
    """The top-level terms of ``expr`` as ``(sign, latex)`` pairs, in printing order.

    This is where a long sum may be broken across lines.

    Examples
    --------
    >>> x, y = sp.symbols("x y")
    >>> add_terms(x - 2 * y)
    [('+', 'x'), ('-', '2 y')]
    >>> add_terms(x)
    [('+', 'x')]
    """
    printer = PaperLatexPrinter(None, config)
    return [printer.signed_term(t) for t in printer.ordered_terms(expr)]
