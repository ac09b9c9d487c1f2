"""``mumodel solve``: the force profile of one packing (defaults: the paper's Fig. 4)."""

from __future__ import annotations

import argparse
import math
from dataclasses import fields
from typing import Any

import numpy as np

from mumodel.numeric.cli.common import FLAGS, FORMATS, add_options, emit_columns
from mumodel.numeric.limits import COEFF_MAX, FORCE_MAX, RANGES
from mumodel.numeric.paper import FIG4
from mumodel.numeric.solvers.reference import MAX_NUMBERS as MPMATH_NUMBERS

__all__ = ["register"]

_RANGE_NOTE = (
    f"Ranges: every force must stay below {FORCE_MAX:g} g, which bounds --overweight and "
    "--mass for the given chain (checked before solving, the message gives the bound; with "
    "--torque checked on the solution, the message gives the peak); "
    f"friction coefficients lie in [0, {COEFF_MAX:g}]."
)


def add_packing_arguments(p: argparse.ArgumentParser) -> None:
    """Arguments that describe a packing with a mu profile."""
    defaults = {
        "grains": FIG4.grains,
        "mass": FIG4.mass,
        "alpha": FIG4.alpha_deg,
        "mu": FIG4.mu0,
        "mu-b": 0.0,
        "mu-c": 0.0,
        "sigma": FIG4.sigma,
        "overweight": 0.0,
        "top-mu": None,
        "top-alpha": None,
    }
    bound = "within the force bound (see Ranges)"
    add_options(p, "solve", defaults, {
        "grains": "memory cap: a peak of about 0.6 GiB; at most "
        f"{MPMATH_NUMBERS} with --method mpmath, the slow 50-digit reference",
        "mass": bound,
        "mu": "bulk mu0 of the profile",
        "mu-b": f"mu + b exp(-c i) must lie in {RANGES['solve']['mu']} at every contact",
        "mu-c": "negative: exp(-c i) must not overflow",
        "overweight": bound,
    })  # fmt: skip


def packing_from_args(args: argparse.Namespace, torque: bool = False) -> Any:
    """The validated :class:`~mumodel.numeric.packing.Packing` described by ``args``.

    The profile and the force range are checked first, with messages naming the options:
    the range of the mu-model's forces, or with ``torque`` of the torque-consistent ones
    (which do not depend on mu).
    """
    from mumodel.numeric.limits import ChainRangeError, check_force_range
    from mumodel.numeric.packing import Packing, check_profile

    check_profile(args.mu, args.mu_b, args.mu_c, args.grains, FLAGS)
    packing = Packing.profile(
        grains=args.grains,
        mu0=args.mu,
        b=args.mu_b,
        c=args.mu_c,
        sigma=args.sigma,
        alpha_deg=args.alpha,
        mass=args.mass,
        P0=args.overweight,
        top_mu=args.top_mu,
        top_alpha_deg=args.top_alpha,
    )
    if torque:  # its range is checked on its solution (_run_torque)
        return packing
    try:
        check_force_range(packing, FLAGS)
    except ChainRangeError as exc:
        # a chain that amplifies without bound usually holds a wall in tension: say that
        from mumodel.numeric.solvers import solve

        n = exc.grains
        arrays = (getattr(packing, f.name) for f in fields(packing))
        head = Packing(*(a[:, :n] if a.ndim == 2 else a for a in arrays))
        solve(head, "iterative").require_admissible()
        raise
    return packing


def register(sub: Any) -> None:
    p = sub.add_parser(
        "solve",
        help="the force state of one packing: P, F = mu P, N, W = sigma N, moment residual "
        "(--torque: the torque-consistent configuration)",
        description="mu_{i,i+1} = mu + mu_b exp(-mu_c i), grain 0 on top. Forces in g "
        "(force / g). The overweight is P_0 of eq. (4): the normal force of the top contact "
        "(-1,0), whose friction and angle --top-mu/--top-alpha set. " + _RANGE_NOTE,
    )
    add_packing_arguments(p)
    p.add_argument(
        "--method",
        default=None,
        choices=("iterative", "closed", "linear", "mpmath"),
        help="the mu-model's solver (default iterative; --torque has its own recursion)",
    )
    p.add_argument(
        "--torque",
        action="store_true",
        help="torque-consistent configuration: sigma given, the moment balance fixes the contact "
        "friction (--mu and its profile are not used; the top contact's friction is --top-mu)",
    )
    add_options(p, "solve", {"mu-max": None}, {
        "mu-max": "with --torque: report the first grain where |F| > mu_max P (the depth limit)"
    })  # fmt: skip
    p.add_argument("--format", default="table", choices=FORMATS)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.solvers import solve

    if args.mu_max is not None and not args.torque:
        raise ParameterError("--mu-max needs --torque (the mu-model's mu is given, not implied)")
    if args.method is not None and args.torque:
        raise ParameterError("--method solves the mu-model; --torque has its own recursion")
    method = args.method or "iterative"
    packing = packing_from_args(args, args.torque)
    if args.torque:
        return _run_torque(args, packing)
    res = solve(packing, method).require_admissible()
    P, N, V, F = res.P[0], res.N[0], res.vertical[0], res.filled_mass[0]
    mu, Ft, W = packing.mu[0], res.F[0], res.W[0]
    M = res.moment_residual[0]
    payload = {
        "parameters": _parameters(args, packing, method),
        "P": P,
        "N": N,
        "vertical": V,
        "filled_mass": F,
        "mu": mu,
        "F": Ft,
        "W": W,
        "moment_residual": M,
    }
    header = (
        f"# mu-model, {args.grains} grains, method {method}; forces in g; "
        f"P = P_{{i,i+1}} (normal), F = mu P (contact friction), N = wall force of grain i, "
        f"W = sigma N (wall friction), vertical = theta P, moment_residual = torque on grain i "
        f"over its radius (the paper omits the moment balance)"
    )
    index = np.arange(len(P))
    emit_columns(
        args.format,
        ["i", "mu", "filled_mass", "P", "F", "N", "W", "vertical", "moment_residual"],
        [index, mu, F, P, Ft, N, W, V, M],
        payload,
        header,
    )
    return 0


def _parameters(args: argparse.Namespace, packing: Any, method: str) -> dict[str, Any]:
    """The parameters of the JSON output; the mu profile's without --torque, else mu_max."""
    params = {"grains": args.grains, "mass": args.mass, "alpha_deg": args.alpha}
    if not args.torque:
        params |= {"mu": args.mu, "mu_b": args.mu_b, "mu_c": args.mu_c}
    params |= {
        "sigma": args.sigma,
        "overweight": args.overweight,
        "top_mu": float(packing.top_mu[0]),
        "top_alpha_deg": math.degrees(float(packing.top_alpha[0])),
    }
    if args.torque:
        params["mu_max"] = args.mu_max
    return params | {"method": method, "units": "forces in g (force / g), masses in g"}


def _run_torque(args: argparse.Namespace, packing: Any) -> int:
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.limits import check_torque_range
    from mumodel.numeric.torque import check_torque_load, torque_forces

    check_torque_load(packing, "--overweight")
    with np.errstate(over="ignore", invalid="ignore"):  # beyond the range: refused below
        res = torque_forces(packing)
        # np.max, not max(): a NaN anywhere must fail the check, not be passed over
        peak = float(np.max([np.max(np.abs(v)) for v in (res.P, res.F, res.N, res.W)]))
    if not peak <= FORCE_MAX:
        check_torque_range(packing, FLAGS)  # names the peak, solved in units of the load
        # within the range in units of the load: the solve in grams overflowed on the way
        raise ParameterError(
            f"--mass and --overweight must be lowered: the solve overflowed (every force must "
            f"stay below {FORCE_MAX:g} g)"
        )
    res.require_admissible()
    P, Ft, N, W, mu = res.P[0], res.F[0], res.N[0], res.W[0], res.implied_mu[0]
    fm = packing.filled_mass()[0]
    moment = res.moment_residual[0]
    limit = None if args.mu_max is None else res.depth_limit(args.mu_max)
    payload: dict[str, Any] = {
        "parameters": _parameters(args, packing, "torque-consistent recursion"),
        "P": P,
        "F": Ft,
        "N": N,
        "W": W,
        "implied_mu": mu,
        "moment_residual": moment,
        "filled_mass": fm,
    }
    if args.mu_max is not None:
        payload["depth_limit"] = limit
    header = (
        f"# torque-consistent mu-model, {args.grains} grains; sigma given, the moment balance "
        f"fixes F; implied mu = F/P; forces in g"
    )
    if args.mu_max is not None:
        header += (
            f"\n# Coulomb's bound |F| <= {args.mu_max:g} P holds through the whole column"
            if limit is None
            else f"\n# depth limit: Coulomb's bound |F| <= {args.mu_max:g} P first fails at "
            f"contact ({limit},{limit + 1}) (implied mu = {mu[limit]:.6g}, filled mass "
            f"{fm[limit]:g} g)"
        )
    emit_columns(
        args.format,
        ["i", "filled_mass", "P", "F", "N", "W", "implied_mu", "moment_residual"],
        [np.arange(len(P)), fm, P, Ft, N, W, mu, moment],
        payload,
        header,
    )
    return 0
