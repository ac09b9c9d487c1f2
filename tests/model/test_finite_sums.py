"""Finite sums and products over a column: written out, and peeled for an induction."""

from __future__ import annotations

import pytest
import sympy as sp

from mumodel.symbolic.model.finite_sums import written_out
from mumodel.symbolic.symbols import i, k, n


@pytest.mark.parametrize("cls", [sp.Sum, sp.Product])
def test_sums_and_products_written_out_equal_sympys_doit(cls: type) -> None:
    """The terms written out for a given column size are what SymPy's ``doit`` gives, for
    every order of the limits (Karr's convention for reversed ranges) and nested limits."""
    x = sp.IndexedBase("x")
    for lo in range(-3, 4):
        for hi in range(-3, 4):
            expr = cls(x[k] + cls(x[n], (n, k, hi + 1)), (k, lo, hi))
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
    """Limits ``i + a .. i + b`` hold ``b - a + 1`` terms (Karr's convention when fewer than
    none): written out they agree with ``doit`` for every column size ``i``."""
    x = sp.IndexedBase("x")
    for a in range(-2, 3):
        for b in range(-3, 3):
            expr = cls(x[k], (k, i + a, i + b))
            written = written_out(expr)
            assert not written.has(sp.Sum, sp.Product), (a, b)
            for size in range(4):
                point = {x[j]: sp.Rational(j + 11, 3) for j in range(-6, 8)}
                done = expr.subs(i, size).doit().xreplace(point)
                assert written.subs(i, size).xreplace(point) == done, (a, b, size)
    # a number of terms that depends on i is left to doit
    assert written_out(cls(x[k], (k, 0, i))) == cls(x[k], (k, 0, i))
