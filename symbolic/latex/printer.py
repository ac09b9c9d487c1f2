"""A SymPy LaTeX printer that speaks the paper's notation.

``P[i]`` prints as :math:`P_{i,i+1}`, ``mu[i]`` as :math:`\\mu_{i,i+1}`, ``sigma[i]`` as
:math:`\\sigma_i`; ``log`` prints as ``\\ln``; the symbols ``vartheta``, ``theta``, ``eta``,
``zeta``, ``mu_w``, ``htilde`` print as the paper's Greek letters.
"""

from __future__ import annotations

from typing import Any

import sympy as sp
from sympy.printing.latex import LatexPrinter

__all__ = ["PaperLatexPrinter", "paper_latex"]

_CONTACT = {"P", "mu", "alpha", "vartheta", "theta", "eta"}
_GRAIN = {"N", "sigma", "m", "t", "a", "Q"}
_GREEK = {
    "mu": r"\mu",
    "alpha": r"\alpha",
    "sigma": r"\sigma",
    "vartheta": r"\vartheta",
    "theta": r"\theta",
    "eta": r"\eta",
    "zeta": r"\zeta",
    "lambda": r"\lambda",
    "rho": r"\rho",
    "mu_w": r"\mu_{w}",
    "htilde": r"\tilde{h}",
    "P_0": r"P_{0}",
    "k_J": r"k_{J}",
    "tau": r"\tau",
}


def _index(expr: sp.Expr, printer: LatexPrinter) -> str:
    return str(printer._print(expr))


class PaperLatexPrinter(LatexPrinter):  # type: ignore[misc]
    """LaTeX printer with the paper's conventions (``\\ln``, contact subscripts ``i,i+1``)."""

    printmethod = "_paper_latex"

    def __init__(self, settings: dict[str, Any] | None = None) -> None:
        base = {"ln_notation": True, "mul_symbol": None}
        base.update(settings or {})
        super().__init__(base)

    def _print_Indexed(self, expr: sp.Indexed) -> str:
        name = str(expr.base)
        (idx,) = expr.indices
        head = _GREEK.get(name, name)
        if name in _CONTACT:
            sub = f"{_index(idx, self)},{_index(idx + 1, self)}"
        else:
            sub = _index(idx, self)
        return f"{head}_{{{sub}}}"

    def _print_Symbol(self, expr: sp.Symbol, style: str = "plain") -> str:
        if expr.name in _GREEK:
            return _GREEK[expr.name]
        return str(super()._print_Symbol(expr))


def paper_latex(expr: sp.Basic, **settings: Any) -> str:
    """LaTeX of ``expr`` in the paper's notation.

    Examples
    --------
    >>> from mumodel.symbolic.symbols import P, i
    >>> paper_latex(P[i])
    'P_{i,i + 1}'
    >>> paper_latex(sp.log(sp.Symbol("x")))
    '\\\\ln{\\\\left(x \\\\right)}'
    """
    return str(PaperLatexPrinter(settings).doprint(expr))
