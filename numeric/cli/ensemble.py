"""``mumodel ensemble``: statistics per depth over random packings (defaults: Fig. 2)."""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from mumodel.numeric.cli.common import (
    FORMATS,
    add_apparent_argument,
    add_options,
    emit_columns,
    finite_float,
    float_list,
    positive_float,
    positive_int,
    seed_int,
)
from mumodel.numeric.limits import RANGES
from mumodel.numeric.paper import FIG2
from mumodel.numeric.pool import MAX_WORKERS
from mumodel.numeric.progress import progress_bar

__all__ = ["register"]

_DEFAULT_LEVELS = "0.05,0.25,0.5,0.75,0.95"


def register(sub: Any) -> None:
    p = sub.add_parser(
        "ensemble",
        help="mean, std and quantiles of P per depth over random packings (Fig. 2 defaults)",
        description="Draws mu_{i,i+1} and sigma_i independently and uniformly per contact in "
        f"the given ranges (defaults: the paper's Fig. 2, {FIG2.configs} configurations of "
        f"{FIG2.grains} grains of {FIG2.mass:g} g at alpha = {FIG2.alpha_deg:g} deg, seed "
        f"{FIG2.seed}) and reports, per contact i "
        "(grain 0 on top), the mean, standard deviation (ddof = 0), min, max and quantiles of "
        "the apparent mass P_{i,i+1} in g. Configurations are streamed in chunks by this "
        "process and a pool of --workers - 1 more (one chunk runs here alone): memory "
        "does not grow with the number of configurations, and no result depends on the "
        "chunk size or the number of workers. Quantiles are exact while the "
        "K*N values fit 64 MiB, else from a fixed-bin histogram per depth (its bin width, the "
        "resolution, is reported). Caps: as stated per option, bins x grains <= 4194304 "
        "counters (fewer bins are used beyond), mass and overweight such that no "
        "apparent mass can exceed 1e300 g (the error states the bound). Progress goes to "
        "stderr when it is a terminal; --quiet silences it.",
    )
    add_options(p, "ensemble", {"configs": FIG2.configs, "grains": FIG2.grains})
    for name, coefficient, (lo, hi), rule in (
        ("mu", "mu_{i,i+1}", FIG2.mu_range, "0 <= LO <= HI < tan(alpha)"),
        ("sigma", "sigma_i", FIG2.sigma_range, "0 <= LO <= HI < eta(mu LO)"),
    ):
        p.add_argument(
            f"--{name}-range",
            nargs=2,
            type=finite_float(f"{name}-range"),
            metavar=("LO", "HI"),
            default=[lo, hi],
            help=f"uniform range of {coefficient}, {rule} (default {lo:g} {hi:g})",
        )
    add_options(p, "ensemble", {"alpha": FIG2.alpha_deg, "mass": FIG2.mass})
    p.add_argument(
        "--overweight",
        type=positive_float("overweight", zero=True),
        default=0.0,
        help="P0 on the top contact, g, >= 0 (default 0; bounded so that no apparent mass "
        "exceeds 1e300 g); the top contact has the drawn friction of contact 0",
    )
    p.add_argument(
        "--seed",
        type=seed_int("seed"),
        default=FIG2.seed,
        help=f"root seed, 0 to 2**128 - 1 (default {FIG2.seed}, the Fig. 2 seed of the defaults)",
    )
    q = p.add_mutually_exclusive_group()
    q.add_argument(
        "--quantiles",
        type=float_list("--quantiles", interval=RANGES["ensemble"]["quantiles"]),
        default=None,
        help=f"levels in {RANGES['ensemble']['quantiles']} (default {_DEFAULT_LEVELS})",
    )
    q.add_argument(
        "--no-quantiles", action="store_true", help="skip the quantiles (mean, std, min, max)"
    )
    p.add_argument("--quantile-method", choices=("auto", "exact", "histogram"), default="auto")
    add_options(p, "ensemble", {"bins": 2048, "chunk": None}, {
        "bins": "fewer when bins x grains would exceed 4194304; the bins used are reported",
        "chunk": "rounded to whole summation units; results do not depend on it",
    })  # fmt: skip
    p.add_argument(
        "--workers",
        type=positive_int("workers", MAX_WORKERS),
        default=None,
        help=f"worker processes, 1 .. {MAX_WORKERS} (default: the usable cores; results do "
        "not depend on it)",
    )
    add_apparent_argument(p)
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--progress",
        choices=("auto", "always", "never"),
        default="auto",
        help="progress bar on stderr: auto = when stderr is a terminal and the run takes > 2 s",
    )
    g.add_argument("--quiet", action="store_true", help="no progress bar (as --progress never)")
    p.add_argument("--format", default="table", choices=FORMATS)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.ensemble import DEFAULT_QUANTILES, EnsembleSpec, run_ensemble
    from mumodel.numeric.ensemble.spec import NAMES
    from mumodel.numeric.pool import default_workers, process_pool

    levels: tuple[float, ...] = (
        () if args.no_quantiles else tuple(args.quantiles or DEFAULT_QUANTILES)
    )
    spec = EnsembleSpec(
        configs=args.configs,
        grains=args.grains,
        mu_range=tuple(args.mu_range),
        sigma_range=tuple(args.sigma_range),
        alpha=math.radians(args.alpha),
        mass=args.mass,
        seed=args.seed,
        overweight=args.overweight,
        names={k: "--" + k.replace("_", "-") for k in NAMES},  # the options, in the messages
    )
    mode = "never" if args.quiet else args.progress
    workers = default_workers() if args.workers is None else args.workers
    with (
        process_pool(workers - 1) as executor,  # this process sweeps too
        progress_bar(
            spec.configs,
            "mumodel ensemble",
            quiet=mode == "never",
            always=mode == "always",
            delay=2.0 if mode == "auto" else 0.0,  # auto: only a run that takes > 2 s
            unit=" configurations",
            leave=True,
            dynamic_ncols=True,
        ) as bar,
    ):
        st = run_ensemble(
            spec,
            chunk=args.chunk,
            executor=executor,
            progress=lambda done, total: bar.update(done - bar.n),
            quantiles=levels,
            convention=args.apparent,
            quantile_method=args.quantile_method,
            bins=args.bins,
        )
    names = ["i", "filled_mass", "mean", "std", "min", "max", *(f"q{q:g}" for q in st.levels)]
    columns = [np.arange(st.grains), st.filled_mass, st.mean, st.std, st.minimum, st.maximum]
    columns += list(st.quantiles)
    payload = st.to_dict()
    payload["parameters"]["alpha_deg"] = args.alpha
    res = (
        "exact"
        if st.quantile_method == "exact"
        else f"histogram of {st.quantile_bins} bins, resolution <= "
        f"{float(st.quantile_resolution.max()):.3g} g"
        if st.quantile_method == "histogram"
        else "none"
    )
    header = (
        f"# {st.configs} random packings of {st.grains} grains; mu in "
        f"[{spec.mu_range[0]:g}, {spec.mu_range[1]:g}], sigma in [{spec.sigma_range[0]:g}, "
        f"{spec.sigma_range[1]:g}], alpha = {args.alpha:g} deg, m = {spec.mass:g} g, seed "
        f"{spec.seed}; apparent mass ({args.apparent}) in g; std with ddof 0; quantiles: {res}"
    )
    emit_columns(args.format, names, columns, payload, header)  # finite numbers only
    return 0
