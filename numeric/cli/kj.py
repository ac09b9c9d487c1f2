"""``mumodel kj``: the Janssen coefficient, eq. (kj) and the depth-based variant."""

from __future__ import annotations

import argparse
import math
from typing import Any

from mumodel.numeric.cli.common import FORMATS, emit, finite_float, float_list

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser(
        "kj",
        help="Janssen coefficient k_J(mu, mu_w): paper's eq. (kj) and the depth-based variant",
        description="kJ_paper is eq. (kj) of the paper (its lambda, a length in the effective "
        "height, compared with d/(2 mu_w k_J)); kJ_depth compares the decay length in real "
        "depth instead. Both need 0 <= mu < tan(alpha) and 0 < mu_w < eta.",
    )
    p.add_argument("--mu", type=float_list("mu"), required=True, help="LIST, e.g. 0.5,0.65")
    p.add_argument("--mu-w", type=float_list("mu-w"), required=True, help="LIST or START:STOP:NUM")
    p.add_argument("--alpha", type=finite_float("alpha"), default=45.0, help="degrees")
    p.add_argument(
        "--compare",
        action="store_true",
        help="add the classical ratios at phi = arctan(mu): Jaky K0 = 1 - sin phi, Rankine "
        "Ka = (1 - sin phi)/(1 + sin phi), EN 1991-4 K = 1.1 (1 - sin phi)",
    )
    p.add_argument("--format", default="table", choices=FORMATS)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.janssen import kj_curve

    if not 0 < args.alpha < 90:
        raise ParameterError(f"alpha must lie in (0, 90) degrees (got {args.alpha:g})")
    curve = kj_curve(args.mu, args.mu_w, math.radians(args.alpha))
    records: list[dict[str, float]] = list(curve.rows())
    columns = ["mu", "mu_w", "kJ_paper", "kJ_depth"]
    sources = {
        "kJ_paper": "eq. (kj) of the paper",
        "kJ_depth": "from the decay length in real depth",
    }
    header = f"# k_J at alpha = {args.alpha:g} deg; kJ_paper = eq. (kj), kJ_depth = depth-based"
    if args.compare:
        from mumodel.numeric import lateral

        extra = {
            "phi_deg": lateral.friction_angle_deg,
            "K0_jaky": lateral.jaky_k0,
            "Ka_rankine": lateral.rankine_ka,
            "K_en1991_4": lateral.en1991_4_k,
        }
        for r in records:
            for name, fn in extra.items():
                r[name] = float(fn(r["mu"]))
        columns += list(extra)
        sources["phi_deg"] = "phi = arctan(mu), mu the grain-grain (internal) friction"
        sources.update(lateral.SOURCES)
        header += (
            "; classical ratios at phi = arctan(mu) (internal friction; independent of mu_w): "
            + "; ".join(f"{k} {v.split(':')[0]}" for k, v in lateral.SOURCES.items())
        )
    rows = [[r[c] for c in columns] for r in records]
    payload = {"parameters": {"alpha_deg": args.alpha}, "columns": sources, "rows": records}
    emit(args.format, columns, rows, payload, header)
    return 0
