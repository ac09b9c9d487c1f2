"""What ``mumodel sample`` reports beyond the per-contact diagnostics: the distribution of the
normalised force ``f = P / <P>`` over depth bands, its tail beside ``exp(-f)`` and the
Gaussian, the correlation of neighbouring contacts, and the mu-model ensemble on the same
support.

The normalisation is per contact (``<P_i>`` the sample mean of contact ``i``), so ``f`` has
mean 1 in every band.  The bands cut the contacts ``0..N-1`` into :data:`BANDS` groups of
consecutive contacts (top to bottom; fewer when the column is shorter).  The Gaussian beside
the tail has the band's mean 1 and standard deviation of ``f``; ``exp(-f)`` is the
force network ensemble's classical tail (Snoeijer et al. 2004).

Examples
--------
>>> import numpy as np
>>> P = np.random.default_rng(0).exponential(size=(3, 20000)) + 1e-9
>>> d = force_distribution(P)
>>> [b["contacts"] for b in d["bands"]]
[[0, 0], [1, 1], [2, 2]]
>>> t = d["bands"][0]["tail"][1]
>>> t["f"], round(t["sampled"], 2), round(t["exp"], 3)
(2.0, 0.14, 0.135)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.special import ndtr

from mumodel.numeric.binary_scale import exponent
from mumodel.numeric.ensemble import EnsembleSpec, ensemble_packing
from mumodel.numeric.envelope import StaticProblem
from mumodel.numeric.sampling.diagnostics import LEVELS
from mumodel.numeric.solvers import solve

__all__ = [
    "BANDS",
    "BIN_WIDTH",
    "TAIL_POINTS",
    "force_distribution",
    "mu_model_ensemble",
    "neighbour_correlation",
]

Array = NDArray[np.float64]

BANDS = 3
"""Depth bands of the force distribution."""
BIN_WIDTH = 0.1
"""Width of the histogram bins of ``f``."""
TAIL_POINTS = (1.5, 2.0, 2.5, 3.0)
"""Values of ``f`` at which the tail ``Prob(f > x)`` is reported."""


def force_distribution(P: Array) -> dict[str, Any]:
    """Histogram and tail of ``f = P_i / <P_i>`` per depth band; ``P`` is
    ``(contacts, draws)`` (every chain's draws pooled)."""
    n = P.shape[0]
    f = P / P.mean(axis=1, keepdims=True)
    cuts = np.array_split(np.arange(n), min(BANDS, n))
    bands = []
    for idx in cuts:
        vals = f[idx].ravel()
        top = max(BIN_WIDTH, math.ceil(float(vals.max()) / BIN_WIDTH) * BIN_WIDTH)
        edges = np.arange(0.0, top + BIN_WIDTH / 2, BIN_WIDTH)
        counts, edges = np.histogram(vals, bins=edges)
        sd = float(vals.std(ddof=1))
        tail = [
            {
                "f": x,
                "sampled": float(np.mean(vals > x)),
                "exp": math.exp(-x),
                "gaussian": float(ndtr(-(x - 1.0) / sd)) if sd > 0 else 0.0,
            }
            for x in TAIL_POINTS
        ]
        bands.append(
            {
                "contacts": [int(idx[0]), int(idx[-1])],
                "draws": int(vals.size),
                "std_f": sd,
                "bin_edges": edges.tolist(),
                "counts": counts.tolist(),
                "tail": tail,
            }
        )
    return {
        "normalisation": "f = P_i / <P_i>, the sample mean of each contact",
        "bin_width": BIN_WIDTH,
        "bands": bands,
    }


def neighbour_correlation(P: Array) -> list[float]:
    """Pearson correlation of ``P_i`` and ``P_{i+1}`` for ``i = 0..N-2`` (``(contacts,
    draws)``; 0 where a contact does not vary)."""
    out = []
    # in units of a power of two near each contact's largest force (exact: the same bits),
    # so that squares of forces near 1e300 g do not overflow
    top = np.max(np.abs(P), axis=1) if P.size else np.ones(P.shape[0])
    unit = np.ldexp(P, -exponent(top)[:, None])
    for i in range(P.shape[0] - 1):
        a, b = unit[i], unit[i + 1]
        sa, sb = float(a.std()), float(b.std())
        out.append(
            0.0
            if sa == 0 or sb == 0
            else float(np.mean((a - a.mean()) * (b - b.mean())) / (sa * sb))
        )
    return out


def mu_model_ensemble(prob: StaticProblem, configs: int, seed: int) -> tuple[Array, dict[str, Any]]:
    """The mu-model ensemble on the same support: ``mu_i ~ U[0, mu_max]``, ``sigma_i ~
    U[0, sigma_max]`` per contact (the ensemble's draws, :mod:`mumodel.numeric.ensemble`),
    each packing solved exactly; returns ``P`` as ``(contacts, configs)`` and the statistics
    (mean, std and the quantiles :data:`~.diagnostics.LEVELS` per contact).  The ensemble's
    top contact has the friction of contact 0."""
    spec = EnsembleSpec(
        configs=configs,
        grains=prob.grains,
        mu_range=(0.0, float(prob.mu_max[0])),
        sigma_range=(0.0, float(prob.sigma_max[0])),
        alpha=float(prob.alpha[0]),
        mass=float(prob.mass[0]),
        seed=seed,
        overweight=prob.P0,
    )
    P = np.asarray(solve(ensemble_packing(spec), method="closed").P, dtype=np.float64).T
    stats = {
        "draws": (
            "mu_i ~ U[0, mu_max], sigma_i ~ U[0, sigma_max] per contact, independent; the "
            "top contact takes the mu of contact 0 (the ensemble's convention)"
        ),
        "configs": configs,
        "seed": seed,
        "mean": P.mean(axis=1).tolist(),
        "std": P.std(axis=1, ddof=1).tolist(),
        "quantiles": {str(q): np.quantile(P, q, axis=1).tolist() for q in LEVELS},
    }
    return P, stats
