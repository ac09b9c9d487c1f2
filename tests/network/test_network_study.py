"""The script and notebook interface to a packing: the same answers as worked out by hand."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from cli_run import run_exit
from hand_packings import write_pyramid

from mumodel.numeric.errors import InadmissibleError, ParameterError
from mumodel.numeric.network.plain import Packing2D
from mumodel.numeric.network.study import PackingStudy
from mumodel.numeric.sampling.run import RunSpec


@pytest.fixture
def pyramid(tmp_path: Path) -> Path:
    return write_pyramid(tmp_path)


def test_a_frictionless_pyramid_gives_its_hand_forces_from_a_folder(pyramid: Path) -> None:
    study = PackingStudy.from_folder(pyramid, mu=0.0)
    env = study.envelope("contacts")
    got = {q.name: (lo, hi) for q, lo, hi in zip(env.quantities, env.lower, env.upper, strict=True)}
    # 2 N cos = 1 for the top grain's contacts (sin = 0.6), the rest by the lower grains' balances
    for name, value in {"N 10-12": 0.625, "N 10-floor": 1.5, "N 10-left": 0.375}.items():
        assert got[name] == pytest.approx((value, value), abs=1e-12)
    floor = study.envelope("floor")
    assert floor.lower.tolist() == pytest.approx([3.0], abs=1e-12)


def test_a_frictionless_pyramids_grain_totals_are_the_sums_of_its_hand_forces(
    pyramid: Path,
) -> None:
    env = PackingStudy.from_folder(pyramid, mu=0.0).envelope("grains")
    got = {q.name: (lo, hi) for q, lo, hi in zip(env.quantities, env.lower, env.upper, strict=True)}
    # a lower grain: 0.625 (top) + 1.5 (floor) + 0.375 (wall); the top grain: 2 * 0.625
    expected = {"total N on grain 10": 2.5, "total N on grain 11": 2.5, "total N on grain 12": 1.25}
    assert got == pytest.approx({k: (v, v) for k, v in expected.items()}, abs=1e-12)


def test_friction_lowers_the_top_grains_total_only_without_the_moment_balance(
    pyramid: Path,
) -> None:
    study = PackingStudy.from_folder(pyramid, mu=0.5)
    free = study.envelope("grains")
    top = [q.name for q in free.quantities].index("total N on grain 12")
    # by hand: equal N on both contacts and opposite T (horizontal balance); vertically
    # 2 (0.8 N + 0.6 T) = 1 with |T| <= mu N, so the total 2 N is at least 1 / (0.8 + 0.6 mu)
    assert free.lower[top] == pytest.approx(1 / (0.8 + 0.6 * 0.5), abs=1e-9)
    # with it, a lower grain's only frictional contact is the top one (frictionless floor and
    # walls), so its couple pins T = 0 and the frictionless 2 * 0.625 is the only value
    held = study.envelope("grains", torque=True)
    assert (held.lower[top], held.upper[top]) == pytest.approx((1.25, 1.25), abs=1e-9)


def test_a_grains_total_times_radius_over_area_is_the_trace_of_its_love_weber_stress(
    pyramid: Path,
) -> None:
    """The README's statement, from the contact vectors: sigma = -(1/A) sum r_c (x) f_c with
    r_c the contact point from the centre and f_c the force on the grain (compression
    positive), at a configuration with friction (T != 0)."""
    study = PackingStudy.from_folder(pyramid, mu=0.5)
    net = study.network
    env = study.envelope("grains")
    c = net.contacts
    n = net.normals()
    t = np.c_[-n[:, 1], n[:, 0]]
    for g, x in enumerate(env.witness_min):
        normal, tangential = x[:c], x[c : 2 * c]
        assert np.abs(tangential).max() > 1e-6  # friction carries part of the load
        sigma = np.zeros((2, 2))
        for k in net.grain_contacts(g):
            side = 1.0 if net.pair[k, 0] == g else -1.0  # n points away from the first grain
            r = side * net.radius[g] * n[k]
            f = -side * (normal[k] * n[k] + tangential[k] * t[k])
            sigma -= np.outer(r, f)
        area = np.pi * net.radius[g] ** 2
        total = float(env.quantities[g].cost @ x[: 2 * c])
        assert np.trace(sigma) / area == pytest.approx(net.radius[g] / area * total, abs=1e-12)


def test_the_plain_files_read_under_any_names_give_the_folders_packing(
    pyramid: Path, tmp_path: Path
) -> None:
    grains, bounds = tmp_path / "disks.txt", tmp_path / "walls.txt"
    grains.write_bytes((pyramid / "grains.csv").read_bytes())
    bounds.write_bytes((pyramid / "boundaries.csv").read_bytes())
    contacts = tmp_path / "links.txt"
    contacts.write_text("i,j\n10,12\n11,12\n10,-1\n11,-1\n10,-2\n11,-3\n", encoding="utf-8")
    by_folder = PackingStudy.from_folder(pyramid).network
    for given in (None, contacts):
        net = PackingStudy.from_csv(grains, bounds, given).network
        assert sorted(map(tuple, net.pair.tolist())) == sorted(map(tuple, by_folder.pair.tolist()))
        assert net.xy.tolist() == by_folder.xy.tolist()


def test_rolling_and_friction_widen_the_floor_load_of_the_pyramid(pyramid: Path) -> None:
    study = PackingStudy.from_folder(pyramid, mu=0.5)
    rigid = study.envelope("floor", torque=True)
    rolling = study.envelope("floor", torque=True, rolling=0.2)
    assert rolling.lower[0] <= rigid.lower[0] + 1e-12
    assert rolling.upper[0] >= rigid.upper[0] - 1e-12


def test_an_isostatic_packing_has_nothing_to_sample(pyramid: Path) -> None:
    # frictionless walls and floor: each lower grain's moment balance leaves its contact with
    # the top grain without friction, and the three grains are isostatic
    study = PackingStudy.from_folder(pyramid, mu=0.3)
    with pytest.raises(InadmissibleError, match="exactly one force configuration"):
        study.sample(torque=True, force_cap=30.0)


def test_every_sample_of_the_ensemble_holds_every_balance(pyramid: Path) -> None:
    # rough walls: the floor load varies; without the moment balance the forces do too
    walls = (pyramid / "boundaries.csv").read_text(encoding="utf-8").replace(",0,,", ",0.3,,")
    (pyramid / "boundaries.csv").write_text(walls, encoding="utf-8")
    study = PackingStudy.from_folder(pyramid, mu=0.3)
    run = study.sample(torque=True, force_cap=30.0, spec=RunSpec(ess=50, seed=3))
    assert run.names[0] == "floor load"
    sys_ = study.system(torque=True)
    x = run.draws.reshape(-1, sys_.size)
    assert np.abs(x @ sys_.a_eq.T.toarray() - sys_.b_eq).max() < 1e-9 * sys_.network.load()
    assert (x @ sys_.a_ub.T.toarray()).max() < 1e-9 * sys_.network.load()


def test_an_unknown_quantity_is_refused_by_name(pyramid: Path) -> None:
    with pytest.raises(ParameterError, match="quantity must be one of floor, boundaries"):
        PackingStudy.from_folder(pyramid).envelope("walls")


def test_when_the_floor_load_and_f_are_fixed_the_run_waits_for_the_forces(pyramid: Path) -> None:
    # frictionless walls and floor: the floor carries the whole weight (3 g) whatever the
    # forces; without the moment balance the grain contacts' friction lets the forces vary
    study = PackingStudy.from_folder(pyramid, mu=0.3)
    run = study.sample(force_cap=30.0, spec=RunSpec(ess=50, seed=3))
    fixed = dict(run.fixed)
    assert fixed["floor load"] == pytest.approx(3.0, abs=1e-9)
    assert run.names
    assert all(n.startswith(("N ", "T ")) for n in run.names)


@pytest.mark.parametrize(
    ("options", "needle"),
    [
        ({"gap": math.nan}, "gap must lie in [0, 1] mean radii (got nan)"),
        ({"gap": -1.0}, "gap must lie in [0, 1] mean radii (got -1)"),
        ({"mu": -1.0}, "mu must lie in [0, 100] (got -1)"),
        ({"density": 0.0}, "density must lie in (0, 1e+300] g per unit area (got 0)"),
    ],
)
def test_a_study_refuses_reading_options_outside_the_commands_ranges(
    tmp_path: Path, options: dict[str, float], needle: str
) -> None:
    with pytest.raises(ParameterError) as info:
        PackingStudy.from_folder(write_pyramid(tmp_path), **options)
    assert str(info.value) == needle


@pytest.mark.parametrize("workers", [0, 100, 2.5, True])
def test_a_study_refuses_a_number_of_workers_outside_one_to_eight(
    tmp_path: Path, workers: object
) -> None:
    study = PackingStudy.from_folder(write_pyramid(tmp_path))
    with pytest.raises(ParameterError, match=r"workers must lie in 1 to 8 \(got "):
        study.envelope(which="floor", workers=workers)  # type: ignore[arg-type]


def test_a_notebook_shows_short_reprs_of_a_large_packings_results(tmp_path: Path) -> None:
    # dataclass reprs printed every cost vector, matrix and draw: 45 kB at 40 grains
    from mumodel.numeric.envelope import StaticProblem
    from mumodel.numeric.network.plain import write_plain
    from mumodel.numeric.network.zigzag import zigzag_network

    net = zigzag_network(StaticProblem.build(grains=12, mu_max=0.65, sigma_max=0.25))
    study = PackingStudy.from_folder(write_plain(net, tmp_path / "z"))
    env = study.envelope("contacts")
    run = study.sample(spec=RunSpec(samples=10, seed=1))
    for shown in (study, env, run, study.system(), env.quantities[0]):
        assert len(repr(shown)) < 400, type(shown).__name__
    assert repr(study.packing.network).startswith("Network(grains=12, contacts=")
    assert f"({net.contacts} quantities)" in repr(env)  # one per contact


def test_a_studys_defaults_are_the_commands(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # three disks in a box, contacts from the geometry: the grain contacts take the default
    # mu, which the library and the command must share (0.5 against 0.65 gave other bounds)
    d = tmp_path / "three"
    d.mkdir()
    (d / "grains.csv").write_text(
        "id,x,y,r\n0,0.5,0.5,0.5\n1,1.5,0.5,0.5\n2,1,1.3660254037844386,0.5\n", "utf-8"
    )
    (d / "boundaries.csv").write_text(
        "id,x,y,nx,ny,mu,name\n-1,0,0,0,1,0.5,floor\n-2,0,0,1,0,0.5,left\n-3,2,0,-1,0,0.5,right\n",
        "utf-8",
    )
    env = PackingStudy.from_folder(d).envelope("contacts")
    code, out, err = run_exit(capsys, "network", "envelope", str(d), "--quantity", "contacts",
                              "--format", "json")  # fmt: skip
    assert code == 0, err
    rows = json.loads(out)["envelope"]
    assert [r["min"] for r in rows] == pytest.approx(env.lower.tolist(), abs=1e-9)
    upper = [math.nan if r["max"] is None else r["max"] for r in rows]  # nan: unbounded
    assert upper == pytest.approx(env.upper.tolist(), abs=1e-9, nan_ok=True)


@pytest.mark.parametrize(
    ("cost", "says"),
    [
        (np.ones(3), "cost must be a vector of"),
        (np.full(12, np.nan), "cost must be finite"),
        (np.array(["1"] * 12), "cost must be a vector of"),
    ],
)
def test_a_quantity_with_a_bad_cost_is_refused(pyramid: Path, cost: np.ndarray, says: str) -> None:
    from mumodel.numeric.network.envelope import Quantity

    study = PackingStudy.from_folder(pyramid)
    assert 2 * study.network.contacts == 12  # the pyramid's six contacts
    with pytest.raises(ParameterError, match=says):
        study.envelope([Quantity("q", cost)])
    with pytest.raises(ParameterError, match="at least one quantity"):
        study.envelope([])


@pytest.mark.slow
def test_a_minimum_found_at_the_cap_is_settled_to_an_optimum() -> None:
    # a narrow pour: HiGHS's minimum of N 13-left sat at the force cap, 3e-7 below the true
    # minimum, and the settle step (within 1e-9 of it) could not leave the cap, so the
    # sweep said at_most; SciPy's linprog without caps gives the true minimum
    from scipy.optimize import linprog

    from mumodel.numeric.network.envelope import contact_normal
    from mumodel.numeric.network.pour import PourSpec, pour
    from mumodel.numeric.network.statics import network_system

    net = pour(PourSpec(grains=60, width=2.2, seed=1)).network
    study = PackingStudy(Packing2D(net, (), False))
    env = study.envelope("contacts")
    assert "at_most" not in env.status_min
    sys_ = network_system(net)
    for k in range(0, net.contacts, 7):
        bounds = list(zip(sys_.lower, sys_.upper, strict=True))
        res = linprog(contact_normal(net, k).cost, A_ub=sys_.a_ub, b_ub=sys_.b_ub,
                      A_eq=sys_.a_eq, b_eq=sys_.b_eq, bounds=bounds, method="highs")  # fmt: skip
        assert res.status == 0
        assert env.lower[k] == pytest.approx(res.fun, abs=1e-8 * net.load())
