"""The classical two-parameter Janssen fit ``p(z) = p_inf (1 - exp(-z/lambda))``.

``z`` is the filled mass (g) and ``lambda`` a decay length in the same unit, as the paper's
eq. (1) written against filled mass instead of depth.  The form has no overweight term:
``p(0) = 0``.  Fitted beside the mu-model on the same data and with the same weights, so a
user sees what the mu-model adds.  For a homogeneous packing without overweight the
mu-model's normal force is exactly of this form at the contacts, ``P = P_inf (1 - t^{i+1})``,
with ``lambda = m / (-ln t)``.

Examples
--------
>>> z = np.array([10.0, 20.0, 40.0, 80.0])
>>> fit = fit_janssen(z, 80 * (1 - np.exp(-z / 25)), None)
>>> round(fit.p_inf, 6), round(fit.decay_length, 6)
(80.0, 25.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares

from mumodel.numeric.binary_scale import exponent
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.fit.data import MeasuredCurve
from mumodel.numeric.fit.statistics import LSQ_OPTIONS, Uncertainty, summarize
from mumodel.numeric.frozen import FrozenArrays

__all__ = ["JanssenFit", "fit_janssen", "janssen_curve"]

Array = NDArray[np.float64]

NAMES = ("p_inf", "lambda")


def janssen_curve(z: Array, p_inf: float, lam: float) -> tuple[Array, Array]:
    """``p(z)`` and its Jacobian ``(n, 2)`` with respect to ``(p_inf, lambda)``."""
    e = np.exp(-z / lam)
    rise = -np.expm1(-z / lam)  # 1 - e without losing everything where z << lambda
    value = p_inf * rise
    jac = np.stack([rise, -p_inf * e * z / lam**2], axis=1)
    return value, jac


@dataclass(frozen=True)
class JanssenFit(FrozenArrays):
    """Result of :func:`fit_janssen`."""

    p_inf: float
    decay_length: float
    stats: Uncertainty
    model: Array
    """Fitted ``p`` at the data's filled masses."""
    at_bound: list[str]

    def at(self, z: Array) -> Array:
        """The fitted law ``p(z) = p_inf (1 - exp(-z/lambda))`` at the filled masses ``z``."""
        return janssen_curve(z, self.p_inf, self.decay_length)[0]


def fit_janssen(z: Array, y: Array, u: Array | None) -> JanssenFit:
    """Weighted least squares of the two-parameter Janssen form (bounds ``p_inf >= 0``,
    ``lambda > 0``); several start values, the best kept.

    The optimiser works in units of powers of two near the largest filled and apparent mass
    and near the median uncertainty in those units (exact scalings): its tolerances are
    absolute, so data near 1e-30 g, or uncertainties of 1e8 g, would otherwise stop it at its
    start.

    Raises
    ------
    ParameterError
        ``z`` (the filled mass), ``y`` (the apparent mass) or ``u`` (their uncertainties) is
        not as a :class:`~.data.MeasuredCurve` holds them, or there are fewer than 2 points.
    """
    curve = MeasuredCurve(z, y, u)  # one-dimensional, equal lengths, in the data's ranges
    if curve.size < 2:
        raise ParameterError(f"the Janssen fit needs at least 2 points (got {curve.size})")
    z, y, u = curve.filled_mass, curve.apparent_mass, curve.uncertainty
    zs = float(np.ldexp(1.0, exponent(np.max(np.abs(z), initial=0.0))))
    ys = float(np.ldexp(1.0, exponent(np.max(np.abs(y), initial=0.0))))
    Z, Y = z / zs, y / ys
    ws = 1.0 if u is None else float(np.ldexp(1.0, exponent(np.median(u / ys))))
    W = np.ones_like(y) if u is None else u / ys / ws
    zpos = Z[Z > 0]
    scale = float(np.median(zpos)) if zpos.size else 1.0
    zmax = float(np.max(Z)) if Z.size else 1.0
    lo = np.array([0.0, 1e-9 * max(zmax, 1.0)])
    hi = np.array([np.inf, np.inf])

    def fun(x: Array) -> Array:
        return np.asarray((janssen_curve(Z, x[0], x[1])[0] - Y) / W, dtype=np.float64)

    def jac(x: Array) -> Array:
        return np.asarray(janssen_curve(Z, x[0], x[1])[1] / W[:, None], dtype=np.float64)

    best = None
    p0 = max(float(np.max(Y)), 1e-6)
    for lam0 in (0.5 * scale, 2.0 * scale, max(zmax, 1.0)):
        res = least_squares(
            fun,
            np.clip([p0, lam0], lo * 1.0001 + 1e-12, None),
            jac=jac,
            bounds=(lo, hi),
            **LSQ_OPTIONS,
            max_nfev=2000,
        )
        if best is None or res.cost < best.cost:
            best = res
    assert best is not None
    x = best.x * [ys, zs]
    at_bound = [NAMES[j] for j in range(2) if best.active_mask[j] != 0]
    # residuals and Jacobian in the data's units: weighted ones are the same, plain ones in g
    unit = ys if u is None else 1.0 / ws
    stats = summarize(NAMES, x, best.jac * unit / [ys, zs], best.fun * unit, given=u is not None)
    model = janssen_curve(z, x[0], x[1])[0]
    return JanssenFit(float(x[0]), float(x[1]), stats, model, at_bound)
