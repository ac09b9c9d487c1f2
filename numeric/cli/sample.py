"""``mumodel sample``: the force network ensemble of the column, with its diagnostics."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from mumodel.numeric.cli.common import (
    FORMATS,
    emit,
    finite_float,
    nonneg_float,
    positive_float,
    positive_int,
    seed_int,
)
from mumodel.numeric.paper import ENVELOPE, FIG4
from mumodel.numeric.pool import MAX_WORKERS
from mumodel.numeric.sampling.measure import DEFAULT_GRAINS, DEFAULT_SEED, ENSEMBLE_CONFIGS, MEASURE

__all__ = ["MAX_CHAINS", "MAX_GRAINS", "register"]

MAX_GRAINS = 200
"""Longest column sampled (the dense null space and the chains' steps grow as N^2 and N)."""
MAX_CHAINS = 64
MAX_SAMPLES = 1_000_000
"""Recorded draws per chain (memory: chains x draws x unknowns doubles)."""
MAX_STEPS = 10**9
DEFAULT_MAX_STEPS = 5_000_000


def _chains(text: str) -> int:
    try:
        return int(positive_int("chains", MAX_CHAINS, minimum=2)(text))
    except argparse.ArgumentTypeError as exc:
        raise argparse.ArgumentTypeError(f"{exc} (R-hat compares at least 2 chains)") from None


def register(sub: Any) -> None:
    p = sub.add_parser(
        "sample",
        help="the force network ensemble: every admissible force configuration equally likely",
        description="Samples the force network ensemble of the column: the measure is "
        f"{MEASURE}. Hit-and-run chains in the null space of the balances (rounded during a "
        "warm-up, started at interior points spread over the polytope found with HiGHS), "
        "several independent chains; each chain depends only on --seed and its number, so "
        "the draws are the same for any --workers. Reports per contact the mean, std and "
        "5/50/95 % quantiles of P (each with its Monte Carlo standard error), the "
        "rank-normalised split R-hat, bulk and tail ESS (arviz-stats) and the envelope's "
        "min and max; the distribution of f = P/<P> over depth bands with its tail against "
        "exp(-f) and the Gaussian; the correlation of neighbouring contacts. A run with "
        "R-hat > 1.01 or ESS < 400 for any contact says so on stderr and exits 1. An "
        "unbounded polytope (full Coulomb cones admit self-stress) needs --force-cap. "
        "Forces in g.",
    )
    p.add_argument(
        "--grains",
        type=positive_int("grains", MAX_GRAINS),
        default=DEFAULT_GRAINS,
        help=f"grains N, 1 .. {MAX_GRAINS} (default {DEFAULT_GRAINS})",
    )
    p.add_argument("--mass", type=positive_float("mass"), default=FIG4.mass, help="grain mass, g")
    p.add_argument("--alpha", type=finite_float("alpha"), default=FIG4.alpha_deg, help="degrees")
    p.add_argument("--mu-max", type=nonneg_float("mu-max"), default=ENVELOPE.mu_max)
    p.add_argument("--sigma-max", type=nonneg_float("sigma-max"), default=ENVELOPE.sigma_max)
    p.add_argument(
        "--overweight", type=nonneg_float("overweight"), default=FIG4.overweight, help="P0 in g"
    )
    p.add_argument(
        "--top-mu-max", type=nonneg_float("top-mu-max"), default=None, help="default: --mu-max"
    )
    p.add_argument("--cones", choices=("paper", "coulomb"), default="paper")
    p.add_argument("--torque", action="store_true", help="impose the moment balance")
    p.add_argument(
        "--rolling", type=nonneg_float("rolling"), default=None, help="rolling resistance R >= 0"
    )
    p.add_argument(
        "--force-cap",
        type=positive_float("force-cap"),
        default=None,
        metavar="X",
        help="every force coordinate at most X g in magnitude (needed when the polytope is "
        "unbounded; the run is repeated with 2X and the change of the means reported)",
    )
    p.add_argument(
        "--chains",
        type=_chains,
        default=4,
        help=f"independent chains, 2 .. {MAX_CHAINS} (default 4)",
    )
    q = p.add_mutually_exclusive_group()
    q.add_argument(
        "--samples",
        type=positive_int("samples", MAX_SAMPLES, minimum=4),
        default=None,
        metavar="K",
        help=f"recorded draws per chain, 4 .. {MAX_SAMPLES}",
    )
    q.add_argument(
        "--ess",
        type=positive_int("ess", MAX_SAMPLES),
        default=None,
        metavar="E",
        help="run until every contact's P has bulk and tail ESS >= E and R-hat <= 1.01 "
        "(default mode, E = 400), within --max-steps",
    )
    p.add_argument(
        "--max-steps",
        type=positive_int("max-steps", MAX_STEPS),
        default=DEFAULT_MAX_STEPS,
        help=f"steps per chain after the warm-up, at most (default {DEFAULT_MAX_STEPS})",
    )
    p.add_argument(
        "--seed", type=seed_int("seed"), default=DEFAULT_SEED, help=f"default {DEFAULT_SEED}"
    )
    p.add_argument(
        "--workers",
        type=positive_int("workers", MAX_WORKERS),
        default=1,
        help=f"worker processes, 1 .. {MAX_WORKERS} (default 1: one process steps all its "
        "chains together, which is faster than a process pool for short columns)",
    )
    p.add_argument(
        "--compare-ensemble",
        action="store_true",
        help=f"add the mu-model ensemble ({ENSEMBLE_CONFIGS} packings, mu_i ~ U[0, mu_max], "
        "sigma_i ~ U[0, sigma_max]) side by side",
    )
    p.add_argument(
        "--save-samples", default=None, metavar="FILE.npz", help="every recorded draw (NumPy .npz)"
    )
    p.add_argument("--format", default="table", choices=FORMATS)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.cli.envelope import problem_from_args
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.sampling.fne import RunSpec, force_polytope, sample
    from mumodel.numeric.sampling.output import sample_payload, save_samples, table_rows

    if args.save_samples is not None and not str(args.save_samples).endswith(".npz"):
        raise ParameterError(f"save-samples must name a .npz file (got {args.save_samples!r})")
    prob = problem_from_args(args)
    spec = RunSpec(
        chains=args.chains,
        samples=args.samples,
        ess=400 if args.ess is None else args.ess,
        max_steps=args.max_steps,
        seed=args.seed,
        workers=args.workers,
    )
    fp = force_polytope(prob, args.force_cap)
    result = sample(fp, spec)
    doubled = None
    if args.force_cap is not None:
        doubled = sample(force_polytope(prob, 2 * args.force_cap), spec)
    payload = sample_payload(result, doubled, args.compare_ensemble, ENSEMBLE_CONFIGS)
    if args.save_samples is not None:
        save_samples(args.save_samples, result, payload)
    columns, rows, header = table_rows(result, payload)
    emit(args.format, columns, rows, payload, header)
    if args.format == "table":
        from mumodel.numeric.sampling.output import table_footer

        sys.stdout.write(table_footer(payload))
    verdict = payload["convergence"]
    if not verdict["converged"]:
        sys.stdout.flush()
        sys.stderr.write(f"mumodel: not converged: {verdict['message']}\n")
        return 1
    return 0
