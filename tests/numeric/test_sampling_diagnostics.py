"""Chain diagnostics at any force scale: the summary of forces near 1e300 or 1e-300 g is the
summary of the same draws near 1 g, scaled (every step is exact under a power of two)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mumodel.numeric.sampling.diagnostics import LEVELS, summarise
from mumodel.numeric.sampling.report import neighbour_correlation


def _draws() -> np.ndarray:
    rng = np.random.default_rng(3)
    return np.stack([rng.normal(1.0, 0.1, size=(4, 300)), rng.gamma(2.0, 0.2, size=(4, 300))])


@pytest.mark.parametrize("power", [995, -995])
def test_the_summary_of_scaled_draws_is_the_scaled_summary_bit_for_bit(power: int) -> None:
    base = summarise(_draws())
    scaled = summarise(np.ldexp(_draws(), power))  # about 1e299 and 1e-300
    for f in ("mean", "mean_mcse", "std", "std_mcse", "quantiles", "quantiles_mcse"):
        assert np.array_equal(np.ldexp(getattr(base, f), power), getattr(scaled, f)), f
    for f in ("rhat", "ess_bulk", "ess_tail"):
        assert np.array_equal(getattr(base, f), getattr(scaled, f)), f
    assert all(np.all(np.isfinite(v)) for v in dataclasses.astuple(scaled))


def test_neighbour_correlation_does_not_overflow_at_forces_near_1e300() -> None:
    pooled = _draws().reshape(2, -1)
    assert neighbour_correlation(pooled * 2.0**990) == neighbour_correlation(pooled)


def test_no_quantities_give_an_empty_summary_that_counts_as_met() -> None:
    s = summarise(np.zeros((0, 4, 10)))
    assert s.rhat.shape == (0,)
    assert s.quantiles.shape == (len(LEVELS), 0)
    assert s.converged
