"""Per-depth statistics of an ensemble, computed chunk by chunk by worker processes.

Mean and standard deviation (population, ``ddof = 0``) come from the unit sums of
:mod:`.sweep`: ``mean = c (1 + S1/K)`` and ``std = c sqrt(S2/K - (S1/K)^2)`` with ``c`` the
apparent mass of the homogeneous packing at the middle of the box per depth
(:func:`.bounds.box_center`, known before any draw); the unit sums are added in configuration order
whatever the chunk size or the number of workers, so every statistic is *exactly* the same
for every chunk size and worker count.  Minimum and maximum are exact.  Quantiles by one of
two methods:

* ``exact``: when the ``N x K`` values fit :data:`QUANTILE_BUDGET` bytes they are kept and
  ``numpy.quantile`` (linear interpolation) is applied;
* ``histogram``: otherwise a fixed-bin histogram per depth (:mod:`.histogram`); each quantile
  lies within one bin width of the exact order statistic, and the bin width per depth is
  reported as ``quantile_resolution``.

Chunks are swept here or by the workers of an executor (:mod:`.parallel`; processes, since
NumPy's reductions and scatter-adds hold the GIL, so threads would not run them side by
side); each task has its own scratch arrays and histogram counters, summed at the end.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.ensemble.bounds import box_center, histogram_bounds
from mumodel.numeric.ensemble.draws import block_configs
from mumodel.numeric.ensemble.histogram import DEFAULT_BINS, Histogram, histogram_bins
from mumodel.numeric.ensemble.parallel import sweep_chunks
from mumodel.numeric.ensemble.spec import EnsembleSpec, check_levels
from mumodel.numeric.ensemble.sweep import ChunkPart, Shift, chunk_configs, unit_configs
from mumodel.numeric.errors import ParameterError, check_int, given
from mumodel.numeric.frozen import FrozenArrays
from mumodel.numeric.pool import check_executor
from mumodel.numeric.result import check_convention

__all__ = [
    "DEFAULT_QUANTILES",
    "QUANTILE_BUDGET",
    "EnsembleStats",
    "run_ensemble",
]

Array = NDArray[np.float64]

DEFAULT_QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)
"""Quantile levels reported by default."""

QUANTILE_BUDGET = 64 * 2**20
"""Bytes of stored values up to which quantiles are exact (else the histogram method)."""

SCALE_ABOVE = 1e100
"""Above this bound on the apparent mass the shifted values are also scaled (their squares,
summed over up to 2^31 configurations, must stay finite)."""
SCALE_BELOW = 1e-100
"""Below this bound on the apparent mass the shifted values are scaled too: their squares
would fall among the subnormal numbers (below 2.2e-308) and lose their digits."""


@dataclass(frozen=True)
class EnsembleStats(FrozenArrays):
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
    quantile_bins : int
        Histogram bins per depth (0 unless the histogram method was used).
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
    quantile_bins: int = 0

    def quantile(self, level: float) -> Array:
        """The quantile row of ``level`` (one of :attr:`levels`)."""
        for j, q in enumerate(self.levels):
            if math.isclose(q, level, rel_tol=0, abs_tol=1e-12):
                return np.asarray(self.quantiles[j])
        raise ParameterError(
            f"level must be one of the levels computed, {list(self.levels)} (got {given(level)})"
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON payload: ``mean``, ``std``, ... as lists of length N."""
        out: dict[str, Any] = {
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
        if self.quantile_method == "histogram":
            out["quantile_bins"] = self.quantile_bins
        return out


def _level_key(q: float) -> str:
    return f"{q:g}"


def run_ensemble(
    spec: EnsembleSpec,
    *,
    chunk: int | None = None,
    executor: Executor | None = None,
    progress: Callable[[int, int], None] | None = None,
    quantiles: Sequence[float] = DEFAULT_QUANTILES,
    convention: str = "normal",
    quantile_method: str = "auto",
    bins: int = DEFAULT_BINS,
) -> EnsembleStats:
    """Mean, std, extremes and quantiles per depth of the ensemble ``spec``.

    Parameters
    ----------
    spec : EnsembleSpec
        The ensemble (validated when it was built).
    chunk : int, optional
        Configurations per chunk (rounded up to a multiple of the summation unit, and capped
        so a chunk's draws stay within 64 MiB); the results do not depend on it.
    executor : concurrent.futures.Executor, optional
        Where the chunks are swept (:func:`mumodel.numeric.pool.process_pool`, say); in this
        process without one, and for an ensemble of one chunk.  The results do not depend on
        it.
    progress : callable, optional
        Called as ``progress(done, configs)`` after every chunk, in order.
    quantiles : sequence of float
        Levels in ``[0, 1]``; empty for none.
    convention : {"normal", "vertical"}
        Apparent mass as the normal force ``P`` or the vertical load ``theta P``.
    quantile_method : {"auto", "exact", "histogram"}
        ``auto`` is exact within :data:`QUANTILE_BUDGET`, else histogram.
    bins : int
        Histogram bins per depth asked for (reduced to the counter budget of
        :mod:`.histogram`; the bins used are reported).

    Examples
    --------
    >>> st = run_ensemble(EnsembleSpec(configs=300, grains=20, seed=3),
    ...                   quantile_method="histogram")
    >>> st.quantile_method, bool((st.quantile(0.05) <= st.quantile(0.95)).all())
    ('histogram', True)
    """
    check_executor(executor)
    if not isinstance(spec, EnsembleSpec):
        raise ParameterError(f"spec must be an EnsembleSpec (got {type(spec).__name__})")
    check_convention("convention", convention)
    levels = check_levels(quantiles)
    bins = check_int("bins", bins, 2)
    if quantile_method not in ("auto", "exact", "histogram"):
        raise ParameterError(
            f"quantile method must be one of auto, exact, histogram (got {quantile_method!r})"
        )
    if chunk is not None:
        chunk = check_int("chunk", chunk, 1)
    k_total, n = spec.configs, spec.grains
    method = quantile_method
    if method == "auto":
        method = "exact" if k_total * n * 8 <= QUANTILE_BUDGET else "histogram"
    if not levels:
        method = "none"
    if method == "exact" and k_total * n * 8 > 4 * QUANTILE_BUDGET:
        raise ParameterError(
            f"exact quantiles keep every value: configs x grains must be <= "
            f"{4 * QUANTILE_BUDGET // 8} (got {k_total * n}); use the histogram method"
        )
    store: Array | None = None
    box = (n, spec.mu_range, spec.sigma_range, spec.alpha, spec.mass, spec.overweight, convention)
    lo, hi = histogram_bounds(*box)
    center = box_center(*box)
    top = float(np.max(hi))
    shift = Shift(center, 1.0 / center if not SCALE_BELOW <= top <= SCALE_ABOVE else None)
    hist = None
    if method == "histogram":
        hist = Histogram(lo, hi, histogram_bins(bins, n), center, shift.inv)

    unit = unit_configs(n)
    width = chunk_configs(n, k_total, chunk)
    if method == "exact":
        store = np.empty((n, k_total))

    s1 = np.zeros(n)
    s2 = np.zeros(n)
    vmin = np.full(n, np.inf)
    vmax = np.full(n, -np.inf)

    def fold(part: ChunkPart) -> None:
        for col in range(part.s1.shape[1]):  # unit after unit, in configuration order
            np.add(s1, part.s1[:, col], out=s1)
            np.add(s2, part.s2[:, col], out=s2)
        np.minimum(vmin, part.vmin, out=vmin)
        np.maximum(vmax, part.vmax, out=vmax)
        if progress is not None:
            progress(part.stop, k_total)

    counts = sweep_chunks(spec, width, unit, convention, shift, hist, store, executor, fold)

    mean_z = s1 / k_total
    var_z = np.maximum(s2 / k_total - mean_z * mean_z, 0.0)
    if shift.inv is None:
        mean = center + mean_z
        std = np.sqrt(var_z)
    else:
        mean = center + center * mean_z
        std = center * np.sqrt(var_z)
    if method == "exact":
        assert store is not None
        qs = np.asarray(np.quantile(store, levels, axis=1)).reshape(len(levels), n)
        res = np.zeros(n)
    elif method == "histogram":
        assert hist is not None
        assert counts is not None  # 32-bit: no bin holds more than configs <= 2^31 - 1
        qs = hist.quantiles(counts, levels, k_total, vmin, vmax)
        res = hist.width.copy()
    else:
        qs = np.empty((0, n))
        res = np.zeros(n)
    params = {
        **spec.to_dict(),
        "top_contact": "friction and angle of contact 0",
        "convention": convention,
        "draws": (
            f"blocks of {block_configs(n)} configurations, one SFC64 stream each, "
            "SeedSequence(seed, spawn_key=(block,)), contact-major; high 32 bits of an output "
            "for mu, low 32 bits for sigma"
        ),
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
        filled_mass=spec.mass * np.arange(1, n + 1, dtype=np.float64),
        parameters=params,
        quantile_bins=hist.bins if hist is not None else 0,
    )
