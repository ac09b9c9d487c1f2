"""The plot of a fit: data with error bars, the fitted curves, residuals in a panel below.

Matplotlib is imported only by this module (``mumodel fit --plot`` imports it lazily).
Without an uncertainty column the error bars are the residual standard deviation
``sqrt(chi2/dof)`` estimated by the fit, and the legend says so.  Of more than
:data:`PLOT_POINTS` data points, that many evenly spaced ones are drawn (the legend says how
many of how many): the fit uses them all, and a million markers at 3.4 inches took 1 GiB to
draw.
"""

from __future__ import annotations

import math
import os
from typing import Any

import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure

from mumodel.numeric.errors import ParameterError
from mumodel.numeric.figures.render import DPI, METADATA, STYLE
from mumodel.numeric.fit.estimate import FitResult
from mumodel.numeric.fit.janssen import janssen_curve
from mumodel.numeric.formats import FIGURE_FORMATS
from mumodel.numeric.io import atomic_path
from mumodel.numeric.limits import FIT_PLOT_POINTS as PLOT_POINTS

__all__ = ["PLOT_FORMATS", "PLOT_POINTS", "draw_fit", "save_fit_plot"]

PLOT_FORMATS = FIGURE_FORMATS

_TEX = {"mu": r"$\mu$", "mu0": r"$\mu_0$", "sigma": r"$\sigma$", "b": "$b$", "c": "$c$"}


def _errors(res: FitResult) -> tuple[Any, str]:
    d = res.data
    if d.uncertainty is not None:
        return d.uncertainty, "data (error bars: uncertainty column)"
    red = res.stats.reduced_chi2
    if red is None or not math.isfinite(red):
        return None, "data"
    return np.full(
        d.size, math.sqrt(red)
    ), f"data (error bars: residual std {math.sqrt(red):.3g} g)"


def draw_fit(res: FitResult) -> Figure:
    """The two-panel figure of ``res``."""
    with mpl.rc_context(STYLE):
        fig = Figure(figsize=(3.4, 3.6), layout="constrained")
        top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=(2.2, 1.0))
        d = res.data
        err, label = _errors(res)
        shown = np.unique(np.linspace(0, d.size - 1, min(d.size, PLOT_POINTS)).round().astype(int))
        if shown.size < d.size:
            label += f"; {shown.size} of {d.size} points drawn"
        err = None if err is None else err[shown]
        x = d.filled_mass[shown]
        top.errorbar(
            x,
            d.apparent_mass[shown],
            yerr=err,
            fmt="o",
            ms=2.2,
            color="k",
            lw=0.6,
            elinewidth=0.6,
            capsize=1.2,
            label=label,
            zorder=3,
        )
        names = ", ".join(
            f"{_TEX.get(n, n)}={v:.4g}" for n, v in zip(res.model.names, res.values, strict=True)
        )
        top.plot(
            res.curve_filled,
            res.curve_apparent,
            color="C3",
            lw=1.0,
            label=f"mu-model ({res.model.kind}): {names}",
        )
        j = res.janssen
        zmax = float(max(res.curve_filled[-1], float(np.max(d.filled_mass))))
        if j is not None:
            z = np.linspace(0.0, zmax, 400)
            top.plot(
                z,
                janssen_curve(z, j.p_inf, j.decay_length)[0],
                color="C0",
                ls="--",
                lw=0.9,
                label=rf"Janssen: $p_\infty$={j.p_inf:.4g} g, $\lambda$={j.decay_length:.4g} g",
            )
        ylab = {"normal": r"apparent mass $P$ (g)", "vertical": r"vertical load $\theta P$ (g)"}
        top.set_ylabel(ylab[res.model.setup.apparent])
        if float(np.min(d.apparent_mass)) < 0.5 * float(np.max(d.apparent_mass)):
            top.set_ylim(bottom=0)
        top.legend(loc="lower right", fontsize=5.5)
        bottom.axhline(0.0, color="0.5", lw=0.6)
        bottom.errorbar(
            x,
            res.residuals[shown],
            yerr=err,
            fmt="o",
            ms=2.2,
            color="C3",
            lw=0.6,
            elinewidth=0.6,
            capsize=1.2,
            label=rf"mu-model, $\chi^2$={res.stats.chi2:.4g}",
        )
        if j is not None:
            bottom.plot(
                x,
                (d.apparent_mass - j.model)[shown],
                "s",
                ms=2.0,
                mfc="white",
                mec="C0",
                mew=0.6,
                zorder=4,
                label=rf"Janssen, $\chi^2$={j.stats.chi2:.4g}",
            )
        bottom.set_xlabel("filled mass (g)")
        bottom.set_ylabel("data - model (g)")
        bottom.set_xlim(0, zmax * 1.02)
        lo, hi = bottom.get_ylim()
        bottom.set_ylim(lo, hi + 0.45 * (hi - lo))  # room for the legend above the points
        bottom.legend(loc="upper center", ncols=2, fontsize=5.5)
        return fig


def save_fit_plot(res: FitResult, path: str | os.PathLike[str]) -> None:
    """Draw and save atomically; the format comes from the suffix (png, pdf or svg)."""
    fmt = os.fspath(path).rsplit(".", 1)[-1].lower() if "." in os.fspath(path) else ""
    if fmt not in PLOT_FORMATS:
        raise ParameterError(
            f"plot must end in .{', .'.join(PLOT_FORMATS)} (got {os.fspath(path)!r})"
        )
    fig = draw_fit(res)
    # in the style: svg.hashsalt, read as the file is written, fixes the SVG's ids
    with atomic_path(path, suffix=f".{fmt}", option="--plot") as tmp, mpl.rc_context(STYLE):
        fig.savefig(tmp, format=fmt, dpi=DPI, metadata=METADATA[fmt])
