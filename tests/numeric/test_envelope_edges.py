"""The envelope at its edges, against references that do not use the envelope's code.

* Self-stress rays decided by hand: with the moment balance and no rolling, the first
  integral forces ``F_i = -tan(45 deg - alpha/2) P_i`` on any ray, so a ray exists exactly
  when ``tan(45 deg - alpha/2) <= min(mu_max, sigma_max)`` (then one contact carries it);
  without the moment balance one contact with ``F = -mu P`` is a ray exactly when
  ``atan(mu_max) + atan(sigma_max) >= 90 deg - alpha``; with the paper's senses no grain can
  start one (its wall would have to pull it down).
* Paper cones without the moment balance: the extremes over all mu-model profiles in the
  bounds, by an exact dynamic programme over the corner coefficients (each contact's force is
  an increasing affine function of the force above it), written here from the balances.
* The issue's cases: R = 0.2 for Fig. 4's column, alpha = 60 deg, a finite minimum that was
  called unbounded.
* More constraints never widen the envelope (hypothesis, random parameters).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as hs

from mumodel.numeric.envelope import (
    RESIDUAL_TOLERANCE,
    Envelope,
    StaticProblem,
    envelope,
    self_stress,
    witness,
)
from mumodel.numeric.pool import process_pool
from mumodel.numeric.result import ForceProfile


def _build(**kw: object) -> StaticProblem:
    base: dict[str, object] = dict(grains=12, mu_max=0.65, sigma_max=0.25, P0=80.8)
    base.update(kw)
    return StaticProblem.build(**base)  # type: ignore[arg-type]


def _env(**kw: object) -> Envelope:
    return envelope(_build(**kw))


def _balances(
    w: ForceProfile, alpha: float, mass: float, P0: float, torque: bool = True
) -> np.ndarray:
    """Every balance of every grain, written from the statics (equal angles), over the
    largest force: horizontal, vertical and (``torque``) the moment with couples."""
    s, c = math.sin(alpha), math.cos(alpha)
    Pp, Fp, Cp = np.r_[P0, w.P[:-1]], np.r_[w.F_top, w.F[:-1]], np.r_[w.C_top, w.C[:-1]]
    h = w.N - s * Pp + c * Fp - s * w.P + c * w.F
    v = w.W - c * Pp - s * Fp + c * w.P + s * w.F - mass
    m = w.F - Fp - w.W + w.C + Cp + w.Cw if torque else np.zeros(0)
    out: np.ndarray = np.r_[h, v, m] / max(float(np.max(np.abs(w.P))), mass)
    return out


# --- self-stress rays --------------------------------------------------------------------


@pytest.mark.parametrize("alpha_deg", [30.0, 45.0, 60.0])
@pytest.mark.parametrize("shift", [-0.02, 0.02])
@pytest.mark.parametrize("which", ["mu", "sigma", "both"])
def test_torque_ray_exists_exactly_when_both_bounds_reach_tan_half_complement(
    alpha_deg: float, shift: float, which: str
) -> None:
    t = math.tan(math.radians(45.0 - alpha_deg / 2))
    mu = t + (shift if which in ("mu", "both") else 0.1)
    sigma = t + (shift if which in ("sigma", "both") else 0.1)
    prob = _build(grains=8, mu_max=mu, sigma_max=sigma, alpha_deg=alpha_deg, cones="coulomb",
                  torque=True)  # fmt: skip
    unbounded, finite = self_stress(prob)
    assert unbounded.all() == (shift > 0)
    assert finite.all() == (shift < 0)  # proven finite by the first grain's condition
    env = envelope(prob)
    assert ("unbounded" in env.status_max) == (shift > 0)


def test_hand_built_torque_ray_balances() -> None:
    """One contact with F = -t P and its two walls: the ray the envelope reports exists."""
    a = math.radians(45.0)
    t = math.tan(math.pi / 4 - a / 2)
    n, i = 6, 3
    P = np.zeros(n)
    P[i] = 1.0
    F = -t * P
    N = np.zeros(n)
    W = np.zeros(n)
    N[i] = N[i + 1] = 1.0  # sin a + t cos a = 1
    W[i], W[i + 1] = -t, t
    ray = ForceProfile(P, F, N, W, 0.0, np.zeros(n), np.zeros(n), 0.0, 0.0)
    np.testing.assert_allclose(_balances(ray, a, 0.0, 0.0), 0.0, atol=1e-15)
    assert np.all(np.abs(W) <= 0.45 * N + 1e-15)
    assert np.all(np.abs(F) <= 0.45 * P + 1e-15)
    assert self_stress(_build(grains=n, mu_max=0.45, sigma_max=0.45, cones="coulomb",
                              torque=True))[0][i]  # fmt: skip


@pytest.mark.parametrize(("mu", "sigma"), [(0.65, 0.25), (0.2, 0.2), (0.3, 0.45), (0.5, 0.5)])
def test_coulomb_ray_without_moment_balance_by_hand(mu: float, sigma: float) -> None:
    ray = math.atan(mu) + math.atan(sigma) >= math.pi / 4
    unbounded, finite = self_stress(_build(grains=6, mu_max=mu, sigma_max=sigma,
                                           cones="coulomb"))  # fmt: skip
    assert unbounded.all() == ray
    assert finite.all() == (not ray)


@pytest.mark.parametrize("kw", [dict(), dict(torque=True), dict(torque=True, rolling=0.5)])
def test_paper_senses_never_have_a_ray(kw: dict[str, object]) -> None:
    unbounded, finite = self_stress(_build(grains=6, mu_max=3.0, sigma_max=3.0, **kw))
    assert finite.all()
    assert not unbounded.any()


def test_coulomb_moment_maxima_are_finite_and_grow_fourfold() -> None:
    """No ray (tan 22.5 deg > sigma_max): every maximum is finite; beyond the cap it is a
    lower bound, attained by a checked configuration."""
    env = _env(grains=30, cones="coulomb", torque=True)
    assert "unbounded" not in env.status_max
    assert set(env.status_max) == {"optimal", "at_least"}
    assert np.all(np.isfinite(env.upper))
    ok = [i for i, s in enumerate(env.status_max) if s == "optimal"]
    ratios = env.upper[ok[-4:]][1:] / env.upper[ok[-4:]][:-1]
    assert np.all((ratios > 3.5) & (ratios < 4.5))  # the issue's "about 4x per grain"
    k = env.status_max.index("at_least")
    w = witness(env.problem, k, "max")
    assert w.P[k] == pytest.approx(env.upper[k], rel=1e-9)
    assert w.residual <= RESIDUAL_TOLERANCE
    assert np.max(np.abs(_balances(w, math.pi / 4, 10.0, 80.8))) < 1e-9


# --- minima are never unbounded -------------------------------------------------------------


@pytest.mark.parametrize(
    "kw",
    [dict(grains=12, mu_max=0.73, sigma_max=0.5, P0=0.0, torque=True, cones="coulomb"),
     dict(cones="coulomb"), dict(cones="coulomb", alpha_deg=89.999999999)],
)  # fmt: skip
def test_minima_are_always_attained(kw: dict[str, object]) -> None:
    env = _env(**kw)
    assert set(env.status_min) == {"optimal"}
    assert np.all(np.isfinite(env.lower))


def test_finite_minimum_of_the_issue() -> None:
    """The issue's independent linear programme: 8.673 g at contact 0."""
    prob = _build(grains=12, mu_max=0.73, sigma_max=0.5, P0=0.0, torque=True, cones="coulomb")
    env = envelope(prob)
    assert env.lower[0] == pytest.approx(8.673, abs=5e-4)
    w = witness(prob, 0)
    assert w.P[0] == pytest.approx(env.lower[0], rel=1e-9)


# --- accuracy: optima and witnesses satisfy every constraint --------------------------------


def _mu_model_extremes(n: int, mu: float, sg: float, P0: float, alpha_deg: float,
                       m: float = 10.0) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Extremes of P over every mu-model profile with mu_i in {0, mu}, sigma_i in {0, sg}
    (top mu too): P_i = (m + P_{i-1} g(mu_{i-1}, sigma_i)) / d(mu_i, sigma_i), increasing in
    P_{i-1}, so the extremes given mu_i follow from those given mu_{i-1}."""
    a = math.radians(alpha_deg)
    s, c = math.sin(a), math.cos(a)
    out = []
    for pick in (min, max):
        state = {mt: P0 for mt in (0.0, mu)}
        col = []
        for _ in range(n):
            state = {
                mi: pick(
                    (m + pp * (c + s * mp - si * (s - c * mp))) / (si * (s - c * mi) + c + s * mi)
                    for mp, pp in state.items()
                    for si in (0.0, sg)
                )
                for mi in (0.0, mu)
            }
            col.append(pick(state.values()))
        out.append(np.array(col))
    return out[0], out[1]


@pytest.mark.parametrize("alpha_deg", [45.0, 60.0])
def test_paper_cones_equal_the_mu_model_extremes_on_long_columns(alpha_deg: float) -> None:
    lo, hi = _mu_model_extremes(50, 0.65, 0.25, 80.8, alpha_deg)
    env = _env(grains=50, alpha_deg=alpha_deg)
    np.testing.assert_allclose(env.lower, lo, rtol=1e-9)
    np.testing.assert_allclose(env.upper, hi, rtol=1e-9)


def test_alpha_60_minimum_and_witness_are_feasible() -> None:
    """The issue's case: the minimum at contact 20 is below the strictly feasible 13.8101989,
    and its witness breaks no cone."""
    prob = _build(grains=50, alpha_deg=60.0)
    w = witness(prob, 20)
    assert w.P[20] <= 13.8101989
    lo, _ = _mu_model_extremes(50, 0.65, 0.25, 80.8, 60.0)
    assert w.P[20] == pytest.approx(lo[20], rel=1e-9)
    assert w.residual <= RESIDUAL_TOLERANCE
    tol = 1e-9 * (1 + w.P)
    assert np.all(w.F + tol >= 0)
    assert np.all(0.65 * w.P + tol - w.F >= 0)
    assert np.all(w.W + 1e-9 * (1 + w.N) >= 0)
    assert np.all(0.25 * w.N + 1e-9 * (1 + w.N) - w.W >= 0)
    assert np.max(np.abs(_balances(w, math.radians(60.0), 10.0, 80.8, torque=False))) < 1e-9


def test_rolling_02_default_column_is_solved() -> None:
    """The issue's reference for Fig. 4's column at R = 0.2: [20.3484, 840.427] g."""
    env = _env(grains=50, torque=True, rolling=0.2)
    assert env.lower[-1] == pytest.approx(20.3484, abs=5e-5)
    assert env.upper[-1] == pytest.approx(840.427, abs=5e-4)
    assert env.residual <= RESIDUAL_TOLERANCE


def test_rolling_03_minimum_is_not_below_the_envelope_without_moment_balance() -> None:
    lo, _ = _mu_model_extremes(50, 0.65, 0.25, 80.8, 45.0)
    env = _env(grains=50, torque=True, rolling=0.3)
    assert np.all(env.lower >= lo * (1 - 1e-9))


# --- more constraints never widen the envelope ------------------------------------------


def _inside(inner: Envelope, outer: Envelope) -> None:
    tol = 1e-8 * (1 + np.abs(inner.lower))
    assert np.all(outer.lower <= inner.lower + tol)
    for i, st in enumerate(outer.status_max):
        if st == "unbounded" or inner.status_max[i] == "unbounded":
            assert st == "unbounded"  # a ray of the inner set is one of the outer set
            continue
        if st == "optimal" and inner.status_max[i] != "at_least":
            assert inner.upper[i] <= outer.upper[i] * (1 + 1e-8) + 1e-8


@settings(max_examples=12, deadline=None)
@given(
    mu=hs.floats(0.05, 1.2),
    sigma=hs.floats(0.05, 0.8),
    alpha=hs.floats(25.0, 70.0),
    P0=hs.floats(0.0, 100.0),
    rolling=hs.floats(0.001, 0.5),
)
# hypothesis found it: both simplex runs of one programme (Coulomb cones, rolling) ended without
# an answer under HiGHS 1.16, and the envelope raised; the interior point answers it
@example(mu=0.18359375, sigma=0.546875, alpha=48.5, P0=0.0, rolling=0.5)
# hypothesis found it: a subnormal overweight, divided by the load, was refused as out of range
@example(mu=1.0, sigma=0.5, alpha=25.0, P0=2.225073858507203e-309, rolling=0.5)
def test_more_constraints_never_widen_the_envelope(
    mu: float, sigma: float, alpha: float, P0: float, rolling: float
) -> None:
    base = dict(grains=6, mu_max=mu, sigma_max=sigma, alpha_deg=alpha, P0=P0)
    for cones in ("paper", "coulomb"):
        free = _env(**base, cones=cones)
        roll = _env(**base, cones=cones, torque=True, rolling=rolling)
        rigid = _env(**base, cones=cones, torque=True)
        _inside(roll, free)  # rolling envelope within the one without moment balance
        _inside(rigid, roll)  # and containing the rigid one (R = 0)
        _inside(rigid, free)
    _inside(_env(**base, torque=True), _env(**base, cones="coulomb", torque=True))


def test_rolling_at_both_bounds_is_not_enough_either() -> None:
    """R >= max(mu_max, sigma_max) does not give back the envelope without moment balance in
    general (a counterexample hypothesis found); a larger R does, in this column."""
    base = dict(grains=6, mu_max=1.0, sigma_max=0.25, alpha_deg=20.0, P0=0.0, cones="coulomb")
    free = _env(**base)
    at_bounds = _env(**base, torque=True, rolling=1.0)
    assert at_bounds.lower[1] > free.lower[1] + 0.1  # 11.609 g against 11.499 g
    _inside(at_bounds, free)
    larger = _env(**base, torque=True, rolling=2.0)
    np.testing.assert_allclose(larger.lower, free.lower, rtol=1e-8, atol=1e-8)


def test_rolling_at_mu_max_alone_is_not_enough() -> None:
    base = dict(grains=8, mu_max=0.096, sigma_max=0.499, alpha_deg=45.3, P0=6.2)
    free, roll = _env(**base), _env(**base, torque=True, rolling=0.096)
    assert free.lower[-1] == pytest.approx(13.65, abs=5e-3)
    assert roll.lower[-1] == pytest.approx(25.30, abs=5e-3)
    deep = _env(**{**base, "grains": 50}, torque=True, rolling=0.096)  # the README's 50 grains
    assert deep.lower[-1] == pytest.approx(25.76, abs=5e-3)


def test_rolling_02_is_not_enough_without_overweight() -> None:
    """The issue's counterexample: mu = 0.65 without overweight, R = 0.2, 10-18 % off at
    most; the README says where: 12.5 % and 3.1 % at the top two contacts, none below (and
    with Fig. 4's overweight none anywhere)."""
    free = _env(grains=50, P0=0.0)
    roll = _env(grains=50, P0=0.0, torque=True, rolling=0.2)
    gap = roll.lower / free.lower - 1
    assert 0.10 <= np.max(gap) <= 0.18
    assert gap[:2] == pytest.approx([0.125, 0.031], abs=5e-4)
    np.testing.assert_allclose(gap[2:], 0.0, atol=1e-8)
    loaded = _env(grains=50, torque=True, rolling=0.2)
    np.testing.assert_allclose(loaded.lower, _env(grains=50).lower, rtol=1e-8)


# --- the two sweeps in two processes, progress ------------------------------------------


def test_sweeps_in_two_processes_give_the_same_envelope_and_progress() -> None:
    prob = _build(grains=40, torque=True, cones="coulomb")
    seen: list[int] = []
    with process_pool(1) as pool:
        assert pool is not None
        a = envelope(prob, executor=pool, progress=seen.append)
    b = envelope(prob)
    assert sum(seen) == 2 * prob.grains
    np.testing.assert_array_equal(a.lower, b.lower)
    np.testing.assert_array_equal(a.upper, b.upper)
    assert a.status_max == b.status_max


def test_witness_of_an_unbounded_maximum_is_refused() -> None:
    from mumodel.numeric.errors import InadmissibleError

    prob = dataclasses.replace(_build(grains=4, cones="coulomb"))
    with pytest.raises(InadmissibleError, match="unbounded"):
        witness(prob, 2, "max")


def test_a_minimum_a_hair_below_zero_is_the_bound_zero_not_tension() -> None:
    """Near 90 degrees with Coulomb cones and rolling, HiGHS's minima were -3e-12 g and -2e-13
    g: within its tolerance of the constraint P >= 0, reported as 0 (not -0)."""
    prob = StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25, P0=80.8,
                               alpha_deg=89.9999999999999, torque=True, cones="coulomb",
                               rolling=100.0)  # fmt: skip
    lower = envelope(prob).lower
    assert lower.tolist() == [0.0, 0.0, 0.0]
    assert not np.any(np.signbit(lower))


@pytest.mark.parametrize("k", [1e-7, 1e-6])
def test_a_minimum_that_needs_the_cap_stays_at_most_whatever_the_solvers_error(
    monkeypatch: pytest.MonkeyPatch, k: float
) -> None:
    # min x0 subject to x0 + k x1 = 10, x1 capped at 1e6: the minimum falls with the cap
    # (10 - k 1e6), so it is at_most, even when HiGHS's optimum carries an error large
    # enough (violation 1e-11 of forces near 1e6) that the cap is asked about again
    from scipy.sparse import csr_matrix

    from mumodel.numeric import envelope_lp

    lp = envelope_lp.Programmes(
        csr_matrix(np.array([[1.0, k]])), np.array([10.0]), csr_matrix((0, 2)), np.zeros(0),
        np.array([0.0, 0.0]), np.array([np.inf, 1e6]),
    )  # fmt: skip
    solve_cost = envelope_lp.Programmes.solve_cost

    def rough(self: envelope_lp.Programmes, cost: np.ndarray, what: str) -> envelope_lp.Solution:
        return dataclasses.replace(solve_cost(self, cost, what), violation=1e-11)

    monkeypatch.setattr(envelope_lp.Programmes, "solve_cost", rough)
    status, x, _ = envelope_lp.extreme(lp, 0, 1.0, np.array([1]), np.array([0.0, 1.0]), "x0")
    assert status == "at_most"
    assert x[0] == pytest.approx(10 - k * 1e6)
