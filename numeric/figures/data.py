"""The data behind figures 2 to 7 (no matplotlib here).

Each ``figN`` function returns a :class:`FigureData`: the table written as ``figN.csv``, the
parameters (with the place in the paper each comes from) written as ``figN.json``, the caption
written as ``figN.caption.txt``, and the arrays the plot needs.

Examples
--------
>>> d = fig5(FigureOptions())
>>> d.columns, round(d.rows[0][2], 2)
(['i', 'filled_mass', 'mu'], 0.55)
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.comparison import Comparison
from mumodel.numeric.ensemble import ensemble_stats
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.experiments import (
    B_SIGNS,
    OVERWEIGHT_SOURCES,
    Curve,
    b_family,
    b_values,
    fig4_curves,
    overweight_for,
    peak,
    profile_curve,
    saturation,
    signed_b,
)
from mumodel.numeric.frozen import short_repr
from mumodel.numeric.janssen import kj_curve
from mumodel.numeric.limits import check_seed
from mumodel.numeric.paper import FIG2, FIG4, FIG6, Fig4Parameters, profile_text, stated_number_id
from mumodel.numeric.verdicts import verdict

__all__ = [
    "FIG2_SEED",
    "FIG3_CHOICES",
    "FigureData",
    "FigureOptions",
    "fig2",
    "fig3",
    "fig4",
    "fig5",
    "fig6",
    "fig7",
]

Array = NDArray[np.float64]

FIG2_SEED = FIG2.seed
"""Root seed of the Fig. 2 ensemble (our choice; the paper gives none)."""


@dataclass(frozen=True)
class Fig3Choices:
    """Fig. 3 values the paper does not print (our choices, recorded in fig3.json)."""

    mu: tuple[float, ...] = tuple(sorted({0.2, 0.4, 0.6, 0.8, FIG4.mu0}))
    mu_w_min: float = 0.02
    mu_w_max: float = 0.8
    points: int = 157
    alpha_deg: float = FIG4.alpha_deg


FIG3_CHOICES = Fig3Choices()

CONVENTION_TEXT = {
    "normal": "Apparent mass: the normal force P_{i,i+1} of the bottom contact of a column of "
    "i+1 grains",
    "vertical": "Apparent mass: the vertical load theta_{i,i+1} P_{i,i+1} of the bottom "
    f"contact (option 'vertical'; the paper's {FIG4.overweight:g} g matches the normal force)",
}


@dataclass(frozen=True)
class FigureOptions:
    """Choices that change what the figures show (all default to the paper as printed)."""

    b_sign: str = "printed"
    convention: str = "normal"
    overweight_source: str = "caption"
    seed: int = FIG2_SEED

    def __post_init__(self) -> None:
        if self.b_sign not in B_SIGNS:
            raise ParameterError(
                f"b-sign must be one of {', '.join(B_SIGNS)} (got {self.b_sign!r})"
            )
        if self.convention not in CONVENTION_TEXT:
            raise ParameterError(
                f"apparent must be one of normal, vertical (got {self.convention!r})"
            )
        if self.overweight_source not in OVERWEIGHT_SOURCES:
            raise ParameterError(
                f"overweight source must be one of {', '.join(OVERWEIGHT_SOURCES)} (got "
                f"{self.overweight_source!r})"
            )
        # checked here, not when Fig. 2 is computed after the other figures' work
        object.__setattr__(self, "seed", check_seed("seed", self.seed))

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly."""
        return {
            "b_sign": self.b_sign,
            "apparent": self.convention,
            "overweight_source": self.overweight_source,
            "seed": self.seed,
        }


@dataclass(frozen=True)
class FigureData:
    """What one figure shows: table, parameters, caption and the arrays to plot."""

    __repr__ = short_repr

    name: str
    title: str
    columns: list[str]
    rows: list[list[Any]]
    parameters: dict[str, Any]
    caption: str
    findings: list[Comparison] = field(default_factory=list)
    series: dict[str, Any] = field(default_factory=dict)

    def payload(self) -> dict[str, Any]:
        """The JSON written beside the figure."""
        return {
            "figure": self.name,
            "title": self.title,
            "parameters": self.parameters,
            "caption": self.caption,
            "findings": [f.as_dict() for f in self.findings],
            "data": f"{self.name}.csv",
            "columns": self.columns,
            "units": "masses and forces in g (force / g); mu, sigma, k_J dimensionless",
        }


def _fig4_params(options: FigureOptions) -> dict[str, Any]:
    return {
        "grains": {
            "value": FIG4.grains,
            "source": f"Sec. 2.2: 'Vessel contains {FIG4.grains} grains'",
        },
        "mass": {"value": FIG4.mass, "source": f"Sec. 2.2 and caption of Fig. 4: {FIG4.mass:g} g"},
        "sigma": {"value": FIG4.sigma, "source": "Sec. 2.2 and caption of Fig. 4"},
        "alpha_deg": {"value": FIG4.alpha_deg, "source": "caption of Fig. 4: pi/4"},
        "mu0": {"value": FIG4.mu0, "source": "caption of Fig. 4"},
        "c": {"value": FIG4.c, "source": f"caption of Fig. 4: {profile_text()}"},
        "top_contact": "friction mu0 and angle alpha (package convention), normal force = P_0",
        "apparent_mass": CONVENTION_TEXT[options.convention],
        "options": options.as_dict(),
    }


def _where(location: str) -> str:
    return {
        "interior": "inside the silo",
        "first contact": "at the first contact",
        "bottom": "at the bottom",
    }[location]


def fig2(options: FigureOptions) -> FigureData:
    """Fig. 2: ensemble mean and spread of the apparent mass against the filled mass."""

    alpha = math.radians(FIG2.alpha_deg)
    st = ensemble_stats(
        FIG2.configs,
        FIG2.grains,
        FIG2.mu_range,
        FIG2.sigma_range,
        alpha,
        FIG2.mass,
        options.seed,
        quantiles=(0.05, 0.5, 0.95),
        convention=options.convention,
        quantile_method="exact",
    )
    mu_mid = sum(FIG2.mu_range) / 2
    sg_mid = sum(FIG2.sigma_range) / 2
    ref = profile_curve(
        b=0.0,
        c=0.0,
        overweight=0.0,
        params=Fig4Parameters(
            grains=FIG2.grains, mass=FIG2.mass, alpha_deg=FIG2.alpha_deg, sigma=sg_mid, mu0=mu_mid
        ),
        convention=options.convention,
    )
    q05, q50, q95 = (st.quantile(q) for q in (0.05, 0.5, 0.95))
    rows = [
        [
            i,
            float(st.filled_mass[i]),
            float(st.mean[i]),
            float(st.std[i]),
            float(q05[i]),
            float(q50[i]),
            float(q95[i]),
            float(st.minimum[i]),
            float(st.maximum[i]),
            float(ref.apparent[i]),
        ]
        for i in range(st.grains)
    ]
    sat = float(ref.apparent[-1])
    caption = (
        f"Fig. 2 (model). Apparent mass against filled mass for {FIG2.configs} random packings "
        f"of {FIG2.grains} grains (m = {FIG2.mass:g} g, alpha = pi/4): mu_{{i,i+1}} uniform in "
        f"[{FIG2.mu_range[0]:g}, {FIG2.mu_range[1]:g}], sigma_i uniform in "
        f"[{FIG2.sigma_range[0]:g}, {FIG2.sigma_range[1]:g}], independently per contact, seed "
        f"{options.seed} (our choice). Line: mean; band: mean +/- one standard deviation; "
        f"dashed: 5 % and 95 % quantiles; dotted: the homogeneous packing at the mid values "
        f"mu = {mu_mid:g}, sigma = {sg_mid:g} (bottom value {sat:.2f} g). "
        f"{CONVENTION_TEXT[options.convention]}. The paper's comparison with Ref. "
        "[clement/epj/2005] is not checked: those data are not part of the paper."
    )
    params = {
        "configs": {
            "value": FIG2.configs,
            "source": f"Sec. 2: 'averaging ... over the {FIG2.configs} configurations'",
        },
        "grains": {"value": FIG2.grains, "source": f"Sec. 2: '{FIG2.grains} grains'"},
        "mass": {"value": FIG2.mass, "source": f"Sec. 2 and caption of Fig. 2: {FIG2.mass:g} g"},
        "alpha_deg": {"value": FIG2.alpha_deg, "source": "Sec. 2: pi/4"},
        "mu_range": {"value": list(FIG2.mu_range), "source": "Sec. 2 and caption of Fig. 2"},
        "sigma_range": {"value": list(FIG2.sigma_range), "source": "Sec. 2 and caption of Fig. 2"},
        "seed": {"value": options.seed, "source": "our choice (the paper gives none)"},
        "draws": st.parameters["draws"],
        "std": "population standard deviation (ddof = 0) over the configurations",
        "quantiles": "exact (numpy.quantile, linear)",
        "apparent_mass": CONVENTION_TEXT[options.convention],
        "options": options.as_dict(),
    }
    return FigureData(
        "fig2",
        "Apparent mass of random packings",
        [
            "i",
            "filled_mass",
            "mean",
            "std",
            "q0.05",
            "q0.5",
            "q0.95",
            "min",
            "max",
            "homogeneous_mid",
        ],
        rows,
        params,
        caption,
        [],
        {"stats": st, "reference": ref, "mu_mid": mu_mid, "sigma_mid": sg_mid},
    )


def fig3(options: FigureOptions) -> FigureData:
    """Fig. 3: k_J against mu_w for several mu, eq. (9) and the depth-based variant."""

    ch = FIG3_CHOICES
    mu_w = np.linspace(ch.mu_w_min, ch.mu_w_max, ch.points)
    curve = kj_curve(list(ch.mu), mu_w, math.radians(ch.alpha_deg))
    rows = [[r["mu"], r["mu_w"], r["kJ_paper"], r["kJ_depth"]] for r in curve.rows()]
    caption = (
        "Fig. 3 (model). Janssen coefficient k_J against the wall friction mu_w for several "
        f"mu (alpha = {ch.alpha_deg:g} deg). Top panel: eq. (9) of the paper, "
        "k_J = (vartheta zeta / 2)(eta/mu_w + 1) ln((eta/mu_w + 1)/(eta/mu_w - 1)), which "
        "compares the paper's lambda (a length in the effective height h~) with d/(2 mu_w k_J). "
        "Bottom panel: the depth-based k_J = zeta ln((eta + mu_w)/(eta - mu_w))/(2 mu_w), from "
        "the decay length in real depth. The values of mu are our choice: the paper does not "
        "print them."
    )
    params = {
        "mu": {"value": list(ch.mu), "source": "our choice (not printed in the paper)"},
        "mu_w": {
            "value": [ch.mu_w_min, ch.mu_w_max, ch.points],
            "source": "our choice: [min, max, points]",
        },
        "alpha_deg": {"value": ch.alpha_deg, "source": "alpha = pi/4 as in Figs. 2 and 4"},
        "kJ_paper": "eq. (9)",
        "kJ_depth": "zeta ln((eta + mu_w)/(eta - mu_w)) / (2 mu_w)",
        "options": options.as_dict(),
    }
    return FigureData(
        "fig3",
        "Janssen coefficient",
        ["mu", "mu_w", "kJ_paper", "kJ_depth"],
        rows,
        params,
        caption,
        [],
        {"curve": curve},
    )


def fig4(options: FigureOptions) -> FigureData:
    """Fig. 4: no overweight; 80.8 g with mu = 0.65; 80.8 g with the mu profile."""
    curves = fig4_curves(FIG4, options.b_sign, options.convention)
    other_sign = "mirrored" if options.b_sign == "printed" else "printed"
    other = fig4_curves(FIG4, other_sign, options.convention)[2]
    b = signed_b(FIG4.b, options.b_sign)
    fnd = verdict("claim:fig4-maximum")
    pk, po = peak(curves[2]), peak(other)
    rows = [
        [
            i,
            float(curves[0].filled_mass[i]),
            float(curves[0].apparent[i]),
            float(curves[1].apparent[i]),
            float(curves[2].apparent[i]),
            float(curves[2].mu[i]),
            float(other.apparent[i]),
        ]
        for i in range(FIG4.grains)
    ]
    sign_note = (
        f"b = {b:g} as printed"
        if options.b_sign == "printed"
        else f"b = {b:+g}: the sign of the paper's b = {FIG4.b:g} MIRRORED (option b-sign "
        "mirrored; not the paper's value)"
    )
    caption = (
        f"Fig. 4 (model). Apparent mass against filled mass, {FIG4.grains} grains of "
        f"{FIG4.mass:g} g, sigma = {FIG4.sigma:g}, alpha = pi/4. Bottom: no overweight, mu = "
        f"{FIG4.mu0:g}. Middle: {FIG4.overweight:g} g overweight, mu = {FIG4.mu0:g}. Top: "
        f"{FIG4.overweight:g} g overweight, mu_{{i,i+1}} = {profile_text(FIG4.mu0, b, FIG4.c)} "
        f"({sign_note}); the top contact has mu = {FIG4.mu0:g}. "
        f"This curve: largest value {pk.value:.2f} g {_where(pk.location)} (filled mass "
        f"{pk.filled_mass:g} g), minimum {pk.minimum:.2f} g at filled mass "
        f"{curves[2].filled_mass[pk.minimum_index]:g} g, interior maximum "
        + ("none" if pk.interior_value is None else f"{pk.interior_value:.2f} g")
        + ". "
        + (
            "The model with the printed sign does NOT give the paper's described shape (a "
            "maximum inside the silo): it peaks at the first contact and dips below the "
            "overweight. "
            if options.b_sign == "printed"
            else ""
        )
        + f"Grey dashed: b = {-b:+g} ("
        + ("sign mirrored, not the paper's value" if other_sign == "mirrored" else "as printed")
        + f") for comparison: largest value {po.value:.2f} g {_where(po.location)} (filled "
        f"mass {po.filled_mass:g} g). "
        f"{CONVENTION_TEXT[options.convention]}."
    )
    params = _fig4_params(options)
    params.update(
        {
            "overweight": {
                "value": FIG4.overweight,
                "source": f"Sec. 2.2: P_0 = {FIG4.overweight:g} g",
            },
            "b": {
                "value": b,
                "printed": FIG4.b,
                "b_sign": options.b_sign,
                "source": "caption of Fig. 4: -0.1",
            },
            "comparison_b": -b,
            "saturation": saturation(FIG4),
        }
    )
    return FigureData(
        "fig4",
        "Apparent mass with and without overweight",
        [
            "i",
            "filled_mass",
            "no_overweight",
            "overweight_mu_const",
            "overweight_mu_profile",
            "mu_profile",
            "overweight_mu_profile_other_sign",
        ],
        rows,
        params,
        caption,
        [fnd],
        {"curves": curves, "other": other, "b": b, "other_sign": other_sign},
    )


def fig5(options: FigureOptions) -> FigureData:
    """Fig. 5: the mu profile against depth in units of filled mass."""
    b = signed_b(FIG4.b, options.b_sign)
    cv: Curve = profile_curve(b=b, c=FIG4.c, overweight=FIG4.overweight, params=FIG4)
    rows = [[i, float(cv.filled_mass[i]), float(cv.mu[i])] for i in range(FIG4.grains)]
    fnd = verdict("num:fig5-mu-range")
    caption = (
        f"Fig. 5 (model). The friction coefficients mu_{{i,i+1}} = "
        f"{profile_text(FIG4.mu0, b, FIG4.c)} of the top curve of Fig. 4 against the depth of "
        f"contact i in units of filled mass (the mass of grains 0..i, {FIG4.mass:g} g each); the "
        f"open marker at 0 is the top contact (-1,0), whose mu = {FIG4.mu0:g} is the package's "
        f"convention. mu runs from {cv.mu[0]:.2f} to {cv.mu[-1]:.2f}"
        + (" (sign of b mirrored: not the paper's value)." if options.b_sign == "mirrored" else ".")
    )
    params = _fig4_params(options)
    params["b"] = {"value": b, "printed": FIG4.b, "b_sign": options.b_sign}
    return FigureData(
        "fig5",
        "The mu profile",
        ["i", "filled_mass", "mu"],
        rows,
        params,
        caption,
        [fnd] if options.b_sign == "printed" else [],
        {"curve": cv, "b": b},
    )


def _curve_order(fam: list[Curve]) -> str:
    """Where the curve of the most negative ``b`` lies against ``b = 0`` (the caption's
    'bottom' and 'upper' curves)."""
    b0 = next(cv for cv in fam if cv.b == 0.0)
    bmin = fam[0]
    below = np.flatnonzero(bmin.apparent < b0.apparent)
    if below.size == 0:
        return f"the b = {bmin.b:g} curve lies above the b = 0 curve everywhere"
    if below[0] == 0:
        where = f"the b = {bmin.b:g} curve starts below the b = 0 curve"
    else:
        where = (
            f"the b = {bmin.b:g} curve is above the b = 0 curve only down to filled mass "
            f"{bmin.filled_mass[below[0] - 1]:g} g and below it from "
            f"{bmin.filled_mass[below[0]]:g} g on"
        )
    return (
        f"{where} (its minimum {bmin.apparent.min():.2f} g, at filled mass "
        f"{bmin.filled_mass[int(np.argmin(bmin.apparent))]:g} g, against "
        f"{b0.apparent[int(np.argmin(bmin.apparent))]:.2f} g for b = 0 there)"
    )


def _at_bottom(fam: list[Curve]) -> bool:
    """Whether the largest apparent mass of some curve sits at the bottom contact (a cross)."""
    return any(peak(cv).location == "bottom" for cv in fam)


def _maxima(fam: list[Curve]) -> str:
    """Where the largest apparent mass of each curve with ``b != 0`` sits."""
    peaks = [(cv.b, peak(cv)) for cv in fam if cv.b != 0.0]
    inner = [pp for _, pp in peaks if pp.interior_value is not None]
    at_top = [pp for _, pp in peaks if pp.location == "first contact"]
    by_abs = [pp.value for _, pp in sorted(peaks, key=lambda t: abs(t[0]))]
    rising = all(a < b for a, b in itertools.pairwise(by_abs))
    return (
        f"for the {len(peaks)} curves with b != 0 the largest apparent mass sits at the first "
        f"contact in {len(at_top)}; interior maxima: {len(inner)}; the largest value "
        f"{'rises' if rising else 'does not rise monotonically'} with |b| "
        f"({by_abs[0]:.2f} to {by_abs[-1]:.2f} g)"
    )


def fig6(options: FigureOptions) -> FigureData:
    """Fig. 6: the rescaled b family (apparent and filled mass in overweight units)."""
    p0 = overweight_for("fig6", options.overweight_source)
    fam = b_family(p0, b_sign=options.b_sign, convention=options.convention)
    rows = [
        [
            cv.b,
            i,
            float(cv.filled_mass[i] / p0),
            float(cv.apparent[i] / p0),
            float(cv.filled_mass[i]),
            float(cv.apparent[i]),
        ]
        for cv in fam
        for i in range(FIG4.grains)
    ]
    found = [verdict(stated_number_id("fig6"))]
    if options.b_sign == "printed" and options.overweight_source == "caption":
        found.append(verdict("claim:fig6-family"))  # its overweights are the captions' ones
    bs = b_values(FIG6, options.b_sign)
    caption = (
        f"Fig. 6 (model). Rescaled apparent mass against rescaled filled mass (both in units "
        f"of the overweight P_0 = {p0:g} g, from the {options.overweight_source}"
        f"{' of Fig. 6' if options.overweight_source == 'caption' else ''}) for b from "
        f"{bs[0]:g} to {bs[-1]:g} through {FIG6.b_step:g}; c = {FIG4.c:g} and the rest as in "
        "Fig. 4. The caption's 'overweight and saturated pressure equals "
        f"{FIG6.stated_saturation:g} g' does not "
        f"hold in the model: the saturation is {saturation(FIG4):.2f} g. "
        + (
            f"The paper says the bottom curve is b = 0 and the upper one b = {bs[0]:g}; in the "
            f"model {_curve_order(fam)}."
            if options.b_sign == "printed"
            else "Sign of b mirrored (option b-sign mirrored): not the paper's values."
        )
        + f" {CONVENTION_TEXT[options.convention]}."
    )
    params = _fig4_params(options)
    params.update(
        {
            "overweight": {
                "value": p0,
                "source": options.overweight_source,
                "caption_value": FIG6.stated_saturation,
            },
            "b": {
                "values": bs.tolist(),
                "printed": [FIG6.b_start, FIG6.b_stop, FIG6.b_step],
                "b_sign": options.b_sign,
                "source": "caption of Fig. 6",
            },
            "saturation": saturation(FIG4),
        }
    )
    return FigureData(
        "fig6",
        "Rescaled family in b",
        ["b", "i", "filled_over_P0", "apparent_over_P0", "filled_mass", "apparent"],
        rows,
        params,
        caption,
        found,
        {"family": fam, "P0": p0},
    )


def fig7(options: FigureOptions) -> FigureData:
    """Fig. 7: the largest apparent mass against b, and where it sits."""
    p0 = overweight_for("fig7", options.overweight_source)
    other_sign = "mirrored" if options.b_sign == "printed" else "printed"
    fam = b_family(p0, b_sign=options.b_sign, convention=options.convention)
    ofam = b_family(p0, b_sign=other_sign, convention=options.convention)
    rows = []
    for sign, curves in ((options.b_sign, fam), (other_sign, ofam)):
        for cv in curves:
            pk = peak(cv)
            rows.append(
                [
                    sign,
                    cv.b,
                    pk.value,
                    pk.index,
                    pk.location,
                    pk.filled_mass,
                    pk.interior_value,
                    pk.interior_index,
                ]
            )
    found = [verdict(stated_number_id("fig7"))]
    if options.b_sign == "printed" and options.overweight_source == "caption":
        found.append(verdict("claim:fig6-family"))  # its overweights are the captions' ones
    caption = (
        f"Fig. 7 (model). The largest apparent mass of each curve of the b family of Fig. 6 "
        f"against b, here with {p0:g} g overweight (from the {options.overweight_source}"
        f"{' of Fig. 7' if options.overweight_source == 'caption' else ''}). Filled circles: an "
        f"interior maximum; open circles: the largest value sits at the first contact (a "
        f"boundary maximum, not a maximum inside the silo)"
        + ("; crosses: at the bottom" if _at_bottom(fam) or _at_bottom(ofam) else "")
        + ". Solid: b "
        f"{'as printed' if options.b_sign == 'printed' else 'mirrored'}; grey dashed: the "
        f"{other_sign} sign for comparison"
        + (" (not the paper's values)." if other_sign == "mirrored" else ".")
        + (f" In the model, {_maxima(fam)}." if options.b_sign == "printed" else "")
        + f" {CONVENTION_TEXT[options.convention]}."
    )
    params = _fig4_params(options)
    params.update(
        {
            "overweight": {
                "value": p0,
                "source": options.overweight_source,
                "caption_value": FIG6.stated_overweight_fig7,
            },
            "b_sign": options.b_sign,
        }
    )
    return FigureData(
        "fig7",
        "Largest apparent mass against b",
        [
            "b_sign",
            "b",
            "max_apparent",
            "max_index",
            "max_location",
            "max_filled_mass",
            "interior_max",
            "interior_index",
        ],
        rows,
        params,
        caption,
        found,
        {"family": fam, "other": ofam, "P0": p0, "other_sign": other_sign},
    )
