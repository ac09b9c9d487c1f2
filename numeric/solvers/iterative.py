"""Grain-by-grain recursion ``P_{i,i+1} = source_i + gain_i P_{i-1,i}``.

Both coefficients come from the generated kernels ``recursion_source`` and
``recursion_gain`` (the recursion with ``N_i`` eliminated, in theta/vartheta form), so the
solver needs no special case at ``tan alpha = mu``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.packing import Packing, compact

__all__ = ["recursion_coefficients", "run_recursion", "solve_iterative"]

Array = NDArray[np.float64]

TILE = 2**16
"""Numbers per tile (configurations x contacts) whose coefficients are computed at once."""


def _coefficients(
    p: Packing, rows: slice, cols: slice, g: float, alpha: Array | float, mass: Array | float
) -> tuple[Array, Array]:
    s0, e0 = cols.start, cols.stop
    mu = p.mu[rows, s0:e0]
    if s0 == 0:
        mu_prev = np.concatenate([p.top_mu[rows, None], mu[:, :-1]], axis=1)
    else:
        mu_prev = p.mu[rows, s0 - 1 : e0 - 1]
    al: Array | float
    al_prev: Array | float
    if isinstance(alpha, float):
        al = alpha
        top = p.top_alpha[rows]
        if s0 > 0 or bool(np.all(top == alpha)):
            al_prev = alpha
        else:
            al_prev = np.concatenate(
                [top[:, None], np.full((mu.shape[0], e0 - s0 - 1), alpha)], axis=1
            )
    else:
        al = alpha[rows, s0:e0]
        if s0 == 0:
            al_prev = np.concatenate([p.top_alpha[rows, None], al[:, :-1]], axis=1)
        else:
            al_prev = alpha[rows, s0 - 1 : e0 - 1]
    m = mass if isinstance(mass, float) else mass[rows, s0:e0]
    sigma = p.sigma[rows, s0:e0]
    source = np.broadcast_to(np.asarray(kern.recursion_source(m, g, sigma, mu, al)), mu.shape)
    gain = np.broadcast_to(
        np.asarray(kern.recursion_gain(sigma, mu_prev, al_prev, mu, al)), mu.shape
    )
    return np.asarray(source, dtype=np.float64), np.asarray(gain, dtype=np.float64)


def recursion_coefficients(p: Packing, g: float = 1.0) -> tuple[Array, Array]:
    """``(source, gain)`` of shape ``(K, N)``: ``P_i = source_i + gain_i P_{i-1}``."""
    return _coefficients(
        p, slice(0, p.shape[0]), slice(0, p.shape[1]), g, compact(p.alpha), compact(p.m)
    )


_FEW_CHAINS = 4
"""Up to this many chains the recursion runs chain by chain in Python floats (measured: at
10^5 grains one chain takes about 20 ms, the per-step NumPy loop 230 ms for two chains)."""


def run_recursion(source: Array, gain: Array, start: Array) -> Array:
    """Run ``x_i = source_i + gain_i x_{i-1}`` from ``x_{-1} = start`` along axis 1.

    Examples
    --------
    >>> run_recursion(np.ones((1, 3)), np.full((1, 3), 0.5), np.zeros(1)).tolist()
    [[1.0, 1.5, 1.75]]
    """
    k, n = source.shape
    if k <= _FEW_CHAINS:
        # few long chains (one packing, or its sensitivities): a plain Python loop over floats
        # per chain beats three NumPy calls per step
        rows = []
        for c in range(k):
            s, gn = source[c].tolist(), gain[c].tolist()
            x = float(start[c])
            row = [0.0] * n
            for j in range(n):
                x = s[j] + gn[j] * x
                row[j] = x
            rows.append(row)
        return np.asarray(rows, dtype=np.float64).reshape(k, n)
    # walk along the grains with configurations contiguous in memory
    src_t = np.ascontiguousarray(source.T)
    gain_t = np.ascontiguousarray(gain.T)
    out_t = np.empty((n, k), dtype=np.float64)
    xs = start.astype(np.float64, copy=True)
    for j in range(n):
        np.multiply(gain_t[j], xs, out=xs)
        np.add(xs, src_t[j], out=xs)
        out_t[j] = xs
    return np.ascontiguousarray(out_t.T)


def solve_iterative(p: Packing, g: float = 1.0) -> Array:
    """Normal forces ``P_{i,i+1}`` (mass units) by the recursion.

    Examples
    --------
    >>> from mumodel.numeric.packing import Packing
    >>> P = solve_iterative(Packing.homogeneous(grains=2, mu=0.0, sigma=0.0, alpha_deg=60))
    >>> P.round(6).tolist()  # smooth walls and contacts: theta P = weight, theta = cos 60
    [[20.0, 40.0]]
    """
    kk, n = p.shape
    alpha, mass = compact(p.alpha), compact(p.m)
    if kk == 1:
        source, gain = _coefficients(p, slice(0, 1), slice(0, n), g, alpha, mass)
        return run_recursion(source, gain, p.P0)
    block = min(n, 64)
    rows = max(1, TILE // block)
    out = np.empty(p.shape)
    for r0 in range(0, kk, rows):
        r1 = min(r0 + rows, kk)
        x = p.P0[r0:r1]
        for s0 in range(0, n, block):
            e0 = min(s0 + block, n)
            source, gain = _coefficients(p, slice(r0, r1), slice(s0, e0), g, alpha, mass)
            part = run_recursion(source, gain, x)
            out[r0:r1, s0:e0] = part
            x = part[:, -1]
    return out
