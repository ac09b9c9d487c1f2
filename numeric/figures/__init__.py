"""Figures 2 to 7 of the paper from the model, each with its data, ``figkj`` (k_J against
mu beside the classical lateral-pressure ratios), ``envelope`` (the full static problem) and
``fne`` (the force network ensemble beside the mu-model ensemble) and ``janssen2d`` (the
floor load of poured 2D packings with Janssen fits) with its small instance
``janssen2d-small``; the last five are not figures of the paper.  :data:`REPRODUCED` are the
figures ``mumodel reproduce`` and ``mumodel figures`` draw by default; ``janssen2d`` pours and
samples packings for about a minute and is drawn when asked for.

For every figure ``figN`` :func:`make_figures` writes ``figN.png`` / ``figN.pdf`` (the formats
asked for), ``figN.csv`` (the data), ``figN.json`` (parameters with their sources, options,
the caption and the comparisons with the paper) and ``figN.caption.txt``.  All files of a run
are staged and moved into the output folder only when every figure succeeded.  Given an
executor (``mumodel figures --workers``), its workers compute and draw the figures, one task
each, and this process writes them: the files are the same bytes either way.

Importing this package imports matplotlib (the figures are drawn by :mod:`.render`).

Examples
--------
>>> import pathlib, tempfile
>>> out = pathlib.Path(tempfile.mkdtemp())
>>> names = [p.name for p in make_figures(out, formats=(), only=["fig5"])]
>>> names
['fig5.csv', 'fig5.json', 'fig5.caption.txt']

Two worker processes, one figure each, write the same files:

>>> from mumodel.numeric.pool import process_pool
>>> with process_pool(2) as pool:
...     both = make_figures(out / "both", formats=(), only=["fig4", "fig5"], executor=pool)
>>> (out / "both" / "fig5.csv").read_bytes() == (out / "fig5.csv").read_bytes()
True
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from mumodel.numeric.errors import ParameterError, given, listed
from mumodel.numeric.figures import classical, data
from mumodel.numeric.figures.data import FigureData, FigureOptions
from mumodel.numeric.figures.render import images
from mumodel.numeric.formats import FIGURE_FORMATS
from mumodel.numeric.io import (
    check_folder,
    staged_files,
    write_bytes,
    write_csv,
    write_json,
    write_text,
)
from mumodel.numeric.pool import check_executor, result, run
from mumodel.numeric.progress import progress_bar

if TYPE_CHECKING:
    from concurrent.futures import Executor

__all__ = [
    "FIGURES",
    "FORMATS",
    "PAPER_FIGURES",
    "REPRODUCED",
    "FigureData",
    "FigureOptions",
    "draw_figure",
    "figure_data",
    "figure_tasks",
    "make_figures",
    "write_figures",
]

FIGURES = (
    "fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "figkj", "envelope", "fne",
    "janssen2d-small", "janssen2d",
)  # fmt: skip
REPRODUCED = tuple(n for n in FIGURES if n != "janssen2d")
"""The figures drawn when none are named: all but ``janssen2d``, whose pours, envelopes and
ensemble runs (about a minute) would take ``reproduce`` far beyond its time;
``janssen2d-small`` is its small instance (:data:`~.janssen2d_data.SMALL`)."""
PAPER_FIGURES = tuple(n for n in REPRODUCED if not n.startswith("janssen2d"))
"""The figures that show something of the paper (the poured packings' figures do not)."""
FORMATS = FIGURE_FORMATS
SLOW = ("envelope", "fne", "janssen2d-small", "janssen2d")
"""The figures that solve programmes, sample or pour (seconds each; the others take a
fraction of a second): an executor is given them first, so that they do not finish last."""


def figure_data(name: str, options: FigureOptions | None = None) -> FigureData:
    """The data of figure ``name`` (one of :data:`FIGURES`)."""
    if name not in FIGURES:
        raise ParameterError(f"figure must be one of {', '.join(FIGURES)} (got {name!r})")
    opts = FigureOptions() if options is None else options
    if not isinstance(opts, FigureOptions):
        raise ParameterError(f"options must be a FigureOptions (got {given(opts)})")
    return _builder(name)(opts)


def _builder(name: str) -> Callable[[FigureOptions], FigureData]:
    """The function that computes the data of figure ``name``.

    The figures beyond the paper's are imported here, when drawn: their envelopes, samplers,
    pours and fits bring SciPy's optimisers and linear algebra, about 0.7 s of start-up that
    drawing the paper's figures does not need.
    """
    if name == "envelope":
        from mumodel.numeric.figures.envelope_data import envelope_figure

        return envelope_figure
    if name == "fne":
        from mumodel.numeric.figures.fne_data import fne_figure

        return fne_figure
    if name == "janssen2d":
        from mumodel.numeric.figures.janssen2d_data import janssen2d_figure

        return janssen2d_figure
    if name == "janssen2d-small":
        from mumodel.numeric.figures.janssen2d_data import janssen2d_small_figure

        return janssen2d_small_figure
    if name == "figkj":
        return classical.figkj
    builder: Callable[[FigureOptions], FigureData] = getattr(data, name)
    return builder


Drawn = tuple[FigureData, dict[str, bytes]]
"""A figure's data and its image in each format asked for (format -> the file's bytes)."""


def draw_figure(name: str, options: FigureOptions, formats: tuple[str, ...]) -> Drawn:
    """Compute figure ``name`` and draw it in ``formats`` (one task of :func:`figure_tasks`)."""
    data = figure_data(name, options)
    return data, images(data, formats) if formats else {}


def figure_tasks(
    executor: Executor | None, names: Sequence[str], options: FigureOptions, formats: Sequence[str]
) -> list[Callable[[], Drawn]]:
    """One call per figure that returns it drawn (:func:`draw_figure`).

    With an executor every figure is submitted now and a call waits for its result (an error
    is what the error policy of :mod:`mumodel.numeric.pool` makes of it); without one a call
    computes its figure when it is made.
    """
    check_executor(executor)
    if not isinstance(options, FigureOptions):
        raise ParameterError(f"options must be a FigureOptions (got {given(options)})")
    names, formats = listed("names", names, "names"), listed("formats", formats, "names")
    for n in names:
        if n not in FIGURES:
            raise ParameterError(f"figure must be one of {', '.join(FIGURES)} (got {n!r})")
    for f in formats:
        if f not in FORMATS:
            raise ParameterError(f"format must be one of {', '.join(FORMATS)} (got {f!r})")
    fmts = tuple(formats)
    if executor is None:
        return [functools.partial(draw_figure, n, options, fmts) for n in names]
    first = sorted(names, key=lambda n: n not in SLOW)  # stable: the slow ones first
    futures = {n: run(executor, n, draw_figure, n, options, fmts) for n in first}
    return [functools.partial(result, futures[n], n) for n in names]


def write_figures(
    out_dir: str | os.PathLike[str],
    names: Sequence[str],
    tasks: Sequence[Callable[[], Drawn]],
    quiet: bool = True,
    option: str = "--out",
) -> list[Path]:
    """Write the figures ``names`` that ``tasks`` return (:func:`figure_tasks`) to ``out_dir``;
    returns the written paths (complete or none).  Errors name the folder ``option``."""
    written: list[Path] = []
    with staged_files(out_dir, option) as stage, progress_bar(len(names), "figures", quiet) as bar:
        for n, task in zip(names, tasks, strict=True):
            bar.set_description(n)
            d, drawn = task()
            for fmt, blob in drawn.items():
                write_bytes(stage.path(f"{n}.{fmt}"), blob)
            write_csv(stage.path(f"{n}.csv"), d.columns, d.rows)
            write_json(stage.path(f"{n}.json"), d.payload())
            write_text(stage.path(f"{n}.caption.txt"), d.caption + "\n")
            bar.update()
        written = [stage.final / name for name in stage.names]
    return written


def make_figures(
    out_dir: str | os.PathLike[str],
    formats: Sequence[str] = ("png", "pdf"),
    options: FigureOptions | None = None,
    only: Sequence[str] | None = None,
    quiet: bool = True,
    executor: Executor | None = None,
    *,
    option: str = "out_dir",
) -> list[Path]:
    """Write the figures ``only`` (default :data:`REPRODUCED`) to ``out_dir``; returns the
    written paths (complete or none).

    ``quiet=False`` shows a progress bar on standard error when it is a terminal; with an
    ``executor`` its workers compute and draw the figures.  Errors name the folder
    ``option`` (the command line passes its flag).
    """
    opts = FigureOptions() if options is None else options
    names = list(REPRODUCED) if only is None else listed("only", only, "figure names")
    check_folder(out_dir, option)  # before the workers start on the figures
    tasks = figure_tasks(executor, names, opts, formats)
    return write_figures(out_dir, names, tasks, quiet, option)
