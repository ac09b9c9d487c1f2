"""``mumodel envelope``: the range of every contact force over all admissible configurations."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from mumodel.numeric.cli.common import (
    FLAGS,
    FORMATS,
    add_options,
    add_quiet_argument,
    emit,
    positive_int,
)
from mumodel.numeric.limits import (
    ENVELOPE_COEFF_MAX,
    ENVELOPE_LOAD_MAX,
    ENVELOPE_ROLLING_GRAINS_MAX,
)
from mumodel.numeric.paper import ENVELOPE, FIG4

if TYPE_CHECKING:
    from mumodel.numeric.envelope import StaticProblem

__all__ = ["add_column_arguments", "problem_from_args", "register"]

_COEFF_NOTE = (
    f"Friction bounds and R are at most {ENVELOPE_COEFF_MAX:g}: beyond, the linear programmes "
    "lose the balance tolerance in double precision."
)


def register(sub: Any) -> None:
    p = sub.add_parser(
        "envelope",
        help="min and max of every contact force over all admissible force configurations",
        description="For every contact the minimum and the maximum of the normal force "
        "P_{i,i+1} over every force configuration the balances and the friction cones admit "
        "(linear programmes solved with HiGHS through highspy). --cones paper: 0 <= F <= "
        "mu_max P, 0 <= W <= sigma_max N (exactly the mu-model's solutions over all profiles "
        "in the bounds); --cones coulomb: |F| <= mu_max P, |W| <= sigma_max N. --torque adds "
        "the moment balance of every grain, --rolling R rolling resistance (couples up to R r "
        "times the normal force). Forces in g. status_max: optimal; at_least (finite, beyond "
        "the cap of 1e6 times the load: at least the value shown); unbounded (a self-stress "
        "ray exists). A progress bar goes to stderr when it is a terminal. Ranges: as stated "
        "per option; the column's "
        f"load, --overweight + grains x --mass, is at most {ENVELOPE_LOAD_MAX:g} g (the "
        "programmes bound every force by 10^6 times the load). "
        f"{_COEFF_NOTE}",
    )
    add_column_arguments(p, "envelope", FIG4.grains, {
        "grains": "2N linear programmes",
        "mass": "see the load bound",
        "overweight": "see the load bound",
        "rolling": f"needs --torque; at most {ENVELOPE_ROLLING_GRAINS_MAX} grains",
    })  # fmt: skip
    p.add_argument(
        "--witness",
        type=positive_int("witness", minimum=0),
        default=None,
        metavar="I",
        help="print the configuration attaining the minimum at contact I instead",
    )
    p.add_argument("--format", default="table", choices=FORMATS)
    add_quiet_argument(p)
    p.set_defaults(handler=run)


def add_column_arguments(
    p: argparse.ArgumentParser, command: str, grains: int, notes: dict[str, str]
) -> None:
    """The column's options (``mumodel envelope`` and ``mumodel sample``), ``grains`` grains by
    default, with the command's ``notes`` on them; :func:`problem_from_args` builds the column
    they describe."""
    add_options(p, command, {
        "grains": grains,
        "mass": FIG4.mass,
        "alpha": FIG4.alpha_deg,
        "mu-max": ENVELOPE.mu_max,
        "sigma-max": ENVELOPE.sigma_max,
        "overweight": FIG4.overweight,
        "top-mu-max": None,
    }, notes)  # fmt: skip
    p.add_argument("--cones", choices=("paper", "coulomb"), default="paper")
    p.add_argument("--torque", action="store_true", help="impose the moment balance")
    add_options(p, command, {"rolling": None}, notes)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.envelope import PARALLEL_GRAINS, envelope, witness
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.pool import process_pool, usable_cores
    from mumodel.numeric.progress import progress_bar

    prob = problem_from_args(args)
    if args.witness is not None:
        if args.witness >= args.grains:
            raise ParameterError(
                f"--witness must be a contact in [0, {args.grains - 1}] (got {args.witness})"
            )
        w = witness(prob, args.witness)
        payload = {
            "parameters": prob.describe(),
            "contact": args.witness,
            "sense": "min",
            **w.as_dict(),
        }
        wrows: list[list[Any]] = [
            [i, float(w.P[i]), float(w.F[i]), float(w.N[i]), float(w.W[i]), float(w.C[i]),
             float(w.Cw[i])]
            for i in range(args.grains)
        ]  # fmt: skip
        header = (
            f"# configuration attaining min P at contact {args.witness}: "
            f"{w.P[args.witness]:.10g} g; top contact F = {w.F_top:.6g} g, C = {w.C_top:.6g} g; "
            f"largest relative constraint violation {w.residual:.2g}"
        )
        emit(args.format, ["i", "P", "F", "N", "W", "C", "Cw"], wrows, payload, header)
        return 0
    # the maxima in a worker while this process solves the minima, on two usable cores
    helper = 1 if usable_cores() >= 2 and args.grains >= PARALLEL_GRAINS else 0
    with (
        progress_bar(2 * args.grains, "envelope", quiet=args.quiet) as bar,
        process_pool(helper) as executor,
    ):
        env = envelope(prob, progress=bar.update, executor=executor)
    fm = prob.filled_mass()
    rows: list[list[Any]] = [
        [i, float(fm[i]), _cell(env.lower[i]), _cell(env.upper[i]), env.status_min[i],
         env.status_max[i]]
        for i in range(args.grains)
    ]  # fmt: skip
    what = f"{args.cones} cones" + (", moment balance" if args.torque else "")
    what += f", rolling R = {args.rolling:g}" if args.rolling is not None else ""
    header = (
        f"# envelope of P_{{i,i+1}} over all admissible configurations ({what}); "
        f"mu_max = {args.mu_max:g}, sigma_max = {args.sigma_max:g}, P0 = {args.overweight:g} g; "
        f"forces in g; largest relative constraint violation {env.residual:.2g}"
    )
    emit(
        args.format,
        ["i", "filled_mass", "min", "max", "status_min", "status_max"],
        rows,
        env.as_dict(),
        header,
    )
    return 0


def _cell(x: float) -> float | str:
    return float(x) if x == x else "none"


def problem_from_args(args: argparse.Namespace) -> StaticProblem:
    """The column of :func:`add_column_arguments`, with its load and the rolling options
    checked by the options' names."""
    from mumodel.numeric.envelope import StaticProblem
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.limits import check_envelope_load

    check_envelope_load(args.grains, args.mass, args.overweight, FLAGS)
    if args.rolling is not None and args.grains > ENVELOPE_ROLLING_GRAINS_MAX:
        raise ParameterError(
            f"--grains must be an integer in [1, {ENVELOPE_ROLLING_GRAINS_MAX}] with --rolling "
            f"(got {args.grains})"
        )
    if args.rolling is not None and not args.torque:
        raise ParameterError("--rolling needs the moment balance (--torque)")
    return StaticProblem.build(
        grains=args.grains,
        mu_max=args.mu_max,
        sigma_max=args.sigma_max,
        mass=args.mass,
        alpha_deg=args.alpha,
        P0=args.overweight,
        top_mu_max=args.top_mu_max,
        cones=args.cones,
        torque=args.torque,
        rolling=args.rolling,
    )
