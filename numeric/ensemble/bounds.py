"""Bounds on the apparent mass that hold for every packing in an ensemble's parameter box.

The recursion is ``P_i = s_i + g_i P_{i-1}`` (``P_{-1} = P0``) with

    s_i = m / (theta_i + sigma_i vartheta_i),
    g_i = (theta_{i-1} - sigma_i vartheta_{i-1}) / (theta_i + sigma_i vartheta_i)

(the generated kernels ``recursion_source_vt`` and ``recursion_gain_vt``).  Each is a ratio of
functions affine in each of ``mu_{i-1,i}``, ``mu_{i,i+1}``, ``sigma_i`` with a positive
denominator, so over the box its extremes sit at the box's corners; with ``s, g > 0`` (the
domain of :class:`~mumodel.numeric.ensemble.spec.EnsembleSpec`) every ``P_i`` lies in
``[Lo_i, Hi_i]`` with the corner recursions ``Lo_i = s_min + g_min Lo_{i-1}`` and
``Hi_i = s_max + g_max Hi_{i-1}``, written in closed form.

A second upper bound telescopes: ``sigma vartheta >= 0`` gives ``g_i <= theta_{i-1}/theta_i``,
so any product of consecutive gains is at most ``R = theta(mu_hi)/theta(mu_lo)`` (theta grows
with mu) and ``P_i <= R ((i + 1) s_max + P0)``.  ``Hi_i`` is the smaller of the two (the corner
bound grows geometrically when ``g_max > 1``, the telescoped one only linearly).

Examples
--------
>>> lo, hi = histogram_bounds(3, (0.65, 0.65), (0.25, 0.25), math.pi / 4, 10.0)
>>> bool(np.allclose(lo, hi))  # a box of one point: the homogeneous packing
True
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern

__all__ = ["box_center", "coefficient_extremes", "gain_ratio_bound", "histogram_bounds"]

Array = NDArray[np.float64]


def coefficient_extremes(
    mu: tuple[float, float], sg: tuple[float, float], alpha: float, mass: float
) -> tuple[float, float, float, float]:
    """``(s_min, s_max, g_min, g_max)`` of the recursion over the corners of the box."""
    vt = {u: float(kern.vartheta(u, alpha)) for u in mu}
    th = {u: float(kern.theta(u, alpha)) for u in mu}
    s = [float(kern.recursion_source_vt(mass, 1.0, b, vt[u], th[u])) for u in mu for b in sg]
    g = [
        float(kern.recursion_gain_vt(b, vt[up], th[up], vt[u], th[u]))
        for up in mu
        for u in mu
        for b in sg
    ]
    return min(s), max(s), min(g), max(g)


def gain_ratio_bound(mu: tuple[float, float], alpha: float) -> float:
    """``R = theta(mu_hi) / theta(mu_lo)``: a bound on every product of consecutive gains."""
    return float(kern.theta(mu[1], alpha)) / float(kern.theta(mu[0], alpha))


def _affine_orbit(s: float, g: float, p0: float, n: int) -> Array:
    """``x_i = s + g x_{i-1}``, ``x_{-1} = p0``, for ``i = 0 .. n-1`` in closed form."""
    k = np.arange(1, n + 1, dtype=np.float64)
    with np.errstate(over="ignore", invalid="ignore"):
        if g == 1.0:
            return p0 + k * s
        lg = math.log(g)
        power = np.exp(k * lg)
        # sum_{j<k} g^j = (g^k - 1)/(g - 1), accurate for g near 1
        geometric = np.expm1(k * lg) / math.expm1(lg)
        return np.asarray(s * geometric + power * p0, dtype=np.float64)


def box_center(
    grains: int,
    mu_range: tuple[float, float],
    sigma_range: tuple[float, float],
    alpha: float,
    mass: float,
    overweight: float = 0.0,
    convention: str = "normal",
) -> Array:
    """The apparent mass of the homogeneous packing at the middle of the box, per contact.

    A packing of the box, so it lies within :func:`histogram_bounds`; the ensemble's sums
    are taken of values shifted by it (known before any draw).  ``convention="vertical"``
    gives ``theta P``.

    Examples
    --------
    >>> c = box_center(3, (0.65, 0.65), (0.25, 0.25), math.pi / 4, 10.0)
    >>> lo, hi = histogram_bounds(3, (0.65, 0.65), (0.25, 0.25), math.pi / 4, 10.0)
    >>> bool(np.allclose(c, lo) and np.allclose(c, hi))
    True
    """
    mu = 0.5 * (mu_range[0] + mu_range[1])
    sg = 0.5 * (sigma_range[0] + sigma_range[1])
    vt, th = float(kern.vartheta(mu, alpha)), float(kern.theta(mu, alpha))
    s = float(kern.recursion_source_vt(mass, 1.0, sg, vt, th))
    g = float(kern.recursion_gain_vt(sg, vt, th, vt, th))
    p = _affine_orbit(s, g, overweight, int(grains))
    return p * th if convention == "vertical" else p


def histogram_bounds(
    grains: int,
    mu_range: tuple[float, float],
    sigma_range: tuple[float, float],
    alpha: float,
    mass: float,
    overweight: float = 0.0,
    convention: str = "normal",
) -> tuple[Array, Array]:
    """``(Lo, Hi)`` per contact: bounds on the apparent mass of every packing in the box.

    ``convention="vertical"`` bounds ``theta_i P_i`` instead of ``P_i``.  Entries of ``Hi``
    may be ``inf`` when the bound overflows (the spec refuses such parameters).
    """
    s_min, s_max, g_min, g_max = coefficient_extremes(mu_range, sigma_range, alpha, mass)
    n = int(grains)
    lo = _affine_orbit(s_min, g_min, overweight, n)
    corner = _affine_orbit(s_max, g_max, overweight, n)
    ratio = gain_ratio_bound(mu_range, alpha)
    with np.errstate(over="ignore", invalid="ignore"):
        telescoped = ratio * (np.arange(1, n + 1, dtype=np.float64) * s_max + overweight)
        hi = np.fmin(corner, telescoped)
    if convention == "vertical":
        th = [float(kern.theta(u, alpha)) for u in mu_range]
        lo = lo * min(th)
        hi = hi * max(th)
    return lo, hi
