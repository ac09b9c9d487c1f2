"""End-to-end tests of ``mumodel solve`` and ``mumodel kj``, including every bad input."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest
from cli_run import run_exit

from mumodel.numeric.cli import main

PYPROJECT = Path(__file__).resolve().parents[2] / "pyproject.toml"  # not a paper


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_solve_defaults_are_fig4(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "solve", "--format", "json")
    assert code == 0
    data = json.loads(out)
    params = data["parameters"]
    # Sec. 2.2 / caption of Fig. 4: 50 grains of 10 g, sigma 0.25, mu 0.65, alpha pi/4
    assert (params["grains"], params["mass"], params["sigma"], params["mu"]) == (50, 10, 0.25, 0.65)
    assert params["alpha_deg"] == 45
    for key in ("P", "N", "vertical", "filled_mass"):
        assert len(data[key]) == 50
    assert data["filled_mass"][-1] == 500


def test_solve_json_matches_python_api(capsys: pytest.CaptureFixture[str]) -> None:
    from mumodel.numeric.packing import Packing
    from mumodel.numeric.solvers import solve

    code, out, _ = run(
        capsys,
        "solve",
        "--grains",
        "7",
        "--overweight",
        "80.8",
        "--mu-b",
        "-0.1",
        "--mu-c",
        "0.5",
        "--method",
        "linear",
        "--format",
        "json",
    )
    assert code == 0
    ref = solve(Packing.profile(grains=7, b=-0.1, c=0.5, P0=80.8), "mpmath")
    assert json.loads(out)["P"] == pytest.approx(ref.P[0].tolist(), rel=1e-12)


@pytest.mark.parametrize("method", ["iterative", "closed", "linear", "mpmath"])
def test_solve_methods_agree(capsys: pytest.CaptureFixture[str], method: str) -> None:
    code, out, _ = run(capsys, "solve", "--grains", "12", "--method", method, "--format", "json")
    assert code == 0
    P = json.loads(out)["P"]
    # saturation approached from below: m/(2 sigma vartheta) = 80.81 g (Sec. 2.2)
    assert 0 < P[0] < P[-1] < 10 / (0.5 * 0.35 * math.sqrt(0.5))


def test_solve_table_and_csv(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "solve", "--grains", "3")
    assert code == 0
    cols = ["i", "mu", "filled_mass", "P", "F", "N", "W", "vertical", "moment_residual"]
    assert out.splitlines()[1].split() == cols
    code, out, _ = run(capsys, "solve", "--grains", "3", "--format", "csv")
    lines = out.strip().splitlines()
    assert lines[0] == ",".join(cols)
    assert len(lines) == 4


def test_top_contact_options(capsys: pytest.CaptureFixture[str]) -> None:
    base = ["solve", "--grains", "2", "--overweight", "50", "--format", "json"]
    _, a, _ = run(capsys, *base)
    _, b, _ = run(capsys, *base, "--top-mu", "0.2", "--top-alpha", "30")
    pa, pb = json.loads(a), json.loads(b)
    assert pb["parameters"]["top_mu"] == 0.2
    assert pa["P"][0] != pb["P"][0]


def test_kj_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "kj", "--mu", "0.65", "--mu-w", "0.25", "--format", "json")
    assert code == 0
    row = json.loads(out)["rows"][0]
    s = math.sqrt(0.5)
    vt, eta, zeta, x = 0.35 * s, 1.65 / 0.35, (1 + s) / s, 1.65 / 0.35 / 0.25
    # eq. (kj) by hand, and the depth-based zeta ln(...)/(2 mu_w)
    assert row["kJ_paper"] == pytest.approx(vt * zeta / 2 * (x + 1) * math.log((x + 1) / (x - 1)))
    assert row["kJ_depth"] == pytest.approx(
        zeta * math.log((eta + 0.25) / (eta - 0.25)) / 0.5, rel=1e-13
    )


def test_kj_range_syntax(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "kj", "--mu", "0.5,0.65", "--mu-w", "0.1:0.3:5", "--format", "csv")
    assert code == 0
    assert len(out.strip().splitlines()) == 1 + 2 * 5


BAD = [
    (["solve", "--grains", "0"], "grains"),
    (["solve", "--grains", "-3"], "grains"),
    (["solve", "--grains", "abc"], "grains"),
    (["solve", "--mass", "-1"], "--mass must lie in [1e-300, 1e+300]"),
    (["solve", "--mass", "nan"], "mass must be a finite number"),
    (["solve", "--mu", "nan"], "mu must be a finite number"),
    (["solve", "--mu", "x"], "mu must be a number"),
    (["solve", "--alpha", "0"], "alpha must lie in [1e-300, 90)"),
    (["solve", "--alpha", "90"], "alpha must lie in [1e-300, 90)"),
    (["solve", "--alpha", "120"], "alpha must lie in [1e-300, 90)"),
    (["solve", "--top-alpha", "95"], "--top-alpha must lie in [1e-300, 90)"),
    (["solve", "--mu", "-0.2"], "--mu must lie in [0, 1e+06]"),
    (["solve", "--sigma", "-0.1"], "--sigma must lie in [0, 1e+06]"),
    (["solve", "--top-mu", "-1"], "--top-mu must lie in [0, 1e+06]"),
    (["solve", "--overweight", "-5"], "--overweight must lie in [0, 1e+300]"),
    (["solve", "--method", "magic"], "invalid choice"),
    (["solve", "--torque", "--method", "mpmath"], "--method solves the mu-model; --torque has"),
    (["solve", "--format", "xml"], "invalid choice"),
    (["solve", "--mu", "1.5", "--grains", "5"], "wall at grain 0 would pull"),
    (
        ["solve", "--grains", "5", "--top-alpha", "1e-300", "--overweight", "80.8"],
        "mu_{-1,0} = 0.65 exceeds tan(top_alpha) = 1.74533e-302",  # the top angle, not alpha
    ),
    (["solve", "--sigma", "6", "--overweight", "500", "--grains", "5"], "in tension"),
    (["solve", "--mu", "1", "--method", "closed"], "singular at mu = tan(alpha)"),
    (["kj", "--mu", "0.65", "--mu-w", "0"], "error: --mu-w must be > 0"),
    (["kj", "--mu", "0.65", "--mu-w", "5"], "error: --mu-w must lie in (0, eta (1 - 1e-06))"),
    # eta(0.5, 45 degrees) is 3 exactly and 3.0000000000000004 in doubles: k_J is infinite there
    (
        ["kj", "--mu", "0.5", "--mu-w", "3"],
        "(0, eta (1 - 1e-06)) = (0, 2.999997000000001) for mu = 0.5",
    ),
    # nearer than that the logarithm, and nearer tan(alpha) the division by vartheta, cost
    # k_J digits: at mu = 1 - 1e-14 it came out 0.4 % off 60-digit mpmath, without a word
    (["kj", "--mu", "0.5", "--mu-w", "2.999999"], "(0, eta (1 - 1e-06))"),
    (["kj", "--mu", "0.99999999999999", "--mu-w", "0.25"], "[0, tan(alpha) (1 - 1e-06)]"),
    (["kj", "--mu", "1.2", "--mu-w", "0.2"], "error: --mu must lie in [0, tan(alpha))"),
    (["kj", "--mu", "0.5", "--mu-w", "0.2", "--alpha", "90"], "alpha must lie in [1e-300, 90)"),
    # 5e-324 degrees is 0 radians: the library said "alpha ... (got 0)", naming no option
    (
        ["kj", "--mu", "0", "--mu-w", "0.1", "--alpha", "5e-324"],
        "--alpha must lie in [1e-300, 90) degrees (got 5e-324)",
    ),
    (["solve", "--top-alpha", "5e-324"], "--top-alpha must lie in [1e-300, 90) degrees"),
    # the bound and the value in full where %g would print them alike ("-0.1 ... >= -0.1")
    (
        ["solve", "--mu", "0.1", "--mu-b", "-0.1000000000000001", "--mu-c", "0"],
        "--mu-b = -0.1000000000000001 makes mu_{0,1}",
    ),
    (["solve", "--mu", "0.5", "--mu-b", "1e6"], "mu_{0,1} = 1000000.5 > 1e+06"),
    (
        ["kj", "--mu", "0.9999999999999999", "--mu-w", "0.1"],
        "[0, tan(alpha)) = [0, 0.9999999999999999) for k_J (got 0.9999999999999999)",
    ),
    (
        ["solve", "--torque", "--overweight", "1e100"],
        "--overweight must be at most 1e+12 times the grains' weight with the moment balance, "
        "5e+14 g (got 1e+100)",
    ),
    (
        ["ensemble", "--alpha", "1e-320", "--mu-range", "0", "0", "--sigma-range", "0", "0"],
        "--alpha must lie in [1e-300, 90) degrees (got 1e-320)",
    ),
    (["kj", "--mu", "0.5", "--mu-w", "1:2"], "START:STOP:NUM"),
    (["kj", "--mu", "", "--mu-w", "0.2"], "at least one number"),
    (["kj", "--mu", "0.65,,", "--mu-w", "0.2"], "empty item"),
    # 0.65 + 0.1 exp(-c 49) <= 1e6 at the 50th contact: c >= -ln((1e6 - 0.65)/0.1)/49
    (["solve", "--mu-b", "0.1", "--mu-c", "-1000"], "--mu-c must be >= -0.32894 "),
    (["solve", "--mu-b", "-0.1", "--mu-c", "-1000"], "--mu-c must be >= -0.0382 "),
    (["solve", "--grains", "20000000"], "<= 2000000"),
    (
        ["solve", "--mu", "0.9999999999", "--method", "closed"],
        "inaccurate where |vartheta| < 1e-06 max(sin(alpha), mu cos(alpha))",
    ),
    (["solve", "--mu", "1", "--method", "mpmath"], "singular at mu = tan(alpha)"),
    (["solve", "--grains", "300000", "--method", "mpmath"], "at most 200000"),
    (["ensemble", "--bins", "1"], "bins must be an integer >= 2"),
    (["figures", "--format", "png,,"], "separated by commas"),
    (["verify", "--paper", str(PYPROJECT)], "holds none of the mu-model paper"),
    (["kj", "--mu-w", "0.2"], "required"),
]


@pytest.mark.parametrize(("argv", "message"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_one_line_exit_2(
    capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    code, out, err = run_exit(capsys, *argv)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) <= 2  # argparse may print a usage line before the error line
    assert lines[-1].startswith("mumodel: error:")
    assert message in lines[-1]
    assert "Traceback" not in err


def test_console_script_runs_in_a_subprocess() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "mumodel.numeric.cli", "solve", "--grains", "0"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert proc.stderr.startswith("mumodel: error:")


def test_numeric_commands_do_not_import_sympy() -> None:
    """Start-up of numeric commands must not pay for SymPy (DESIGN.md, data flow)."""
    code = (
        "import sys\n"
        "from mumodel.numeric.cli import main\n"
        "assert main(['solve', '--grains', '3', '--format', 'csv']) == 0\n"
        "assert main(['kj', '--mu', '0.6', '--mu-w', '0.2']) == 0\n"
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('sympy', 'matplotlib'))\n"
        "assert not bad, bad[:5]\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr


@pytest.mark.parametrize("command", ["figures", "reproduce", "derive"])
def test_unwritable_out_is_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, command: str
) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder", encoding="utf-8")
    code, _, err = run_exit(capsys, command, "--out", str(blocker / "sub"))
    assert code != 0
    assert err.strip().startswith("mumodel: error:")
    assert len(err.strip().splitlines()) == 1
    assert "Traceback" not in err


def test_full_disk_on_stdout_is_one_line() -> None:
    if not Path("/dev/full").exists():
        pytest.skip("/dev/full is not available")
    with open("/dev/full", "w") as full:
        proc = subprocess.run(
            [sys.executable, "-m", "mumodel.numeric.cli", "solve", "--format", "json"],
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
            check=False,
        )
    assert proc.returncode == 74  # the I/O status (README, "Exit statuses")
    assert proc.stderr.strip() == "mumodel: error: cannot write output: No space left on device"


@pytest.mark.parametrize(
    "argv",
    [["pack", "--grains", "5"], ["derive"], ["figures"], ["reproduce"], ["network", "draw", "p"]],
)
def test_an_empty_out_is_refused_not_taken_for_the_current_folder(
    argv: list[str],
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    tmp_path: Path,
) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        main([*argv, "--out", ""])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.endswith("argument --out: out must name a file or folder (got an empty string)\n")
    assert err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["kj", "--mu", "0.9999999999999999", "--mu-w", "0.3"], "(got 0.9999999999999999)"),
        (["ensemble", "--quantiles", "1.0000001"], "(got 1.0000001)"),
    ],
)
def test_a_value_just_outside_a_bound_is_not_shown_rounded_onto_it(
    argv: list[str], needle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run_exit(capsys, *argv)
    assert (code, out) == (2, "")
    assert needle in err
    assert err.count("\n") == 1


@pytest.mark.parametrize(
    "argv",
    [
        ["solve", "--grains", "3", "--mu-b", "-0.1", "--mu-c", "-5"],
        ["solve", "--grains", "3", "--mu", "1e-320", "--mu-b", "-1e6"],  # a subnormal mu0
        # b exp(-c i) in range, exp(-c i) beyond the doubles
        [
            "solve",
            "--grains",
            "3",
            "--alpha",
            "89.99",
            "--mu",
            "0",
            "--mu-b",
            "1.2e-305",
            "--mu-c",
            "-357.962",
        ],
        ["kj", "--mu", "0.65", "--mu-w", "1e-302"],
        ["envelope", "--grains", "3", "--overweight", "1", "--mass", "3.33e-13"],
        ["envelope", "--grains", "6", "--mass", "1.67e293"],
        ["ensemble", "--configs", "10", "--mass", "1e299"],
    ],
)
def test_the_bound_an_error_prints_is_itself_allowed(
    capsys: pytest.CaptureFixture[str], argv: list[str]
) -> None:
    code, _, err = run_exit(capsys, *argv)
    assert code == 2
    bound = re.search(r"must be (?:>=|<=|at least|at most) (\S+)", err)
    assert bound is not None, err
    code, out, err = run_exit(capsys, *argv[:-1], bound.group(1).rstrip(":"))
    assert code == 0, err
    assert out


def test_kj_takes_the_documented_smallest_wall_friction(capsys: pytest.CaptureFixture[str]) -> None:
    # README: at 45 degrees the bound of the lengths binds, max(eta/zeta, 1/(vartheta zeta))
    # / 2e300, with zeta = (1 + sin(a))/cos(a) (the paper's: grains d/zeta apart in depth),
    # vartheta = sin(a) - mu cos(a) and
    # eta = (1 + mu tan(a))/(tan(a) - mu)
    a, mu = math.radians(45.0), 0.65
    zeta = (1 + math.sin(a)) / math.cos(a)
    vartheta = math.sin(a) - mu * math.cos(a)
    eta = (1 + mu * math.tan(a)) / (math.tan(a) - mu)
    low = max(eta / zeta, 1 / (vartheta * zeta)) / 2e300
    code, out, err = run_exit(capsys, "kj", "--mu", "0.65", "--mu-w", f"{low * 1.0001!r}")
    assert code == 0, err
    assert out
    code, _, err = run_exit(capsys, "kj", "--mu", "0.65", "--mu-w", f"{low * 0.9999!r}")
    assert code == 2
    assert "the Janssen lengths d/(2 mu_w k_J) must stay below 1e+300 d" in err


def test_kj_near_90_degrees_refuses_a_subnormal_wall_friction(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # there the bound of the lengths is 4.4e-314, among the subnormal numbers (k_J was inf)
    argv = ("kj", "--alpha", "89.99999999999", "--mu", "0.65", "--mu-w", "4.37e-314")
    code, out, err = run_exit(capsys, *argv)
    assert code == 2
    assert out == ""
    assert "--mu-w cos(alpha)/max(eta, 1) must be at least 1e-306" in err


def test_kj_at_its_smallest_wall_friction_keeps_its_digits_near_90_degrees(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # k_J tends to a constant as mu_w -> 0: at the bound it must equal k_J at 1e-100 (with
    # mu = 0, eta ~ cos(alpha) and mu_w cos(alpha) went subnormal: 0.3 % off)
    argv = ("kj", "--alpha", "89.99999999999999", "--mu", "0", "--format", "json")
    code, _, err = run_exit(capsys, *argv, "--mu-w", "1e-320")
    assert code == 2
    bound = re.search(r"must be >= (\S+)", err)
    assert bound is not None, err
    values = []
    for mu_w in (bound.group(1), "1e-100"):
        code, out, err = run_exit(capsys, *argv, "--mu-w", mu_w)
        assert code == 0, err
        values.append(json.loads(out)["rows"][0]["kJ_paper"])
    assert values[0] == pytest.approx(values[1], rel=1e-12)
