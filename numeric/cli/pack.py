"""``mumodel pack``: pour a 2D packing of disks with a rigid-body engine (pymunk)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from mumodel.numeric.cli.common import FORMATS, add_options, emit_properties, out_path, seed_int

__all__ = ["register"]


def register(sub: Any) -> None:
    from mumodel.numeric.network.settling import CHECK_EVERY, DT, ITERATIONS, KE_MAX, RESIDUAL_MAX

    p = sub.add_parser(
        "pack",
        help="pour a 2D packing of disks into a box with a rigid-body engine (pymunk) and "
        "write it in the plain format with the engine's contact forces",
        description="Drops disks (radii uniform in r(1-p) to r(1+p), r half the mean diameter "
        "d, mass = area in g per d^2) from rest on a jittered grid into a box (floor and two "
        "walls), with an optional piston on top weighing --load g, under gravity g, with "
        "pymunk (Chipmunk2D: rigid disks, impulses, Coulomb friction, no rolling resistance). "
        f"The engine steps by dt = {DT:g} sqrt(d/g) ({ITERATIONS} solver iterations) until "
        f"the kinetic energy per grain is below {KE_MAX:g} m g d (m the mean grain mass) and "
        f"no body's residual force (its change of momentum over a step, over dt) exceeds "
        f"{RESIDUAL_MAX:g} of its weight, checked every {CHECK_EVERY} steps once the grains "
        "have had time to fall; at the "
        "step cap the packing is not settled: nothing is written and the exit status is 1. "
        "--out gets grains.csv, boundaries.csv (floor, left, right[, piston]), contacts.csv "
        "(the engine's contacts), engine_forces.csv (i,j,N,T per contact, g: the engine's "
        "impulses over dt, N >= 0 along -n, T along t = (-n_y, n_x), n from grain i to the "
        "other body) and pour.json (options, engine settings, settling); all or nothing. "
        "The same options give the same packing (the engine is deterministic).",
    )
    add_options(p, "pack", {
        "grains": 100,
        "width": 10.0,
        "polydispersity": 0.2,
        "mu": 0.5,
        "load": None,
        "max-steps": 200_000,
    }, {"mu": "the same at every contact (grains, floor, walls, piston)"})  # fmt: skip
    p.add_argument(
        "--seed",
        type=seed_int("--seed"),
        default=0,
        help="seed of the radii and starting positions, 0 to 2^128 - 1 (default 0)",
    )
    p.add_argument(
        "--out", type=out_path, required=True, help="output folder (files replaced all at once)"
    )
    p.add_argument("--format", default="table", choices=FORMATS, help="summary on stdout")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.cli.common import require_finite
    from mumodel.numeric.io import check_folder, staged_files, write_json
    from mumodel.numeric.network.engine_forces import ENGINE_FORCES, write_engine_forces
    from mumodel.numeric.network.plain import PLAIN_FILES, write_plain
    from mumodel.numeric.network.pour import PourSpec, pour
    from mumodel.numeric.network.settling import KE_MAX, engine_settings

    spec = PourSpec(
        grains=args.grains, width=args.width, polydispersity=args.polydispersity, mu=args.mu,
        seed=args.seed, load=args.load, max_steps=args.max_steps,
    )  # fmt: skip
    check_folder(args.out)  # before the pour, which takes seconds to minutes
    result = pour(spec)
    if not result.settled:
        sys.stderr.write(
            f"mumodel: not settled: the kinetic energy per grain is "
            f"{result.kinetic_energy:.3g} m g d after {result.steps} "
            f"step{'s' if result.steps != 1 else ''} (threshold "
            f"{KE_MAX:g}); nothing was written: raise --max-steps\n"
        )
        return 1
    net = result.network
    summary: dict[str, Any] = {
        "grains": net.grains,
        "contacts": net.contacts,
        "steps": result.steps,
        "kinetic_energy_per_grain": result.kinetic_energy,
        "largest_residual": float(abs(result.residual).max()),
        "floor_load": float(result.normal[net.boundary_contacts(0)].sum()),
        "weight": float(net.mass.sum()),
        "units": "forces and masses in g, energies in m g d (m the mean grain mass)",
    }
    record = {"options": {k: getattr(spec, k) for k in ("grains", "width", "polydispersity",
                                                         "mu", "seed", "load", "max_steps")},
              "engine": engine_settings(), "settling": summary}  # fmt: skip
    record["options"]["seed"] = str(spec.seed)  # JSON integers beyond 2^53 lose digits elsewhere
    require_finite(record, "the pour's")
    require_finite([result.normal, result.tangential], "the engine's force")
    require_finite([net.xy, [b.point for b in net.boundaries]], "the engine's position")
    with staged_files(args.out) as stage:
        for name in PLAIN_FILES:
            stage.path(name)
        write_plain(net, stage.stage)
        write_engine_forces(net, result.normal, result.tangential, stage.path(ENGINE_FORCES))
        write_json(stage.path("pour.json"), record)
    emit_properties(args.format, summary)
    return 0
