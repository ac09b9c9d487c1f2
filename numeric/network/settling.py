"""The rigid-body engine's settings for pouring a packing (:mod:`mumodel.numeric.network.pour`),
and its settling rule.

Units: lengths in mean grain diameters ``d``, gravity ``g``, time in ``sqrt(d/g)``, energies
in ``m g d`` with ``m`` the mean grain mass.  The values were chosen on poured packings of 40
and 1000 grains (measured: 40 grains settle in about 1400 steps, 1000 grains in about 3300,
with residual forces of 1e-8 g and 1e-4 g); the command's ``--help`` and ``pour.json`` state
them.

Examples
--------
>>> engine_settings()["kinetic_energy_per_grain_max"]
5e-13
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "CHECK_EVERY",
    "COLLISION_SLOP",
    "DAMPING",
    "DT",
    "GRAVITY",
    "ITERATIONS",
    "KE_MAX",
    "PISTON_GAP",
    "RESIDUAL_MAX",
    "WALL",
    "engine_settings",
]

DT = 1e-2
"""Time step, in ``sqrt(d/g)``: a grain falling from 50 d moves 0.1 d per step at most."""

ITERATIONS = 30
"""Impulse-solver iterations per step (pymunk's default 10 leaves the forces of a deep pile
unconverged; the impulses are warm-started across steps, so more iterations mostly speed up
settling)."""

COLLISION_SLOP = 1e-4
"""Overlap the engine allows, in d (pymunk's default, 0.1, is a tenth of a grain)."""

KE_MAX = 5e-13
"""Settling threshold: kinetic energy (translation and rotation, of the grains and the piston:
``m v^2/2 + I w^2/2``) per grain, in ``m g d``."""

RESIDUAL_MAX = 1e-2
"""Second settling condition: every body's residual force (its change of momentum over the
checked step over ``dt``) is at most this fraction of its own weight.  A grain or piston in
flight has 1; settled packings have 1e-7 (40 grains) to 1e-4 (1000 grains), measured."""

CHECK_EVERY = 50
"""Steps between two checks of the kinetic energy."""

DAMPING = 0.5
"""pymunk's damping between checks: the fraction of its velocity a body keeps per time unit
(the checked steps are undamped)."""

WALL = 1.0
"""Thickness of the floor's and walls' segments (their radius), in d: no grain tunnels."""

PISTON_GAP = 0.01
"""Gap between the piston and each wall, in d (smaller than any grain)."""

GRAVITY = 1.0
"""g, in d per time unit squared (forces divided by it are in g)."""


def engine_settings() -> dict[str, Any]:
    """The settings as a JSON-friendly record (``pour.json``)."""
    return {
        "engine": "pymunk (Chipmunk2D), rigid disks, Coulomb friction, no rolling resistance",
        "dt": DT,
        "iterations": ITERATIONS,
        "collision_slop": COLLISION_SLOP,
        "damping_between_checks": DAMPING,
        "gravity": GRAVITY,
        "kinetic_energy_per_grain_max": KE_MAX,
        "residual_force_max_per_weight": RESIDUAL_MAX,
        "check_every": CHECK_EVERY,
        "units": "d (mean diameter), g, time sqrt(d/g), energy m g d",
    }
