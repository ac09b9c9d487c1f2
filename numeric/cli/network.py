"""``mumodel network``: the statics of any 2D packing (info, envelope, sample, draw)."""

from __future__ import annotations

import argparse
from typing import Any

from mumodel.numeric.cli.common import (
    FLAGS,
    FORMATS,
    add_options,
    add_quiet_argument,
    emit,
    emit_properties,
    out_path,
)
from mumodel.numeric.cli.sample import (
    add_chain_arguments,
    convergence_status,
    spec_from_args,
    unmixed_status,
)
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.limits import CAP_FACTOR
from mumodel.numeric.network import QUANTITIES
from mumodel.numeric.network.packing import MU_DEFAULT
from mumodel.numeric.sampling.measure import ALGORITHM, NETWORK_MEASURE

__all__ = ["register"]

DRAWN_FORCES = ("engine", "witness-min-floor", "witness-max-floor", "fne-sample")


def _common(p: argparse.ArgumentParser) -> None:
    _reading(p)
    p.add_argument("--format", default="table", choices=FORMATS)


def _reading(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "packing",
        metavar="PACKING",
        help="a folder: the plain format (grains.csv id,x,y,r[,mass]; boundaries.csv "
        "id<0,x,y,nx,ny,mu[,load][,name]; optionally contacts.csv i,j[,mu][,sense]), a "
        "LAMMPS/LIGGGHTS 2D run (atoms.dump [+ pairs.dump] + boundaries.csv) or PeGS2 output "
        "(particle_positions.txt + Adjacency_list.txt + boundaries.csv); see the README",
    )
    add_options(p, "network", {"mu": MU_DEFAULT, "density": 1.0, "gap": None}, {
        "mu": "for grain contacts without their own (the paper's bound)"
    })  # fmt: skip
    p.add_argument("--torque", action="store_true", help="impose every grain's moment balance")
    add_options(p, "network", {"rolling": None}, {
        "rolling": "every contact carries a couple of at most R r* N (r* the reduced radius "
        "r_i r_j/(r_i + r_j), r_i at a boundary); needs --torque"
    })  # fmt: skip


FNE_SAMPLE_ESS = 100
"""The ESS the ensemble's chains run to before ``draw --forces fne-sample`` draws one."""

FNE_SAMPLE_SEED = 0
"""The seed of the chains of ``draw --forces fne-sample``."""


def _force_cap(p: argparse.ArgumentParser) -> None:
    add_options(p, "sample", {"force-cap": None}, {"force-cap": f"at most {CAP_FACTOR:g} times "
                "the packing's load; needed when the polytope is unbounded"})  # fmt: skip


def register(sub: Any) -> None:
    p = sub.add_parser(
        "network",
        help="the statics of any 2D packing of disks: its contact network and force envelopes",
        description="Reads a 2D packing of disks between straight boundaries (walls, floor, "
        "pistons with a given load), finds its contacts from the geometry when they are not "
        "given, sets rattlers (grains with fewer than two contacts) aside, and builds the "
        "balances of every grain (force, and moment with --torque) with Coulomb cones "
        "|T| <= mu N at every contact. Forces in g.",
    )
    cmds = p.add_subparsers(
        dest="network_command", metavar="{info,envelope,sample,draw}", required=True
    )
    info = cmds.add_parser(
        "info",
        help="grains, contacts, rattlers, unknowns, rank and degree of indeterminacy",
        description="What the packing is: grains, contacts (between grains and with each "
        "boundary), rattlers set aside, unknowns (two per contact, three with --rolling), the "
        "rank of the balances and the degree of indeterminacy (unknowns minus rank).",
    )
    _common(info)
    info.set_defaults(handler=run_info)
    env = cmds.add_parser(
        "envelope",
        help="min and max of the floor load, every boundary's load, every contact force or "
        "every grain's total contact force",
        description="The minimum and maximum over every admissible force configuration "
        "(linear programmes, HiGHS) of the floor load (the apparent mass: the normal forces on "
        "the fixed boundary whose normal points most nearly up), of every boundary's load, "
        "of every contact's normal force, or of every grain's total contact force (the sum of "
        "its contacts' normal forces: radius/area times it is the trace of the grain's "
        "stress). status_max: optimal; at_least (finite, beyond the "
        "cap of 1e6 times the load); unbounded (a ray of self-stress exists, decided on the "
        "recession cone). status_min: optimal; at_most (its optimum needs a force at that "
        "cap: the true minimum is at most the value).",
    )
    _common(env)
    env.add_argument("--quantity", choices=QUANTITIES, default="floor")
    add_options(env, "sample", {"workers": 1}, {
        "workers": "each sweeps a part of the quantities; 2 halves the time of --quantity "
        "contacts on two cores"
    })  # fmt: skip
    add_quiet_argument(env)
    env.set_defaults(handler=run_envelope)
    smp = cmds.add_parser(
        "sample",
        help="the force network ensemble of the packing, with its diagnostics",
        description=f"Samples the force network ensemble of the packing: {NETWORK_MEASURE}; "
        f"with the sampler of `mumodel sample` ({ALGORITHM}), until the floor load "
        "and the distribution of f = N/<N> over the grain contacts (fractions in the bins "
        "[0, 0.5), [0.5, 1), [1, 1.5) and f >= 1.5) have R-hat <= 1.01 and bulk and tail ESS "
        ">= 400; every contact's normal force is summarised too (JSON). Quantities the "
        "polytope pins are reported as fixed. A run that does not converge says so on stderr "
        "and exits 1. An unbounded polytope needs --force-cap.",
    )
    _common(smp)
    _force_cap(smp)
    add_chain_arguments(smp, "the floor load and every f-bin fraction")
    add_quiet_argument(smp)
    smp.set_defaults(handler=run_sample)
    draw = cmds.add_parser(
        "draw",
        help="a picture of the packing with its force chains (PNG, PDF or SVG)",
        description="Draws the grains (thin outlines), the boundaries (a piston dashed) and "
        "the force chains: one segment per contact, between the centres or from the centre to "
        "the boundary, of width proportional to its normal force, with a legend of widths in "
        "g. --forces engine: the engine's forces of engine_forces.csv (written by mumodel "
        "pack; the default when the file exists); witness-min-floor, witness-max-floor: the "
        "admissible configuration found at the minimum or maximum of the floor load (one of "
        "many that attain it; a maximum that is unbounded has none: try --torque); "
        "fne-sample: one configuration of the force network ensemble (the last draw of the "
        f"first of four chains, seed {FNE_SAMPLE_SEED}, run to ESS {FNE_SAMPLE_ESS} of the floor "
        "load and the f-bins).",
    )
    _reading(draw)
    draw.add_argument("--forces", choices=DRAWN_FORCES, default=None)
    _force_cap(draw)
    draw.add_argument(
        "--out", type=out_path, required=True, help="the picture: FILE.png, FILE.pdf or FILE.svg"
    )
    draw.set_defaults(handler=run_draw)


def _read(args: argparse.Namespace) -> Any:
    from mumodel.numeric.network.study import read_packing

    if args.rolling is not None and not args.torque:
        raise ParameterError("--rolling needs the moment balance (--torque)")
    return read_packing(args.packing, mu=args.mu, density=args.density, gap=args.gap)


def _summary(
    pk: Any, torque: bool, rolling: float | None, with_rank: bool = True
) -> dict[str, Any]:
    """The packing's properties; ``with_rank`` computes the rank of its balances (a dense
    SVD: 8 s of an 18 s envelope at 1000 grains), which only ``info`` and JSON report."""
    from mumodel.numeric.limits import NETWORK_RANK_UNKNOWNS_MAX
    from mumodel.numeric.network.statics import network_system

    net = pk.network
    sys_ = network_system(net, torque, rolling)
    per_boundary = {
        net.boundary_name(b): int(net.boundary_contacts(b).size) for b in range(len(net.boundaries))
    }
    rank = sys_.rank() if with_rank and sys_.size <= NETWORK_RANK_UNKNOWNS_MAX else None
    return {
        "grains": net.grains,
        "contacts": net.contacts,
        "grain_contacts": int((net.pair[:, 1] >= 0).sum()),
        "boundary_contacts": per_boundary,
        "rattlers": list(pk.rattlers),
        "rattler_weight": pk.rattler_weight,
        "contacts_found_from_geometry": pk.found_contacts,
        "moment_balance": torque,
        "rolling_resistance": rolling,
        "unknowns": sys_.size,
        "balances": int(sys_.a_eq.shape[0]),
        "rank": rank,
        "indeterminacy": None if rank is None else sys_.size - rank,
        "load": net.load(),
        "units": "forces and masses in g",
    }


def _aside(pk: Any) -> str:
    """The rattlers' weight, for a header: it is in none of the loads below."""
    return f" (their {pk.rattler_weight:.6g} g not in the loads)" if pk.rattlers else ""


def run_info(args: argparse.Namespace) -> int:
    pk = _read(args)
    s = _summary(pk, args.torque, args.rolling)
    emit_properties(args.format, s)
    return 0


def run_envelope(args: argparse.Namespace) -> int:
    from mumodel.numeric.network.envelope import network_envelope
    from mumodel.numeric.network.statics import network_system
    from mumodel.numeric.network.study import quantities
    from mumodel.numeric.progress import progress_bar

    pk = _read(args)
    net = pk.network
    qs = quantities(net, args.quantity)
    sys_ = network_system(net, args.torque, args.rolling)
    with progress_bar(len(qs), "envelope", quiet=args.quiet) as bar:
        env = network_envelope(sys_, qs, progress=bar.update, workers=args.workers)
    out = env.as_rows()
    summary = _summary(pk, args.torque, args.rolling, with_rank=args.format == "json")
    payload = {"packing": summary, "envelope": out,
               "largest_relative_violation": env.residual}  # fmt: skip
    cols = ["quantity", "min", "max", "status_min", "status_max"]
    rows = [[r["quantity"], r["min"], r["max"], r["status_min"], r["status_max"]] for r in out]
    header = (
        f"# {net.grains} grains, {net.contacts} contacts, rattlers set aside: "
        f"{len(pk.rattlers)}{_aside(pk)}; "
        f"{'with' if args.torque else 'without'} the moment balance; "
        + ("" if args.rolling is None else f"rolling resistance {args.rolling:g}; ")
        + "forces in g"
    )
    emit(args.format, cols, rows, payload, header)
    return 0


def _stats(s: Any, k: int) -> dict[str, float]:
    from mumodel.numeric.sampling.diagnostics import LEVELS

    out = {"mean": float(s.mean[k]), "mean_mcse": float(s.mean_mcse[k]),
           "std": float(s.std[k])}  # fmt: skip
    for j, q in enumerate(LEVELS):
        out[f"q{round(100 * q):02d}"] = float(s.quantiles[j, k])
    out.update(rhat=float(s.rhat[k]), ess_bulk=float(s.ess_bulk[k]),
               ess_tail=float(s.ess_tail[k]))  # fmt: skip
    return out


def run_sample(args: argparse.Namespace) -> int:
    from mumodel.numeric.network.ensemble import network_polytope, sample_network
    from mumodel.numeric.network.statics import network_system
    from mumodel.numeric.progress import progress_bar
    from mumodel.numeric.sampling.diagnostics import ESS_MIN, RHAT_MAX
    from mumodel.numeric.sampling.measure import NETWORK_MEASURE
    from mumodel.numeric.sampling.run import check_draws

    pk = _read(args)
    spec = spec_from_args(args)
    net = pk.network
    sys_ = network_system(net, args.torque, args.rolling)
    check_draws(spec, sys_.size, "this packing", "--samples")  # before the chart
    npol = network_polytope(sys_, args.force_cap, FLAGS)
    budget = spec.budget(npol.chart.dimension)
    with progress_bar(budget, "network sample", args.quiet) as bar:
        run = sample_network(npol, spec, progress=bar.update)
    status = unmixed_status(run.summary.rhat, run.names)
    if status is None and run.contacts is not None:
        status = unmixed_status(
            run.contacts.rhat, [net.contact_name(int(k)) for k in run.contact_index]
        )
    if status is not None:
        return status
    stats = [_stats(run.summary, k) for k in range(len(run.names))]
    bad = [
        name
        for name, st in zip(run.names, stats, strict=True)
        if st["rhat"] > RHAT_MAX or min(st["ess_bulk"], st["ess_tail"]) < ESS_MIN
    ]
    waited: list[dict[str, Any]] = [
        {"quantity": name, **st} for name, st in zip(run.names, stats, strict=True)
    ]
    contacts = []
    if run.contacts is not None:
        for j, k in enumerate(run.contact_index):
            contacts.append({"contact": net.contact_name(int(k)), **_stats(run.contacts, j)})
    verdict = {
        "converged": not bad,
        "criteria": {"rhat_max": RHAT_MAX, "ess_bulk_min": ESS_MIN, "ess_tail_min": ESS_MIN},
        "not_converged": bad,
    }
    payload = {
        "packing": _summary(pk, args.torque, args.rolling, with_rank=args.format == "json"),
        "measure": {
            "description": NETWORK_MEASURE,
            "dimension": npol.chart.dimension,
            "bounded": npol.bounded,
            "force_cap": npol.force_cap,
        },
        "sampler": {
            "algorithm": ALGORITHM,
            "rounded": npol.chart.frame.rounded,
            "engine": spec.sampler,
            "chains": spec.chains,
            "draws_per_chain": int(run.draws.shape[1]),
            "thin": run.thin,
            "warm_up_steps_per_chain": run.warm_up,
            "steps_per_chain": run.steps,
            "seed": spec.seed,
        },
        "convergence": verdict,
        "quantities": waited,
        "fixed": [{"quantity": n, "value": v} for n, v in run.fixed],
        "contacts": contacts,
    }
    cols = ["quantity", "mean", "mean_mcse", "std", "q05", "q50", "q95", "rhat", "ess_bulk",
            "ess_tail"]  # fmt: skip
    rows = [[r[c] for c in cols] for r in waited]
    fixed = "".join(f"; fixed: {n} = {v:.10g}" for n, v in run.fixed)
    header = (
        f"# force network ensemble of {net.grains} grains, {net.contacts} contacts"
        f"{f', rattlers set aside: {len(pk.rattlers)}' if pk.rattlers else ''}{_aside(pk)}: flat "
        f"measure on a polytope of dimension {npol.chart.dimension}; {spec.chains} chains x "
        f"{run.draws.shape[1]} draws"
        f"{'' if npol.chart.frame.rounded else ' (unrounded: PolyRound did not converge)'}; "
        f"{'converged' if not bad else 'NOT converged'}; forces in g{fixed}"
    )
    emit(args.format, cols, rows, payload, header)
    return convergence_status(
        not bad, f"{', '.join(bad)}; draw more (--samples, --ess, --max-steps)"
    )


def run_draw(args: argparse.Namespace) -> int:
    from mumodel.numeric.errors import DataError, InadmissibleError
    from mumodel.numeric.figures.network_draw import figure_format, save_network_drawing
    from mumodel.numeric.io import check_target
    from mumodel.numeric.network.engine_forces import ENGINE_FORCES, engine_forces
    from mumodel.numeric.network.envelope import boundary_load, floor_boundary, network_envelope
    from mumodel.numeric.network.statics import network_system

    figure_format(args.out)
    check_target(args.out, "--out")  # before the programmes or the sampling
    pk = _read(args)
    net = pk.network
    engine = engine_forces(args.packing, net, pk.rattlers)
    forces = args.forces or ("engine" if engine is not None else "witness-min-floor")
    if forces == "engine":
        if engine is None:
            raise DataError(f"--forces engine: {args.packing} has no {ENGINE_FORCES}")
        x, title = engine, "forces of the engine (pymunk)"
    elif forces == "fne-sample":
        from mumodel.numeric.network.ensemble import network_polytope, sample_network
        from mumodel.numeric.sampling.run import RunSpec

        sys_ = network_system(net, args.torque, args.rolling)
        npol = network_polytope(sys_, args.force_cap, FLAGS)
        run = sample_network(npol, RunSpec(ess=FNE_SAMPLE_ESS, seed=FNE_SAMPLE_SEED))
        x = run.draws[0, -1]
        title = "one draw of the force network ensemble"
        title += "\n(with the moment balance)" if args.torque else ""
    else:
        q = boundary_load(net, floor_boundary(net))
        env = network_envelope(network_system(net, args.torque, args.rolling), [q])
        low = forces == "witness-min-floor"
        if not low and env.status_max[0] == "unbounded":
            hint = "witness-min-floor" if args.torque else "--torque or witness-min-floor"
            raise InadmissibleError(
                "--forces witness-max-floor: the floor load has no maximum (a ray of "
                f"self-stress exists); try {hint}"
            )
        value = float(env.lower[0] if low else env.upper[0])
        x = env.witness_min[0] if low else env.witness_max[0]
        title = (
            f"a configuration at the {'minimum' if low else 'maximum'} floor load, {value:.4g} g"
        )
        title += " (with the moment balance)" if args.torque else ""
    summary = f"{net.grains} grains, {net.contacts} contacts"
    save_network_drawing(net, x, f"{title}\n{summary}", args.out)
    print(args.out)
    return 0
