"""The symbolic derivation: eq. 2, torque, recursion, eq. 3 and its proof, limits.

Source of every expected expression: the paper's printed equations (eq. 2, eq. 3 with T and
eta) or an independent hand derivation stated in the test.
"""

from __future__ import annotations

from fractions import Fraction

import pytest
import sympy as sp

from mumodel.symbolic.derivation.checks import (
    VerificationError,
    rational_identity,
    verify_equal,
)
from mumodel.symbolic.model import contact as c
from mumodel.symbolic.model.closed_form import closed_Q, induction_residual, unrolled_agreement
from mumodel.symbolic.model.equilibrium import force_balance, grain_forces, moment_balance
from mumodel.symbolic.model.recursion import Q, eta, recursion_eta_form, recursion_p_form
from mumodel.symbolic.symbols import P0, N, P, alpha, g, i, m, mu, sigma


def _vt(j: sp.Expr) -> sp.Expr:
    return sp.sin(alpha[j]) - mu[j] * sp.cos(alpha[j])


def _th(j: sp.Expr) -> sp.Expr:
    return sp.cos(alpha[j]) + mu[j] * sp.sin(alpha[j])


def test_horizontal_balance_is_the_papers_eq2_first_line() -> None:
    horizontal, _ = force_balance(i)
    printed = N[i] - P[i - 1] * _vt(i - 1) - P[i] * _vt(i)  # eq. (2), first line
    assert sp.simplify(horizontal - printed) == 0


def test_vertical_balance_is_the_papers_eq2_second_line() -> None:
    _, vertical = force_balance(i)
    printed = -m[i] * g + sigma[i] * N[i] - P[i - 1] * _th(i - 1) + P[i] * _th(i)  # eq. (2)
    assert sp.simplify(vertical - printed) == 0


def test_seven_forces_act_on_each_grain() -> None:
    names = [f.name for f in grain_forces(i)]
    assert len(names) == 7
    assert len(set(names)) == 7


def test_moment_balance_contains_only_friction() -> None:
    # normal forces pass through the centre: torque/r = mu_i P_i - mu_{i-1} P_{i-1} - sigma_i N_i
    tau = moment_balance(i)
    assert sp.expand(tau - (mu[i] * P[i] - mu[i - 1] * P[i - 1] - sigma[i] * N[i])) == 0


def test_recursion_p_form_solves_both_balances() -> None:
    horizontal, vertical = force_balance(i)
    (n_sol,) = sp.solve(horizontal, N[i])
    residual = vertical.subs(N[i], n_sol).subs(P[i], recursion_p_form(i))
    assert sp.simplify(residual) == 0


@pytest.mark.parametrize("grains", [1, 2, 3, 4, 5, 6])
def test_closed_form_equals_unrolled_recursion(grains: int) -> None:
    """Fully symbolic: distinct eta, sigma, m per contact; eq. 3 against the recursion."""
    assert unrolled_agreement(grains) == 0


def test_induction_step_for_general_i() -> None:
    assert induction_residual() == 0


def test_a_wrong_closed_form_is_detected() -> None:
    """Mutation check: with sigma_n added (not subtracted) in the numerator of T the unrolled
    recursion no longer agrees, so the agreement test can fail."""
    from mumodel.symbolic.model.recursion import vartheta
    from mumodel.symbolic.symbols import k, n

    grains = 3
    q = vartheta[-1] * P0
    for j in range(grains):
        q = recursion_eta_form(sp.Integer(j)).subs(Q[j - 1], q)
    t_wrong = (eta[n - 1] + sigma[n]) / (eta[n] + sigma[n])
    top = sp.Integer(grains - 1)
    wrong = g * sp.Sum(
        m[k] * sp.Product(t_wrong, (n, k + 1, top)) / (eta[k] + sigma[k]), (k, 0, top)
    ) + P0 * vartheta[-1] * sp.Product(t_wrong, (n, 0, top))
    assert sp.cancel(sp.together(q - wrong.doit())) != 0
    assert sp.cancel(sp.together(q - closed_Q(top).doit())) == 0


def test_eta_is_theta_over_vartheta() -> None:
    a, u = sp.Symbol("a", positive=True), sp.Symbol("u", positive=True)
    assert sp.simplify(c.theta_of(u, a) / c.vartheta_of(u, a) - c.eta_of(u, a)) == 0


def test_smooth_walls_pascal_law() -> None:
    """sigma = 0: the vertical load theta P grows by exactly m g per grain (Sec. 2)."""
    rec = recursion_p_form(i).subs(sigma[i], 0)
    assert sp.simplify(_th(i) * rec - (m[i] * g + _th(i - 1) * P[i - 1])) == 0


def test_tan_alpha_equals_mu_no_wall_force() -> None:
    """mu = tan alpha: vartheta = 0, so N_i = 0 and P_{i,i+1} = (m g + P/cos) cos alpha."""
    a = sp.Symbol("a", positive=True)
    assert sp.simplify(c.vartheta_of(sp.tan(a), a)) == 0
    assert sp.simplify(c.theta_of(sp.tan(a), a) - 1 / sp.cos(a)) == 0


def test_verify_equal_rejects_a_false_identity() -> None:
    x = sp.Symbol("x", positive=True)
    with pytest.raises(VerificationError):
        verify_equal(sp.log(x**2), 3 * sp.log(x))


@pytest.mark.parametrize(
    "expr",
    [
        sp.sin(sp.Symbol("a")) ** 2 + sp.cos(sp.Symbol("a")) ** 2 - 1,
        sp.tan(sp.Symbol("a")) - sp.sin(sp.Symbol("a")) / sp.cos(sp.Symbol("a")),
        sp.sin(2 * sp.Symbol("a")) - 2 * sp.sin(sp.Symbol("a")) * sp.cos(sp.Symbol("a")),
        sp.sec(alpha[i]) ** 2 - 1 - sp.tan(alpha[i]) ** 2,
        (sp.Symbol("x") ** 2 - 1) / (sp.Symbol("x") - 1) - sp.Symbol("x") - 1,
        sp.exp(sp.Symbol("x")) * sp.exp(sp.Symbol("y")) - sp.exp(sp.Symbol("x") + sp.Symbol("y")),
    ],
)
def test_rational_identity_proves_identities(expr: sp.Expr) -> None:
    """Identities of rational functions of sin, cos (and opaque parts) are proven."""
    assert rational_identity(expr) is not None
    assert verify_equal(expr, sp.Integer(0)).method == "identity"


@pytest.mark.parametrize(
    "expr",
    [
        sp.sin(sp.Symbol("a")) - sp.cos(sp.Symbol("a")),
        sp.sin(sp.Symbol("a")) ** 2 + sp.cos(sp.Symbol("a")) ** 2 - 1 + sp.Rational(1, 10**12),
        sp.sqrt(sp.Symbol("x") ** 2) - sp.Symbol("x"),
        sp.log(sp.Symbol("x") * sp.Symbol("y")) - sp.log(sp.Symbol("x")) - sp.log(sp.Symbol("y")),
        sp.sin(sp.Symbol("a") + sp.Symbol("b")) - sp.sin(sp.Symbol("a")) - sp.sin(sp.Symbol("b")),
        # 0/0: numerator and denominator both vanish identically (a reviewer's counterexamples)
        (sp.sin(sp.Symbol("a")) ** 2 + sp.cos(sp.Symbol("a")) ** 2 - 1)
        / (1 - sp.sin(sp.Symbol("a")) ** 2 - sp.cos(sp.Symbol("a")) ** 2)
        - 5,
        (sp.Symbol("x") ** 2 - 1 - (sp.Symbol("x") - 1) * (sp.Symbol("x") + 1))
        / ((sp.Symbol("x") + 1) ** 2 - sp.Symbol("x") ** 2 - 2 * sp.Symbol("x") - 1)
        - 5,
    ],
)
def test_rational_identity_never_claims_a_non_identity(expr: sp.Expr) -> None:
    """A difference that is not zero for every value (or not as a rational function of
    independent parts: sqrt(x^2) = |x|, log of a product) is not claimed; None only means
    not shown, and verify_equal then decides by other means."""
    assert rational_identity(expr) is None


@pytest.mark.parametrize(
    "expr",
    [
        sp.Function("f")(sp.Symbol("x", positive=True)),  # no value at any point
        sp.nan * sp.Symbol("x", positive=True),  # NaN at every point
    ],
)
def test_verify_equal_refuses_a_difference_it_cannot_evaluate(expr: sp.Expr) -> None:
    """A difference that is no number at the points (an undefined function, NaN) decides
    nothing: it had passed as 'numeric (50 digits)'."""
    with pytest.raises(VerificationError):
        verify_equal(expr, sp.Integer(0), try_identity=False)


def test_verify_equal_rational_points_fallback_catches_error() -> None:
    x, y = sp.symbols("x y", positive=True)
    # a false identity that simplify cannot reduce to a number: must fail at rational points
    with pytest.raises(VerificationError):
        verify_equal(
            sp.atan(x) + sp.atan(y),
            sp.atan((x + y) / (1 - x * y)) + sp.Rational(1, 10**9),
            domain={x: (Fraction(1, 10), Fraction(1, 2)), y: (Fraction(1, 10), Fraction(1, 2))},
            try_identity=False,
        )
