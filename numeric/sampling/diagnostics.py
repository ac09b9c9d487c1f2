"""Convergence diagnostics and Monte Carlo standard errors of chains' draws (arviz-stats).

For draws of shape ``(quantities, chains, draws)``: the rank-normalised split R-hat, the bulk
and tail effective sample sizes (Vehtari, Gelman, Simpson, Carpenter & Buerkner 2021, as
computed by :mod:`arviz_stats`, NumPy and SciPy only), and the mean, the standard deviation
and the quantiles :data:`LEVELS` of every quantity, each with its Monte Carlo standard error.
A run is converged when every quantity has R-hat <= :data:`RHAT_MAX` and bulk and tail ESS
>= :data:`ESS_MIN`.

Examples
--------
>>> import numpy as np
>>> x = np.random.default_rng(0).normal(size=(1, 4, 1000))
>>> s = summarise(x)
>>> bool(abs(s.mean[0]) < 4 * s.mean_mcse[0]), bool(s.rhat[0] < 1.01), s.converged
(True, True, True)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.binary_scale import exponent
from mumodel.numeric.frozen import FrozenArrays

__all__ = ["ESS_MIN", "LEVELS", "RHAT_MAX", "Summary", "summarise"]

Array = NDArray[np.float64]

RHAT_MAX = 1.01
"""Largest rank-normalised split R-hat of a converged run."""
ESS_MIN = 400
"""Smallest bulk and tail ESS of a converged run."""
LEVELS = (0.05, 0.5, 0.95)
"""Quantile levels reported."""


@dataclass(frozen=True)
class Summary(FrozenArrays):
    """Statistics of every quantity (arrays over the quantities; quantiles ``(levels, q)``)."""

    mean: Array
    mean_mcse: Array
    std: Array
    std_mcse: Array
    quantiles: Array
    quantiles_mcse: Array
    rhat: Array
    ess_bulk: Array
    ess_tail: Array

    @property
    def converged(self) -> bool:
        """R-hat and both ESS within the limits for every quantity."""
        return bool(
            np.all(self.rhat <= RHAT_MAX)
            and np.all(self.ess_bulk >= ESS_MIN)
            and np.all(self.ess_tail >= ESS_MIN)
        )

    def worst(self) -> dict[str, Any]:
        """The largest R-hat and the smallest ESS, with the quantity (index) of each."""
        return {
            "rhat_max": float(self.rhat.max()),
            "rhat_at": int(np.argmax(self.rhat)),
            "ess_bulk_min": float(self.ess_bulk.min()),
            "ess_bulk_at": int(np.argmin(self.ess_bulk)),
            "ess_tail_min": float(self.ess_tail.min()),
            "ess_tail_at": int(np.argmin(self.ess_tail)),
        }


def _arr(x: Any) -> Array:
    return np.array(x, dtype=np.float64)  # a copy: constant quantities are set in place


def summarise(draws: Array) -> Summary:
    """The :class:`Summary` of ``draws`` of shape ``(quantities, chains, draws)``.

    A quantity that takes one value in every draw (a fraction of contacts whose bin no draw
    reaches, say) is known exactly: its standard errors are 0, its R-hat 1 and its ESS the
    number of draws (arviz-stats divides 0 by 0 there).

    Examples
    --------
    >>> rng = np.random.default_rng(1)
    >>> s = summarise(np.stack([rng.normal(size=(4, 200)), np.zeros((4, 200))]))
    >>> bool(s.rhat[0] < 1.05), float(s.rhat[1]), float(s.ess_bulk[1]), float(s.mean_mcse[1])
    (True, 1.0, 800.0, 0.0)
    """
    # imported here for start-up time: arviz-stats (with xarray) takes about 1.8 s, which
    # every command that never summarises chains (``figures --only 4``, ``solve``) would pay
    from arviz_stats.base import array_stats  # type: ignore[attr-defined]

    st = array_stats
    if draws.shape[0] == 0:
        none = np.zeros(0)
        return Summary(none, none, none, none, np.zeros((len(LEVELS), 0)),
                       np.zeros((len(LEVELS), 0)), none, none, none)  # fmt: skip
    pooled = draws.reshape(draws.shape[0], -1)
    # every quantity in units of a power of two near its largest draw: exact (the results
    # are the same bits), and squares of forces near 1e300 or 1e-300 g neither overflow nor
    # underflow
    power = exponent(np.max(np.abs(pooled), axis=1))
    unit = np.ldexp(draws, -power[:, None, None])
    flat = unit.reshape(unit.shape[0], -1)
    with np.errstate(divide="ignore", invalid="ignore"):  # constant quantities: set below
        parts = dict(
            mean=np.ldexp(flat.mean(axis=1), power),
            mean_mcse=np.ldexp(_arr(st.mcse(unit, method="mean")), power),
            std=np.ldexp(flat.std(axis=1, ddof=1), power),
            std_mcse=np.ldexp(_arr(st.mcse(unit, method="sd")), power),
            quantiles=np.ldexp(np.quantile(flat, LEVELS, axis=1), power),
            quantiles_mcse=np.ldexp(
                np.stack([_arr(st.mcse(unit, method="quantile", prob=q)) for q in LEVELS]),
                power,
            ),
            rhat=_arr(st.rhat(unit, method="rank")),
            ess_bulk=_arr(st.ess(unit, method="bulk")),
            ess_tail=_arr(st.ess(unit, method="tail", prob=(0.05, 0.95))),
        )
    fixed = np.ptp(pooled, axis=1) == 0
    if np.any(fixed):
        parts["mean_mcse"][fixed] = parts["std_mcse"][fixed] = 0.0
        parts["quantiles_mcse"][:, fixed] = 0.0
        parts["rhat"][fixed] = 1.0
        parts["ess_bulk"][fixed] = parts["ess_tail"][fixed] = float(pooled.shape[1])
    return Summary(**parts)
