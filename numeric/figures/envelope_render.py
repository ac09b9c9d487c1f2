"""Matplotlib drawing of the envelope figure (imported by :mod:`mumodel.numeric.figures.render`)."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from numpy.typing import NDArray

from mumodel.numeric.envelope import Envelope
from mumodel.numeric.figures.data import FigureData
from mumodel.numeric.paper import ENVELOPE, FIG4

__all__ = ["draw_envelope"]


def draw_envelope(data: FigureData, size: tuple[float, float]) -> Figure:
    """Bands of the admissible contact forces with the mu-model's curves inside."""
    envs = data.series["envelopes"]
    x = data.series["filled_mass"]
    curves = data.series["curves"]
    fig = Figure(figsize=(size[0], size[1] * 1.25), layout="constrained")
    ax = fig.add_subplot()
    paper = envs["paper"]
    top = float(np.nanmax(paper.upper)) * 1.08

    def upper(env: Envelope) -> NDArray[np.float64]:
        u = np.asarray(env.upper, dtype=np.float64)
        return np.where(np.isfinite(u), np.minimum(u, top * 2), top * 2)

    grey = 0.82
    ax.fill_between(x, paper.lower, paper.upper, color=str(grey), lw=0, label="paper senses")
    pt = envs["paper_torque"]
    # the moment's band lies inside the grey one (more constraints): drawn opaque in the
    # colour it shows over the grey, so that its legend patch looks the same
    red = tuple(0.22 * c + 0.78 * grey for c in to_rgb("C3"))
    ax.fill_between(x, pt.lower, upper(pt), color=red, lw=0, label="paper senses + moment")
    ax.plot(x, data.series["bound"], color="k", ls="--", lw=0.8, label=r"column bound $B_i$")
    tc = envs["coulomb_torque"]
    ax.plot(x, tc.lower, color="darkred", lw=1.0, label="min, Coulomb cones + moment")
    for r, color in zip(ENVELOPE.rolling, ("C0", "C9"), strict=True):
        env = envs[f"rolling_{r:g}"]
        ax.plot(x, env.lower, color=color, lw=1.0, label=f"min, + rolling $R={r:g}$")
    # the two curves nearly coincide at this scale: a broad light line under a dark dashed one
    labels = (f"$\\mu={FIG4.mu0:g}$", r"$\mu$ profile")
    styles = (("#8fd18f", "-", 2.2), ("darkgreen", "--", 0.9))
    for c, lab, (color, ls, lw) in zip(curves, labels, styles, strict=True):
        ax.plot(x, c.apparent, color=color, ls=ls, lw=lw, label=f"$\\mu$-model: {lab}")
    ax.set_xlim(0, float(x[-1]))
    ax.set_ylim(0, top)
    ax.set_xlabel("filled mass (g)")
    ax.set_ylabel(r"contact force $P_{i,i+1}$ (g)")
    ax.legend(loc="upper left", fontsize=5.5)
    return fig
