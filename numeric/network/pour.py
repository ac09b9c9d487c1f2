"""A 2D packing poured with a rigid-body engine (pymunk, i.e. Chipmunk2D), and the engine's forces.

Units: lengths in mean grain diameters ``d``, masses in g (a grain's mass is its area, density
1 per d^2, as the plain format's default), gravity ``g = 1`` along ``-y``, so that a force
divided by ``g`` is in g, as everywhere in the package, and time is in ``sqrt(d/g)``.

Grains are disks with radii uniform in ``[r (1 - p), r (1 + p)]`` (``r = 1/2``, ``p`` the
polydispersity), started at rest on a jittered grid above the floor of a box (floor and two
walls, static segments whose surfaces are the lines ``y = 0``, ``x = 0`` and ``x = width``)
and dropped.  An optional piston, a box free to move vertically only, lies on top and weighs
``load`` g, so that it presses on the packing with its load.  The engine steps by
:data:`DT` with the settings below until the kinetic energy per grain falls below
:data:`KE_MAX` (in ``m g d``, ``m`` the mean grain mass), checked every :data:`CHECK_EVERY`
steps once the grains have had the time to fall to the floor, and every body's residual force
(below) is at most :data:`~.settling.RESIDUAL_MAX` of its weight (a body in flight at the top
of a bounce has no kinetic energy, but its whole weight as residual), or until the step cap.

The engine's forces are read from its arbiters after the last step: each contact's
accumulated impulse over ``DT`` (in g), split along the normal ``n`` from grain ``i`` to the
other body and ``t = (-n_y, n_x)``, with the signs of :mod:`mumodel.numeric.network.statics`
(``N >= 0`` compressive, the force on grain ``i`` is ``-n N + t T``).  Between checks the engine
damps velocities (:data:`~.settling.DAMPING`, to settle sooner); the checked steps are undamped, and
then Chipmunk changes a body's velocity by gravity and the contact impulses only (no sleeping;
position corrections go through separate bias velocities), so every grain's balance is off
by exactly its change of momentum over the last step, ``m dv / dt`` and ``I dw / dt``:
:attr:`Pour.residual` holds it per grain, in the rows of :func:`~.statics.network_system`
(x, y, moment over the radius).

Examples
--------
>>> p = pour(PourSpec(grains=12, width=4.0, seed=1))
>>> p.settled, p.network.grains, [b.name for b in p.network.boundaries]
(True, 12, ['floor', 'left', 'right'])
>>> bool(abs(p.residual).max() < 1e-3)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk
from numpy.typing import NDArray

from mumodel.numeric.frozen import FrozenArrays
from mumodel.numeric.limits import RANGES, check_seed
from mumodel.numeric.network.packing import Boundary, Network
from mumodel.numeric.network.settling import (
    CHECK_EVERY,
    COLLISION_SLOP,
    DAMPING,
    DT,
    GRAVITY,
    ITERATIONS,
    KE_MAX,
    PISTON_GAP,
    RESIDUAL_MAX,
    WALL,
)

__all__ = ["Pour", "PourSpec", "pour"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class PourSpec:
    """What to pour (ranges: ``RANGES["pack"]`` of :mod:`mumodel.numeric.limits`).

    Attributes
    ----------
    grains : int
    width : float
        Inner width of the box, in mean diameters.
    polydispersity : float
        Relative spread ``p`` of the radii: uniform in ``[r (1 - p), r (1 + p)]``.
    mu : float
        Friction coefficient of every contact (grains, floor, walls, piston).
    seed : int
        Seed of the radii and the initial positions (the engine itself is deterministic).
    load : float or None
        The piston's load, g; None: no piston.
    max_steps : int
        Step cap.
    """

    grains: int
    width: float
    polydispersity: float = 0.2
    mu: float = 0.5
    seed: int = 0
    load: float | None = None
    max_steps: int = 200_000

    def __post_init__(self) -> None:
        table = RANGES["pack"]
        for name, attr in (("grains", "grains"), ("width", "width"),
                           ("polydispersity", "polydispersity"), ("mu", "mu"),
                           ("max-steps", "max_steps")):  # fmt: skip
            value = table[name].check(name, getattr(self, attr))
            object.__setattr__(self, attr, int(value) if table[name].integer else value)
        if self.load is not None:
            object.__setattr__(self, "load", table["load"].check("load", self.load))
        object.__setattr__(self, "seed", check_seed("seed", self.seed))


@dataclass(frozen=True)
class Pour(FrozenArrays):
    """A poured packing and the engine's forces on its contacts.

    Attributes
    ----------
    network : Network
        Grains, the boundaries ``floor``, ``left``, ``right`` (and ``piston``), and every
        contact of the engine's arbiters after the last step.
    normal, tangential : ndarray (C,)
        The engine's ``N`` and ``T`` per contact, g (module docstring).
    residual : ndarray (G, 3)
        Every grain's change of momentum over the last step divided by ``dt g``: the amount
        by which its x, y and moment (over the radius) balances are off, g.
    piston_residual : float
        The piston's change of momentum over the last step divided by ``dt g`` (0 without a
        piston): the amount by which its contacts' normal forces exceed its load, g.
    settled : bool
        Whether the kinetic energy fell below :data:`KE_MAX` before the step cap.
    steps : int
    kinetic_energy : float
        Per grain after the last step, in ``m g d``.
    """

    network: Network
    normal: Array
    tangential: Array
    residual: Array
    piston_residual: float
    settled: bool
    steps: int
    kinetic_energy: float


def _radii(spec: PourSpec, rng: np.random.Generator) -> Array:
    p = spec.polydispersity
    return np.asarray(0.5 * rng.uniform(1 - p, 1 + p, spec.grains), dtype=np.float64)


def _grid(spec: PourSpec, radius: Array, rng: np.random.Generator) -> Array:
    """Starting centres: rows of cells ``1.05 * 2 r_max`` wide, each grain jittered in its cell."""
    cell = 1.05 * 2 * 0.5 * (1 + spec.polydispersity)
    per_row = max(int(spec.width // cell), 1)
    k = np.arange(spec.grains)
    row, col = k // per_row, k % per_row
    slack = (cell - 2 * radius) / 2
    x = (col + 0.5) * cell + rng.uniform(-1, 1, spec.grains) * slack
    y = (row + 0.5) * cell + rng.uniform(-1, 1, spec.grains) * slack
    return np.asarray(
        np.c_[x + (spec.width - per_row * cell) / 2, y + 0.5 * cell], dtype=np.float64
    )


def _box(space: pymunk.Space, width: float, height: float, friction: float) -> list[pymunk.Shape]:
    """The floor, left and right walls, in that order."""
    static = space.static_body
    w = WALL
    segments = [
        ((-2 * w, -w), (width + 2 * w, -w)),  # floor: surface y = 0
        ((-w, -w), (-w, height)),  # left: surface x = 0
        ((width + w, -w), (width + w, height)),  # right: surface x = width
    ]
    out: list[pymunk.Shape] = []
    for a, b in segments:
        seg = pymunk.Segment(static, a, b, w)
        seg.friction = friction
        space.add(seg)
        out.append(seg)
    return out


def _piston(space: pymunk.Space, spec: PourSpec, top: float, friction: float) -> pymunk.Body:
    load = float(spec.load or 0.0)
    body = pymunk.Body(load, math.inf)
    half = spec.width / 2 - PISTON_GAP
    box = pymunk.Poly.create_box(body, (2 * half, 2 * WALL))
    box.friction = friction
    body.position = (spec.width / 2, top + WALL)

    centre = spec.width / 2

    def vertical_velocity(b: pymunk.Body, gravity: tuple[float, float], damping: float,
                          dt: float) -> None:  # fmt: skip
        pymunk.Body.update_velocity(b, gravity, damping, dt)
        b.velocity = (0.0, b.velocity.y)

    def vertical_position(b: pymunk.Body, dt: float) -> None:
        # the position correction moves bodies by bias velocities too: keep the piston centred
        pymunk.Body.update_position(b, dt)
        b.position = (centre, b.position.y)

    body.velocity_func = vertical_velocity
    body.position_func = vertical_position
    space.add(body, box)
    return body


def _kinetic(bodies: list[pymunk.Body]) -> float:
    # pymunk's (Chipmunk's) kinetic_energy is m v^2 + I w^2, twice the energy
    return 0.5 * float(sum(b.kinetic_energy for b in bodies))


def _state(bodies: list[pymunk.Body]) -> Array:
    return np.array([(b.velocity.x, b.velocity.y, b.angular_velocity) for b in bodies])


def pour(spec: PourSpec) -> Pour:
    """Pour ``spec`` (module docstring); deterministic for a given spec."""
    rng = np.random.default_rng(spec.seed)
    radius = _radii(spec, rng)
    xy0 = _grid(spec, radius, rng)
    mass = math.pi * radius**2
    friction = math.sqrt(spec.mu)  # Chipmunk multiplies the two shapes' coefficients
    space = pymunk.Space()
    space.gravity = (0.0, -GRAVITY)
    space.iterations = ITERATIONS
    space.collision_slop = COLLISION_SLOP
    space.damping = DAMPING
    top = float(np.max(xy0[:, 1] + radius)) + 0.5
    box = _box(space, spec.width, top + 4 * WALL + 10.0, friction)
    bodies: list[pymunk.Body] = []
    shapes: dict[pymunk.Shape, int] = {}
    for g in range(spec.grains):
        body = pymunk.Body(float(mass[g]), pymunk.moment_for_circle(float(mass[g]), 0.0,
                                                                    float(radius[g])))  # fmt: skip
        body.position = (float(xy0[g, 0]), float(xy0[g, 1]))
        circle = pymunk.Circle(body, float(radius[g]))
        circle.friction = friction
        space.add(body, circle)
        bodies.append(body)
        shapes[circle] = g
    piston = _piston(space, spec, top, friction) if spec.load is not None else None
    boundary_of = {shape: b for b, shape in enumerate(box)}
    if piston is not None:
        boundary_of[next(iter(piston.shapes))] = 3
    fall = math.sqrt(2 * top / GRAVITY) / DT  # steps a grain needs to fall to the floor
    unit = float(mass.mean()) * GRAVITY * 1.0  # m g d
    moment = np.array([b.moment for b in bodies])
    moving = [*bodies, *([piston] if piston is not None else [])]

    def measured() -> tuple[float, Array, float]:
        """One undamped step: the kinetic energy per grain after it and the residuals."""
        space.damping = 1.0
        before, piston_before = _state(bodies), _piston_velocity(piston)
        space.step(DT)
        delta = (_state(bodies) - before) / (DT * GRAVITY)
        residual = np.c_[mass[:, None] * delta[:, :2], moment * delta[:, 2] / radius]
        piston_residual = (
            0.0 if piston is None
            else float(piston.mass) * (_piston_velocity(piston) - piston_before) / (DT * GRAVITY)
        )  # fmt: skip
        space.damping = DAMPING
        return _kinetic(moving) / spec.grains / unit, residual, piston_residual

    steps, settled = 0, False
    while steps < spec.max_steps:
        last = steps == spec.max_steps - 1  # measured, for the report when not settled
        if last or (steps >= fall and steps % CHECK_EVERY == 0):
            ke, residual, piston_residual = measured()
            steps += 1
            held = float(np.max(np.abs(residual) / mass[:, None])) <= RESIDUAL_MAX and (
                piston is None or abs(piston_residual) <= RESIDUAL_MAX * float(piston.mass)
            )
            if ke < KE_MAX and held:
                settled = True
                break
        else:
            space.step(DT)
            steps += 1
    return _read_out(spec, bodies, radius, mass, shapes, boundary_of, piston,
                     (residual, piston_residual), settled, steps, ke)  # fmt: skip


def _piston_velocity(piston: pymunk.Body | None) -> float:
    return 0.0 if piston is None else float(piston.velocity.y)


def _boundaries(spec: PourSpec, piston: pymunk.Body | None) -> tuple[Boundary, ...]:
    w, mu = spec.width, spec.mu
    out = [
        Boundary((0.0, 0.0), (0.0, 1.0), mu, name="floor"),
        Boundary((0.0, 0.0), (1.0, 0.0), mu, name="left"),
        Boundary((w, 0.0), (-1.0, 0.0), mu, name="right"),
    ]
    if piston is not None:
        bottom = float(piston.position.y) - WALL
        out.append(Boundary((w / 2, bottom), (0.0, -1.0), mu, spec.load, name="piston"))
    return tuple(out)


def _read_out(
    spec: PourSpec,
    bodies: list[pymunk.Body],
    radius: Array,
    mass: Array,
    shapes: dict[pymunk.Shape, int],
    boundary_of: dict[pymunk.Shape, int],
    piston: pymunk.Body | None,
    residual: tuple[Array, float],
    settled: bool,
    steps: int,
    ke: float,
) -> Pour:
    xy = np.array([(b.position.x, b.position.y) for b in bodies])
    impulses: dict[tuple[int, int], tuple[float, float]] = {}
    for g, body in enumerate(bodies):

        def collect(arb: pymunk.Arbiter, g: int = g) -> None:
            other = arb.shapes[1]  # the first is this body's
            if not arb.contact_point_set.points:
                return
            j = shapes[other] if other in shapes else -1 - boundary_of[other]
            if 0 <= j < g:
                return  # the pair is read from the grain of the smaller index
            jx, jy = arb.total_impulse  # the impulse on this body (the arbiter's first shape)
            impulses[(g, j)] = (float(jx), float(jy))

        body.each_arbiter(collect)
    pairs = sorted(impulses, key=lambda p: (p[0], p[1] < 0, abs(p[1])))
    bounds = _boundaries(spec, piston)
    net = Network.build(
        [(float(xy[g, 0]), float(xy[g, 1]), float(radius[g]), float(mass[g]))
         for g in range(spec.grains)],
        bounds, pairs, mu=spec.mu,
    )  # fmt: skip
    n = net.normals() if net.contacts else np.zeros((0, 2))
    force = np.array([impulses[p] for p in pairs]).reshape(-1, 2) / (DT * GRAVITY)
    normal = -np.einsum("ij,ij->i", force, n)
    tangential = force[:, 0] * -n[:, 1] + force[:, 1] * n[:, 0]
    return Pour(net, normal, tangential, residual[0], residual[1], settled, steps, ke)
