"""``mumodel fit``: fit the mu-model to a measured apparent-mass curve."""

from __future__ import annotations

import argparse
from typing import Any

from mumodel.numeric.cli.common import FLAGS, add_apparent_argument, add_options, write_out
from mumodel.numeric.formats import FIGURE_FORMATS
from mumodel.numeric.limits import (
    DATA_MASS_MIN,
    DATA_MAX_BYTES,
    DATA_MAX_ROWS,
    FIT_GRAINS_MAX,
    FIT_PLOT_POINTS,
    RANGES,
)
from mumodel.numeric.paper import FIG4

__all__ = ["register"]


def _plot_path(text: str) -> str:
    suffix = text.rsplit(".", 1)[-1].lower() if "." in text else ""
    if suffix not in FIGURE_FORMATS:
        raise argparse.ArgumentTypeError(
            f"plot must be a file name ending in .png, .pdf or .svg (got {text!r})"
        )
    return text


def register(sub: Any) -> None:
    p = sub.add_parser(
        "fit",
        help="fit the mu-model (homogeneous or mu profile) to measured apparent masses",
        description="DATA.csv has a header with the columns filled_mass and apparent_mass (g) "
        "and optionally uncertainty (g, one standard deviation per row). Least squares "
        "(scipy.optimize.least_squares) inside the admissible domain, Jacobian from the "
        "derived sensitivity recursion; covariance absolute with an uncertainty column, else "
        "scaled by the reduced chi2. The classical Janssen fit p = p_inf (1 - exp(-z/lambda)) "
        "is reported beside it. Settings as in `mumodel solve`. Ranges of the data: "
        + "; ".join(
            f"{c} 0 or in [{DATA_MASS_MIN:g}, {i.hi:g}] {i.unit}" if i.lo == 0 else f"{c} in {i}"
            for c, i in RANGES["data"].items()
        )
        + f"; at most {DATA_MAX_ROWS} rows and {DATA_MAX_BYTES // 2**20} MiB (counted in bytes "
        "read, pipes too). Time and memory are linear in the rows (peak about 0.4 GiB at the "
        f"row cap, 0.47 GiB with --plot, which draws at most {FIT_PLOT_POINTS} evenly spaced "
        "points and says so).",
    )
    p.add_argument("data", metavar="DATA.csv", help="measured curve (CSV with a header)")
    p.add_argument("--model", required=True, choices=("homogeneous", "profile"))
    add_options(p, "fit", {
        "mass": FIG4.mass,
        "alpha": FIG4.alpha_deg,
        "overweight": 0.0,
        "top-mu": None,
        "top-alpha": None,
    }, {"mass": f"the largest filled mass may need at most {FIT_GRAINS_MAX} grains"})  # fmt: skip
    add_apparent_argument(p)
    add_options(p, "fit", {"sigma": None}, {
        "sigma": "held fixed when given (homogeneous: instead of fitting it; profile: "
        "required unless --fit-sigma)"
    })  # fmt: skip
    p.add_argument("--fit-sigma", action="store_true", help="profile: fit sigma as well")
    p.add_argument("--format", default="table", choices=("table", "json"))
    p.add_argument("--plot", type=_plot_path, default=None, metavar="PATH", help="PNG/PDF/SVG")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.cli.common import emit_columns, render_table, require_finite
    from mumodel.numeric.fit import FitSetup, fit_curve, read_curve
    from mumodel.numeric.fit.report import payload, text_report

    setup = FitSetup(
        mass=args.mass,
        alpha_deg=args.alpha,
        overweight=args.overweight,
        top_mu=args.top_mu,
        top_alpha_deg=args.top_alpha,
        apparent=args.apparent,
        sigma=args.sigma,
        fit_sigma=args.fit_sigma,
    )
    data = read_curve(args.data)
    res = fit_curve(data, args.model, setup, names=FLAGS)
    doc = payload(res)
    require_finite(doc, "the JSON field")  # before the plot: all or nothing
    if args.plot is not None:
        from mumodel.numeric.figures.fitplot import save_fit_plot

        save_fit_plot(res, args.plot)
    if args.format == "json":
        emit_columns("json", [], [], doc)
        return 0
    before, names, columns, after = text_report(
        res, lambda cols, rows: render_table(cols, rows, digits=6)
    )
    write_out(before)
    emit_columns("table", names, columns, {}, digits=6)  # streamed, one row per point
    write_out(after)
    return 0
