"""The paper's closed form (eq. 3) evaluated in O(N).

``T_{k+1,i} = C_i / C_k`` with the prefix products ``C_i = prod_{n<=i} t_n``, so

.. math:: \\vartheta_{i,i+1} P_{i,i+1} = g\\, C_i \\sum_{k\\le i} \\frac{a_k}{C_k}
          + P_0 \\vartheta_{-1,0} C_i,\\qquad a_k = \\frac{m_k}{\\eta_{k,k+1}+\\sigma_k}.

Products and the running sum are carried in logarithms (``cumsum`` and
``logaddexp.accumulate``), so chains of millions of grains neither underflow nor overflow.
The form needs ``t_n > 0`` (``eta_{n-1,n} > sigma_n``) and ``vartheta != 0``; elsewhere use the
iterative solver.
"""

from __future__ import annotations

import numpy as np
from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.packing import Packing
from numpy.typing import NDArray

__all__ = ["solve_closed"]

Array = NDArray[np.float64]


def solve_closed(p: Packing, g: float = 1.0) -> Array:
    """Normal forces ``P_{i,i+1}`` (mass units) from eq. 3.

    Examples
    --------
    >>> from mumodel.numeric.packing import Packing
    >>> P = solve_closed(Packing.homogeneous(grains=2000, mu=0.65, sigma=0.25))
    >>> round(float(P[0, -1]), 4)  # saturation m/(2 sigma vartheta)
    80.8122
    """
    vt = np.asarray(kern.vartheta(p.mu, p.alpha))
    vt_top = np.asarray(kern.vartheta(p.top_mu, p.top_alpha))
    for arr, where in ((vt, "contact"), (vt_top[:, None], "top contact")):
        bad = np.abs(arr) < 1e-12  # mu = tan(alpha) up to rounding
        if np.any(bad):
            k, i = np.argwhere(bad)[0]
            label = f"({i},{i + 1})" if where == "contact" else "(-1,0)"
            raise ParameterError(
                f"method closed: eq. 3 is singular at mu = tan(alpha) ({where} {label}, "
                f"configuration {k}); use method iterative or linear"
            )
    eta = np.asarray(kern.eta(p.mu, p.alpha))
    eta_top = np.asarray(kern.eta(p.top_mu, p.top_alpha))
    eta_prev = np.concatenate([eta_top[:, None], eta[:, :-1]], axis=1)
    t = np.asarray(kern.transfer(eta_prev, eta, p.sigma))
    if np.any(t <= 0):
        k, n = np.argwhere(t <= 0)[0]
        raise ParameterError(
            f"method closed: needs eta_{{{n - 1},{n}}} > sigma_{n} (configuration {k}, grain "
            f"{n}: eta = {eta_prev[k, n]:g}, sigma = {p.sigma[k, n]:g}); use method iterative"
        )
    a = np.asarray(kern.closed_source(p.m, eta, p.sigma))
    if np.any(a <= 0):
        k, n = np.argwhere(a <= 0)[0]
        raise ParameterError(
            f"method closed: needs eta_{{{n},{n + 1}}} + sigma_{n} > 0 (configuration {k}); "
            "use method iterative"
        )
    log_c = np.cumsum(np.log(t), axis=1)
    log_s = np.logaddexp.accumulate(np.log(a) - log_c, axis=1)
    q = g * np.exp(log_c + log_s)
    q_top = p.P0 * vt_top
    with np.errstate(under="ignore"):
        q += q_top[:, None] * np.exp(log_c)
    return np.asarray(q / vt, dtype=np.float64)
