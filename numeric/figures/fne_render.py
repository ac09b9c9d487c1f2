"""Matplotlib drawing of the ``fne`` figure (imported by :mod:`mumodel.numeric.figures.render`)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from mumodel.numeric.figures.data import FigureData

__all__ = ["draw_fne"]

_STYLE = {
    "fne_paper": ("C0", "FNE, paper cones"),
    "fne_paper_torque": ("C3", "FNE, paper cones + moment"),
    "mu_model": ("C2", r"$\mu$-model ensemble"),
}


def draw_fne(data: FigureData, size: tuple[float, float]) -> Figure:
    """Bands of the contact force under the three measures; the density of ``f``."""
    x = data.series["filled_mass"]
    env = data.series["envelope"]
    fig = Figure(figsize=(size[0] * 1.6, size[1]), layout="constrained")
    ax, bx = fig.subplots(1, 2, width_ratios=(1.6, 1))
    ax.fill_between(x, env.lower, env.upper, color="0.88", lw=0, label="envelope, paper cones")
    for key, (mean, lo, hi) in data.series["stats"].items():
        color, label = _STYLE[key]
        # a faint fill and dashed edges: where two bands overlap their fills mix, and the
        # edges still show where each one ends
        ax.fill_between(x, lo, hi, color=color, alpha=0.1, lw=0)
        ax.plot(x, lo, x, hi, color=color, lw=0.6, ls="--")
        ax.plot(x, mean, color=color, lw=1.0, label=label)
    ax.set_xlim(float(x[0]), float(x[-1]))
    ax.set_ylim(0, float(np.max(env.upper)) * 1.05)
    ax.set_xlabel("filled mass (g)")
    ax.set_ylabel(r"contact force $P_{i,i+1}$ (g)")
    ax.legend(loc="upper left", fontsize=5.5)
    bins = data.series["f_bins"]
    mid = 0.5 * (bins[1:] + bins[:-1])
    for key, dens in data.series["f_density"].items():
        color, label = _STYLE[key]
        bx.step(mid, dens, where="mid", color=color, lw=0.9, label=label)
    (ref,) = bx.plot(mid, np.exp(-mid), color="k", ls="--", lw=0.8, label=r"$e^{-f}$")
    bx.set_xlabel(r"$f = P/\langle P\rangle$")
    bx.set_ylabel("density")
    bx.set_xlim(0, float(bins[-1]))
    # the colours are the left panel's; only the reference curve needs a key here, and a key
    # of all four would cover the peak
    bx.legend(handles=[ref], loc="upper right", fontsize=5.5)
    return fig
