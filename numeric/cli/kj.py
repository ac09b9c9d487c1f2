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
    p.add_argument("--format", default="table", choices=FORMATS)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.janssen import kj_curve

    if not 0 < args.alpha < 90:
        raise ParameterError(f"alpha must lie in (0, 90) degrees (got {args.alpha:g})")
    curve = kj_curve(args.mu, args.mu_w, math.radians(args.alpha))
    records = curve.rows()
    rows = [[r["mu"], r["mu_w"], r["kJ_paper"], r["kJ_depth"]] for r in records]
    payload = {
        "parameters": {"alpha_deg": args.alpha},
        "columns": {
            "kJ_paper": "eq. (kj) of the paper",
            "kJ_depth": "from the decay length in real depth",
        },
        "rows": records,
    }
    header = f"# k_J at alpha = {args.alpha:g} deg; kJ_paper = eq. (kj), kJ_depth = depth-based"
    emit(args.format, ["mu", "mu_w", "kJ_paper", "kJ_depth"], rows, payload, header)
    return 0
