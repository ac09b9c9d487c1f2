"""The torque-consistent mu-model: wall mobilisation given, the moment balance fixes friction.

Given the wall mobilisation ``W_i = sigma_i N_i`` and the top contact (normal force ``P0``,
tangential force ``top_mu * P0``), the three balances of grain ``i`` (horizontal, vertical,
moment; :mod:`mumodel.symbolic.model.statics`) fix ``P_{i,i+1}``, ``F_{i,i+1}`` and ``N_i`` from the
contact above.  With ``a = alpha_i``, ``a' = alpha_{i-1}``, ``s = sigma_i`` and
``D = cos a + s (1 + sin a)`` (derived by SymPy, ``torque-recursion`` in the derivation)::

    N_i = (m_i sin a + P' sin(a'+a) - F' (1 + cos(a'+a))) / D
    F_i = F' + s N_i
    P_i = (m_i + P' cos a' + F' (1 + sin a') - F_i (1 + sin a)) / cos a

The last line is the column's first integral ``P cos a + F (1 + sin a)`` gaining ``m_i`` per
grain.  As written it subtracts nearly equal terms and divides by ``cos a``: at 89.9999
degrees P lost four digits.  With ``N_i`` put in, its numerator is ``cos a`` times a sum
without that cancellation (checked against SymPy's solution in the tests)::

    P_i = (m_i (1 + s cos a) + P' (cos a' + s (cos a' cos a - sin a' (1 + sin a)))
           + F' (sin a' - sin a + s (cos a (1 + sin a') + cos a' (1 + sin a)))) / D

with ``sin a' - sin a = 2 cos((a'+a)/2) sin((a'-a)/2)`` and ``1 + cos(a'+a) = 2
cos^2((a'+a)/2)``, which is how the recursion computes it.  The implied friction is ``mu_i =
F_i / P_i``; in a homogeneous column it tends to ``tan alpha`` with depth, so any Coulomb bound
``mu_max < tan alpha`` fails at a finite depth.

Examples
--------
>>> from mumodel.numeric.packing import Packing
>>> tp = solve_torque(Packing.homogeneous(grains=50, mu=0.65, sigma=0.25))
>>> round(float(tp.implied_mu[0, -1]), 3), tp.depth_limit(0.65)
(0.946, 6)
"""

from __future__ import annotations

import numpy as np

from mumodel.numeric.errors import ParameterError, shown
from mumodel.numeric.packing import Packing, require_packing
from mumodel.numeric.result import TORQUE, ForceProfile

__all__ = ["TORQUE_LOAD_RATIO_MIN", "check_torque_load", "solve_torque", "torque_forces"]

TORQUE_LOAD_RATIO_MIN = 1e-12
"""Smallest weight of the grains, as a fraction of the overweight, that the torque-consistent
solve resolves: the moment balance fixes the friction so that P hardly changes down the
column, and a wall's normal force, set by the grains' weight, is a difference of forces of the
size of the overweight.  Under 1e100 g on 50 grains of 10 g, N came out -1.7e84 g, rounding
noise with its sign; at 1e-12 (5e14 g on 500 g) N was within 0.5 % (measured)."""


def check_torque_load(packing: Packing, name: str = "P0") -> None:
    """Refuse an overweight beyond the grains' weight over :data:`TORQUE_LOAD_RATIO_MIN`; the
    message calls it ``name``.

    Raises
    ------
    ParameterError
        The first configuration whose overweight is too large.
    """
    p = require_packing(packing)
    with np.errstate(over="ignore"):  # a weight beyond the floats passes: refused later
        weight = p.m.sum(axis=1)
    bad = np.flatnonzero(~(weight >= p.P0 * TORQUE_LOAD_RATIO_MIN))
    if bad.size:
        k = int(bad[0])
        where = f" (configuration {k})" if p.shape[0] > 1 else ""
        raise ParameterError(
            f"{name} must be at most {1 / TORQUE_LOAD_RATIO_MIN:g} times the grains' weight "
            f"with the moment balance, {weight[k] / TORQUE_LOAD_RATIO_MIN:.6g} g{where} (got "
            f"{shown(float(p.P0[k]))}): a wall's normal force, set by the grains' weight, is "
            "lost in the rounding of forces the size of the overweight"
        )


def solve_torque(packing: Packing) -> ForceProfile:
    """The torque-consistent configuration of ``packing`` (its ``sigma``, angles, masses, top;
    its ``mu`` is not used: the moment balance fixes the contact friction, and ``top_mu`` the
    top contact's tangential force ``top_mu * P0``), with ``method``
    :data:`~mumodel.numeric.result.TORQUE`.

    The recursion runs grain by grain from the top, vectorised over configurations.

    Raises
    ------
    ParameterError
        An overweight the solve does not resolve (:func:`check_torque_load`), or a force beyond
        the floats (:meth:`~.ForceProfile.require_finite`).
    """
    check_torque_load(packing)
    return torque_forces(packing).require_finite()


def torque_forces(packing: Packing) -> ForceProfile:
    """:func:`solve_torque` without its check that every force is finite: for callers that
    name the cause themselves (the command line names ``--mass`` and ``--overweight`` and
    the peak they would reach)."""
    p = require_packing(packing)
    k, n = p.shape
    P = np.empty((k, n))
    F = np.empty((k, n))
    N = np.empty((k, n))
    Pp, Fp, ap = p.P0.copy(), p.top_mu * p.P0, p.top_alpha.copy()
    with np.errstate(over="ignore", invalid="ignore"):  # beyond the floats: refused below
        for i in range(n):
            a, s, m = p.alpha[:, i], p.sigma[:, i], p.m[:, i]
            c, sn, cp, sp = np.cos(a), np.sin(a), np.cos(ap), np.sin(ap)
            d = c + s * (1 + sn)
            half = np.cos((ap + a) / 2)
            N[:, i] = (m * sn + Pp * np.sin(ap + a) - Fp * 2 * half**2) / d
            F[:, i] = Fp + s * N[:, i]
            dsin = 2 * half * np.sin((ap - a) / 2)  # sin a' - sin a
            P[:, i] = (
                m * (1 + s * c)
                + Pp * (cp + s * (cp * c - sp * (1 + sn)))
                + Fp * (dsin + s * (c * (1 + sp) + cp * (1 + sn)))
            ) / d
            Pp, Fp, ap = P[:, i], F[:, i], a
        W = p.sigma * N
    return ForceProfile.of_model(p, P, F, N, W, TORQUE)
