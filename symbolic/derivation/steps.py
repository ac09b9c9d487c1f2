"""A derivation step: a statement, its displayed equations, and how each was verified.

A step displays one or more *lines*.  The first line is the step's equation ``lhs = rhs``;
further lines (:attr:`Step.extra`) either state another equality or continue the previous one
(``= ...``, a chain).  Abstract symbols in the lines (the paper's :math:`\\vartheta_{i,i+1}`,
:math:`T_{k+1,i}`, :math:`\\lambda`, ...) are tied to their meaning by the step's
:attr:`Step.where` definitions; verification substitutes them (:func:`expand_definitions`), so
what is displayed is exactly what was checked.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import sympy as sp
from sympy.core.function import AppliedUndef

from mumodel.symbolic.derivation.checks import Check
from mumodel.symbolic.latex.nodes import plain
from mumodel.symbolic.latex.printer import paper_latex

__all__ = ["Definition", "Line", "Step", "Steps", "expand_definitions"]


@dataclass(frozen=True)
class Definition:
    """``symbol := value``, substituted before a line is verified.

    Attributes
    ----------
    symbol : sympy.Basic
        A symbol, an indexed quantity (``vartheta[i]``) or an undefined function applied to
        symbols (``T(i_1, i_2)``: every application ``T(a, b)`` is replaced).
    value : sympy.Basic
        What it stands for.
    shown : bool
        Displayed under the equations ("where ...").  Hidden definitions tie a symbol to an
        earlier result (the step's statement says which).
    """

    symbol: sp.Basic
    value: sp.Basic
    shown: bool = True


def _undef_replacer(defn: Definition) -> tuple[type, sp.Lambda] | None:
    sym = defn.symbol
    if isinstance(sym, AppliedUndef) and all(isinstance(a, sp.Symbol) for a in sym.args):
        return sym.func, sp.Lambda(sym.args, plain(defn.value))
    return None


def expand_definitions(expr: sp.Basic, where: Sequence[Definition]) -> sp.Basic:
    """``expr`` with every definition substituted (repeatedly, so definitions may nest).

    Display nodes become plain sums and products (:func:`~mumodel.symbolic.latex.nodes.plain`);
    unevaluated substitutions, derivatives and limits (``Subs``, ``Derivative``, ``Limit``) are
    evaluated after the substitution; a ``Sum`` or ``Product`` is written out only when its
    limits are numbers.

    Examples
    --------
    >>> x, y, z = sp.symbols("x y z")
    >>> expand_definitions(x + y, [Definition(x, 2 * y), Definition(y, z)])
    3*z
    >>> T = sp.Function("T")
    >>> a, b = sp.symbols("a b")
    >>> expand_definitions(T(1, z), [Definition(T(a, b), a + b)])
    z + 1
    """
    symbols = {plain(d.symbol): plain(d.value) for d in where if _undef_replacer(d) is None}
    funcs = [r for d in where if (r := _undef_replacer(d)) is not None]
    expr = plain(expr)
    for _ in range(len(where) + 2):
        new = expr.xreplace(symbols) if symbols else expr
        for func, lam in funcs:
            new = new.replace(func, lam)
        if new == expr:
            break
        expr = new
    else:
        raise ValueError("definitions do not terminate (a definition refers to itself)")
    for kind in (sp.Subs, sp.Derivative, sp.Limit):
        expr = expr.replace(lambda e, kind=kind: isinstance(e, kind), lambda e: e.doit())
    return expr.replace(_finite, lambda e: e.doit())


def _finite(expr: sp.Basic) -> bool:
    """A sum or product whose limits are numbers (it can be written out)."""
    if not isinstance(expr, sp.Sum | sp.Product):
        return False
    return all(lo.is_Integer and hi.is_Integer for _, lo, hi in expr.limits)


@dataclass(frozen=True)
class Line:
    """One displayed line: ``lhs = rhs`` (or ``= rhs`` continuing a chain when ``lhs`` is None).

    Attributes
    ----------
    lhs : sympy.Basic or None
        Left side; ``None`` continues the previous line (its left side is the chain's head).
    rhs : sympy.Basic
        Right side.
    check : Check
        How this line was verified.
    """

    lhs: sp.Basic | None
    rhs: sp.Basic
    check: Check


class Steps(list["Step"]):
    """Steps of a derivation, in order: a list that a notebook shows as their LaTeX and a
    terminal as their keys (each step's ``repr`` is short too)."""

    def __repr__(self) -> str:
        return f"Steps({len(self)}: {', '.join(s.key for s in self)})" if self else "Steps(0)"

    def _repr_latex_(self) -> str:
        return "\n".join(s._repr_latex_() for s in self)


@dataclass(frozen=True)
class Step:
    """One verified step of a derivation.

    A ``Step`` is only ever constructed after every one of its displayed lines has been verified
    (see :meth:`mumodel.symbolic.derivation.Derivation.form`); :attr:`check` records how the
    first line was verified, :attr:`extra_checks` how the others were.  Steps render themselves
    in a notebook (``_repr_latex_``).

    Attributes
    ----------
    key : str
        Stable identifier (also the LaTeX label suffix), e.g. ``"closed-form"``.
    title : str
        Short title (may contain inline ``$...$`` LaTeX).
    statement : str
        One or two sentences of prose (may contain inline ``$...$`` LaTeX).
    lhs, rhs : sympy.Basic
        The two sides of the step's equation (the first displayed line).
    check : Check
        How that equation was verified.
    paper : str
        The label of the paper's equation this step corresponds to (``""`` if none).
    extra : tuple of (sympy.Basic or None, sympy.Basic)
        Further displayed lines; a ``None`` left side continues the previous line.
    extra_checks : tuple of Check
        How each line of :attr:`extra` was verified (same length as :attr:`extra`).
    where : tuple of Definition
        Definitions of the abstract symbols of the lines.
    """

    key: str
    title: str
    statement: str
    lhs: sp.Basic
    rhs: sp.Basic
    check: Check
    paper: str = ""
    extra: tuple[tuple[sp.Basic | None, sp.Basic], ...] = field(default=())
    extra_checks: tuple[Check, ...] = field(default=())
    where: tuple[Definition, ...] = field(default=())

    def __post_init__(self) -> None:
        if self.extra_checks and len(self.extra_checks) != len(self.extra):
            raise ValueError(f"step {self.key!r}: one check per extra line is needed")

    def __repr__(self) -> str:
        """The key, the line count and how the first line was verified (the expressions are
        its LaTeX, ``_repr_latex_``, and its fields)."""
        lines = 1 + len(self.extra)
        return f"Step({self.key!r}, {lines} line{'s' * (lines > 1)}, {self.check.method})"

    @property
    def equation(self) -> sp.Eq:
        """The step's equation as an unevaluated :class:`sympy.Eq`."""
        return sp.Eq(self.lhs, self.rhs, evaluate=False)

    @property
    def lines(self) -> tuple[Line, ...]:
        """Every displayed line with its check, the step's equation first."""
        checks = self.extra_checks or (self.check,) * len(self.extra)
        out = [Line(self.lhs, self.rhs, self.check)]
        out += [Line(lhs, rhs, chk) for (lhs, rhs), chk in zip(self.extra, checks, strict=True)]
        return tuple(out)

    def latex(self) -> str:
        """LaTeX of the step's equation in the paper's notation.

        Examples
        --------
        >>> from mumodel.symbolic.derivation.checks import Check
        >>> x = sp.Symbol("x")
        >>> Step("s", "t", "", x, 2 * x, Check("identity", "")).latex()
        'x = 2 x'
        """

        return f"{paper_latex(self.lhs)} = {paper_latex(self.rhs)}"

    def latex_lines(self) -> str:
        """LaTeX of every displayed line and shown definition, as an ``aligned`` block.

        Examples
        --------
        >>> from mumodel.symbolic.derivation.checks import Check
        >>> x, y = sp.symbols("x y")
        >>> c = Check("identity", "")
        >>> print(Step("s", "t", "", x, 2 * y, c, extra=((None, y + y),),
        ...            where=(Definition(x, 2 * y),)).latex_lines())
        \\begin{aligned}
        x &= 2 y\\\\
        &= 2 y\\\\
        &\\text{where } x = 2 y
        \\end{aligned}
        """

        rows = []
        for line in self.lines:
            left = "" if line.lhs is None else paper_latex(line.lhs) + " "
            rows.append(f"{left}&= {paper_latex(line.rhs)}")
        shown = [d for d in self.where if d.shown]
        if shown:
            defs = ",\\quad ".join(
                f"{paper_latex(d.symbol)} = {paper_latex(d.value)}" for d in shown
            )
            rows.append(f"&\\text{{where }} {defs}")
        return "\\begin{aligned}\n" + "\\\\\n".join(rows) + "\n\\end{aligned}"

    def _repr_latex_(self) -> str:
        if not self.extra and not any(d.shown for d in self.where):
            return f"$\\displaystyle {self.latex()}$"
        return f"$\\displaystyle {self.latex_lines()}$"
