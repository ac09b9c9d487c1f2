"""The validated description of an ensemble of random packings (defaults: the paper's Fig. 2).

Examples
--------
>>> spec = EnsembleSpec()  # the paper's Fig. 2: 100 packings of 50 grains of 10 g
>>> spec.configs, spec.grains, spec.mu_range, spec.sigma_range, spec.seed
(100, 50, (0.63, 0.73), (0.25, 0.27), 2007)
>>> spec.replace(configs=10).configs
10
>>> EnsembleSpec(mu_range=(0.6, 1.2))  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
mumodel.numeric.errors.ParameterError: mu range HI must be < tan(alpha) = 0.99... (got 1.2)
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import InitVar, dataclass
from typing import Any

import numpy as np

from mumodel.numeric import _kernels as kern
from mumodel.numeric.ensemble.bounds import gain_ratio_bound, histogram_bounds
from mumodel.numeric.errors import (
    ParameterError,
    check_int,
    finite_real,
    given,
    limit_text,
    listed,
    shown,
)
from mumodel.numeric.limits import RANGES, check_seed
from mumodel.numeric.packing import COEFFICIENT, check_angles
from mumodel.numeric.paper import FIG2

__all__ = [
    "FORCE_LIMIT",
    "MAX_CONFIGS",
    "MAX_GRAINS",
    "NAMES",
    "EnsembleSpec",
    "check_levels",
    "check_range",
]

MAX_GRAINS = 10**6
"""Grains per packing: the per-depth statistics and one configuration's draws stay within
a few hundred MiB."""

MAX_CONFIGS = 2**31 - 1
"""Configurations (histogram counters are 32-bit)."""

FORCE_LIMIT = 1e300
"""Largest apparent mass an ensemble may reach: every bound, sum and square of the statistics
stays a finite double (the largest is about 1.8e308)."""


NAMES: Mapping[str, str] = {
    "mu_range": "mu range",
    "sigma_range": "sigma range",
    "mass": "mass",
    "overweight": "overweight",
}
"""What the messages of :class:`EnsembleSpec` call its parameters (the command line gives its
options instead)."""


def check_range(name: str, rng: Sequence[float]) -> tuple[float, float]:
    try:
        values = tuple(rng)
    except TypeError:
        values = ()
    if len(values) != 2:
        raise ParameterError(f"{name} must be two numbers LO HI (got {given(rng)})")
    lo, hi = (finite_real(name, x) for x in values)  # never strings or bools
    if lo < 0:
        raise ParameterError(f"{name} LO must be >= 0 (got {shown(lo)})")
    if lo > hi:
        raise ParameterError(f"{name} needs LO <= HI (got {lo:g} > {hi:g})")
    return lo, hi


def _number(name: str, value: object) -> float:
    return finite_real(name, value)  # a number, never a string or a bool float() would take


def check_levels(quantiles: Sequence[float]) -> tuple[float, ...]:
    """Quantile levels as a tuple of floats in ``[0, 1]`` (one-line error otherwise).

    Examples
    --------
    >>> check_levels([0.5, 0.95])
    (0.5, 0.95)
    """
    span = RANGES["ensemble"]["quantiles"]
    items = listed("quantiles", quantiles, f"numbers in {span}", hint=False)
    try:
        levels = tuple(finite_real("quantiles", q) + 0.0 for q in items)  # (-0 is 0)
    except TypeError:
        raise ParameterError(f"quantiles must be numbers in {span}") from None
    for q in levels:
        span.check("quantiles", q)
    return levels


@dataclass(frozen=True)
class EnsembleSpec:
    """``configs`` random packings of ``grains`` grains: validated when built, then frozen.

    Each configuration draws ``mu_{i,i+1}`` and ``sigma_i`` independently and uniformly per
    contact; all grains share the angle ``alpha`` and the mass; the top contact ``(-1, 0)``
    has the friction of contact 0 and carries the overweight.  The defaults are the paper's
    Fig. 2 (``numeric/paper.py``).

    Attributes
    ----------
    configs, grains : int
        ``K`` configurations (``1 .. MAX_CONFIGS``) of ``N`` grains (``1 .. MAX_GRAINS``).
    mu_range, sigma_range : (float, float)
        Uniform ranges: ``0 <= mu_lo <= mu_hi < tan(alpha)`` (every wall pushes) and
        ``0 <= sigma_lo <= sigma_hi < eta(mu_lo)`` (every transfer factor of eq. (4) is positive,
        so every drawn packing is admissible).
    alpha : float
        Contact angle, radians, in ``(0, pi/2)``.
    mass : float
        Grain mass (g), ``> 0``.
    seed : int
        Root seed, ``>= 0`` (how draws map to configurations: :mod:`.draws`).
    overweight : float
        ``P0`` on the top contact (g), ``>= 0``.

    Mass and overweight are further bounded so that no apparent mass can exceed
    :data:`FORCE_LIMIT` (the bound is checked on :func:`.bounds.histogram_bounds`, which holds for
    every packing in the box); the error states the largest admissible value.
    """

    configs: int = FIG2.configs
    grains: int = FIG2.grains
    mu_range: tuple[float, float] = FIG2.mu_range
    sigma_range: tuple[float, float] = FIG2.sigma_range
    alpha: float = math.radians(FIG2.alpha_deg)
    mass: float = FIG2.mass
    seed: int = FIG2.seed
    overweight: float = 0.0
    names: InitVar[Mapping[str, str] | None] = None
    """What the messages call the parameters (:data:`NAMES`, the keys replaced as given); not
    stored."""

    def __post_init__(self, names: Mapping[str, str] | None) -> None:
        nm = {**NAMES, **(names or {})}
        put = object.__setattr__
        put(self, "configs", check_int("configs", self.configs, 1, MAX_CONFIGS))
        put(self, "grains", check_int("grains", self.grains, 1, MAX_GRAINS))
        put(self, "seed", check_seed("seed", self.seed))
        a, m, p0 = (
            _number(n, v)
            for n, v in (
                ("alpha", self.alpha),
                ("mass", self.mass),
                ("overweight", self.overweight),
            )
        )
        check_angles("alpha", a)
        RANGES["ensemble"]["mass"].check(nm["mass"], m)
        if not (math.isfinite(p0) and p0 >= 0):
            raise ParameterError(
                f"{nm['overweight']} must be a finite number >= 0 (got {shown(p0)})"
            )
        mu = check_range(nm["mu_range"], self.mu_range)
        sg = check_range(nm["sigma_range"], self.sigma_range)
        for name, (_lo, hi) in (("mu_range", mu), ("sigma_range", sg)):  # a packing's range
            if hi > COEFFICIENT.hi:
                raise ParameterError(f"{nm[name]} HI must lie in {COEFFICIENT} (got {shown(hi)})")
        tan_a = math.tan(a)
        if mu[1] >= tan_a:
            raise ParameterError(
                f"{nm['mu_range']} HI must be < tan(alpha) = {shown(tan_a)} (got {shown(mu[1])})"
            )
        eta_lo = float(kern.eta(mu[0], a))
        if sg[1] >= eta_lo:
            raise ParameterError(
                f"{nm['sigma_range']} HI must be < eta(mu LO) = {eta_lo:.6g} so that every "
                f"transfer factor of eq. (4) is positive (got {shown(sg[1])})"
            )
        put(self, "alpha", a)
        put(self, "mass", m)
        put(self, "overweight", p0)
        put(self, "mu_range", mu)
        put(self, "sigma_range", sg)
        self._check_finite(nm)

    def _check_finite(self, nm: Mapping[str, str]) -> None:
        """Refuse a mass or overweight for which some packing could exceed FORCE_LIMIT.

        ``P_i <= m Hi_i(m = 1, P0 = 0) + R P0`` (:mod:`.bounds`); each term gets half the limit.
        """
        n, mu, sg, a = self.grains, self.mu_range, self.sigma_range, self.alpha
        half = FORCE_LIMIT / 2
        unit_hi = float(np.max(histogram_bounds(n, mu, sg, a, 1.0, 0.0)[1]))
        if not (math.isfinite(unit_hi) and self.mass * unit_hi <= half):
            top = half / unit_hi if math.isfinite(unit_hi) else 0.0
            raise ParameterError(
                f"{nm['mass']} must be <= {limit_text(top, up=False)} g for {n} grains in these "
                "ranges, "
                f"so that every apparent mass stays below {FORCE_LIMIT:g} g (got "
                f"{shown(self.mass)})"
            )
        ratio = gain_ratio_bound(mu, a)
        if self.overweight * ratio > half:
            raise ParameterError(
                f"{nm['overweight']} must be <= {limit_text(half / ratio, up=False)} g in these "
                "ranges, "
                f"so that every apparent mass stays below {FORCE_LIMIT:g} g (got "
                f"{shown(self.overweight)})"
            )

    def replace(self, **changes: Any) -> EnsembleSpec:
        """A copy with ``changes`` applied, validated again."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """The parameters, JSON-friendly (angle in degrees)."""
        return {
            "configs": self.configs,
            "grains": self.grains,
            "mu_range": list(self.mu_range),
            "sigma_range": list(self.sigma_range),
            "alpha_deg": math.degrees(self.alpha),
            "mass": self.mass,
            "overweight": self.overweight,
            "seed": self.seed,
        }
