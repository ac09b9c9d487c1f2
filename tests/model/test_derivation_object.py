"""The Derivation object: order, verification records, results, form() protocol."""

from __future__ import annotations

import math
import re

import pytest
import sympy as sp

from mumodel.symbolic.derivation import Derivation, NotFormedError


def test_results_raise_before_form() -> None:
    with pytest.raises(NotFormedError):
        _ = Derivation().results
    with pytest.raises(NotFormedError):
        _ = Derivation().steps


def test_every_step_records_how_it_was_verified(derivation: Derivation) -> None:
    for step in derivation.steps:
        assert step.check.method in {
            "identity",
            "rational points",
            "numeric (50 digits)",
            "induction + unrolled recursion",
            "limit",
            "series",
            "piecewise linear",
        }, step.key
        assert step.check.detail


def test_step_keys_are_unique_and_ordered(derivation: Derivation) -> None:
    keys = [s.key for s in derivation.steps]
    assert len(keys) == len(set(keys))
    # the data flow of DESIGN.md: balance before elimination before closed form before limits
    order = ["balance-horizontal", "wall-force", "recursion", "closed-form", "homogeneous"]
    assert [keys.index(k) for k in order] == sorted(keys.index(k) for k in order)


def _num(expr: sp.Expr, **values: float) -> float:
    subs = {s: values[s.name] for s in expr.free_symbols}
    return float(expr.subs(subs))


def test_saturation_is_the_papers_overweight(derivation: Derivation) -> None:
    """Sec. 2.2: P0 = 80.8 g 'corresponds' to the saturated pressure; m/(2 sigma vartheta)."""
    value = _num(
        derivation.results["saturation"], m=10.0, g=1.0, mu=0.65, mu_w=0.25, alpha=math.pi / 4
    )
    assert value == pytest.approx(80.8, abs=0.05)
    # independent hand value: 10 / (2*0.25*(sin45 - 0.65 cos45))
    assert value == pytest.approx(10 / (0.5 * 0.35 * math.sqrt(0.5)), rel=1e-14)


def test_kj_paper_formula_value(derivation: Derivation) -> None:
    """Eq. (kj) evaluated by hand at mu = 0.65, mu_w = 0.25, alpha = 45 deg."""
    s = math.sqrt(0.5)
    vt, eta, zeta = s - 0.65 * s, (1 + 0.65) / (1 - 0.65), (1 + s) / s
    x = eta / 0.25
    hand = vt * zeta / 2 * (x + 1) * math.log((x + 1) / (x - 1))
    assert _num(derivation.results["kJ"], mu=0.65, mu_w=0.25, alpha=math.pi / 4) == pytest.approx(
        hand, rel=1e-13
    )


def test_step_renders_latex(derivation: Derivation) -> None:
    step = derivation.step("closed-form")
    text = step._repr_latex_()
    assert text.startswith("$\\displaystyle")
    assert "P_{i,i + 1}" in text


def test_the_list_of_steps_shows_as_latex_in_a_notebook_and_briefly_in_a_terminal(
    derivation: Derivation,
) -> None:
    """A plain list of 48 steps printed 60 000 characters of dataclass fields, and a notebook
    had no LaTeX of it to show."""
    steps = derivation.steps
    assert isinstance(steps, list)
    text = steps._repr_latex_()
    assert text.startswith(steps[0]._repr_latex_())
    assert all(s._repr_latex_() in text for s in steps)
    assert repr(steps).startswith(f"Steps({len(steps)}: third-law, ")
    assert len(repr(steps)) < 20 * len(steps)
    assert repr(derivation.step("closed-form")) == (
        "Step('closed-form', 1 line, induction + unrolled recursion)"
    )
    for _, section_steps in derivation.sections:
        assert section_steps._repr_latex_()


def test_unknown_step_key(derivation: Derivation) -> None:
    with pytest.raises(KeyError):
        derivation.step("no-such-step")


def test_results_without_forming_are_the_formed_results() -> None:
    """check-formula reads results() without forming the steps; derive() collects the same."""
    from mumodel.symbolic.derivation import derive, results

    formed = derive().results
    direct = results()
    assert set(direct) == set(formed)
    for name, expr in direct.items():
        assert sp.simplify(expr - formed[name]) == 0, name


def test_closed_form_step_alone_is_the_formed_step() -> None:
    """The audit builds the closed-form step alone; it is the step derive() forms."""
    from mumodel.symbolic.derivation import derive
    from mumodel.symbolic.derivation.sections.closed_form import build_closed_form

    alone, formed = build_closed_form(), derive().step("closed-form")
    assert alone.check == formed.check
    assert sp.simplify(alone.rhs - formed.rhs) == 0


def test_a_derivation_names_its_steps_and_results_when_a_key_is_unknown(
    derivation: Derivation,
) -> None:
    assert re.fullmatch(r"Derivation\(\d+ verified steps, \d+ results\)", repr(derivation))
    with pytest.raises(KeyError, match="no step 'nope'; the steps: third-law, "):
        derivation.step("nope")
    with pytest.raises(KeyError, match="no result 'nope'; the results: vartheta, "):
        derivation.latex("nope")
