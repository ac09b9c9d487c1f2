"""``mumodel figures``: figures 2 to 7 of the paper from the model, with their data."""

from __future__ import annotations

import argparse
from typing import Any

from mumodel.numeric.cli.common import (
    add_apparent_argument,
    add_options,
    add_quiet_argument,
    out_path,
    seed_int,
)
from mumodel.numeric.formats import FIGURE_FORMATS
from mumodel.numeric.paper import FIG4, FIG6

__all__ = ["add_format_argument", "figure_list", "format_list", "register"]

_NAMES = ", ".join(FIGURE_FORMATS)


def format_list(text: str) -> list[str]:
    """The ``--format`` option: figure formats, comma-separated, each once."""
    items = [s.strip().lower() for s in text.split(",")]
    if not any(items):
        raise argparse.ArgumentTypeError(f"format must list at least one of {_NAMES}")
    if not all(items):
        raise argparse.ArgumentTypeError(f"format must be names separated by commas (got {text!r})")
    for s in items:
        if s not in FIGURE_FORMATS:
            raise argparse.ArgumentTypeError(f"format must be among {_NAMES} (got {s!r})")
    return list(dict.fromkeys(items))


def add_format_argument(p: argparse.ArgumentParser) -> None:
    """``--format``: the figures' image formats (``figures`` and ``reproduce``)."""
    p.add_argument(
        "--format",
        type=format_list,
        default=["png", "pdf"],
        help=f"figure formats, comma-separated, among {_NAMES} (default png,pdf)",
    )


def figure_list(text: str) -> list[str]:
    """The figures of ``figures --only`` and ``reproduce --figures``: names (``4`` or
    ``fig4``, ``kj``, ``envelope``, ``fne``, ``janssen2d-small``, ``janssen2d``), each once;
    the messages leave the option's name to argparse."""
    from mumodel.numeric.figures import FIGURES

    items = [s.strip().lower() for s in text.split(",")]
    if any(items) and not all(items):
        raise argparse.ArgumentTypeError(
            f"figure names must be separated by single commas (got {text!r})"
        )
    out = []
    for s in (s for s in items if s):
        name = s if s.startswith("fig") or s in FIGURES else f"fig{s}"
        if name not in FIGURES:
            raise argparse.ArgumentTypeError(
                f"figures are 2 to 7, kj, envelope, fne, janssen2d-small and janssen2d (got {s!r})"
            )
        out.append(name)
    if not out:
        raise argparse.ArgumentTypeError("list at least one figure, e.g. 4,6")
    return list(dict.fromkeys(out))


def register(sub: Any) -> None:
    p = sub.add_parser(
        "figures",
        help="figures 2-7 of the paper, k_J vs the classical ratios, the envelope of the full "
        "static problem, the force network ensemble and (on request) the floor load of poured "
        "2D packings (PNG/PDF) with CSV data, JSON parameters and captions",
        description="Figures 2 to 7 from the model with the paper's printed parameters; "
        "figkj: k_J against mu beside Jaky's K0, Rankine's Ka and EN 1991-4; envelope: the "
        "admissible contact forces of the full static problem; fne: the force network ensemble "
        "beside the mu-model ensemble (chains run to convergence, stated in its caption); "
        "janssen2d (only with --only janssen2d; it pours, bounds and samples packings, about a "
        "minute): the floor load of 2D packings poured by pymunk into boxes 4 to 20 grains "
        "wide against filled mass, its envelope with the moment balance and Coulomb cones, the "
        "engine's and the ensemble's, with Janssen fits; janssen2d-small: the same for one box "
        "4 grains wide (about 4 s). Each "
        "figure comes with figN.csv (data), figN.json (parameters and their sources, the "
        "comparisons with the paper) and figN.caption.txt, which says where the model does "
        "not give what the paper describes. Files appear only when every figure succeeded.",
    )
    p.add_argument(
        "--out",
        type=out_path,
        default="mumodel-figures",
        help="output folder (default %(default)s)",
    )
    add_format_argument(p)
    p.add_argument(
        "--only",
        type=figure_list,
        default=None,
        help="e.g. 4,6,kj,envelope,fne,janssen2d-small,janssen2d (default: all but janssen2d)",
    )
    p.add_argument(
        "--b-sign",
        choices=("printed", "mirrored"),
        default="printed",
        help=f"sign of b in mu = {FIG4.mu0:g} + b e^(-{FIG4.c:g} i): as printed "
        "(default) or mirrored",
    )
    add_apparent_argument(p)
    p.add_argument(
        "--overweight-source",
        choices=("caption", "fig4", "saturation"),
        default="caption",
        help=f"overweight of Figs. 6/7: their captions ({FIG6.stated_saturation:g}/"
        f"{FIG6.stated_overweight_fig7:g} g, default), {FIG4.overweight:g} g, or "
        "the model's saturation",
    )
    p.add_argument(
        "--seed",
        type=seed_int("seed"),
        default=None,
        help="seed of the Fig. 2 ensemble, 0 to 2^128 - 1 (default: the Fig. 2 seed)",
    )
    add_options(p, "figures", {"workers": None}, {
        "workers": "each draws whole figures; the files do not depend on it",
    })  # fmt: skip
    add_quiet_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.figures import REPRODUCED, make_figures
    from mumodel.numeric.figures.data import FIG2_SEED, FigureOptions
    from mumodel.numeric.pool import default_workers, process_pool

    options = FigureOptions(
        b_sign=args.b_sign,
        convention=args.apparent,
        overweight_source=args.overweight_source,
        seed=FIG2_SEED if args.seed is None else args.seed,
    )
    workers = default_workers() if args.workers is None else args.workers
    workers = min(workers, len(REPRODUCED if args.only is None else args.only))
    with process_pool(workers if workers > 1 else 0) as pool:  # one: drawn here
        paths = make_figures(
            args.out, args.format, options, args.only, args.quiet, pool, option="--out"
        )
    for path in paths:
        print(path)
    return 0
