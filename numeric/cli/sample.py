"""``mumodel sample``: the force network ensemble of the column, with its diagnostics."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import Any

from mumodel.numeric.cli.common import (
    FLAGS,
    FORMATS,
    OPTIONS,
    add_options,
    add_quiet_argument,
    emit,
    ranged,
    seed_int,
    write_out,
)
from mumodel.numeric.cli.envelope import add_column_arguments, problem_from_args
from mumodel.numeric.limits import CAP_FACTOR, RANGES
from mumodel.numeric.sampling.diagnostics import ESS_MIN
from mumodel.numeric.sampling.measure import (
    ALGORITHM,
    CHAINS_DEFAULT,
    DEFAULT_GRAINS,
    DEFAULT_SEED,
    ENSEMBLE_CONFIGS,
    MAX_STEPS_DEFAULT,
    MEASURE,
    SAMPLERS,
)

__all__ = ["add_chain_arguments", "convergence_status", "register", "spec_from_args"]


def _chains(text: str) -> int:
    try:
        return int(ranged("sample", "chains")(text))
    except argparse.ArgumentTypeError as exc:
        raise argparse.ArgumentTypeError(f"{exc} (R-hat compares at least 2 chains)") from None


def add_chain_arguments(p: argparse.ArgumentParser, what: str) -> None:
    """The chains' options (shared by ``sample`` and ``network sample``); ``what`` names the
    quantities ``--ess`` waits for."""
    chains = RANGES["sample"]["chains"]
    p.add_argument("--chains", type=_chains, default=CHAINS_DEFAULT,
                   help=f"{OPTIONS['chains']}, {chains} (default {CHAINS_DEFAULT})")  # fmt: skip
    q = p.add_mutually_exclusive_group()
    add_options(
        q,
        "sample",
        {"samples": None, "ess": None},
        {
            "ess": f"run until {what} reaches it (the default mode, E = {ESS_MIN}), within "
            "--max-steps"
        },
    )
    add_options(p, "sample", {"max-steps": MAX_STEPS_DEFAULT, "workers": 1}, {
        "max-steps": "steps per chain after the warm-up (at least 4 recorded draws are taken)",
        "workers": "1: one process steps all its chains together, which is faster than a "
        "process pool for short columns",
    })  # fmt: skip
    p.add_argument("--seed", type=seed_int("--seed"), default=DEFAULT_SEED,
                   help=f"seed, 0 to 2^128 - 1 (default {DEFAULT_SEED})")  # fmt: skip
    p.add_argument(
        "--sampler",
        choices=SAMPLERS,
        default=SAMPLERS[0],
        help="mumodel (default; bit-identical for any --workers) or hopsy (the optional extra "
        "mumodel[hopsy]: the same walk in the same frame with hopsy's C++ chains and its own "
        "random streams, one process)",
    )


def spec_from_args(args: argparse.Namespace) -> Any:
    """The :class:`~mumodel.numeric.sampling.run.RunSpec` of the chains' options."""
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.sampling.run import RunSpec

    if args.sampler == "hopsy" and args.workers != 1:  # the library's message names 'workers'
        raise ParameterError(
            f"--workers must be 1 with --sampler hopsy (got {args.workers}): hopsy steps its "
            "chains in one process"
        )
    return RunSpec(
        chains=args.chains,
        samples=args.samples,
        ess=ESS_MIN if args.ess is None else args.ess,
        max_steps=args.max_steps,
        seed=args.seed,
        workers=args.workers,
        sampler=args.sampler,
    )


def register(sub: Any) -> None:
    p = sub.add_parser(
        "sample",
        help="the force network ensemble: every admissible force configuration equally likely",
        description="Samples the force network ensemble of the column: the measure is "
        f"{MEASURE}. Sampler: {ALGORITHM}; several independent chains; each chain depends "
        "only on --seed and its number, so "
        "the draws are the same for any --workers. Reports per contact the mean, std and "
        "5/50/95 % quantiles of P (each with its Monte Carlo standard error), the "
        "rank-normalised split R-hat, bulk and tail ESS (arviz-stats) and the envelope's "
        "min and max; the distribution of f = P/<P> over depth bands with its tail against "
        "exp(-f) and the Gaussian; the correlation of neighbouring contacts. A run with "
        "R-hat > 1.01 or ESS < 400 for any contact says so on stderr and exits 1. An "
        "unbounded polytope (full Coulomb cones admit self-stress) needs --force-cap. "
        "A progress bar (steps per chain, at most) goes to stderr when it is a terminal. "
        "Forces in g.",
    )
    add_column_arguments(p, "sample", DEFAULT_GRAINS, {"rolling": "needs --torque"})
    add_options(
        p,
        "sample",
        {"force-cap": None},
        {
            "force-cap": f"at most {CAP_FACTOR / 2:g} times the load; needed when the "
            "polytope is unbounded; the run is repeated with 2X and the change of the means "
            "reported"
        },
    )
    add_chain_arguments(p, "every contact's P")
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
    add_quiet_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.errors import ParameterError, shown
    from mumodel.numeric.progress import progress_bar
    from mumodel.numeric.sampling.fne import force_polytope, sample, unknowns
    from mumodel.numeric.sampling.output import sample_payload, save_samples, table_rows
    from mumodel.numeric.sampling.run import check_draws

    if args.save_samples is not None and not str(args.save_samples).endswith(".npz"):
        raise ParameterError(f"--save-samples must name a .npz file (got {args.save_samples!r})")
    if args.save_samples is not None:
        from mumodel.numeric.io import check_target

        check_target(args.save_samples, "--save-samples")  # before the sampling
    prob = problem_from_args(args)
    spec = spec_from_args(args)
    if args.force_cap is not None and 2 * args.force_cap > CAP_FACTOR * prob.load:
        # the run is repeated at twice the cap, which must stay within the programmes' reach
        raise ParameterError(
            f"--force-cap must be at most {CAP_FACTOR / 2:g} times the load of {prob.load:.6g} "
            f"g, {CAP_FACTOR / 2 * prob.load:.6g} g (got {shown(args.force_cap)}): the run is "
            f"repeated at twice the cap, and beyond {CAP_FACTOR:g} times the load HiGHS no "
            "longer resolves the balances"
        )
    check_draws(spec, unknowns(prob), "this column", "--samples")  # before the chart
    fp = force_polytope(prob, args.force_cap, FLAGS)
    runs = 1 if args.force_cap is None else 2
    with progress_bar(runs * spec.budget(fp.chart.dimension), "sample", args.quiet) as bar:
        result = sample(fp, spec, progress=bar.update)
        doubled = None
        if args.force_cap is not None:
            doubled = sample(force_polytope(prob, 2 * args.force_cap), spec, progress=bar.update)
    for run_ in (result, doubled):
        if run_ is not None:
            names = [f"contact {i}" for i in range(run_.summary.rhat.size)]
            status = unmixed_status(run_.summary.rhat, names)
            if status is not None:
                return status
    payload = sample_payload(result, doubled, args.compare_ensemble, ENSEMBLE_CONFIGS)
    if args.save_samples is not None:
        save_samples(args.save_samples, result, payload, "--save-samples")
    columns, rows, header = table_rows(result, payload)
    emit(args.format, columns, rows, payload, header)
    if args.format == "table":
        from mumodel.numeric.sampling.output import table_footer

        write_out(table_footer(payload))
    verdict = payload["convergence"]
    return convergence_status(verdict["converged"], verdict["message"])


def unmixed_status(rhat: Any, names: Sequence[str]) -> int | None:
    """1, after saying why on standard error, when a quantity's R-hat is infinite: every chain
    stays at one value of it and the chains disagree, so there is no finite result to print
    (nothing is); else None."""
    import numpy as np

    bad = np.flatnonzero(~np.isfinite(np.asarray(rhat, dtype=np.float64)))
    if not bad.size:
        return None
    return convergence_status(
        False,
        f"{names[int(bad[0])]} stays at one value in each chain and the chains disagree "
        "(R-hat infinite), so nothing is printed; draw more (--samples, --ess, --max-steps)",
    )


def convergence_status(converged: bool, message: str) -> int:
    """0 for a converged run, else 1 after saying ``message`` on standard error (the results
    written so far come first)."""
    if converged:
        return 0
    sys.stdout.flush()
    sys.stderr.write(f"mumodel: not converged: {message}\n")
    return 1
