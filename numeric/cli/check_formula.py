"""``mumodel check-formula``: does a LaTeX formula equal one of the model's results?"""

from __future__ import annotations

import argparse
import json
from typing import Any

from mumodel.numeric.cli.common import add_options, write_out

__all__ = ["register"]

# keep in sync with mumodel.symbolic.formula.TARGETS (a test checks it); listed here so that
# ``--help`` does not import SymPy
NAMES = (
    "P",
    "recursion",
    "eta",
    "vartheta",
    "theta",
    "zeta",
    "saturation",
    "decay",
    "htilde",
    "lambda",
    "lambda_depth",
    "kJ",
    "kJ_depth",
)


def register(sub: Any) -> None:
    p = sub.add_parser(
        "check-formula",
        help="check a LaTeX formula against the model's result NAME",
        description="Exit status: 0 equal, 1 different (a point where they differ is printed), "
        "2 invalid input. The formula may use the paper's notation (\\eta, \\vartheta, \\theta, "
        "\\zeta, \\mu, \\mu_w or \\sigma, \\alpha, d, h, m, g, \\rho, \\lambda, \\tilde h; "
        "indexed P_{i,i+1}, \\mu_{i,i+1}, \\alpha_{i,i+1}, \\sigma_i, m_i, P_0, T_{a,b} for P "
        "and recursion) or primitive symbols only; 'NAME = formula' is accepted. It is parsed "
        "with SymPy's strict LaTeX parser and a whitelist, never executed; at most 2000 "
        "characters; all work on it is time-bounded.",
    )
    p.add_argument("latex", metavar="LATEX", help="the formula (quote it for the shell)")
    p.add_argument(
        "--against",
        required=True,
        choices=NAMES,
        metavar="NAME",
        help=f"one of: {', '.join(NAMES)}",
    )
    add_options(p, "check-formula", {"timeout": 60.0})
    p.add_argument("--format", default="text", choices=("text", "json"))
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.symbolic.formula import check_formula

    v = check_formula(
        args.latex, args.against, timeout=args.timeout, simplify_seconds=min(5.0, args.timeout / 4)
    )
    if args.format == "json":
        payload = {
            "against": v.name,
            "equal": v.equal,
            "proven": v.proven,
            "method": v.method,
            "detail": v.detail,
            "formula": v.formula,
            "model": v.model,
        }
        write_out(json.dumps(payload, indent=2) + "\n")
    else:
        if not v.equal:
            head = f"different: the formula is not the model's {v.name}"
        elif v.proven:
            head = f"equal: the formula equals the model's {v.name}"
        else:
            head = f"equal, not proven: the formula agrees with the model's {v.name} where tested"
        lines = [head, f"method: {v.method}"]
        if v.detail:
            lines.append(f"where: {v.detail}")
        lines += [f"formula: {v.formula}", f"model:   {v.model}"]
        write_out("\n".join(lines) + "\n")
    return 0 if v.equal else 1
