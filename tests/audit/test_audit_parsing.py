"""The paper reader, the LaTeX normalisations and the safe converter of the audit."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest
import sympy as sp

from mumodel.symbolic.model.closed_form import closed_P
from mumodel.symbolic.model.homogeneous import eta_sym, vartheta_sym
from mumodel.symbolic.model.recursion import eta, vartheta
from mumodel.symbolic.parsing import normalize as nz
from mumodel.symbolic.parsing.safeparse import (
    FormulaError,
    SymbolTable,
    parse_expression,
    parse_relation,
)
from mumodel.symbolic.parsing.source import default_paper_path, read_paper, split_relations
from mumodel.symbolic.parsing.tables import homogeneous_table, indexed_table
from mumodel.symbolic.symbols import P0, P, alpha, alpha_s, d, g, i, k, m, mu, mu_s, mu_w, sigma

SHARED = Path(__file__).resolve().parents[2].parent / "shared" / "paper" / "mu-model.tex"


def test_vendored_paper_is_byte_identical_to_the_shared_source() -> None:
    if not SHARED.is_file():
        pytest.skip("../shared/paper/mu-model.tex is not present")
    assert default_paper_path().read_bytes() == SHARED.read_bytes()


def test_strict_mode_exists_in_the_installed_sympy() -> None:
    from sympy.parsing.latex import parse_latex

    assert "strict" in inspect.signature(parse_latex).parameters
    # the default parser silently drops what it cannot read; strict mode refuses
    assert parse_latex(r"x + y)") == sp.Symbol("x") + sp.Symbol("y")
    with pytest.raises(sp.parsing.latex.errors.LaTeXParsingError):
        parse_latex(r"x + y)", strict=True)


# -- paper ------------------------------------------------------------------------------------


def test_every_displayed_equation_is_found_with_its_definitions() -> None:
    p = read_paper()
    expected = {
        "janss",
        "eq1",
        "eq2",
        "eq3",
        "ph",
        "lambda",
        "ph1",
        "myjanss",
        "kj",
        "mui",
        "mu0",
        "mui1",
    }
    assert set(p.equations) == expected
    assert len(p.equations["eq2"].relations) == 2  # two rows of the array
    assert len(p.equations["eq2"].following) == 2  # vartheta, theta
    assert [r.split("=")[0].strip()[:2] for r in p.equations["eq3"].following] == ["T_", "\\e"]
    assert len(p.equations["lambda"].following) == 3  # eta, vartheta, zeta
    assert len(p.equations["janss"].relations) == 2  # split at \quad
    assert set(p.captions) == {f"fig{j}" for j in range(1, 8)}
    assert "80.32" in p.captions["fig6"]


def test_an_equation_set_in_an_align_is_read_row_by_row_and_numbered_as_latex_does(
    tmp_path: Path,
) -> None:
    """eq. (4) as a row of an ``align`` after an unnumbered row, eq. (9) in an ``eqnarray``
    (``&=&``) after a numbered one: each labelled row is its equation, without its ``&``,
    and the numbers are LaTeX's (one per row without ``\\nonumber``)."""
    from mumodel.numeric.paper import equation_numbers

    text = default_paper_path().read_text(encoding="utf-8")
    edits = [
        ("\\begin{equation}\n\\label{eq3} P_{i,i + 1} =",
         "\\begin{align}\nx &= 1 \\nonumber \\\\\n\\label{eq3} P_{i,i + 1} &="),
        ("\\,,\n\\end{equation}\nwhere \\[T_{i_{1}", "\\,,\n\\end{align}\nwhere \\[T_{i_{1}"),
        ("\\begin{equation}\n\\label{kj} k_{J} =",
         "\\begin{eqnarray}\ny &=& 2 \\\\\n\\label{kj} k_{J} &=&"),
        ("\\right).\n\\end{equation}", "\\right).\n\\end{eqnarray}"),
    ]  # fmt: skip
    for old, new in edits:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    (tmp_path / "aligned.tex").write_text(text, encoding="utf-8")
    printed, aligned = read_paper(), read_paper(tmp_path / "aligned.tex")
    assert set(aligned.equations) == set(printed.equations)
    for label in ("eq3", "kj"):
        got, want = aligned.equations[label], printed.equations[label]
        assert "&" not in got.relations[0]
        table = indexed_table() if label == "eq3" else homogeneous_table()
        assert parse_relation(got.relations[0], table, max_chars=5000) == parse_relation(
            want.relations[0], table, max_chars=5000
        )
        assert got.following == want.following
    numbers, before = equation_numbers(text), equation_numbers(default_paper_path().read_text())
    assert numbers["eq3"] == before["eq3"]  # the row before it is unnumbered
    assert numbers["kj"] == before["kj"] + 1  # y = 2 takes a number
    assert numbers["mui1"] == before["mui1"] + 1


def test_split_relations_drops_trailing_punctuation_and_splits_rows() -> None:
    assert split_relations(r"a = b \,\,.") == ["a = b"]
    assert split_relations(r"\begin{array}{l} x = 1 \\ y = 2 \,. \end{array}") == [
        "x = 1",
        "y = 2",
    ]
    assert split_relations(r"p = q\,,\quad \lambda = r") == ["p = q", r"\lambda = r"]


# -- normalisations, one by one ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("func", "source", "expected"),
    [
        (nz.expand_f_macro, r"\f{R}{2}", r"\frac { R } { 2 }"),
        (nz.tg_to_tan, r"tg\alpha", r"\tan \alpha"),
        (nz.tg_to_tan, r"stg", r"s t g"),  # inside a longer word: untouched
        (nz.strip_spacing, r"a\,b\;c\!d\quad e~f", "a b c d e f"),
        (nz.leading_zero, r"-.5x + 2.25 - .0", r"- 0.5 x + 2.25 - 0.0"),
        (nz.strip_limits, r"\sum\limits_{k}", r"\sum _ { k }"),
        (nz.brace_delimiters, r"\{ x \} {y}", "( x ) { y }"),
        (nz.strip_left_right, r"\left( x \right)", "( x )"),
        (nz.tilde_names, r"\tilde {h}", r"\htilde"),
        (nz.bare_function_arguments, r"\tan\alpha\mu", r"\tan ( \alpha ) \mu"),
        (nz.bare_function_arguments, r"\sin^{2}\alpha", r"\sin ^ { 2 } ( \alpha )"),
        (nz.bare_function_arguments, r"\ln {x}", r"\ln ( x )"),
        (nz.explicit_product_before_paren, r"\lambda(x)", r"\lambda \cdot ( x )"),
        (nz.explicit_product_before_paren, r"\exp(x)", r"\exp ( x )"),
    ],
)
def test_normalisation(func, source, expected) -> None:  # type: ignore[no-untyped-def]
    assert nz.detokenize(func(nz.tokenize(source))) == expected


def test_index_subscripts_keep_name_and_subscript() -> None:
    slots: dict[str, tuple[str, str]] = {}
    out = nz.index_subscripts(nz.tokenize(r"\mu_{i,i+1} \sigma_k \mu _{w}"), slots)
    assert len(out) == 3
    assert list(slots.values()) == [("mu", "i , i + 1"), ("sigma", "k"), ("mu", "w")]


def test_normalisations_listed_are_the_ones_applied() -> None:
    for name in nz.NORMALISATIONS:
        assert callable(getattr(nz, name))


def test_extra_braces_cdot_and_exp_are_accepted_unchanged() -> None:
    t = SymbolTable({"g": g, "x": sp.Symbol("x"), "lambda": sp.Symbol("lambda")})
    x, lam = sp.Symbol("x"), sp.Symbol("lambda")
    assert parse_expression(r"{\frac{{g}}{{x}}}", t) == g / x
    assert parse_expression(r"g \cdot x", t) == g * x
    assert parse_expression(r"\exp(-x/\lambda)", t) == sp.exp(-x / lam)
    assert parse_expression(r"e^{-x}", t) == sp.exp(-x)


# -- the converter against the derivation's symbols -------------------------------------------


def test_eq3_as_printed_parses_to_the_closed_form() -> None:
    eq = read_paper().equations["eq3"]
    rel = parse_relation(eq.relations[0], indexed_table(), max_chars=5000)
    assert rel.head == "P"
    assert rel.indices == (i, i + 1)
    for grains in (1, 2, 3):
        j = sp.Integer(grains - 1)
        diff = rel.rhs.subs(i, j).doit() - closed_P(i).subs(i, j).doit()
        assert sp.cancel(sp.together(diff)) == 0


def test_indexed_names_map_onto_indexed_symbols() -> None:
    t = indexed_table()
    expr = parse_expression(r"\mu_{i-1,i} P_{i - 1,i} + \sigma_k m_{k} + P_0", t)
    assert expr == mu[i - 1] * P[i - 1] + sigma[k] * m[k] + P0
    assert parse_expression(r"\eta_{k,k+1} \vartheta_{-1,0}", t) == eta[k] * vartheta[-1]
    with pytest.raises(FormulaError, match="two indices"):
        parse_expression(r"\mu_{i}", t)
    with pytest.raises(FormulaError, match="two indices"):
        parse_expression(r"\mu_{i,i+2}", t)


def test_homogeneous_names_and_tg() -> None:
    t = homogeneous_table()
    expr = parse_expression(r"\frac{1 + \mu tg\alpha}{tg\alpha - \mu} + \eta \vartheta", t)
    expected = (1 + mu_s * sp.tan(alpha_s)) / (sp.tan(alpha_s) - mu_s) + eta_sym * vartheta_sym
    assert sp.simplify(expr - expected) == 0
    assert parse_expression(r"\sigma", t) == mu_w  # homogeneous wall friction
    assert parse_expression(r"d", t) == d


def test_function_notation_on_the_left_side() -> None:
    rel = parse_relation(r"P(\tilde {h}) = \rho g", homogeneous_table())
    assert rel.head == "P"
    assert rel.argument.replace(" ", "") == r"\tilde{h}"


@pytest.mark.parametrize(
    "text",
    [
        r"\alpha_{i,i+1}",  # indexed name in a homogeneous table
        r"x",
        r"\frac{a}",
        r"a = b = c",
        r"m!",
    ],
)
def test_rejected_in_the_homogeneous_table(text: str) -> None:
    with pytest.raises(FormulaError):
        parse_relation(text, homogeneous_table())


def test_alpha_indexed_is_accepted_in_the_indexed_table() -> None:
    assert parse_expression(r"\tan\alpha_{i,i+1}", indexed_table()) == sp.tan(alpha[i])
