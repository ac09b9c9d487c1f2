"""The hit-and-run sampler alone, on polytopes whose marginals are known exactly."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from mumodel.numeric.sampling.chains import extend_chains, start_chains
from mumodel.numeric.sampling.polytope import Polytope, UnboundedError, chart


def _draws(
    poly: Polytope, seed: int, chains: int = 4, draws: int = 2000, thin: int = 4
) -> np.ndarray:
    ch = chart(poly)
    states = start_chains(ch, seed, chains, warm_up_steps=4000, workers=1)
    _, ys = extend_chains(ch, states, draws, thin, workers=1)
    return ch.point(ys.reshape(-1, ch.dimension))


def _simplex(n: int) -> Polytope:
    return Polytope(np.ones((1, n)), np.array([float(n)]), np.zeros((0, n)), np.zeros(0),
                    np.zeros(n), np.full(n, np.inf))  # fmt: skip


def test_simplex_marginal_is_beta_one_n_minus_one() -> None:
    # uniform on {x >= 0, sum x = n}: x_1 / n ~ Beta(1, n - 1) (the Dirichlet(1, ..., 1) law)
    n = 6
    x = _draws(_simplex(n), seed=11)
    assert np.allclose(x.sum(axis=1), n, rtol=0, atol=1e-9)
    sub = x[::8, 0] / n  # about 1000 draws, thinned further so that they are nearly independent
    assert stats.kstest(sub, stats.beta(1, n - 1).cdf).pvalue > 1e-3
    assert stats.kstest(sub, stats.uniform.cdf).pvalue < 1e-6  # the test tells laws apart


def test_box_marginals_are_uniform() -> None:
    hi = np.array([1.0, 3.0, 0.5])
    box = Polytope(np.zeros((0, 3)), np.zeros(0), np.zeros((0, 3)), np.zeros(0), np.zeros(3), hi)
    x = _draws(box, seed=5)
    assert np.all((x >= 0) & (x <= hi))
    for j in range(3):
        assert stats.kstest(x[::8, j] / hi[j], stats.uniform.cdf).pvalue > 1e-3


def test_a_polytope_with_a_ray_is_refused() -> None:
    # {x >= 0, x_1 - x_2 = 0}: unbounded along (1, 1)
    poly = Polytope(np.array([[1.0, -1.0]]), np.zeros(1), np.zeros((0, 2)), np.zeros(0),
                    np.zeros(2), np.full(2, np.inf))  # fmt: skip
    with pytest.raises(UnboundedError, match="unbounded"):
        chart(poly)


def test_inequalities_that_always_hold_with_equality_lower_the_dimension() -> None:
    # x_1 <= 0 and x_1 >= 0 written as inequalities: the square [0, 1]^2 of (x_2, x_3)
    a_ub = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    poly = Polytope(np.zeros((0, 3)), np.zeros(0), a_ub, np.zeros(2), np.full(3, -1.0),
                    np.ones(3))  # fmt: skip
    ch = chart(poly)
    assert (ch.dimension, ch.rank) == (2, 1)
    x = _draws(poly, seed=2, draws=500)
    assert np.abs(x[:, 0]).max() < 1e-12
    assert stats.kstest((x[::4, 1] + 1) / 2, stats.uniform.cdf).pvalue > 1e-3


def test_a_chain_does_not_depend_on_how_its_steps_are_split() -> None:
    ch = chart(_simplex(4))
    one = start_chains(ch, 9, 2, warm_up_steps=1000, workers=1)
    _, whole = extend_chains(ch, one, 300, 3, workers=1)
    two = start_chains(ch, 9, 2, warm_up_steps=1000, workers=1)
    two, a = extend_chains(ch, two, 100, 3, workers=1)
    _, b = extend_chains(ch, two, 200, 3, workers=2)
    assert np.array_equal(np.concatenate([a, b], axis=1), whole)


def test_a_thin_box_with_no_row_held_with_equality_is_sampled_in_full_dimension() -> None:
    """[0, 1000] x [0, 1e-7]: the Chebyshev radius is below the thinness threshold (relative
    to the largest bound) while no row is tight within its own tolerance; the chart keeps
    both dimensions, its frame's origin interior, and draws stay in the box."""
    box = Polytope(np.zeros((0, 2)), np.zeros(0), np.zeros((0, 2)), np.zeros(0),
                   np.zeros(2), np.array([1000.0, 1e-7]))  # fmt: skip
    ch = chart(box)
    assert ch.dimension == 2
    assert np.all(ch.frame.h > 0)
    x = _draws(box, seed=2, chains=2, draws=200)
    assert np.all((x >= 0) & (x <= np.array([1000.0, 1e-7]) * (1 + 1e-12)))
