"""The force state of a column: contact and wall forces, loads, balances and admissibility.

One type for the three models that give a column's forces: the mu-model
(:func:`mumodel.numeric.solvers.solve`: ``P`` solved, ``F = mu P``, ``N`` from the horizontal
balance, ``W = sigma N``), the torque-consistent model
(:func:`mumodel.numeric.torque.solve_torque`: the moment balance fixes ``F``) and an
envelope's witness (:func:`mumodel.numeric.envelope.witness`: every force an unknown of a
linear programme, with rolling couples).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import InadmissibleError, ParameterError, finite_real, given, shown
from mumodel.numeric.frozen import freeze_arrays, read_only, restore_frozen, short_repr
from mumodel.numeric.packing import Packing

__all__ = ["APPARENT_MASS_CONVENTIONS", "TORQUE", "WITNESS", "ForceProfile", "check_convention"]

Array = NDArray[np.float64]

APPARENT_MASS_CONVENTIONS = ("normal", "vertical")
"""``normal``: the normal force ``P_{i,i+1}`` (reproduces the paper's 80.8 g saturation);
``vertical``: the vertical load ``cos(alpha) P_{i,i+1} + sin(alpha) F_{i,i+1}`` passed through
contact ``i`` (the mu-model's ``theta_{i,i+1} P_{i,i+1}``)."""


def check_convention(name: str, value: object) -> str:
    """``value`` when it is one of :data:`APPARENT_MASS_CONVENTIONS`, else a
    :class:`ParameterError` naming ``name``.

    Examples
    --------
    >>> check_convention("apparent", "vertical")
    'vertical'
    """
    if not isinstance(value, str) or value not in APPARENT_MASS_CONVENTIONS:
        raise ParameterError(
            f"{name} must be one of {', '.join(APPARENT_MASS_CONVENTIONS)} (got {given(value)})"
        )
    return value


TORQUE = "torque"
"""``method`` of the torque-consistent model's forces."""
WITNESS = "witness"
"""``method`` of an envelope's witness."""

_TOL = 1e-12
"""Relative tolerance below which a negative force counts as rounding, not tension: in units
of the forces on the grain (the contacts above and below it; the column's largest for the
linear solve, whose rounding is the column's).  The balances are linear and homogeneous in
the masses, the overweight and the forces, so a verdict must not change when every mass is
scaled (an absolute tolerance in g would, below 1e-12 g)."""


_GIVEN = ("P", "F", "N", "W", "F_top", "C", "Cw", "C_top", "residual")
"""The fields of :class:`ForceProfile` that hold forces (and a witness's residual)."""


def _where(force: str, i: int) -> str:
    """Where force ``force`` (P, F, N or W) of index ``i`` acts, for a message."""
    return f"the wall at grain {i}" if force in ("N", "W") else f"contact ({i},{i + 1})"


def _above(top: Array, a: Array) -> Array:
    """``a`` of the contact above each grain: ``top`` for grain 0, ``a[:, i-1]`` below."""
    return np.concatenate([top[:, None], a[:, :-1]], axis=1)


@dataclass(frozen=True, eq=False)  # arrays: identity, not an ambiguous ==
class ForceProfile:
    """Forces of ``K`` configurations of ``N`` grains, in mass units (force / g).

    Attributes
    ----------
    P, F : ndarray (K, N)
        Normal and tangential force of contact ``i`` (below grain ``i``).
    N, W : ndarray (K, N)
        Normal and tangential force of the wall on grain ``i``.
    F_top : ndarray (K,)
        Tangential force of the top contact.
    C, Cw : ndarray (K, N)
        Rolling couples over the radius of contact ``i`` and of the wall on grain ``i``
        (zeros without rolling resistance: always for the two models).
    C_top : ndarray (K,) or float
        Couple of the top contact.
    residual : float
        A witness's largest violation of a balance, a cone or a bound, relative to the size of
        the balances of the grains it concerns (:func:`mumodel.numeric.envelope_lp.violation`);
        ``nan`` for a model's forces, which are not checked against a programme.
    method : str
        What produced the forces: a solver of the mu-model
        (:data:`mumodel.numeric.solvers.METHODS`), :data:`TORQUE` or :data:`WITNESS`.
    packing : Packing or None
        The input of a model (the torque-consistent model uses its ``sigma``, angles, masses
        and top, not its ``mu``); ``None`` for a witness, whose forces are those of one column
        (every array of shape ``(N,)``, ``F_top`` a float).
    """

    P: Array
    F: Array
    N: Array
    W: Array
    F_top: Array | float
    C: Array
    Cw: Array
    C_top: Array | float
    residual: float
    method: str = WITNESS
    packing: Packing | None = None

    __repr__ = short_repr
    __setstate__ = restore_frozen

    def __post_init__(self) -> None:
        freeze_arrays(self)

    @classmethod
    def of_model(
        cls, packing: Packing, P: Array, F: Array, N: Array, W: Array, method: str
    ) -> ForceProfile:
        """A model's forces: the top contact's tangential force ``top_mu P0``, no couples."""
        top = packing.top_mu * packing.P0
        zero = np.float64(0.0)
        C, C_top = np.broadcast_to(zero, P.shape), np.broadcast_to(zero, top.shape)
        return cls(P, F, N, W, top, C, C, C_top, math.nan, method, packing)

    @classmethod
    def mu_model(cls, packing: Packing, P: Array, method: str) -> ForceProfile:
        """The mu-model's forces given its normal forces ``P``: ``F = mu P``, ``W = sigma N``.

        The wall force follows from the horizontal balance of grain ``i``: ``N_i =
        vartheta_{i-1,i} P_{i-1,i} + vartheta_{i,i+1} P_{i,i+1}``; each ``vartheta =
        sin(alpha) - mu cos(alpha)`` carries a rounding error of about ``eps (sin(alpha) +
        mu cos(alpha))``.  A value within four times that bound of zero is zero to the
        accuracy of the evaluation (at ``mu = tan(alpha)`` the derivation gives exactly 0)
        and is reported as ``0.0``, never as a tiny negative wall force.

        Examples
        --------
        >>> from mumodel.numeric.solvers import solve
        >>> solve(Packing.homogeneous(grains=3, mu=1.0, sigma=0.25)).N.tolist()
        [[0.0, 0.0, 0.0]]
        """
        p = packing
        P_prev = _above(p.P0, P)
        mu_prev, alpha_prev = _above(p.top_mu, p.mu), _above(p.top_alpha, p.alpha)
        # a force that is not finite is refused by violations() before any N is read
        with np.errstate(invalid="ignore", over="ignore"):
            raw = np.asarray(kern.wall_force(P_prev, mu_prev, alpha_prev, P, p.mu, p.alpha))
            # eps first: forces near the largest double do not overflow the tolerance (an
            # infinite one would have set every wall force to zero)
            eps4 = 4.0 * np.finfo(np.float64).eps
            err = eps4 * np.abs(P_prev) * (
                np.sin(alpha_prev) + np.abs(mu_prev) * np.cos(alpha_prev)
            ) + eps4 * np.abs(P) * (np.sin(p.alpha) + np.abs(p.mu) * np.cos(p.alpha))
            N = np.where(np.abs(raw) <= err, 0.0, raw)
            return cls.of_model(p, P, p.mu * P, N, p.sigma * N, method)

    @property
    def _input(self) -> Packing:
        if self.packing is None:
            raise ParameterError("a witness's forces have no packing (they are one column's)")
        return self.packing

    @cached_property
    def P_prev(self) -> Array:
        """``P_{i-1,i}``: the normal force of the contact above grain ``i`` (``P0`` for grain 0)."""
        return read_only(_above(self._input.P0, self.P))

    @cached_property
    def F_prev(self) -> Array:
        """The tangential force of the contact above grain ``i`` (``F_top`` for grain 0)."""
        return read_only(_above(np.asarray(self.F_top), self.F))

    @cached_property
    def vertical(self) -> Array:
        """Vertical load ``cos(alpha) P_{i,i+1} + sin(alpha) F_{i,i+1}`` that contact ``i``
        passes downwards (the mu-model's ``theta_{i,i+1} P_{i,i+1}``, as ``F = mu P``; the
        torque-consistent model's ``F`` is its own, whatever ``mu`` the packing holds)."""
        a = self._input.alpha
        return read_only(np.cos(a) * self.P + np.sin(a) * self.F)

    @cached_property
    def filled_mass(self) -> Array:
        """Mass of grains ``0..i`` (the filled mass when contact ``i`` is the bottom)."""
        return read_only(self._input.filled_mass())

    @cached_property
    def implied_mu(self) -> Array:
        """``mu_i = F_i / P_i`` (``nan`` where ``P_i = 0``)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return read_only(
                np.where(self.P > 0, self.F / np.where(self.P > 0, self.P, 1.0), np.nan)
            )

    @cached_property
    def residuals(self) -> tuple[Array, Array, Array]:
        """Horizontal, vertical and moment residuals of every grain (independent check)."""
        p = self._input
        Pp, Fp, ap = self.P_prev, self.F_prev, _above(p.top_alpha, p.alpha)
        a = p.alpha
        h = self.N - np.sin(ap) * Pp + np.cos(ap) * Fp - np.sin(a) * self.P + np.cos(a) * self.F
        v = self.W - np.cos(ap) * Pp - np.sin(ap) * Fp + np.cos(a) * self.P + np.sin(a) * self.F
        m = self.F - Fp - self.W
        return read_only((h, np.asarray(v - p.m), m))

    @cached_property
    def moment_residual(self) -> Array:
        """Torque on grain ``i`` over its radius; the paper's solution ignores this balance
        (the torque-consistent model imposes it: its residual is rounding)."""
        if self.method == TORQUE:
            return self.residuals[2]
        p = self._input
        return read_only(
            np.asarray(
                kern.moment_residual(
                    self.P_prev, _above(p.top_mu, p.mu), self.P, p.mu, p.sigma, self.N
                )
            )
        )

    def apparent_mass(self, convention: str = "normal") -> Array:
        """Apparent mass at the bottom of a column of ``i+1`` grains.

        Parameters
        ----------
        convention : {"normal", "vertical"}
            See :data:`APPARENT_MASS_CONVENTIONS`.
        """
        if check_convention("convention", convention) == "normal":
            return self.P
        return self.vertical

    def depth_limit(self, mu_max: float) -> int | None:
        """First grain ``i`` whose contact below violates ``|F_i| <= mu_max P_i``
        (configuration 0; a witness's one column).

        ``None`` when Coulomb's bound holds through the whole column.
        """
        bound = finite_real("mu_max", mu_max)
        if bound < 0:
            raise ParameterError(f"mu_max must be >= 0 (got {shown(bound)})")
        P, F, N = (np.atleast_2d(a)[0] for a in (self.P, self.F, self.N))
        slack = _TOL * max(float(np.max(np.abs(a))) for a in (P, F, N))
        bad = np.flatnonzero(np.abs(F) - bound * P > slack)
        return int(bad[0]) if bad.size else None

    def violations(self) -> list[str]:
        """One message per configuration that the model cannot hold (empty if admissible):
        a wall that would pull or a contact in tension, the first of either."""
        torque = self.method == TORQUE
        out = []
        P, F, N = (np.atleast_2d(a) for a in (self.P, self.F, self.N))  # a witness: one column
        for name, a in (("P", P), ("F", F), ("N", N)):
            if not np.all(np.isfinite(a)):
                k, i = (int(v) for v in np.argwhere(~np.isfinite(a))[0])
                out.append(f"configuration {k}: {name} of {_where(name, i)} is not finite")
                return out
        # relative to the forces on each grain (the contacts above and below it): a column of
        # light grains is judged as a heavy one is (an absolute floor of 1 g let walls of
        # 1e-13 g grains pull), and the top of a column whose forces grow with depth by its
        # own forces (the largest of 5000 grains hid a wall pulling with 0.93 g at the top)
        if self.packing is None:  # a witness: the column's top is its first contact
            above = [np.c_[np.abs(a[:, :1]), np.abs(a[:, :-1])] for a in (P, F)]
        else:
            above = [np.abs(self.P_prev), np.abs(self.F_prev)]
        # (every method is accurate at each grain's own scale: the banded solve is refined)
        local = np.maximum.reduce([np.abs(P), np.abs(F), *above])
        for k in range(P.shape[0]):
            scale = local[k] * _TOL
            bad_n = np.flatnonzero(N[k] < -scale)
            bad_p = np.flatnonzero(P[k] < -scale)
            # the moment balance fixes F: a contact without normal force that must carry it
            # needs unbounded friction (its implied mu is not a number)
            free = np.flatnonzero(torque & (P[k] <= scale) & (np.abs(F[k]) > scale))
            if free.size and all(free[0] < b[0] for b in (bad_n, bad_p) if b.size):
                i = int(free[0])
                out.append(
                    f"configuration {k}: contact ({i},{i + 1}) would carry F = "
                    f"{F[k, i]:.6g} with P = {P[k, i]:.3g}, zero to rounding, in the "
                    "torque-consistent configuration: it needs unbounded friction"
                )
            elif bad_n.size and (not bad_p.size or bad_n[0] <= bad_p[0]):
                i = int(bad_n[0])
                out.append(
                    f"configuration {k}: the wall at grain {i} would pull "
                    f"(N_{i} = {N[k, i]:.6g} < 0{self._why(k, i, 'wall')})"
                )
            elif bad_p.size:
                i = int(bad_p[0])
                out.append(
                    f"configuration {k}: contact ({i},{i + 1}) would be in tension "
                    f"(P = {P[k, i]:.6g} < 0{self._why(k, i, 'contact')})"
                )
        return out

    def _why(self, k: int, i: int, what: str) -> str:
        """The end of a violation's message: the coefficient that causes it (mu-model)."""
        if self.method == WITNESS:
            return " in the witness"
        if self.method == TORQUE:
            return " in the torque-consistent configuration"
        p = self._input
        if what == "contact":
            return f"; sigma_{i} = {p.sigma[k, i]:g} is too large for eta of the contact above"
        mu_prev = p.top_mu[k] if i == 0 else p.mu[k, i - 1]
        a_prev = p.top_alpha[k] if i == 0 else p.alpha[k, i - 1]
        if i == 0 and p.top_mu[k] > np.tan(a_prev) and not p.mu[k, 0] > np.tan(p.alpha[k, 0]):
            # the top contact's own friction and angle (--top-mu, --top-alpha)
            return f"; mu_{{-1,0}} = {mu_prev:g} exceeds tan(top_alpha) = {np.tan(a_prev):g}"
        return (
            f"; mu_{{{i},{i + 1}}} = {p.mu[k, i]:g} or mu_{{{i - 1},{i}}} = {mu_prev:g} exceeds "
            f"tan(alpha) = {np.tan(p.alpha[k, i]):g}"
        )

    @property
    def admissible(self) -> bool:
        """Whether every contact and wall force is compressive."""
        return not self.violations()

    def require_finite(self) -> ForceProfile:
        """Raise :class:`ParameterError` when a force is not finite (the parameters drive it
        beyond the largest float); else ``self``.  The model's solvers call it: a result is
        finite or not returned."""
        for name, a in (("P", self.P), ("F", self.F), ("N", self.N), ("W", self.W)):
            if not np.all(np.isfinite(a)):
                k, i = (int(v) for v in np.argwhere(~np.isfinite(a))[0])
                raise ParameterError(
                    f"the forces exceed the largest float ({name} of {_where(name, i)}, "
                    f"configuration "
                    f"{k}, is not finite): lower the masses or the overweight"
                )
        return self

    def require_admissible(self) -> ForceProfile:
        """Raise :class:`InadmissibleError` (first violation) unless admissible; else ``self``."""
        v = self.violations()
        if v:
            more = f" (and {len(v) - 1} more configurations)" if len(v) > 1 else ""
            raise InadmissibleError(f"inadmissible: {v[0]}{more}")
        return self

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly form: the forces and the residual, not the input."""
        out: dict[str, Any] = {}
        for name in _GIVEN:
            value = getattr(self, name)
            out[name] = value.tolist() if isinstance(value, np.ndarray) else value
        if not math.isfinite(out["residual"]):  # a model's forces: no programme checked them
            out["residual"] = None
        return out
