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
grain.  The implied friction is ``mu_i = F_i / P_i``; in a homogeneous column it tends to
``tan alpha`` with depth, so any Coulomb bound ``mu_max < tan alpha`` fails at a finite depth.

Examples
--------
>>> from mumodel.numeric.packing import Packing
>>> tp = solve_torque(Packing.homogeneous(grains=50, mu=0.65, sigma=0.25))
>>> round(float(tp.implied_mu[0, -1]), 3), tp.depth_limit(0.65)
(0.946, 6)
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import InadmissibleError
from mumodel.numeric.packing import Packing

__all__ = ["TorqueProfile", "solve_torque"]

Array = NDArray[np.float64]

_TOL = 1e-12
"""Relative tolerance of the bounds, in units of the column's largest force: the balances are
linear and homogeneous in the masses, the overweight and the forces, so a verdict must not
change when every mass is scaled (an absolute tolerance in g would, below 1e-12 g)."""


@dataclass(frozen=True)
class TorqueProfile:
    """Forces of the torque-consistent configuration, shape ``(K, N)``, mass units.

    Attributes
    ----------
    packing : Packing
        The input (its ``mu`` is not used: the moment balance fixes the contact friction;
        ``top_mu`` fixes the top contact's tangential force ``top_mu * P0``).
    P, F, N : ndarray
        Normal and tangential force of contact ``i``, wall normal force of grain ``i``.
    """

    packing: Packing
    P: Array
    F: Array
    N: Array

    @cached_property
    def W(self) -> Array:
        """Wall friction ``sigma_i N_i``."""
        return np.asarray(self.packing.sigma * self.N)

    @cached_property
    def implied_mu(self) -> Array:
        """``mu_i = F_i / P_i`` (``nan`` where ``P_i = 0``)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.P > 0, self.F / np.where(self.P > 0, self.P, 1.0), np.nan)

    @cached_property
    def residuals(self) -> tuple[Array, Array, Array]:
        """Horizontal, vertical and moment residuals of every grain (independent check)."""
        p = self.packing
        k = p.shape[0]
        Pp = np.concatenate([p.P0.reshape(k, 1), self.P[:, :-1]], axis=1)
        Fp = np.concatenate([(p.top_mu * p.P0).reshape(k, 1), self.F[:, :-1]], axis=1)
        ap = np.concatenate([p.top_alpha.reshape(k, 1), p.alpha[:, :-1]], axis=1)
        a = p.alpha
        h = self.N - np.sin(ap) * Pp + np.cos(ap) * Fp - np.sin(a) * self.P + np.cos(a) * self.F
        v = self.W - np.cos(ap) * Pp - np.sin(ap) * Fp + np.cos(a) * self.P + np.sin(a) * self.F
        m = self.F - Fp - self.W
        return h, np.asarray(v - p.m), m

    def depth_limit(self, mu_max: float) -> int | None:
        """First grain ``i`` whose contact below violates ``|F_i| <= mu_max P_i`` (config 0).

        ``None`` when Coulomb's bound holds through the whole column.
        """
        slack = _TOL * self._scale(0)
        bad = np.flatnonzero(np.abs(self.F[0]) - mu_max * self.P[0] > slack)
        return int(bad[0]) if bad.size else None

    def _scale(self, k: int) -> float:
        """The largest force of configuration ``k`` (P, F, N): the unit of the tolerances."""
        return max(float(np.max(np.abs(a[k]))) for a in (self.P, self.F, self.N))

    def violations(self) -> list[str]:
        """A wall that would pull or a contact in tension, first per configuration."""
        out = []
        for k in range(self.P.shape[0]):
            scale = self._scale(k) * _TOL
            bad_n = np.flatnonzero(self.N[k] < -scale)
            bad_p = np.flatnonzero(self.P[k] < -scale)
            if bad_n.size and (not bad_p.size or bad_n[0] <= bad_p[0]):
                i = int(bad_n[0])
                out.append(
                    f"configuration {k}: the wall at grain {i} would pull "
                    f"(N_{i} = {self.N[k, i]:.6g} < 0 in the torque-consistent configuration)"
                )
            elif bad_p.size:
                i = int(bad_p[0])
                out.append(
                    f"configuration {k}: contact ({i},{i + 1}) would be in tension "
                    f"(P = {self.P[k, i]:.6g} < 0 in the torque-consistent configuration)"
                )
        return out

    def require_admissible(self) -> TorqueProfile:
        """Raise :class:`InadmissibleError` naming the first violation; else ``self``."""
        v = self.violations()
        if v:
            raise InadmissibleError(f"inadmissible: {v[0]}")
        return self


def solve_torque(packing: Packing) -> TorqueProfile:
    """The torque-consistent configuration of ``packing`` (its ``sigma``, angles, masses, top).

    The recursion runs grain by grain from the top, vectorised over configurations.
    """
    p = packing
    k, n = p.shape
    P = np.empty((k, n))
    F = np.empty((k, n))
    N = np.empty((k, n))
    Pp, Fp, ap = p.P0.copy(), p.top_mu * p.P0, p.top_alpha.copy()
    for i in range(n):
        a, s, m = p.alpha[:, i], p.sigma[:, i], p.m[:, i]
        d = np.cos(a) + s * (1 + np.sin(a))
        N[:, i] = (m * np.sin(a) + Pp * np.sin(ap + a) - Fp * (1 + np.cos(ap + a))) / d
        F[:, i] = Fp + s * N[:, i]
        P[:, i] = (
            m + Pp * np.cos(ap) + Fp * (1 + np.sin(ap)) - F[:, i] * (1 + np.sin(a))
        ) / np.cos(a)
        Pp, Fp, ap = P[:, i], F[:, i], a
    return TorqueProfile(p, P, F, N)
