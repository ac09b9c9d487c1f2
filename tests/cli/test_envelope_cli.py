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
