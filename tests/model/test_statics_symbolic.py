"""The symbolic full static problem against independent numeric paths.

* the LP's balance coefficients (numeric) against the SymPy balances derived from the vectors;
* the torque-consistent recursion against SymPy's solution and against a dense linear solve of
  all 3N balances at once (numpy), an independent path;
* the column bound of the derivation against the LP minimum;
* the homogeneous limit of the implied friction against the long-column numerics.
"""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
import sympy as sp

from mumodel.numeric.envelope import StaticProblem, envelope, grain_rows
from mumodel.numeric.packing import Packing
from mumodel.numeric.torque import solve_torque
from mumodel.symbolic.model import statics as st
from mumodel.symbolic.symbols import P0, N, P, alpha, g, i, m, sigma

RNG = random.Random(20261215)


def test_mu_model_is_the_special_case() -> None:
    assert st.mu_model_residuals(i) == (0, 0, 0)


def test_couple_enters_both_grains_with_the_same_sign() -> None:
    up, lo = st.contact_couple_torques()
    assert sp.simplify(up - lo) == 0
    assert up != 0


def test_counts() -> None:
    # 4n+1 unknowns (P, F, N, W per grain and F_top) against 3n balances
    assert [st.counts(n) for n in (1, 2, 50)] == [(5, 3), (9, 6), (201, 150)]
    assert st.counts(3, rolling=True) == (13 + 7, 9)


@pytest.mark.parametrize("trial", range(5))
def test_lp_coefficients_are_the_symbolic_balances(trial: int) -> None:
    a_prev, a = RNG.uniform(0.1, 1.4), RNG.uniform(0.1, 1.4)
    rows = grain_rows(a_prev, a)
    h, v, t = st.balance_of_grain(i, rolling=True)
    names = {
        "P_prev": P[i - 1], "F_prev": st.F[i - 1], "P": P[i], "F": st.F[i], "N": N[i],
        "W": st.W[i], "C": st.C[i], "C_prev": st.C[i - 1], "Cw": st.Cw[i],
    }  # fmt: skip
    angles = {alpha[i - 1]: a_prev, alpha[i]: a}
    for name, expr in (("horizontal", h), ("vertical", v), ("moment", t)):
        for key, sym in names.items():
            sym_coeff = float(sp.diff(expr, sym).xreplace(angles))
            assert rows[name].get(key, 0.0) == pytest.approx(sym_coeff, abs=1e-15)
        # right side: the weight only, in the vertical balance
        rest = expr.xreplace({s: 0 for s in names.values()})
        assert sp.simplify(rest + (m[i] * g if name == "vertical" else 0)) == 0


def _dense_torque(p: Packing) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All 3N balances with W = sigma N as one dense linear system (independent path)."""
    n = p.shape[1]
    a, s, mass = p.alpha[0], p.sigma[0], p.m[0]
    ap = np.r_[p.top_alpha[0], a[:-1]]
    P0v, Ft = float(p.P0[0]), float(p.top_mu[0] * p.P0[0])
    mat = np.zeros((3 * n, 3 * n))  # unknowns (P_i, F_i, N_i) per grain
    rhs = np.zeros(3 * n)
    for k in range(n):
        r = 3 * k
        # horizontal, vertical, moment of grain k
        mat[r, [3 * k, 3 * k + 1, 3 * k + 2]] = [-math.sin(a[k]), math.cos(a[k]), 1.0]
        mat[r + 1, [3 * k, 3 * k + 1, 3 * k + 2]] = [math.cos(a[k]), math.sin(a[k]), s[k]]
        mat[r + 2, [3 * k + 1, 3 * k + 2]] = [1.0, -s[k]]
        rhs[r + 1] = mass[k]
        prev = [(-math.sin(ap[k]), math.cos(ap[k])), (-math.cos(ap[k]), -math.sin(ap[k])), (0, -1)]
        for row, (cp, cf) in enumerate(prev):
            if k == 0:
                rhs[r + row] -= cp * P0v + cf * Ft
            else:
                mat[r + row, 3 * (k - 1)] += cp
                mat[r + row, 3 * (k - 1) + 1] += cf
    x = np.linalg.solve(mat, rhs)
    return x[0::3], x[1::3], x[2::3]


@pytest.mark.parametrize("trial", range(4))
def test_torque_recursion_equals_dense_solve(trial: int) -> None:
    rng = np.random.default_rng(trial)
    n = 12
    p = Packing.from_arrays(
        mu=0.5, sigma=rng.uniform(0, 0.4, n), alpha=rng.uniform(0.4, 1.2, n),
        m=rng.uniform(5, 15, n), P0=rng.uniform(0, 100), top_mu=rng.uniform(0, 0.6),
        top_alpha=rng.uniform(0.4, 1.2),
    )  # fmt: skip
    tp = solve_torque(p)
    Pd, Fd, Nd = _dense_torque(p)
    np.testing.assert_allclose(tp.P[0], Pd, rtol=1e-10)
    np.testing.assert_allclose(tp.F[0], Fd, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(tp.N[0], Nd, rtol=1e-10, atol=1e-10)
    assert max(float(np.abs(r).max()) for r in tp.residuals) < 1e-9


def test_torque_recursion_equals_sympy_solution() -> None:
    sol = st.torque_step(i)
    vals = {
        P[i - 1]: 30.0, st.F[i - 1]: 4.0, alpha[i - 1]: 0.7, alpha[i]: 0.9, sigma[i]: 0.3,
        m[i]: 10.0, g: 1.0,
    }  # fmt: skip
    p = Packing.from_arrays(mu=0.5, sigma=0.3, alpha=0.9, m=10.0, P0=30.0, top_mu=4.0 / 30.0,
                            top_alpha=0.7, grains=1)  # fmt: skip
    tp = solve_torque(p)
    for sym, arr in ((P[i], tp.P), (st.F[i], tp.F), (N[i], tp.N)):
        assert float(sol[sym].xreplace(vals)) == pytest.approx(float(arr[0, 0]), rel=1e-12)


@pytest.mark.parametrize(("deg", "wall"), [(45.0, 0.25), (89.9999, 1.0), (89.9999999, 0.25)])
def test_the_torque_recursion_keeps_its_digits_near_vertical_contacts(
    deg: float, wall: float
) -> None:
    """SymPy's solution of the balances, evaluated grain by grain at 50 digits from the same
    float inputs, is the reference.  P written as the first integral over cos(alpha)
    subtracted nearly equal terms: at 89.9999 degrees it lost four digits, and at 89.9999999
    degrees it gave contact (1,2) P = 0 where P is 1.6e-7 g."""
    import mpmath

    sol = st.torque_step(i)
    args = (P[i - 1], st.F[i - 1], alpha[i - 1], alpha[i], sigma[i], m[i], g)
    step = sp.lambdify(args, (sol[P[i]], sol[st.F[i]]), "mpmath")  # our own expressions
    pk = Packing.homogeneous(grains=60, mu=0.5, sigma=wall, alpha_deg=deg)
    tp = solve_torque(pk)
    a, s_, mass = (mpmath.mpf(float(v)) for v in (pk.alpha[0, 0], wall, pk.m[0, 0]))
    with mpmath.workdps(50):
        above = (mpmath.mpf(0), mpmath.mpf(0))  # no overweight: P0 = 0, F_{-1,0} = 0
        for k in range(60):
            got = step(above[0], above[1], a, a, s_, mass, 1)
            # to 1e-14 of the filled mass: P is a small difference of forces of that size
            tol = 1e-14 * float(mass) * (k + 1)
            assert float(tp.P[0, k]) == pytest.approx(float(got[0]), rel=1e-9, abs=tol), k
            above = got


def test_column_bound_is_the_lp_minimum() -> None:
    """The derivation's B_i is a lower bound everywhere and the LP attains it from contact
    (2,3) on (Fig. 4's column, paper senses, moment balance): the derivation states this."""
    prob = StaticProblem.build(grains=50, mu_max=0.65, sigma_max=0.25, P0=80.8, torque=True)
    env = envelope(prob)
    a = math.pi / 4
    bound_expr = st.column_bound(i, sp.Integer(0))
    for j in range(50):
        vals = {st.Mtot: 10.0 * (j + 1), g: 1, P0: 80.8, st.mu_max: 0.65, alpha[i]: a, alpha[-1]: a}
        b = float(bound_expr.xreplace(vals))
        assert env.lower[j] >= b * (1 - 1e-9)
        if j >= 2:
            assert env.lower[j] == pytest.approx(b, rel=1e-9)
    vals = {st.Mtot: 20.0, g: 1, P0: 80.8, st.mu_max: 0.65, alpha[i]: a, alpha[-1]: a}
    assert env.lower[1] > float(bound_expr.xreplace(vals)) + 0.5  # not attained above


def test_coulomb_column_bound() -> None:
    """Full cones: F_top >= -mu P0 in the bound; attained deep in the column."""
    prob = StaticProblem.build(grains=30, mu_max=0.65, sigma_max=0.25, P0=80.8, torque=True,
                               cones="coulomb")  # fmt: skip
    env = envelope(prob)
    a = math.pi / 4
    b = st.column_bound(i, -0.65 * P0).xreplace(
        {st.Mtot: 300.0, g: 1, P0: 80.8, st.mu_max: 0.65, alpha[i]: a, alpha[-1]: a}
    )
    assert env.lower[-1] == pytest.approx(float(b), rel=1e-9)


def test_implied_mu_tends_to_tan_alpha() -> None:
    a, s = sp.Symbol("a", positive=True), sp.Symbol("s", positive=True)
    assert sp.simplify(st.implied_mu_limit(a, s) - sp.tan(a)) == 0
    for deg in (35.0, 45.0, 60.0):
        tp = solve_torque(Packing.homogeneous(grains=3000, mu=0.5, sigma=0.3, alpha_deg=deg))
        assert float(tp.implied_mu[0, -1]) == pytest.approx(math.tan(math.radians(deg)), rel=2e-3)


def test_torque_consistent_configuration_is_inside_the_torque_envelope() -> None:
    """Above its depth limit the torque-consistent configuration is admissible, so it lies
    inside the envelope with the moment balance (LP, an independent path)."""
    p = Packing.homogeneous(grains=5, mu=0.65, sigma=0.25)
    tp = solve_torque(p)
    assert tp.depth_limit(0.65) is None
    env = envelope(StaticProblem.build(grains=5, mu_max=0.65, sigma_max=0.25, torque=True))
    assert np.all(env.lower <= tp.P[0] * (1 + 1e-9))
    assert np.all(tp.P[0] <= env.upper * (1 + 1e-9))
    # and it is the minimum: sigma at its bound carries the most
    np.testing.assert_allclose(env.lower, tp.P[0], rtol=1e-9)


def test_column_sums_written_out() -> None:
    w = sum((st.W[k] for k in range(4)), sp.Integer(0))
    assert sp.expand(st.summed_moment(0, 3) - (st.F[3] - st.F[-1] - w)) == 0
    inv = st.summed_vertical(0, 3) + st.summed_moment(0, 3)
    mass = sum((m[k] for k in range(4)), sp.Integer(0))
    expected = st.column_invariant(sp.Integer(3)) - st.column_invariant_value().xreplace(
        {st.Mtot: mass}
    )
    assert sp.simplify(inv.xreplace({P[-1]: P0}) - expected) == 0


def test_column_upper_bound_is_the_lp_maximum() -> None:
    """Paper senses with the moment balance, equal angles: F_i >= F_top, so P_i cos a <=
    M_i g + P0 cos a, and the LP attains it at every contact of Fig. 4's column."""
    env = envelope(StaticProblem.build(grains=50, mu_max=0.65, sigma_max=0.25, P0=80.8,
                                       torque=True))  # fmt: skip
    a = math.pi / 4
    ub = st.column_upper_bound(i)
    for j in (0, 1, 10, 49):
        vals = {st.Mtot: 10.0 * (j + 1), g: 1, P0: 80.8, alpha[i]: a, alpha[-1]: a}
        assert env.upper[j] == pytest.approx(float(ub.xreplace(vals)), rel=1e-9)
