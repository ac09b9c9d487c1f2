"""``mumodel solve``: the force profile of one packing (defaults: the paper's Fig. 4)."""

from __future__ import annotations

import argparse
import math
from typing import Any

from mumodel.numeric.cli.common import FORMATS, emit, finite_float, nonneg_float, positive_int
from mumodel.numeric.paper import FIG4

__all__ = ["register"]


def add_packing_arguments(p: argparse.ArgumentParser) -> None:
    """Arguments that describe a packing with a mu profile (shared by solve-like commands)."""
    p.add_argument("--grains", type=positive_int("grains", 10**7), default=FIG4.grains)
    p.add_argument("--mass", type=finite_float("mass"), default=FIG4.mass, help="grain mass in g")
    p.add_argument(
        "--alpha", type=finite_float("alpha"), default=FIG4.alpha_deg, help="contact angle, degrees"
    )
    p.add_argument("--mu", type=finite_float("mu"), default=FIG4.mu0, help="bulk mu0")
    p.add_argument("--mu-b", type=finite_float("mu-b"), default=0.0, help="profile amplitude b")
    p.add_argument("--mu-c", type=finite_float("mu-c"), default=0.0, help="profile decay c")
    p.add_argument("--sigma", type=finite_float("sigma"), default=FIG4.sigma)
    p.add_argument(
        "--overweight", type=finite_float("overweight"), default=0.0, help="P0 in g (normal force)"
    )
    p.add_argument("--top-mu", type=nonneg_float("top-mu"), default=None, help="default: --mu")
    p.add_argument(
        "--top-alpha", type=finite_float("top-alpha"), default=None, help="default: --alpha"
    )


def packing_from_args(args: argparse.Namespace) -> Any:
    """The validated :class:`~mumodel.numeric.packing.Packing` described by ``args``."""
    from mumodel.numeric.packing import Packing

    return Packing.profile(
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


def register(sub: Any) -> None:
    p = sub.add_parser(
        "solve",
        help="the force state of one packing: P, F = mu P, N, W = sigma N, moment residual "
        "(--torque: the torque-consistent configuration)",
        description="mu_{i,i+1} = mu + mu_b exp(-mu_c i), grain 0 on top. Forces in g "
        "(force / g). The overweight is P_0 of eq. (3): the normal force of the top contact "
        "(-1,0), whose friction and angle --top-mu/--top-alpha set.",
    )
    add_packing_arguments(p)
    p.add_argument(
        "--method", default="iterative", choices=("iterative", "closed", "linear", "mpmath")
    )
    p.add_argument(
        "--torque",
        action="store_true",
        help="torque-consistent configuration: sigma given, the moment balance fixes the contact "
        "friction (--mu and its profile are not used; the top contact's friction is --top-mu)",
    )
    p.add_argument(
        "--mu-max",
        type=nonneg_float("mu-max"),
        default=None,
        help="with --torque: report the first grain where |F| > mu_max P (the depth limit)",
    )
    p.add_argument("--format", default="table", choices=FORMATS)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.solvers import solve

    if args.mu_max is not None and not args.torque:
        raise ParameterError("--mu-max needs --torque (the mu-model's mu is given, not implied)")
    packing = packing_from_args(args)
    if args.torque:
        return _run_torque(args, packing)
    res = solve(packing, args.method).require_admissible()
    P, N, V, F = res.P[0], res.N[0], res.vertical[0], res.filled_mass[0]
    mu = packing.mu[0]
    Ft, W = mu * P, packing.sigma[0] * N
    M = res.moment_residual[0]
    params = {
        "grains": args.grains,
        "mass": args.mass,
        "alpha_deg": args.alpha,
        "mu": args.mu,
        "mu_b": args.mu_b,
        "mu_c": args.mu_c,
        "sigma": args.sigma,
        "overweight": args.overweight,
        "top_mu": float(packing.top_mu[0]),
        "top_alpha_deg": math.degrees(float(packing.top_alpha[0])),
        "method": args.method,
        "units": "forces in g (force / g), masses in g",
    }
    payload = {
        "parameters": params,
        "P": P.tolist(),
        "N": N.tolist(),
        "vertical": V.tolist(),
        "filled_mass": F.tolist(),
        "mu": mu.tolist(),
        "F": Ft.tolist(),
        "W": W.tolist(),
        "moment_residual": M.tolist(),
    }
    rows = [
        [i, float(mu[i]), float(F[i]), float(P[i]), float(Ft[i]), float(N[i]), float(W[i]),
         float(V[i]), float(M[i])]
        for i in range(len(P))
    ]  # fmt: skip
    header = (
        f"# mu-model, {args.grains} grains, method {args.method}; forces in g; "
        f"P = P_{{i,i+1}} (normal), F = mu P (contact friction), N = wall force of grain i, "
        f"W = sigma N (wall friction), vertical = theta P, moment_residual = torque on grain i "
        f"over its radius (the paper omits the moment balance)"
    )
    columns = ["i", "mu", "filled_mass", "P", "F", "N", "W", "vertical", "moment_residual"]
    emit(args.format, columns, rows, payload, header)
    return 0


def _run_torque(args: argparse.Namespace, packing: Any) -> int:
    from mumodel.numeric.torque import solve_torque

    res = solve_torque(packing).require_admissible()
    P, Ft, N, W, mu = res.P[0], res.F[0], res.N[0], res.W[0], res.implied_mu[0]
    fm = packing.filled_mass()[0]
    moment = res.residuals[2][0]
    limit = None if args.mu_max is None else res.depth_limit(args.mu_max)
    params = {
        "grains": args.grains,
        "mass": args.mass,
        "alpha_deg": args.alpha,
        "sigma": args.sigma,
        "overweight": args.overweight,
        "top_mu": float(packing.top_mu[0]),
        "top_alpha_deg": math.degrees(float(packing.top_alpha[0])),
        "mu_max": args.mu_max,
        "method": "torque-consistent recursion",
        "units": "forces in g (force / g), masses in g",
    }
    payload: dict[str, Any] = {
        "parameters": params,
        "P": P.tolist(),
        "F": Ft.tolist(),
        "N": N.tolist(),
        "W": W.tolist(),
        "implied_mu": mu.tolist(),
        "moment_residual": moment.tolist(),
        "filled_mass": fm.tolist(),
    }
    if args.mu_max is not None:
        payload["depth_limit"] = limit
    rows = [
        [i, float(fm[i]), float(P[i]), float(Ft[i]), float(N[i]), float(W[i]), float(mu[i]),
         float(moment[i])]
        for i in range(len(P))
    ]  # fmt: skip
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
    columns = ["i", "filled_mass", "P", "F", "N", "W", "implied_mu", "moment_residual"]
    emit(args.format, columns, rows, payload, header)
    return 0
