"""Display nodes: a sum or product printed in the order it was written.

SymPy sorts the terms of a sum and the factors of a product; the paper writes
:math:`N_i - P_{i-1,i}\\vartheta_{i-1,i} - P_{i,i+1}\\vartheta_{i,i+1}`.  An
:class:`OrderedSum` or :class:`OrderedProduct` keeps the written order for printing and means
the plain ``Add``/``Mul`` of its arguments for everything else: :func:`plain` turns display
nodes back into ordinary SymPy expressions (verification always works on :func:`plain` forms).
"""

from __future__ import annotations

import sympy as sp

__all__ = ["OrderedProduct", "OrderedSum", "plain"]


class OrderedSum(sp.Expr):  # type: ignore[misc]
    """``a + b + ...`` printed in the given order.

    Examples
    --------
    >>> x, y = sp.symbols("x y")
    >>> from mumodel.symbolic.latex.printer import paper_latex
    >>> paper_latex(OrderedSum(y, x)), paper_latex(y + x)
    ('y + x', 'x + y')
    >>> plain(OrderedSum(y, -x))
    -x + y
    """

    is_commutative = True

    def __new__(cls, *terms: sp.Expr) -> OrderedSum:
        obj: OrderedSum = super().__new__(cls, *map(sp.sympify, terms))
        return obj

    def as_plain(self) -> sp.Expr:
        return sp.Add(*(plain(a) for a in self.args))


class OrderedProduct(sp.Expr):  # type: ignore[misc]
    """``a b ...`` printed in the given order (the multiplication symbol of the config).

    Examples
    --------
    >>> from mumodel.symbolic.latex.printer import paper_latex
    >>> t, q = sp.symbols("t q")
    >>> paper_latex(OrderedProduct(t, q)), paper_latex(t * q)
    ('t q', 'q t')
    """

    is_commutative = True

    def __new__(cls, *factors: sp.Expr) -> OrderedProduct:
        obj: OrderedProduct = super().__new__(cls, *map(sp.sympify, factors))
        return obj

    def as_plain(self) -> sp.Expr:
        return sp.Mul(*(plain(a) for a in self.args))


def plain(expr: sp.Basic) -> sp.Basic:
    """``expr`` with every display node replaced by the ordinary sum or product.

    Examples
    --------
    >>> x = sp.Symbol("x")
    >>> plain(OrderedProduct(2, OrderedSum(x, 1)))
    2*x + 2
    """
    if isinstance(expr, OrderedSum | OrderedProduct):
        return expr.as_plain()
    if not expr.args or not expr.has(OrderedSum, OrderedProduct):
        return expr
    return expr.replace(
        lambda e: isinstance(e, OrderedSum | OrderedProduct), lambda e: e.as_plain()
    )
