"""``mumodel fit``: fit the mu-model to a measured apparent-mass curve."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from mumodel.numeric.cli.common import add_apparent_argument, finite_float, nonneg_float
from mumodel.numeric.formats import FIGURE_FORMATS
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
        "is reported beside it. Settings as in `mumodel solve`.",
    )
    p.add_argument("data", metavar="DATA.csv", help="measured curve (CSV with a header)")
    p.add_argument("--model", required=True, choices=("homogeneous", "profile"))
    p.add_argument("--mass", type=finite_float("mass"), default=FIG4.mass, help="grain mass in g")
    p.add_argument(
        "--alpha", type=finite_float("alpha"), default=FIG4.alpha_deg, help="contact angle, degrees"
    )
    p.add_argument(
        "--overweight", type=finite_float("overweight"), default=0.0, help="P0 in g (normal force)"
    )
    p.add_argument("--top-mu", type=nonneg_float("top-mu"), default=None, help="default: bulk mu")
    p.add_argument(
        "--top-alpha", type=finite_float("top-alpha"), default=None, help="default: --alpha"
    )
    add_apparent_argument(p)
    p.add_argument(
        "--sigma",
        type=nonneg_float("sigma"),
        default=None,
        help="fix the wall friction (homogeneous: instead of fitting it; profile: required "
        "unless --fit-sigma)",
    )
    p.add_argument("--fit-sigma", action="store_true", help="profile: fit sigma as well")
    p.add_argument("--format", default="table", choices=("table", "json"))
    p.add_argument("--plot", type=_plot_path, default=None, metavar="PATH", help="PNG/PDF/SVG")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.cli.common import render_table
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
    res = fit_curve(data, args.model, setup)
    if args.format == "json":
        text = json.dumps(payload(res), indent=2, allow_nan=False)
    else:
        text = text_report(res, lambda cols, rows: render_table(cols, rows, digits=6))
    if args.plot is not None:
        from mumodel.numeric.figures.fitplot import save_fit_plot

        save_fit_plot(res, args.plot)
    sys.stdout.write(text + "\n")
    return 0
