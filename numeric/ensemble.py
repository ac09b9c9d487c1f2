"""Ensembles of random packings, streamed in chunks with bounded memory.

Each configuration draws ``mu_{i,i+1}`` and ``sigma_i`` independently and uniformly per
contact (Sec. 2 of the paper: ``mu in [0.63, 0.73]``, ``sigma in [0.25, 0.27]`` for Fig. 2);
all grains share the angle ``alpha`` and the mass ``m``.  The top contact ``(-1, 0)`` has the
friction of contact 0 (the package convention) and carries the overweight ``P0`` (0 unless
given).

How draws map to configurations
-------------------------------
Configurations are grouped in fixed blocks of :data:`BLOCK` = 256: block ``b`` holds
configurations ``256 b .. 256 b + 255``.  Block ``b`` has its own generator
``numpy.random.default_rng(numpy.random.SeedSequence(seed, spawn_key=(b,)))`` (PCG64), which
draws ``u = rng.random((n_b, 2, N))`` once (``n_b`` configurations in the block); then, for
the ``r``-th configuration of the block, ``mu = lo + (hi - lo) * u[r, 0]`` and
``sigma = lo + (hi - lo) * u[r, 1]``.  So configuration ``k`` depends only on ``seed``,
``k``, ``N`` and the ranges: not on the chunk size and not on the number of configurations
(a run with more configurations extends a shorter one).  Chunks are whole numbers of blocks.

Statistics
----------
Per depth (contact ``i``): mean and standard deviation over the configurations (population
std, ``ddof = 0``), combined across chunks with Chan's pairwise update of (count, mean, M2);
exact minimum and maximum; and quantiles by one of two methods:

* ``exact``: when the ``N x K`` values fit :data:`QUANTILE_BUDGET` bytes they are kept and
  ``numpy.quantile`` (linear interpolation) is applied;
* ``histogram``: otherwise a fixed-bin histogram per depth over a range that provably holds
  every value (below), ``bins`` bins (default 2048) and linear interpolation inside a bin; the
  result lies within one bin width of the exact order statistic, and the bin width per depth is
  reported as ``quantile_resolution``.  Memory: ``N * bins`` counters, independent of ``K``.

The histogram range comes from the recursion ``P_i = s_i + g_i P_{i-1}``: ``s_i`` and ``g_i``
are ratios of functions affine in each of ``mu_{i-1,i}``, ``mu_{i,i+1}``, ``sigma_i`` with a
positive denominator, so over the parameter box their extremes sit at the box's corners; with
``s, g > 0`` (guaranteed by the domain check ``sigma_hi < eta(mu_lo)``) every ``P_i`` lies in
``[Lo_i, Hi_i]``, ``Lo_i = s_min + g_min Lo_{i-1}``, ``Hi_i = s_max + g_max Hi_{i-1}``.

Examples
--------
>>> st = ensemble_stats(100, 50, (0.63, 0.73), (0.25, 0.27), math.pi / 4, 10.0, seed=1)
>>> len(st.mean), st.quantile_method
(50, 'exact')
>>> bool(st.mean[-1] > st.mean[0])
True
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import InadmissibleError, ParameterError
from mumodel.numeric.packing import Packing

__all__ = [
    "BLOCK",
    "DEFAULT_QUANTILES",
    "QUANTILE_BUDGET",
    "EnsembleStats",
    "baseline_numpy",
    "check_ensemble",
    "draw_packings",
    "ensemble_packing",
    "ensemble_stats",
    "histogram_bounds",
]

Array = NDArray[np.float64]

BLOCK = 256
"""Configurations per random-number block (part of the draw mapping; never changes)."""

DEFAULT_QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)
"""Quantile levels reported by default."""

QUANTILE_BUDGET = 64 * 2**20
"""Bytes of stored values up to which quantiles are exact (else the histogram method)."""

DEFAULT_BINS = 2048
"""Histogram bins per depth for the histogram quantile method."""

_TARGET_CHUNK_VALUES = 2**17
"""Values per array in one chunk (a few MB: fits a cache level, keeps memory bounded)."""

CONVENTIONS = ("normal", "vertical")


@dataclass(frozen=True)
class EnsembleStats:
    """Per-depth statistics of the apparent mass over ``configs`` random packings.

    Attributes
    ----------
    mean, std : ndarray (N,)
        Mean and population standard deviation (``ddof = 0``) per contact ``i``.
    minimum, maximum : ndarray (N,)
        Exact extremes per contact.
    levels : tuple of float
        Quantile levels, in ``[0, 1]``.
    quantiles : ndarray (len(levels), N)
        Quantiles per level and contact.
    quantile_method : {"exact", "histogram", "none"}
        How the quantiles were computed (module docstring).
    quantile_resolution : ndarray (N,)
        0 for exact quantiles, else the bin width (g): the histogram quantiles lie within one
        bin width of the exact order statistics.
    filled_mass : ndarray (N,)
        Mass of grains ``0..i`` (g).
    parameters : dict
        The inputs, JSON-friendly.
    """

    configs: int
    grains: int
    mean: Array
    std: Array
    minimum: Array
    maximum: Array
    levels: tuple[float, ...]
    quantiles: Array
    quantile_method: str
    quantile_resolution: Array
    filled_mass: Array
    parameters: dict[str, Any] = field(default_factory=dict)

    def quantile(self, level: float) -> Array:
        """The quantile row of ``level`` (one of :attr:`levels`)."""
        for j, q in enumerate(self.levels):
            if math.isclose(q, level, rel_tol=0, abs_tol=1e-12):
                return np.asarray(self.quantiles[j])
        raise KeyError(f"level {level} not computed (levels: {self.levels})")

    def to_dict(self) -> dict[str, Any]:
        """JSON payload: ``mean``, ``std``, ... as lists of length N."""
        return {
            "parameters": self.parameters,
            "configs": self.configs,
            "grains": self.grains,
            "filled_mass": self.filled_mass.tolist(),
            "mean": self.mean.tolist(),
            "std": self.std.tolist(),
            "std_ddof": 0,
            "min": self.minimum.tolist(),
            "max": self.maximum.tolist(),
            "quantiles": {
                _level_key(q): self.quantiles[j].tolist() for j, q in enumerate(self.levels)
            },
            "quantile_method": self.quantile_method,
            "quantile_resolution": self.quantile_resolution.tolist(),
            "units": "forces in g (force / g), masses in g",
        }


def _level_key(q: float) -> str:
    return f"{q:g}"


def _check_range(name: str, rng: Sequence[float]) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in rng)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} range must be two numbers LO HI (got {rng!r})") from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ParameterError(f"{name} range must be finite numbers (got {lo:g} {hi:g})")
    if lo < 0:
        raise ParameterError(f"{name} range LO must be >= 0 (got {lo:g})")
    if lo > hi:
        raise ParameterError(f"{name} range needs LO <= HI (got {lo:g} > {hi:g})")
    return lo, hi


def _check_int(name: str, value: object, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ParameterError(f"{name} must be an integer >= {minimum} (got {value!r})")
    if value < minimum:
        raise ParameterError(f"{name} must be an integer >= {minimum} (got {value})")
    return int(value)


def check_ensemble(
    configs: int,
    grains: int,
    mu_range: Sequence[float],
    sigma_range: Sequence[float],
    alpha_rad: float,
    mass: float,
    seed: int,
    overweight: float = 0.0,
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Validate ensemble inputs (one-line :class:`ParameterError`); returns the two ranges.

    The domain: ``0 <= mu_lo <= mu_hi < tan(alpha)`` (every wall pushes) and
    ``0 <= sigma_lo <= sigma_hi < eta(mu_lo)`` (every transfer factor
    ``(eta_{i-1,i} - sigma_i) / (eta_{i,i+1} + sigma_i)`` of eq. 3 is positive, so every drawn
    packing is admissible).

    Examples
    --------
    >>> check_ensemble(10, 5, (0.63, 0.73), (0.25, 0.27), math.pi / 4, 10.0, 0)
    ((0.63, 0.73), (0.25, 0.27))
    >>> check_ensemble(10, 5, (0.6, 1.2), (0.25, 0.27), math.pi / 4, 10.0, 0)
    Traceback (most recent call last):
    ...
    mumodel.numeric.errors.ParameterError: mu range HI must be < tan(alpha) = 1 (got 1.2)
    """
    _check_int("configs", configs, 1)
    _check_int("grains", grains, 1)
    _check_int("seed", seed, 0)
    try:
        a = float(alpha_rad)
        m = float(mass)
        p0 = float(overweight)
    except (TypeError, ValueError):
        raise ParameterError("alpha, mass and overweight must be numbers") from None
    if not (math.isfinite(a) and 0 < a < math.pi / 2):
        raise ParameterError(f"alpha must lie in (0, 90) degrees (got {math.degrees(a):g})")
    if not (math.isfinite(m) and m > 0):
        raise ParameterError(f"mass must be a finite number > 0 (got {m:g})")
    if not (math.isfinite(p0) and p0 >= 0):
        raise ParameterError(f"overweight must be a finite number >= 0 (got {p0:g})")
    mu = _check_range("mu", mu_range)
    sg = _check_range("sigma", sigma_range)
    tan_a = math.tan(a)
    if mu[1] >= tan_a:
        raise ParameterError(f"mu range HI must be < tan(alpha) = {tan_a:.6g} (got {mu[1]:g})")
    eta_lo = float(kern.eta(mu[0], a))
    if sg[1] >= eta_lo:
        raise ParameterError(
            f"sigma range HI must be < eta(mu LO) = {eta_lo:.6g} so that every transfer factor "
            f"of eq. 3 is positive (got {sg[1]:g})"
        )
    return mu, sg


def _block_rng(seed: int, block: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(block,)))


def _draw_uniform(seed: int, start: int, stop: int, grains: int) -> NDArray[np.float64]:
    """Raw uniforms ``u`` of shape ``(stop - start, 2, N)``; ``start`` is a block boundary."""
    if start % BLOCK:
        raise ValueError("start must be a multiple of BLOCK")
    out = np.empty((stop - start, 2, grains))
    for k0 in range(start, stop, BLOCK):
        k1 = min(k0 + BLOCK, stop)
        # the block's generator always draws for the whole block's configurations that exist
        # up to `stop`: rows are consumed in order, so the first rows never depend on `stop`
        _block_rng(seed, k0 // BLOCK).random(out=out[k0 - start : k1 - start])
    return out


def draw_packings(
    configs: int,
    grains: int,
    mu_range: Sequence[float],
    sigma_range: Sequence[float],
    seed: int,
) -> tuple[Array, Array]:
    """``(mu, sigma)``, each ``(configs, grains)``: the draws of :func:`ensemble_stats`.

    Examples
    --------
    >>> mu, sigma = draw_packings(3, 4, (0.63, 0.73), (0.25, 0.27), seed=7)
    >>> mu.shape, bool(((mu >= 0.63) & (mu <= 0.73)).all())
    ((3, 4), True)
    >>> bool((draw_packings(2, 4, (0.63, 0.73), (0.25, 0.27), seed=7)[0] == mu[:2]).all())
    True
    """
    _check_int("configs", configs, 1)
    _check_int("grains", grains, 1)
    _check_int("seed", seed, 0)
    (mlo, mhi), (slo, shi) = _check_range("mu", mu_range), _check_range("sigma", sigma_range)
    u = _draw_uniform(seed, 0, configs, grains)
    return mlo + (mhi - mlo) * u[:, 0, :], slo + (shi - slo) * u[:, 1, :]


def ensemble_packing(
    configs: int,
    grains: int,
    mu_range: Sequence[float],
    sigma_range: Sequence[float],
    alpha_rad: float,
    mass: float,
    seed: int,
    overweight: float = 0.0,
) -> Any:
    """The ensemble as one :class:`~mumodel.numeric.packing.Packing` (for small ensembles)."""
    check_ensemble(configs, grains, mu_range, sigma_range, alpha_rad, mass, seed, overweight)
    mu, sigma = draw_packings(configs, grains, mu_range, sigma_range, seed)
    return Packing.from_arrays(mu=mu, sigma=sigma, alpha=alpha_rad, m=mass, P0=overweight)


def _corner_extremes(
    mu: tuple[float, float], sg: tuple[float, float], alpha: float, mass: float
) -> tuple[float, float, float, float]:
    """``(s_min, s_max, g_min, g_max)`` over the box's corners (module docstring)."""
    s = [float(kern.recursion_source(mass, 1.0, b, u, alpha)) for u in mu for b in sg]
    g = [float(kern.recursion_gain(b, up, alpha, u, alpha)) for up in mu for u in mu for b in sg]
    return min(s), max(s), min(g), max(g)


def histogram_bounds(
    grains: int,
    mu_range: Sequence[float],
    sigma_range: Sequence[float],
    alpha_rad: float,
    mass: float,
    overweight: float = 0.0,
    convention: str = "normal",
) -> tuple[Array, Array]:
    """``(Lo, Hi)`` per contact: bounds that hold for every packing in the parameter box.

    Examples
    --------
    >>> lo, hi = histogram_bounds(3, (0.65, 0.65), (0.25, 0.25), math.pi / 4, 10.0)
    >>> bool(np.allclose(lo, hi))  # a box of one point: the homogeneous packing
    True
    """
    mu = (float(mu_range[0]), float(mu_range[1]))
    sg = (float(sigma_range[0]), float(sigma_range[1]))
    s_min, s_max, g_min, g_max = _corner_extremes(mu, sg, alpha_rad, mass)
    if s_min <= 0 or g_min <= 0:
        raise ParameterError("histogram quantiles need positive recursion coefficients")
    lo = np.empty(grains)
    hi = np.empty(grains)
    a, b = float(overweight), float(overweight)
    for i in range(grains):
        a = s_min + g_min * a
        b = s_max + g_max * b
        lo[i], hi[i] = a, b
    if convention == "vertical":
        th = [float(kern.theta(u, alpha_rad)) for u in mu]
        lo *= min(th)
        hi *= max(th)
    return lo, hi


class _Histogram:
    """Fixed-bin counts per depth over ``[lo_i, hi_i]`` (widened by a rounding margin)."""

    def __init__(self, lo: Array, hi: Array, bins: int) -> None:
        pad = 1e-9 * np.maximum(np.abs(hi), 1.0)
        self.lo = lo - pad
        width = (hi + pad - self.lo) / bins
        self.width = np.where(width > 0, width, 1e-300)
        self.inv = 1.0 / self.width
        self.bins = bins
        n = lo.shape[0]
        self.offset = (np.arange(n, dtype=np.intp) * bins)[:, None]
        self.counts = np.zeros(n * bins, dtype=np.int64)

    def add(self, y: Array) -> None:
        idx = (y - self.lo[:, None]) * self.inv[:, None]
        np.clip(idx, 0, self.bins - 1, out=idx)
        flat = idx.astype(np.intp) + self.offset
        np.add.at(self.counts, flat.ravel(), 1)

    def quantiles(self, levels: Sequence[float], total: int, vmin: Array, vmax: Array) -> Array:
        n = self.lo.shape[0]
        counts = self.counts.reshape(n, self.bins)
        cum = np.cumsum(counts, axis=1)
        out = np.empty((len(levels), n))
        rows = np.arange(n)
        for j, q in enumerate(levels):
            r = q * (total - 1) + 0.5  # rank of the (fractional) order statistic
            b = np.sum(cum <= r, axis=1)
            b = np.minimum(b, self.bins - 1)
            c = counts[rows, b]
            before = cum[rows, b] - c
            frac = np.where(c > 0, (r - before) / np.maximum(c, 1), 0.5)
            x = self.lo + self.width * (b + frac)
            out[j] = np.clip(x, vmin, vmax)
        return out


def _chunk_size(grains: int, chunk: int | None) -> int:
    if chunk is None:
        want = max(1, _TARGET_CHUNK_VALUES // grains)
    else:
        want = _check_int("chunk", chunk, 1)
    return max(BLOCK, -(-want // BLOCK) * BLOCK)


def _check_levels(quantiles: Sequence[float]) -> tuple[float, ...]:
    try:
        levels = tuple(float(q) for q in quantiles)
    except (TypeError, ValueError):
        raise ParameterError("quantiles must be numbers in [0, 1]") from None
    for q in levels:
        if not (math.isfinite(q) and 0 <= q <= 1):
            raise ParameterError(f"quantiles must lie in [0, 1] (got {q:g})")
    return levels


def _chunk_forces(
    u: NDArray[np.float64],
    mu_range: tuple[float, float],
    sigma_range: tuple[float, float],
    alpha: float,
    mass: float,
    overweight: float,
    convention: str,
) -> Array:
    """Apparent mass of one chunk in the layout ``(N, configs)`` (contiguous per depth)."""
    (mlo, mhi), (slo, shi) = mu_range, sigma_range
    mu = np.ascontiguousarray(u[:, 0, :].T)
    mu *= mhi - mlo
    mu += mlo
    sigma = np.ascontiguousarray(u[:, 1, :].T)
    sigma *= shi - slo
    sigma += slo
    mu_prev = np.empty_like(mu)
    mu_prev[0] = mu[0]  # top contact: the friction of contact 0 (package convention)
    mu_prev[1:] = mu[:-1]
    source = np.asarray(kern.recursion_source(mass, 1.0, sigma, mu, alpha))
    gain = np.asarray(kern.recursion_gain(sigma, mu_prev, alpha, mu, alpha))
    n, k = mu.shape
    P = np.empty((n, k))
    prev = np.full(k, float(overweight))
    for j in range(n):
        row = P[j]
        np.multiply(gain[j], prev, out=row)
        row += source[j]
        prev = row
    if convention == "vertical":
        P *= kern.theta(mu, alpha)
    return P


def ensemble_stats(
    configs: int,
    grains: int,
    mu_range: Sequence[float],
    sigma_range: Sequence[float],
    alpha_rad: float,
    mass: float,
    seed: int,
    chunk: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    *,
    quantiles: Sequence[float] = DEFAULT_QUANTILES,
    overweight: float = 0.0,
    convention: str = "normal",
    quantile_method: str = "auto",
    bins: int = DEFAULT_BINS,
) -> EnsembleStats:
    """Mean, std, extremes and quantiles per depth of ``configs`` random packings.

    Parameters
    ----------
    configs, grains : int
        ``K`` configurations of ``N`` grains.
    mu_range, sigma_range : (float, float)
        Uniform ranges of ``mu_{i,i+1}`` and ``sigma_i`` (see :func:`check_ensemble`).
    alpha_rad : float
        Contact angle of every contact, radians.
    mass : float
        Grain mass (g).
    seed : int
        Root seed (module docstring: how draws map to configurations).
    chunk : int, optional
        Configurations per chunk, rounded up to a multiple of :data:`BLOCK`; the results do
        not depend on it (up to rounding of the mean/std combination, ~1e-15 relative).
    progress : callable, optional
        Called as ``progress(done, configs)`` after every chunk.
    quantiles : sequence of float
        Levels in ``[0, 1]``; empty for none.
    overweight : float
        ``P0`` on the top contact (g).
    convention : {"normal", "vertical"}
        Apparent mass as the normal force ``P`` or the vertical load ``theta P``.
    quantile_method : {"auto", "exact", "histogram"}
        ``auto`` is exact within :data:`QUANTILE_BUDGET`, else histogram.
    bins : int
        Histogram bins per depth.

    Examples
    --------
    >>> st = ensemble_stats(300, 20, (0.63, 0.73), (0.25, 0.27), math.pi / 4, 10.0, seed=3,
    ...                     quantile_method="histogram")
    >>> st.quantile_method, bool((st.quantile(0.05) <= st.quantile(0.95)).all())
    ('histogram', True)
    """
    mu_r, sg_r = check_ensemble(
        configs, grains, mu_range, sigma_range, alpha_rad, mass, seed, overweight
    )
    if convention not in CONVENTIONS:
        raise ParameterError(
            f"convention must be one of {', '.join(CONVENTIONS)} (got {convention!r})"
        )
    levels = _check_levels(quantiles)
    bins = _check_int("bins", bins, 2)
    k_total, n = int(configs), int(grains)
    alpha, m, p0 = float(alpha_rad), float(mass), float(overweight)
    if quantile_method not in ("auto", "exact", "histogram"):
        raise ParameterError(
            f"quantile method must be one of auto, exact, histogram (got {quantile_method!r})"
        )
    method = quantile_method
    if method == "auto":
        method = "exact" if k_total * n * 8 <= QUANTILE_BUDGET else "histogram"
    if not levels:
        method = "none"
    store = np.empty((n, k_total)) if method == "exact" else None
    hist = None
    if method == "histogram":
        lo, hi = histogram_bounds(n, mu_r, sg_r, alpha, m, p0, convention)
        hist = _Histogram(lo, hi, bins)

    step = _chunk_size(n, chunk)
    count = 0
    mean = np.zeros(n)
    m2 = np.zeros(n)
    vmin = np.full(n, np.inf)
    vmax = np.full(n, -np.inf)
    for start in range(0, k_total, step):
        stop = min(start + step, k_total)
        u = _draw_uniform(seed, start, stop, n)
        y = _chunk_forces(u, mu_r, sg_r, alpha, m, p0, convention)
        del u
        kb = stop - start
        low = y.min(axis=1)
        if not np.all(low > 0) or not np.all(np.isfinite(low)):
            i = int(np.argmax(~(low > 0)))
            kk = start + int(np.argmin(y[i]))
            raise InadmissibleError(
                f"inadmissible: configuration {kk}: contact ({i},{i + 1}) is not compressive"
            )
        cm = y.mean(axis=1)
        d = y - cm[:, None]
        cm2 = np.einsum("ij,ij->i", d, d)
        del d
        tot = count + kb
        delta = cm - mean
        mean += delta * (kb / tot)
        m2 += cm2 + delta * delta * (count * kb / tot)
        count = tot
        np.minimum(vmin, low, out=vmin)
        np.maximum(vmax, y.max(axis=1), out=vmax)
        if store is not None:
            store[:, start:stop] = y
        if hist is not None:
            hist.add(y)
        del y
        if progress is not None:
            progress(stop, k_total)

    std = np.sqrt(np.maximum(m2 / count, 0.0))
    if method == "exact":
        assert store is not None
        qs = np.asarray(np.quantile(store, levels, axis=1)).reshape(len(levels), n)
        res = np.zeros(n)
    elif method == "histogram":
        assert hist is not None
        qs = hist.quantiles(levels, k_total, vmin, vmax)
        res = hist.width.copy()
    else:
        qs = np.empty((0, n))
        res = np.zeros(n)
    params = {
        "configs": k_total,
        "grains": n,
        "mu_range": list(mu_r),
        "sigma_range": list(sg_r),
        "alpha_deg": math.degrees(alpha),
        "mass": m,
        "overweight": p0,
        "top_contact": "friction and angle of contact 0",
        "seed": int(seed),
        "convention": convention,
        "draws": f"blocks of {BLOCK} configurations, SeedSequence(seed, spawn_key=(block,))",
    }
    return EnsembleStats(
        configs=k_total,
        grains=n,
        mean=mean,
        std=std,
        minimum=vmin,
        maximum=vmax,
        levels=levels,
        quantiles=qs,
        quantile_method=method,
        quantile_resolution=res,
        filled_mass=m * np.arange(1, n + 1, dtype=np.float64),
        parameters=params,
    )


def baseline_numpy(
    configs: int,
    grains: int,
    mu_range: Sequence[float],
    sigma_range: Sequence[float],
    alpha_rad: float,
    mass: float,
    seed: int,
    *,
    quantiles: Sequence[float] = DEFAULT_QUANTILES,
) -> EnsembleStats:
    """The benchmark baseline: the same draws and recursion as one plain NumPy program.

    All ``K x N`` draws, coefficients and forces are held at once (memory grows with
    ``K * N``); the recursion steps along the grains over ``(N, K)`` arrays with the
    configurations contiguous, and the statistics are ``numpy.mean``, ``numpy.std`` and
    ``numpy.quantile`` over the configurations.

    Examples
    --------
    >>> b = baseline_numpy(50, 10, (0.63, 0.73), (0.25, 0.27), math.pi / 4, 10.0, seed=2)
    >>> s = ensemble_stats(50, 10, (0.63, 0.73), (0.25, 0.27), math.pi / 4, 10.0, seed=2)
    >>> bool(np.allclose(b.mean, s.mean, rtol=1e-13, atol=0))
    True
    """
    mu_r, sg_r = check_ensemble(configs, grains, mu_range, sigma_range, alpha_rad, mass, seed)
    levels = _check_levels(quantiles)
    mu, sigma = draw_packings(configs, grains, mu_r, sg_r, seed)
    mu_prev = np.concatenate([mu[:, :1], mu[:, :-1]], axis=1)
    # grains along the first axis, configurations contiguous: the fair way to step a
    # recursion over many configurations in plain NumPy
    source = np.ascontiguousarray(kern.recursion_source(mass, 1.0, sigma, mu, alpha_rad).T)
    gain = np.ascontiguousarray(kern.recursion_gain(sigma, mu_prev, alpha_rad, mu, alpha_rad).T)
    P = np.empty((grains, configs))
    x = np.zeros(configs)
    for j in range(grains):
        x = source[j] + gain[j] * x
        P[j] = x
    qs = np.asarray(np.quantile(P, levels, axis=1)).reshape(len(levels), grains)
    return EnsembleStats(
        configs=configs,
        grains=grains,
        mean=P.mean(axis=1),
        std=P.std(axis=1),
        minimum=P.min(axis=1),
        maximum=P.max(axis=1),
        levels=levels,
        quantiles=qs,
        quantile_method="exact" if levels else "none",
        quantile_resolution=np.zeros(grains),
        filled_mass=mass * np.arange(1, grains + 1, dtype=np.float64),
        parameters={"baseline": True, "seed": seed},
    )
