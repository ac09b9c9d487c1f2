"""Finite sums and products over the grains of a column: the rules that write them out and
the rules of a proof by induction.

Limits follow the paper: a sum or product whose upper limit is below its lower is empty (0;
a product 1), as its ``T_{i_1,i_2}`` is 1 for ``i_2 < i_1``.  SymPy's ``doit`` follows Karr's
convention instead, which agrees for ``b = a - 1`` but makes a range reversed further
(``b < a - 1``) minus the sum over ``b + 1 .. a - 1`` (a product the reciprocal).  Every rule
here holds as the paper reads limits: a last term is peeled only where the range holds it
(:func:`shifted_down`), and a number of terms is used only where it cannot be negative
(:func:`normal_form`).
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import sympy as sp

__all__ = [
    "fresh_bound",
    "normal_form",
    "opaque",
    "shifted_down",
    "written_out",
]


def fresh_bound(expr: sp.Basic, depth: int = 0) -> sp.Basic:
    """``expr`` with the variable of every sum and product named by its depth, ``_bound0``
    outermost (names no formula can hold): a variable is then never bound again inside its
    own body, so no value put into a body captures one (``subs`` and ``xreplace`` do not
    rename bound variables; a sum over ``k`` inside one over ``n`` whose limits hold ``k``
    made a formula that differs from 12 grains on look proven).  Equal structures get equal
    names, so the terms of a formula and of the model written out are shared.  Several limits
    of one sum count as nested, the first innermost, as SymPy reads them.

    Examples
    --------
    >>> from mumodel.symbolic.symbols import k, n
    >>> x = sp.IndexedBase("x")
    >>> e = sp.Sum(2 * sp.Sum(x[n] * k, (k, 0, 1)), (n, k, k))  # = 2 x_k (0 + 1)
    >>> written_out(e), written_out(fresh_bound(e))  # n = k captured by the inner sum, then not
    (2*x[1], 2*x[k])
    """
    if not isinstance(expr, sp.Basic) or not expr.args:
        return expr
    if not isinstance(expr, (sp.Sum, sp.Product)):
        return expr.func(*(fresh_bound(arg, depth) for arg in expr.args))
    m = len(expr.limits)
    names = [sp.Symbol(f"_bound{depth + m - 1 - j}", integer=True) for j in range(m)]
    # limit j (0 innermost) sits at depth depth + m - 1 - j; its bounds see the outer ones
    limits = [
        (v, fresh_bound(lo, depth + m - 1 - j), fresh_bound(hi, depth + m - 1 - j))
        for j, (v, lo, hi) in enumerate(expr.limits)
    ]
    body = fresh_bound(expr.function, depth + m)
    for j, (var, _, _) in enumerate(limits):  # innermost first: its own occurrences
        new = names[j]
        body = body.xreplace({var: new})
        limits[:j] = [(v, lo.xreplace({var: new}), hi.xreplace({var: new}))
                      for v, lo, hi in limits[:j]]  # fmt: skip
        limits[j] = (new, limits[j][1], limits[j][2])
    return expr.func(body, *limits)


def written_out(expr: sp.Basic) -> sp.Basic:
    """``expr`` with every sum and product whose number of terms is fixed (its limits differ
    by an integer, e.g. ``0 .. 2`` or ``i + 1 .. i``) written out term by term.

    ``Sum.doit`` and ``Product.doit`` try closed forms and query assumptions on every partial
    result before they fall back on the terms; for a column of a given size the terms are all
    that is wanted, and writing them out is 5 to 20 times faster.  An upper limit below the
    lower gives the empty sum (0) or product (1), as the paper reads it (``doit``, following
    Karr's convention, differs where it is more than one below).  A sum or product whose
    number of terms depends on a symbol is left as it is (its body written out).

    Examples
    --------
    >>> from mumodel.symbolic.symbols import i, k
    >>> x = sp.IndexedBase("x")
    >>> written_out(sp.Sum(x[k], (k, 0, 2)) * sp.Product(x[k], (k, 1, 2)))
    (x[0] + x[1] + x[2])*x[1]*x[2]
    >>> written_out(sp.Product(x[k], (k, i + 1, i)))
    1
    >>> written_out(sp.Product(x[k], (k, 3, 1)))  # Karr's: 1/x[2]
    1
    """
    if isinstance(expr, (sp.Sum, sp.Product)) and len(expr.limits) > 1:
        # several limits, the first the innermost (SymPy merges a sum directly inside a
        # sum): the outermost over the inner ones, or the inner ones written out (SymPy's doit
        # got a product whose variable is also in its own lower limit wrong here)
        inner_op = expr.func(expr.function, *expr.limits[:-1])
        single = _write_limit(expr.func, inner_op, expr.limits[-1])
        if single is not None:
            return single
        inner = written_out(inner_op)
        return expr if inner == inner_op else expr.func(inner, expr.limits[-1])
    if isinstance(expr, (sp.Sum, sp.Product)) and len(expr.limits) == 1:
        single = _write_limit(expr.func, expr.function, expr.limits[0])
        if single is not None:
            return single
    if not expr.args:
        return expr
    return expr.func(*(written_out(arg) for arg in expr.args))


def _write_limit(
    func: type, body: sp.Basic, limit: tuple[sp.Basic, sp.Basic, sp.Basic]
) -> sp.Basic | None:
    """The sum (``func`` Sum) or product of ``body`` over ``limit`` written out, or None when
    its number of terms is not fixed."""
    var, lo, hi = limit
    lo, hi = written_out(lo), written_out(hi)
    span = hi - lo if lo.is_Integer and hi.is_Integer else sp.expand(hi - lo)
    if not span.is_Integer:
        return None
    terms = [_term(body, var, lo + j) for j in range(max(int(span) + 1, 0))]
    return sp.Add(*terms) if func is sp.Sum else sp.Mul(*terms)


@functools.lru_cache(maxsize=1 << 16)
def _term(body: sp.Basic, var: sp.Symbol, value: sp.Expr) -> sp.Basic:
    """The term ``var = value`` of a sum or product with body ``body``, written out.  Kept:
    the factors of the closed form's nested products recur for every term of its sum, and
    building their indexed symbols again (SymPy deduces their assumptions) was most of the
    time of a long column."""
    rebinds = any(var in {v for v, *_ in inner.limits} for inner in body.atoms(sp.Sum, sp.Product))
    # subs leaves an inner sum's own index alone; xreplace, much faster, would not
    return written_out(body.subs(var, value) if rebinds else body.xreplace({var: value}))


def shifted_down(expr: sp.Expr, index: sp.Symbol, start: int = 1) -> sp.Expr | None:
    """``expr``, a function of ``index``, in terms of the sums and products of
    ``expr.subs(index, index - 1)`` for every ``index >= start``, or None when its limits do
    not allow it.

    Every sum or product whose upper limit is ``index + c`` (``c`` an integer) and whose lower
    limit is free of ``index`` loses its last term, ``Sum(f, (k, a, index + c)) ->
    Sum(f, (k, a, index - 1 + c)) + f(index + c)`` (a product its last factor), and the same
    is done inside its body and its last term; a sum or product with a fixed number of terms
    is written out (:func:`written_out`).  Any other dependence of a limit on ``index``
    (``2 index``, a lower limit ``index``) returns None, and so does a sum or product that
    binds ``index`` itself: putting ``k = index + c`` into its body would capture it
    (``subs`` does not rename bound variables), which made a formula that differs from 17
    grains on look proven.  What remains of ``index`` outside the sums and products is the
    new contact's (``eta_{i,i+1}``).

    A sum or product is peeled only where its range is not empty: over an empty range the
    peel leaves one reversed further, where the paper's convention and Karr's differ, and
    Karr's product there is the reciprocal of the factor the peel multiplies back, undefined
    where that factor is 0.  It is therefore peeled only when ``index + c`` is at least its
    lower limit for every ``index >= start`` and every value of the enclosing sums' and
    products' variables (a lower limit a number, or such a variable plus a number); otherwise
    None.

    Examples
    --------
    >>> from mumodel.symbolic.symbols import i, k, n
    >>> x = sp.IndexedBase("x")
    >>> shifted_down(sp.Sum(x[k], (k, 0, i)), i)
    x[i] + Sum(x[k], (k, 0, i - 1))
    >>> shifted_down(sp.Sum(x[k], (k, 0, 2 * i)), i) is None
    True
    >>> shifted_down(sp.Sum(sp.Sum(k - i, (i, 0, k)) * 2, (k, 0, i)), i) is None  # binds i
    True
    >>> shifted_down(sp.Product(x[n], (n, 3, i)), i) is None  # empty for i = 1, 2
    True
    >>> shifted_down(sp.Product(x[n], (n, 3, i)), i, start=3)
    x[i]*Product(x[n], (n, 3, i - 1))
    """
    if any(index in {v for v, *_ in op.limits} for op in expr.atoms(sp.Sum, sp.Product)):
        return None
    return _shifted(expr, index, start, {})


def _peel_holds(
    lo: sp.Expr, hi: sp.Expr, index: sp.Symbol, start: int, reach: dict[sp.Symbol, sp.Expr]
) -> bool:
    """Whether ``hi >= lo`` for every ``index >= start``, the enclosing variables at their
    largest values ``reach`` (``lo`` a number, or such a variable plus a number)."""
    free = lo.free_symbols
    if free and not (len(free) == 1 and (v := next(iter(free))) in reach
                     and sp.expand(lo - v).is_Integer):  # fmt: skip
        return False
    gap = sp.expand(hi - lo.xreplace(reach))  # (hi - lo) at its smallest
    slope = gap.coeff(index)
    rest = sp.expand(gap - slope * index)
    if not (slope in (0, 1) and rest.is_Integer):
        return False
    return bool(slope * start + rest >= 0)


def _shifted(
    expr: sp.Expr, index: sp.Symbol, start: int, reach: dict[sp.Symbol, sp.Expr]
) -> sp.Expr | None:
    if isinstance(expr, (sp.Sum, sp.Product)):
        written = written_out(expr)  # a fixed number of terms: no sum left to peel here
        if written != expr:
            return _shifted(written, index, start, reach)
        if len(expr.limits) != 1:
            return None
        ((var, lo, hi),) = expr.limits
        if lo.has(index):
            return None
        # a product inside is peeled only where it holds for every value of ``var``: over a
        # reversed range Karr's sum runs over hi + 1 .. lo - 1, beyond hi
        inner = expr.function.has(sp.Product)
        if not hi.has(index):
            if inner and not (lo.is_Integer and hi.is_Integer):
                return None
            largest = max(hi, lo - 1) if inner else hi
            body = _shifted(expr.function, index, start, {**reach, var: largest})
            return None if body is None else expr.func(body, (var, lo, hi))
        if not sp.expand(hi - index).is_Integer:
            return None
        if not _peel_holds(lo, hi, index, start, reach):
            return None
        body = _shifted(expr.function, index, start, {**reach, var: hi - 1})
        last = _shifted(expr.function.subs(var, hi), index, start, reach)
        if body is None or last is None:
            return None
        rest = expr.func(body, (var, lo, hi - 1))
        return rest + last if isinstance(expr, sp.Sum) else rest * last
    if not expr.args:
        return expr
    args = [_shifted(arg, index, start, reach) for arg in expr.args]
    if any(arg is None for arg in args):
        return None
    return expr.func(*args)


def _split(factors: sp.Expr, var: sp.Symbol) -> tuple[sp.Expr, sp.Expr]:
    """``(free, bound)``: the factors of a product that do not contain ``var`` and those that
    do."""
    free: list[sp.Expr] = []
    bound: list[sp.Expr] = []
    for f in sp.Mul.make_args(factors):
        (bound if f.has(var) else free).append(f)
    return sp.Mul(*free), sp.Mul(*bound)


def _count(lo: sp.Expr, hi: sp.Expr, index: sp.Symbol | None) -> sp.Expr | None:
    """The number of terms from ``lo`` to ``hi`` where it cannot be negative, else None."""
    count = sp.expand(hi - lo + 1)
    if count.is_Integer:
        return sp.Max(count, 0)
    if index is not None and (rest := sp.expand(count - index)).is_Integer and rest >= 0:
        return count
    return None


def normal_form(expr: sp.Expr, index: sp.Symbol | None = None) -> sp.Expr:
    """``expr`` with its sums and products in one form, so that equal ones look alike.

    A sum is split over the terms of its body and a product over the factors of its body;
    the factors free of the summation variable move out (a sum's as factors), as do integer
    exponents of a product's factors, and a sum of a free term or a product of a free factor
    is written with the number of terms ``b - a + 1`` (``c (b - a + 1)``, ``c^(b - a + 1)``)
    where that number cannot be negative: an integer (an empty range counts none, as the
    paper reads it; Karr's convention would count ``b - a + 1 < 0``), or ``index`` plus a
    natural number, ``index`` being a column's ``i >= 0``.  Otherwise the sum or product of
    the free part stays (``sum_{n=k}^{20} 1`` is ``21 - k`` only for ``k <= 21``).  So
    ``normal_form(expr)`` always has the value of ``expr``; a sum multiplied out after a peel
    (:func:`shifted_down`) looks, after this, like the sum it came from.

    Examples
    --------
    >>> from mumodel.symbolic.symbols import i, k
    >>> x, c = sp.IndexedBase("x"), sp.Symbol("c")
    >>> normal_form(sp.Sum(c * x[k] + x[k] ** 2, (k, 0, i)))
    c*Sum(x[k], (k, 0, i)) + Sum(x[k]**2, (k, 0, i))
    >>> normal_form(sp.Product(c / x[k], (k, 1, i)), i)
    c**i/Product(x[k], (k, 1, i))
    >>> normal_form(sp.Sum(c, (k, i, 20)), i)  # 21 - i terms only for i <= 21
    c*Sum(1, (k, i, 20))
    """
    if not expr.args:
        return expr
    if not isinstance(expr, (sp.Sum, sp.Product)) or len(expr.limits) != 1:
        return expr.func(*(normal_form(arg, index) for arg in expr.args))
    ((var, lo, hi),) = expr.limits
    body = normal_form(expr.function, index)
    count = _count(lo, hi, index)
    if isinstance(expr, sp.Sum):
        total = sp.Integer(0)
        for term in sp.Add.make_args(body):
            free, bound = _split(term, var)
            if bound == 1 and count is not None:
                total += free * count
            else:
                total += free * sp.Sum(bound, (var, lo, hi))
        return total
    product = sp.Integer(1)
    for factor in sp.Mul.make_args(body):
        base, exponent = factor.as_base_exp()
        if not exponent.is_Integer:
            base, exponent = factor, sp.Integer(1)
        if base == 1:  # a factor 1, however many terms
            continue
        if not base.has(var) and count is not None:
            product *= base ** (exponent * count)
        else:
            product *= sp.Product(base, (var, lo, hi)) ** exponent
    return product


def opaque(expr: sp.Expr) -> tuple[sp.Expr, Callable[[sp.Expr], sp.Expr]]:
    """``expr`` with every outermost sum and product replaced by a symbol of its own (equal
    ones by the same), and the function that puts them back.

    A proof that treats the symbols as independent variables holds for the sums and
    products too (it is stricter than one that knew what they are).
    """
    ops = sorted(
        {a for a in sp.preorder_traversal(expr) if isinstance(a, (sp.Sum, sp.Product))}, key=str
    )
    outer = [a for a in ops if not any(a != b and b.has(a) for b in ops)]
    names = {a: sp.Dummy(f"S{j}") for j, a in enumerate(outer)}
    back = {v: k for k, v in names.items()}
    return expr.xreplace(names), lambda e: e.xreplace(back)
