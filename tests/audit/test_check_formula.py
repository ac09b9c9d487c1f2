"""``check-formula``: equal and different formulas, methods, the command line."""

from __future__ import annotations

import json
import math
import random
import re

import pytest
import sympy as sp

from mumodel.numeric.cli import main
from mumodel.numeric.cli.check_formula import NAMES
from mumodel.symbolic.formula import TARGETS, FormulaError, _point, check_formula
from mumodel.symbolic.symbols import alpha, alpha_s, mu, mu_s, mu_w

EQ3 = (
    r"P_{i,i + 1} = {\frac{{g}}{{\vartheta_{i,i + 1}}}}{\sum\limits_{k = 0}^{i} {{\frac{{m_{k} "
    r"T_{k+1,i}}} {{\eta _{k,k + 1} + \sigma_{k}}}}}}  + P_{0} T_{0,i} {\frac{{\vartheta_{- 1,0}}}"
    r" {{\vartheta_{i,i + 1} }}}"
)
KJ = (
    r"k_{J} = {\frac{{\vartheta \cdot \zeta}}{{2}}} \cdot (\eta / \mu _{w} + 1) \cdot \ln \left( "
    r"{{\frac{{\eta / \mu _{w} + 1}}{{\eta / \mu _{w} - 1}}}} \right)"
)


def test_names_of_the_cli_are_the_targets() -> None:
    assert tuple(TARGETS) == NAMES


@pytest.mark.parametrize(
    ("latex", "name"),
    [
        (r"\frac{m g}{2 \mu_w \vartheta}", "saturation"),
        (r"\frac{m g}{2\sigma(\sin\alpha - \mu\cos\alpha)}", "saturation"),
        (r"\frac{\eta-\mu_w}{\eta+\mu_w}", "decay"),
        (r"\frac{\theta}{\vartheta}", "eta"),
        (r"\frac{1+\mu tg\alpha}{tg\alpha-\mu}", "eta"),
        (r"η = (1 + μ \tan α)/(\tan α - μ)", "eta"),
        (r"\sin\alpha - \mu\cos\alpha", "vartheta"),
        (r"\eta\vartheta", "theta"),
        (r"\tan\alpha + \frac{1}{\cos\alpha}", "zeta"),
        (r"\tan\alpha + \sec\alpha", "zeta"),  # sec, csc and cot as 1/cos, 1/sin, 1/tan
        (r"\frac{\cot\alpha + \mu}{1 - \mu\cot\alpha}", "eta"),
        (r"\frac{m g \csc\alpha}{2 \mu_w (1 - \mu\cot\alpha)}", "saturation"),
        (r"\frac{m g}{2 \mu_w \left\{\sin\alpha - \mu\cos\alpha\right\}}", "saturation"),
        (r"\frac{h}{\vartheta(\mu_w + \eta)}", "htilde"),
        (r"\frac{d}{\vartheta(\eta+\mu_w)\zeta\ln\frac{\eta+\mu_w}{\eta-\mu_w}}", "lambda"),
        (r"\frac{d}{\zeta\ln\frac{\eta+\mu_w}{\eta-\mu_w}}", "lambda_depth"),
        (KJ, "kJ"),
        (r"\frac{d}{2\mu_w\lambda}", "kJ"),
        (r"\frac{\zeta}{2\mu_w}\ln\frac{\eta+\mu_w}{\eta-\mu_w}", "kJ_depth"),
        (
            r"P_{i,i+1} = \frac{m_i g + P_{i-1,i}(\theta_{i-1,i} - \sigma_i\vartheta_{i-1,i})}"
            r"{\theta_{i,i+1}+\sigma_i\vartheta_{i,i+1}}",
            "recursion",
        ),
        (EQ3, "P"),
    ],
)
def test_equal(latex: str, name: str) -> None:
    v = check_formula(latex, name)
    assert v.equal, (name, v.method, v.detail)
    assert v.name == name
    assert v.model
    assert v.formula


@pytest.mark.parametrize(
    ("latex", "name"),
    [
        (r"\frac{m g}{\mu_w \vartheta}", "saturation"),
        (r"\rho g \lambda", "saturation"),  # eq. (ph)'s saturation: only to leading order
        (r"h \vartheta (\mu_w + \eta)", "htilde"),  # the printed effective height
        (KJ, "kJ_depth"),
        (
            r"\frac{m_i g + P_{i-1,i}(\theta_{i-1,i} + \sigma_i\vartheta_{i-1,i})}"
            r"{\theta_{i,i+1}+\sigma_i\vartheta_{i,i+1}}",
            "recursion",
        ),
        (r"\frac{g}{\vartheta_{i,i+1}}\sum_{k=0}^{i}\frac{m_k}{\eta_{k,k+1}+\sigma_k}", "P"),
    ],
)
def test_different_with_a_point(latex: str, name: str) -> None:
    v = check_formula(latex, name)
    assert not v.equal
    assert v.detail.startswith("at ")
    assert "the formula gives" in v.detail
    assert "random points" in v.method


def test_method_says_which() -> None:
    v = check_formula(r"\frac{m g}{2 \mu_w \vartheta}", "saturation")
    assert v.method == "identity (rational function)"
    assert v.detail == "formula - model = 0 over a common denominator"
    p = check_formula(EQ3, "P")
    assert (
        p.method == "identity for every column size where the formula is defined (induction on i)"
    )
    assert "columns of 1, 2, 3, 4, 5," in p.detail


def test_p_agreeing_only_on_short_columns_is_caught() -> None:
    """A term that vanishes for 1 to 5 grains must not pass: longer columns are tested too."""
    v = check_formula(EQ3 + " + i (i-1) (i-2) (i-3) (i-4)", "P")
    assert not v.equal


VANISHING = "".join(f" (i - {j})" for j in range(1, 16))
"""A factor that vanishes for every column of 2 to 16 grains, so at every size tested."""


def test_p_agreeing_on_every_tested_size_is_not_called_proven() -> None:
    """A term that vanishes on all the sizes the points test passes them, but the induction
    does not close on it: the answer says that equality for other sizes is not proven."""
    v = check_formula(EQ3 + " + i" + VANISHING, "P")
    assert v.equal
    assert not v.proven
    assert "random points" in v.method
    assert "columns of 1, 2, 3, 4, 5," in v.method
    assert "not proven: no proof by induction on i was found" in v.method
    assert check_formula(EQ3, "P").proven


def test_the_command_line_heads_an_unproven_equality_as_such(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The headline said 'equal: the formula equals the model's P' for a formula differing
    from 18 grains on; only the method line said that other sizes are not proven."""
    assert main(["check-formula", EQ3 + " + \\sum_{l=17}^{i} m_l", "--against", "P"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("equal, not proven: the formula agrees with the model's P where tested")
    assert main(["check-formula", EQ3, "--against", "P", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["proven"] is True


@pytest.mark.parametrize(
    ("latex", "needle"),
    [
        (r"\sin\alpha \{\cot(\alpha, 3) + \mu\}", r"\cot takes one argument"),
        (r"\cos\left(\alpha, 2\right) + \mu\sin\alpha", r"\cos takes one argument"),
        (r"\frac{\tan\alpha-\mu}{\sec_{\mu}\alpha}", r"\sec takes no subscript"),
        (r"\cos\alpha + \mu\sin\alpha \exp_{2}(0)", r"\exp takes no subscript"),
        # what normalisation removes or rewrites stood between the function and its argument
        (r"\sin\alpha \{\cot\,(\alpha, 3) + \mu\}", r"\cot takes one argument"),
        (r"\sin\alpha \{\cot\{\alpha, 3\} + \mu\}", r"\cot takes one argument"),
        (r"\sin\alpha \{\cot{\alpha, 3} + \mu\}", r"\cot takes one argument"),
        (r"\sin\alpha (tg(\alpha, 3)^{-1} + \mu)", r"\tan takes one argument"),
        (r"\sin\alpha(\cot^{1}_{3}\alpha + \mu)", r"\cot takes no subscript"),
        (r"\sin\alpha(\cot\limits_{3}\alpha + \mu)", r"\cot takes no subscript"),
        (r"\cos\alpha + \mu\sin\alpha \exp\,_{2}(0)", r"\exp takes no subscript"),
    ],
)
def test_a_function_given_a_second_argument_or_a_subscript_is_refused(
    latex: str, needle: str
) -> None:
    """SymPy's parser kept the first argument and dropped the rest without a word, and the
    formula was then found equal to theta (or vartheta)."""
    with pytest.raises(FormulaError, match=re.escape(needle)):
        check_formula(latex, "theta")


EQ3_WRITTEN_OTHERWISE = [
    # plus a product that is 1 on every column but empty on the first two: base cases for 1
    # to 3 grains, the step from i = 3 on
    r"\frac{g}{\vartheta_{i,i+1}} \sum_{k=0}^{i} \frac{m_k T_{k+1,i}}{\eta_{k,k+1}+\sigma_k}"
    r" + P_0 T_{0,i} \frac{\vartheta_{-1,0}}{\vartheta_{i,i+1}}"
    r" + \prod_{n=3}^{i} (1 + m_n - m_n) - 1",
    # with an empty sum added (written out at i and at i - 1 alike)
    r"\frac{g}{\vartheta_{i,i+1}} \sum_{k=0}^{i} \frac{m_k T_{k+1,i}}{\eta_{k,k+1}+\sigma_k}"
    r" + P_0 T_{0,i} \frac{\vartheta_{-1,0}}{\vartheta_{i,i+1}} + \sum_{k=i+1}^{i} m_k",
    # the sum over k = 1 .. i + 1
    r"\frac{g}{\vartheta_{i,i+1}} \sum_{k=1}^{i+1} "
    r"\frac{m_{k-1} T_{k,i}}{\eta_{k-1,k}+\sigma_{k-1}}"
    r" + P_0 T_{0,i} \frac{\vartheta_{-1,0}}{\vartheta_{i,i+1}}",
    # the products written out, vartheta in primitive symbols, one fraction
    r"\frac{g \sum_{k=0}^{i} \frac{m_k}{\eta_{k,k+1}+\sigma_k} \prod_{n=k+1}^{i} "
    r"\frac{\eta_{n-1,n}-\sigma_n}{\eta_{n,n+1}+\sigma_n} + P_0 \vartheta_{-1,0} \prod_{n=0}^{i}"
    r"\frac{\eta_{n-1,n}-\sigma_n}{\eta_{n,n+1}+\sigma_n}}"
    r"{\sin\alpha_{i,i+1} - \mu_{i,i+1}\cos\alpha_{i,i+1}}",
    # the top contact's term split off the product
    r"\frac{g}{\vartheta_{i,i+1}} \sum_{k=0}^{i} \frac{m_k T_{k+1,i}}{\eta_{k,k+1}+\sigma_k}"
    r" + P_0 \frac{\eta_{-1,0}-\sigma_0}{\eta_{0,1}+\sigma_0} T_{1,i}"
    r" \frac{\vartheta_{-1,0}}{\vartheta_{i,i+1}}",
    # the indices named j and l
    r"\frac{g}{\vartheta_{i,i+1}} \sum_{j=0}^{i} \frac{m_j}{\eta_{j,j+1}+\sigma_j}"
    r" \prod_{l=j+1}^{i} \frac{\eta_{l-1,l}-\sigma_l}{\eta_{l,l+1}+\sigma_l}"
    r" + P_0 T_{0,i} \frac{\vartheta_{-1,0}}{\vartheta_{i,i+1}}",
]


@pytest.mark.parametrize("latex", EQ3_WRITTEN_OTHERWISE)
def test_the_closed_form_written_otherwise_is_proven_for_every_column(latex: str) -> None:
    """The induction alone (check_formula runs it after its points agree: the whole path is
    test_method_says_which)."""
    from mumodel.symbolic.formula import _induction

    assert _induction(_parsed_p(latex)) is not None


def test_a_sum_over_an_index_of_another_name_is_refused_naming_those_allowed() -> None:
    with pytest.raises(FormulaError, match=r"unknown symbol q \(allowed: .*i_2, j, k, l, n,"):
        check_formula(r"\sum_{q=0}^{i} m_q", "P")


def _parsed_p(latex: str) -> sp.Expr:
    from mumodel.symbolic.formula import _contact_definitions, _table
    from mumodel.symbolic.parsing.safeparse import parse_relation

    return _contact_definitions(parse_relation(latex, _table("P")).rhs)


def _at_size(expr: sp.Expr, size: int, seed: int) -> sp.Expr:
    """``expr`` for a column of ``size + 1`` grains at a seeded random rational point."""
    from mumodel.symbolic.formula import _contact_definitions, _substitute, _written_out

    rng = random.Random(seed)
    written = _contact_definitions(_written_out(expr, sp.Integer(size)))
    values, angles = _point(written.atoms(sp.Indexed) | written.free_symbols, rng)
    return sp.nsimplify(_substitute(written, values, angles))


def test_the_induction_does_not_prove_a_formula_that_differs_for_longer_columns() -> None:
    from mumodel.symbolic.derivation import result
    from mumodel.symbolic.formula import _contact_definitions, _induction

    cand = _parsed_p(EQ3 + " + i" + VANISHING)
    assert _induction(cand) is None
    # it does differ, for 17 grains (i = 16), evaluated directly
    model = _contact_definitions(result("P"))
    assert _at_size(cand - model, 16, seed=3) != 0


def test_a_formula_the_induction_proves_agrees_on_a_long_column() -> None:
    """Evaluated directly for 20 grains at a rational point (not a size the verdict tests)."""
    from mumodel.symbolic.derivation import result
    from mumodel.symbolic.formula import _contact_definitions, _induction

    cand = _parsed_p(EQ3_WRITTEN_OTHERWISE[2])
    assert _induction(cand) is not None
    model = _contact_definitions(result("P"))
    assert _at_size(cand - model, 19, seed=4) == 0


def test_a_counterexample_is_a_real_difference() -> None:
    # the saturation without its factor 2 is twice the model's value at the reported point
    v = check_formula(r"\frac{m g}{\mu_w \vartheta}", "saturation")
    left = v.detail.split("the formula gives ")[1]
    got, model = left.split(", the model ")
    assert math.isclose(float(got), 2 * float(model), rel_tol=1e-12)


def test_random_points_lie_in_the_admissible_domain() -> None:
    rng = random.Random(5)
    for _ in range(200):
        values, angles = _point({mu_s, mu_w, alpha_s, mu[0], alpha[0]}, rng)
        a = 2 * math.atan(float(angles[alpha_s].t))
        assert 0 < a < math.pi / 2
        assert 0 < float(values[mu_s]) < math.tan(a)
        eta = (1 + float(values[mu_s]) * math.tan(a)) / (math.tan(a) - float(values[mu_s]))
        assert 0 < float(values[mu_w]) < eta
        a0 = 2 * math.atan(float(angles[alpha[0]].t))
        assert 0 < float(values[mu[0]]) < math.tan(a0)
        assert all(isinstance(v, sp.Rational) for v in values.values())


def test_cli_exit_codes(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check-formula", r"\frac{m g}{2\mu_w\vartheta}", "--against", "saturation"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("equal: the formula equals the model's saturation")
    assert main(["check-formula", r"h\vartheta(\mu_w+\eta)", "--against", "htilde"]) == 1
    out = capsys.readouterr().out
    assert out.startswith("different:")
    assert "where: at " in out
    assert main(["check-formula", r"\frac{m}{x}", "--against", "saturation"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("mumodel: error: unknown symbol x")
    assert err.count("\n") == 1


def test_cli_json(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    assert main(["check-formula", r"\eta\vartheta", "--against", "theta", "--format", "json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["equal"] is True
    assert payload["against"] == "theta"


def test_unknown_target() -> None:
    # the library names its parameter; the command line's choices name the option
    with pytest.raises(FormulaError, match=r"^against must be one of"):
        check_formula("m", "nonsense")
    with pytest.raises(SystemExit) as exc:
        main(["check-formula", "m", "--against", "nonsense"])
    assert exc.value.code == 2


@pytest.mark.parametrize(
    "latex",
    [
        r"\frac{m^2-1-(m-1)(m+1)}{(m+1)^2-m^2-2m-1}",
        r"\frac{\sin^2\alpha+\cos^2\alpha-1}{1-\sin^2\alpha-\cos^2\alpha}",
    ],
)
def test_a_formula_that_is_0_over_0_is_never_equal(latex: str) -> None:
    """Numerator and denominator vanish identically: undefined, so no identity and no value."""
    with pytest.raises(FormulaError, match="not finite"):
        check_formula(latex, "saturation")


@pytest.mark.parametrize("power", [45, 100])
def test_a_formula_off_by_a_tiny_constant_is_different_not_undecided(power: int) -> None:
    # to 50 digits the difference looks like zero, and the exact simplification of the
    # logarithms at a rational point took minutes: closer evaluations tell it apart
    formula = r"\frac{\zeta}{2\mu_w}(\ln(\eta+\mu_w) - \ln(\eta-\mu_w)) + 10^{-" + f"{power}}}"
    v = check_formula(formula, "kJ_depth")
    assert not v.equal
    assert f"formula minus model: 1e-{power}" in v.detail


def test_a_sum_up_to_a_symbol_is_refused_against_a_target_other_than_p() -> None:
    # it was "the formula could not be evaluated (TypeError)"
    latex = r"P_{i-1,i} \frac{\theta_{i-1,i}}{\theta_{i,i+1}} + \sum_{k=0}^{i} m_k"
    with pytest.raises(FormulaError, match=r"up to a symbol are compared only against P"):
        check_formula(latex, "recursion")


CAPTURING = (
    EQ3.split("=", 1)[1]
    + r" + T_{0,i} \frac{\vartheta_{-1,0}}{\vartheta_{i,i+1}} \sum_{k=0}^{i} 2 \sum_{i=0}^{k} (k-i)"
)
"""Eq. (4) plus a term that is 0 for one grain and not for two: its inner sum binds i."""


def test_a_sum_that_binds_i_is_not_proven_by_the_induction() -> None:
    """Peeling put k = i into the inner sum over i, which captured it (sum_{i=0}^{i} (i - i)
    = 0): the step closed on an expression that is not the formula, and a formula that
    differs from 17 grains on was called an identity for every column size."""
    from mumodel.symbolic.formula import _induction

    assert _induction(_parsed_p(CAPTURING)) is None
    v = check_formula(CAPTURING, "P")  # it differs for two grains, where the points see it
    assert not v.equal


def test_the_peeling_is_checked_against_the_formula_itself() -> None:
    """Before the step is proven, the peeled formula is evaluated against the formula for
    short columns: a peel that lost its last term (as the capture did) is caught there."""
    from mumodel.symbolic.formula import _peeled_agrees
    from mumodel.symbolic.model.finite_sums import shifted_down
    from mumodel.symbolic.symbols import i

    cand = _parsed_p(EQ3)
    peeled = shifted_down(cand, i)
    assert peeled is not None
    assert _peeled_agrees(peeled, cand, 1)
    assert not _peeled_agrees(cand.subs(i, i - 1), cand, 1)  # the shorter column, no last term


EXTRA = r"\sum_{k=0}^{i} 2 \sum_{n=k}^{k} 2 \sum_{k=0}^{0} \frac{g}{4} n (n-1) (n-2) (n-3) (n-4)"
REBINDING = EQ3.split("=", 1)[1] + " + " + EXTRA
"""Eq. (4) plus g sum_k k (k-1)...(k-4): 0 up to 5 grains, 5! g for 6 (with factors up to
k - 10 it passed every size the points test and was called proven). The sum over k inside
the sum over n (whose limits hold the outer k) captured n = k when it was written out with
k symbolic, so the induction closed on another formula."""


def test_a_sum_that_rebinds_an_outer_index_is_not_proven_by_the_induction() -> None:
    from mumodel.symbolic.formula import _induction
    from mumodel.symbolic.model.finite_sums import fresh_bound, written_out
    from mumodel.symbolic.symbols import g, i

    assert _induction(fresh_bound(_parsed_p(REBINDING))) is None
    # it does differ, for 6 grains: the extra term written out is 5! g (SymPy's doit too)
    extra = fresh_bound(_parsed_p(EXTRA))
    assert written_out(extra.subs(i, 5)) == 120 * g
    assert written_out(extra.subs(i, 4)) == 0


def test_nested_sums_sympy_merges_are_written_out_not_left_to_doit() -> None:
    """SymPy makes sum_k sum_{n=k}^{k} one sum of two limits; its doit got the product
    T_{n+1,i} inside (its variable in its own lower limit) wrong, and the formula, equal to
    the model, was called different."""
    latex = (
        r"\frac{g}{\vartheta_{i,i+1}} \sum_{k=0}^{i} \sum_{n=k}^{k} "
        r"\frac{m_n T_{n+1,i}}{\eta_{n,n+1}+\sigma_n} + P_0 T_{0,i} \frac{\vartheta_{-1,0}}"
        r"{\vartheta_{i,i+1}}"
    )
    assert check_formula(latex, "P").equal


def test_a_formula_with_i_outside_its_indices_is_not_proven() -> None:
    """(i^2 - 10 i + 25)/(i - 5)^2 times eq. (4) is eq. (4) except for 6 grains, where it is
    0/0: the identities hold wherever the denominators do not vanish, which here is not every
    column size (found by a third adversarial review)."""
    from mumodel.symbolic.formula import _induction

    latex = r"\frac{i^2-10i+25}{(i-5)^2} \left(" + EQ3.split("=", 1)[1] + r"\right)"
    assert _induction(_parsed_p(latex)) is None
    assert _induction(_parsed_p(EQ3)) is not None


MEET = r"\frac{m_i^2 - m_{%d}^2}{(m_i - m_{%d})(m_i + m_{%d})}"
"""1 wherever defined, 0/0 at ``i = %d``, where ``m_i`` and ``m_{%d}`` are one symbol."""


@pytest.mark.parametrize("at", [5, 40])
def test_a_formula_undefined_where_two_indexed_symbols_meet_is_not_proven(at: int) -> None:
    """Eq. (4) times a factor that is 0/0 at one size only, a size the points need not test:
    an identity of rational functions, but no proof for every size (it was claimed)."""
    from mumodel.symbolic.formula import _induction
    from mumodel.symbolic.symbols import i

    factor = _parsed_p(MEET % (at, at, at))
    assert factor.subs(i, at) is sp.nan  # where the two masses are one symbol
    assert sp.cancel(factor) == 1  # elsewhere
    cand = _parsed_p(EQ3.split("=", 1)[1] + r" \cdot " + MEET % (at, at, at))
    assert _induction(cand) is None


def test_the_sizes_where_two_indexed_symbols_meet_are_proven_one_by_one() -> None:
    """m_i^2 - m_2^2 - (m_i - m_2)(m_i + m_2) is 0, at i = 2 too: proven, naming that size
    and the next, whose step holds m_{i-1} = m_2."""
    from mumodel.symbolic.formula import _induction

    proof = _induction(_parsed_p(EQ3 + r" + m_i^2 - m_2^2 - (m_i - m_2)(m_i + m_2)"))
    assert proof is not None
    assert "(and for columns of 3 and 4 grains, where two of its indexed symbols are one)" in proof


def test_a_sum_in_a_denominator_is_not_proven() -> None:
    """D = sum_{k<=i} m_k - m_0 - ... - m_6 is m_7 at i = 7, where the factor is 0/0: no pair
    of indexed symbols shows that size."""
    from mumodel.symbolic.formula import _induction
    from mumodel.symbolic.model.finite_sums import written_out
    from mumodel.symbolic.symbols import i

    d = r"(\sum_{k=0}^{i} m_k - m_0 - m_1 - m_2 - m_3 - m_4 - m_5 - m_6)"
    factor = rf"\frac{{{d}^2 - m_7^2}}{{({d} - m_7)({d} + m_7)}}"
    assert written_out(_parsed_p(factor).subs(i, 7)) is sp.nan
    assert _induction(_parsed_p(EQ3.split("=", 1)[1] + r" \cdot " + factor)) is None


def test_limits_are_read_as_the_paper_reads_them() -> None:
    """An upper limit below the lower is an empty range, as the paper's T_{i1,i2} = 1 for
    i2 < i1; SymPy's doit (Karr's convention) makes T_{i+2,i} 1/t_{i+1} and a sum over 3..0
    minus the terms 1..2, which called the first formula different and the second equal."""
    rhs = EQ3.split("=", 1)[1]
    empty = check_formula(rhs + r" + T_{i+2,i} - 1", "P")
    assert empty.equal, empty.detail
    # 1 + sum_{k=3}^{i} m_k - sum_{k=0}^{i} m_k + m_0 + m_1 + m_2 is 1 + m_1 + m_2 for one grain
    factor = r"(1 + \sum_{k=3}^{i} m_k - \sum_{k=0}^{i} m_k + m_0 + m_1 + m_2)"
    split = check_formula(rf"\left({rhs}\right) {factor}", "P")
    assert not split.equal
    assert split.detail.startswith("at i = 0 (1 grain), ")


@pytest.mark.parametrize(
    "extra",
    [
        r"\sum_{k=0}^{i} (m_k - m_i) \left(\sum_{n=k}^{20} 1 + k - 21\right)",
        r"\sum_{k=0}^{i} (m_k - m_i) \left(\prod_{n=k}^{20} 2 - 2^{21-k}\right)",
    ],
)
def test_a_formula_that_differs_from_24_grains_on_is_not_proven(extra: str) -> None:
    """The inner sum (product) over k .. 20 is empty for k > 21, as the paper reads limits, so
    the added term is 0 up to 23 grains and not beyond; Karr's count 21 - k made it vanish
    from the step, and every size was called proven."""
    from mumodel.symbolic.derivation import result
    from mumodel.symbolic.formula import _contact_definitions, _induction

    cand = _parsed_p(EQ3.split("=", 1)[1] + " + " + extra)
    assert _induction(cand) is None
    model = _contact_definitions(result("P"))
    assert _at_size(cand - model, 22, seed=3) == 0  # 23 grains
    assert _at_size(cand - model, 23, seed=3) != 0  # 24 grains


@pytest.mark.parametrize(("latex", "index"), [(r"\sum_{k=0}^{n} m_k", "n"), ("T_{k,i_2}", "i_2")])
def test_an_index_no_sum_binds_is_named(latex: str, index: str) -> None:
    """It was "the formula could not be evaluated (TypeError)"."""
    with pytest.raises(FormulaError, match=f"the index {index} is not the variable of a sum"):
        check_formula(latex, "P")


@pytest.mark.parametrize(
    "latex",
    [r"\frac{m g}{2 \mu_{\mathrm{w}} \vartheta}", r"\frac{m g}{2 \mu_\text{w} \vartheta}",
     r"\frac{\mathrm{m} g}{2 \mu_{w} \vartheta}"],
)  # fmt: skip
def test_an_upright_letter_is_the_letter(latex: str) -> None:
    """mu_{\\mathrm{w}}, as papers write the wall friction, was refused as an unknown command."""
    assert check_formula(latex, "saturation").equal


def test_an_upright_name_of_several_letters_stays_refused_outside_a_subscript() -> None:
    """\\mathrm{max} would be read as the product m a x."""
    with pytest.raises(FormulaError, match=r"a name of several letters would read as the prod"):
        check_formula(r"\mathrm{max} g", "saturation")


@pytest.mark.parametrize(
    ("latex", "needle"),
    [(r"\frac{m g}{2 \mu_w \vartheta} + \\mathrm{p}\mathrm{i} - \pi", "control symbol '\\\\\\\\'"),
     ("\\mu_{\u2028\\mathrm{w}}", "U+2028"), ("\\mu_{\\mathrm{w}\x85}", "U+0085")],
)  # fmt: skip
def test_an_upright_letter_never_builds_a_command_or_hides_a_character(
    latex: str, needle: str
) -> None:
    """Spliced in bare, \\\\mathrm{p}\\mathrm{i} became \\pi (accepted as equal), and the
    rewrite's whitespace swallowed refused characters."""
    with pytest.raises(FormulaError, match=re.escape(needle)):
        check_formula(latex, "saturation")


def test_an_upright_letter_after_a_command_stays_a_letter() -> None:
    """m\\cdot\\mathrm{g} became \\cdotg, an unknown command the user never typed."""
    assert check_formula(r"\frac{m\cdot\mathrm{g}}{2 \mu_w \vartheta}", "saturation").equal
