"""Matplotlib drawing of the envelope figure (imported by :mod:`mumodel.numeric.figures.render`)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray

from mumodel.numeric.envelope import Envelope
from mumodel.numeric.figures.data import FigureData
from mumodel.numeric.paper import ENVELOPE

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

    ax.fill_between(x, paper.lower, paper.upper, color="0.82", lw=0, label="paper senses")
    pt = envs["paper_torque"]
    ax.fill_between(
        x, pt.lower, upper(pt), color="C3", alpha=0.22, lw=0, label="paper senses + moment"
    )
    ax.plot(x, data.series["bound"], color="k", ls="--", lw=0.8, label=r"column bound $B_i$")
    tc = envs["coulomb_torque"]
    ax.plot(x, tc.lower, color="darkred", lw=1.0, label="min, Coulomb cones + moment")
    for r, color in zip(ENVELOPE.rolling, ("C0", "C9"), strict=True):
        env = envs[f"rolling_{r:g}"]
        ax.plot(x, env.lower, color=color, lw=1.0, label=f"min, + rolling $R={r:g}$")
    labels = (r"$\mu=0.65$", r"$\mu$ profile")
    for c, lab, ls in zip(curves, labels, ("-.", "-"), strict=True):
        ax.plot(x, c.apparent, color="C2", ls=ls, lw=0.9, label=f"$\\mu$-model: {lab}")
    ax.set_xlim(0, float(x[-1]))
    ax.set_ylim(0, top)
    ax.set_xlabel("filled mass (g)")
    ax.set_ylabel(r"contact force $P_{i,i+1}$ (g)")
    ax.legend(loc="upper left", fontsize=5.5)
    return fig
