"""The force network ensemble of a packing: admissible draws, the column as a special case."""

from __future__ import annotations

import numpy as np
import pytest

from mumodel.numeric.envelope import StaticProblem
from mumodel.numeric.errors import InadmissibleError
from mumodel.numeric.network.ensemble import network_polytope, sample_network
from mumodel.numeric.network.envelope import boundary_load, floor_boundary, network_envelope
from mumodel.numeric.network.packing import Boundary, Network
from mumodel.numeric.network.statics import network_system
from mumodel.numeric.network.zigzag import zigzag_network
from mumodel.numeric.sampling.fne import force_polytope, sample
from mumodel.numeric.sampling.run import RunSpec


def test_the_zigzag_networks_ensemble_is_the_columns_in_law() -> None:
    # the network's (N, T) are a signed permutation of the column's (P, F, N, W, F_top): the
    # same flat measure built by an independent path (global frame, generic assembly)
    prob = StaticProblem.build(grains=4, mu_max=0.65, sigma_max=0.25, P0=20.0)
    col = sample(force_polytope(prob), RunSpec(chains=4, samples=1500, seed=1))
    net = zigzag_network(prob)
    run = sample_network(network_polytope(network_system(net)), RunSpec(chains=4, samples=1500,
                                                                         seed=2))  # fmt: skip
    assert run.contacts is not None
    got = {int(k): j for j, k in enumerate(run.contact_index)}
    for i in range(4):
        a_mean, a_se = col.summary.mean[i], col.summary.mean_mcse[i]
        b_mean, b_se = run.contacts.mean[got[i]], run.contacts.mean_mcse[got[i]]
        assert abs(a_mean - b_mean) <= 4 * np.hypot(a_se, b_se)


def test_every_draw_is_admissible_and_the_floor_load_inside_its_envelope() -> None:
    floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
    walls = [Boundary((-1.0, 0.0), (1.0, 0.0), 0.3, name="left"),
             Boundary((3.0, 0.0), (-1.0, 0.0), 0.3, name="right")]  # fmt: skip
    net = Network.build([(0.0, 1.0, 1.0, 1.0), (2.0, 1.0, 1.0, 2.0), (1.0, 2.7, 1.0, 1.0)],
                        [floor, *walls], [(0, 1), (0, -1), (1, -1), (0, -2), (1, -3), (2, 0),
                                          (2, 1)], mu=0.4)  # fmt: skip
    sys_ = network_system(net, torque=True)
    npol = network_polytope(sys_, force_cap=50.0)
    run = sample_network(npol, RunSpec(chains=4, samples=400, seed=3))
    x = run.draws.reshape(-1, sys_.size)
    eq, excess = npol.polytope.violation(x / npol.load)
    assert float(eq.max()) <= 1e-9
    assert float(excess.max()) <= 1e-9
    env = network_envelope(sys_, [boundary_load(net, floor_boundary(net))])
    floor_load = x[:, net.boundary_contacts(0)].sum(axis=1)
    assert env.status_max == ("optimal",)  # the moment balances bound it here
    assert np.all(floor_load >= env.lower[0] - 1e-9)
    assert np.all(floor_load <= env.upper[0] + 1e-9)
    # the quantities the run waits for, by name (no "inf" printed as if it were a value)
    assert list(run.names) == [
        "floor load",
        "fraction of f in [0, 0.5)",
        "fraction of f in [0.5, 1)",
        "fraction of f in [1, 1.5)",
        "fraction of f >= 1.5",
    ]


def test_the_ensemble_does_not_depend_on_the_unit_of_mass() -> None:
    # a disk in a corner, with friction at both: its floor load varies over the polytope
    # (from 0.8 to 4/3 of its weight) whatever the weight is in g
    floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
    wall = Boundary((0.0, 0.0), (1.0, 0.0), 0.5, name="left")
    runs = []
    for mass in (1.0, 1e-15, 1e-250):
        net = Network.build([(1.0, 1.0, 1.0, mass)], [floor, wall], [(0, -1), (0, -2)])
        npol = network_polytope(network_system(net))
        runs.append((mass, sample_network(npol, RunSpec(chains=4, samples=100, seed=5))))
    one = runs[0][1]
    for mass, run in runs:
        assert run.names == ("floor load",)
        assert run.fixed == ()
        np.testing.assert_allclose(run.draws / mass, one.draws, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("cap", [None, 100.0])
def test_a_packing_nothing_can_hold_is_inadmissible_not_unbounded(cap: float | None) -> None:
    """Two grains between frictionless walls, off the floor: no force configuration holds
    them. The empty set's cones admit rays, which the sampler took for an unbounded set
    (and asked for a cap that no value could satisfy)."""
    walls = (
        Boundary((0.0, 0.0), (0.0, 1.0), 0.0, name="floor"),
        Boundary((0.0, 0.0), (1.0, 0.0), 0.0, name="left"),
        Boundary((4.0, 0.0), (-1.0, 0.0), 0.0, name="right"),
    )
    net = Network(
        np.array([[1.0, 5.0], [3.0, 5.0]]), np.ones(2), np.ones(2), walls,
        np.array([[0, 1], [0, -2], [1, -3]]), np.zeros(3), np.zeros(3, dtype=np.intp),
    )  # fmt: skip
    with pytest.raises(InadmissibleError, match="no admissible force configuration holds"):
        network_polytope(network_system(net), force_cap=cap)
    with pytest.raises(InadmissibleError, match="no admissible force configuration holds"):
        network_envelope(network_system(net), [boundary_load(net, 1)])
