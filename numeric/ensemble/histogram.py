"""Fixed-bin histograms per depth for ensemble quantiles, with a memory budget for the bins.

Each depth ``i`` gets ``bins`` equal bins over ``[Lo_i, Hi_i]`` (:mod:`.bounds`, widened by a
rounding margin), a range that provably holds every value, so no value is ever clipped.
The number of bins is the one asked for, reduced when needed so that the counters of one
worker stay within :data:`COUNTER_BUDGET` (``bins * grains`` 32-bit counters).  A quantile is
read off by linear interpolation inside its bin: it lies within one bin width of the exact
order statistic, and that width is reported per depth as the resolution.

Examples
--------
>>> histogram_bins(2048, 1000), histogram_bins(2048, 100_000)
(2048, 41)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = ["COUNTER_BUDGET", "DEFAULT_BINS", "Histogram", "histogram_bins"]

Array = NDArray[np.float64]

DEFAULT_BINS = 2048
"""Histogram bins per depth asked for by default."""

COUNTER_BUDGET = 2**22
"""Counters per worker (``bins * grains``): 16 MiB of 32-bit counters."""


def histogram_bins(requested: int, grains: int) -> int:
    """The bins used: ``requested``, at most ``COUNTER_BUDGET // grains``, at least 2."""
    return max(2, min(int(requested), COUNTER_BUDGET // int(grains)))


class Histogram:
    """Bin edges per depth over ``[lo_i, hi_i]`` and the read-out of quantiles from counts.

    Value ``y`` at depth ``i`` falls in bin ``floor(y * inv_i - shift_i)`` with
    ``inv_i = 1 / width_i`` and ``shift_i = lo_i * inv_i``; the sweep adds the row offset of
    the flat counters in floating point inside tiles that always start at multiples of
    ``TILE_ROWS`` contacts, so the assignment never depends on the chunk size.
    """

    def __init__(self, lo: Array, hi: Array, bins: int) -> None:
        pad = 1e-9 * np.maximum(np.abs(hi), 1.0)
        self.lo = lo - pad
        self.hi = hi + pad
        width = (self.hi - self.lo) / bins
        self.width = np.where(width > 0, width, 1e-300)
        self.inv = 1.0 / self.width
        self.shift = self.lo * self.inv
        self.bins = int(bins)
        self.grains = int(lo.shape[0])

    def new_counts(self) -> NDArray[np.int32]:
        """Zeroed counters for one worker (flat, depth-major)."""
        return np.zeros(self.grains * self.bins, dtype=np.int32)

    def quantiles(
        self,
        counts: NDArray[np.int64],
        levels: Sequence[float],
        total: int,
        vmin: Array,
        vmax: Array,
    ) -> Array:
        """Quantiles per level and depth (linear interpolation of the rank inside a bin)."""
        n = self.grains
        c2 = counts.reshape(n, self.bins)
        cum = np.cumsum(c2, axis=1)
        out = np.empty((len(levels), n))
        rows = np.arange(n)
        for j, q in enumerate(levels):
            r = q * (total - 1) + 0.5  # rank of the (fractional) order statistic
            b = np.minimum(np.sum(cum <= r, axis=1), self.bins - 1)
            c = c2[rows, b]
            before = cum[rows, b] - c
            frac = np.where(c > 0, (r - before) / np.maximum(c, 1), 0.5)
            out[j] = np.clip(self.lo + self.width * (b + frac), vmin, vmax)
        return out
