"""Forward-mode sensitivities ``dP_{i,i+1}/dq`` of one packing (the fit's Jacobian).

Differentiating the recursion ``P_i = R(P_{i-1}, mu_{i-1}, mu_i, sigma_i)`` along the chain
(:mod:`mumodel.symbolic.model.sensitivity` derives the partial derivatives; they are the generated
kernels ``recursion_dmu``, ``recursion_dmu_prev``, ``recursion_dsigma`` and
``recursion_gain``) gives, for every parameter ``q``,

.. math:: S_i = \\partial_{\\mu_i}R\\,\\mu_i' + \\partial_{\\mu_{i-1}}R\\,\\mu_{i-1}'
          + \\partial_{\\sigma_i}R\\,\\sigma_i' + \\mathrm{gain}_i\\,S_{i-1},
          \\qquad S_{-1} = dP_0/dq = 0,

with ``' = d/dq`` and ``mu_{-1}`` the friction of the top contact.  The overweight ``P_0`` is
a fixed setting, never a fitted parameter, so the chain starts from zero.

Examples
--------
>>> from mumodel.numeric.packing import Packing
>>> from mumodel.numeric.solvers import solve_P
>>> p = Packing.homogeneous(grains=3, mu=0.6, sigma=0.25)
>>> P = solve_P(p)[0]
>>> ones = np.ones((1, 3))
>>> S = sensitivities(p, P, dmu=ones, dtop_mu=np.ones(1), dsigma=0 * ones)
>>> h = 1e-6
>>> fd = (solve_P(Packing.homogeneous(grains=3, mu=0.6 + h, sigma=0.25))[0] - P) / h
>>> bool(np.allclose(S[0], fd, rtol=1e-4))
True
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import ParameterError, finite_real, given, real_array
from mumodel.numeric.packing import Packing, refuse_masked, require_packing
from mumodel.numeric.result import check_convention
from mumodel.numeric.solvers.iterative import run_recursion

__all__ = ["apparent_sensitivities", "sensitivities"]

Array = NDArray[np.float64]


def _rows(name: str, value: object, shape: tuple[int | None, ...]) -> Array:
    """``value`` as finite floats of ``shape`` (None: any length), or a
    :class:`ParameterError` naming ``name`` (numpy broadcast a row of the wrong length, or
    named no parameter)."""
    refuse_masked(name, value)
    try:
        raw = np.asarray(value)
    except (ValueError, TypeError, OverflowError):
        raw = np.zeros(0, dtype=object)
    sizes = ["Q" if k is None else str(k) for k in shape]
    want = "(" + ", ".join(sizes) + ("," if len(shape) == 1 else "") + ")"
    fits = raw.ndim == len(shape) and all(
        k in (None, j) for k, j in zip(shape, raw.shape, strict=True)
    )
    if not fits or not real_array(raw):
        raise ParameterError(
            f"{name} must be an array of real numbers of shape {want} (got {given(value)})"
        )
    out = np.asarray(raw, dtype=np.float64)
    if not np.isfinite(out).all():
        raise ParameterError(f"{name} must hold finite numbers (got {given(value)})")
    return out


def _prev(top: float, row: Array) -> Array:
    return np.concatenate([[top], row[:-1]])


def sensitivities(
    packing: Packing, P: Array, *, dmu: Array, dtop_mu: Array, dsigma: Array, g: float = 1.0
) -> Array:
    """``dP_{i,i+1}/dq`` of shape ``(Q, N)`` for the first configuration of ``packing``.

    Parameters
    ----------
    packing : Packing
        The packing (its first configuration is used).
    P : ndarray (N,)
        Its normal forces (from any solver).
    dmu, dsigma : ndarray (Q, N)
        ``d mu_{i,i+1}/dq`` and ``d sigma_i/dq`` for each of ``Q`` parameters (finite).
    dtop_mu : ndarray (Q,)
        ``d mu_{-1,0}/dq`` (the top contact's friction).
    g : float
        Gravity in the units of ``P`` (1: mass units).
    """
    require_packing(packing)
    n = packing.shape[1]
    P = _rows("P", P, (n,))
    dmu = _rows("dmu", dmu, (None, n))
    q = dmu.shape[0]
    dsigma = _rows("dsigma", dsigma, (q, n))
    dtop_mu = _rows("dtop_mu", dtop_mu, (q,))
    g = finite_real("g", g)
    mu, sigma, alpha, m = packing.mu[0], packing.sigma[0], packing.alpha[0], packing.m[0]
    mu_prev = _prev(float(packing.top_mu[0]), mu)
    alpha_prev = _prev(float(packing.top_alpha[0]), alpha)
    p_prev = _prev(float(packing.P0[0]), P)
    d_mu = kern.recursion_dmu(p_prev, m, g, sigma, mu_prev, alpha_prev, mu, alpha)
    d_mu_prev = kern.recursion_dmu_prev(p_prev, sigma, mu_prev, alpha_prev, mu, alpha)
    d_sigma = kern.recursion_dsigma(p_prev, m, g, sigma, mu_prev, alpha_prev, mu, alpha)
    gain = np.asarray(kern.recursion_gain(sigma, mu_prev, alpha_prev, mu, alpha), dtype=np.float64)
    dmu_prev = np.concatenate([dtop_mu[:, None], dmu[:, :-1]], axis=1)
    forcing = d_mu * dmu + d_mu_prev * dmu_prev + d_sigma * dsigma
    return run_recursion(
        np.ascontiguousarray(forcing, dtype=np.float64),
        np.ascontiguousarray(np.broadcast_to(gain, forcing.shape)),
        np.zeros(q),
    )


def apparent_sensitivities(
    packing: Packing, P: Array, S: Array, dmu: Array, convention: str
) -> Array:
    """``d(apparent mass)/dq``: ``S`` itself (``normal``), or ``d(theta P)/dq`` (``vertical``).

    For ``vertical``, ``d(theta_i P_i)/dq = dtheta/dmu_i mu_i' P_i + theta_i S_i``.
    """
    convention = check_convention("convention", convention)
    require_packing(packing)
    n = packing.shape[1]
    P = _rows("P", P, (n,))
    S = _rows("S", S, (None, n))
    dmu = _rows("dmu", dmu, (S.shape[0], n))
    if convention == "normal":
        return S
    mu, alpha = packing.mu[0], packing.alpha[0]
    theta = kern.theta(mu, alpha)
    dtheta = np.broadcast_to(np.asarray(kern.theta_dmu(alpha), dtype=np.float64), mu.shape)
    return np.asarray(dtheta * dmu * P + theta * S, dtype=np.float64)
