"""The mu-model as a function of its fit parameters, with its Jacobian.

Two models (``--model`` of ``mumodel fit``):

* ``homogeneous``: every contact has ``mu``, every grain ``sigma``; parameters ``(mu,
  sigma)``, or ``(mu,)`` with ``sigma`` fixed;
* ``profile``: eq. (10), ``mu_{i,i+1} = mu0 + b e^{-c i}``, with ``sigma`` fixed;
  parameters ``(mu0, b, c)``, or ``(mu0, b, c, sigma)``.

The settings that are not fitted (grain mass, angle, overweight, top contact, apparent-mass
convention) follow ``mumodel solve``: the top contact has the bulk friction (``mu``, resp.
``mu0``, so it moves with that parameter) and the angle ``alpha`` unless they are given.

**Admissible box.**  The fit runs inside a box in which every packing is admissible (no wall
and no contact in tension, for any overweight): every ``mu_{i,i+1}`` in ``[mu_lo, tan alpha]``
and ``sigma`` in ``[0, eta(mu_lo)]`` (both capped at ``COEFF_MAX``, the range of every
friction coefficient) -- the ensemble's rule (README) with ``mu_lo = 0``, or,
for a fixed ``sigma`` above ``eta(0) = cot alpha``, the ``mu_lo`` with ``eta(mu_lo) = sigma``.
Inside it both the gain and the source of the recursion are positive.  For the profile the
box is a box in ``(mu0, mu_{0,1} = mu0 + b, c)`` with ``c`` in ``[0, C_MAX]``: for ``c >= 0``
every ``mu_{i,i+1}`` lies between ``mu_{0,1}`` and ``mu0``.  The fit works in these internal
coordinates and reports ``b = mu_{0,1} - mu0`` (the covariance transforms exactly, the map
being linear).

**Filled masses between contacts.**  The apparent mass is known at the contacts, filled mass
``(i+1) m`` for contact ``i``, and at filled mass 0 (the top contact: the overweight, or its
vertical load).  A filled mass between two of these is evaluated by linear interpolation.

Examples
--------
>>> import numpy as np
>>> setup = FitSetup()
>>> model = make_model("homogeneous", setup)
>>> model.names
('mu', 'sigma')
>>> y, J = model.evaluate(np.array([0.65, 0.25]), np.array([10.0, 500.0]))
>>> [round(float(v), 2) for v in y]  # m/(theta + sigma vartheta); Fig. 4 bottom
[8.14, 80.41]
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import ParameterError, limit_text, shown
from mumodel.numeric.fit.sensitivity import apparent_sensitivities, sensitivities
from mumodel.numeric.limits import COEFF_MAX, FIT_GRAINS_MAX, RANGES
from mumodel.numeric.packing import Packing
from mumodel.numeric.paper import FIG4
from mumodel.numeric.result import check_convention
from mumodel.numeric.solvers import solve_P

__all__ = ["C_MAX", "FIT_PARAMETERS", "MAX_GRAINS", "MODELS", "FitModel", "FitSetup", "make_model"]

Array = NDArray[np.float64]

MODELS = ("homogeneous", "profile")

FIT_PARAMETERS = {
    k: k for k in ("mass", "overweight", "top_mu", "top_alpha_deg", "sigma", "fit_sigma", "model")
}
"""The name of each setting the fit's messages report, as the library spells it (the fields of
:class:`FitSetup`, and ``model`` for the model's kind); the command line passes its options."""

C_MAX = 50.0
"""Upper bound of the profile's decay rate ``c``: beyond it ``e^{-c}`` < 2e-22 and only the
first contact differs from the bulk, so larger values change nothing in double precision."""

MAX_GRAINS = FIT_GRAINS_MAX
"""Largest column the fit builds (filled mass / grain mass)."""

_WHOLE = 1e-9
"""Relative tolerance under which a filled mass counts as a whole multiple of the grain mass
(of one grain or more: near 0 only 0 itself is, as a tolerance there would be absolute)."""


def _whole(e: Array) -> NDArray[np.bool_]:
    """Which filled masses ``e``, in grains, are whole multiples of the grain mass."""
    near = np.rint(e)
    return np.asarray(np.abs(e - near) <= _WHOLE * np.where(near > 0, np.maximum(1.0, e), 0.0))


@dataclass(frozen=True)
class FitSetup:
    """Settings that are not fitted (defaults as in ``mumodel solve``)."""

    mass: float = FIG4.mass
    alpha_deg: float = FIG4.alpha_deg
    overweight: float = 0.0
    top_mu: float | None = None
    top_alpha_deg: float | None = None
    apparent: str = "normal"
    sigma: float | None = None
    """Fixed wall friction; ``None`` fits it (homogeneous) or is an error (profile without
    ``fit_sigma``)."""
    fit_sigma: bool = False

    def __post_init__(self) -> None:
        table = RANGES["fit"]
        for attr, key in (("mass", "mass"), ("alpha_deg", "alpha"), ("overweight", "overweight"),
                          ("top_alpha_deg", "top-alpha"), ("top_mu", "top-mu"),
                          ("sigma", "sigma")):  # fmt: skip
            value = getattr(self, attr)
            if value is not None or attr in ("mass", "alpha_deg", "overweight"):
                object.__setattr__(self, attr, table[key].check(attr, value))
        if not isinstance(self.fit_sigma, (bool, np.bool_)):
            raise ParameterError(f"fit_sigma must be True or False (got {self.fit_sigma!r})")
        check_convention("apparent", self.apparent)

    @property
    def alpha(self) -> float:
        """Contact angle in radians."""
        return math.radians(self.alpha_deg)

    @property
    def tan_alpha(self) -> float:
        """``tan(alpha)``: the largest admissible ``mu`` (at most ``COEFF_MAX``)."""
        return min(math.tan(self.alpha), COEFF_MAX)

    def mu_lower(self) -> float:
        """``mu_lo``: 0, or the ``mu`` with ``eta(mu) = sigma`` for a fixed large ``sigma``."""
        if self.sigma is None:
            return 0.0
        t, s = math.tan(self.alpha), self.sigma
        return max(0.0, (s * t - 1.0) / (t + s))

    def describe(self) -> dict[str, object]:
        """JSON-friendly settings."""
        return {
            "mass": self.mass,
            "alpha_deg": self.alpha_deg,
            "overweight": self.overweight,
            "top_mu": "bulk mu (follows the fitted value)" if self.top_mu is None else self.top_mu,
            "top_alpha_deg": self.alpha_deg if self.top_alpha_deg is None else self.top_alpha_deg,
            "apparent": self.apparent,
            "sigma": "fitted" if self.sigma is None else self.sigma,
        }


@dataclass(frozen=True)
class FitModel:
    """One of :data:`MODELS` with its parameters, box and start values.

    Attributes
    ----------
    kind : str
        ``homogeneous`` or ``profile``.
    names : tuple of str
        Reported parameters, in order.
    internal : tuple of str
        Parameters the optimiser moves (``mu_first`` = ``mu_{0,1}`` = ``mu0 + b`` stands for
        ``b`` in the profile).
    lower, upper : ndarray
        The admissible box in internal coordinates.
    """

    kind: str
    setup: FitSetup
    names: tuple[str, ...]
    internal: tuple[str, ...]
    lower: Array
    upper: Array

    @property
    def size(self) -> int:
        """Number of fitted parameters."""
        return len(self.names)

    def reported_matrix(self) -> Array:
        """``A = d(reported)/d(internal)`` (the identity, except ``b = mu_first - mu0``)."""
        a = np.eye(self.size)
        if self.kind == "profile":
            a[1, 0] = -1.0
        return a

    def _mu_sigma(self, theta: Array, grains: int) -> tuple[Array, float, Array, Array, Array]:
        """``mu`` per contact, ``sigma``, and ``dmu/dq``, ``dtop_mu/dq``, ``dsigma/dq``
        for the reported parameters ``q``."""
        n, q = grains, self.size
        i = np.arange(n, dtype=np.float64)
        dmu = np.zeros((q, n))
        dsig = np.zeros((q, n))
        dtop = np.zeros(q)
        if self.kind == "homogeneous":
            mu = np.full(n, float(theta[0]))
            dmu[0] = 1.0
            dtop[0] = 1.0
        else:
            mu0, b, c = (float(v) for v in theta[:3])
            mu = mu0 + b * np.exp(-c * i)
            dmu[0] = 1.0  # d mu_{i,i+1}/d mu0 of eq. (10)
            dmu[1] = kern.profile_db(c, i)
            dmu[2] = kern.profile_dc(b, c, i)
            dtop[0] = 1.0
        if "sigma" in self.names:
            sigma = float(theta[self.names.index("sigma")])
            dsig[self.names.index("sigma")] = 1.0
        else:
            assert self.setup.sigma is not None
            sigma = float(self.setup.sigma)
        if self.setup.top_mu is not None:
            dtop[:] = 0.0
        return mu, sigma, dmu, dtop, dsig

    def packing(self, theta: Array, grains: int) -> Packing:
        """The packing of ``grains`` grains at the reported parameters ``theta``."""
        mu, sigma, _, _, _ = self._mu_sigma(theta, grains)
        return self._packing(theta, mu, sigma)

    def _packing(self, theta: Array, mu: Array, sigma: float) -> Packing:
        s = self.setup
        top_mu = float(theta[0]) if s.top_mu is None else s.top_mu
        top_alpha = s.alpha if s.top_alpha_deg is None else math.radians(s.top_alpha_deg)
        return Packing.from_arrays(
            mu=np.clip(mu, 0.0, None),
            sigma=sigma,
            alpha=s.alpha,
            m=s.mass,
            P0=s.overweight,
            top_mu=top_mu,
            top_alpha=top_alpha,
            grains=mu.shape[0],
        )

    def contacts_curve(self, theta: Array, grains: int) -> tuple[Array, Array, Array]:
        """Filled masses ``0, m, 2m, ...``, the apparent mass there and its Jacobian.

        Index 0 is the top contact (filled mass 0: the overweight), index ``i+1`` contact
        ``i``.  The Jacobian (shape ``(Q, grains+1)``) is with respect to the reported
        parameters.
        """
        mu, sigma, dmu, dtop, dsig = self._mu_sigma(theta, grains)
        p = self._packing(theta, mu, sigma)
        P = solve_P(p, "iterative")[0]
        S = sensitivities(p, P, dmu=dmu, dtop_mu=dtop, dsigma=dsig)
        dA = apparent_sensitivities(p, P, S, dmu, self.setup.apparent)
        s = self.setup
        top_alpha = float(p.top_alpha[0])
        if s.apparent == "normal":
            a_top, d_top = s.overweight, np.zeros(self.size)
            apparent = P
        else:
            a_top = float(kern.theta(p.top_mu[0], top_alpha)) * s.overweight
            d_top = float(kern.theta_dmu(top_alpha)) * dtop * s.overweight
            apparent = np.asarray(kern.theta(p.mu[0], p.alpha[0]) * P, dtype=np.float64)
        x = s.mass * np.arange(grains + 1, dtype=np.float64)
        y = np.concatenate([[a_top], apparent])
        J = np.concatenate([d_top[:, None], dA], axis=1)
        return x, y, J

    def evaluate(self, theta: Array, filled_mass: Array) -> tuple[Array, Array]:
        """Apparent mass at ``filled_mass`` (interpolated between contacts) and its Jacobian
        ``(n, Q)`` with respect to the reported parameters."""
        return self.at(filled_mass)(theta)

    def at(self, filled_mass: Array) -> Callable[[Array], tuple[Array, Array]]:
        """:meth:`evaluate` at fixed filled masses, with the column's length and the
        interpolation worked out once (a fit evaluates the same points many times)."""
        grains = grains_for(filled_mass, self.setup.mass)
        lo, w = interpolation(filled_mass, self.setup.mass, grains)
        hi, v = lo + 1, (1 - w)[:, None]

        def evaluate(theta: Array) -> tuple[Array, Array]:
            _, y, J = self.contacts_curve(theta, grains)
            jt = np.ascontiguousarray(J.T)  # (grains + 1, Q): gather whole rows
            value = (1 - w) * y[lo] + w * y[hi]
            return value, v * jt[lo] + w[:, None] * jt[hi]

        return evaluate

    def start_values(self) -> list[Array]:
        """Internal start points inside the box (the paper's values and a few others)."""
        s = self.setup
        mu_hi = s.tan_alpha
        mu_lo = s.mu_lower()

        def mu_at(v: float) -> float:
            return float(np.clip(v, mu_lo + 0.02 * (mu_hi - mu_lo), mu_lo + 0.95 * (mu_hi - mu_lo)))

        sig_hi = float(self.upper[-1]) if "sigma" in self.names else 1.0

        def sig_at(v: float) -> float:
            return float(np.clip(v, 0.02 * sig_hi, 0.9 * sig_hi))

        starts: list[list[float]] = []
        if self.kind == "homogeneous":
            for mu in (FIG4.mu0, 0.3 * mu_hi):
                for sg in (FIG4.sigma, 0.6 * sig_hi):
                    starts.append([mu_at(mu), sig_at(sg)][: self.size])
        else:
            for b in (FIG4.b, -FIG4.b):
                for c in (FIG4.c, 0.1 * FIG4.c):
                    row = [mu_at(FIG4.mu0), mu_at(FIG4.mu0 + b), c]
                    if "sigma" in self.names:
                        row.append(sig_at(FIG4.sigma))
                    starts.append(row)
        unique = {tuple(r) for r in starts}
        return [np.asarray(r, dtype=np.float64) for r in sorted(unique)]


def grains_for(filled_mass: Array, mass: float, names: Mapping[str, str] = FIT_PARAMETERS) -> int:
    """Grains needed to reach the largest filled mass (at least one); the message of a mass
    too small calls it ``names["mass"]``."""
    largest = float(np.max(filled_mass)) if filled_mass.size else 0.0
    top = largest / mass  # inf for a subnormal mass: then the difference below is NaN
    needed = top - _WHOLE * max(1.0, top)
    if not needed <= MAX_GRAINS:
        count = f"{math.ceil(needed)}" if needed < 1e15 else f"more than {MAX_GRAINS}"
        least = limit_text(largest / MAX_GRAINS, up=True)
        raise ParameterError(
            f"the grain mass ({names['mass']}) must be at least {least} g for these data (got "
            f"{shown(mass)} g): the largest filled mass {largest:g} g needs {count} grains, "
            f"and the fit builds at most {MAX_GRAINS}"
        )
    return max(1, math.ceil(needed))


def interpolation(filled_mass: Array, mass: float, grains: int) -> tuple[NDArray[np.intp], Array]:
    """Index ``lo`` into ``(top, contact 0, ..., contact grains-1)`` and weight ``w`` so that
    ``value = (1-w) y[lo] + w y[lo+1]`` (whole multiples get ``w = 0`` or ``1`` exactly)."""
    e = filled_mass / mass
    e = np.where(_whole(e), np.rint(e), e)
    lo = np.clip(np.floor(e), 0, max(grains - 1, 0)).astype(np.intp)
    return lo, e - lo


def off_grid(filled_mass: Array, mass: float) -> int:
    """How many filled masses are not whole multiples of the grain mass.

    Examples
    --------
    >>> off_grid(np.array([10.0, 15.0, 20.0]), 10.0)
    1
    """
    return int(np.count_nonzero(~_whole(filled_mass / mass)))


def make_model(kind: str, setup: FitSetup, names: Mapping[str, str] = FIT_PARAMETERS) -> FitModel:
    """The model ``kind`` (one of :data:`MODELS`) with its admissible box; the messages call
    the settings ``names[field]`` (:data:`FIT_PARAMETERS`)."""
    model, sigma, fit_sigma = names["model"], names["sigma"], names["fit_sigma"]
    if kind not in MODELS:
        raise ParameterError(f"{model} must be one of {', '.join(MODELS)} (got {kind!r})")
    mu_lo, mu_hi = setup.mu_lower(), setup.tan_alpha
    sig_hi = min(float(kern.eta(mu_lo, setup.alpha)), COEFF_MAX)  # a fitted sigma: mu_lo = 0
    if kind == "homogeneous":
        if setup.fit_sigma:
            raise ParameterError(
                f"{fit_sigma} belongs to {model} profile (homogeneous fits sigma "
                f"unless {sigma} fixes it)"
            )
        reported: tuple[str, ...] = ("mu",) if setup.sigma is not None else ("mu", "sigma")
        internal = reported
        lo = [mu_lo] + ([] if setup.sigma is not None else [0.0])
        hi = [mu_hi] + ([] if setup.sigma is not None else [sig_hi])
    else:
        if setup.sigma is None and not setup.fit_sigma:
            raise ParameterError(f"{model} profile needs {sigma} (fixed) or {fit_sigma}")
        if setup.sigma is not None and setup.fit_sigma:
            raise ParameterError(f"{sigma} and {fit_sigma} exclude each other")
        reported = ("mu0", "b", "c") + (("sigma",) if setup.fit_sigma else ())
        internal = ("mu0", "mu_first", "c") + (("sigma",) if setup.fit_sigma else ())
        lo = [mu_lo, mu_lo, 0.0] + ([0.0] if setup.fit_sigma else [])
        hi = [mu_hi, mu_hi, C_MAX] + ([sig_hi] if setup.fit_sigma else [])
    return FitModel(
        kind,
        setup,
        reported,
        internal,
        np.asarray(lo, dtype=np.float64),
        np.asarray(hi, dtype=np.float64),
    )
