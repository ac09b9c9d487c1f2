"""``mumodel kj``: the Janssen coefficient, eq. (9) and the depth-based variant."""

from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from mumodel.numeric.cli.common import (
    FLAGS,
    FORMATS,
    LIST_MAX,
    Broadcast,
    Records,
    add_options,
    emit_columns,
    float_list,
)
from mumodel.numeric.limits import FORCE_MAX, KJ_POINTS_MAX

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser(
        "kj",
        help="Janssen coefficient k_J(mu, mu_w): paper's eq. (9) and the depth-based variant",
        description="kJ_paper is eq. (9) of the paper (its lambda, a length in the effective "
        "height, compared with d/(2 mu_w k_J)); kJ_depth compares the decay length in real "
        "depth instead. Both need 0 <= mu < tan(alpha) and 0 < mu_w < eta; mu_w must also keep "
        f"both Janssen lengths d/(2 mu_w k_J) below {FORCE_MAX:g} d (the message gives the "
        f"bound). At most {KJ_POINTS_MAX} (mu, mu_w) pairs (memory cap: a peak of about 0.2 GiB).",
    )
    p.add_argument(
        "--mu",
        type=float_list("--mu"),
        required=True,
        help=f"LIST, e.g. 0.5,0.65, each in [0, tan(alpha)) (at most {LIST_MAX} values)",
    )
    p.add_argument(
        "--mu-w",
        type=float_list("--mu-w"),
        required=True,
        help=f"LIST or START:STOP:NUM (at most {LIST_MAX} values)",
    )
    add_options(p, "kj", {"alpha": 45.0})
    p.add_argument(
        "--compare",
        action="store_true",
        help="add the classical ratios at phi = arctan(mu): Jaky K0 = 1 - sin phi, Rankine "
        "Ka = (1 - sin phi)/(1 + sin phi), EN 1991-4 K = 1.1 (1 - sin phi); they take the "
        "bulk's macroscopic friction angle, in general not arctan of the contact friction mu",
    )
    p.add_argument("--format", default="table", choices=FORMATS)
    p.set_defaults(handler=run)


_CLASSICAL = ("phi_deg", "K0_jaky", "Ka_rankine", "K_en1991_4")


def columns(mu: Any, mu_w: Any, alpha: float, compare: bool = False) -> dict[str, Any]:
    """The output columns, one row per (mu, mu_w) pair, mu_w varying fastest; with
    ``compare`` the classical ratios of :mod:`mumodel.numeric.lateral`.  Columns of one
    value per mu or per mu_w are :class:`~mumodel.numeric.cli.common.Broadcast` views, not
    stored per pair."""
    from mumodel.numeric.janssen import kj_curve

    curve = kj_curve(mu, mu_w, alpha)
    shape = curve.kJ_paper.shape
    cols: dict[str, Any] = {
        "mu": Broadcast(curve.mu, shape, axis=0),
        "mu_w": Broadcast(curve.mu_w, shape, axis=1),
        "kJ_paper": curve.kJ_paper.ravel(),
        "kJ_depth": curve.kJ_depth.ravel(),
        "lambda_paper_over_d": curve.lambda_paper.ravel(),
        "lambda_depth_over_d": curve.lambda_depth.ravel(),
    }
    if compare:
        from mumodel.numeric import lateral

        fns = (
            lateral.friction_angle_deg,
            lateral.jaky_k0,
            lateral.rankine_ka,
            lateral.en1991_4_k,
        )
        for name, fn in zip(_CLASSICAL, fns, strict=True):  # one value per mu, not per pair
            cols[name] = Broadcast(np.asarray(fn(curve.mu), dtype=np.float64), shape, axis=0)
    return cols


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.errors import ParameterError, shown
    from mumodel.numeric.janssen import check_kj_domain
    from mumodel.numeric.limits import check_kj_range

    points = len(args.mu) * len(args.mu_w)
    if points > KJ_POINTS_MAX:
        raise ParameterError(
            f"--mu and --mu-w give {points} pairs; at most {KJ_POINTS_MAX} (memory cap)"
        )
    alpha = math.radians(args.alpha)
    mu, mu_w = np.asarray(args.mu, dtype=np.float64), np.asarray(args.mu_w, dtype=np.float64)
    check_kj_domain(mu, mu_w, alpha, FLAGS)
    check_kj_range(mu, mu_w, alpha, FLAGS)
    cols = columns(mu, mu_w, alpha, compare=args.compare)
    sources = {
        "kJ_paper": "eq. (9) of the paper",
        "kJ_depth": "from the decay length in real depth",
    }
    header = f"# k_J at alpha = {shown(args.alpha)} deg; kJ_paper = eq. (9), kJ_depth = depth-based"
    names = ["mu", "mu_w", "kJ_paper", "kJ_depth"]
    if args.compare:
        from mumodel.numeric import lateral

        names += list(_CLASSICAL)
        sources["phi_deg"] = "phi = arctan(mu), mu the grain-grain (internal) friction"
        sources.update(lateral.SOURCES)
        header += (
            "; classical ratios at phi = arctan(mu) (internal friction; independent of mu_w): "
            + "; ".join(f"{k} {v.split(':')[0]}" for k, v in lateral.SOURCES.items())
        )
    payload = {"parameters": {"alpha_deg": args.alpha}, "columns": sources, "rows": Records(cols)}
    emit_columns(args.format, names, [cols[n] for n in names], payload, header)
    return 0
