"""``mumodel ensemble`` end to end: outputs, progress on stderr only, one-line errors."""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from mumodel.numeric.cli import main
from mumodel.numeric.ensemble import draw_packings
from mumodel.numeric.packing import Packing
from mumodel.numeric.progress import progress_bar
from mumodel.numeric.solvers import solve

BASE = ["ensemble", "--configs", "40", "--grains", "8", "--seed", "3"]


def _reference(k: int, n: int, seed: int) -> np.ndarray:
    mu, sigma = draw_packings(k, n, (0.63, 0.73), (0.25, 0.27), seed)
    return solve(Packing.from_arrays(mu=mu, sigma=sigma, alpha=math.pi / 4), "linear").P


def test_json_has_mean_and_std_of_length_n(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*BASE, "--format", "json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["mean"]) == len(out["std"]) == 8
    P = _reference(40, 8, 3)
    np.testing.assert_allclose(out["mean"], P.mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(out["std"], P.std(axis=0), rtol=1e-9)
    np.testing.assert_allclose(out["quantiles"]["0.5"], np.median(P, axis=0), rtol=1e-12)
    assert out["quantile_method"] == "exact"
    assert out["parameters"]["mu_range"] == [0.63, 0.73]  # the paper's Fig. 2 defaults


def test_csv_and_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*BASE, "--format", "csv", "--quantiles", "0.1,0.9"]) == 0
    rows = list(csv.reader(io.StringIO(capsys.readouterr().out)))
    assert rows[0] == ["i", "filled_mass", "mean", "std", "min", "max", "q0.1", "q0.9"]
    assert len(rows) == 9
    assert main([*BASE]) == 0
    text = capsys.readouterr().out
    assert text.startswith("# 40 random packings of 8 grains")
    assert main([*BASE, "--no-quantiles", "--format", "csv"]) == 0
    assert capsys.readouterr().out.splitlines()[0] == "i,filled_mass,mean,std,min,max"


def test_histogram_method_reports_its_resolution(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*BASE, "--quantile-method", "histogram", "--format", "json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["quantile_method"] == "histogram"
    assert all(r > 0 for r in out["quantile_resolution"])


def test_progress_goes_to_stderr_only(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*BASE, "--progress", "always", "--format", "json"]) == 0
    cap = capsys.readouterr()
    json.loads(cap.out)  # stdout is pure JSON
    assert cap.err.startswith("\rmumodel ensemble:")  # a tqdm bar
    assert "| 40/40 [" in cap.err
    assert main([*BASE, "--quiet", "--format", "json"]) == 0
    assert capsys.readouterr().err == ""


def test_progress_auto_is_silent_off_a_terminal(capsys: pytest.CaptureFixture[str]) -> None:
    with progress_bar(2, "mumodel ensemble", delay=0.0) as bar:
        bar.update(1)
        bar.update(1)
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--mu-range", "0.7", "0.6"], "--mu-range needs LO <= HI"),
        (["--mu-range", "0.5", "1.2"], "--mu-range HI must be < tan(alpha)"),
        (["--mu-range", "nan", "0.7"], "mu-range must be a finite number"),
        (["--sigma-range", "-0.1", "0.2"], "--sigma-range LO must be >= 0"),
        (["--configs", "0"], "configs must be an integer >= 1"),
        (["--grains", "0"], "grains must be an integer >= 1"),
        (["--alpha", "90"], "alpha must lie in [1e-300, 90) degrees"),
        (["--mass", "-2"], "--mass must lie in [1e-300, 1e+300] g (got -2)"),
        (["--seed", "-1"], "seed must be an integer >= 0"),
        (["--quantiles", "2"], "mumodel: error: --quantiles must lie in [0, 1] (got 2)"),
        (["--quantiles", "0.5", "--no-quantiles"], "not allowed with argument"),
        (["--quiet", "--progress", "always"], "not allowed with argument"),
        (["--grains", "100001"], "grains must be an integer >= 1, <= 100000"),
        (["--mass", "1e300"], "--mass must be <= "),
        (["--overweight", "1e305"], "--overweight must be <= "),
        (["--workers", "0"], "argument --workers: workers must be an integer >= 1, <= 8"),
        (["--workers", "9"], "argument --workers: workers must be an integer >= 1, <= 8"),
    ],
)
def test_bad_input_one_line_exit_2(
    extra: list[str], needle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    try:
        code = main(["ensemble", *extra])
    except SystemExit as exc:  # argparse errors exit; model errors return 2
        code = int(exc.code or 0)
    assert code == 2
    err = capsys.readouterr().err
    assert err.startswith("mumodel: error:")
    assert needle in err
    assert err.count("\n") == 1


def test_console_script_runs() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "mumodel.numeric.cli", *BASE, "--format", "json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert len(json.loads(proc.stdout)["mean"]) == 8
    assert proc.stderr == ""
