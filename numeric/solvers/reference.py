"""Eq. (4) evaluated at 50 significant digits with mpmath (the reference solver).

The inputs are the packing's double-precision numbers, taken exactly; every elementary
function, product and sum is then carried at ``dps`` digits.  Prefix products make it O(N)
(mpmath's exponent range is unbounded, so no logarithms are needed).  The arithmetic follows
eq. (4) directly; it shares no code with the double-precision solvers.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import ParameterError
from mumodel.numeric.packing import Packing

if TYPE_CHECKING:
    import mpmath

__all__ = ["DPS", "MAX_NUMBERS", "solve_mpmath", "solve_mpmath_mp"]

DPS = 50
MAX_NUMBERS = 200_000
"""Largest ``K * N`` the reference solver accepts (about 10 s of 50-digit arithmetic)."""


def _eta(mu: mpmath.mpf, a: mpmath.mpf) -> mpmath.mpf:
    import mpmath  # here, not at the top: numeric commands start without it

    ta = mpmath.tan(a)
    return (1 + mu * ta) / (ta - mu)


def _vartheta(mu: mpmath.mpf, a: mpmath.mpf) -> mpmath.mpf:
    import mpmath

    return mpmath.sin(a) - mu * mpmath.cos(a)


def solve_mpmath_mp(p: Packing, k: int = 0, dps: int = DPS, g: int = 1) -> list[mpmath.mpf]:
    """``P_{i,i+1}`` of configuration ``k`` as mpmath numbers at ``dps`` digits."""
    import mpmath

    with mpmath.workdps(dps):
        mpf = mpmath.mpf
        mu = [mpf(float(x)) for x in p.mu[k]]
        al = [mpf(float(x)) for x in p.alpha[k]]
        sg = [mpf(float(x)) for x in p.sigma[k]]
        ms = [mpf(float(x)) for x in p.m[k]]
        mu_top, al_top = mpf(float(p.top_mu[k])), mpf(float(p.top_alpha[k]))
        p0 = mpf(float(p.P0[k]))
        eta = [_eta(u, a) for u, a in zip(mu, al, strict=True)]
        vt = [_vartheta(u, a) for u, a in zip(mu, al, strict=True)]
        # the float inputs make tan(alpha) = mu hold only to rounding: treat that as singular
        tiny = mpmath.mpf(1e-12)
        if any(abs(v) < tiny for v in vt) or abs(_vartheta(mu_top, al_top)) < tiny:
            raise ParameterError(
                "method mpmath: eq. (4) is singular at mu = tan(alpha); use method iterative"
            )
        eta_prev = [_eta(mu_top, al_top), *eta[:-1]]
        out: list[mpmath.mpf] = []
        c = mpf(1)  # C_i = prod_{n<=i} t_n
        s = mpf(0)  # sum_{k<=i} a_k / C_k
        for i in range(len(mu)):
            c *= (eta_prev[i] - sg[i]) / (eta[i] + sg[i])
            if c == 0:
                raise ParameterError(
                    f"method mpmath: eta_{{{i - 1},{i}}} = sigma_{i}; use method iterative"
                )
            s += ms[i] / (eta[i] + sg[i]) / c
            out.append((g * c * s + p0 * _vartheta(mu_top, al_top) * c) / vt[i])
        return out


def solve_mpmath(p: Packing, dps: int = DPS) -> NDArray[np.float64]:
    """Normal forces ``P_{i,i+1}`` (mass units), rounded to double from ``dps`` digits."""
    kk, n = p.shape
    if kk * n > MAX_NUMBERS:
        raise ParameterError(
            f"method mpmath: at most {MAX_NUMBERS} configurations x grains (got {kk * n}); "
            "it is the slow 50-digit reference"
        )
    out = np.empty((kk, n))
    for k in range(kk):
        out[k] = [float(x) for x in solve_mpmath_mp(p, k, dps)]
    return out
