"""Fixed-bin histograms per depth for ensemble quantiles, with a memory budget for the bins.

Each depth ``i`` gets ``bins`` equal bins covering ``[Lo_i, Hi_i]`` (:mod:`.bounds`, widened
by a rounding margin), a range that provably holds every value, so no value is ever clipped.
The number of bins is the one asked for, reduced when needed so that the counters of one
worker stay within :data:`COUNTER_BUDGET` (``bins * grains`` 32-bit counters).  A quantile is
read off by linear interpolation inside its bin: it lies within one bin width of the exact
order statistic, and that width is reported per depth as the resolution.

Bins are laid out on the shifted values ``z = (y - c_i) s_i`` the sweep forms for its sums
(``c_i`` the centre of depth ``i``, ``s_i`` 1 or ``1/c_i``), so their arguments are at most
a few ``bins`` in size: value ``y`` falls in bin ``k = round(z h_i) - q_i`` with
``h_i = 1/w_i`` (``w_i = (z(Hi_i) - z(Lo_i)) / (bins - 3/2)`` the bin width in ``z``) and
``q_i = round(z(Lo_i) h_i)``, so ``0 <= k < bins``.  The
rounding to an integer is one addition: ``z h_i + (M - q_i + r bins)`` with
``M = 1.5 * 2**52`` is a double in ``[2**52, 2**53)``, where doubles are the integers and
their bit patterns are consecutive, so the bits minus those of ``M`` are the flat counter
index ``k + r bins`` of row ``r``.  Only elementwise operations on one value decide its bin,
so the assignment never depends on the chunk, the tile or the worker.

Examples
--------
>>> histogram_bins(2048, 1000), histogram_bins(2048, 100_000)
(2048, 41)
>>> h = Histogram(np.array([1.0]), np.array([3.0]), 10, np.array([2.0]))
>>> z = np.array([-1.0, 0.0, 1.0])  # y = 1, 2, 3
>>> h.index(z, 0)
array([0, 4, 8])
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = ["COUNTER_BUDGET", "DEFAULT_BINS", "MAGIC", "Histogram", "histogram_bins"]

Array = NDArray[np.float64]

DEFAULT_BINS = 2048
"""Histogram bins per depth asked for by default."""

COUNTER_BUDGET = 2**22
"""Counters per worker (``bins * grains``): 16 MiB of 32-bit counters."""

MAGIC = 1.5 * 2**52
"""Added to a double of magnitude below ``2**51``, rounds it to an integer held in the low
bits of the sum's bit pattern."""

MAGIC_BITS = int(np.float64(MAGIC).view(np.int64))
"""The bit pattern of :data:`MAGIC` as an integer."""


def histogram_bins(requested: int, grains: int) -> int:
    """The bins used: ``requested``, at most ``COUNTER_BUDGET // grains``, at least 2."""
    return max(2, min(int(requested), COUNTER_BUDGET // int(grains)))


class Histogram:
    """Bins per depth over ``[lo_i, hi_i]`` in the shifted values, and quantiles from counts.

    Parameters
    ----------
    lo, hi : ndarray (N,)
        Bounds on every value per depth.
    bins : int
        Bins per depth (at least 2).
    center : ndarray (N,)
        The shift ``c_i`` of the sweep's ``z = (y - c_i) s_i``; within ``[lo_i, hi_i]``.
    scale : ndarray (N,), optional
        ``s_i`` (default 1).
    """

    def __init__(
        self, lo: Array, hi: Array, bins: int, center: Array, scale: Array | None = None
    ) -> None:
        # a margin relative to the values, so the bins follow the unit of mass (a floor of
        # 1e-9 g made every bin of grains of 1e-100 g one bin); the smallest normal number
        # keeps bounds of 0 apart
        pad = 1e-9 * np.maximum(np.maximum(np.abs(hi), np.abs(lo)), np.finfo(np.float64).tiny)
        self.lo = lo - pad
        self.hi = hi + pad
        self.bins = int(bins)
        self.grains = int(lo.shape[0])
        sc = np.ones_like(center) if scale is None else scale
        # the same operations as the sweep's z, so z(lo) <= z(y) <= z(hi) exactly
        self.zlo = np.subtract(self.lo, center)
        self.zhi = np.subtract(self.hi, center)
        if scale is not None:
            self.zlo *= sc
            self.zhi *= sc
        wz = (self.zhi - self.zlo) / (self.bins - 1.5)
        self.h = 1.0 / wz
        self.q = np.rint(self.zlo * self.h)  # rounds half to even, as the sweep does
        # bin k holds z h in [q + k - 1/2, q + k + 1/2]
        self.width = wz / sc
        self.edge = center + (self.q - 0.5) * wz / sc
        self.h_rows = [float(x) for x in self.h]
        self.k_rows = [MAGIC - float(x) for x in self.q]
        if not all(math.isfinite(x) for x in self.h_rows):
            raise ValueError("histogram bins of zero width")

    def new_counts(self) -> NDArray[np.int32]:
        """Zeroed counters for one worker (flat, depth-major)."""
        return np.zeros(self.grains * self.bins, dtype=np.int32)

    def index(self, z: Array, i: int) -> NDArray[np.int64]:
        """Bin indices of the shifted values ``z`` of depth ``i`` (the sweep's arithmetic)."""
        t = z * self.h_rows[i] + self.k_rows[i]
        return t.view(np.int64) - MAGIC_BITS

    def quantiles(
        self,
        counts: NDArray[np.integer],
        levels: Sequence[float],
        total: int,
        vmin: Array,
        vmax: Array,
    ) -> Array:
        """Quantiles per level and depth (linear interpolation of the rank inside a bin).

        ``counts`` may be 32-bit: a bin never holds more than ``total`` values, and
        ``total`` is at most ``2**31 - 1`` configurations.
        """
        n = self.grains
        c2 = counts.reshape(n, self.bins)
        wide = total >= 2**31
        cum: NDArray[np.integer] = np.cumsum(c2, axis=1, dtype=np.int64 if wide else np.int32)
        out = np.empty((len(levels), n))
        rows = np.arange(n)
        for j, q in enumerate(levels):
            r = q * (total - 1) + 0.5  # rank of the (fractional) order statistic
            b = np.minimum(np.count_nonzero(cum <= r, axis=1), self.bins - 1)
            c = c2[rows, b]
            before = cum[rows, b] - c
            frac = np.where(c > 0, (r - before) / np.maximum(c, 1), 0.5)
            out[j] = np.clip(self.edge + self.width * (b + frac), vmin, vmax)
        return out
