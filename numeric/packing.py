"""A validated description of one or many pseudo-1D packings.

Conventions (README, "Conventions"): grain 0 is on top; contact ``i`` joins grains ``i`` and
``i+1``; the top contact ``(-1, 0)`` carries the overweight ``P0`` (its normal force) and has
its own friction coefficient ``top_mu`` and angle ``top_alpha``.  Forces are in mass units
(force / g), so masses in grams give forces in grams-force, as on the paper's axes.

All arrays are float64 of shape ``(K, N)`` (``K`` configurations of ``N`` grains), or ``(K,)``
for the top contact and the overweight.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mumodel.numeric.errors import (
    ParameterError,
    check_int,
    finite_real,
    given,
    limit_text,
    real_array,
    shown,
)
from mumodel.numeric.frozen import freeze_arrays, restore_frozen, short_repr
from mumodel.numeric.interval import Interval

__all__ = [
    "ALPHA",
    "COEFFICIENT",
    "COEFF_MAX",
    "EXP_MAX",
    "FORCE_MAX",
    "MASS",
    "NEAR_SINGULAR",
    "OVERWEIGHT",
    "PROFILE_NAMES",
    "Packing",
    "check_angles",
    "check_profile",
    "compact",
    "mu_profile",
    "refuse_masked",
    "require_packing",
]

Array = NDArray[np.float64]


FORCE_MAX = 1e300
"""Largest force (g) any command computes: 1e8 below the largest double, room for sums."""

COEFF_MAX = 1e6
"""Largest friction coefficient (mu, sigma, top mu, and every mu of a profile)."""

COEFFICIENT = Interval(0.0, COEFF_MAX)
"""The friction coefficients a packing takes (``mu``, ``sigma``, ``top_mu``; the range of
``--mu``, ``--sigma`` and ``--top-mu``): products of two coefficients with a force stay
finite (at sigma = 1e200 the solves gave P = -0 and left the weight unbalanced)."""

MASS = Interval(1 / FORCE_MAX, FORCE_MAX, unit="g")
"""Grain masses of the column: lighter ones are subnormal or nearly so (at 5e-324 g the
friction force F = mu P came out equal to P)."""

OVERWEIGHT = Interval(0.0, FORCE_MAX, unit="g")
"""The overweight ``P0`` a packing takes."""

ALPHA = Interval(1e-300, 90.0, hi_open=True, unit="degrees")
"""The contact angles a packing takes, in degrees (the range of ``--alpha``): below 1e-300
degrees the angle in radians is no longer a normal number (5e-324 degrees is 0 radians; at
1e-320 degrees eta = 1/tan(alpha) overflowed)."""


def check_angles(name: str, radians: object) -> None:
    """Refuse a contact angle ``radians`` (one or an array) outside :data:`ALPHA`.

    Raises
    ------
    ParameterError
        The first angle outside, NaN included, named ``name``.
    """
    given_rad = np.asarray(radians, dtype=np.float64).reshape(-1)
    degrees = np.degrees(given_rad)
    k = ALPHA.first_outside(degrees)
    if k is None:
        return
    value = float(given_rad[k])
    if 2.0 <= value < 90.0:  # most likely degrees given for radians (2 rad is 115 degrees)
        raise ParameterError(
            f"{name} is in radians and must lie in (0, pi/2) (got {value:g}; for {value:g} "
            f"degrees pass math.radians({value:g}) = {math.radians(value):.6g})"
        )
    ALPHA.check(name, float(degrees[k]))


EXP_MAX = math.log(np.finfo(np.float64).max)
"""Largest argument of ``exp`` with a finite result (about 709.78)."""

NEAR_SINGULAR = 1e-6
"""How near a singularity a double result is still given: a quantity that divides by
``vartheta`` (eq. (4), k_J) or takes ``atanh(mu_w/eta)`` (k_J) magnifies the inputs'
rounding by about ``1/|vartheta|`` or ``1/(1 - mu_w/eta)``, each relative to its scale;
within this fraction of the singularity the relative error would exceed about 1e-10 (3e-10
for k_J's logarithm), so those results are refused."""


def mu_profile(mu0: float, b: float, c: float, grains: int) -> Array:
    """The paper's profile ``mu_{i,i+1} = mu0 + b exp(-c i)`` for ``i = 0 .. grains-1``.

    Examples
    --------
    >>> mu_profile(0.65, -0.1, 0.5, 3).round(4).tolist()
    [0.55, 0.5893, 0.6132]
    """
    mu0, b, c = (finite_real(n, v) for n, v in (("mu0", mu0), ("b", b), ("c", c)))
    i = np.arange(grains, dtype=np.float64)
    if b == 0:
        return np.full(grains, mu0)
    with np.errstate(over="ignore", invalid="ignore"):
        values = np.asarray(mu0 + b * np.exp(-c * i), dtype=np.float64)
    if not np.all(np.isfinite(values)):
        bound = -EXP_MAX / max(grains - 1, 1)
        raise ParameterError(
            f"mu profile mu0 + b exp(-c i) overflows: c must be > {bound:.6g} for "
            f"{grains} grains (got {shown(c)})"
        )
    return values


PROFILE_NAMES = {"b": "b", "c": "c", "mu": "mu0"}
"""The names :func:`check_profile` reports by default, as :meth:`Packing.profile` spells them
(the command line passes its options instead)."""


def check_profile(
    mu0: float, b: float, c: float, grains: int, names: Mapping[str, str] = PROFILE_NAMES
) -> None:
    """Refuse a profile ``mu0 + b exp(-c i)`` that leaves ``[0, COEFF_MAX]`` at some contact.

    The message names the option (``names["b"]``, ``names["c"]``) and the contact.

    Examples
    --------
    >>> names = {"b": "--mu-b", "c": "--mu-c", "mu": "--mu"}
    >>> check_profile(0.65, -1.0, 0.0, 50, names)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    mumodel.numeric.errors.ParameterError: --mu-b = -1 makes mu_{0,1} = ... = -0.35 < 0 at ...
    """
    if b == 0:
        return
    nb, nc, nm = names["b"], names["c"], names["mu"]
    last = max(grains - 1, 0)
    if c < 0 and last > 0:  # exp(-c i) grows with depth: the exact lower bounds on c
        # exp(-c i) itself must stay a double (binding for a tiny |b|)
        bounds = [(-EXP_MAX / last, f"exp(-({nc}) i) must stay below the largest double")]
        # how far mu may move from mu0 in the sense of b before it leaves [0, COEFF_MAX]
        room = COEFF_MAX - mu0 if b > 0 else mu0
        if room > 0 and 0 <= mu0 + b <= COEFF_MAX:  # logarithms apart: room/|b| underflows
            side = f"below {COEFF_MAX:g}" if b > 0 else ">= 0"
            bounds.append(((math.log(abs(b)) - math.log(room)) / last,
                           f"mu = {nm} + {nb} exp(-({nc}) i) must stay {side}"))  # fmt: skip
        least, why = max(bounds)
        if c < least:
            raise ParameterError(
                f"{nc} must be >= {limit_text(least, up=True)} for {grains} grains with {nb} = "
                f"{shown(b)} (got {shown(c)}): {why}"
            )
    i = np.arange(grains, dtype=np.float64)
    values = mu0 + b * np.exp(-c * i)
    low = np.flatnonzero(values < 0)
    if low.size:
        k = int(low[0])
        bound = limit_text(-mu0 * math.exp(c * (0 if c >= 0 else last)), up=True)
        raise ParameterError(
            f"{nb} = {shown(b)} makes mu_{{{k},{k + 1}}} = {nm} + {nb} exp(-({nc}) {k}) = "
            f"{values[k]:.6g} < 0 at contact ({k},{k + 1}); here {nb} must be >= {bound}"
        )
    high = np.flatnonzero(values > COEFF_MAX)
    if high.size:
        k = int(high[0])
        raise ParameterError(
            f"{nb} = {shown(b)} makes mu_{{{k},{k + 1}}} = {shown(values[k])} > {COEFF_MAX:g} at "
            f"contact ({k},{k + 1})"
        )


def compact(a: Array) -> Array | float:
    """``a`` itself, or its single value when all entries are equal (saves kernel work).

    Examples
    --------
    >>> compact(np.full((2, 3), 0.5))
    0.5
    >>> compact(np.array([[1.0, 2.0]])).shape
    (1, 2)
    """
    first = float(a.flat[0])
    if a.size and bool(np.all(a == first)):
        return first
    return a


def _finite(name: str, value: Array) -> None:
    if not np.all(np.isfinite(value)):
        raise ParameterError(f"{name} must be a finite number (got NaN or infinity)")


def _shape(name: str, value: Any) -> tuple[int, ...]:
    """The shape of ``value``, or a :class:`ParameterError` naming ``name`` (ragged rows)."""
    try:
        return tuple(int(n) for n in np.shape(value))
    except ValueError:
        raise ParameterError(
            f"{name} must be a number, a row of numbers or configurations x grains (got "
            f"{given(value)}: rows of different lengths)"
        ) from None


def refuse_masked(name: str, value: object) -> None:
    """A :class:`ParameterError` naming ``name`` when ``value`` is a masked array with masked
    values: ``np.asarray`` would drop the mask and use the hidden numbers."""
    if np.ma.isMaskedArray(value) and np.ma.is_masked(value):
        raise ParameterError(f"{name} must have no masked values (fill them, or drop them)")


def _broadcast(name: str, value: ArrayLike, shape: tuple[int, ...]) -> Array:
    """``value`` as a finite float64 array of ``shape``: ``(K, N)`` (from a scalar, a row of
    ``N`` or the full array) or ``(K,)`` (from a scalar or ``K`` values)."""
    refuse_masked(name, value)
    try:
        raw = np.asarray(value)
        if not real_array(raw):
            raise TypeError
        arr = np.asarray(raw, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(f"{name} must be numeric (got {given(value)})") from None
    _finite(name, arr)
    try:
        # a copy, always: a caller's array edited later must not change a validated packing
        return np.array(np.broadcast_to(arr, shape), dtype=np.float64, order="C")
    except ValueError:
        row = (
            f", ({shape[1]},) or {shape}"
            if len(shape) == 2
            else f" or {shape}, one per configuration (configs = {shape[0]})"
        )
        raise ParameterError(f"{name} has shape {arr.shape}; expected a scalar{row}") from None


def _inside(interval: Interval, name: str, values: Array) -> None:
    """Refuse the first of ``values`` outside ``interval``, naming ``name``."""
    k = interval.first_outside(values.reshape(-1))
    if k is not None:
        interval.check(name, float(values.flat[k]))


def require_packing(value: object) -> Packing:
    """``value`` when it is a :class:`Packing`, else a :class:`ParameterError` naming
    ``packing`` (the solvers' argument)."""
    if not isinstance(value, Packing):
        raise ParameterError(
            f"packing must be a Packing (Packing.homogeneous, .profile or .from_arrays; got "
            f"{type(value).__name__})"
        )
    # what every solver relies on (a packing built directly had NaN mu reported as an
    # overflow, a negative sigma or mass solved, and 5e-324 g grains given F = P): finite,
    # signed values, normal masses and COEFFICIENT's bound; the masses' and the overweight's
    # ranges are the classmethods' (a packing in other units, scaled, may leave them), and a
    # problem's column of bounds, a Packing too, is checked by the problem under its names
    normal = np.finfo(np.float64).tiny
    for name in ("mu", "sigma", "top_mu", "P0", "m"):
        a = getattr(value, name)
        ok = np.isfinite(a) & ((a >= normal) if name == "m" else (a >= 0))
        if not np.all(ok):
            sign = f">= {normal:.3g} (a normal float)" if name == "m" else ">= 0"
            raise ParameterError(
                f"{name} must be finite and {sign} (got {_fmt(a[~ok].flat[0])}"
                f"{_where(a, ~ok, name)})"
            )
        if name in ("mu", "sigma", "top_mu"):
            _inside(COEFFICIENT, name, a)
    check_angles("alpha", value.alpha)
    check_angles("top_alpha", value.top_alpha)
    return value


@dataclass(frozen=True, eq=False)  # arrays: identity, not an ambiguous ==
class Packing:
    """Validated packing parameters (angles in radians).

    Use :meth:`homogeneous` or :meth:`profile` for the common cases, or :meth:`from_arrays`.

    Attributes
    ----------
    mu : ndarray (K, N)
        Grain-grain friction coefficients ``mu_{i,i+1}`` of contacts 0..N-1.
    sigma : ndarray (K, N)
        Grain-wall friction coefficients ``sigma_i``.
    alpha : ndarray (K, N)
        Contact angles from the vertical ``alpha_{i,i+1}`` in radians, in (0, pi/2).
    m : ndarray (K, N)
        Grain masses (grams; forces come out in grams-force).
    top_mu, top_alpha : ndarray (K,)
        Friction coefficient and angle of the top contact ``(-1, 0)``.
    P0 : ndarray (K,)
        Overweight: the normal force of the top contact.
    """

    mu: Array
    sigma: Array
    alpha: Array
    m: Array
    top_mu: Array
    top_alpha: Array
    P0: Array

    __repr__ = short_repr
    __setstate__ = restore_frozen

    def __post_init__(self) -> None:
        # the classmethods validate the values and the shapes (a problem's check names its
        # own properties); here only the kind every computation relies on (lists failed
        # deep inside a solve, a 1-D mu in the shape)
        for f in fields(self):
            a = getattr(self, f.name)
            if not (isinstance(a, np.ndarray) and a.dtype == np.float64) or (
                f.name == "mu" and a.ndim != 2
            ):
                shape = "(K, N)" if f.name in ("mu", "sigma", "alpha", "m") else "(K,)"
                raise ParameterError(
                    f"{f.name} must be a float64 array of shape {shape}; build a packing with "
                    "Packing.homogeneous, .profile or .from_arrays"
                )
        freeze_arrays(self)  # validated once: nothing may change it in place

    @property
    def shape(self) -> tuple[int, int]:
        """``(K, N)``: configurations and grains."""
        return (int(self.mu.shape[0]), int(self.mu.shape[1]))

    @classmethod
    def from_arrays(
        cls,
        *,
        mu: ArrayLike,
        sigma: ArrayLike,
        alpha: ArrayLike = math.pi / 4,
        m: ArrayLike = 10.0,
        P0: ArrayLike = 0.0,
        top_mu: ArrayLike | None = None,
        top_alpha: ArrayLike | None = None,
        grains: int | None = None,
        configs: int | None = None,
        mu_max: float | None = None,
        sigma_max: float | None = None,
    ) -> Packing:
        """Build and validate a packing; scalars and per-grain rows broadcast.

        ``top_mu`` defaults to the bulk value ``mu`` of contact 0 and ``top_alpha`` to
        ``alpha`` of contact 0 (README, "Conventions"). ``mu_max``/``sigma_max`` are optional
        Coulomb bounds (the static friction coefficients ``mu_f``).

        Examples
        --------
        >>> p = Packing.from_arrays(mu=[0.6, 0.7], sigma=0.25)
        >>> p.shape
        (1, 2)
        >>> Packing.from_arrays(mu=0.6, sigma=-1, grains=3)
        Traceback (most recent call last):
        ...
        mumodel.numeric.errors.ParameterError: sigma must be >= 0 (got -1)
        """
        shapes = [
            _shape(n, v) for n, v in (("mu", mu), ("sigma", sigma), ("alpha", alpha), ("mass", m))
        ]
        n_guess = max((s[-1] for s in shapes if len(s) >= 1), default=None)
        k_guess = max((s[0] for s in shapes if len(s) == 2), default=None)
        n_given = grains if grains is not None else (n_guess if n_guess is not None else 1)
        n = check_int("grains", n_given, 1)
        k = configs if configs is not None else (k_guess if k_guess is not None else 1)
        shape = (check_int("configs", k, 1), n)
        mu_a = _broadcast("mu", mu, shape)
        sigma_a = _broadcast("sigma", sigma, shape)
        alpha_a = _broadcast("alpha", alpha, shape)
        m_a = _broadcast("mass", m, shape)
        tmu = _broadcast("top_mu", mu_a[:, 0] if top_mu is None else top_mu, shape[:1])
        talpha = _broadcast(
            "top_alpha", alpha_a[:, 0] if top_alpha is None else top_alpha, shape[:1]
        )
        p0 = _broadcast("P0", P0, shape[:1])
        for name, arr in (("mu", mu_a), ("sigma", sigma_a), ("top_mu", tmu)):
            if np.any(arr < 0):
                raise ParameterError(f"{name} must be >= 0 (got {_fmt(arr[arr < 0].flat[0])}"
                                     f"{_where(arr, arr < 0, name)})")  # fmt: skip
            _inside(COEFFICIENT, name, arr)
        for name, arr in (("alpha", alpha_a), ("top_alpha", talpha)):
            check_angles(name, arr)
        if np.any(m_a <= 0):
            raise ParameterError(f"mass must be > 0 (got {_fmt(m_a[m_a <= 0].flat[0])})")
        _inside(MASS, "mass", m_a)
        if np.any(p0 < 0):
            raise ParameterError(
                f"P0 (the overweight) must be >= 0 (got {_fmt(p0[p0 < 0].flat[0])})"
            )
        _inside(OVERWEIGHT, "P0 (the overweight)", p0)
        for name, arr, bound in (("mu", mu_a, mu_max), ("sigma", sigma_a, sigma_max)):
            if bound is not None:
                bound = finite_real(f"{name}_max", bound)  # (NaN switched the bound off)
                if bound < 0:  # (the message said "must lie in [0, -1]")
                    raise ParameterError(f"{name}_max must be >= 0 (got {shown(bound)})")
            if bound is not None and np.any(arr > bound):
                raise ParameterError(
                    f"{name} must lie in [0, {bound:g}] (Coulomb bound); got "
                    f"{_fmt(arr[arr > bound].flat[0])}"
                )
        return cls(mu_a, sigma_a, alpha_a, m_a, tmu, talpha, p0)

    @classmethod
    def homogeneous(
        cls,
        *,
        grains: int,
        mu: float,
        sigma: float,
        alpha_deg: float = 45.0,
        mass: float = 10.0,
        P0: float = 0.0,
    ) -> Packing:
        """All contacts alike (the top contact too).

        Examples
        --------
        >>> Packing.homogeneous(grains=4, mu=0.65, sigma=0.25).shape
        (1, 4)
        """
        return cls.from_arrays(
            mu=mu, sigma=sigma, alpha=_rad(alpha_deg), m=mass, P0=P0, grains=grains
        )

    @classmethod
    def profile(
        cls,
        *,
        grains: int = 50,
        mu0: float = 0.65,
        b: float = 0.0,
        c: float = 0.0,
        sigma: float = 0.25,
        alpha_deg: float = 45.0,
        mass: float = 10.0,
        P0: float = 0.0,
        top_mu: float | None = None,
        top_alpha_deg: float | None = None,
    ) -> Packing:
        """Contacts ``mu_{i,i+1} = mu0 + b exp(-c i)``; the top contact has ``top_mu``.

        ``top_mu`` defaults to ``mu0``, the bulk value (README, "Conventions").

        Examples
        --------
        >>> p = Packing.profile(grains=3, b=-0.1, c=0.5)
        >>> float(p.top_mu[0]), round(float(p.mu[0, 0]), 2)
        (0.65, 0.55)
        """
        n = check_int("grains", grains, 1)
        mu0, b, c = (finite_real(k, v) for k, v in (("mu0", mu0), ("b", b), ("c", c)))
        COEFFICIENT.check("mu0", mu0)  # (not the top_mu or mu it makes)
        check_profile(mu0, b, c, n)  # names b and the contact, not the mu it made
        return cls.from_arrays(
            mu=mu_profile(mu0, b, c, n),
            sigma=sigma,
            alpha=_rad(alpha_deg),
            m=mass,
            P0=P0,
            top_mu=mu0 if top_mu is None else top_mu,
            top_alpha=_rad(alpha_deg if top_alpha_deg is None else top_alpha_deg, "top_alpha"),
            grains=n,
        )

    def top(self, grains: int) -> Packing:
        """The top ``grains`` grains of every configuration (the top contact unchanged).

        Examples
        --------
        >>> Packing.profile(grains=5).top(2).shape
        (1, 2)
        """
        n = check_int("grains", grains, 1)
        if n > self.shape[1]:
            raise ParameterError(
                f"grains must be at most the packing's {self.shape[1]} grains (got {n})"
            )
        k = slice(0, n)
        return replace(
            self, mu=self.mu[:, k], sigma=self.sigma[:, k], alpha=self.alpha[:, k], m=self.m[:, k]
        )

    def scaled(self, unit: float) -> Packing:
        """The same packing with masses and overweight in units of ``unit`` (its forces are
        those of this packing divided by ``unit``).

        Examples
        --------
        >>> Packing.homogeneous(grains=2, mu=0.5, sigma=0.2, P0=5.0).scaled(10.0).m.tolist()
        [[1.0, 1.0]]
        """
        u = finite_real("unit", unit)
        if u <= 0:
            raise ParameterError(f"unit must be > 0 (got {shown(u)})")
        with np.errstate(over="ignore", under="ignore"):
            m, p0 = self.m / u, self.P0 / u
        normal = np.finfo(np.float64).tiny  # below it a mass keeps fewer digits
        # (an overweight may underflow: beside normal masses it is negligible, and a problem
        # in units of its load divides a subnormal one further)
        if not (np.all(np.isfinite(m) & (m >= normal)) and np.all(np.isfinite(p0))):
            raise ParameterError(
                f"unit = {shown(u)} takes the masses or the overweight out of the normal floats "
                f"(masses {_fmt(self.m.min())} to {_fmt(self.m.max())} g)"
            )
        return replace(self, m=m, P0=p0)

    def filled_mass(self) -> Array:
        """Cumulative mass above and including grain ``i``, shape ``(K, N)``."""
        return np.cumsum(self.m, axis=1)

    def describe(self) -> dict[str, object]:
        """A JSON-friendly summary of the parameters (ranges per field)."""

        def rng(a: Array) -> list[float] | float:
            lo, hi = float(a.min()), float(a.max())
            return lo if lo == hi else [lo, hi]

        return {
            "configs": self.shape[0],
            "grains": self.shape[1],
            "mu": rng(self.mu),
            "sigma": rng(self.sigma),
            "alpha_deg": rng(np.degrees(self.alpha)),
            "mass": rng(self.m),
            "overweight": rng(self.P0),
            "top_mu": rng(self.top_mu),
            "top_alpha_deg": rng(np.degrees(self.top_alpha)),
        }


def _rad(deg: float, name: str = "alpha") -> float:
    return math.radians(ALPHA.check(name, finite_real(name, deg)))


def _fmt(x: float) -> str:
    return f"{float(x):g}"


def _where(values: Array, mask: NDArray[np.bool_], name: str) -> str:
    """Where the first ``True`` of ``mask`` (configurations x grains, or per configuration)
    lies, for a message: ``mu`` of a contact, ``sigma`` of a grain; nothing when every one of
    ``values`` is the same (a number given for all)."""
    if np.all(values == values.flat[0]):
        return ""
    first = np.argwhere(mask)[0]
    alike = bool(np.all(values == values[:1]))  # one row given for every configuration
    config = f" of configuration {int(first[0])}" if mask.shape[0] > 1 and not alike else ""
    if mask.ndim == 1:
        return config
    k = int(first[1])
    at = f"contact ({k},{k + 1})" if name == "mu" else f"grain {k}"
    return f" at {at}{config}"
