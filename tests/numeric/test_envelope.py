"""Envelopes of the full static problem against independent paths.

* paper cones: the envelope equals the extremes over all corner profiles (mu_i in {0, mu_max},
  sigma_i in {0, sigma_max}, and the top contact's mu in {0, mu_max}) computed with the existing
  mu-model solvers: an LP optimum is a vertex of the polytope, and at a vertex every tangential
  force sits on one face of its cone;
* rolling resistance R = 0 equals the moment balance alone, a large R equals no moment balance;
* constraints only shrink the envelope;
* every mu-model solution with coefficients in the bounds lies inside the envelope (hypothesis).
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from mumodel.numeric.envelope import (
    Envelope,
    StaticProblem,
    envelope,
    linear_system,
    witness,
)
from mumodel.numeric.errors import InadmissibleError, ParameterError
from mumodel.numeric.packing import Packing
from mumodel.numeric.solvers import solve


def _corner_extremes(
    n: int, mu_max: float, sigma_max: float, P0: float, alpha_deg: float
) -> tuple[np.ndarray, np.ndarray]:
    """Min and max of P over all 2 * 4^n corner profiles, by the iterative mu-model solver."""
    corners = np.array(list(itertools.product((0.0, 1.0), repeat=2 * n + 1)))
    mu = corners[:, :n] * mu_max
    sigma = corners[:, n : 2 * n] * sigma_max
    top = corners[:, 2 * n] * mu_max
    p = Packing.from_arrays(
        mu=mu, sigma=sigma, alpha=math.radians(alpha_deg), m=10.0, P0=P0, top_mu=top,
        top_alpha=math.radians(alpha_deg),
    )  # fmt: skip
    res = solve(p, "iterative")
    assert res.admissible
    return res.P.min(axis=0), res.P.max(axis=0)


@pytest.mark.parametrize(
    ("n", "mu_max", "sigma_max", "P0", "alpha_deg"),
    [(1, 0.65, 0.25, 80.8, 45.0), (3, 0.65, 0.25, 0.0, 45.0), (4, 0.4, 0.5, 30.0, 60.0),
     (6, 0.65, 0.25, 80.8, 45.0)],
)  # fmt: skip
def test_paper_cones_equal_corner_profiles(
    n: int, mu_max: float, sigma_max: float, P0: float, alpha_deg: float
) -> None:
    lo, hi = _corner_extremes(n, mu_max, sigma_max, P0, alpha_deg)
    env = envelope(
        StaticProblem.build(grains=n, mu_max=mu_max, sigma_max=sigma_max, P0=P0,
                            alpha_deg=alpha_deg)
    )  # fmt: skip
    np.testing.assert_allclose(env.lower, lo, rtol=1e-9)
    np.testing.assert_allclose(env.upper, hi, rtol=1e-9)


def _env(**kw: object) -> Envelope:
    base: dict[str, object] = dict(grains=12, mu_max=0.65, sigma_max=0.25, P0=80.8)
    base.update(kw)
    return envelope(StaticProblem.build(**base))  # type: ignore[arg-type]


@pytest.mark.parametrize("cones", ["paper", "coulomb"])
def test_rolling_zero_is_the_moment_balance(cones: str) -> None:
    a, b = _env(cones=cones, torque=True), _env(cones=cones, torque=True, rolling=0.0)
    np.testing.assert_allclose(a.lower, b.lower, rtol=1e-9)
    assert a.status_max == b.status_max
    np.testing.assert_allclose(a.upper, b.upper, rtol=1e-9)


@pytest.mark.parametrize("cones", ["paper", "coulomb"])
def test_large_rolling_is_no_moment_balance(cones: str) -> None:
    a, b = _env(cones=cones), _env(cones=cones, torque=True, rolling=10.0)
    np.testing.assert_allclose(a.lower, b.lower, rtol=1e-9, atol=1e-9)
    assert a.status_max == b.status_max
    np.testing.assert_allclose(a.upper, b.upper, rtol=1e-9)


def _inside(inner: Envelope, outer: Envelope) -> None:
    tol = 1e-9 * (1 + np.abs(inner.lower))
    assert np.all(outer.lower <= inner.lower + tol)
    for i in range(len(inner.upper)):
        if outer.status_max[i] == "unbounded":
            continue
        assert inner.status_max[i] == "optimal"
        assert inner.upper[i] <= outer.upper[i] * (1 + 1e-9)


def test_envelope_shrinks_as_constraints_are_added() -> None:
    free = _env(cones="coulomb")
    paper = _env()
    chain = [_env(torque=True, rolling=r) for r in (1.0, 0.05, 0.02, 0.0)]
    _inside(paper, free)
    _inside(chain[0], paper)
    for outer, inner in itertools.pairwise(chain):
        _inside(inner, outer)
    _inside(_env(cones="coulomb", torque=True), free)
    _inside(_env(torque=True), _env(cones="coulomb", torque=True))


ENV8 = envelope(StaticProblem.build(grains=8, mu_max=0.65, sigma_max=0.25, P0=80.8))


@settings(max_examples=60, deadline=None)
@given(
    mu=hs.lists(hs.floats(0.0, 0.65), min_size=8, max_size=8),
    sigma=hs.lists(hs.floats(0.0, 0.25), min_size=8, max_size=8),
    top=hs.floats(0.0, 0.65),
)
def test_every_mu_model_solution_is_inside(mu: list[float], sigma: list[float], top: float) -> None:
    p = Packing.from_arrays(mu=mu, sigma=sigma, alpha=math.pi / 4, m=10.0, P0=80.8, top_mu=top)
    P = solve(p, "iterative").P[0]
    assert np.all(ENV8.lower <= P * (1 + 1e-9) + 1e-9)
    assert np.all(ENV8.upper * (1 + 1e-9) + 1e-9 >= P)


def test_witness_attains_the_minimum_and_balances() -> None:
    prob = StaticProblem.build(grains=10, mu_max=0.65, sigma_max=0.25, P0=80.8, torque=True,
                               rolling=0.03)  # fmt: skip
    env = envelope(prob)
    w = witness(prob, 7)
    assert w.P[7] == pytest.approx(env.lower[7], rel=1e-9)
    assert w.residual < 1e-9
    # balances recomputed from the printed configuration (the moment with couples)
    Fp = np.r_[w.F_top, w.F[:-1]]
    Cp = np.r_[w.C_top, w.C[:-1]]
    np.testing.assert_allclose(w.F - Fp - w.W + w.C + Cp + w.Cw, 0, atol=1e-9)
    assert np.all(np.abs(w.C) <= 0.03 * w.P * (1 + 1e-9) + 1e-12)
    assert np.all((w.F >= -1e-12) & (w.F <= 0.65 * w.P * (1 + 1e-9) + 1e-12))


def test_coulomb_maxima_are_unbounded_without_moment_balance() -> None:
    env = _env(cones="coulomb")
    assert set(env.status_max) == {"unbounded"}
    assert np.all(np.isnan(env.upper))
    assert env.as_dict()["max"] == [None] * 12


def test_frictionless_configuration_is_always_admissible() -> None:
    """Why valid input is never infeasible: F = W = 0 balances every grain with P, N >= 0."""
    prob = StaticProblem.build(grains=4, mu_max=0.0, sigma_max=0.0, P0=5.0, torque=True,
                               cones="coulomb", rolling=0.0)  # fmt: skip
    env = envelope(prob)
    # equal angles, no friction: P_i cos a = P_{i-1} cos a + m_i
    P = 5.0 + 10.0 * np.arange(1, 5) / math.cos(math.pi / 4)
    np.testing.assert_allclose(env.lower, env.upper, rtol=1e-9)
    np.testing.assert_allclose(env.lower, P, rtol=1e-9)


def test_infeasible_problem_names_the_first_contact(monkeypatch: pytest.MonkeyPatch) -> None:
    """A (hand-built, invalid) negative wall bound forces N = W = 0; grain 0 cannot stand.
    Validation refuses such a problem, so it is switched off to reach the solver's report."""
    import mumodel.numeric.envelope as module

    monkeypatch.setattr(module, "check_static_problem", lambda problem, cones: None)
    good = StaticProblem.build(grains=3, mu_max=0.3, sigma_max=0.2)
    bad = dataclasses.replace(
        good, column=dataclasses.replace(good.column, sigma=np.array([[-0.1, 0.2, 0.2]]))
    )
    with pytest.raises(InadmissibleError, match=r"contact \(0,1\)"):
        envelope(bad)


@pytest.mark.parametrize(
    "kw",
    [dict(mu_max=-0.1), dict(mu_max=math.nan), dict(sigma_max=-1.0), dict(rolling=-0.1),
     dict(rolling=0.1, torque=False), dict(grains=0), dict(grains=2001), dict(cones="x")],
)  # fmt: skip
def test_bad_parameters(kw: dict[str, object]) -> None:
    base: dict[str, object] = dict(grains=3, mu_max=0.5, sigma_max=0.2, torque=True)
    base.update(kw)
    with pytest.raises(ParameterError):
        StaticProblem.build(**base)  # type: ignore[arg-type]


_COLUMN = {"alpha": "alpha", "mass": "m", "mu_max": "mu", "sigma_max": "sigma",
           "top_alpha": "top_alpha", "top_mu_max": "top_mu", "P0": "P0"}  # fmt: skip


def _fields(**change: object) -> dict[str, object]:
    """The fields of a good problem with ``change``; the column's arrays by the names of the
    problem's properties, one configuration."""
    good = StaticProblem.build(grains=3, mu_max=0.3, sigma_max=0.2, torque=True)
    fields = {f: getattr(good, f) for f in StaticProblem.__dataclass_fields__}
    fields.update((k, v) for k, v in change.items() if k not in _COLUMN)
    column = {_COLUMN[k]: np.asarray(v)[None] for k, v in change.items() if k in _COLUMN}
    fields["column"] = dataclasses.replace(good.column, **column)
    return fields


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"cones": "x"}, "cones must be one of paper, coulomb (got 'x')"),
        ({"rolling": 0.1, "torque": False}, "rolling needs the moment balance (torque=True)"),
        ({"rolling": -0.1}, "rolling must lie in [0, 100] (got -0.1)"),
        ({"sigma_max": np.array([-0.1, 0.2, 0.2])}, "sigma_max must lie in [0, 100] (got -0.1 "
                                                    "at grain 0)"),
        ({"mu_max": np.array([0.3, 0.3])}, "mu_max has 2 values; alpha has 3"),
        ({"mass": np.array([10.0, math.nan, 10.0])}, "mass must lie in [1e-300, 1e+300] g"),
        ({"alpha": np.full(3, math.pi / 2)}, "alpha must lie in [1e-06, 90) degrees"),
        ({"top_alpha": 0.0}, "top_alpha must lie in [1e-06, 90) degrees"),
        ({"top_mu_max": 1e15}, "top_mu_max must lie in [0, 100] (got 1e+15)"),
        ({"P0": -1.0}, "P0 must lie in [0, 1e+300] g (got -1)"),
        ({"P0": 1e299}, "P0 + the grains' masses must be at most 1e+294 g"),
        ({"alpha": np.zeros((3, 1))}, "alpha must be one-dimensional"),
    ],
)  # fmt: skip
def test_a_problem_built_directly_is_validated(change: dict[str, object], message: str) -> None:
    """The dataclass itself validates (not only ``build``): the API refuses what the CLI does."""
    with pytest.raises(ParameterError) as exc:
        StaticProblem(**_fields(**change))  # type: ignore[arg-type]
    assert message in str(exc.value)


def test_system_layout_counts() -> None:
    s = linear_system(StaticProblem.build(grains=5, mu_max=0.5, sigma_max=0.2, torque=True,
                                          rolling=0.1))  # fmt: skip
    assert s.a_eq.shape == (15, 4 * 5 + 1 + 2 * 5 + 1)


def test_the_load_is_the_overweight_and_the_grains_weight() -> None:
    prob = StaticProblem.build(grains=7, mu_max=0.65, sigma_max=0.25, P0=80.8, mass=10.0)
    assert prob.load == pytest.approx(80.8 + 7 * 10.0, rel=1e-15)
