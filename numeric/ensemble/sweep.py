"""One chunk of an ensemble: draw, step the recursion over wide rows, partial statistics.

A chunk holds configurations ``k0 .. k1 - 1``.  Its uniforms are drawn at once (``c x 2 x N``,
:func:`.draws.draw_uniform`); then the depths are swept in tiles of ``G`` contacts.  A tile is
laid out ``(G, c)``: one row per contact, the chunk's configurations along the row, so every
operation runs over wide contiguous rows and a tile's arrays (a few hundred KiB each) stay in
cache.  Per tile:

1. ``mu`` and ``sigma`` from the uniforms (the draw mapping), ``vartheta`` and ``theta`` once
   per contact (generated kernels ``vartheta``, ``theta``);
2. the recursion's coefficients from them (``recursion_gain_vt``, ``recursion_source_vt``;
   the upper contact of a tile's first row is the previous tile's last row, and the top
   contact of the ensemble has the friction and angle of contact 0);
3. the recursion ``P_i = g_i P_{i-1} + s_i`` row by row (the only per-row operations);
4. the partial statistics: extremes per depth; sums of ``z`` and ``z^2``, with
   ``z = y - c_i`` and ``c_i`` the apparent mass of configuration 0 (a shift known before any
   chunk, so the sums keep the spread; divided by ``c_i`` too when squares could overflow),
   per *unit* of :func:`unit_configs` configurations; histogram counts; or the values.

Every value is computed by the same elementwise operations whatever the chunk or tile, and a
unit's sums by the same NumPy reductions (``sum``, ``einsum``) over the unit's contiguous
values, so the results do not depend on the chunk size or the number of threads (the caller
adds unit sums in configuration order; ``tests/test_ensemble_sweep.py`` checks equality).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.ensemble.draws import BLOCK, draw_uniform
from mumodel.numeric.ensemble.histogram import Histogram
from mumodel.numeric.ensemble.spec import EnsembleSpec
from mumodel.numeric.errors import InadmissibleError

__all__ = ["DRAW_BUDGET", "ChunkPart", "Shift", "Workspace", "chunk_configs", "unit_configs"]

Array = NDArray[np.float64]

DRAW_BUDGET = 16 * 2**20
"""Bytes of uniforms drawn at once by one worker (``c * 2 * N * 8``)."""

_ONE = np.int32(1)
"""The histogram increment, of the counters' type (NumPy's fast path of ``add.at``)."""

TILE_ROWS = 64
"""Contacts per tile (fixed, so a value's histogram bin never depends on the chunk size); at
the default chunk of 1024 configurations a tile array is 512 KiB and a few fit in cache."""


def unit_configs(grains: int) -> int:
    """Configurations per summation unit: :data:`~.draws.BLOCK`, or for long packings the
    largest power of two whose draws fit :data:`DRAW_BUDGET` (a function of ``N`` only)."""
    fit = max(1, DRAW_BUDGET // (16 * int(grains)))
    unit = BLOCK
    while unit > fit:
        unit //= 2
    return unit


ROW_CONFIGS = 1024
"""Configurations per chunk by default: rows of 8 KiB, wide enough that the per-row overhead
of the recursion is small, narrow enough that the tiles stay in cache."""


def chunk_configs(grains: int, configs: int, chunk: int | None) -> int:
    """Configurations per chunk: :data:`ROW_CONFIGS` or ``chunk``, as a multiple of the unit,
    with the chunk's draws within :data:`DRAW_BUDGET` (4 x for an explicit ``chunk``)."""
    unit = unit_configs(grains)
    fit = max(1, DRAW_BUDGET // (16 * grains))
    want = min(ROW_CONFIGS, fit) if chunk is None else min(int(chunk), 4 * fit)
    want = min(want, configs)
    return max(unit, -(-want // unit) * unit)


@dataclass(frozen=True)
class Shift:
    """``z = y - center`` per depth (``center``: configuration 0), times ``inv = 1/center``
    when the values may be so large that their squares would overflow (``inv`` None else)."""

    center: Array
    inv: Array | None


@dataclass
class ChunkPart:
    """Partial statistics of one chunk: unit sums ``(N, units)`` and extremes ``(N,)``."""

    start: int
    stop: int
    s1: Array
    s2: Array
    vmin: Array
    vmax: Array


class Workspace:
    """Scratch arrays of one worker, reused chunk after chunk (never shared by two threads)."""

    def __init__(self, spec: EnsembleSpec, width: int, hist: Histogram | None) -> None:
        n = spec.grains
        self.spec = spec
        self.width = width
        self.rows = g = min(n, TILE_ROWS)
        self.u = np.empty((width, 2, n))
        self.mu = np.empty((g, width))
        self.sigma = np.empty((g, width))
        self.vt = np.empty((g + 1, width))  # row 0: the upper contact of the tile's first row
        self.th = np.empty((g + 1, width))
        self.gain = np.empty((g, width))
        self.source = np.empty((g, width))
        self.P = np.empty((g, width))
        self.z = np.empty((g, width))
        self.idx = np.empty((g, width), dtype=np.intp)
        self.prev = np.empty(width)
        self.hist = hist
        self.counts = hist.new_counts() if hist is not None else None
        # bin index of the flat counters of a tile: floor(y inv_i - shift_i + (i - j0) bins),
        # with j0 a multiple of TILE_ROWS, so the same for every chunk size
        self.shifts = (
            None
            if hist is None
            else [
                (hist.shift[j0 : j0 + g] - np.arange(min(g, n - j0)) * float(hist.bins))[:, None]
                for j0 in range(0, n, g)
            ]
        )

    def sweep(
        self,
        start: int,
        stop: int,
        convention: str,
        shift: Shift | None,
        unit: int,
        store: Array | None = None,
    ) -> ChunkPart:
        """Sweep configurations ``start .. stop - 1``; ``shift`` None only when ``store`` is
        given (the values alone, as for configuration 0)."""
        spec = self.spec
        n, c = spec.grains, stop - start
        u = draw_uniform(spec.seed, start, stop, n, out=self.u[:c])
        full, rest = divmod(c, unit)
        units = full + (1 if rest else 0)
        part = ChunkPart(
            start, stop, np.empty((n, units)), np.empty((n, units)), np.empty(n), np.empty(n)
        )
        self.prev[:c].fill(spec.overweight)
        for j0 in range(0, n, self.rows):
            j1 = min(n, j0 + self.rows)
            y = self._tile(u, j0, j1, convention)
            low, high = part.vmin[j0:j1], part.vmax[j0:j1]
            y.min(axis=1, out=low)
            y.max(axis=1, out=high)
            if not (bool(np.all(low > 0)) and bool(np.all(np.isfinite(high)))):
                _inadmissible(y, low, high, start, j0)
            if store is not None:
                store[j0:j1, start:stop] = y
            if shift is not None:
                self._sums(y, shift, j0, j1, unit, full, rest, part)
            if self.hist is not None:
                self._count(y, j0, j1, low, high)
        return part

    def _tile(self, u: Array, j0: int, j1: int, convention: str) -> Array:
        """Apparent mass of contacts ``j0 .. j1 - 1``, laid out ``(contacts, configurations)``.

        The generated kernels ``vartheta``, ``theta``, ``recursion_gain_vt`` and
        ``recursion_source_vt`` evaluated in place, in their own order of operations (so
        bit for bit the kernels' values; ``tests/test_ensemble_sweep.py`` checks it).
        """
        spec = self.spec
        a, m = spec.alpha, spec.mass
        cos_a, sin_a = float(np.cos(a)), float(np.sin(a))
        (mlo, mhi), (slo, shi) = spec.mu_range, spec.sigma_range
        g, c = j1 - j0, u.shape[0]
        mu, sigma = self.mu[:g, :c], self.sigma[:g, :c]
        np.multiply(u[:, 0, j0:j1].T, mhi - mlo, out=mu)  # the draw mapping lo + (hi - lo) u
        mu += mlo
        np.multiply(u[:, 1, j0:j1].T, shi - slo, out=sigma)
        sigma += slo
        vt_all, th_all = self.vt[: g + 1, :c], self.th[: g + 1, :c]
        vt, th = vt_all[1:], th_all[1:]
        np.multiply(mu, cos_a, out=vt)  # vartheta = sin(alpha) - mu cos(alpha)
        np.subtract(sin_a, vt, out=vt)
        np.multiply(mu, sin_a, out=th)  # theta = cos(alpha) + mu sin(alpha)
        th += cos_a
        if j0 == 0:  # the top contact: friction and angle of contact 0
            vt_all[0] = vt[0]
            th_all[0] = th[0]
        gain, source = self.gain[:g, :c], self.source[:g, :c]
        np.multiply(sigma, vt, out=source)  # theta + sigma vartheta, the common denominator
        source += th
        np.multiply(sigma, vt_all[:-1], out=gain)  # theta_prev - sigma vartheta_prev
        np.subtract(th_all[:-1], gain, out=gain)
        gain /= source
        np.divide(m, source, out=source)
        P = self.P[:g, :c]
        row = self.prev[:c]
        for r in range(g):
            np.multiply(gain[r], row, out=P[r])
            P[r] += source[r]
            row = P[r]
        self.prev[:c] = P[g - 1]
        vt_all[0] = vt[g - 1]
        th_all[0] = th[g - 1]
        if convention == "vertical":
            P *= th
        return P

    def _sums(
        self,
        y: Array,
        shift: Shift,
        j0: int,
        j1: int,
        unit: int,
        full: int,
        rest: int,
        part: ChunkPart,
    ) -> None:
        g, c = y.shape
        z = self.z[:g, :c]
        np.subtract(y, shift.center[j0:j1, None], out=z)
        if shift.inv is not None:
            z *= shift.inv[j0:j1, None]
        if full:
            zz = z[:, : full * unit].reshape(g, full, unit)
            zz.sum(axis=2, out=part.s1[j0:j1, :full])
            np.einsum("gku,gku->gk", zz, zz, out=part.s2[j0:j1, :full])
        if rest:
            zr = z[:, full * unit :]
            zr.sum(axis=1, out=part.s1[j0:j1, full])
            np.einsum("gu,gu->g", zr, zr, out=part.s2[j0:j1, full])

    def _count(self, y: Array, j0: int, j1: int, low: Array, high: Array) -> None:
        hist, counts = self.hist, self.counts
        if hist is None or counts is None:
            return
        g, c = y.shape
        assert self.shifts is not None
        x = self.z[:g, :c]
        np.multiply(y, hist.inv[j0:j1, None], out=x)
        idx = self.idx[:g, :c]
        if bool(np.all(low >= hist.lo[j0:j1])) and bool(np.all(high < hist.hi[j0:j1])):
            np.subtract(x, self.shifts[j0 // TILE_ROWS], out=idx, casting="unsafe")
        else:  # never for values inside the proven bounds; kept so a bin stays in its row
            x -= self.shifts[j0 // TILE_ROWS]
            top = np.arange(g, dtype=np.float64)[:, None] * hist.bins
            np.clip(x, top, top + (hist.bins - 1), out=x)
            np.copyto(idx, x, casting="unsafe")
        np.add.at(counts[j0 * hist.bins : j1 * hist.bins], idx.ravel(), _ONE)


def _inadmissible(y: Array, low: Array, high: Array, start: int, j0: int) -> None:
    """Raise for the first contact of the tile holding a value that is not compressive."""
    r = int(np.argmax(~((low > 0) & np.isfinite(high))))
    k = start + int(np.argmin(np.where(np.isfinite(y[r]), y[r], -np.inf)))
    i = j0 + r
    raise InadmissibleError(
        f"inadmissible: configuration {k}: contact ({i},{i + 1}) is not compressive"
    )
