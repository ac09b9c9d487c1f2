"""``mumodel ensemble``: statistics per depth over random packings (defaults: Fig. 2)."""

from __future__ import annotations

import argparse
import math
import sys
import time
from typing import Any, TextIO

from mumodel.numeric.cli.common import (
    FORMATS,
    add_apparent_argument,
    emit,
    finite_float,
    float_list,
    nonneg_float,
    positive_int,
    seed_int,
)
from mumodel.numeric.paper import FIG2

__all__ = ["Progress", "register"]

_DEFAULT_LEVELS = "0.05,0.25,0.5,0.75,0.95"


def register(sub: Any) -> None:
    p = sub.add_parser(
        "ensemble",
        help="mean, std and quantiles of P per depth over random packings (Fig. 2 defaults)",
        description="Draws mu_{i,i+1} and sigma_i independently and uniformly per contact in "
        "the given ranges (defaults: the paper's Fig. 2, 100 configurations of 50 grains of "
        "10 g at alpha = 45 deg) and reports, per contact i (grain 0 on top), the mean, "
        "standard deviation (ddof = 0), min, max and quantiles of the apparent mass P_{i,i+1} "
        "in g. Configurations are streamed in chunks: memory does not grow with K*N. "
        "Quantiles are exact while the K*N values fit 64 MiB, else from a fixed-bin histogram "
        "per depth (its bin width, the resolution, is reported).",
    )
    p.add_argument("--configs", type=positive_int("configs", 10**9), default=FIG2.configs)
    p.add_argument("--grains", type=positive_int("grains", 10**7), default=FIG2.grains)
    p.add_argument(
        "--mu-range",
        nargs=2,
        type=finite_float("mu-range"),
        metavar=("LO", "HI"),
        default=list(FIG2.mu_range),
        help="uniform range of mu_{i,i+1} (default 0.63 0.73)",
    )
    p.add_argument(
        "--sigma-range",
        nargs=2,
        type=finite_float("sigma-range"),
        metavar=("LO", "HI"),
        default=list(FIG2.sigma_range),
        help="uniform range of sigma_i (default 0.25 0.27)",
    )
    p.add_argument(
        "--alpha", type=finite_float("alpha"), default=FIG2.alpha_deg, help="contact angle, deg"
    )
    p.add_argument("--mass", type=finite_float("mass"), default=FIG2.mass, help="grain mass, g")
    p.add_argument("--overweight", type=nonneg_float("overweight"), default=0.0, help="P0, g")
    p.add_argument("--seed", type=seed_int("seed"), default=0, help="root seed (integer >= 0)")
    p.add_argument(
        "--quantiles",
        type=float_list("quantiles"),
        default=None,
        help=f"levels in [0, 1] (default {_DEFAULT_LEVELS})",
    )
    p.add_argument(
        "--no-quantiles", action="store_true", help="skip the quantiles (mean, std, min, max)"
    )
    p.add_argument("--quantile-method", choices=("auto", "exact", "histogram"), default="auto")
    p.add_argument("--bins", type=positive_int("bins", 10**6, minimum=2), default=2048)
    p.add_argument(
        "--chunk", type=positive_int("chunk", 10**9), default=None, help="configs per chunk"
    )
    add_apparent_argument(p)
    p.add_argument(
        "--progress",
        choices=("auto", "always", "never"),
        default="auto",
        help="progress on stderr: auto = when stderr is a terminal and the run takes > 2 s",
    )
    p.add_argument("--format", default="table", choices=FORMATS)
    p.set_defaults(handler=run)


class Progress:
    """Progress on ``stream`` (stderr), never on stdout; silent for runs under ``delay`` s."""

    def __init__(self, mode: str, stream: TextIO | None = None, delay: float = 2.0) -> None:
        self.stream = stream if stream is not None else sys.stderr
        tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = mode == "always" or (mode == "auto" and tty)
        self.tty = tty
        self.delay = 0.0 if mode == "always" else delay
        self.t0 = time.monotonic()
        self.shown = False

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.t0
        if elapsed < self.delay:
            return
        eta = elapsed / done * (total - done) if done else float("nan")
        msg = f"mumodel ensemble: {done}/{total} configurations, {elapsed:.1f} s, ~{eta:.0f} s left"
        if self.tty:
            self.stream.write("\r" + msg + ("\n" if done >= total else ""))
        else:
            self.stream.write(msg + "\n")
        self.stream.flush()
        self.shown = True


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.ensemble import DEFAULT_QUANTILES, ensemble_stats

    levels: tuple[float, ...] = (
        () if args.no_quantiles else tuple(args.quantiles or DEFAULT_QUANTILES)
    )
    progress = Progress(args.progress)
    st = ensemble_stats(
        args.configs,
        args.grains,
        tuple(args.mu_range),
        tuple(args.sigma_range),
        math.radians(args.alpha) if 0 < args.alpha < 90 else _bad_alpha(args.alpha),
        args.mass,
        args.seed,
        chunk=args.chunk,
        progress=progress,
        quantiles=levels,
        overweight=args.overweight,
        convention=args.apparent,
        quantile_method=args.quantile_method,
        bins=args.bins,
    )
    qcols = [f"q{q:g}" for q in st.levels]
    columns = ["i", "filled_mass", "mean", "std", "min", "max", *qcols]
    rows = [
        [
            i,
            float(st.filled_mass[i]),
            float(st.mean[i]),
            float(st.std[i]),
            float(st.minimum[i]),
            float(st.maximum[i]),
            *(float(st.quantiles[j, i]) for j in range(len(st.levels))),
        ]
        for i in range(st.grains)
    ]
    payload = st.to_dict()
    payload["parameters"]["alpha_deg"] = args.alpha
    res = (
        "exact"
        if st.quantile_method == "exact"
        else f"histogram, resolution <= {float(st.quantile_resolution.max()):.3g} g"
        if st.quantile_method == "histogram"
        else "none"
    )
    header = (
        f"# {st.configs} random packings of {st.grains} grains; mu in "
        f"[{args.mu_range[0]:g}, {args.mu_range[1]:g}], sigma in [{args.sigma_range[0]:g}, "
        f"{args.sigma_range[1]:g}], alpha = {args.alpha:g} deg, m = {args.mass:g} g, seed "
        f"{args.seed}; apparent mass ({args.apparent}) in g; std with ddof 0; quantiles: {res}"
    )
    emit(args.format, columns, rows, payload, header)
    return 0


def _bad_alpha(alpha: float) -> float:
    from mumodel.numeric.errors import ParameterError

    raise ParameterError(f"alpha must lie in (0, 90) degrees (got {alpha:g})")
