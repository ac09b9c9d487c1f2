"""One chunk of an ensemble: draw, step the recursion over wide rows, partial statistics.

A chunk holds whole blocks of configurations (:mod:`.draws`; only the ensemble's last block
may be cut short).  Each block is swept through the depths in tiles of :data:`TILE_ROWS`
contacts laid out ``(contacts, configurations)``: one row per contact, the block's
configurations along the row, so every operation runs over wide contiguous rows and a tile's
arrays (a few hundred KiB) stay in cache.  The block's stream gives a tile's rows of draws
directly (it is contact-major), so nothing is transposed.  Per tile:

1. ``mu`` and ``sigma`` from the two 32-bit halves of the draws (the draw mapping),
   ``vartheta`` and ``theta`` once per contact (generated kernels ``vartheta``, ``theta``);
2. the recursion's coefficients from them (``recursion_gain_vt``, ``recursion_source_vt``;
   the upper contact of a tile's first row is the previous tile's last row, and the top
   contact of the ensemble has the friction and angle of contact 0);
3. the recursion ``P_i = g_i P_{i-1} + s_i`` row by row;
4. the partial statistics while the tile is in cache: extremes per depth; sums of ``z`` and
   ``z^2`` per *unit* of configurations (a block, or a given divisor of it), with
   ``z = y - c_i`` and ``c_i`` a centre per depth known before any chunk (divided by
   ``c_i`` too when squares could overflow), so the sums keep the spread; histogram counts
   (bins of ``z``, :mod:`.histogram`); or the values.

Every value is computed by the same elementwise operations whatever the chunk or tile, and a
unit's sums by the same NumPy reductions (``sum``, ``einsum``) over the unit's contiguous
values, so the results do not depend on the chunk size, the tile or the number of workers
(the caller adds unit sums in configuration order; ``tests/numeric/test_ensemble_sweep.py`` checks
equality).  Per row and per tile only a few dozen calls run in Python.  Workers are
processes (:mod:`.parallel`): several of these NumPy calls (``add.at``, ``einsum``, the
reductions along rows) hold the GIL, so threads would not run them side by side.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.ensemble.draws import SCALE, block_configs, block_stream, halves
from mumodel.numeric.ensemble.histogram import MAGIC_BITS, Histogram
from mumodel.numeric.ensemble.spec import EnsembleSpec
from mumodel.numeric.errors import InadmissibleError

__all__ = ["TILE_ROWS", "ChunkPart", "Shift", "Workspace", "chunk_configs", "unit_configs"]

Array = NDArray[np.float64]

_ONE = np.int32(1)
"""The histogram increment, of the counters' type (NumPy's fast path of ``add.at``)."""

TILE_ROWS = 4
"""Contacts per tile: at 8192 configurations per row a tile array is 256 KiB, and the six a
tile uses fit the 2 MiB second-level cache of one core.  No result depends on it."""

PART_VALUES = 2**20
"""Most unit sums one chunk holds per statistic (``N * units``), so a chunk's partial
statistics stay small for long packings."""


def unit_configs(grains: int) -> int:
    """Configurations per summation unit: one block (:func:`.draws.block_configs`)."""
    return block_configs(grains)


def chunk_configs(grains: int, configs: int, chunk: int | None) -> int:
    """Configurations per chunk: one block, or ``chunk`` rounded up to whole blocks (at most
    the ensemble, and at most :data:`PART_VALUES` unit sums)."""
    block = block_configs(grains)
    blocks = 1 if chunk is None else -(-int(chunk) // block)
    blocks = min(blocks, -(-int(configs) // block), max(1, PART_VALUES // int(grains)))
    return max(1, blocks) * block


@dataclass(frozen=True)
class Shift:
    """``z = y - center`` per depth, times ``inv = 1/center`` when the values may be so
    large that their squares would overflow (``inv`` None else)."""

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


class _Rows:
    """Row views of a flat buffer as ``(rows, width)``, kept per shape (they are reused
    tile after tile, so Python does not rebuild them)."""

    def __init__(self, flat: Array) -> None:
        self.flat = flat
        self._views: dict[tuple[int, int], tuple[Array, list[Array]]] = {}

    def get(self, rows: int, width: int) -> tuple[Array, list[Array]]:
        key = (rows, width)
        hit = self._views.get(key)
        if hit is None:
            arr = self.flat[: rows * width].reshape(rows, width)
            hit = (arr, list(arr))
            self._views[key] = hit
        return hit


class _Tile:
    """The views one tile uses, for ``rows`` contacts and ``width`` configurations (built once
    per shape, so the tile loop does not rebuild them)."""

    def __init__(self, ws: Workspace, rows: int, width: int) -> None:
        self.mu, self.z_rows = ws.mu.get(rows, width)  # mu, then z
        self.sigma, self.t_rows = ws.sigma.get(rows, width)  # sigma, then the bins
        self.vt_all, self.vt_rows = ws.vt.get(rows + 1, width)
        self.th_all, self.th_rows = ws.th.get(rows + 1, width)
        self.vt, self.th = self.vt_all[1:], self.th_all[1:]
        self.vt_up, self.th_up = self.vt_all[:-1], self.th_all[:-1]
        self.gain, self.p_rows = ws.gain.get(rows, width)
        self.source, self.s_rows = ws.source.get(rows, width)
        self.idx = self.sigma.view(np.int64)
        self.flat_idx = self.idx.reshape(-1)
        self.sums = self.mu.reshape(rows, 1, width)


class Workspace:
    """Scratch arrays of one worker, reused chunk after chunk (never shared by two workers).

    ``width`` is kept for the callers' sake: a workspace sweeps any range of
    configurations, one block at a time.  ``counts`` are its histogram counters (flat,
    :meth:`.Histogram.new_counts`'s shape; None without a histogram).
    """

    def __init__(
        self,
        spec: EnsembleSpec,
        width: int,
        hist: Histogram | None,
    ) -> None:
        n = spec.grains
        self.spec = spec
        self.width = width
        self.block = b = block_configs(n)
        self.rows = g = min(n, TILE_ROWS)
        self.mu = _Rows(np.empty(g * b))  # mu, then z
        self.sigma = _Rows(np.empty(g * b))  # sigma, then the histogram's integers
        self.vt = _Rows(np.empty((g + 1) * b))  # row 0: the upper contact of row 1
        self.th = _Rows(np.empty((g + 1) * b))
        self.gain = _Rows(np.empty(g * b))  # the gains, then P (in place), then y
        self.source = _Rows(np.empty(g * b))
        self.prev = np.empty(b)
        self.low = np.empty(g)
        self.high = np.empty(g)
        self.margin = np.empty(2 * g)
        self.hist = hist
        self.counts = None if hist is None else hist.new_counts()
        # constants as 0-d arrays: NumPy takes them faster than Python floats
        (mlo, mhi), (slo, shi) = spec.mu_range, spec.sigma_range
        a = spec.alpha
        self.const = [
            np.array(x)
            for x in (
                (mhi - mlo) * SCALE,  # u = k 2^-32 exactly, so (hi - lo) u = ((hi - lo) 2^-32) k
                mlo,
                (shi - slo) * SCALE,
                slo,
                np.cos(a),
                np.sin(a),
                spec.mass,
            )
        ]
        # per tile: values within [lo, hi] are admissible and inside the histogram's range
        tiny, huge = np.nextafter(0.0, 1.0), np.finfo(np.float64).max
        lo = np.full(n, tiny) if hist is None else np.maximum(hist.lo, tiny)
        hi = np.full(n, huge) if hist is None else np.minimum(hist.hi, huge)
        self.bounds = [(lo[j0 : j0 + g].copy(), hi[j0 : j0 + g].copy()) for j0 in range(0, n, g)]
        if hist is not None:  # row i's histogram constants h_i and M - q_i + (i - j0) bins
            self.h_rows = [np.array(x) for x in hist.h_rows]
            self.k_rows = [np.array(k + (i % g) * hist.bins) for i, k in enumerate(hist.k_rows)]
        self.tiles = [(j0, min(n, j0 + g)) for j0 in range(0, n, g)]
        self.tile_counts = (
            []
            if hist is None or self.counts is None
            else [self.counts[j0 * hist.bins : j1 * hist.bins] for j0, j1 in self.tiles]
        )
        self._views: dict[tuple[int, int], _Tile] = {}
        self._shift: Shift | None = None
        self._center: list[NDArray[np.float64]] = []
        self._scale: list[NDArray[np.float64]] | None = None
        self._rows: list[list[tuple[NDArray[np.float64], ...]]] = []

    def _tile(self, rows: int, width: int) -> _Tile:
        tile = self._views.get((rows, width))
        if tile is None:
            tile = self._views[(rows, width)] = _Tile(self, rows, width)
        return tile

    def _use(self, shift: Shift) -> None:
        """The centre (and scale) of ``shift`` per depth as 0-d arrays."""
        if shift is not self._shift:
            self._shift = shift
            self._center = [np.array(x) for x in shift.center.tolist()]
            self._scale = None if shift.inv is None else [np.array(x) for x in shift.inv.tolist()]
            # per tile, per row: (centre, histogram h, histogram offset), all 0-d arrays
            h = self.h_rows if self.hist is not None else self._center
            k = self.k_rows if self.hist is not None else self._center
            self._rows = [
                [(self._center[i], h[i], k[i]) for i in range(j0, j1)] for j0, j1 in self.tiles
            ]

    def sweep(
        self,
        start: int,
        stop: int,
        convention: str,
        shift: Shift | None,
        unit: int | None = None,
        store: Array | None = None,
        origin: int = 0,
    ) -> ChunkPart:
        """Sweep configurations ``start .. stop - 1``.

        ``unit`` (default: the block) divides the block, and with ``shift`` given ``start``
        is a multiple of it; ``shift`` is None only when ``store`` is given (the values
        alone) and there is no histogram.  Column ``k - origin`` of ``store`` receives the
        values of configuration ``k``.
        """
        n, b = self.spec.grains, self.block
        unit = b if unit is None else int(unit)
        if shift is None and (store is None or self.hist is not None):
            raise ValueError("a sweep without a shift needs store and no histogram")
        if shift is not None:
            if b % unit or start % unit:
                raise ValueError(f"unit {unit} must divide the block {b} and start {start}")
            self._use(shift)
        units = 0
        pieces = []
        k = start
        while k < stop:
            block = k // b
            end = min(stop, (block + 1) * b)
            pieces.append((block, k - block * b, end - block * b, units))
            units += -(-(end - k) // unit)
            k = end
        part = ChunkPart(
            start,
            stop,
            np.empty((n, units)),
            np.empty((n, units)),
            np.full(n, np.inf),
            np.full(n, -np.inf),
        )
        for block, c0, c1, col in pieces:
            self._block(
                block, c0, c1, col, convention, shift, unit, store, origin, part, len(pieces)
            )
        return part

    def _block(
        self,
        block: int,
        c0: int,
        c1: int,
        col: int,
        convention: str,
        shift: Shift | None,
        unit: int,
        store: Array | None,
        origin: int,
        part: ChunkPart,
        pieces: int,
    ) -> None:
        """Configurations ``c0 .. c1 - 1`` of block ``block``, through every depth."""
        spec = self.spec
        b = self.block
        wmu, mlo, wsg, slo, cos_a, sin_a, m = self.const
        w = c1 - c0
        bits = block_stream(spec.seed, block)
        prev = self.prev[:w]
        prev.fill(spec.overweight)
        k0 = block * b + c0
        mul, add, sub, div, copyto = np.multiply, np.add, np.subtract, np.divide, np.copyto
        hist, counts = self.hist, self.counts
        vertical = convention == "vertical"
        full, rest = divmod(w, unit)
        scale = self._scale
        reduce_min, reduce_max = np.minimum.reduce, np.maximum.reduce
        sum_rows, dot_rows = np.add.reduce, np.einsum
        one_unit = unit == w
        for tile, (j0, j1) in enumerate(self.tiles):
            g = j1 - j0
            v = self._tile(g, w)
            mu, sigma, vt, th, gain, source = v.mu, v.sigma, v.vt, v.th, v.gain, v.source
            vt_rows, th_rows, p_rows = v.vt_rows, v.th_rows, v.p_rows
            # 1. the stream's rows, mapped to mu and sigma
            hi32, lo32 = halves(bits.random_raw((g, b)))
            copyto(mu, hi32[:, c0:c1], casting="unsafe")  # k, exactly
            copyto(sigma, lo32[:, c0:c1], casting="unsafe")
            mul(mu, wmu, mu)  # the draw mapping lo + (hi - lo) u
            add(mu, mlo, mu)
            mul(sigma, wsg, sigma)
            add(sigma, slo, sigma)
            mul(mu, cos_a, vt)  # vartheta = sin(alpha) - mu cos(alpha)
            sub(sin_a, vt, vt)
            mul(mu, sin_a, th)  # theta = cos(alpha) + mu sin(alpha)
            add(th, cos_a, th)
            if j0 == 0:  # the top contact: friction and angle of contact 0
                copyto(vt_rows[0], vt_rows[1])
                copyto(th_rows[0], th_rows[1])
            # 2. the coefficients
            mul(sigma, vt, source)  # theta + sigma vartheta, the common denominator
            add(source, th, source)
            mul(sigma, v.vt_up, gain)  # theta_prev - sigma vartheta_prev
            sub(v.th_up, gain, gain)
            div(gain, source, gain)
            div(m, source, source)
            # 3. the recursion, in place of the gains
            row = prev
            for pr, sr in zip(p_rows, v.s_rows, strict=True):
                mul(pr, row, pr)
                add(pr, sr, pr)
                row = pr
            copyto(prev, row)
            copyto(vt_rows[0], vt_rows[g])
            copyto(th_rows[0], th_rows[g])
            y = gain
            if vertical:
                mul(y, th, y)
            # 4. statistics: extremes, checked against the proven bounds
            if pieces == 1:
                low, high = part.vmin[j0:j1], part.vmax[j0:j1]
            else:
                low, high = self.low[:g], self.high[:g]
            reduce_min(y, axis=1, out=low)
            reduce_max(y, axis=1, out=high)
            lo_c, hi_c = self.bounds[tile]
            margin = self.margin[: 2 * g]
            sub(low, lo_c, margin[:g])
            sub(hi_c, high, margin[g:])
            inside = float(reduce_min(margin)) >= 0  # False for NaN too
            if not inside and not (float(low.min()) > 0 and float(high.max()) < np.inf):
                _inadmissible(y, low, high, k0, j0)
            if pieces > 1:
                np.minimum(part.vmin[j0:j1], low, out=part.vmin[j0:j1])
                np.maximum(part.vmax[j0:j1], high, out=part.vmax[j0:j1])
            if store is not None:
                store[j0:j1, k0 - origin : k0 - origin + w] = y
            if shift is None:
                continue
            z = mu  # mu and sigma are no longer needed: z and the bins take their place
            z_rows, t_rows = v.z_rows, v.t_rows
            consts = self._rows[tile]
            if hist is not None and inside and scale is None:
                for zr, tr, yr, (ci, hi_, ki) in zip(z_rows, t_rows, p_rows, consts, strict=True):
                    sub(yr, ci, zr)
                    mul(zr, hi_, tr)
                    add(tr, ki, tr)
            else:
                for r, (zr, yr) in enumerate(zip(z_rows, p_rows, strict=True)):
                    sub(yr, consts[r][0], zr)
                    if scale is not None:
                        mul(zr, scale[j0 + r], zr)
                    if hist is not None and inside:
                        mul(zr, consts[r][1], t_rows[r])
                        add(t_rows[r], consts[r][2], t_rows[r])
            if one_unit:
                sum_rows(z, axis=1, out=part.s1[j0:j1, col])
                dot_rows("gu,gu->g", z, z, out=part.s2[j0:j1, col])
            else:
                self._sums(z, j0, j1, unit, full, rest, col, part)
            if hist is not None and counts is not None:
                if not inside:  # never for values inside the proven bounds
                    self._clipped(hist, z_rows, t_rows, j0, j1)
                sub(v.idx, MAGIC_BITS, v.idx)
                np.add.at(self.tile_counts[tile], v.flat_idx, _ONE)

    @staticmethod
    def _sums(
        z: Array, j0: int, j1: int, unit: int, full: int, rest: int, col: int, part: ChunkPart
    ) -> None:
        g = z.shape[0]
        if full:
            zz = z[:, : full * unit].reshape(g, full, unit)
            zz.sum(axis=2, out=part.s1[j0:j1, col : col + full])
            np.einsum("gku,gku->gk", zz, zz, out=part.s2[j0:j1, col : col + full])
        if rest:
            zr = z[:, full * unit :]
            zr.sum(axis=1, out=part.s1[j0:j1, col + full])
            np.einsum("gu,gu->g", zr, zr, out=part.s2[j0:j1, col + full])

    @staticmethod
    def _clipped(
        hist: Histogram, z_rows: list[Array], t_rows: list[Array], j0: int, j1: int
    ) -> None:
        """The histogram's doubles of a tile with values outside the proven bounds, clipped
        to them so a value's bin stays in its row."""
        for r in range(j1 - j0):
            i = j0 + r
            tr = t_rows[r]
            np.clip(z_rows[r], hist.zlo[i], hist.zhi[i], out=tr)
            tr *= hist.h_rows[i]
            tr += hist.k_rows[i] + r * hist.bins


def _inadmissible(y: Array, low: Array, high: Array, start: int, j0: int) -> None:
    """Raise for the first contact of the tile holding a value that is not compressive."""
    r = int(np.argmax(~((low > 0) & np.isfinite(high))))
    k = start + int(np.argmin(np.where(np.isfinite(y[r]), y[r], -np.inf)))
    i = j0 + r
    raise InadmissibleError(
        f"inadmissible: configuration {k}: contact ({i},{i + 1}) is not compressive"
    )
