"""Matplotlib drawing of the ``janssen2d`` figure (imported by
:mod:`mumodel.numeric.figures.render`)."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from mumodel.numeric.figures.data import FigureData
from mumodel.numeric.sampling.diagnostics import LEVELS

__all__ = ["draw_janssen2d"]

_STYLE = {
    "envelope_min": ("0.35", "envelope min"),
    "envelope_max": ("0.6", "envelope max"),
    "engine": ("k", "engine (pymunk)"),
    "fne_mean": ("C0", f"FNE mean, {LEVELS[0]:.0%}-{LEVELS[-1]:.0%}"),
}


def _short_mass(v: float) -> str:
    """Three significant digits, at most five digits wide, so that neighbouring labels stay
    apart: ``693``, ``42400``, and from 10^5 on a power of ten (``1.25 x 10^6`` in mathtext).

    Examples
    --------
    >>> [_short_mass(v) for v in (12.345, 99.96, 693.2, 42412.0, 99950.0, 1249000.0)]
    ['12.3', '100', '693', '42400', '$1.00\\\\times10^{5}$', '$1.25\\\\times10^{6}$']
    """
    rounded = float(f"{v:.3g}")  # (99950 rounds to 100000, which is six digits)
    if rounded < 100:
        return f"{v:.3g}"
    if rounded < 1e5:
        return f"{rounded:.0f}"
    mantissa, exponent = f"{v:.2e}".split("e")
    return f"${mantissa}\\times10^{{{int(exponent)}}}$"


def draw_janssen2d(data: FigureData, size: tuple[float, float]) -> Figure:
    """One panel per width: the envelope band, the engine's floor load, the FNE mean with its
    quantile range as error bars, and each curve's Janssen fit (dashed)."""
    widths = data.series["widths"]
    n = len(widths)
    ncols = min(n, 3)
    nrows = math.ceil(n / ncols)
    fig = Figure(
        figsize=(size[0] * (0.85 + 0.55 * (ncols - 1)), size[1] * (0.2 + 0.8 * nrows)),
        layout="constrained",
    )
    axes = np.atleast_1d(fig.subplots(nrows, ncols, squeeze=False)).ravel()
    fitted: dict[str, None] = {}  # the fitted curves, in the order first drawn
    for ax, (w, s) in zip(axes, widths.items(), strict=False):
        z = s["filled_mass"]
        cv = s["curves"]
        hi = cv["envelope_max"]
        finite = np.isfinite(hi)
        # the axis shows the grains' weight and every curve but the maximum, with room; a
        # maximum beyond it is drawn to the top and its value written there
        shown = np.r_[z, cv["envelope_min"], cv["engine"], s["fne_band"][:, 1]]
        top = 1.6 * float(np.nanmax(shown))
        ax.fill_between(
            z, cv["envelope_min"], np.where(finite, np.minimum(hi, top), top), color="0.85",
            lw=0, label="admissible floor load",
        )  # fmt: skip
        labels = 0  # drawn so far: labels step down over three heights, not to overlap
        for k, (x, v, status) in enumerate(zip(z, hi, s["status_max"], strict=True)):
            if status in ("unbounded", "at_least"):
                text = "max\nunbounded" if status == "unbounded" else "max\nbeyond cap"
            elif status == "optimal" and v > top:
                text = f"max\n{_short_mass(v)} g"
            else:
                continue
            last = k == len(z) - 1  # the last label ends at its point, inside the axes
            ax.annotate(text, (x, top), xytext=(2 if last else 0, -4 - 13 * (labels % 3)),
                        textcoords="offset points", ha="right" if last else "center", va="top",
                        fontsize=5.5, color="0.35")  # fmt: skip
            labels += 1
            # inside the frame: half of a marker on the top line was drawn outside the axes
            ax.plot([x], [0.985 * top], marker="^", color="0.35", ms=3)
        ax.plot(z, cv["envelope_min"], color=_STYLE["envelope_min"][0], lw=0.8, marker=".",
                ms=3, label=_STYLE["envelope_min"][1])  # fmt: skip
        ax.plot(z, cv["engine"], color="k", lw=0.9, marker="o", ms=2.5, label=_STYLE["engine"][1])
        fne = cv["fne_mean"]
        ok = np.isfinite(fne)
        if ok.any():
            band = s["fne_band"]
            ax.errorbar(
                z[ok], fne[ok], yerr=np.abs(np.c_[fne[ok] - band[ok, 0], band[ok, 1] - fne[ok]].T),
                color="C0", lw=0.8, marker="s", ms=2.5, capsize=1.5, label=_STYLE["fne_mean"][1],
            )  # fmt: skip
        zz = np.linspace(0.0, float(z[-1]), 100)
        ax.plot(zz, zz, color="0.5", ls=":", lw=0.6)
        for key, fit in s["fits"].items():
            if fit is not None:
                ax.plot(zz, fit.at(zz), color=_STYLE[key][0], ls="--", lw=0.6)
                fitted.setdefault(key, None)
        ax.set_xlim(0.0, float(z[-1]) * 1.04)
        ax.set_ylim(0.0, top)
        ax.set_title(f"width {w:g} d", fontsize=7)
        ax.set_xlabel("filled mass (g)")
        ax.set_ylabel("floor load (g)")
    for ax in axes[n:]:
        ax.set_visible(False)
    for key in fitted:  # each fit in the colour of the curve it fits
        axes[0].plot([], [], color=_STYLE[key][0], ls="--", lw=0.6,
                     label=f"Janssen fit: {_STYLE[key][1].split(' (')[0]}")  # fmt: skip
    axes[0].plot([], [], color="0.5", ls=":", lw=0.6, label="weight of the grains")
    handles, labels = axes[0].get_legend_handles_labels()
    # one panel is narrower than three legend columns
    fig.legend(handles, labels, loc="outside lower center", ncols=2 if ncols == 1 else 3,
               fontsize=5.5)  # fmt: skip
    return fig
