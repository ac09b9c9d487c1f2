"""``mumodel envelope`` and ``mumodel solve --torque`` end to end, including bad input."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from cli_run import run_exit as run


def test_envelope_json_keys(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "envelope", "--grains", "6", "--cones", "coulomb", "--format",
                       "json")  # fmt: skip
    assert code == 0
    data = json.loads(out)
    assert {"min", "max", "status_min", "status_max", "filled_mass", "parameters"} <= set(data)
    assert len(data["min"]) == len(data["max"]) == 6
    # full cones without moment balance: wedged self-stresses, no upper bound
    assert data["max"] == [None] * 6
    assert data["status_max"] == ["unbounded"] * 6
    assert data["filled_mass"] == [10.0 * (k + 1) for k in range(6)]


def test_envelope_table_and_torque(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "envelope", "--grains", "4", "--torque", "--format", "csv")
    assert code == 0
    lines = out.strip().splitlines()
    assert lines[0] == "i,filled_mass,min,max,status_min,status_max"
    assert len(lines) == 5


def test_witness(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "envelope", "--grains", "5", "--torque", "--witness", "3",
                       "--format", "json")  # fmt: skip
    assert code == 0
    w = json.loads(out)
    assert w["contact"] == 3
    assert w["residual"] < 1e-9
    _, env, _ = run(capsys, "envelope", "--grains", "5", "--torque", "--format", "json")
    assert w["P"][3] == pytest.approx(json.loads(env)["min"][3], rel=1e-9)


@pytest.mark.parametrize(
    "argv",
    [
        ["envelope", "--mu-max", "-1"],
        ["envelope", "--mu-max", "nan"],
        ["envelope", "--sigma-max", "-0.2"],
        ["envelope", "--sigma-max", "inf"],
        ["envelope", "--torque", "--rolling", "-0.1"],
        ["envelope", "--rolling", "0.1"],
        ["envelope", "--grains", "0"],
        ["envelope", "--grains", "2001"],
        ["envelope", "--grains", "1001", "--torque", "--rolling", "0.1"],
        ["envelope", "--alpha", "90"],
        ["envelope", "--mass", "0"],
        ["envelope", "--grains", "3", "--witness", "3"],
        ["solve", "--mu-max", "0.5"],
        ["solve", "--torque", "--mu-max", "-0.5"],
    ],
)
def test_bad_input_is_one_line(capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("mumodel: error: ")


def test_solve_reports_the_whole_force_state(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "solve", "--grains", "8", "--mu-b", "-0.1", "--mu-c", "0.5",
                       "--overweight", "80.8", "--format", "json")  # fmt: skip
    assert code == 0
    d = json.loads(out)
    P, N, mu = np.array(d["P"]), np.array(d["N"]), np.array(d["mu"])
    np.testing.assert_allclose(d["F"], mu * P, rtol=1e-14)
    np.testing.assert_allclose(d["W"], 0.25 * N, rtol=1e-14)
    # moment over the radius from the printed forces: F_i - F_{i-1} - W_i, top F = mu0 P0
    Fp = np.r_[0.65 * 80.8, d["F"][:-1]]
    np.testing.assert_allclose(d["moment_residual"], np.array(d["F"]) - Fp - d["W"], atol=1e-9)


def test_solve_torque_does_not_depend_on_mu(capsys: pytest.CaptureFixture[str]) -> None:
    # at 1 degree mu = 0.65 > tan(alpha): the mu-model's walls would pull and its forces
    # overflow over 5000 grains, but the torque-consistent column does not use mu
    args = ("solve", "--torque", "--alpha", "1", "--grains", "5000", "--format", "json")
    code, out, err = run(capsys, *args)
    assert code == 0, err
    d = json.loads(out)
    # the column's first integral without overweight: P cos(a) + F (1 + sin(a)) = filled mass
    a = np.radians(1.0)
    first = np.array(d["P"]) * np.cos(a) + np.array(d["F"]) * (1 + np.sin(a))
    np.testing.assert_allclose(first, d["filled_mass"], rtol=1e-12)


def test_solve_torque_refuses_forces_beyond_the_largest(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, _, err = run(capsys, "solve", "--torque", "--grains", "3", "--mass", "1e300")
    assert code == 2
    assert "--mass and --overweight must be lowered" in err
    assert "above 1e+300 g" in err


def test_solve_torque_depth_limit(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "solve", "--torque", "--mu-max", "0.65", "--format", "json")
    assert code == 0
    d = json.loads(out)
    mu = np.array(d["implied_mu"])
    k = d["depth_limit"]
    assert k == int(np.flatnonzero(mu > 0.65)[0])
    assert np.all(np.abs(d["moment_residual"]) < 1e-9)
    # the implied friction tends to tan(alpha) = 1 from below: mu_max = 1 never fails
    code, out, _ = run(capsys, "solve", "--torque", "--mu-max", "1", "--format", "json")
    assert json.loads(out)["depth_limit"] is None
    code, out, _ = run(capsys, "solve", "--torque", "--mu-max", "1")
    assert "holds through the whole column" in out


def test_envelope_does_not_import_sympy() -> None:
    code = (
        "import sys\n"
        "from mumodel.numeric.cli import main\n"
        "main(['envelope', '--grains', '3', '--torque'])\n"
        "main(['solve', '--grains', '3', '--torque'])\n"
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('sympy', 'matplotlib'))\n"
        "print(bad)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"


def test_envelope_finite_maxima_beyond_the_cap_are_lower_bounds(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = run(capsys, "envelope", "--grains", "20", "--cones", "coulomb", "--torque",
                       "--format", "json")  # fmt: skip
    assert code == 0
    data = json.loads(out)
    assert "unbounded" not in data["status_max"]
    assert "at_least" in data["status_max"]
    assert None not in data["max"]
    assert set(data["status_min"]) == {"optimal"}


def test_envelope_rolling_02_default_column(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "envelope", "--torque", "--rolling", "0.2", "--format", "json")
    assert code == 0, err
    data = json.loads(out)
    assert data["min"][-1] == pytest.approx(20.3484, abs=5e-5)
    assert data["residual"] <= 1e-9


def test_envelope_internal_failure_is_status_70(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import mumodel.numeric.envelope as env_module

    def fail(*args: object, **kwargs: object) -> None:
        raise env_module.SolverFailureError("min P at contact 0: HiGHS returned solve error")

    monkeypatch.setattr(env_module, "envelope", fail)
    code, out, err = run(capsys, "envelope", "--grains", "3")
    assert code == 70
    assert out == ""
    assert err.strip().splitlines() == ["mumodel: min P at contact 0: HiGHS returned solve error"]


def test_envelope_witness_of_a_minimum_is_always_there(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = run(capsys, "envelope", "--grains", "12", "--mu-max", "0.73", "--sigma-max",
                       "0.5", "--overweight", "0", "--torque", "--cones", "coulomb",
                       "--witness", "0", "--format", "json")  # fmt: skip
    assert code == 0
    assert json.loads(out)["P"][0] == pytest.approx(8.673, abs=5e-4)


@pytest.mark.parametrize("mass", ["1e-300", "1e-13", "1e-12", "1e-6", "1e100"])
def test_solve_torque_depth_limit_does_not_depend_on_the_mass(
    capsys: pytest.CaptureFixture[str], mass: str
) -> None:
    """Without overweight every force is proportional to the grain mass (the three balances
    are linear and homogeneous in m and the forces), so the first contact beyond Coulomb's
    bound is the same at every mass: (6,7) for the defaults, as at 10 g."""
    code, out, _ = run(capsys, "solve", "--torque", "--mu-max", "0.65", "--mass", mass,
                       "--format", "json")  # fmt: skip
    assert code == 0
    assert json.loads(out)["depth_limit"] == 6


def test_torque_admissibility_does_not_depend_on_the_mass() -> None:
    """A wall that pulls by a part in 10^13 of the column's forces is the same verdict at
    10 g and at 10^-13 g (scale-free tolerance)."""
    from mumodel.numeric.packing import Packing
    from mumodel.numeric.torque import solve_torque

    verdicts = []
    for m in (10.0, 1e-13, 1e-200):
        p = Packing.profile(grains=50, mu0=0.65, b=0.0, c=0.0, sigma=2.0, alpha_deg=45.0,
                            mass=m, P0=500 * m, top_mu=0.9)  # fmt: skip
        verdicts.append([v.split(":")[1].split("(")[0] for v in solve_torque(p).violations()])
    assert verdicts[0], "the case must hold a violation"
    assert verdicts[1] == verdicts[0] == verdicts[2]


def test_a_contact_without_normal_force_that_must_carry_friction_is_inadmissible(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """1e-11 degrees from vertical, the moment balance leaves contact (1,2) with P = 1.6e-11
    g, below the tolerance of 1e-12 times the column's largest force, and F = 10 g: unbounded
    friction to rounding, a configuration the model cannot hold.  (At 1e-7 degrees P is
    1.6e-7 g, which the recursion resolves: see the statics tests.)"""
    code, out, err = run(capsys, "solve", "--torque", "--alpha", "89.99999999999", "--grains",
                         "3", "--format", "csv")  # fmt: skip
    assert (code, out) == (2, "")
    assert "contact (1,2) would carry F = 10" in err
    assert err.rstrip().endswith("it needs unbounded friction")
    assert err.count("\n") == 1


ENVELOPE_RANGES = [
    (["--mu-max", "1e15"], "--mu-max must lie in [0, 100] (got 1e15)"),
    (["--sigma-max", "1e300"], "--sigma-max must lie in [0, 100] (got 1e300)"),
    (["--top-mu-max", "101"], "--top-mu-max must lie in [0, 100] (got 101)"),
    (["--torque", "--rolling", "1e3"], "--rolling must lie in [0, 100] (got 1e3)"),
    (["--mass", "1e301"], "--mass must lie in [1e-300, 1e+300] g (got 1e301)"),
    (["--overweight", "1e301"], "--overweight must lie in [0, 1e+300] g (got 1e301)"),
    (["--alpha", "0"], "--alpha must lie in [1e-06, 90) degrees (got 0)"),
    (["--grains", "2001"], "--grains must be an integer >= 1, <= 2000 (got 2001)"),
    (["--witness", "5"], "--witness must be a contact in [0, 2] (got 5)"),
]


@pytest.mark.parametrize(("argv", "message"), ENVELOPE_RANGES)
def test_envelope_options_outside_the_range_table(
    capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    code, out, err = run(capsys, "envelope", "--grains", "3", *argv)
    assert (code, out) == (2, "")
    assert err.strip() == f"mumodel: error: {message}"


def test_envelope_load_bound_names_mass_and_overweight(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """``--mass 1e306 --grains 1000``: the column's load overflows; bad input, not status 70."""
    from mumodel.numeric.limits import ENVELOPE_LOAD_MAX

    code, out, err = run(capsys, "envelope", "--mass", "1e299", "--grains", "1000")
    assert (code, out) == (2, "")
    line = err.strip()
    assert line.startswith("mumodel: error: --mass")
    assert f"{ENVELOPE_LOAD_MAX:g}" in line
    code, out, err = run(capsys, "envelope", "--overweight", "1e300", "--grains", "3")
    assert (code, out) == (2, "")
    assert err.strip().startswith("mumodel: error: --overweight")


def test_envelope_help_states_every_range_of_the_table(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from mumodel.numeric.limits import RANGES

    code, out, _ = run(capsys, "envelope", "--help")
    assert code == 0
    text = " ".join(out.split())
    for option, interval in RANGES["envelope"].items():
        assert f"--{option}" in text
        assert str(interval) in text, (option, str(interval))


@pytest.mark.parametrize(
    "argv",
    [
        ["--mu-max", "100", "--sigma-max", "100"],
        ["--mu-max", "100", "--sigma-max", "100", "--cones", "coulomb"],
        ["--mu-max", "0", "--sigma-max", "0"],
        ["--mass", "1e-300", "--overweight", "0"],
        ["--mass", "1e290"],
    ],
)
def test_envelope_at_the_edges_of_the_ranges_answers(
    capsys: pytest.CaptureFixture[str], argv: list[str]
) -> None:
    """Valid input is never infeasible: at the ends of the ranges the envelope is computed."""
    code, out, err = run(capsys, "envelope", "--grains", "20", *argv, "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    assert len(doc["min"]) == 20
    assert "infeasible" not in doc["status_min"] + doc["status_max"]


@pytest.mark.parametrize(
    ("argv", "says"),
    [
        (
            ["--grains", "1500", "--torque", "--rolling", "0.2"],
            "--grains must be an integer in [1, 1000] with --rolling (got 1500)",
        ),
        (["--rolling", "0.2"], "--rolling needs the moment balance (--torque)"),
    ],
)
def test_rolling_options_are_checked_naming_the_option(
    capsys: pytest.CaptureFixture[str], argv: list[str], says: str
) -> None:
    code, out, err = run(capsys, "envelope", *argv)
    assert code == 2
    assert out == ""
    assert err == f"mumodel: error: {says}\n"


def test_grains_negligible_against_the_overweight_are_refused(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """HiGHS cannot resolve grains of 1e-20 g under 80.8 g (it returned no point, exit 70)."""
    code, out, err = run(capsys, "envelope", "--grains", "3", "--torque", "--mass", "1e-20")
    assert code == 2
    assert out == ""
    # 1e-12 x 80.8 g / 3 = 2.693e-11 g, rounded up so that the printed bound is allowed
    assert err.startswith("mumodel: error: --mass must be at least 2.7e-11 g for 3 grains")
    code, out, err = run(
        capsys, "envelope", "--grains", "3", "--mass", "1e-20", "--overweight", "0"
    )
    assert code == 0, err  # without overweight every force scales with the mass
