"""Poured packings: the engine's forces are data checked against our balances, cones and envelope.

The engine (pymunk) and our statics are independent paths: the engine integrates impulses on
rigid bodies; :func:`network_system` writes the balances from the contact geometry.  Chipmunk
changes a body's velocity by gravity and the contact impulses only (no damping on the measured
step, no sleeping, position corrections through separate bias velocities), so each grain's
balance must be off by exactly its change of momentum over the last step (``Pour.residual``,
from the bodies' velocities, not from the impulses): that identity holds to rounding, and the
residuals themselves must be small for a settled packing (the tolerance of the checks below).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from mumodel.numeric.errors import ParameterError
from mumodel.numeric.network.engine_forces import engine_forces, write_engine_forces
from mumodel.numeric.network.envelope import boundary_load, floor_boundary, network_envelope
from mumodel.numeric.network.packing import Network
from mumodel.numeric.network.plain import read_plain, write_plain
from mumodel.numeric.network.pour import Pour, PourSpec, pour
from mumodel.numeric.network.settling import DT, KE_MAX
from mumodel.numeric.network.statics import network_system

SETTLED_RESIDUAL = 1e-4
"""Largest residual force of a settled small packing, in units of the mean grain weight: the
engine settles 40 grains to about 1.4e-8 of it (measured, KE per grain below 5e-13 m g d); a
sign or scale slip in reading the impulses gives residuals of order 1."""


@pytest.fixture(scope="module")
def poured() -> Pour:
    return pour(PourSpec(grains=40, width=6.0, polydispersity=0.2, mu=0.5, seed=3))


@pytest.fixture(scope="module")
def pressed() -> Pour:
    return pour(PourSpec(grains=16, width=4.0, mu=0.4, seed=5, load=20.0))


def _through_files(p: Pour, folder: Path) -> tuple[Network, np.ndarray]:
    write_plain(p.network, folder)
    write_engine_forces(p.network, p.normal, p.tangential, folder / "engine_forces.csv")
    net = read_plain(folder).network
    x = engine_forces(folder, net)
    assert x is not None
    return net, x


def test_a_single_grain_on_the_floor_carries_its_weight() -> None:
    p = pour(PourSpec(grains=1, width=3.0, polydispersity=0.0, mu=0.5, seed=0))
    assert p.settled
    assert p.network.pair.tolist() == [[0, -1]]  # the floor only
    weight = math.pi * 0.5**2  # a disk of diameter 1, mass = area
    assert p.normal[0] == pytest.approx(weight, rel=1e-9)
    assert abs(p.tangential[0]) <= 1e-9 * weight


def test_the_same_seed_gives_the_same_packing_bit_for_bit() -> None:
    spec = PourSpec(grains=25, width=5.0, seed=11)
    a, b = pour(spec), pour(spec)
    assert a.steps == b.steps
    assert np.array_equal(a.network.xy, b.network.xy)
    assert np.array_equal(a.network.pair, b.network.pair)
    assert np.array_equal(a.normal, b.normal)
    assert np.array_equal(a.tangential, b.tangential)
    c = pour(PourSpec(grains=25, width=5.0, seed=12))
    assert not np.array_equal(a.network.radius, c.network.radius)


@pytest.mark.parametrize("torque", [False, True])
def test_the_engines_forces_balance_every_grain_to_its_residual_acceleration(
    poured: Pour, torque: bool, tmp_path: Path
) -> None:
    assert poured.settled
    assert poured.kinetic_energy < KE_MAX
    net, x = _through_files(poured, tmp_path)
    sys_ = network_system(net, torque)
    gap = sys_.a_eq @ x - sys_.b_eq
    G = poured.network.grains
    rows = [poured.residual[:, 0], poured.residual[:, 1]] + (
        [poured.residual[:, 2]] if torque else []
    )
    expected = np.concatenate(rows)
    weight = float(poured.network.mass.mean())
    # the identity: to rounding of the largest force (sums of a few forces of a few g)
    assert np.max(np.abs(gap - expected)) <= 1e-12 * float(np.max(x[: net.contacts])) * 10
    # settled: the residual is small against a grain's weight
    assert np.max(np.abs(gap)) <= SETTLED_RESIDUAL * weight
    assert gap.size == (3 if torque else 2) * G


def test_the_engines_forces_lie_in_our_cones(poured: Pour) -> None:
    net = poured.network
    scale = 1e-12 * float(np.max(poured.normal))
    assert np.all(poured.normal >= -scale)
    assert np.all(np.abs(poured.tangential) <= net.mu * poured.normal + scale)
    sys_ = network_system(net)
    x = np.r_[poured.normal, poured.tangential]
    assert np.all(sys_.a_ub @ x <= sys_.b_ub + scale)


@pytest.mark.parametrize("torque", [False, True])
def test_the_engines_floor_load_lies_inside_the_envelope(
    poured: Pour, torque: bool, tmp_path: Path
) -> None:
    net, x = _through_files(poured, tmp_path)
    floor = floor_boundary(net)
    q = boundary_load(net, floor)
    env = network_envelope(network_system(net, torque), [q])
    load = float(q.cost @ x)
    # the engine's forces are off balance by its residuals: allow their sum (the most by which
    # the global vertical balance, hence the floor load, can differ from a balanced one)
    tol = float(np.abs(poured.residual).sum()) + 1e-9 * net.load()
    assert env.lower[0] - tol <= load
    if env.status_max[0] != "unbounded":
        assert load <= env.upper[0] + tol
    assert env.lower[0] < load  # strictly inside: the packing is indeterminate


def test_a_piston_presses_with_its_load(pressed: Pour, tmp_path: Path) -> None:
    assert pressed.settled
    net, x = _through_files(pressed, tmp_path)
    assert [b.name for b in net.boundaries] == ["floor", "left", "right", "piston"]
    sys_ = network_system(net, torque=True)
    gap = sys_.a_eq @ x - sys_.b_eq
    assert gap[-1] == pytest.approx(pressed.piston_residual, abs=1e-9 * 20.0)
    assert abs(gap[-1]) <= SETTLED_RESIDUAL * 20.0
    assert np.max(np.abs(gap[:-1])) <= SETTLED_RESIDUAL * 20.0


def test_a_heavy_piston_on_few_grains_is_settled_only_once_it_rests_on_them() -> None:
    # a 250 g piston bounces off 3 grains at rest: without the residual condition the grains'
    # zero kinetic energy ended the pour with the piston in the air
    p = pour(PourSpec(grains=3, width=10.0, mu=10.0, seed=0, load=250.0))
    assert p.settled
    net = p.network
    assert net.boundary_contacts(3).size > 0
    assert net.boundary_contacts(1).size == net.boundary_contacts(2).size == 0  # no wall
    floor = float(p.normal[net.boundary_contacts(0)].sum())
    # the floor carries the piston and the grains, but for what the bodies' residuals leave
    off = abs(p.piston_residual) + float(np.abs(p.residual[:, 1]).sum()) + 1e-9 * 250.0
    assert abs(floor - (250.0 + float(net.mass.sum()))) <= off
    assert off <= 1e-5 * 250.0


def test_the_step_cap_leaves_the_packing_unsettled() -> None:
    p = pour(PourSpec(grains=20, width=4.0, max_steps=100))
    assert not p.settled
    assert p.steps == 100  # the cap, its last step measured for the residuals
    assert np.max(np.abs(p.residual)) > SETTLED_RESIDUAL  # still falling


@pytest.mark.parametrize(
    ("field", "value", "needle"),
    [
        ("grains", 0, "grains must lie in 1 to"),
        ("width", 1.0, "width must lie in [2, 1000] mean diameters"),
        ("polydispersity", 0.6, "polydispersity must lie in [0, 0.5]"),
        ("mu", -0.1, "mu must lie in [0, 10]"),
        ("load", 0.0, "load must lie in [0.01, 250] g"),
    ],
)
def test_a_spec_outside_its_ranges_is_refused(field: str, value: float, needle: str) -> None:
    kwargs: dict[str, object] = {"grains": 10, "width": 4.0, field: value}
    with pytest.raises(ParameterError, match=None) as info:
        PourSpec(**kwargs)  # type: ignore[arg-type]
    assert needle in str(info.value)


def test_the_kinetic_energy_is_half_m_v_squared() -> None:
    # one undamped step from rest: v = g dt, so the energy per grain is (g dt)^2 / 2 in
    # units of m g d (g = d = 1)
    poured = pour(PourSpec(grains=1, width=2, max_steps=1))
    assert poured.kinetic_energy == pytest.approx(0.5 * DT**2, rel=1e-9)


def test_no_minimum_normal_force_is_negative() -> None:
    """A normal force is >= 0 by its bounds; HiGHS's optimum may round a few 1e-9 below 0
    (this packing gave -2.8e-9 at one wall contact): the envelope puts it back on 0."""
    from mumodel.numeric.network.envelope import contact_normal

    net = pour(PourSpec(grains=30, width=6.0, seed=1)).network
    env = network_envelope(
        network_system(net), [contact_normal(net, k) for k in range(net.contacts)]
    )
    assert float(env.lower.min()) >= 0.0
