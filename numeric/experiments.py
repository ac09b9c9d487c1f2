"""Overweight experiments of Sec. 2.2 and 3 of the paper: Fig. 4 to 7 as data.

Everything here uses the paper's printed parameters (:mod:`mumodel.numeric.paper`) and the
package conventions (grain 0 on top; the top contact carries the overweight as its normal
force, with the bulk friction ``mu0`` and the angle ``alpha``; apparent mass = the normal force
``P_{i,i+1}`` of the bottom contact of a column of ``i + 1`` grains, or the vertical load
``theta P`` as the option ``"vertical"``).

The sign of ``b`` is a named option: ``"printed"`` uses the paper's values (``b = -0.1`` in
Fig. 4, ``b`` from ``-0.2`` to ``0`` in Fig. 6); ``"mirrored"`` uses ``-b``.  The mirrored sign
is never substituted silently: under the model the printed sign gives a peak at the first
contact followed by a dip below the overweight, not the interior maximum the paper describes
(:func:`mumodel.numeric.verdicts.fig4_maximum` judges this).

Examples
--------
>>> c = profile_curve(b=-0.1, c=0.5, overweight=80.8)
>>> round(float(c.apparent[0]), 2), peak(c).location
(84.45, 'first contact')
>>> p = peak(profile_curve(b=0.1, c=0.5, overweight=80.8))
>>> p.location, p.index, round(p.value, 2)
('interior', 5, 85.13)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.comparison import interior_maxima
from mumodel.numeric.errors import ParameterError, finite_real
from mumodel.numeric.frozen import FrozenArrays
from mumodel.numeric.packing import Packing
from mumodel.numeric.paper import (
    FIG4,
    FIG6,
    Fig4Parameters,
    Fig6Parameters,
)
from mumodel.numeric.solvers import solve

__all__ = [
    "B_SIGNS",
    "OVERWEIGHT_SOURCES",
    "Curve",
    "Peak",
    "b_family",
    "b_values",
    "fig4_curves",
    "overweight_for",
    "peak",
    "profile_curve",
    "saturation",
    "signed_b",
]

Array = NDArray[np.float64]

B_SIGNS = ("printed", "mirrored")
"""``printed``: b as the paper prints it; ``mirrored``: ``-b`` (not in the paper)."""

OVERWEIGHT_SOURCES = ("caption", "fig4", "saturation")
"""Overweight of Figs. 6 and 7: the figure's own caption (80.32 g, 80.83 g), the 80.8 g of
Sec. 2.2 / Fig. 4, or the model's saturation ``m / (2 sigma vartheta)``."""


@dataclass(frozen=True)
class Curve(FrozenArrays):
    """Apparent mass against filled mass for one packing (mass units, g)."""

    label: str
    filled_mass: Array
    apparent: Array
    mu: Array
    overweight: float
    b: float
    c: float
    convention: str = "normal"
    moment_residual: Array = field(default_factory=lambda: np.zeros(0))


@dataclass(frozen=True)
class Peak:
    """The largest apparent mass of a curve and where it sits.

    ``location`` is ``"first contact"`` (index 0), ``"bottom"`` (last contact) or
    ``"interior"``; ``interior_value``/``interior_index`` describe the largest interior local
    maximum (``P_{i-1} < P_i >= P_{i+1}``), ``None`` if there is none.
    """

    value: float
    index: int
    location: str
    filled_mass: float
    interior_value: float | None
    interior_index: int | None
    minimum: float
    minimum_index: int


def signed_b(b: float, b_sign: str) -> float:
    """``b`` under the sign option (``+0.0`` for zero).

    Examples
    --------
    >>> signed_b(-0.1, "printed"), signed_b(-0.1, "mirrored")
    (-0.1, 0.1)
    """
    if b_sign not in B_SIGNS:
        raise ParameterError(f"b-sign must be one of {', '.join(B_SIGNS)} (got {b_sign!r})")
    out = b if b_sign == "printed" else -b
    return out + 0.0


def saturation(params: Fig4Parameters = FIG4) -> float:
    """The homogeneous saturation ``m g / (2 sigma vartheta)`` (mass units).

    Examples
    --------
    >>> round(saturation(), 3)
    80.812

    Raises
    ------
    ParameterError
        A parameter outside a packing's range, or a column that does not saturate: it
        saturates only when the walls carry weight (``sigma > 0``) and push
        (``mu0 < tan(alpha)``, where ``vartheta > 0``).
    """
    named = {n: finite_real(n, getattr(params, n)) for n in ("mu0", "sigma", "alpha_deg", "mass")}
    p = Packing.homogeneous(
        grains=1,
        mu=named["mu0"],
        sigma=named["sigma"],
        alpha_deg=named["alpha_deg"],
        mass=named["mass"],
    )  # the ranges of a packing
    mu0, sigma, alpha = float(p.mu[0, 0]), float(p.sigma[0, 0]), float(p.alpha[0, 0])
    if not (sigma > 0 and mu0 < math.tan(alpha)):
        raise ParameterError(
            f"the column saturates only for sigma > 0 and mu0 < tan(alpha) = "
            f"{math.tan(alpha):.6g} (got sigma = {sigma:g}, mu0 = {mu0:g})"
        )
    with np.errstate(over="ignore"):
        value = float(kern.saturation(float(p.m[0, 0]), 1.0, mu0, sigma, alpha))
    if not math.isfinite(value):  # sigma vartheta below the floats' resolution of the mass
        raise ParameterError(
            f"the saturation m / (2 sigma vartheta) exceeds the largest float (sigma = "
            f"{sigma:g}, mu0 = {mu0:g}, alpha = {named['alpha_deg']:g} degrees)"
        )
    return value


def profile_curve(
    *,
    b: float,
    c: float,
    overweight: float,
    params: Fig4Parameters = FIG4,
    mu0: float | None = None,
    convention: str = "normal",
    label: str = "",
    method: str = "iterative",
) -> Curve:
    """Solve ``mu_{i,i+1} = mu0 + b e^{-c i}`` with the overweight; the Fig. 4 set-up."""
    packing = Packing.profile(
        grains=params.grains,
        mu0=params.mu0 if mu0 is None else mu0,
        b=b,
        c=c,
        sigma=params.sigma,
        alpha_deg=params.alpha_deg,
        mass=params.mass,
        P0=overweight,
    )
    res = solve(packing, method).require_admissible()
    return Curve(
        label=label,
        filled_mass=res.filled_mass[0].copy(),
        apparent=np.asarray(res.apparent_mass(convention)[0], dtype=np.float64).copy(),
        mu=packing.mu[0].copy(),
        overweight=float(overweight),
        b=float(b),
        c=float(c),
        convention=convention,
        moment_residual=res.moment_residual[0].copy(),
    )


def fig4_curves(
    params: Fig4Parameters = FIG4, b_sign: str = "printed", convention: str = "normal"
) -> list[Curve]:
    """The three curves of Fig. 4: no overweight; overweight, ``mu = mu0``; overweight, profile.

    Examples
    --------
    >>> [round(float(c.apparent[-1]), 2) for c in fig4_curves()]
    [80.41, 80.81, 80.76]
    """
    b = signed_b(params.b, b_sign)
    return [
        profile_curve(
            b=0.0,
            c=0.0,
            overweight=0.0,
            params=params,
            convention=convention,
            label="no overweight",
        ),
        profile_curve(
            b=0.0,
            c=0.0,
            overweight=params.overweight,
            params=params,
            convention=convention,
            label=f"{params.overweight:g} g, mu = {params.mu0:g}",
        ),
        profile_curve(
            b=b,
            c=params.c,
            overweight=params.overweight,
            params=params,
            convention=convention,
            label=f"{params.overweight:g} g, mu = {params.mu0:g} {b:+g} e^(-{params.c:g} i)",
        ),
    ]


def b_values(fig6: Fig6Parameters = FIG6, b_sign: str = "printed") -> Array:
    """The b family of Fig. 6 (``-0.2`` to ``0`` through ``0.02``; mirrored: ``0.2`` to ``0``).

    Examples
    --------
    >>> b_values().tolist()[:3], len(b_values())
    ([-0.2, -0.18, -0.16], 11)
    """
    n = round((fig6.b_stop - fig6.b_start) / fig6.b_step) + 1
    vals = [round(fig6.b_start + k * fig6.b_step, 12) for k in range(n)]
    return np.array([signed_b(v, b_sign) for v in vals], dtype=np.float64)


def overweight_for(
    figure: str, source: str = "caption", params: Fig4Parameters = FIG4, fig6: Fig6Parameters = FIG6
) -> float:
    """The overweight used for ``figure`` ("fig6" or "fig7") under ``source``.

    Examples
    --------
    >>> overweight_for("fig6"), overweight_for("fig7"), overweight_for("fig6", "fig4")
    (80.32, 80.83, 80.8)
    """
    if source not in OVERWEIGHT_SOURCES:
        raise ParameterError(
            f"overweight source must be one of {', '.join(OVERWEIGHT_SOURCES)} (got {source!r})"
        )
    if source == "fig4":
        return params.overweight
    if source == "saturation":
        return saturation(params)
    if figure == "fig6":
        return fig6.stated_saturation
    if figure == "fig7":
        return fig6.stated_overweight_fig7
    raise ParameterError(f"figure must be fig6 or fig7 (got {figure!r})")


def b_family(
    overweight: float,
    *,
    params: Fig4Parameters = FIG4,
    fig6: Fig6Parameters = FIG6,
    b_sign: str = "printed",
    convention: str = "normal",
) -> list[Curve]:
    """One Fig. 4-type curve per ``b`` of :func:`b_values` (``c`` and the rest from Fig. 4)."""
    return [
        profile_curve(
            b=float(b),
            c=params.c,
            overweight=overweight,
            params=params,
            convention=convention,
            label=f"b = {b:g}",
        )
        for b in b_values(fig6, b_sign)
    ]


def peak(curve: Curve) -> Peak:
    """Where the apparent mass of ``curve`` is largest, and its largest interior maximum."""
    p = curve.apparent
    n = p.shape[0]
    i = int(np.argmax(p))
    loc = "first contact" if i == 0 else ("bottom" if i == n - 1 else "interior")
    interior = interior_maxima(p.tolist())
    j_best = max(interior, key=lambda j: p[j]) if interior else None
    return Peak(
        value=float(p[i]),
        index=i,
        location=loc,
        filled_mass=float(curve.filled_mass[i]),
        interior_value=None if j_best is None else float(p[j_best]),
        interior_index=j_best,
        minimum=float(p.min()),
        minimum_index=int(np.argmin(p)),
    )
