"""The result of a solve: contact and wall forces, loads, and admissibility."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import InadmissibleError
from mumodel.numeric.packing import Packing

__all__ = ["APPARENT_MASS_CONVENTIONS", "ForceProfile"]

Array = NDArray[np.float64]

APPARENT_MASS_CONVENTIONS = ("normal", "vertical")
"""``normal``: the normal force ``P_{i,i+1}`` (reproduces the paper's 80.8 g saturation);
``vertical``: the vertical load ``theta_{i,i+1} P_{i,i+1}`` passed through contact ``i``."""

# relative tolerance below which a negative force counts as rounding, not tension
_TOL = 1e-12


@dataclass(frozen=True)
class ForceProfile:
    """Forces of ``K`` configurations of ``N`` grains, in mass units (force / g).

    Attributes
    ----------
    packing : Packing
        The input.
    P : ndarray (K, N)
        Normal force ``P_{i,i+1}`` of contact ``i`` (below grain ``i``).
    method : str
        The solver that produced ``P``.
    """

    packing: Packing
    P: Array
    method: str

    @cached_property
    def P_prev(self) -> Array:
        """``P_{i-1,i}``: the normal force of the contact above grain ``i`` (``P0`` for grain 0)."""
        return np.concatenate([self.packing.P0[:, None], self.P[:, :-1]], axis=1)

    @cached_property
    def _prev_contact(self) -> tuple[Array, Array]:
        p = self.packing
        mu_prev = np.concatenate([p.top_mu[:, None], p.mu[:, :-1]], axis=1)
        alpha_prev = np.concatenate([p.top_alpha[:, None], p.alpha[:, :-1]], axis=1)
        return mu_prev, alpha_prev

    @cached_property
    def N(self) -> Array:
        """Wall normal force ``N_i`` from the horizontal balance of grain ``i``.

        ``N_i = vartheta_{i-1,i} P_{i-1,i} + vartheta_{i,i+1} P_{i,i+1}``; each ``vartheta =
        sin(alpha) - mu cos(alpha)`` carries a rounding error of about ``eps (sin(alpha) +
        mu cos(alpha))``.  A value within four times that bound of zero is zero to the
        accuracy of the evaluation (at ``mu = tan(alpha)`` the derivation gives exactly 0)
        and is reported as ``0.0``, never as a tiny negative wall force.

        Examples
        --------
        >>> from mumodel.numeric.packing import Packing
        >>> from mumodel.numeric.solvers import solve
        >>> solve(Packing.homogeneous(grains=3, mu=1.0, sigma=0.25)).N.tolist()
        [[0.0, 0.0, 0.0]]
        """
        mu_prev, alpha_prev = self._prev_contact
        p = self.packing
        raw = np.asarray(kern.wall_force(self.P_prev, mu_prev, alpha_prev, self.P, p.mu, p.alpha))
        err = (
            4.0
            * np.finfo(np.float64).eps
            * (
                np.abs(self.P_prev) * (np.sin(alpha_prev) + np.abs(mu_prev) * np.cos(alpha_prev))
                + np.abs(self.P) * (np.sin(p.alpha) + np.abs(p.mu) * np.cos(p.alpha))
            )
        )
        return np.where(np.abs(raw) <= err, 0.0, raw)

    @cached_property
    def vertical(self) -> Array:
        """Vertical load ``theta_{i,i+1} P_{i,i+1}`` that contact ``i`` passes downwards."""
        return np.asarray(kern.theta(self.packing.mu, self.packing.alpha) * self.P)

    @cached_property
    def filled_mass(self) -> Array:
        """Mass of grains ``0..i`` (the filled mass when contact ``i`` is the bottom)."""
        return self.packing.filled_mass()

    @cached_property
    def moment_residual(self) -> Array:
        """Torque on grain ``i`` over its radius; the paper's solution ignores this balance."""
        mu_prev, _ = self._prev_contact
        p = self.packing
        return np.asarray(kern.moment_residual(self.P_prev, mu_prev, self.P, p.mu, p.sigma, self.N))

    def apparent_mass(self, convention: str = "normal") -> Array:
        """Apparent mass at the bottom of a column of ``i+1`` grains.

        Parameters
        ----------
        convention : {"normal", "vertical"}
            See :data:`APPARENT_MASS_CONVENTIONS`.
        """
        if convention == "normal":
            return self.P
        if convention == "vertical":
            return self.vertical
        raise ValueError(
            f"convention must be one of {APPARENT_MASS_CONVENTIONS} (got {convention!r})"
        )

    def violations(self) -> list[str]:
        """One message per configuration that the model cannot hold (empty if admissible)."""
        out = []
        scale = np.maximum(np.abs(self.P).max(axis=1), 1.0) * _TOL
        if not np.all(np.isfinite(self.P)):
            k, i = np.argwhere(~np.isfinite(self.P))[0]
            out.append(f"configuration {k}: the force of contact ({i},{i + 1}) is not finite")
            return out
        for k in range(self.P.shape[0]):
            bad_p = np.flatnonzero(self.P[k] < -scale[k])
            bad_n = np.flatnonzero(self.N[k] < -scale[k])
            if bad_n.size and (not bad_p.size or bad_n[0] <= bad_p[0]):
                i = int(bad_n[0])
                mu_prev, _ = self._prev_contact
                detail = (
                    f"mu_{{{i},{i + 1}}} = {self.packing.mu[k, i]:g} or mu_{{{i - 1},{i}}} = "
                    f"{mu_prev[k, i]:g} exceeds tan(alpha) = "
                    f"{np.tan(self.packing.alpha[k, i]):g}"
                )
                out.append(
                    f"configuration {k}: the wall at grain {i} would pull (N_{i} = "
                    f"{self.N[k, i]:.6g} < 0; {detail})"
                )
            elif bad_p.size:
                i = int(bad_p[0])
                out.append(
                    f"configuration {k}: contact ({i},{i + 1}) would be in tension (P = "
                    f"{self.P[k, i]:.6g} < 0; sigma_{i} = {self.packing.sigma[k, i]:g} is too "
                    f"large for eta of the contact above)"
                )
        return out

    @property
    def admissible(self) -> bool:
        """Whether every contact and wall force is compressive."""
        return not self.violations()

    def require_admissible(self) -> ForceProfile:
        """Raise :class:`InadmissibleError` (first violation) unless admissible; else ``self``."""
        v = self.violations()
        if v:
            more = f" (and {len(v) - 1} more configurations)" if len(v) > 1 else ""
            raise InadmissibleError(f"inadmissible: {v[0]}{more}")
        return self
