"""Matplotlib drawings of :class:`~mumodel.numeric.figures.data.FigureData`.

Matplotlib is imported here only, lazily by :mod:`mumodel.numeric.figures`; no pyplot and no
global backend switch: each figure is a :class:`matplotlib.figure.Figure` drawn by the Agg
canvas (PNG) or the PDF backend.  Sizes fit one column of a paper (3.4 in wide), 300 dpi PNG.
"""

from __future__ import annotations

import io
from collections.abc import Callable, Sequence
from typing import Any

import matplotlib as mpl
import numpy as np
from matplotlib.figure import Figure

from mumodel.numeric.errors import ParameterError, listed
from mumodel.numeric.experiments import peak
from mumodel.numeric.figures.data import FigureData
from mumodel.numeric.figures.envelope_render import draw_envelope
from mumodel.numeric.figures.fne_render import draw_fne
from mumodel.numeric.figures.janssen2d_render import draw_janssen2d
from mumodel.numeric.paper import FIG2, FIG4, profile_latex

__all__ = ["DPI", "METADATA", "SIZE", "STYLE", "draw", "images"]

SIZE = (3.4, 2.6)
"""Width and height in inches (one column)."""

DPI = 300

STYLE: Any = {
    "font.size": 8,
    "axes.labelsize": 8,
    "legend.fontsize": 6.5,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "lines.linewidth": 1.1,
    "axes.linewidth": 0.6,
    "legend.frameon": False,
    "legend.handlelength": 1.8,
    "mathtext.fontset": "dejavusans",
    "pdf.fonttype": 42,
    "savefig.dpi": DPI,
    "svg.hashsalt": "mumodel",  # the ids in an SVG: the same in every process, not random
}

_APPARENT = {
    "normal": r"apparent mass $P_{i,i+1}$ (g)",
    "vertical": r"vertical load $\theta_{i,i+1}P_{i,i+1}$ (g)",
}


def _fig(height: float = SIZE[1]) -> Figure:
    return Figure(figsize=(SIZE[0], height), layout="constrained")


def _ylabel(data: FigureData) -> str:
    return _APPARENT[str(data.parameters["options"]["apparent"])]


def _fig2(data: FigureData) -> Figure:
    st = data.series["stats"]
    ref = data.series["reference"]
    fig = _fig()
    ax = fig.add_subplot()
    x = st.filled_mass
    ax.fill_between(
        x,
        st.mean - st.std,
        st.mean + st.std,
        color="C0",
        alpha=0.3,
        lw=0,
        label=r"mean $\pm$ std",
    )
    ax.plot(x, st.mean, color="C0", label=f"mean of {st.configs} packings")
    ax.plot(x, st.quantile(0.05), color="C0", ls="--", lw=0.7, label="5 % and 95 % quantiles")
    ax.plot(x, st.quantile(0.95), color="C0", ls="--", lw=0.7)
    ax.plot(
        x,
        ref.apparent,
        color="k",
        ls=":",
        lw=0.9,
        label=rf"homogeneous, $\mu={data.series['mu_mid']:g}$, "
        rf"$\sigma={data.series['sigma_mid']:g}$",
    )
    ax.set_xlabel("filled mass (g)")
    ax.set_ylabel(_ylabel(data))
    ax.set_xlim(0, float(x[-1]))
    ax.set_ylim(bottom=0)
    ax.legend(loc="lower right")
    ax.text(
        0.03,
        0.96,
        f"$\\mu_{{i,i+1}}\\in[{FIG2.mu_range[0]:g},{FIG2.mu_range[1]:g}]$, "
        f"$\\sigma_i\\in[{FIG2.sigma_range[0]:g},{FIG2.sigma_range[1]:g}]$"
        "\n"
        f"{_alpha_text(FIG2.alpha_deg)}, $m_i={FIG2.mass:g}$ g",
        transform=ax.transAxes,
        va="top",
        fontsize=6.5,
    )
    return fig


def _alpha_text(deg: float) -> str:
    """``$\\alpha=\\pi/4$`` for 45 degrees, else the angle in degrees."""
    return r"$\alpha=\pi/4$" if deg == 45.0 else f"$\\alpha={deg:g}^\\circ$"


def _fig3(data: FigureData) -> Figure:
    curve = data.series["curve"]
    fig = _fig(4.4)
    axes = fig.subplots(2, 1, sharex=True)
    for ax, values, label in (
        (axes[0], curve.kJ_paper, r"$k_J$, eq. (9)"),
        (axes[1], curve.kJ_depth, r"$k_J$, from the depth decay"),
    ):
        for j, mu in enumerate(curve.mu):
            ax.plot(curve.mu_w, values[j], color=f"C{j}", label=rf"$\mu={mu:g}$")
        ax.set_ylabel(label)
        ax.set_ylim(bottom=0)
    axes[1].set_xlabel(r"wall friction $\mu_w$")
    axes[1].set_xlim(0, float(curve.mu_w[-1]))
    axes[0].legend(loc="best", ncols=2)
    axes[0].set_title(r"$\alpha=\pi/4$", fontsize=7)
    return fig


def _fig4(data: FigureData) -> Figure:
    curves = data.series["curves"]
    other = data.series["other"]
    b = data.series["b"]
    fig = _fig()
    ax = fig.add_subplot()
    x = curves[0].filled_mass
    ax.plot(
        x,
        curves[2].apparent,
        color="C3",
        marker="o",
        ms=1.8,
        label=rf"{FIG4.overweight:g} g, $\mu_{{i,i+1}}={profile_latex(b=b)}$",
    )
    ax.plot(
        x,
        curves[1].apparent,
        color="C0",
        label=rf"{FIG4.overweight:g} g, $\mu_{{i,i+1}}={FIG4.mu0:g}$",
    )
    ax.plot(x, curves[0].apparent, color="k", label="no overweight")
    ax.plot(
        x,
        other.apparent,
        color="0.55",
        ls="--",
        lw=0.8,
        label=rf"$b={-b:+g}$ ("
        + (
            "sign mirrored, not printed"
            if data.series["other_sign"] == "mirrored"
            else "as printed"
        )
        + ")",
    )
    ax.set_xlabel("filled mass (g)")
    ax.set_ylabel(_ylabel(data))
    ax.set_xlim(0, float(x[-1]))
    ax.set_ylim(0, max(float(c.apparent.max()) for c in (*curves, other)) * 1.2)
    ax.legend(loc="lower right")
    ax.text(
        0.03,
        0.97,
        f"$\\sigma_i={FIG4.sigma:g}$, {_alpha_text(FIG4.alpha_deg)}, $m_i={FIG4.mass:g}$ g",
        transform=ax.transAxes,
        va="top",
        fontsize=6.5,
    )
    return fig


def _fig5(data: FigureData) -> Figure:
    cv = data.series["curve"]
    fig = _fig()
    ax = fig.add_subplot()
    ax.plot(
        cv.filled_mass,
        cv.mu,
        color="C3",
        marker="o",
        ms=2,
        label=rf"$\mu_{{i,i+1}}={profile_latex(b=data.series['b'])}$",
    )
    top_mu = float(data.parameters["mu0"]["value"])
    ax.plot(
        [0.0],
        [top_mu],
        ls="none",
        marker="o",
        mfc="white",
        mec="C3",
        ms=3.5,
        label=r"top contact $(-1,0)$, convention",
    )
    ax.set_xlabel("depth in filled mass (g)")
    ax.set_ylabel(r"friction coefficient $\mu_{i,i+1}$")
    ax.set_xlim(-5, float(cv.filled_mass[-1]))
    ax.legend(loc="lower right" if data.series["b"] < 0 else "upper right")
    return fig


def _fig6(data: FigureData) -> Figure:
    fam = data.series["family"]
    p0 = data.series["P0"]
    fig = _fig()
    ax = fig.add_subplot()
    bs = np.array([cv.b for cv in fam])
    step = float(np.min(np.diff(np.sort(bs)))) if bs.size > 1 else 1.0
    edges = np.append(np.sort(bs) - step / 2, np.max(bs) + step / 2)
    cmap = mpl.colormaps["viridis"].resampled(bs.size)
    norm = mpl.colors.BoundaryNorm(edges, cmap.N)
    for cv in fam:
        ax.plot(cv.filled_mass / p0, cv.apparent / p0, color=cmap(norm(cv.b)), lw=0.9)
    sm = mpl.cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, ax=ax, pad=0.02, fraction=0.06, ticks=np.sort(bs)[::2])
    cb.set_label(rf"$b$ in $\mu_{{i,i+1}}={profile_latex(b=None)}$")
    cb.ax.yaxis.set_major_formatter(
        mpl.ticker.FuncFormatter(lambda v, _pos: f"{v:g}".replace("-", "\u2212"))
    )
    cb.ax.tick_params(labelsize=6.5)
    ax.set_xlabel(rf"filled mass / $P_0$  ($P_0={p0:g}$ g)")
    ylab = (
        "apparent mass" if data.parameters["options"]["apparent"] == "normal" else "vertical load"
    )
    ax.set_ylabel(f"{ylab} / $P_0$")
    ax.set_xlim(0, float(fam[0].filled_mass[-1] / p0))
    return fig


def _fig7(data: FigureData) -> Figure:

    fig = _fig()
    ax = fig.add_subplot()
    for curves, style in ((data.series["family"], "main"), (data.series["other"], "other")):
        bs = np.array([cv.b for cv in curves])
        pks = [peak(cv) for cv in curves]
        vals = np.array([p.value for p in pks])
        color = "C3" if style == "main" else "0.55"
        ax.plot(
            bs,
            vals,
            color=color,
            ls="-" if style == "main" else "--",
            lw=0.9,
            label=(
                "$b$ as printed"
                if (style == "main") == (data.series["other_sign"] == "mirrored")
                else "sign of $b$ mirrored"
            ),
        )
        for b, p in zip(bs, pks, strict=True):
            if p.location == "interior":
                ax.plot(b, p.value, "o", color=color, ms=3.5)
            elif p.location == "first contact":
                ax.plot(b, p.value, "o", mfc="white", mec=color, ms=3.5)
            else:
                ax.plot(b, p.value, "x", color=color, ms=3.5)
    ax.plot([], [], "o", color="k", ms=3.5, label="interior maximum")
    ax.plot([], [], "o", mfc="white", mec="k", ms=3.5, label="at the first contact (boundary)")
    every = [*data.series["family"], *data.series["other"]]
    if any(peak(cv).location == "bottom" for cv in every):
        ax.plot([], [], "x", color="k", ms=3.5, label="at the bottom contact")
    ax.axhline(
        data.series["P0"],
        color="k",
        lw=0.5,
        ls=":",
        label=rf"overweight $P_0={data.series['P0']:g}$ g",
    )
    ax.set_xlabel(rf"$b$ in $\mu_{{i,i+1}}={profile_latex(b=None)}$")
    ax.set_ylabel("largest " + _ylabel(data).replace("apparent mass ", "apparent mass\n"))
    ax.legend(loc="best")
    return fig


def _figkj(data: FigureData) -> Figure:
    mu = data.series["mu"]
    curve = data.series["curve"]
    classical = data.series["classical"]
    fig = _fig(4.4)
    axes = fig.subplots(2, 1, sharex=True)
    styles = (
        ("K0_jaky", r"Jaky $K_0=1-\sin\varphi$", "-"),
        ("K_en1991_4", r"EN 1991-4 $K=1.1(1-\sin\varphi)$", "--"),
        ("Ka_rankine", r"Rankine $K_a$", ":"),
    )
    for ax, values, label in (
        (axes[0], curve.kJ_paper, r"$k_J$, eq. (9)"),
        (axes[1], curve.kJ_depth, r"$k_J$, from the depth decay"),
    ):
        for q, w in enumerate(curve.mu_w):
            ax.plot(mu, values[:, q], color=f"C{q}", label=rf"$\mu_w={w:g}$")
        for key, text, ls in styles:
            ax.plot(mu, classical[key], color="k", ls=ls, lw=0.9, label=text)
        ax.set_ylabel(label)
        ax.set_ylim(0, 1.05 * float(max(values.max(), classical["K_en1991_4"].max())))
    axes[1].set_xlabel(r"grain-grain friction $\mu$ ($\varphi=\arctan\mu$)")
    axes[1].set_xlim(0, float(mu[-1]))
    axes[0].legend(loc="upper right", ncols=2, fontsize=5.5)
    axes[0].set_title(r"$\alpha=\pi/4$", fontsize=7)
    return fig


_DRAW: dict[str, Callable[[FigureData], Figure]] = {
    "fig2": _fig2,
    "fig3": _fig3,
    "fig4": _fig4,
    "fig5": _fig5,
    "fig6": _fig6,
    "fig7": _fig7,
    "figkj": _figkj,
    "envelope": lambda data: draw_envelope(data, SIZE),
    "fne": lambda data: draw_fne(data, SIZE),
    "janssen2d": lambda data: draw_janssen2d(data, SIZE),
    "janssen2d-small": lambda data: draw_janssen2d(data, SIZE),
}


def draw(data: FigureData) -> Figure:
    """The matplotlib figure of ``data`` (in the package style)."""
    with mpl.rc_context(STYLE):
        return _DRAW[data.name](data)


METADATA: dict[str, dict[str, Any]] = {
    # each backend has its own metadata keys; no dates, so files are reproducible
    "png": {"Software": "mumodel"},
    "pdf": {"Creator": "mumodel", "CreationDate": None},
    "svg": {"Creator": "mumodel", "Date": None},
}


def images(data: FigureData, formats: Sequence[str]) -> dict[str, bytes]:
    """Draw ``data`` once and return its image in each of ``formats`` (format -> the bytes
    of the file).

    Raises
    ------
    ParameterError
        A format none of ``png``, ``pdf``, ``svg`` (as a list, not one string).
    """
    names = listed("formats", formats, ", ".join(METADATA))
    if any(f not in METADATA for f in names):
        raise ParameterError(f"formats must be a list of {', '.join(METADATA)} (got {formats!r})")
    out = {}
    with mpl.rc_context(STYLE):
        fig = _DRAW[data.name](data)
        for fmt in names:
            buffer = io.BytesIO()
            fig.savefig(buffer, format=fmt, dpi=DPI, metadata=METADATA[fmt])
            out[fmt] = buffer.getvalue()
            # the first format's constrained layout places the axes for all of them: every
            # format shows the same layout, and it is not computed again (a fifth of a
            # second per format)
            fig.set_layout_engine("none")
    return out
