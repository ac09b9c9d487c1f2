"""Hypothesis property tests over the admissible parameter space.

Admissible here: 0 <= mu < tan(alpha) (no wall pulls), 0 <= sigma < eta of the contact above
(the closed form's products stay positive), masses > 0, overweight >= 0.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from mumodel.numeric.packing import Packing
from mumodel.numeric.solvers import solve, solve_P


@st.composite
def packings(draw: st.DrawFn) -> Packing:
    n = draw(st.integers(1, 40))
    alpha = draw(st.floats(math.radians(15), math.radians(80)))
    tan_a = math.tan(alpha)
    frac = draw(st.lists(st.floats(0.0, 0.95), min_size=n, max_size=n))
    mu = np.array(frac) * tan_a
    sigma = np.array(draw(st.lists(st.floats(0.0, 0.9), min_size=n, max_size=n)))
    m = np.array(draw(st.lists(st.floats(0.1, 50.0), min_size=n, max_size=n)))
    p0 = draw(st.floats(0.0, 500.0))
    top = draw(st.floats(0.0, 0.95)) * tan_a
    return Packing.from_arrays(mu=mu, sigma=sigma, alpha=alpha, m=m, P0=p0, top_mu=top)


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    scale = np.maximum(np.abs(b), 1e-12 * np.abs(b).max() + 1e-300)
    return float(np.max(np.abs(a - b) / scale))


@given(packings())
def test_iterative_equals_linear(p: Packing) -> None:
    assert _rel(solve_P(p, "iterative"), solve_P(p, "linear")) < 1e-9


@given(packings())
def test_iterative_equals_mpmath(p: Packing) -> None:
    assert _rel(solve_P(p, "iterative"), solve_P(p, "mpmath")) < 1e-9


@given(packings())
def test_closed_equals_iterative_where_defined(p: Packing) -> None:
    from mumodel.numeric.errors import ParameterError

    try:
        closed = solve_P(p, "closed")
    except ParameterError:
        return  # a product factor t_n <= 0: outside the closed form's domain
    assert _rel(closed, solve_P(p, "iterative")) < 1e-9


@given(packings())
def test_wall_forces_compressive_when_mu_below_tan_alpha(p: Packing) -> None:
    """mu < tan(alpha) everywhere and all P >= 0 imply N >= 0 (N = sum of vartheta P)."""
    r = solve(p)
    if np.all(r.P >= 0):
        assert np.all(-1e-9 * max(1.0, float(np.abs(r.P).max())) <= r.N)


@given(packings(), st.floats(1.5, 4.0))
def test_linear_in_masses_and_overweight(p: Packing, factor: float) -> None:
    """Eq. 2 is linear: scaling all masses and P0 scales every force."""
    scaled = Packing.from_arrays(
        mu=p.mu,
        sigma=p.sigma,
        alpha=p.alpha,
        m=p.m * factor,
        P0=p.P0 * factor,
        top_mu=p.top_mu,
        top_alpha=p.top_alpha,
    )
    # normwise: a force that is a near-cancellation of larger terms (a contact close to
    # tension) has no small elementwise relative error, linear or not
    a, b = solve_P(scaled) / factor, solve_P(p)
    assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max()


@given(packings())
def test_global_vertical_balance_property(p: Packing) -> None:
    from mumodel.numeric import _kernels as kern

    r = solve(p, "linear")
    top = kern.theta(p.top_mu, p.top_alpha) * p.P0
    lhs = np.cumsum(p.m, axis=1) + top[:, None]
    rhs = r.vertical + np.cumsum(p.sigma * r.N, axis=1)
    np.testing.assert_allclose(lhs, rhs, rtol=1e-9, atol=1e-9)
