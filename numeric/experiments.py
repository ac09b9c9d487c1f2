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
(:func:`findings` computes and states this).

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

import itertools
import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.comparison import Comparison, agrees_at_printed_precision, interior_maxima
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.packing import Packing
from mumodel.numeric.paper import (
    FIG4,
    FIG5,
    FIG6,
    Fig4Parameters,
    Fig6Parameters,
    profile_text,
    stated_number_id,
)
from mumodel.numeric.solvers import solve

__all__ = [
    "AUDIT_IDS",
    "B_SIGNS",
    "OVERWEIGHT_SOURCES",
    "Curve",
    "Finding",
    "Peak",
    "b_family",
    "b_values",
    "fig4_curves",
    "findings",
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
class Curve:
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
    """
    return float(
        kern.saturation(params.mass, 1.0, params.mu0, params.sigma, math.radians(params.alpha_deg))
    )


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


Finding = Comparison
"""A figure finding is a :class:`~mumodel.numeric.comparison.Comparison`, like an audit entry."""


AUDIT_IDS = {
    f"overweight-{FIG4.overweight:g}": stated_number_id("overweight"),
    f"fig6-saturation-{FIG6.stated_saturation:g}": stated_number_id("fig6"),
    f"fig7-overweight-{FIG6.stated_overweight_fig7:g}": stated_number_id("fig7"),
    "fig4-top-curve-maximum": "claim:fig4-maximum",
    "fig6-curve-order": "claim:fig6-family",
    "fig7-maximum": "claim:fig6-family",
    "no-overweight-profile": "claim:no-overweight-same",
    "fig5-mu-range": "num:fig5-mu-range",
    "moment-balance": "claim:moment",
}
"""Finding id -> id of the audit entry (``mumodel.symbolic.audit``) on the same statement."""


def findings(params: Fig4Parameters = FIG4, fig6: Fig6Parameters = FIG6) -> list[Finding]:
    """The numeric comparisons behind the figure captions and SUMMARY.md, all computed here.

    Examples
    --------
    >>> {f.id: f.status for f in findings()}["overweight-80.8"]
    'agrees'
    """
    out: list[Finding] = []
    sat = saturation(params)
    for fid, src, value, decimals, said in (
        (
            f"overweight-{params.overweight:g}",
            "Sec. 2.2, caption of Fig. 4",
            params.overweight,
            1,
            f"overweight P_0 = {params.overweight:g} g",
        ),
        (
            f"fig6-saturation-{fig6.stated_saturation:g}",
            "caption of Fig. 6",
            fig6.stated_saturation,
            2,
            f"overweight and saturated pressure equal {fig6.stated_saturation:g} g",
        ),
        (
            f"fig7-overweight-{fig6.stated_overweight_fig7:g}",
            "caption of Fig. 7",
            fig6.stated_overweight_fig7,
            2,
            f"{fig6.stated_overweight_fig7:g} g overweight",
        ),
    ):
        ok = agrees_at_printed_precision(sat, value)
        out.append(
            Finding(
                fid,
                src,
                said,
                f"saturation m/(2 sigma vartheta) = {sat:.4f} g at mu = {params.mu0:g}, sigma = "
                f"{params.sigma:g}, alpha = {params.alpha_deg:g} deg, m = {params.mass:g} g",
                "agrees" if ok else "differs",
                f"{value:g} g is {'' if ok else 'not '}the saturation at the printed precision "
                f"({round(sat, decimals):.{decimals}f} g)",
            )
        )
    # Fig. 4 top curve
    printed = profile_curve(b=params.b, c=params.c, overweight=params.overweight, params=params)
    mirrored = profile_curve(b=-params.b, c=params.c, overweight=params.overweight, params=params)
    pk, mk = peak(printed), peak(mirrored)
    shape_ok = pk.location == "interior"
    out.append(
        Finding(
            "fig4-top-curve-maximum",
            "Sec. 2.2 and caption of Fig. 4 (top curve, mu = "
            f"{profile_text(params.mu0, params.b, params.c)})",
            "a maximum of the apparent mass inside the silo (the top curve 'with the maximum')",
            f"largest value {pk.value:.2f} g at the {pk.location} (filled mass "
            f"{pk.filled_mass:g} g), minimum {pk.minimum:.2f} g at i = {pk.minimum_index} "
            f"(filled mass {printed.filled_mass[pk.minimum_index]:g} g); interior maximum: "
            + ("none" if pk.interior_value is None else f"{pk.interior_value:.2f} g"),
            "agrees" if shape_ok else "differs",
            f"with the printed b = {params.b:g} the curve peaks at the first contact and dips "
            f"below the overweight {params.overweight:g} g; with the sign mirrored (b = "
            f"{-params.b:+g}, not printed) the model gives an interior maximum "
            + (
                f"{mk.interior_value:.2f} g at i = {mk.interior_index} (filled mass "
                f"{mirrored.filled_mass[mk.interior_index]:g} g)"
                if mk.interior_value is not None and mk.interior_index is not None
                else "(none either)"
            ),
        )
    )
    # Fig. 6: bottom curve b = 0, upper b = -0.2
    p0 = overweight_for("fig6", "caption", params, fig6)
    fam = b_family(p0, params=params, fig6=fig6)
    b0 = next(cv for cv in fam if cv.b == 0.0)
    bmin = fam[0]
    below = np.flatnonzero(bmin.apparent < b0.apparent)
    ordered = below.size == 0
    out.append(
        Finding(
            "fig6-curve-order",
            "caption of Fig. 6",
            f"the bottom curve is b = 0, the upper one b = {bmin.b:g}",
            (
                f"the b = {bmin.b:g} curve lies above the b = 0 curve everywhere"
                if ordered
                else f"the b = {bmin.b:g} curve is above the b = 0 curve only down to filled "
                f"mass {bmin.filled_mass[below[0] - 1]:g} g and below it from "
                f"{bmin.filled_mass[below[0]]:g} g on (minimum {bmin.apparent.min():.2f} g vs "
                f"{b0.apparent[int(np.argmin(bmin.apparent))]:.2f} g)"
            ),
            "agrees" if ordered else "differs",
            f"overweight {p0:g} g (caption of Fig. 6), other parameters of Fig. 4",
        )
    )
    fam7 = b_family(overweight_for("fig7"), params=params, fig6=fig6)
    peaks = [(cv.b, peak(cv)) for cv in fam7 if cv.b != 0.0]
    inner = [pp for _, pp in peaks if pp.interior_value is not None]
    at_top = [pp for _, pp in peaks if pp.location == "first contact"]
    by_abs = [pp.value for _, pp in sorted(peaks, key=lambda t: abs(t[0]))]
    rising = all(a < b for a, b in itertools.pairwise(by_abs))
    out.append(
        Finding(
            "fig7-maximum",
            "Sec. 3.2 and caption of Fig. 7",
            "the apparent mass has a maximum whose value depends on b",
            f"for the {len(peaks)} curves with b != 0 the largest apparent mass sits at the first "
            f"contact in {len(at_top)}; interior maxima: {len(inner)}; the largest value "
            f"{'rises' if rising else 'does not rise monotonically'} with |b| "
            f"({by_abs[0]:.2f} to {by_abs[-1]:.2f} g)",
            "agrees" if len(inner) == len(peaks) else "differs",
            f"overweight {overweight_for('fig7'):g} g (caption of Fig. 7); Fig. 7 plots the "
            "largest value wherever it sits and marks boundary maxima",
        )
    )
    # Sec. 3.1: without overweight the profile hardly matters
    c0 = profile_curve(b=0.0, c=0.0, overweight=0.0, params=params)
    c1 = profile_curve(b=params.b, c=params.c, overweight=0.0, params=params)
    d0 = np.abs(c1.apparent - c0.apparent)
    w0 = profile_curve(b=0.0, c=0.0, overweight=params.overweight, params=params)
    d1 = np.abs(printed.apparent - w0.apparent)
    out.append(
        Finding(
            "no-overweight-profile",
            "Sec. 3.1 ('almost the same' without overweight)",
            "constant mu and the profile give almost the same pressure without overweight",
            f"largest difference without overweight {d0.max():.2f} g "
            f"({(d0 / c0.apparent).max():.1%}), with {params.overweight:g} g overweight "
            f"{d1.max():.2f} g ({(d1 / w0.apparent).max():.1%})",
            "ambiguous",
            "'almost the same' is not quantified in the paper: the difference is several times "
            "smaller in grams without overweight, but comparable relative to the load",
        )
    )
    mu = printed.mu
    lo, hi = FIG5.stated_mu_range
    out.append(
        Finding(
            "fig5-mu-range",
            "Sec. 3.1 and Fig. 5",
            f"mu changes from {lo:g} to {hi:g}",
            f"mu_(0,1) = {mu[0]:.4f}, mu_({len(mu) - 1},{len(mu)}) = {mu[-1]:.4f}",
            "agrees"
            if agrees_at_printed_precision(mu[0], lo) and agrees_at_printed_precision(mu[-1], hi)
            else "differs",
            f"the profile {profile_text(params.mu0, params.b, params.c)} of Fig. 4",
        )
    )
    res = printed.moment_residual
    out.append(
        Finding(
            "moment-balance",
            "Sec. 1 ('we omit the equation for the moment of force')",
            "the moment balance is omitted",
            f"torque residual mu_(i,i+1) P_(i,i+1) - mu_(i-1,i) P_(i-1,i) - sigma_i N_i of the "
            f"Fig. 4 top curve: {res[0]:.2f} g at grain 0, max |.| = {np.abs(res).max():.2f} g",
            "differs" if np.abs(res).max() > 1e-9 else "agrees",
            "the paper's solution does not satisfy the moment balance of the grains",
        )
    )
    out.append(
        Finding(
            "fig2-comparison",
            "caption of Fig. 2",
            "data comparable with Ref. [clement/epj/2005]",
            "not checked: the reference data are not part of the paper",
            "ambiguous",
            "the figure shows the model's ensemble mean and spread only",
        )
    )
    return [replace(f, audit_id=AUDIT_IDS.get(f.id, "")) for f in out]


def curve_payload(curve: Curve) -> dict[str, Any]:
    """JSON-friendly description of a curve's parameters."""
    return {
        "label": curve.label,
        "overweight": curve.overweight,
        "b": curve.b,
        "c": curve.c,
        "convention": curve.convention,
    }
