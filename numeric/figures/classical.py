"""Data of the k_J-against-mu figure with the classical lateral-pressure ratios (``figkj``).

Not a figure of the paper: it sets the mu-model's k_J (eq. (9) and the depth-based variant)
beside Jaky's K0, Rankine's Ka and the EN 1991-4 estimate (:mod:`mumodel.numeric.lateral`),
all against the grain-grain friction ``mu`` (``phi = arctan mu`` for the classical ones).

Examples
--------
>>> from mumodel.numeric.figures.data import FigureOptions
>>> d = figkj(FigureOptions())
>>> d.columns[:4], len(d.rows) == FIGKJ_CHOICES.points * len(FIGKJ_CHOICES.mu_w)
(['mu', 'mu_w', 'kJ_paper', 'kJ_depth'], True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mumodel.numeric import lateral
from mumodel.numeric.figures.data import FigureData, FigureOptions
from mumodel.numeric.janssen import kj_curve
from mumodel.numeric.paper import FIG4

__all__ = ["FIGKJ_CHOICES", "FigKjChoices", "figkj"]


@dataclass(frozen=True)
class FigKjChoices:
    """Our choices for the figure (the paper has no such figure), recorded in figkj.json."""

    mu_w: tuple[float, ...] = (0.1, FIG4.sigma, 0.5)  # with the paper's sigma (Sec. 2.2)
    mu_min: float = 0.0
    mu_max_over_tan_alpha: float = 0.98
    points: int = 99
    alpha_deg: float = FIG4.alpha_deg


FIGKJ_CHOICES = FigKjChoices()


def figkj(options: FigureOptions) -> FigureData:
    """k_J against mu for several mu_w, with the classical ratios at phi = arctan mu."""
    ch = FIGKJ_CHOICES
    alpha = math.radians(ch.alpha_deg)
    mu = np.linspace(ch.mu_min, ch.mu_max_over_tan_alpha * math.tan(alpha), ch.points)
    curve = kj_curve(mu, list(ch.mu_w), alpha)
    classical = {
        "phi_deg": lateral.friction_angle_deg(mu),
        "K0_jaky": lateral.jaky_k0(mu),
        "Ka_rankine": lateral.rankine_ka(mu),
        "K_en1991_4": lateral.en1991_4_k(mu),
    }
    rows = [
        [
            float(mu[j]),
            float(w),
            float(curve.kJ_paper[j, q]),
            float(curve.kJ_depth[j, q]),
            *[float(v[j]) for v in classical.values()],
        ]
        for q, w in enumerate(ch.mu_w)
        for j in range(mu.size)
    ]
    # the caption quotes the curves at the paper's bulk friction and wall friction
    j65 = int(np.argmin(np.abs(mu - FIG4.mu0)))
    q25 = list(ch.mu_w).index(FIG4.sigma)
    caption = (
        "k_J against the grain-grain friction mu (alpha = "
        f"{ch.alpha_deg:g} deg) for wall friction mu_w = "
        + ", ".join(f"{w:g}" for w in ch.mu_w)
        + ", beside the classical lateral-pressure ratios at the friction angle phi = "
        "arctan(mu): Jaky's at-rest K0 = 1 - sin(phi) (1944), Rankine's active Ka = "
        "(1 - sin(phi))/(1 + sin(phi)) (1857) and the EN 1991-4 silo estimate "
        "K = 1.1 (1 - sin(phi)). Top: eq. (9) of the paper; bottom: the depth-based k_J. "
        "The classical ratios depend on mu only, the mu-model's k_J also on mu_w and alpha; "
        "they take the bulk's macroscopic angle of internal friction, here set to arctan of "
        "the contact friction for comparison, which in general is not that angle; "
        "both k_J vanish as mu -> tan(alpha), where the grains stop leaning on the wall. At "
        f"mu = {mu[j65]:.3g}, mu_w = {FIG4.sigma:g}: kJ_paper = "
        f"{curve.kJ_paper[j65, q25]:.3f}, kJ_depth = "
        f"{curve.kJ_depth[j65, q25]:.3f}, K0 = "
        f"{classical['K0_jaky'][j65]:.3f}, Ka = {classical['Ka_rankine'][j65]:.3f}, "
        f"K(EN 1991-4) = {classical['K_en1991_4'][j65]:.3f}. Not a figure of the paper."
    )
    params = {
        "mu": {
            "value": [float(mu[0]), float(mu[-1]), ch.points],
            "source": "our choice: [min, max, points], max = "
            f"{ch.mu_max_over_tan_alpha:g} tan(alpha)",
        },
        "mu_w": {
            "value": list(ch.mu_w),
            "source": f"our choice; {FIG4.sigma:g} is sigma of Sec. 2.2",
        },
        "alpha_deg": {"value": ch.alpha_deg, "source": "alpha = pi/4 as in Figs. 2 and 4"},
        "kJ_paper": "eq. (9)",
        "kJ_depth": "zeta ln((eta + mu_w)/(eta - mu_w)) / (2 mu_w)",
        "phi_deg": "arctan(mu): mu taken as the internal (grain-grain) friction",
        **lateral.SOURCES,
        "options": options.as_dict(),
    }
    return FigureData(
        "figkj",
        "Janssen coefficient and the classical lateral-pressure ratios",
        ["mu", "mu_w", "kJ_paper", "kJ_depth", *classical],
        rows,
        params,
        caption,
        [],
        {"mu": mu, "curve": curve, "classical": classical},
    )
