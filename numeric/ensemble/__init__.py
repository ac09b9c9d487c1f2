"""Ensembles of random packings, streamed in chunks with bounded memory.

Each configuration draws ``mu_{i,i+1}`` and ``sigma_i`` independently and uniformly per
contact (Sec. 2 of the paper: ``mu in [0.63, 0.73]``, ``sigma in [0.25, 0.27]`` for Fig. 2);
all grains share the angle ``alpha`` and the mass ``m``.  The top contact ``(-1, 0)`` has the
friction of contact 0 (the package convention) and carries the overweight ``P0`` (0 unless
given).

The parts, one module each:

* :mod:`.spec` -- :class:`EnsembleSpec`, the validated, frozen description (defaults: Fig. 2);
* :mod:`.draws` -- how random draws map to configurations (blocks, two streams each);
* :mod:`.bounds` -- bounds on the apparent mass over the parameter box;
* :mod:`.sweep` -- one chunk: draws, the recursion over wide rows, partial statistics;
* :mod:`.histogram` -- bins within a memory budget and quantiles from counts;
* :mod:`.parallel` -- chunks swept by an executor's workers, folded in order;
* :mod:`.stats` -- :func:`run_ensemble`: the statistics, combined exactly.

Examples
--------
>>> st = run_ensemble(EnsembleSpec(configs=100, grains=50, seed=1))
>>> len(st.mean), st.quantile_method
(50, 'exact')
>>> bool(st.mean[-1] > st.mean[0])
True
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from mumodel.numeric.ensemble.bounds import histogram_bounds
from mumodel.numeric.ensemble.draws import BLOCK, draw_packings
from mumodel.numeric.ensemble.histogram import DEFAULT_BINS
from mumodel.numeric.ensemble.spec import MAX_GRAINS, EnsembleSpec
from mumodel.numeric.ensemble.stats import (
    DEFAULT_QUANTILES,
    QUANTILE_BUDGET,
    EnsembleStats,
    run_ensemble,
)
from mumodel.numeric.packing import Packing

__all__ = [
    "BLOCK",
    "DEFAULT_BINS",
    "DEFAULT_QUANTILES",
    "MAX_GRAINS",
    "QUANTILE_BUDGET",
    "EnsembleSpec",
    "EnsembleStats",
    "draw_packings",
    "ensemble_packing",
    "ensemble_stats",
    "histogram_bounds",
    "run_ensemble",
]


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
    overweight: float = 0.0,
    **options: Any,
) -> EnsembleStats:
    """:func:`run_ensemble` with the ensemble's parameters given one by one.

    They build (and so are validated by) an :class:`EnsembleSpec`; ``options`` are those of
    :func:`run_ensemble` (``quantiles``, ``convention``, ``quantile_method``, ``bins``,
    ``executor``).

    Examples
    --------
    >>> import math
    >>> st = ensemble_stats(100, 50, (0.63, 0.73), (0.25, 0.27), math.pi / 4, 10.0, seed=1)
    >>> bool((st.mean == run_ensemble(EnsembleSpec(configs=100, seed=1)).mean).all())
    True
    """
    spec = EnsembleSpec(
        configs=configs,
        grains=grains,
        mu_range=tuple(mu_range),  # type: ignore[arg-type]
        sigma_range=tuple(sigma_range),  # type: ignore[arg-type]
        alpha=alpha_rad,
        mass=mass,
        seed=seed,
        overweight=overweight,
    )
    return run_ensemble(spec, chunk=chunk, progress=progress, **options)


def ensemble_packing(
    spec_or_configs: EnsembleSpec | int, *parameters: Any, **named: Any
) -> Packing:
    """The ensemble as one :class:`~mumodel.numeric.packing.Packing` (for small ensembles).

    Give an :class:`EnsembleSpec`, or its eight parameters in the order of its fields
    (``configs, grains, mu_range, sigma_range, alpha, mass, seed, overweight``), by position
    or by name.

    Examples
    --------
    >>> ensemble_packing(EnsembleSpec(configs=3, grains=4)).shape
    (3, 4)
    """
    if isinstance(spec_or_configs, EnsembleSpec):
        spec = spec_or_configs
    else:
        spec = EnsembleSpec(spec_or_configs, *parameters, **named)
    mu_a, sigma_a = draw_packings(spec)
    return Packing.from_arrays(
        mu=mu_a, sigma=sigma_a, alpha=spec.alpha, m=spec.mass, P0=spec.overweight
    )
