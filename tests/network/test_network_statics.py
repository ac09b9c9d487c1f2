"""The statics of a contact network against the zigzag's own envelope and hand-solved packings."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from mumodel.numeric.envelope import Envelope, StaticProblem, envelope, self_stress
from mumodel.numeric.errors import DataError, InadmissibleError, ParameterError
from mumodel.numeric.network.ensemble import network_polytope
from mumodel.numeric.network.envelope import (
    BLOCKS,
    NetworkEnvelope,
    boundary_load,
    contact_normal,
    floor_boundary,
    network_envelope,
)
from mumodel.numeric.network.packing import Boundary, Network
from mumodel.numeric.network.pour import PourSpec, pour
from mumodel.numeric.network.statics import network_system
from mumodel.numeric.network.zigzag import zigzag_network, zigzag_rolling


def _assert_same_envelope(got: NetworkEnvelope, col: Envelope, load: float) -> None:
    """Same statuses; values to 1e-9 of the load, or of the value where a wedged maximum is
    far above it (the maxima where the column's is optimal)."""
    assert got.status_min == col.status_min
    assert got.status_max == col.status_max
    tol = 1e-9 * np.maximum(load, np.abs(col.lower))
    assert np.all(np.abs(got.lower - col.lower) <= tol)
    optimal = np.array([s == "optimal" for s in col.status_max])
    tol = 1e-9 * np.maximum(load, np.abs(col.upper))
    assert np.all(np.abs(got.upper - col.upper)[optimal] <= tol[optimal])


@pytest.mark.parametrize("cones", ["paper", "coulomb"])
@pytest.mark.parametrize("rolling", [0.0, 0.02, 0.1])
def test_the_zigzag_with_rolling_as_a_network_gives_the_columns_envelope(
    cones: str, rolling: float
) -> None:
    # independent paths: the column's couples C_i (lever r, one per contact and wall) in its
    # mirrored frames; the network's K_k (lever the reduced radius) from the generated
    # coefficients of one contact in the global frame
    # eight grains: the wedged maxima stay below the caps (the column caps N, the network
    # the weights of its cones' corners, so near the cap their statuses may differ)
    prob = StaticProblem.build(grains=8, mu_max=0.65, sigma_max=0.25, P0=80.8, cones=cones,
                               torque=True, rolling=rolling)  # fmt: skip
    col = envelope(prob)
    net = zigzag_network(prob)
    sys_ = network_system(net, True, zigzag_rolling(prob, net))
    assert sys_.size == 3 * net.contacts
    got = network_envelope(sys_, [contact_normal(net, k) for k in range(8)])
    _assert_same_envelope(got, col, net.load())


def test_rolling_widens_the_floor_load_envelope_of_a_network() -> None:
    prob = StaticProblem.build(grains=8, mu_max=0.4, sigma_max=0.2, cones="coulomb",
                               torque=True)  # fmt: skip
    net = zigzag_network(prob)
    widths = []
    for r in (None, 0.05, 0.2):
        env = network_envelope(network_system(net, True, r), [contact_normal(net, 7)])
        widths.append((float(env.lower[0]), float(env.upper[0])))
    assert widths[0][0] >= widths[1][0] >= widths[2][0]
    assert widths[0][1] <= widths[1][1] <= widths[2][1]
    assert widths[2][1] - widths[2][0] > widths[0][1] - widths[0][0]


def test_rolling_without_the_moment_balance_is_refused() -> None:
    net = zigzag_network(StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25))
    with pytest.raises(ParameterError, match="rolling needs the moment balance"):
        network_system(net, False, 0.1)
    with pytest.raises(ParameterError, match="rolling must lie in"):
        network_system(net, True, -0.1)


@pytest.mark.parametrize("cones", ["paper", "coulomb"])
@pytest.mark.parametrize("torque", [False, True])
def test_the_zigzag_as_a_network_gives_the_columns_envelope(cones: str, torque: bool) -> None:
    # an independent path: the column's envelope is built from its own per-grain rows in the
    # mirrored local frames, the network's from contact normals in one global frame
    prob = StaticProblem.build(grains=12, mu_max=0.65, sigma_max=0.25, P0=80.8, cones=cones,
                               torque=torque)  # fmt: skip
    col = envelope(prob)
    net = zigzag_network(prob)
    got = network_envelope(network_system(net, torque), [contact_normal(net, k) for k in range(12)])
    _assert_same_envelope(got, col, net.load())


def _disk_between_walls(mu_wall: float) -> Network:
    floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
    left = Boundary((-1.0, 0.0), (1.0, 0.0), mu_wall, name="left")
    right = Boundary((1.0, 0.0), (-1.0, 0.0), mu_wall, name="right")
    return Network.build([(0.0, 1.0, 1.0, 3.0)], [floor, left, right], [(0, -1), (0, -2), (0, -3)])


@pytest.mark.parametrize("torque", [False, True])
def test_a_disk_on_a_floor_between_frictionless_walls_loads_the_floor_with_its_weight(
    torque: bool,
) -> None:
    net = _disk_between_walls(0.0)
    env = network_envelope(network_system(net, torque), [boundary_load(net, floor_boundary(net))])
    assert env.lower[0] == pytest.approx(3.0, abs=1e-12)
    assert env.upper[0] == pytest.approx(3.0, abs=1e-12)


@pytest.mark.parametrize("torque", [False, True])
def test_walls_with_friction_can_carry_the_disk_or_press_it_down_without_limit(
    torque: bool,
) -> None:
    # by hand: N_left = N_right = s for any s >= 0, wall friction up to 0.4 s each, so the
    # floor load is 3 - 0.8 s at least (0 from s = 3.75 on) and 3 + 0.8 s at most (a ray)
    net = _disk_between_walls(0.4)
    env = network_envelope(network_system(net, torque), [boundary_load(net, 0)])
    assert env.lower[0] == pytest.approx(0.0, abs=1e-12)
    assert env.status_min == ("optimal",)
    assert env.status_max == ("unbounded",)
    assert math.isnan(env.upper[0])


def _pyramid(mu: float) -> Network:
    # two disks on the floor with a gap, one on top; sin = 0.6, cos = 0.8 at the top contacts
    h = math.sqrt(4.0 - 1.2**2)
    floor = Boundary((0.0, 0.0), (0.0, 1.0), mu, name="floor")
    left = Boundary((-2.2, 0.0), (1.0, 0.0), 0.0, name="left")
    right = Boundary((2.2, 0.0), (-1.0, 0.0), 0.0, name="right")
    grains = [(-1.2, 1.0, 1.0, 1.0), (1.2, 1.0, 1.0, 1.0), (0.0, 1.0 + h, 1.0, 1.0)]
    contacts = [(2, 0), (2, 1), (0, -1), (1, -1), (0, -2), (1, -3)]
    return Network.build(grains, [floor, left, right], contacts, mu=mu)


def test_a_frictionless_pyramid_is_isostatic_with_the_forces_by_hand() -> None:
    # top disk: 2 N cos = 1, N = 0.625; each bottom disk: floor 1 + 0.625 * 0.8 = 1.5, wall
    # 0.625 * 0.6 = 0.375: unique forces, an envelope of zero width
    net = _pyramid(0.0)
    sys_ = network_system(net, torque=True)
    env = network_envelope(sys_, [contact_normal(net, k) for k in range(net.contacts)])
    hand = [0.625, 0.625, 1.5, 1.5, 0.375, 0.375]
    assert env.lower == pytest.approx(hand, abs=1e-12)
    assert env.upper == pytest.approx(hand, abs=1e-12)
    assert sys_.size - sys_.rank() == 3  # 12 unknowns, 9 independent balances: the cones fix T = 0


def _scaled(net: Network, s: float) -> Network:
    """The same packing with every length times ``s``."""
    walls = tuple(
        Boundary((b.point[0] * s, b.point[1] * s), b.normal, b.mu, b.load, b.name)
        for b in net.boundaries
    )
    return Network(net.xy * s, net.radius * s, net.mass, walls, net.pair, net.mu, net.sense)


@pytest.mark.parametrize("scale", [1e-200, 1e-300, 1e90])
def test_the_pyramids_forces_by_hand_hold_at_any_length_scale(scale: float) -> None:
    # statics is free of a length unit; a contact normal from squared distances underflowed
    # at 1e-165 (the programme came back empty)
    net = _scaled(_pyramid(0.0), scale)
    env = network_envelope(network_system(net, torque=True), [contact_normal(net, 0)])
    assert env.lower[0] == pytest.approx(0.625, abs=1e-12)
    assert env.upper[0] == pytest.approx(0.625, abs=1e-12)


def test_the_rolling_envelope_does_not_depend_on_the_length_unit() -> None:
    # the couple lever r_i r_j / (r_i + r_j) lost digits to underflow at radii of 1e-160
    prob = StaticProblem.build(grains=8, mu_max=0.4, sigma_max=0.2, cones="coulomb",
                               torque=True)  # fmt: skip
    net = zigzag_network(prob)
    got = []
    for s in (1.0, 1e-160, 1e-300):
        small = _scaled(net, s)
        env = network_envelope(network_system(small, True, 0.05), [contact_normal(small, 7)])
        got.append((float(env.lower[0]), float(env.upper[0])))
    assert got[1] == pytest.approx(got[0], rel=1e-9)
    assert got[2] == pytest.approx(got[0], rel=1e-9)


def test_with_frictionless_walls_the_floor_carries_the_whole_weight_whatever_the_friction() -> None:
    net = _pyramid(0.5)
    env = network_envelope(network_system(net, torque=True), [boundary_load(net, 0)])
    assert env.lower[0] == pytest.approx(3.0, abs=1e-9)
    assert env.upper[0] == pytest.approx(3.0, abs=1e-9)


def test_a_disk_held_by_one_wall_only_is_refused_naming_the_grain() -> None:
    wall = Boundary((-1.0, 0.0), (1.0, 0.0), 0.5, name="left")
    net = Network.build([(0.0, 5.0, 1.0, 1.0)], [wall], [(0, -1)])
    with pytest.raises(InadmissibleError, match="grain 0 cannot be held by its contacts"):
        network_envelope(network_system(net), [contact_normal(net, 0)])


def test_a_loaded_piston_that_touches_no_grain_is_named_by_the_envelope_and_the_ensemble() -> None:
    floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
    walls = [Boundary((0.0, 0.0), (1.0, 0.0), 0.5, name="left"),
             Boundary((2.0, 0.0), (-1.0, 0.0), 0.5, name="right")]  # fmt: skip
    lid = Boundary((0.0, 10.0), (0.0, -1.0), 0.0, load=5.0, name="lid")  # far above the disk
    net = Network.build([(1.0, 1.0, 1.0, 1.0)], [floor, *walls, lid], [(0, -1), (0, -2), (0, -3)])
    needle = "boundary lid presses with a load of 5 g but touches no grain"
    with pytest.raises(InadmissibleError, match=needle):
        network_envelope(network_system(net), [boundary_load(net, 0)])
    with pytest.raises(InadmissibleError, match=needle):
        network_polytope(network_system(net))


def test_the_sparse_rows_are_the_symbolic_disk_balance_at_random_normals() -> None:
    import sympy as sp

    from mumodel.symbolic.model.disk import contact_force, contact_torque

    rng = np.random.default_rng(11)
    angles = rng.uniform(0, 2 * math.pi, 4)
    bounds = [Boundary((math.cos(a), 1 + math.sin(a)), (-math.cos(a), -math.sin(a)), 0.3)
              for a in angles]  # fmt: skip
    net = Network.build([(0.0, 1.0, 1.0, 1.0)], bounds, [(0, -1 - b) for b in range(4)])
    a = network_system(net, torque=True).a_eq.toarray()
    for k, ang in enumerate(angles):
        n = sp.Matrix([sp.cos(ang), sp.sin(ang)])
        for col, (nn, tt) in ((k, (1, 0)), (4 + k, (0, 1))):
            f = contact_force(n, sp.Integer(nn), sp.Integer(tt))
            want = [
                float(f[0]),
                float(f[1]),
                float(contact_torque(n, sp.Integer(nn), sp.Integer(tt))),
            ]
            assert a[:, col] == pytest.approx(want, abs=1e-12)


@pytest.mark.parametrize("torque", [False, True])
def test_the_envelopes_witnesses_are_admissible_and_attain_the_extremes(torque: bool) -> None:
    # checked against the constraints themselves, not against the solver's own report
    prob = StaticProblem.build(grains=8, mu_max=0.65, sigma_max=0.25, P0=80.8, cones="coulomb",
                               torque=torque)  # fmt: skip
    net = zigzag_network(prob)
    sys_ = network_system(net, torque)
    qs = [contact_normal(net, k) for k in range(8)]
    env = network_envelope(sys_, qs)
    rows = zip(qs, env.lower, env.upper, env.witness_min, env.witness_max, env.status_max,
               strict=True)  # fmt: skip
    for q, lo, hi, w_lo, w_hi, smax in rows:
        if smax == "unbounded":
            assert np.all(np.isnan(w_hi))
        for w, value in ((w_lo, lo), (w_hi, hi)):
            if np.isnan(value):
                continue
            # to 1e-9 of the load, or of the largest force where a wedged maximum is far above it
            tol = 1e-9 * max(net.load(), float(np.max(np.abs(w))))
            assert np.max(np.abs(sys_.a_eq @ w - sys_.b_eq)) <= tol
            assert np.all(sys_.a_ub @ w <= sys_.b_ub + tol)
            assert np.all(w >= sys_.lower - tol)
            assert float(q.cost @ w) == pytest.approx(value, abs=tol)


def test_the_envelope_is_the_same_bits_for_any_number_of_workers() -> None:
    # the quantities are swept in fixed blocks, each from a cold start, whatever the split
    # among workers: a warm start from another block's optimum ends on another vertex, whose
    # value differs in the last digits (and whose status may read at_most where it was optimal)
    prob = StaticProblem.build(grains=24, mu_max=0.65, sigma_max=0.25, P0=80.8, torque=True,
                               cones="coulomb")  # fmt: skip
    net = zigzag_network(prob)
    sys_ = network_system(net, torque=True)
    qs = [contact_normal(net, k) for k in range(net.contacts)]
    assert len(qs) >= 2 * BLOCKS  # every block holds several quantities
    one = network_envelope(sys_, qs)
    for workers in (2, 3):
        other = network_envelope(sys_, qs, workers=workers)
        assert other.status_min == one.status_min
        assert other.status_max == one.status_max
        for f in ("lower", "upper", "witness_min", "witness_max"):
            assert np.array_equal(getattr(other, f), getattr(one, f), equal_nan=True), f


def test_a_wedge_below_the_solvers_tolerance_is_not_taken_for_a_ray() -> None:
    # the forces of this wedge grow by about five per grain: HiGHS accepts a "ray" whose top
    # end is below its absolute tolerance; the column's own ray search (an independent path,
    # its recession cone in its frames) finds none
    prob = StaticProblem.build(grains=10, mu_max=0.65, sigma_max=0.25, P0=80.8,
                               cones="coulomb", torque=True, rolling=0.02)  # fmt: skip
    assert not self_stress(prob)[0].any()
    net = zigzag_network(prob)
    env = network_envelope(network_system(net, True, zigzag_rolling(prob, net)),
                           [contact_normal(net, 9)])  # fmt: skip
    assert env.status_max == ("at_least",)
    assert np.isfinite(env.upper[0])


@pytest.mark.parametrize("cones", ["paper", "coulomb"])
def test_the_interior_point_of_large_networks_gives_the_columns_envelope(
    cones: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    # large networks solve every programme by the interior point without crossover; forced
    # here on a small one, it must still give the column's envelope (its own rows, simplex)
    import mumodel.numeric.network.envelope as network_envelope_module

    monkeypatch.setattr(network_envelope_module, "INTERIOR_CONTACTS", 0)
    prob = StaticProblem.build(grains=8, mu_max=0.65, sigma_max=0.25, P0=80.8, cones=cones,
                               torque=True, rolling=0.02)  # fmt: skip
    col = envelope(prob)
    net = zigzag_network(prob)
    sys_ = network_system(net, True, zigzag_rolling(prob, net))
    got = network_envelope(sys_, [contact_normal(net, k) for k in range(8)])
    _assert_same_envelope(got, col, net.load())


def _disk_under_a_piston(mass: float, load: float) -> Network:
    """One disk of radius 1 on a floor, under a loaded piston resting on it."""
    floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
    lid = Boundary((0.0, 2.0), (0.0, -1.0), 0.5, load=load, name="lid")
    return Network.build([(0.0, 1.0, 1.0, mass)], [floor, lid], [(0, -1), (0, -2)])


def _programmes(net: Network) -> None:
    """Run both programmes over ``net``: its floor load's envelope and its polytope."""
    from mumodel.numeric.network.ensemble import network_polytope

    sys_ = network_system(net)
    network_envelope(sys_, [boundary_load(net, 0)])
    network_polytope(sys_, force_cap=10 * net.load())


def test_a_packing_too_light_for_its_pistons_is_refused_by_the_programmes() -> None:
    """The programmes do not resolve a weight below 1e-12 of the loads (as for the column's
    overweight), nor loads beyond the envelope's range; the balances are still built."""
    _programmes(_disk_under_a_piston(1.0, 1e11))  # a weight of 1e-11 of the load is held
    for net, needle in (
        (_disk_under_a_piston(1.0, 1e13), r"must be at least 1e-12 of the pistons' loads"),
        (_disk_under_a_piston(1e290, 1e295), r"must add up to at most 1e\+294 g"),
    ):
        assert network_system(net).rank() == 3  # x: the two T; y: the two N; the lid's N
        with pytest.raises(DataError, match=needle):
            network_envelope(network_system(net), [boundary_load(net, 0)])
        with pytest.raises(DataError, match=needle):
            _programmes(net)


def test_a_grain_lighter_than_the_programmes_resolve_is_refused() -> None:
    with pytest.raises(DataError, match=r"grain 0: mass must lie in \[1e-300, 1e\+300\] g"):
        _disk_under_a_piston(1e-320, 0.0)


def test_a_fixed_quantitys_minimum_is_not_above_its_maximum() -> None:
    # frictionless grains fix every force; the two programmes of a quantity then agree to
    # rounding, and several of this pour's came back with the minimum an ulp above the maximum
    net = pour(PourSpec(grains=20, width=4.0, mu=0.0, load=0.01, seed=3)).network
    qs = [contact_normal(net, k) for k in range(net.contacts)]
    env = network_envelope(network_system(net), qs)
    assert np.all(env.lower <= env.upper)
    assert np.all(env.upper - env.lower <= 1e-12 * net.load())
    for q, lo, hi, w_lo, w_hi in zip(qs, env.lower, env.upper, env.witness_min,
                                     env.witness_max, strict=True):  # fmt: skip
        assert q.cost @ w_lo[: q.cost.size] == pytest.approx(lo, rel=1e-12)
        assert q.cost @ w_hi[: q.cost.size] == pytest.approx(hi, rel=1e-12)


def test_a_zero_bound_is_shown_as_0_not_minus_0() -> None:
    # a disk in a corner with the moment balance: the wall's load is pinned at 0, and a
    # maximum of -0.0 came out of the programme's sign flip
    floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
    wall = Boundary((0.0, 0.0), (1.0, 0.0), 0.5, name="left")
    net = Network.build([(1.0, 1.0, 1.0, 1.0)], [floor, wall], [(0, -1), (0, -2)])
    env = network_envelope(network_system(net, torque=True), [boundary_load(net, 1)])
    assert env.upper[0] == 0.0
    assert math.copysign(1.0, env.upper[0]) == 1.0


def test_grains_whose_masses_span_more_than_the_programmes_resolve_are_refused_by_them() -> None:
    from mumodel.numeric.errors import DataError
    from mumodel.numeric.limits import NETWORK_MASS_RATIO_MAX
    from mumodel.numeric.network.packing import Boundary, Network

    walls = (Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor"),)
    pair = np.array([[0, -1], [1, -1]])

    def net(heavy: float) -> Network:
        return Network(np.array([[1.0, 1.0], [3.0, 1.0]]), np.ones(2), np.array([1.0, heavy]),
                       walls, pair, np.full(2, 0.5), np.zeros(2, dtype=np.intp))  # fmt: skip

    _programmes(net(NETWORK_MASS_RATIO_MAX))  # at the bound: taken
    spread = net(2 * NETWORK_MASS_RATIO_MAX)
    assert network_system(spread).rank() == 4  # each grain's N and T: no bound needed
    with pytest.raises(DataError, match=r"masses must lie within a factor 1e\+06 of each other"):
        _programmes(spread)


@pytest.mark.parametrize(
    ("change", "needle"),
    [
        ({"pair": np.array([[0, 0]])}, "contact 0 = (0, 0) must join a grain index in [0, 2)"),
        ({"pair": np.array([[0, 7]])}, "contact 0 = (0, 7) must join"),
        ({"pair": np.array([[0, -9]])}, "contact 0 = (0, -9) must join"),
        ({"radius": np.array([1.0, 0.0])}, "the radius of grain index 1 must be > 0"),
        ({"sense": np.array([5])}, "sense of contact 0 must be -1, 0 or 1 (got 5)"),
        ({"sense": np.array(["a"])}, "sense must hold integers"),
        ({"mu": np.array([0.5, 0.5])}, "pair must be (C, 2), mu and sense (C,)"),
        ({"mass": np.array(["1", "1"])}, "mass must hold numbers"),
    ],
)
def test_a_network_built_in_python_is_checked_like_a_file(
    change: dict[str, Any], needle: str
) -> None:
    """Self-contacts (a NaN normal), indices past the grains or the boundaries (an
    IndexError deep in an envelope), a zero radius and senses that are not -1, 0, 1 were
    accepted."""
    import re

    from mumodel.numeric.errors import DataError
    from mumodel.numeric.network.packing import Boundary, Network

    fields: dict[str, Any] = {
        "xy": np.array([[1.0, 1.0], [3.0, 1.0]]), "radius": np.ones(2), "mass": np.ones(2),
        "boundaries": (Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor"),),
        "pair": np.array([[0, 1]]), "mu": np.array([0.5]), "sense": np.zeros(1, dtype=np.intp),
    }  # fmt: skip
    Network(**fields)  # as given: taken
    with pytest.raises(DataError, match=re.escape(needle)):
        Network(**{**fields, **change})


@pytest.mark.parametrize(
    ("change", "needle"),
    [
        ({"mu": "0.5"}, "boundary ?: mu must be a number (got '0.5')"),
        ({"mu": True}, "boundary ?: mu must be a number (got True)"),
        ({"load": "5"}, "boundary ?: load must be a number (got '5')"),
        ({"normal": (0, 1, 0)}, "boundary ?: normal must be two numbers (got (0, 1, 0))"),
        ({"mu": 10**400}, "beyond the floats"),
    ],
)
def test_a_boundary_takes_numbers_only(change: dict[str, Any], needle: str) -> None:
    import re

    from mumodel.numeric.errors import DataError
    from mumodel.numeric.network.packing import Boundary

    with pytest.raises(DataError, match=re.escape(needle)):
        Boundary(**{"point": (0, 0), "normal": (0, 1), "mu": 0.5, **change})
