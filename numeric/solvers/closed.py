"""The paper's closed form (eq. (4)) evaluated in O(N).

With the prefix products ``C_{s,i} = prod_{n=s}^{i} t_n`` eq. (4) reads

.. math:: Q_i = \\vartheta_{i,i+1} P_{i,i+1} = C_{s,i}\\Big(Q_{s-1}
          + g \\sum_{k=s}^{i} \\frac{a_k}{C_{s,k}}\\Big),\\qquad
          a_k = \\frac{m_k}{\\eta_{k,k+1}+\\sigma_k},

for ``s = 0`` with ``Q_{-1} = \\vartheta_{-1,0} P_0`` — and, because ``T_{k+1,i} =
T_{k+1,s-1} T_{s,i}``, for any block start ``s`` with the contact ``s-1`` playing the part of
the top contact (eq. (4)'s own overweight term).  The chain is therefore evaluated in blocks of
:data:`BLOCK` contacts with ``cumprod``/``cumsum``, vectorised over configurations; a block
whose products underflow or overflow is redone in logarithms (``cumsum`` of ``log t`` and
``logaddexp.accumulate``).  The form needs ``t_n > 0`` (``eta_{n-1,n} > sigma_n``) and
``vartheta != 0``; elsewhere use the iterative solver.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.packing import NEAR_SINGULAR, Packing, compact

__all__ = ["BLOCK", "solve_closed"]

Array = NDArray[np.float64]

BLOCK = 256
"""Contacts per block of prefix products."""


def _block_log(t: Array, a: Array, q_start: Array, g: float) -> Array:
    log_c = np.cumsum(np.log(t), axis=1)
    log_s = np.logaddexp.accumulate(np.log(a) - log_c, axis=1)
    with np.errstate(under="ignore"):
        return np.asarray(g * np.exp(log_c + log_s) + q_start[:, None] * np.exp(log_c))


def _block(t: Array, a: Array, q_start: Array, g: float) -> Array:
    with np.errstate(under="ignore", over="ignore", divide="ignore", invalid="ignore"):
        c = np.cumprod(t, axis=1)
        if bool(np.all((c > 1e-280) & (c < 1e280))):
            q = c * (q_start[:, None] + g * np.cumsum(a / c, axis=1))
            # a heavy grain over a small product overflows a / c though q is finite (1e30 g
            # grains at t = 0.08: a / c reached 1e309 at the 256th contact, q is 5e29 g)
            if bool(np.all(np.isfinite(q))):
                return np.asarray(q)
    return _block_log(t, a, q_start, g)


# within NEAR_SINGULAR of vartheta = 0, relative to its terms, eq. (4) divides their rounding
# by almost nothing, so the closed method refuses; the recursion has no such division


def _near_singular(vt: Array, mu: Array, alpha: Array | float) -> Array:
    """Where ``vartheta = sin(alpha) - mu cos(alpha)`` is within :data:`NEAR_SINGULAR` of 0
    relative to its terms, whose rounding it carries (a small angle alone is exact)."""
    scale = np.maximum(np.sin(alpha), mu * np.cos(alpha))
    return np.asarray(np.abs(vt) < NEAR_SINGULAR * scale)


def _singular(where: str, k: int, i: int) -> ParameterError:
    label = f"({i},{i + 1})" if where == "contact" else "(-1,0)"
    return ParameterError(
        f"method closed: eq. (4) is singular at mu = tan(alpha) and inaccurate where "
        f"|vartheta| < {NEAR_SINGULAR:g} max(sin(alpha), mu cos(alpha)) ({where} {label}, "
        f"configuration {k}); use method iterative or linear"
    )


def _sub(a: Array | float, r0: int, r1: int, s: int, e: int) -> Array | float:
    return a if isinstance(a, float) else a[r0:r1, s:e]


def solve_closed(p: Packing, g: float = 1.0, block: int = BLOCK) -> Array:
    """Normal forces ``P_{i,i+1}`` (mass units) from eq. (4).

    The work is done in tiles of about ``2**16`` numbers (rows of configurations times
    :data:`BLOCK` contacts) so that temporaries stay in cache.

    Examples
    --------
    >>> from mumodel.numeric.packing import Packing
    >>> P = solve_closed(Packing.homogeneous(grains=2000, mu=0.65, sigma=0.25))
    >>> round(float(P[0, -1]), 4)  # saturation m/(2 sigma vartheta)
    80.8122
    """
    kk, n_total = p.shape
    alpha, mass = compact(p.alpha), compact(p.m)
    vt_top = np.asarray(kern.vartheta(p.top_mu, p.top_alpha))
    bad_top = _near_singular(vt_top, p.top_mu, p.top_alpha)
    if np.any(bad_top):
        raise _singular("top contact", int(np.argmax(bad_top)), -1)
    eta_top = np.asarray(kern.eta(p.top_mu, p.top_alpha))
    out = np.empty(p.shape)
    rows = max(1, 2**16 // min(block, n_total))
    for r0 in range(0, kk, rows):
        r1 = min(r0 + rows, kk)
        q_start = p.P0[r0:r1] * vt_top[r0:r1]
        eta_last = eta_top[r0:r1]
        for s0 in range(0, n_total, block):
            e0 = min(s0 + block, n_total)
            mu = p.mu[r0:r1, s0:e0]
            al = _sub(alpha, r0, r1, s0, e0)
            vt = np.asarray(kern.vartheta(mu, al))
            bad = _near_singular(vt, mu, al)
            if np.any(bad):
                k, i = np.argwhere(bad)[0]
                raise _singular("contact", int(r0 + k), int(s0 + i))
            eta = np.asarray(kern.eta(mu, al))
            eta_prev = np.concatenate([eta_last[:, None], eta[:, :-1]], axis=1)
            sigma = p.sigma[r0:r1, s0:e0]
            t = np.asarray(kern.transfer(eta_prev, eta, sigma))
            if np.any(t <= 0):
                k, n = np.argwhere(t <= 0)[0]
                if eta[k, n] + sigma[k, n] <= 0:  # the denominator: mu beyond tan(alpha)
                    need = f"eta_{{{s0 + n},{s0 + n + 1}}} + sigma_{s0 + n} > 0"
                    got = f"eta = {eta[k, n]:g}"
                else:
                    need = f"eta_{{{s0 + n - 1},{s0 + n}}} > sigma_{s0 + n}"
                    got = f"eta = {eta_prev[k, n]:g}"
                raise ParameterError(
                    f"method closed: needs {need} (configuration {r0 + k}: {got}, sigma = "
                    f"{sigma[k, n]:g}); use method iterative"
                )
            a = np.broadcast_to(
                np.asarray(kern.closed_source(_sub(mass, r0, r1, s0, e0), eta, sigma)), t.shape
            )
            if np.any(a <= 0):
                k, n = np.argwhere(a <= 0)[0]
                raise ParameterError(
                    f"method closed: needs eta_{{{s0 + n},{s0 + n + 1}}} + sigma_{s0 + n} > 0 "
                    f"(configuration {r0 + k}); use method iterative"
                )
            q = _block(t, a, q_start, g)
            out[r0:r1, s0:e0] = q / vt
            q_start = q[:, -1]
            eta_last = eta[:, -1]
    return out
