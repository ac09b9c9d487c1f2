"""A derivation step: a statement, an equation, and how it was verified."""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from mumodel.symbolic.checks import Check

__all__ = ["Step"]


@dataclass(frozen=True)
class Step:
    """One verified step of a derivation.

    A ``Step`` is only ever constructed after its equation ``lhs = rhs`` has been verified; the
    :attr:`check` records how.  Steps render themselves in a notebook (``_repr_latex_``).

    Attributes
    ----------
    key : str
        Stable identifier (also the LaTeX label suffix), e.g. ``"closed-form"``.
    title : str
        Short title.
    statement : str
        One or two sentences of prose (plain text, may contain inline ``$...$`` LaTeX).
    lhs, rhs : sympy.Expr
        The two sides of the displayed equation.
    check : Check
        How the equation was verified.
    paper : str
        The label of the paper's equation this step corresponds to (``""`` if none).
    extra : tuple of (sympy.Expr, sympy.Expr)
        Further verified equalities displayed with the step (definitions that follow it).
    """

    key: str
    title: str
    statement: str
    lhs: sp.Expr
    rhs: sp.Expr
    check: Check
    paper: str = ""
    extra: tuple[tuple[sp.Expr, sp.Expr], ...] = field(default=())

    @property
    def equation(self) -> sp.Eq:
        """The step's equation as an unevaluated :class:`sympy.Eq`."""
        return sp.Eq(self.lhs, self.rhs, evaluate=False)

    def latex(self) -> str:
        """LaTeX of the equation in the paper's notation.

        Examples
        --------
        >>> from mumodel.symbolic.checks import Check
        >>> x = sp.Symbol("x")
        >>> Step("s", "t", "", x, 2 * x, Check("identity", "")).latex()
        'x = 2 x'
        """
        from mumodel.symbolic.latex.printer import paper_latex

        return f"{paper_latex(self.lhs)} = {paper_latex(self.rhs)}"

    def _repr_latex_(self) -> str:
        return f"$\\displaystyle {self.latex()}$"
