"""Grain-by-grain recursion ``P_{i,i+1} = source_i + gain_i P_{i-1,i}``.

Both coefficients come from the generated kernels ``recursion_source`` and
``recursion_gain`` (the recursion with ``N_i`` eliminated, in theta/vartheta form), so the
solver needs no special case at ``tan alpha = mu``.
"""

from __future__ import annotations

import numpy as np
from mumodel.numeric import _kernels as kern
from mumodel.numeric.packing import Packing
from numpy.typing import NDArray

__all__ = ["recursion_coefficients", "solve_iterative"]

Array = NDArray[np.float64]


def recursion_coefficients(p: Packing, g: float = 1.0) -> tuple[Array, Array]:
    """``(source, gain)`` of shape ``(K, N)``: ``P_i = source_i + gain_i P_{i-1}``."""
    mu_prev = np.concatenate([p.top_mu[:, None], p.mu[:, :-1]], axis=1)
    alpha_prev = np.concatenate([p.top_alpha[:, None], p.alpha[:, :-1]], axis=1)
    source = np.asarray(kern.recursion_source(p.m, g, p.sigma, p.mu, p.alpha), dtype=np.float64)
    gain = np.asarray(
        kern.recursion_gain(p.sigma, mu_prev, alpha_prev, p.mu, p.alpha), dtype=np.float64
    )
    return source, gain


def run_recursion(source: Array, gain: Array, start: Array) -> Array:
    """Run ``x_i = source_i + gain_i x_{i-1}`` from ``x_{-1} = start`` along axis 1."""
    k, n = source.shape
    out = np.empty((k, n), dtype=np.float64)
    if k == 1:
        # one long chain: a plain Python loop over floats beats per-step NumPy calls
        s, gn = source[0].tolist(), gain[0].tolist()
        x = float(start[0])
        row = [0.0] * n
        for j in range(n):
            x = s[j] + gn[j] * x
            row[j] = x
        out[0] = row
        return out
    xs = start.astype(np.float64, copy=True)
    for j in range(n):
        xs = source[:, j] + gain[:, j] * xs
        out[:, j] = xs
    return out


def solve_iterative(p: Packing) -> Array:
    """Normal forces ``P_{i,i+1}`` (mass units) by the recursion.

    Examples
    --------
    >>> from mumodel.numeric.packing import Packing
    >>> P = solve_iterative(Packing.homogeneous(grains=2, mu=0.0, sigma=0.0, alpha_deg=60))
    >>> P.round(6).tolist()  # smooth walls and contacts: theta P = weight, theta = cos 60
    [[20.0, 40.0]]
    """
    source, gain = recursion_coefficients(p)
    return run_recursion(source, gain, p.P0)
