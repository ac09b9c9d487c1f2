"""Finite sums and products over a column: written out, and peeled for an induction."""

from __future__ import annotations

import pytest
import sympy as sp

from mumodel.symbolic.model.finite_sums import written_out
from mumodel.symbolic.symbols import i, k, n


@pytest.mark.parametrize("cls", [sp.Sum, sp.Product])
def test_sums_and_products_written_out_equal_sympys_doit(cls: type) -> None:
    """The terms written out for a given column size are what SymPy's ``doit`` gives, for
    ranges that hold terms or none and nested limits; a range running further backwards is
    empty, as the paper reads it (``doit`` follows Karr's convention there)."""
    x = sp.IndexedBase("x")
    empty = sp.Integer(0 if cls is sp.Sum else 1)
    for lo in range(-3, 4):
        for hi in range(-3, 4):
            expr = cls(x[k] + cls(x[n], (n, k, hi + 1)), (k, lo, hi))
            if hi < lo - 1:
                assert written_out(expr) == empty
                continue
            written, done = written_out(expr), expr.doit()
            assert not written.has(sp.Sum, sp.Product), (lo, hi)
            point = {x[j]: sp.Rational(j + 11, 3) for j in range(-6, 6)}  # distinct, nonzero
            assert written.xreplace(point) == done.xreplace(point), (lo, hi, written, done)
    # an inner sum or product that binds the outer index again
    expr = cls(k * cls(x[k], (k, 0, k)), (k, 1, 2))
    point = {x[j]: sp.Rational(j + 11, 3) for j in range(3)}
    assert written_out(expr).xreplace(point) == expr.doit().xreplace(point)


@pytest.mark.parametrize("cls", [sp.Sum, sp.Product])
def test_a_fixed_number_of_terms_between_symbolic_limits_is_written_out(cls: type) -> None:
    """Limits ``i + a .. i + b`` hold ``b - a + 1`` terms (none when fewer): written out they
    agree with ``doit`` for every column size ``i``."""
    x = sp.IndexedBase("x")
    for a in range(-2, 3):
        for b in range(-3, 3):
            expr = cls(x[k], (k, i + a, i + b))
            if b < a - 1:
                assert written_out(expr) == (0 if cls is sp.Sum else 1)
                continue
            written = written_out(expr)
            assert not written.has(sp.Sum, sp.Product), (a, b)
            for size in range(4):
                point = {x[j]: sp.Rational(j + 11, 3) for j in range(-6, 8)}
                done = expr.subs(i, size).doit().xreplace(point)
                assert written.subs(i, size).xreplace(point) == done, (a, b, size)
    # a number of terms that depends on i is left to doit
    assert written_out(cls(x[k], (k, 0, i))) == cls(x[k], (k, 0, i))


def _values_agree(a: sp.Expr, b: sp.Expr, sizes: range) -> bool:
    """Whether ``a`` and ``b`` agree at a rational point for every size, their terms written
    out (empty ranges as the paper reads them)."""
    x, y = sp.IndexedBase("x"), sp.IndexedBase("y")
    point = {x[j]: sp.Rational(j + 11, 3) for j in range(-4, 12)}
    point.update({y[j]: sp.Rational(2 * j - 7, 5) for j in range(-4, 12)})
    for size in sizes:
        left = written_out(a.subs(i, size)).xreplace(point)
        right = written_out(b.subs(i, size)).xreplace(point)
        if sp.nsimplify(left - right) != 0:
            return False
    return True


def _column_expressions() -> list[tuple[sp.Expr, int]]:
    """Sums and products over a column as the closed form has them, and nastier ones, each
    with the first ``i`` from which its ranges are not empty (where it can be peeled)."""
    x, y, c = sp.IndexedBase("x"), sp.IndexedBase("y"), sp.Symbol("c")
    return [
        (sp.Sum(x[k] * sp.Product(y[n], (n, k + 1, i)), (k, 0, i)), 1),
        (sp.Sum(c * x[k] / y[i] + x[k] ** 2, (k, 1, i + 1)), 1),
        (sp.Product(c * x[n] / y[n - 1], (n, 0, i)) * sp.Sum(x[k], (k, 2, i - 1)), 3),
        (sp.Sum(sp.Sum(x[n], (n, k, i)) * y[k], (k, 0, i)), 1),
    ]


@pytest.mark.parametrize(("expr", "start"), _column_expressions())
def test_a_peeled_column_has_the_value_of_the_column(expr: sp.Expr, start: int) -> None:
    from mumodel.symbolic.model.finite_sums import shifted_down

    assert start == 1 or shifted_down(expr, i, start - 1) is None  # empty ranges: not peeled
    peeled = shifted_down(expr, i, start)
    assert peeled is not None
    assert peeled != expr
    assert _values_agree(peeled, expr, range(start, 8))


@pytest.mark.parametrize(("expr", "start"), _column_expressions())
def test_the_normal_form_has_the_value_of_the_expression(expr: sp.Expr, start: int) -> None:
    from mumodel.symbolic.model.finite_sums import normal_form, shifted_down

    assert _values_agree(normal_form(expr, i), expr, range(0, 6))
    peeled = shifted_down(expr, i, start)
    assert peeled is not None
    assert _values_agree(normal_form(sp.expand(peeled), i), expr, range(start, 8))


def test_the_normal_form_counts_terms_only_where_the_count_cannot_be_negative() -> None:
    """sum_{n=k}^{20} 1 is 21 - k for k <= 21 but 0 beyond, as the paper reads limits; taken as
    21 - k (Karr's count), a formula differing from P from 24 grains on was proven."""
    from mumodel.symbolic.model.finite_sums import normal_form

    x = sp.IndexedBase("x")
    expr = sp.Sum(x[k] * (sp.Sum(1, (n, k, 20)) + k - 21), (k, 0, i))
    assert _values_agree(normal_form(expr, i), expr, range(0, 30))
    assert written_out(expr.subs(i, 23)) != 0  # k = 22, 23 count no terms: -x_22 - 2 x_23
    assert normal_form(sp.Sum(1, (k, 0, i)), i) == i + 1


def test_a_peeled_sum_matches_the_shorter_column_after_the_normal_form() -> None:
    """What an induction step needs: Sum_{k<=i} x_k T_{k+1,i} peeled is the sum of the column
    one shorter times y_i, plus the new term."""
    from mumodel.symbolic.model.finite_sums import normal_form, opaque, shifted_down

    x, y = sp.IndexedBase("x"), sp.IndexedBase("y")
    expr = sp.Sum(x[k] * sp.Product(y[n], (n, k + 1, i)), (k, 0, i))
    step = normal_form(sp.expand(shifted_down(expr, i) - (y[i] * expr.subs(i, i - 1) + x[i])))
    assert opaque(step)[0] == 0


def test_limits_an_induction_cannot_peel_are_refused() -> None:
    from mumodel.symbolic.model.finite_sums import shifted_down

    x = sp.IndexedBase("x")
    assert shifted_down(sp.Sum(x[k], (k, 0, 2 * i)), i) is None
    assert shifted_down(sp.Sum(x[k], (k, i, 2 * i)), i) is None
    assert shifted_down(sp.Sum(x[k], (k, 0, 3)), i) == sp.Sum(x[k], (k, 0, 3)).doit()


def test_a_product_is_peeled_only_where_its_range_is_not_empty() -> None:
    """Over an empty range Karr's product is the reciprocal of the factor a peel multiplies
    back: 0 * (1/0) where that factor vanishes.  prod_{k=2}^{i} sum_{j=1}^{k-1} y_j is 1 for
    one or two grains, and its peel gave NaN for two; it is peeled from i = 2 on only."""
    from mumodel.symbolic.model.finite_sums import shifted_down

    y = sp.IndexedBase("y")
    j = sp.Symbol("j", integer=True)
    expr = sp.Product(sp.Sum(y[j], (j, 1, k - 1)), (k, 2, i))
    assert shifted_down(expr, i) is None
    peeled = shifted_down(expr, i, start=2)
    assert peeled is not None
    assert _values_agree(peeled, expr, range(2, 6))


def test_a_product_inside_a_sum_that_may_run_backwards_is_not_peeled() -> None:
    """sum_{k=12}^{i} y_k prod_{n=k}^{i} (n - 7): for i < 11 Karr's sum runs over k = i + 1
    .. 11, beyond i, where the inner products are empty and their peel undefined; the peel
    was taken and gave 0 at i = 7 instead of -y_8 - y_9 - y_10/2 - y_11/6."""
    from mumodel.symbolic.model.finite_sums import shifted_down

    y = sp.IndexedBase("y")
    expr = sp.Sum(sp.Product(n - 7, (n, k, i)) * y[k], (k, 12, i))
    assert shifted_down(expr, i) is None
