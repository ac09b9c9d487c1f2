"""Packings and results as a notebook keeps them: read-only arrays, short reprs, JSON."""

from __future__ import annotations

import json
import re
from typing import Any

import numpy as np
import pytest

from mumodel.numeric import Packing, solve
from mumodel.numeric.torque import solve_torque


def test_a_packing_cannot_be_changed_in_place_after_it_was_validated() -> None:
    p = Packing.homogeneous(grains=4, mu=0.5, sigma=0.2)
    with pytest.raises(ValueError, match="read-only"):
        p.sigma[0, 2] = float("nan")  # would have bypassed the validation
    with pytest.raises(ValueError, match="read-only"):
        p.top(2).mu[0, 0] = 0.9  # a view of it


def test_a_result_does_not_change_when_its_packing_or_its_arrays_are_written() -> None:
    mu = np.full(4, 0.5)
    p = Packing.from_arrays(mu=mu, sigma=0.2)
    r = solve(p)
    before = r.filled_mass.copy()
    mu[:] = 0.9  # the caller's array: copied when the packing was made
    with pytest.raises(ValueError, match="read-only"):
        p.m[:] = 1000.0
    with pytest.raises(ValueError, match="read-only"):
        r.P[0, 0] = 0.0
    assert np.array_equal(r.filled_mass, before)
    assert np.array_equal(solve(p).P, r.P)


@pytest.mark.parametrize("make", [solve, solve_torque])
def test_a_results_derived_arrays_cannot_be_changed_in_place(make: object) -> None:
    """They are computed once and kept: an edit of one stuck for every later read."""
    r = make(Packing.homogeneous(grains=5, mu=0.5, sigma=0.2, P0=3.0))  # type: ignore[operator]
    derived = {
        "vertical": r.apparent_mass("vertical"),
        "P_prev": r.P_prev,
        "F_prev": r.F_prev,
        "filled_mass": r.filled_mass,
        "implied_mu": r.implied_mu,
        "moment_residual": r.moment_residual,
        **{f"residuals[{k}]": a for k, a in enumerate(r.residuals)},
    }
    for name, a in derived.items():
        with pytest.raises(ValueError, match="read-only"):
            a[0, 0] = 1e9
        assert np.all(a != 1e9), name


@pytest.mark.parametrize("make", [solve, solve_torque])
def test_the_repr_of_a_long_column_is_short(make: object) -> None:
    p = Packing.homogeneous(grains=10_000, mu=0.5, sigma=0.2)
    r = make(p)  # type: ignore[operator]
    assert len(repr(p)) < 400
    assert len(repr(r)) < 600
    assert "<array 1x10000 float64>" in repr(r)


def test_a_models_forces_are_json_without_nan() -> None:
    d = solve(Packing.homogeneous(grains=3, mu=0.5, sigma=0.2)).as_dict()
    assert d["residual"] is None  # no programme checked a model's forces
    json.dumps(d, allow_nan=False)


def test_a_kj_curve_keeps_its_own_copy_of_the_inputs() -> None:
    from mumodel.numeric.janssen import kj_curve

    mu = np.array([0.65])
    c = kj_curve(mu, [0.25])
    mu[0] = 0.1
    assert c.mu.tolist() == [0.65]  # its k_J is the one of 0.65
    with pytest.raises(ValueError, match="read-only"):
        c.kJ_paper[0, 0] = 0.0


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (([0.65], [5e-324]), "the Janssen lengths d/(2 mu_w k_J) must stay below 1e+300 d"),
        ((np.zeros(3000), np.full(1000, 0.1)), "give 3000000 pairs; at most 2000000"),
    ],
)
def test_a_kj_curve_refuses_what_would_be_infinite_or_too_large(
    args: tuple[object, ...], needle: str
) -> None:
    """The command line's checks hold in the library: a length of inf came back, and 3e9
    pairs asked NumPy for 74 GiB."""
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.janssen import kj_curve

    with pytest.raises(ParameterError, match=re.escape(needle)):
        kj_curve(*args)  # type: ignore[arg-type]


def test_the_reprs_of_envelopes_samples_and_figures_are_short() -> None:
    """A notebook cell ending in one shows shapes, not every number (an envelope of 1100
    grains printed 25 000 characters, a figure's data 92 000)."""
    from mumodel.numeric.envelope import StaticProblem, envelope
    from mumodel.numeric.figures import FigureOptions, figure_data
    from mumodel.numeric.sampling.fne import force_polytope, sample
    from mumodel.numeric.sampling.run import RunSpec

    env = envelope(StaticProblem.build(grains=50, mu_max=0.65, sigma_max=0.25))
    assert "status_min=<tuple of 50>" in repr(env)
    fp = force_polytope(StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25))
    run = sample(fp, RunSpec(samples=50))
    fig = figure_data("fig3", FigureOptions())
    for shown in (env, fp, run, fig):
        assert len(repr(shown)) < 1000, type(shown).__name__


def test_the_reprs_of_pours_curves_fits_and_summaries_are_short() -> None:
    """Every result class on the read-only base gets the short repr: a pour of 300 grains
    printed 36 000 characters, a measured curve of 900 points 20 000, its Janssen fit 13 000."""
    from mumodel.numeric.experiments import fig4_curves
    from mumodel.numeric.fit import MeasuredCurve
    from mumodel.numeric.fit.janssen import fit_janssen
    from mumodel.numeric.frozen import FrozenArrays
    from mumodel.numeric.network.pour import PourSpec, pour

    z = np.linspace(1.0, 900.0, 900)
    y = 30 * (1 - np.exp(-z / 100))
    shown = [
        pour(PourSpec(grains=40, width=6.0, seed=3)),
        MeasuredCurve(z, y, None, "data.csv"),
        fit_janssen(z, y, None),
        *fig4_curves(),
    ]
    for result in shown:
        assert len(repr(result)) < 600, (type(result).__name__, len(repr(result)))
    assert "<array 900 float64>" in repr(shown[1])

    class Plain(FrozenArrays):  # (a subclass's own repr stays its own)
        def __repr__(self) -> str:
            return "mine"

    assert repr(Plain()) == "mine"

    class Undecorated(FrozenArrays):  # (no dataclass: the default repr, not a TypeError)
        pass

    assert repr(Undecorated()).startswith("<")


def test_packings_and_results_compare_by_identity_and_hash() -> None:
    """A field-wise == of arrays raised NumPy's 'truth value is ambiguous' (and hash a
    TypeError): they are the same object or not; compare their arrays for their values."""
    p = Packing.homogeneous(grains=3, mu=0.5, sigma=0.2)
    assert p == p
    assert p != Packing.homogeneous(grains=3, mu=0.5, sigma=0.2)
    assert len({p, solve(p)}) == 2


@pytest.mark.parametrize("protocol", [4, 5])
def test_arrays_stay_read_only_through_pickle(protocol: int) -> None:
    """Workers send results back pickled (protocol 4 by default in multiprocessing, which
    gave the arrays back writeable; unpickling does not call __post_init__)."""
    import pickle

    from mumodel.numeric.envelope import StaticProblem, envelope
    from mumodel.numeric.janssen import kj_curve
    from mumodel.numeric.network.packing import Boundary, Network

    p = Packing.homogeneous(grains=3, mu=0.5, sigma=0.2)
    net = Network.build([(1.0, 1.0, 1.0, 1.0)], [Boundary((0.0, 0.0), (0.0, 1.0), 0.5)],
                        [(0, -1)])  # fmt: skip
    profile = solve(p)
    _ = profile.vertical, profile.residuals  # derived arrays, kept with the result
    env = envelope(StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25))
    cases = [(p, "mu"), (profile, "P"), (profile, "vertical"), (kj_curve([0.5], [0.2]),
             "kJ_paper"), (net, "xy"), (net, "pair"), (env, "lower")]  # fmt: skip
    for obj, name in cases:
        back = pickle.loads(pickle.dumps(obj, protocol=protocol))
        assert not getattr(back, name).flags.writeable, f"{type(obj).__name__}.{name}"
        assert np.array_equal(getattr(back, name), getattr(obj, name))
    back = pickle.loads(pickle.dumps(profile, protocol=protocol))
    assert not any(a.flags.writeable for a in back.residuals)


def test_envelopes_ensembles_curves_and_fits_hold_read_only_arrays() -> None:
    """Each was writeable, so a notebook's edit of one changed what later cells read."""
    import dataclasses

    from mumodel.numeric.ensemble import EnsembleSpec, run_ensemble
    from mumodel.numeric.envelope import StaticProblem, envelope
    from mumodel.numeric.experiments import profile_curve
    from mumodel.numeric.fit import FitSetup, MeasuredCurve, fit_curve
    from mumodel.numeric.network.envelope import boundary_load, network_envelope
    from mumodel.numeric.network.packing import Boundary, Network
    from mumodel.numeric.network.statics import network_system

    floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
    wall = Boundary((0.0, 0.0), (1.0, 0.0), 0.5, name="left")
    net = Network.build([(1.0, 1.0, 1.0, 1.0)], [floor, wall], [(0, -1), (0, -2)])
    curve = profile_curve(b=-0.1, c=0.5, overweight=80.8)
    data = MeasuredCurve(curve.filled_mass, curve.apparent, None)
    results: list[Any] = [
        envelope(StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25)),
        network_envelope(network_system(net, torque=True), [boundary_load(net, 0)]),
        run_ensemble(EnsembleSpec(configs=20, grains=5, seed=1)),
        curve,
        data,
        fit_curve(data, "homogeneous", FitSetup()),
    ]
    for result in results:
        arrays = [
            f.name
            for f in dataclasses.fields(result)
            if isinstance(getattr(result, f.name), np.ndarray) and getattr(result, f.name).size
        ]
        assert arrays, type(result).__name__
        for name in arrays:
            assert not getattr(result, name).flags.writeable, f"{type(result).__name__}.{name}"


def test_sampling_results_and_their_polytopes_hold_read_only_arrays() -> None:
    """An edit of a polytope's chart moved every later draw by the whole load (30 g), with
    no error; a run's draws and summary could be edited in place."""
    from mumodel.numeric.envelope import StaticProblem
    from mumodel.numeric.sampling.fne import force_polytope, sample
    from mumodel.numeric.sampling.run import RunSpec

    fp = force_polytope(StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25, P0=10.0))
    run = sample(fp, RunSpec(chains=2, samples=20, seed=0))
    with pytest.raises(ValueError, match="read-only"):
        fp.chart.origin[:] += 1.0
    arrays = {"draws": run.draws, "summary.mean": run.summary.mean,
              "summary.rhat": run.summary.rhat, "chart.basis": fp.chart.basis,
              "chart.frame.g": fp.chart.frame.g, "chart.frame.h": fp.chart.frame.h}  # fmt: skip
    for name, a in arrays.items():
        assert not a.flags.writeable, name
