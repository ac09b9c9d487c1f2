"""Ensembles: chunk independence, draws, statistics against independent computations."""

from __future__ import annotations

import math
import tracemalloc

import numpy as np
import pytest
from bench_cases import baseline_numpy

from mumodel.numeric.ensemble import (
    BLOCK,
    draw_packings,
    ensemble_packing,
    ensemble_stats,
    histogram_bounds,
)
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.packing import Packing
from mumodel.numeric.solvers import solve

A45 = math.pi / 4
MU = (0.63, 0.73)  # Sec. 2 of the paper (Fig. 2)
SG = (0.25, 0.27)


def _linear_reference(k: int, n: int, seed: int, **kw: float) -> np.ndarray:
    """P of the same draws from the full 2N linear system (an independent solver)."""
    mu, sigma = draw_packings(k, n, kw.get("mu", MU), kw.get("sg", SG), seed)  # type: ignore[arg-type]
    p = Packing.from_arrays(mu=mu, sigma=sigma, alpha=A45, m=10.0, P0=kw.get("P0", 0.0))
    return solve(p, "linear").P


def test_chunk_size_does_not_change_results() -> None:
    k, n = 4 * BLOCK + 37, 20
    runs = [
        ensemble_stats(k, n, MU, SG, A45, 10.0, seed=11, chunk=c)
        for c in (None, 1, BLOCK, 2 * BLOCK, 10 * BLOCK)
    ]
    ref = runs[0]
    for r in runs[1:]:
        np.testing.assert_allclose(r.mean, ref.mean, rtol=1e-13, atol=0)
        np.testing.assert_allclose(r.std, ref.std, rtol=1e-10, atol=0)
        np.testing.assert_array_equal(r.minimum, ref.minimum)
        np.testing.assert_array_equal(r.maximum, ref.maximum)
        np.testing.assert_array_equal(r.quantiles, ref.quantiles)


def test_chunk_size_does_not_change_histogram_quantiles() -> None:
    k, n = 3 * BLOCK + 5, 15
    a, b = (
        ensemble_stats(k, n, MU, SG, A45, 10.0, seed=4, chunk=c, quantile_method="histogram")
        for c in (BLOCK, 4 * BLOCK)
    )
    assert a.quantile_method == b.quantile_method == "histogram"
    np.testing.assert_array_equal(a.quantiles, b.quantiles)


def test_draws_do_not_depend_on_the_number_of_configurations() -> None:
    mu_a, sg_a = draw_packings(300, 7, MU, SG, seed=5)
    mu_b, sg_b = draw_packings(900, 7, MU, SG, seed=5)
    np.testing.assert_array_equal(mu_a, mu_b[:300])
    np.testing.assert_array_equal(sg_a, sg_b[:300])
    assert not np.array_equal(draw_packings(300, 7, MU, SG, seed=6)[0], mu_a)


def test_draws_are_uniform_in_the_ranges() -> None:
    mu, sigma = draw_packings(2000, 50, MU, SG, seed=0)
    assert mu.min() >= MU[0]
    assert mu.max() <= MU[1]
    assert sigma.min() >= SG[0]
    assert sigma.max() <= SG[1]
    # 10^5 uniform draws: the mean is within 4 standard errors of the midpoint
    se = (MU[1] - MU[0]) / math.sqrt(12 * mu.size)
    assert abs(mu.mean() - 0.68) < 4 * se
    # mu and sigma are independent draws (correlation of 10^5 pairs near 0)
    assert abs(np.corrcoef(mu.ravel(), sigma.ravel())[0, 1]) < 0.02


def test_mean_std_quantiles_match_the_linear_solver_on_the_same_draws() -> None:
    k, n = 300, 30
    P = _linear_reference(k, n, seed=9)
    st = ensemble_stats(k, n, MU, SG, A45, 10.0, seed=9, quantiles=(0.05, 0.5, 0.95))
    assert st.quantile_method == "exact"
    np.testing.assert_allclose(st.mean, P.mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(st.std, P.std(axis=0), rtol=1e-9)
    np.testing.assert_allclose(st.quantiles, np.quantile(P, (0.05, 0.5, 0.95), axis=0), rtol=1e-12)
    np.testing.assert_allclose(st.minimum, P.min(axis=0), rtol=1e-12)
    np.testing.assert_allclose(st.filled_mass, 10.0 * np.arange(1, n + 1))


def test_overweight_and_vertical_load_match_the_linear_solver() -> None:
    k, n = 100, 12
    mu, sigma = draw_packings(k, n, MU, SG, seed=3)
    res = solve(Packing.from_arrays(mu=mu, sigma=sigma, alpha=A45, m=10.0, P0=80.8), "linear")
    st = ensemble_stats(k, n, MU, SG, A45, 10.0, 3, overweight=80.8, convention="vertical")
    np.testing.assert_allclose(st.mean, res.vertical.mean(axis=0), rtol=1e-12)


def test_ensemble_packing_is_the_same_ensemble() -> None:
    p = ensemble_packing(50, 6, MU, SG, A45, 10.0, seed=2)
    st = ensemble_stats(50, 6, MU, SG, A45, 10.0, seed=2)
    np.testing.assert_allclose(solve(p, "closed").P.mean(axis=0), st.mean, rtol=1e-12)


def test_histogram_quantiles_within_one_bin_of_exact() -> None:
    k, n = 3000, 40
    P = _linear_reference(k, n, seed=1)
    levels = (0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99)
    st = ensemble_stats(
        k, n, MU, SG, A45, 10.0, 1, quantiles=levels, quantile_method="histogram", bins=64
    )
    exact = np.quantile(P, levels, axis=0)
    err = np.abs(st.quantiles - exact)
    assert np.all(err <= st.quantile_resolution[None, :])
    # coarse bins, so the check has teeth: the resolution is well above rounding
    assert st.quantile_resolution.min() > 1e-3


def test_histogram_bounds_contain_every_packing() -> None:
    mu_r, sg_r = (0.0, 0.9), (0.0, 0.4)
    k, n = 500, 60
    P = _linear_reference(k, n, seed=8, mu=mu_r, sg=sg_r)  # type: ignore[arg-type]
    lo, hi = histogram_bounds(n, mu_r, sg_r, A45, 10.0)
    assert np.all(lo * (1 - 1e-12) <= P)
    assert np.all(hi * (1 + 1e-12) >= P)


def test_baseline_computes_the_same_statistics() -> None:
    a = baseline_numpy(400, 25, MU, SG, A45, 10.0, 13)
    b = ensemble_stats(400, 25, MU, SG, A45, 10.0, 13)
    np.testing.assert_allclose(a.mean, b.mean, rtol=1e-12)
    np.testing.assert_allclose(a.std, b.std, rtol=1e-9)
    np.testing.assert_allclose(a.quantiles, b.quantiles, rtol=1e-12)


def test_memory_does_not_grow_with_configurations() -> None:
    k, n = 100_000, 100
    full_array = k * n * 8  # 80 MB: the baseline holds several arrays of this size
    tracemalloc.start()
    try:
        ensemble_stats(k, n, MU, SG, A45, 10.0, 0, quantile_method="histogram", bins=256)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < full_array / 4, f"peak {peak} bytes vs {full_array} for one K x N array"


def test_progress_reports_every_chunk() -> None:
    calls: list[tuple[int, int]] = []
    ensemble_stats(
        3 * BLOCK, 5, MU, SG, A45, 10.0, 0, chunk=BLOCK, progress=lambda d, t: calls.append((d, t))
    )
    assert calls == [(BLOCK, 3 * BLOCK), (2 * BLOCK, 3 * BLOCK), (3 * BLOCK, 3 * BLOCK)]


def test_one_configuration_has_zero_spread() -> None:
    st = ensemble_stats(1, 4, MU, SG, A45, 10.0, 0)
    assert np.all(st.std == 0)
    np.testing.assert_allclose(st.mean, _linear_reference(1, 4, 0)[0], rtol=1e-12)


def test_degenerate_ranges_give_the_homogeneous_packing() -> None:
    st = ensemble_stats(10, 50, (0.65, 0.65), (0.25, 0.25), A45, 10.0, 0)
    ref = solve(Packing.homogeneous(grains=50, mu=0.65, sigma=0.25), "mpmath").P[0]
    np.testing.assert_allclose(st.mean, ref, rtol=1e-12)
    np.testing.assert_allclose(st.std, 0, atol=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"configs": 0}, "configs must be an integer from 1 to 2147483647"),
        ({"grains": -1}, "grains must be an integer from 1 to 1000000"),
        ({"seed": -1}, "seed must be an integer from 0 to 2**128 - 1"),
        ({"mu_range": (0.7, 0.6)}, "mu range needs LO <= HI"),
        ({"mu_range": (-0.1, 0.6)}, "mu range LO must be >= 0"),
        ({"mu_range": (0.5, math.nan)}, "mu range must be a finite number (got nan)"),
        # strings and bools float() would take are not numbers
        ({"mu_range": ("0.6", "0.7")}, "mu range must be a number (got '0.6')"),
        ({"mass": "10"}, "mass must be a number (got '10')"),
        ({"overweight": True}, "overweight must be a number (got True)"),
        ({"mu_range": (0.5, 1.0)}, "mu range HI must be < tan(alpha)"),
        ({"sigma_range": (0.2, 5.0)}, "sigma range HI must be < eta(mu LO)"),
        ({"alpha_rad": math.pi / 2}, "alpha must lie in [1e-300, 90) degrees"),
        ({"mass": 0.0}, "mass must lie in [1e-300, 1e+300] g (got 0)"),
        ({"quantiles": (1.5,)}, "quantiles must lie in [0, 1]"),
        ({"convention": "x"}, "convention must be one of"),
        ({"quantile_method": "x"}, "quantile method must be one of"),
        ({"overweight": -1.0}, "overweight must be a finite number >= 0"),
    ],
)
def test_bad_input_is_one_line(kwargs: dict[str, object], message: str) -> None:
    args: dict[str, object] = {
        "configs": 10,
        "grains": 5,
        "mu_range": MU,
        "sigma_range": SG,
        "alpha_rad": A45,
        "mass": 10.0,
        "seed": 0,
    }
    args.update(kwargs)
    with pytest.raises(ParameterError) as exc:
        ensemble_stats(**args)  # type: ignore[arg-type]
    assert message in str(exc.value)
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize("mass", [1e-3, 1e-120, 1e-200])
def test_std_and_histogram_quantiles_follow_the_unit_of_mass(mass: float) -> None:
    # without an overweight P is linear in the grain mass: the draws' P at 10 g, times
    # mass / 10, is the reference (squares of deviations near 1e-200 g underflowed to 0, and
    # an absolute 1e-9 g margin put every value of light grains in one histogram bin)
    k, n = 400, 8
    P = _linear_reference(k, n, seed=6)
    scale = mass / 10.0  # applied after the statistics: numpy's own std underflows too
    exact = ensemble_stats(k, n, MU, SG, A45, mass, seed=6)
    np.testing.assert_allclose(exact.std, P.std(axis=0) * scale, rtol=1e-9)
    hist = ensemble_stats(k, n, MU, SG, A45, mass, 6, quantiles=(0.5,), quantile_method="histogram")
    median = np.quantile(P, 0.5, axis=0) * scale
    assert np.all(np.abs(hist.quantiles[0] - median) <= hist.quantile_resolution)
    assert np.all(hist.quantile_resolution < 1e-3 * median)
