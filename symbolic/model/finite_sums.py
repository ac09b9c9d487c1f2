"""Finite sums and products over the grains of a column: the rules that write them out and
the rules of a proof by induction.

Limits follow SymPy's (Karr's) convention: ``Sum(f, (k, a, b))`` with ``b = a - 1`` is empty
(0; a product 1) and with ``b < a - 1`` is minus the sum over ``b + 1 .. a - 1`` (a product the
reciprocal).  Under it ``Sum(f, (k, a, b)) = Sum(f, (k, a, b - 1)) + f(b)`` for every ``a`` and
``b``, and likewise for products, so the peeling rules below hold without a side condition.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["peel_product", "peel_sum", "written_out"]


def peel_sum(expr: sp.Sum) -> sp.Expr:
    """``Sum(f, (k, a, b)) -> Sum(f, (k, a, b - 1)) + f(b)`` (Karr's convention: any ``a, b``)."""
    f, (var, lo, hi) = expr.function, expr.limits[0]
    return sp.Sum(f, (var, lo, hi - 1)) + f.subs(var, hi)


def peel_product(expr: sp.Product) -> sp.Expr:
    """``Product(f, (n, a, b)) -> Product(f, (n, a, b - 1)) * f(b)`` (Karr's convention)."""
    f, (var, lo, hi) = expr.function, expr.limits[0]
    return sp.Product(f, (var, lo, hi - 1)) * f.subs(var, hi)


def written_out(expr: sp.Basic) -> sp.Basic:
    """``expr`` with every sum and product whose number of terms is fixed (its limits differ
    by an integer, e.g. ``0 .. 2`` or ``i + 1 .. i``) written out term by term.

    ``Sum.doit`` and ``Product.doit`` try closed forms and query assumptions on every partial
    result before they fall back on the terms; for a column of a given size the terms are all
    that is wanted, and writing them out is 5 to 20 times faster.  Limits follow Karr's
    convention, as ``doit`` does: an upper limit one below the lower gives the empty sum (0) or
    product (1), one further below gives minus the sum (the reciprocal of the product) over the
    reversed range.  A sum or product whose number of terms depends on a symbol is left as it
    is (its body written out).

    Examples
    --------
    >>> from mumodel.symbolic.symbols import i, k
    >>> x = sp.IndexedBase("x")
    >>> written_out(sp.Sum(x[k], (k, 0, 2)) * sp.Product(x[k], (k, 3, 1)))
    (x[0] + x[1] + x[2])/x[2]
    >>> written_out(sp.Product(x[k], (k, i + 1, i)))
    1
    """
    if isinstance(expr, (sp.Sum, sp.Product)) and len(expr.limits) == 1:
        ((var, lo, hi),) = expr.limits
        lo, hi = written_out(lo), written_out(hi)
        span = hi - lo if lo.is_Integer and hi.is_Integer else sp.expand(hi - lo)
        if span.is_Integer:
            reversed_range = span < -1
            first, count = (hi + 1, -span - 1) if reversed_range else (lo, span + 1)
            body = expr.function
            rebinds = any(
                var in {v for v, *_ in inner.limits} for inner in body.atoms(sp.Sum, sp.Product)
            )
            # subs leaves an inner sum's own index alone; xreplace, much faster, would not
            put = (lambda j: body.subs(var, j)) if rebinds else (lambda j: body.xreplace({var: j}))
            terms = [written_out(put(first + j)) for j in range(int(count))]
            if isinstance(expr, sp.Sum):
                total = sp.Add(*terms)
                return -total if reversed_range else total
            product = sp.Mul(*terms)
            return 1 / product if reversed_range else product
    if not expr.args:
        return expr
    return expr.func(*(written_out(arg) for arg in expr.args))
