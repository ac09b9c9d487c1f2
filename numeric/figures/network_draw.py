"""A picture of a 2D packing: disks, boundaries and its force chains.

Each contact with a normal force ``N > 0`` is a segment between the two centres (or from the
centre to the contact point on a boundary) whose width is proportional to ``N``; a legend
gives the widths of a few forces in g.  Disks are thin outlines, boundaries solid lines (a
piston dashed), the aspect equal, as in the force-chain figures of the granular literature.

Examples
--------
>>> import numpy as np
>>> from mumodel.numeric.network.packing import Boundary, Network
>>> floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
>>> net = Network.build([(0.0, 1.0, 1.0, 2.0)], [floor], [(0, -1)])
>>> fig = draw_network(net, np.array([2.0, 0.0]), "one grain")
>>> len(fig.axes)
1
"""

from __future__ import annotations

import math
import os
import textwrap
from typing import Any

import matplotlib as mpl
import numpy as np
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle
from numpy.typing import NDArray

from mumodel.numeric.binary_scale import exponent
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.figures.render import DPI, METADATA, STYLE
from mumodel.numeric.formats import FIGURE_FORMATS
from mumodel.numeric.io import atomic_path
from mumodel.numeric.network.packing import Network

__all__ = ["FORCE_COLOUR", "WIDTH_MAX", "draw_network", "figure_format", "save_network_drawing"]

Array = NDArray[np.float64]

SMALLEST_DRAWN = 1e-250
"""Largest coordinate below which a packing is drawn in another unit: matplotlib takes axis
limits below about 2e-287 for a singular range (``transforms.nonsingular``) and draws
nothing (a packing of 1e-300 came out blank)."""

FORCE_COLOUR = "#5a0f0f"
"""The force segments' colour (a dark red, distinct from the black outlines)."""

WIDTH_MAX = 3.0
"""Line width (points) of the largest normal force."""

TITLE_CHARS = 50
"""Characters per title line at 7 pt on the drawing's 3.4 in width (with a margin)."""


def figure_format(path: str | os.PathLike[str], option: str = "--out") -> str:
    """The format of ``path`` from its suffix (one of ``FIGURE_FORMATS``), else an error."""
    text = os.fspath(path)
    fmt = text.rsplit(".", 1)[-1].lower() if "." in os.path.basename(text) else ""
    if fmt not in FIGURE_FORMATS:
        raise ParameterError(f"{option} must end in .{', .'.join(FIGURE_FORMATS)} (got {text!r})")
    return fmt


def _nice(value: float) -> float:
    """The largest of 1, 2, 5 times a power of ten not above ``value``."""
    exp = math.floor(math.log10(value))
    for m in (5.0, 2.0, 1.0):
        if m * 10.0**exp <= value:
            return m * 10.0**exp
    return 10.0**exp


def _box(xy: Array, radius: Array) -> tuple[float, float, float, float]:
    lo = (xy - radius[:, None]).min(axis=0)
    hi = (xy + radius[:, None]).max(axis=0)
    return float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])


def _boundary_segments(net: Network, xy: Array, radius: Array, unit: int) -> list[Any]:
    """Each boundary line as a segment across the packing's extent along it (so that a floor
    ends at the walls the grains touch), in the drawing's unit ``2**unit``."""
    out = []
    for bd in net.boundaries:
        (px, py), (nx, ny) = (math.ldexp(c, -unit) for c in bd.point), bd.normal
        tx, ty = -ny, nx
        # the extent of the packing along the line's direction, around the foot of the centre
        ends = np.r_[xy - radius[:, None], xy + radius[:, None]]
        proj = (ends - np.array([px, py])) @ np.array([tx, ty])
        a, b = float(proj.min()), float(proj.max())
        out.append(((px + a * tx, py + a * ty), (px + b * tx, py + b * ty)))
    return out


def draw_network(net: Network, x: Array, title: str) -> Figure:
    """The packing ``net`` with the normal forces ``x[:C]`` (g) as force chains."""
    n_forces = np.asarray(x[: net.contacts], dtype=np.float64)
    # a packing smaller than SMALLEST_DRAWN is drawn in a power of two near its size (exact:
    # the same picture); others in their own unit, so the axes' data are the packing's
    size = float(np.max(np.abs(net.xy) + net.radius[:, None]))
    unit = int(exponent(size)) if size < SMALLEST_DRAWN else 0
    xy, radius = np.ldexp(net.xy, -unit), np.ldexp(net.radius, -unit)
    box = _box(xy, radius)
    width = box[1] - box[0]
    height = box[3] - box[2]
    fig_w = 3.4
    # wrapped to the figure's width: a long title ran off both edges
    wrapped = "\n".join(textwrap.fill(part, TITLE_CHARS) for part in title.split("\n"))
    # the axes take the width; each title line about 0.14 in (7 pt), the legend below 0.6 in
    fig_h = min(max(fig_w * height / max(width, 1e-9) + 0.14 * (wrapped.count("\n") + 1) + 0.6,
                    1.6), 9.0)  # fmt: skip
    with mpl.rc_context(STYLE):
        fig = Figure(figsize=(fig_w, fig_h), layout="constrained")
        ax = fig.add_subplot()
        disks = PatchCollection(
            [Circle((float(cx), float(cy)), float(r)) for (cx, cy), r in zip(xy, radius,
                                                                            strict=True)],
            facecolor="0.93", edgecolor="0.25", linewidth=0.3, zorder=1,
        )  # fmt: skip
        ax.add_collection(disks)
        for (a, b), bd in zip(_boundary_segments(net, xy, radius, unit), net.boundaries,
                              strict=True):  # fmt: skip
            ax.plot([a[0], b[0]], [a[1], b[1]], color="0.1", lw=1.0, zorder=3,
                    ls="--" if bd.load is not None else "-", solid_capstyle="butt")  # fmt: skip
        largest = float(np.max(n_forces, initial=0.0))
        if largest > 0:
            n = net.normals()
            i, j = net.pair[:, 0], net.pair[:, 1]
            start = xy[i]
            end = np.where((j >= 0)[:, None], xy[np.maximum(j, 0)], start + radius[i, None] * n)
            show = n_forces > 0
            segs = np.stack([start[show], end[show]], axis=1)
            lines = LineCollection(list(segs), linewidths=WIDTH_MAX * n_forces[show] / largest,
                                   colors=FORCE_COLOUR, capstyle="round", zorder=2)  # fmt: skip
            ax.add_collection(lines)
            ref = _nice(largest)
            refs = [ref, ref / 2, ref / 5] if ref / 5 > 0.02 * largest else [ref, ref / 2]
            handles = [Line2D([], [], color=FORCE_COLOUR, lw=WIDTH_MAX * v / largest,
                              label=f"N = {v:g} g") for v in refs]  # fmt: skip
            # a figure legend "outside": the constrained layout makes room for it (an axes
            # legend anchored beyond the axes was cut at the figure's edge)
            fig.legend(handles=handles, loc="outside lower center", ncols=len(handles),
                       fontsize=6, title="normal force", title_fontsize=6,
                       handlelength=2.2)  # fmt: skip
        pad = 0.03 * max(width, height)
        ax.set_xlim(box[0] - pad, box[1] + pad)
        ax.set_ylim(box[2] - pad, box[3] + pad)
        ax.set_aspect("equal")
        ax.set_axis_off()
        fig.suptitle(wrapped, fontsize=7)  # the constrained layout keeps room for it
        return fig


def save_network_drawing(
    net: Network, x: Array, title: str, path: str | os.PathLike[str], option: str = "--out"
) -> None:
    """Draw and save atomically; the format comes from the suffix (png, pdf or svg)."""
    fmt = figure_format(path, option)
    fig = draw_network(net, x, title)
    # in the style: svg.hashsalt, read as the file is written, fixes the SVG's ids
    with atomic_path(path, suffix=f".{fmt}", option=option) as tmp, mpl.rc_context(STYLE):
        fig.savefig(tmp, format=fmt, dpi=DPI, metadata=METADATA[fmt])
