"""Library calls with arguments of the wrong kind: one ParameterError naming the parameter,
never a traceback from deep inside, a NaN returned or a string taken for the number it spells;
validated objects do not share the caller's arrays."""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from mumodel.numeric.envelope import StaticProblem, envelope, self_stress, witness
from mumodel.numeric.errors import DataError, ParameterError
from mumodel.numeric.fit import FitSetup, MeasuredCurve, fit_curve
from mumodel.numeric.fit.janssen import fit_janssen
from mumodel.numeric.fit.sensitivity import apparent_sensitivities, sensitivities
from mumodel.numeric.janssen import kj_curve
from mumodel.numeric.network.packing import Boundary, Network
from mumodel.numeric.network.pour import PourSpec
from mumodel.numeric.network.statics import network_system
from mumodel.numeric.network.study import PackingStudy
from mumodel.numeric.packing import Packing
from mumodel.numeric.rolling import r_star, saturation_threshold
from mumodel.numeric.sampling.fne import force_polytope
from mumodel.numeric.sampling.fne import sample as fne_sample
from mumodel.numeric.sampling.run import RunSpec
from mumodel.numeric.solvers import solve
from mumodel.numeric.torque import solve_torque
from mumodel.symbolic.formula import check_formula

_Y = np.array([1.0, 2.0, 3.0])


def _corner() -> Network:
    floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
    wall = Boundary((0.0, 0.0), (1.0, 0.0), 0.5, name="left")
    return Network.build([(1.0, 1.0, 1.0, 1.0)], [floor, wall], [(0, -1), (0, -2)])


def _direct(**change: np.ndarray) -> Packing:
    """A packing of two grains built with the constructor, not a classmethod."""
    fields = {
        "mu": np.array([[0.65, 0.65]]),
        "sigma": np.array([[0.25, 0.25]]),
        "alpha": np.full((1, 2), math.pi / 4),
        "m": np.full((1, 2), 10.0),
        "top_mu": np.array([0.65]),
        "top_alpha": np.array([math.pi / 4]),
        "P0": np.array([0.0]),
    }
    return Packing(**{**fields, **change})


CASES: list[tuple[str, Callable[[], object], str]] = [
    ("profile b NaN", lambda: Packing.profile(b=math.nan), "b must be a finite number"),
    ("profile c inf", lambda: Packing.profile(b=0.1, c=math.inf), "c must be a finite number"),
    ("profile b text", lambda: Packing.profile(b="0.1"), "b must be a number"),  # type: ignore[arg-type]
    ("profile b array", lambda: Packing.profile(b=np.array([0.1, 0.2])),  # type: ignore[arg-type]
     "b must be a number"),
    ("mu True", lambda: Packing.homogeneous(grains=3, mu=True, sigma=0.2), "mu must be numeric"),
    ("alpha True", lambda: Packing.homogeneous(grains=3, mu=0.5, sigma=0.2, alpha_deg=True),
     "alpha must be a number"),
    ("top -1", lambda: Packing.homogeneous(grains=5, mu=0.5, sigma=0.2).top(-1),
     "grains must be an integer >= 1"),
    ("top 2.5", lambda: Packing.homogeneous(grains=5, mu=0.5, sigma=0.2).top(2.5),  # type: ignore[arg-type]
     "grains must be an integer >= 1"),
    ("top beyond", lambda: Packing.homogeneous(grains=5, mu=0.5, sigma=0.2).top(6),
     "grains must be at most the packing's 5 grains"),
    # a unit that takes the masses out of the normal floats (they came out inf, or subnormal)
    ("scaled 1e-310", lambda: Packing.profile(grains=3).scaled(1e-310),
     "unit = 1e-310 takes the masses or the overweight out of the normal floats"),
    ("scaled 1e308", lambda: Packing.profile(grains=3, mass=1.0).scaled(1e308),
     "unit = 1e+308 takes the masses or the overweight out of the normal floats"),
    ("mu_max -1", lambda: Packing.from_arrays(mu=0.5, sigma=0.2, mu_max=-1),
     "mu_max must be >= 0 (got -1)"),  # it said "mu must lie in [0, -1]"
    # a packing built directly reaches a solver: the signs are checked there (NaN mu was
    # called an overflow; a negative sigma or mass was solved)
    ("direct NaN mu", lambda: solve(_direct(mu=np.array([[math.nan, 0.65]]))),
     "mu must be finite and >= 0 (got nan at contact (0,1))"),
    ("direct sigma < 0", lambda: solve(_direct(sigma=np.array([[0.25, -0.1]]))),
     "sigma must be finite and >= 0 (got -0.1 at grain 1)"),
    ("direct mass < 0", lambda: solve_torque(_direct(m=np.array([[10.0, -1.0]]))),
     "m must be finite and >= 2.23e-308 (a normal float) (got -1 at grain 1)"),
    ("direct mass subnormal", lambda: solve(_direct(m=np.array([[5e-324, 10.0]]))),
     "m must be finite and >= 2.23e-308 (a normal float) (got 4.94066e-324 at grain 0)"),
    ("direct mu 1e300", lambda: solve(_direct(mu=np.array([[1e300, 0.65]]))),
     "mu must lie in [0, 1e+06] (got 1e+300)"),
    ("direct P0 inf", lambda: solve(_direct(P0=np.array([math.inf]))),
     "P0 must be finite and >= 0 (got inf)"),
    ("scaled 0", lambda: Packing.homogeneous(grains=5, mu=0.5, sigma=0.2).scaled(0),
     "unit must be > 0"),
    ("truncated -1",
     lambda: StaticProblem.build(grains=5, mu_max=0.65, sigma_max=0.25).truncated(-1),
     "grains must be an integer >= 1"),
    ("fit mass text", lambda: FitSetup(mass="10", sigma=0.25), "mass must lie in"),  # type: ignore[arg-type]
    ("fit_sigma text", lambda: FitSetup(fit_sigma="no"), "fit_sigma must be True or False"),  # type: ignore[arg-type]
    ("curve None", lambda: MeasuredCurve(None, _Y, None), "filled_mass must be numbers"),  # type: ignore[arg-type]
    ("curve text", lambda: MeasuredCurve(["a"] * 3, _Y, None),  # type: ignore[arg-type]
     "filled_mass must be numbers"),
    ("run seed -1", lambda: RunSpec(seed=-1), "seed must be an integer from 0 to 2**128 - 1"),
    ("run seed 1.5", lambda: RunSpec(seed=1.5), "seed must be an integer"),  # type: ignore[arg-type]
    ("run thin 0", lambda: RunSpec(thin=0), "thin must be an integer from 1 to 1000000000"),
    ("run warm-up -1", lambda: RunSpec(warm_up=-1), "warm_up must be an integer from 0 to"),
    ("pour width text", lambda: PourSpec(grains=10, width="6"), "width must lie in"),  # type: ignore[arg-type]
    ("pour seed beyond", lambda: PourSpec(grains=10, width=6, seed=2**130),
     "seed must be an integer from 0 to 2**128 - 1"),
    ("kj alpha text", lambda: kj_curve([0.65], [0.25], alpha="0.7"), "alpha must be a number"),  # type: ignore[arg-type]
    ("kj mu 2-D", lambda: kj_curve([[0.65, 0.5]], [0.25]), "mu must be a number or a one-dim"),
    ("r_max NaN", lambda: saturation_threshold(80.81, mass=10, alpha_deg=45, mu_max=0.65,
                                               sigma_max=0.25, r_max=math.nan), "r_max must lie"),
    ("r_star NaN", lambda: r_star(mu=math.nan, sigma=0.25, alpha_deg=45), "mu must lie in"),
    ("r_star beyond tan", lambda: r_star(mu=2.0, sigma=0.25, alpha_deg=45),
     "mu must be below tan(alpha)"),
    ("depth limit NaN", lambda: solve_torque(Packing.homogeneous(grains=30, mu=0.5, sigma=0.2))
     .depth_limit(math.nan), "mu_max must be a finite number"),
    ("torque text", lambda: network_system(_corner(), torque="no"),  # type: ignore[arg-type]
     "torque must be True or False"),
    ("rolling True", lambda: network_system(_corner(), torque=True, rolling=True),
     "rolling must be a number"),
    ("problem torque text", lambda: StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25,
                                                        torque="no"),  # type: ignore[arg-type]
     "torque must be True or False"),
    ("formula timeout NaN", lambda: check_formula("m", "kJ", timeout=math.nan),
     "timeout must lie in [1, 3600]"),
    ("formula points 0", lambda: check_formula("m", "kJ", points=0),
     "points must be an integer from 1 to"),
    ("solve a dict", lambda: solve({}), "packing must be a Packing"),  # type: ignore[arg-type]
    ("fit without setup", lambda: fit_curve(MeasuredCurve(10 * _Y, _Y, None), "homogeneous",
                                            None), "setup must be a FitSetup"),  # type: ignore[arg-type]
    # outside a packing's ranges the solves answered wrongly and called it admissible (at
    # sigma = 1e200, P = -0 with the weight unbalanced; at 5e-324 g, F/P = 1 for mu = 0.65)
    ("sigma 1e200", lambda: Packing.from_arrays(mu=0.5, sigma=1e200, grains=3),
     "sigma must lie in [0, 1e+06]"),
    ("top_mu 2e6", lambda: Packing.from_arrays(mu=0.5, sigma=0.2, top_mu=2e6, grains=3),
     "top_mu must lie in [0, 1e+06]"),
    ("mass subnormal", lambda: Packing.homogeneous(grains=3, mu=0.5, sigma=0.2, mass=5e-324),
     "mass must lie in [1e-300, 1e+300] g"),
    ("overweight 1e301", lambda: Packing.homogeneous(grains=3, mu=0.5, sigma=0.2, P0=1e301),
     "P0 (the overweight) must lie in [0, 1e+300] g"),
    # the keyword is P0; b's profile was reported as "mu must be >= 0 (got -0.35)"
    ("overweight -1", lambda: Packing.homogeneous(grains=3, mu=0.5, sigma=0.2, P0=-1),
     "P0 (the overweight) must be >= 0 (got -1)"),
    ("profile b too low", lambda: Packing.profile(grains=5, b=-1.0, c=0.5),
     "b = -1 makes mu_{0,1} = mu0 + b exp(-(c) 0) = -0.35 < 0 at contact (0,1); here b must be"),
    ("profile mu0 negative", lambda: Packing.profile(mu0=-0.1, b=0.5),
     "mu0 must lie in [0, 1e+06] (got -0.1)"),
    ("one row for every configuration", lambda: Packing.from_arrays(mu=[-0.1, 0.5], sigma=0.25,
                                                                    configs=3),
     "mu must be >= 0 (got -0.1 at contact (0,1))"),
    ("mu negative at a contact", lambda: Packing.from_arrays(mu=[[0.5, 0.1], [0.5, -0.1]],
                                                             sigma=0.25),
     "mu must be >= 0 (got -0.1 at contact (1,2) of configuration 1)"),
    ("mu ragged", lambda: Packing.from_arrays(mu=[[0.5], [0.5, 0.6]], sigma=0.25),
     "mu must be a number, a row of numbers or configurations x grains"),
    ("mu masked", lambda: Packing.from_arrays(mu=np.ma.array([0.5, 0.6], mask=[False, True]),
                                              sigma=0.25), "mu must have no masked values"),
    ("overweight of 2 for 1", lambda: Packing.from_arrays(mu=0.5, sigma=0.25, grains=3,
                                                          P0=[0.0, 80.8]),
     "one per configuration (configs = 1)"),
    ("packing of lists", lambda: Packing(*([[0.5]],) * 4, *([0.5],) * 3),  # type: ignore[arg-type]
     "mu must be a float64 array of shape (K, N)"),
    ("packing 1-D", lambda: Packing(*(np.zeros(3),) * 7), "mu must be a float64 array"),
    ("alpha in degrees", lambda: kj_curve([0.65], [0.25], alpha=45),
     "alpha is in radians and must lie in (0, pi/2) (got 45; for 45 degrees pass math.radians"),
    ("kj mu 10**400", lambda: kj_curve([10**400], [0.25]), "mu must be a number or a one-dim"),
    ("saturation mu0 beyond tan", lambda: _saturation(mu0=1.5),
     "the column saturates only for sigma > 0 and mu0 < tan(alpha)"),
    ("saturation sigma 0", lambda: _saturation(sigma=0.0), "saturates only for sigma > 0"),
    ("saturation mu0 NaN", lambda: _saturation(mu0=math.nan), "mu0 must be a finite number"),
    ("saturation sigma tiny", lambda: _saturation(sigma=1e-320),
     "the saturation m / (2 sigma vartheta) exceeds the largest float"),
    ("problem of text", lambda: StaticProblem("x"), "column must be a Packing"),  # type: ignore[arg-type]
    ("witness of a dict", lambda: witness({}, 0), "prob must be a StaticProblem"),  # type: ignore[arg-type]
    ("self-stress of a packing", lambda: self_stress(Packing.homogeneous(grains=3, mu=0.5,
                                                                         sigma=0.2)),  # type: ignore[arg-type]
     "prob must be a StaticProblem"),
    ("polytope of text", lambda: force_polytope("x"), "prob must be a StaticProblem"),  # type: ignore[arg-type]
    # the command line's cap: 150 grains took 52 s to set up, 300 did not finish in 120 s
    ("polytope of 201 grains", lambda: force_polytope(StaticProblem.build(
        grains=201, mu_max=0.65, sigma_max=0.25)), "grains must lie in 1 to 200 (got 201)"),
    ("sample of text", lambda: fne_sample("x"), "fp must be a ForcePolytope"),  # type: ignore[arg-type]
    # with one worker no task was submitted, so a wrong executor went unnoticed
    ("ensemble executor text", lambda: _ensemble(executor="pool"),
     "executor must be a concurrent.futures.Executor or None (got str)"),
    ("envelope executor text", lambda: envelope(StaticProblem.build(
        grains=2, mu_max=0.65, sigma_max=0.25), executor=1), "executor must be a concurrent"),  # type: ignore[arg-type]
    ("sample progress text", lambda: fne_sample(force_polytope(StaticProblem.build(
        grains=2, mu_max=0.65, sigma_max=0.25)), None, "x"),  # type: ignore[arg-type]
     "progress must be callable or None (got str)"),
    ("fit starts text", lambda: fit_curve(MeasuredCurve(10 * _Y, 8 * _Y, None), "homogeneous",
                                          FitSetup(), starts="ab"),  # type: ignore[arg-type]
     "starts must be a list of start points"),
    ("formula max_chars text", lambda: check_formula("m", "kJ", max_chars="10"),  # type: ignore[arg-type]
     "max_chars must be an integer >= 1"),
    ("formula max_chars -1", lambda: check_formula("m", "kJ", max_chars=-1),
     "max_chars must be an integer >= 1"),
    ("study of None", lambda: PackingStudy.from_folder(None), "folder must be a path"),  # type: ignore[arg-type]
    # numpy's and scipy's own errors, or a TypeError for lists
    ("janssen of NaN", lambda: fit_janssen(10 * _Y, _Y * math.nan, None),
     "apparent_mass must lie in [0, 1e+30] g (got nan at point 0)"),
    ("janssen of none", lambda: fit_janssen(np.zeros(0), np.zeros(0), None),
     "the Janssen fit needs at least 2 points (got 0)"),
    ("janssen of 3 for 2", lambda: fit_janssen(10 * _Y, _Y[:2], None),
     "apparent_mass has 2 values; filled_mass has 3"),
    # a string taken letter by letter: "(got 'p')", "(got 'f')", "must be a number (got '0')"
    ("figure formats 'png'", lambda: _figures(formats="png"),
     "formats must be a list of names (got 'png': write ['png'])"),
    ("figures only 'fig5'", lambda: _figures(only="fig5"), "only must be a list of figure"),
    ("ensemble quantiles '0.5'", lambda: _ensemble(quantiles="0.5"),
     "quantiles must be a list of numbers in [0, 1] (got '0.5')"),
    ("figure options text", lambda: _figure_data(options="x"),
     "options must be a FigureOptions (got 'x')"),
    ("figure seed text", lambda: _figure_options(seed="x"), "seed must be an integer from 0"),
    ("image format jpg", lambda: _images(["jpg"]), "formats must be a list of png, pdf, svg"),
    ("study of csv 5", lambda: PackingStudy.from_csv(5, "b.csv"), "grains must be a path"),  # type: ignore[arg-type]
    ("threshold P_inf < 0", lambda: saturation_threshold(-80.8, mass=10, alpha_deg=45,
                                                         mu_max=0.65, sigma_max=0.25,
                                                         r_max=0.1), "P_inf must be >= 0"),
    # numpy broadcast a row of one parameter against three, or raised its own error
    ("sensitivities dmu of 2", lambda: _sensitivities(dmu=np.ones((1, 2))),
     "dmu must be an array of real numbers of shape (Q, 3)"),
    ("sensitivities dtop_mu of 2", lambda: _sensitivities(dtop_mu=np.ones(2)),
     "dtop_mu must be an array of real numbers of shape (1,)"),
    ("sensitivities dsigma NaN", lambda: _sensitivities(dsigma=np.full((1, 3), math.nan)),
     "dsigma must hold finite numbers"),
    ("sensitivities P text", lambda: _sensitivities(P=["a"] * 3),
     "P must be an array of real numbers of shape (3,)"),
    ("sensitivities dmu masked", lambda: _sensitivities(
        dmu=np.ma.array(np.ones((1, 3)), mask=[[False, True, False]])),
     "dmu must have no masked values"),
    ("apparent dmu of 4", lambda: apparent_sensitivities(
        Packing.homogeneous(grains=3, mu=0.6, sigma=0.25), np.ones(3), np.ones((1, 3)),
        np.ones((1, 4)), "vertical"), "dmu must be an array of real numbers of shape (1, 3)"),
    ("apparent convention typo", lambda: apparent_sensitivities(
        Packing.homogeneous(grains=3, mu=0.6, sigma=0.25), np.ones(3), np.ones((1, 3)),
        np.ones((1, 3)), "verticle"), "convention must be one of normal, vertical"),
]  # fmt: skip


def _sensitivities(**kwargs: Any) -> object:
    packing = Packing.homogeneous(grains=3, mu=0.6, sigma=0.25)
    args: dict[str, Any] = {"dmu": np.ones((1, 3)), "dtop_mu": np.ones(1)}
    args |= {"dsigma": np.zeros((1, 3)), "P": np.ones(3)} | kwargs
    return sensitivities(packing, args.pop("P"), **args)


def _figures(**kwargs: Any) -> object:
    from mumodel.numeric.figures import make_figures

    return make_figures("/nonexistent/figures", **kwargs)


def _figure_data(**kwargs: Any) -> object:
    from mumodel.numeric.figures import figure_data

    return figure_data("fig5", **kwargs)


def _figure_options(**kwargs: Any) -> object:
    from mumodel.numeric.figures import FigureOptions

    return FigureOptions(**kwargs)


def _images(formats: Any) -> object:
    from mumodel.numeric.figures import figure_data
    from mumodel.numeric.figures.render import images

    return images(figure_data("fig3"), formats)


def _ensemble(**kwargs: Any) -> object:
    from mumodel.numeric.ensemble import EnsembleSpec, run_ensemble

    return run_ensemble(EnsembleSpec(configs=10, grains=3), **kwargs)


def _saturation(**change: float) -> float:
    from dataclasses import replace

    from mumodel.numeric.experiments import saturation
    from mumodel.numeric.paper import FIG4

    return saturation(replace(FIG4, **change))  # type: ignore[arg-type]


@pytest.mark.parametrize(("call", "needle"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_a_bad_argument_is_one_parameter_error_naming_it(
    call: Callable[[], object], needle: str
) -> None:
    _one_line(ParameterError, call, needle)


def _one_line(error: type[Exception], call: Callable[[], object], needle: str) -> None:
    """``call()`` raises ``error`` in one line that holds ``needle``."""
    with pytest.raises(error) as info:
        call()
    assert needle in str(info.value)
    assert "\n" not in str(info.value)


def _unconnected(ids: object, grains: int = 1) -> Network:
    """``grains`` disks without contacts or boundaries, with ``ids``."""
    xy = np.c_[np.arange(grains) * 3.0, np.ones(grains)]
    no = np.zeros((0, 2), dtype=np.intp)
    return Network(xy, np.ones(grains), np.ones(grains), (), no, np.zeros(0),
                   np.zeros(0, dtype=np.intp), ids)  # type: ignore[arg-type]  # fmt: skip


def _built(**change: object) -> Network:
    args: dict[str, object] = {
        "grains": [(1.0, 1.0, 1.0, 1.0)],
        "boundaries": _corner().boundaries,
        "contacts": [(0, -1), (0, -2)],
    }
    return Network.build(**{**args, **change})  # type: ignore[arg-type]


NETWORK_CASES: list[tuple[str, Callable[[], object], str]] = [
    # each was a silent truncation, a wrong reshape or numpy's own error
    ("radius negative", lambda: _built(grains=[(1.0, 1.0, -1.0, 2.0)]),
     "the radius of grain index 0 must be > 0 (got -1)"),
    ("contact 0.5", lambda: _built(contacts=[(0.5, -1)]), "contacts must be pairs (i, j) of"),
    ("grains of 3 columns", lambda: _built(grains=[(1.0, 1.0, 1.0)] * 4),
     "grains must be rows (x, y, r, mass)"),
    ("grains ragged", lambda: _built(grains=[(1.0, 1.0, 1.0, 1.0), (1.0,)]),
     "grains must be an array of numbers"),
    ("grain text", lambda: _built(grains=[(1.0, 1.0, 1.0, "a")]), "grains must be rows"),
    ("contact of 3", lambda: _built(contacts=[(0, -1, 3)]), "contacts must be pairs"),
    ("contact 2**70", lambda: _built(contacts=[(2**70, -1)]), "contacts must be pairs"),
    ("mu text", lambda: _built(mu="x"), "mu must be one number or one per contact"),
    ("mu of 3 for 2", lambda: _built(mu=[0.1, 0.2, 0.3]), "mu must be one number or one per"),
    ("boundary a tuple", lambda: _built(boundaries=[((0.0, 0.0), (0.0, 1.0), 0.5)]),
     "boundaries must be Boundary objects"),
    ("ids 0.5", lambda: _unconnected(np.array([0.5])),
     "ids must hold integers"),
    ("ids twice", lambda: _unconnected(np.array([3, 3]), 2),
     "ids must be 2 distinct integers, one per grain"),
    ("pair ragged", lambda: Network(np.zeros((1, 2)), np.ones(1), np.ones(1), (),
                                    [[0, -1], [0]], np.zeros(2), np.zeros(2, int)),  # type: ignore[arg-type]
     "pair must be an array of numbers"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("call", "needle"), [c[1:] for c in NETWORK_CASES], ids=[c[0] for c in NETWORK_CASES]
)
def test_a_bad_network_is_one_data_error_naming_what(
    call: Callable[[], object], needle: str
) -> None:
    _one_line(DataError, call, needle)


@pytest.mark.parametrize(
    ("quantity", "index"),
    [("contact_normal", -1), ("contact_normal", 2), ("boundary_load", -1),
     ("boundary_load", 2), ("grain_total", 1), ("grain_total", 0.0)],
)  # fmt: skip
def test_an_index_outside_the_network_is_refused_not_counted_from_the_end(
    quantity: str, index: object
) -> None:
    from mumodel.numeric.network import envelope

    with pytest.raises(ParameterError, match=r"must be an integer from 0 to"):
        getattr(envelope, quantity)(_corner(), index)


def test_a_network_keeps_its_own_read_only_copy_of_the_arrays_it_was_given() -> None:
    """An edit after the checks reached the envelope (a mass of 2 g edited to 1e9 g gave a
    floor load of 1e9 g), and one in place bypassed them (a negative mass)."""
    from mumodel.numeric.network.envelope import boundary_load, network_envelope

    net = _corner()
    mass = np.array([2.0])
    own = Network(net.xy, net.radius, mass, net.boundaries, net.pair, net.mu, net.sense)
    mass[0] = 1e9
    env = network_envelope(network_system(own, torque=True), [boundary_load(own, 0)])
    assert env.upper[0] <= 2.0 * (1 + 1e-9)
    for name in ("xy", "radius", "mass", "pair", "mu", "sense", "ids", "boundary_ids"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(own, name).flat[0] = -5


def test_a_network_keeps_its_own_copy_of_its_ids() -> None:
    ids = np.array([7])
    net = _unconnected(ids)
    ids[0] = 99
    assert net.ids.tolist() == [7]
    # the file readers take ids up to 2**63 - 1 (a cap of 2**62 refused them)
    assert _unconnected(np.array([2**63 - 1])).ids.tolist() == [2**63 - 1]


def test_a_grain_without_contacts_is_named_by_its_id_when_nothing_holds_it() -> None:
    """The search for the grain that cannot be held built a one-grain network of no contacts,
    whose own check named it grain 0."""
    from mumodel.numeric.errors import InadmissibleError
    from mumodel.numeric.network.envelope import boundary_load, network_envelope

    corner = _corner()
    net = Network(np.array([[1.0, 1.0], [5.0, 5.0]]), np.ones(2), np.ones(2), corner.boundaries,
                  corner.pair, corner.mu, corner.sense, np.array([3, 11]))  # fmt: skip
    with pytest.raises(InadmissibleError, match=r"grain 11 cannot be held by its contacts$"):
        network_envelope(network_system(net, torque=True), [boundary_load(net, 0)])


def test_an_ensembles_coefficients_stay_in_a_packings_range() -> None:
    """Near 90 degrees tan(alpha) allowed mu up to 2e6, which its packings then refused,
    naming an argument the caller never passed."""
    from mumodel.numeric.ensemble import EnsembleSpec

    with pytest.raises(ParameterError, match=r"^mu range HI must lie in \[0, 1e\+06\]"):
        EnsembleSpec(configs=10, grains=3, alpha=math.radians(89.99999), mu_range=(0, 2e6))


@pytest.mark.parametrize(
    ("value", "needle"),
    [("sNaN", "got Decimal('sNaN')"), ("1e400", "got Decimal('1E+400'), beyond the floats")],
)
def test_a_decimal_that_is_no_float_is_one_error(value: str, needle: str) -> None:
    from decimal import Decimal

    with pytest.raises(ParameterError, match=re.escape(f"mu0 must be a finite number ({needle})")):
        Packing.profile(mu0=Decimal(value))  # type: ignore[arg-type]


def test_a_network_without_contacts_is_inadmissible_not_a_solver_error() -> None:
    from mumodel.numeric.errors import InadmissibleError

    with pytest.raises(InadmissibleError, match="no contacts: grain 0 cannot be held"):
        network_system(_built(contacts=[]), torque=True)


def test_a_packing_keeps_its_own_copy_of_the_arrays_it_was_given() -> None:
    mu = np.full((1, 3), 0.5)
    p = Packing.from_arrays(mu=mu, sigma=0.2)
    mu[0, 0] = -5.0  # an edit after validation must not reach the packing
    assert p.mu[0, 0] == 0.5
    assert solve(p).P[0, 0] > 0


def test_data_built_in_python_is_called_the_data_not_a_file() -> None:
    """Without a source the messages read 'DATA : every point ...'."""
    from mumodel.numeric.errors import DataError

    with pytest.raises(DataError, match=r"^the data: every point is at filled mass 0"):
        fit_curve(MeasuredCurve(np.zeros(3), _Y, None), "homogeneous", FitSetup())


def test_a_measured_curve_keeps_its_own_copy_of_the_data() -> None:
    x = np.array([10.0, 20.0, 30.0])
    curve = MeasuredCurve(x, _Y, None)
    x[0] = -1.0
    assert curve.filled_mass.tolist() == [10.0, 20.0, 30.0]


def test_real_numbers_of_other_kinds_are_still_taken() -> None:
    # the checks refuse bools and strings, not Fractions, NumPy integers or 0-d arrays
    from decimal import Decimal
    from fractions import Fraction

    p = Packing.homogeneous(grains=3, mu=Fraction(1, 2), sigma=0.25)  # type: ignore[arg-type]
    assert p.mu.tolist() == [[0.5, 0.5, 0.5]]
    d = Packing.homogeneous(grains=3, mu=Decimal("0.5"), sigma=0.25)  # type: ignore[arg-type]
    assert d.mu.tolist() == [[0.5, 0.5, 0.5]]  # a Decimal is no numbers.Real, but a number
    assert kj_curve([Fraction(13, 20)], [0.25]).kJ_paper.shape == (1, 1)  # type: ignore[arg-type]
    assert RunSpec(seed=np.int64(3)).seed == 3  # type: ignore[arg-type]
    assert PourSpec(grains=10, width=6, seed=np.array(5)).seed == 5  # type: ignore[arg-type]
    v = check_formula(r"\eta\vartheta", "theta", points=np.int64(3))  # type: ignore[arg-type]
    assert v.equal


def test_a_study_envelope_of_none_names_the_argument(tmp_path: Path) -> None:
    from mumodel.numeric.network.plain import write_plain
    from mumodel.numeric.network.study import PackingStudy

    study = PackingStudy.from_folder(write_plain(_corner(), tmp_path / "c"))
    with pytest.raises(ParameterError, match="which must be one of floor"):
        study.envelope(None)  # type: ignore[arg-type]


def test_counts_given_as_numpy_integers_are_stored_as_python_ints() -> None:
    from mumodel.numeric.figures.janssen2d_data import Janssen2dSpec

    run = RunSpec(chains=np.array(4), seed=np.uint64(7), thin=np.int32(2))  # type: ignore[arg-type]
    assert (type(run.chains), type(run.seed), type(run.thin)) == (int, int, int)
    assert hash(run) == hash(RunSpec(chains=4, seed=7, thin=2))
    spec = Janssen2dSpec(widths=(4.0,), layers=4, levels=np.int64(4), fne_max_grains=8)  # type: ignore[arg-type]
    assert type(spec.levels) is int
    assert json.loads(json.dumps(spec.as_dict()))["levels"] == 4


def test_images_take_their_formats_from_an_iterator_once() -> None:
    """The formats' check read an iterator to its end and the drawing got none ({})."""
    assert set(_images(iter(["png", "svg"]))) == {"png", "svg"}  # type: ignore[call-overload]


@pytest.mark.parametrize("writer", ["make_figures", "write_document", "write_plain"])
def test_a_library_writer_names_its_folder_by_its_parameter_not_the_commands_flag(
    writer: str, tmp_path: Path
) -> None:
    """They said '--out', which a script never passed."""
    from mumodel.numeric.errors import MuModelError
    from mumodel.numeric.figures import make_figures
    from mumodel.numeric.network.plain import write_plain
    from mumodel.symbolic.document import write_document

    a_file = tmp_path / "a-file"
    a_file.write_text("x", encoding="utf-8")
    calls: dict[str, tuple[Callable[[], object], str]] = {
        "make_figures": (lambda: make_figures(a_file, ("png",), only=["fig3"]), "out_dir"),
        "write_document": (lambda: write_document(a_file), "out_dir"),
        "write_plain": (lambda: write_plain(_corner(), a_file), "folder"),
    }
    call, name = calls[writer]
    _one_line(MuModelError, call, f"{name} {a_file} exists and is not a directory")
