"""Golden tests of the paper-notation LaTeX printer: small inputs, exact outputs."""

from __future__ import annotations

import pytest
import sympy as sp

from mumodel.symbolic.latex.config import LatexConfig
from mumodel.symbolic.latex.nodes import OrderedProduct, OrderedSum, plain
from mumodel.symbolic.latex.printer import add_terms, paper_latex
from mumodel.symbolic.model.recursion import eta, theta, vartheta
from mumodel.symbolic.symbols import P0, N, P, alpha, g, i, k, m, mu, mu_w, sigma

x, y = sp.symbols("x y", positive=True)
T = sp.Function("T")

GOLDEN = [
    # contact quantities carry the pair index of the paper, grain quantities one index
    (P[i], "P_{i,i + 1}"),
    (P[i - 1], "P_{i - 1,i}"),
    (P[-1], "P_{-1,0}"),
    (vartheta[i], r"\vartheta_{i,i + 1}"),
    (eta[k], r"\eta_{k,k + 1}"),
    (sigma[i] * N[i], r"\sigma_{i} N_{i}"),
    (P0, "P_{0}"),
    (mu_w, r"\mu_{w}"),
    # functions: \sin\alpha, \ln, no brackets around a single symbol
    (sp.sin(alpha[i]), r"\sin {\alpha_{i,i + 1}}"),
    (sp.log(x), r"\ln {x}"),
    (sp.tan(x) ** 2, r"\tan^{2} {x}"),
    # a symbol never follows a function (mu cos alpha, not cos alpha mu)
    (mu[i] * sp.cos(alpha[i]), r"\mu_{i,i + 1} \cos {\alpha_{i,i + 1}}"),
    # a sum starts with a positive term
    (sp.sin(x) - y * sp.cos(x), r"\sin {x} - y \cos {x}"),
    (-x + 1, "1 - x"),
    # physicist's order of factors: m g, not g m
    (g * m[i], "m_{i} g"),
    # fractions: a lone sum in numerator or denominator gets no brackets
    ((x + 1) / (x - 1), r"\frac{x + 1}{x - 1}"),
    (1 / (2 * mu_w * x), r"\frac{1}{2 \mu_{w} x}"),
    # sums and products are pulled out of a fraction
    (g / x * sp.Sum(m[k], (k, 0, i)), r"\frac{g}{x} \sum_{k=0}^{i} m_{k}"),
    # exponents use a slash
    (sp.exp(-x / y), "e^{- x/y}"),
    (x ** (i + 1), "x^{i + 1}"),
    # the paper's product T as a subscripted function
    (T(k + 1, i), "T_{k + 1,i}"),
    # display nodes keep the written order
    (OrderedSum(theta[i], sigma[i] * vartheta[i]),
     r"\theta_{i,i + 1} + \sigma_{i} \vartheta_{i,i + 1}"),
    (OrderedProduct(vartheta[i], P[i]), r"\vartheta_{i,i + 1} P_{i,i + 1}"),
    (OrderedSum(x, -y), "x - y"),
    # derivative at a point, order symbol
    (sp.Subs(sp.Derivative(sp.Function("P")(x), x), x, 0),
     r"\left.\frac{\mathrm{d}P}{\mathrm{d}x}\right|_{x=0}"),
    (1 - x + sp.O(x**2), r"1 - x + O\left(x^{2}\right)"),
    (sp.Limit(sp.Function("P")(y), x, sp.oo), r"\lim_{x \to \infty} P\left(y\right)"),
]  # fmt: skip


@pytest.mark.parametrize(("expr", "expected"), GOLDEN, ids=[g[1] for g in GOLDEN])
def test_golden(expr: sp.Basic, expected: str) -> None:
    assert paper_latex(expr) == expected


@pytest.mark.parametrize(
    ("mul", "expected"), [("juxtaposition", r"m_{i} g"), ("cdot", r"m_{i} \cdot g")]
)
def test_multiplication_symbol(mul: str, expected: str) -> None:
    assert paper_latex(g * m[i], LatexConfig(mul_symbol=mul)) == expected  # type: ignore[arg-type]


def test_numbers_next_to_each_other_get_a_dot() -> None:
    assert paper_latex(OrderedProduct(2, 3)) == r"2 \cdot 3"


def test_add_terms_follow_printing_order() -> None:
    expr = OrderedSum(N[i], -P[i - 1] * vartheta[i - 1], -P[i] * vartheta[i])
    assert add_terms(expr) == [
        ("+", "N_{i}"),
        ("-", r"P_{i - 1,i} \vartheta_{i - 1,i}"),
        ("-", r"P_{i,i + 1} \vartheta_{i,i + 1}"),
    ]
    # a bracketed sum as a term keeps its brackets
    assert add_terms(OrderedSum(x, OrderedSum(x, y))) == [("+", "x"), ("+", r"\left(x + y\right)")]


def test_display_nodes_mean_the_plain_expression() -> None:
    assert plain(OrderedSum(x, -y)) == x - y
    assert plain(OrderedProduct(x, OrderedSum(x, 1))) == x * (x + 1)
    assert plain(sp.sin(OrderedSum(x, y))) == sp.sin(x + y)


def test_invalid_config_is_rejected() -> None:
    with pytest.raises(ValueError, match="mul_symbol"):
        LatexConfig(mul_symbol="times")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="font_size_pt"):
        LatexConfig(font_size_pt=9)
