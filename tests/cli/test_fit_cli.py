"""``mumodel fit`` end to end: JSON keys, the plot, and every bad input (one line, exit 2,
nothing written)."""

from __future__ import annotations

import errno
import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from cli_run import run_exit

from mumodel.numeric.cli import main
from mumodel.numeric.fit import FitSetup, make_model


def _write(path: Path, x: np.ndarray, y: np.ndarray, u: np.ndarray | None = None) -> Path:
    head = "filled_mass,apparent_mass" + (",uncertainty" if u is not None else "")
    lines = [head]
    for k in range(x.size):
        row = f"{float(x[k])!r},{float(y[k])!r}" + (f",{float(u[k])!r}" if u is not None else "")
        lines.append(row)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


@pytest.fixture
def profile_csv(tmp_path: Path) -> Path:
    x = np.asarray(10.0 * np.arange(1, 41), dtype=np.float64)
    y, _ = make_model("profile", FitSetup(overweight=80.8, sigma=0.25)).evaluate(
        np.array([0.65, 0.1, 0.5]), x
    )
    y = y + np.random.default_rng(3).normal(0.0, 0.3, x.size)
    return _write(tmp_path / "profile.csv", x, y, np.full(x.size, 0.3))


def test_json_has_the_documented_keys(
    capsys: pytest.CaptureFixture[str], profile_csv: Path
) -> None:
    code, out, err = run_exit(
        capsys,
        "fit",
        str(profile_csv),
        "--model",
        "profile",
        "--overweight",
        "80.8",
        "--sigma",
        "0.25",
        "--format",
        "json",
    )
    assert code == 0, err
    doc = json.loads(out)
    for key in (
        "model",
        "parameters",
        "correlation",
        "chi2",
        "dof",
        "reduced_chi2",
        "uncertainty",
        "curve",
        "residuals",
        "derived",
        "janssen",
        "warnings",
    ):
        assert key in doc, key
    assert doc["model"] == "profile"
    assert set(doc["parameters"]) == {"mu0", "b", "c"}
    assert all(set(v) == {"value", "stderr"} for v in doc["parameters"].values())
    assert doc["correlation"]["names"] == ["mu0", "b", "c"]
    assert np.allclose(np.diag(doc["correlation"]["matrix"]), 1.0)
    assert doc["uncertainty"] == "given"
    assert doc["dof"] == 40 - 3
    assert doc["parameters"]["b"]["value"] == pytest.approx(0.1, abs=0.03)
    for key in ("P_inf", "decay_length", "kJ_paper", "kJ_depth"):
        assert doc["derived"][key]["value"] > 0
    assert doc["janssen"]["chi2"] > doc["chi2"]  # the overshoot is beyond Janssen
    assert len(doc["residuals"]["residual"]) == 40


def test_a_decay_length_is_given_where_the_decay_factor_rounds_to_1(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """Apparent mass 5 x the filled mass fits mu near 0, where t rounds to 1: -ln t lost every
    digit and the finite decay length came out as none. It is m zeta lambda_h / d, the grains
    per e-fold in depth times the grain mass (zeta = (1 + sin 45)/cos 45 grains per d)."""
    data = tmp_path / "linear.csv"
    rows = "".join(f"{10 * j},{50 * j},1\n" for j in range(1, 11))
    data.write_text("filled_mass,apparent_mass,uncertainty\n" + rows, encoding="utf-8")
    code, out, err = run_exit(capsys, "fit", str(data), "--model", "homogeneous",
                              "--format", "json")  # fmt: skip
    assert code == 0, err
    derived = json.loads(out)["derived"]
    assert derived["decay_factor"]["value"] == 1.0
    zeta = (1 + math.sin(math.pi / 4)) / math.cos(math.pi / 4)
    assert derived["decay_length"]["value"] == pytest.approx(
        10.0 * zeta * derived["decay_length_depth"]["value"], rel=1e-12
    )


def test_table_says_estimated_and_interpolated(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    x = np.asarray(7.5 * np.arange(1, 31), dtype=np.float64)
    y, _ = make_model("homogeneous", FitSetup()).evaluate(np.array([0.6, 0.3]), x)
    path = _write(tmp_path / "h.csv", x, y + np.random.default_rng(1).normal(0, 0.2, x.size))
    code, out, err = run_exit(capsys, "fit", str(path), "--model", "homogeneous")
    assert code == 0, err
    assert "uncertainty: estimated from residuals" in out
    assert "linear interpolation between contacts" in out
    assert "Janssen" in out


def test_plot_is_written(
    capsys: pytest.CaptureFixture[str], profile_csv: Path, tmp_path: Path
) -> None:
    png = tmp_path / "sub" / "fit.png"
    code, _, err = run_exit(
        capsys,
        "fit",
        str(profile_csv),
        "--model",
        "profile",
        "--overweight",
        "80.8",
        "--fit-sigma",
        "--plot",
        str(png),
    )
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in png.parent.iterdir()] == ["fit.png"]


def test_vertical_convention_runs(capsys: pytest.CaptureFixture[str], profile_csv: Path) -> None:
    code, out, err = run_exit(
        capsys,
        "fit",
        str(profile_csv),
        "--model",
        "homogeneous",
        "--apparent",
        "vertical",
        "--overweight",
        "80.8",
        "--format",
        "json",
    )
    assert code == 0, err
    assert json.loads(out)["settings"]["apparent"] == "vertical"


GOOD = "filled_mass,apparent_mass\n10,8.1\n20,15.0\n30,21.0\n"

BAD_FILES = {
    "missing column": ("filled_mass,uncertainty\n10,1\n", "missing column 'apparent_mass'"),
    "misnamed column": (
        "filled_mass,apparent mass\n10,8\n",
        "missing column 'apparent_mass' and unknown column 'apparent mass'",
    ),
    "empty file": ("", "is empty"),
    "only a header": ("filled_mass,apparent_mass\n", "no data rows"),
    "non-numeric": (GOOD + "40,heavy\n", "row 4 (line 5): apparent_mass must be a number"),
    "NaN cell": (GOOD + "nan,30\n", "row 4 (line 5): filled_mass must be a finite number"),
    "empty cell": ("filled_mass,apparent_mass\n10,\n20,1\n", "row 1 (line 2): apparent_mass"),
    "negative filled": (GOOD + "-10,3\n", "row 4 (line 5): filled_mass must lie in [0, 1e+30] g"),
    "negative apparent": (
        GOOD + "40,-3\n",
        "row 4 (line 5): apparent_mass must lie in [0, 1e+30] g",
    ),
    "zero uncertainty": (
        "filled_mass,apparent_mass,uncertainty\n10,8,0\n",
        "uncertainty must lie in [1e-30, 1e+30] g (got 0)",
    ),
    "ragged row": (GOOD + "40\n", "row 4 (line 5) has 1 cells"),
    "fewer points than parameters": (
        "filled_mass,apparent_mass,uncertainty\n10,8,1\n20,15,1\n",
        "at least 3 points",
    ),
}


@pytest.mark.parametrize("case", list(BAD_FILES))
def test_bad_data_is_one_line_and_writes_nothing(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, case: str
) -> None:
    text, expected = BAD_FILES[case]
    path = tmp_path / "data.csv"
    path.write_text(text, encoding="utf-8")
    plot = tmp_path / "out.png"
    code, out, err = run_exit(
        capsys, "fit", str(path), "--model", "profile", "--sigma", "0.25", "--plot", str(plot)
    )
    assert code == 2
    assert out == ""
    assert err.startswith("mumodel: error: ")
    assert len(err.strip().splitlines()) == 1
    assert expected in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data.csv"]


def test_binary_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "data.csv"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR")
    code, out, err = run_exit(capsys, "fit", str(path), "--model", "homogeneous")
    assert (code, out) == (2, "")
    assert "binary file" in err
    assert len(err.strip().splitlines()) == 1


def test_latin1_file_is_not_text(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "data.csv"
    path.write_bytes("filled_mass,apparent_mass\n10,8\xb0\n".encode("latin-1"))
    code, _, err = run_exit(capsys, "fit", str(path), "--model", "homogeneous")
    assert code == 2
    assert "not UTF-8 text" in err


@pytest.mark.parametrize("kind", ["missing", "directory", "under a file", "permission"])
def test_unreadable_path(
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    tmp_path: Path,
    kind: str,
) -> None:
    path = tmp_path / "data.csv"
    if kind == "directory":
        path.mkdir()
    elif kind == "under a file":
        path.write_text(GOOD, encoding="utf-8")
        path = path / "data.csv"
    elif kind == "permission":
        path.write_text(GOOD, encoding="utf-8")
        path.chmod(0)
        if os.access(path, os.R_OK):  # root reads it all the same: open refuses as it would
            opened = Path.open

            def refuse(self: Path, *args: Any, **kwargs: Any) -> Any:
                if self == path:
                    raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(self))
                return opened(self, *args, **kwargs)

            monkeypatch.setattr(Path, "open", refuse)
    code, out, err = run_exit(capsys, "fit", str(path), "--model", "homogeneous")
    assert (code, out) == (2, "")
    assert err.startswith(f"mumodel: error: DATA {path}")
    if kind == "permission":
        assert "cannot be read (permission denied)" in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--model", "profile"], "--sigma"),
        (["--model", "homogeneous", "--mass", "0"], "--mass must lie in [1e-30, 1e+30] g"),
        (["--model", "homogeneous", "--alpha", "95"], "alpha must lie in [1e-06, 90)"),
        (["--model", "homogeneous", "--overweight", "-1"], "--overweight must lie in [0, 1e+30] g"),
        (["--model", "homogeneous", "--sigma", "nan"], "sigma must be a finite number"),
        (["--model", "homogeneous", "--plot", "fit.jpg"], "plot must be a file name ending"),
        (["--model", "cubic"], "invalid choice"),
        (["--model", "homogeneous", "--fit-sigma"], "--fit-sigma belongs to --model profile"),
    ],
)
def test_bad_options(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: list[str], expected: str
) -> None:
    path = tmp_path / "data.csv"
    path.write_text(GOOD, encoding="utf-8")
    code, out, err = run_exit(capsys, "fit", str(path), *args)
    assert (code, out) == (2, "")
    assert err.startswith("mumodel: error: ")
    assert expected in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data.csv"]


def test_fit_does_not_import_sympy(tmp_path: Path) -> None:
    path = tmp_path / "data.csv"
    path.write_text(GOOD, encoding="utf-8")
    code = (
        "import sys\n"
        "from mumodel.numeric.cli import main\n"
        f"assert main(['fit', {str(path)!r}, '--model', 'homogeneous']) == 0\n"
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('sympy', 'matplotlib'))\n"
        "assert not bad, bad[:5]\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr


def test_three_points_report_finite_numbers(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "data.csv"
    path.write_text(GOOD, encoding="utf-8")
    code, out, err = run_exit(
        capsys, "fit", str(path), "--model", "homogeneous", "--format", "json"
    )
    assert code == 0, err
    doc = json.loads(out)
    assert doc["dof"] == 1
    assert all(math.isfinite(v["value"]) for v in doc["parameters"].values())


def test_inadmissible_best_fit_is_an_error(
    capsys: pytest.CaptureFixture[str], profile_csv: Path, tmp_path: Path
) -> None:
    """A top contact with mu = 2 > tan(10 deg) pulls on the wall: no fit is shown."""
    plot = tmp_path / "fit.png"
    code, out, err = run_exit(
        capsys,
        "fit",
        str(profile_csv),
        "--model",
        "homogeneous",
        "--top-mu",
        "2",
        "--top-alpha",
        "10",
        "--overweight",
        "50",
        "--plot",
        str(plot),
    )
    assert (code, out) == (2, "")
    assert "cannot hold" in err
    assert len(err.strip().splitlines()) == 1
    assert not plot.exists()


def test_svg_plot_is_written(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "data.csv"
    path.write_text(GOOD, encoding="utf-8")
    svg = tmp_path / "x.svg"
    code, _, err = run_exit(capsys, "fit", str(path), "--model", "homogeneous", "--plot", str(svg))
    assert code == 0, err
    assert b"<svg" in svg.read_bytes()[:2000]


@pytest.mark.parametrize("kind", ["link", "folder"])
def test_a_plot_path_that_cannot_be_replaced_names_plot(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, kind: str
) -> None:
    path = tmp_path / "data.csv"
    path.write_text(GOOD, encoding="utf-8")
    plot = tmp_path / "fit.png"
    if kind == "link":
        (tmp_path / "real.png").write_text("mine")
        plot.symlink_to(tmp_path / "real.png")
    else:
        plot.mkdir()
    code, out, err = run_exit(capsys, "fit", str(path), "--model", "homogeneous", "--plot",
                              str(plot))  # fmt: skip
    assert (code, out) == (74, "")
    line = err.strip()
    assert "\n" not in line
    assert line.startswith(f"mumodel: error: --plot: {plot} ")
    assert "--out" not in line
    assert ".fit.png." not in line
    assert "mumodel-" not in line
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["data.csv", "fit.png"] + (["real.png"] if kind == "link" else [])
    )


def test_a_tiny_grain_mass_states_the_bound_not_a_huge_count(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "data.csv"
    path.write_text(GOOD, encoding="utf-8")
    code, out, err = run_exit(capsys, "fit", str(path), "--model", "homogeneous", "--mass",
                              "1e-300")  # fmt: skip
    assert (code, out) == (2, "")
    line = err.strip()
    assert "--mass" in line
    assert len(line) < 300
    assert re.search(r"[0-9]{20}", line) is None, line


def test_fit_help_states_every_range_of_the_table(capsys: pytest.CaptureFixture[str]) -> None:
    from mumodel.numeric.limits import DATA_MASS_MIN, RANGES

    code, out, _ = run_exit(capsys, "fit", "--help")
    assert code == 0
    text = " ".join(out.split())
    for option, interval in RANGES["fit"].items():
        assert f"--{option}" in text
        assert str(interval) in text, (option, str(interval))
    for column, interval in RANGES["data"].items():
        # a mass column holds 0 or values from DATA_MASS_MIN (between, the reader refuses)
        shown = (
            f"{column} 0 or in [{DATA_MASS_MIN:g}, {interval.hi:g}] g"
            if interval.lo == 0
            else f"{column} in {interval}"
        )
        assert shown in text, column


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--overweight", "1e160"], "--overweight must lie in [0, 1e+30] g (got 1e160)"),
        (["--sigma", "1e15"], "--sigma must lie in [0, 1e+06] (got 1e15)"),
        (["--mass", "1e31"], "--mass must lie in [1e-30, 1e+30] g (got 1e31)"),
        (["--top-mu", "1e7"], "--top-mu must lie in [0, 1e+06] (got 1e7)"),
        (["--top-alpha", "90"], "--top-alpha must lie in [1e-06, 90) degrees (got 90)"),
        (["--alpha", "-1e-200"], "--alpha must lie in [1e-06, 90) degrees (got -1e-200)"),
    ],
)
def test_options_outside_the_range_table(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: list[str], message: str
) -> None:
    path = tmp_path / "data.csv"
    path.write_text(GOOD, encoding="utf-8")
    code, out, err = run_exit(capsys, "fit", str(path), "--model", "homogeneous", *args)
    assert (code, out) == (2, "")
    assert err.strip() == f"mumodel: error: {message}"


@pytest.mark.parametrize(
    ("text", "args"),
    [
        (GOOD, ["--alpha", "1e-200"]),
        (GOOD, ["--overweight", "1e30"]),
        ("filled_mass,apparent_mass\n10,1e30\n20,1e30\n30,1e30\n", []),
        ("filled_mass,apparent_mass,uncertainty\n10,8,1e-30\n20,15,1e-30\n30,21,1e-30\n", []),
        ("filled_mass,apparent_mass\n10,8\n20,15\n30,21\n40,25\n", ["--model", "profile",
                                                                    "--sigma", "0.25"]),
        ("filled_mass,apparent_mass\n10,7\n20,14\n30,21\n40,28\n50,35\n", ["--sigma", "0.1"]),
    ],
)  # fmt: skip
def test_fits_at_the_edges_print_no_traceback_and_no_nan(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, text: str, args: list[str]
) -> None:
    path = tmp_path / "data.csv"
    path.write_text(text, encoding="utf-8")
    model = [] if "--model" in args else ["--model", "homogeneous"]
    for fmt in ("table", "json"):
        code, out, err = run_exit(capsys, "fit", str(path), *model, *args, "--format", fmt)
        assert code in (0, 2), err
        assert "Traceback" not in err
        if code == 0:
            assert re.search(r"(?i)\b(nan|inf)\b", out) is None, out[:2000]
        else:
            assert out == ""
            assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ("40,1e160", "apparent_mass must lie in [0, 1e+30] g (got 1e160)"),
        ("40,25,1e-320", "uncertainty must lie in [1e-30, 1e+30] g (got 1e-320)"),
    ],
)
def test_data_outside_the_range_table(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, row: str, message: str
) -> None:
    path = tmp_path / "data.csv"
    head = "filled_mass,apparent_mass" + (",uncertainty" if row.count(",") == 2 else "")
    rest = "".join(f"{line},1\n" if row.count(",") == 2 else f"{line}\n"
                   for line in ("10,8", "20,15", "30,21"))  # fmt: skip
    path.write_text(f"{head}\n{rest}{row}\n", encoding="utf-8")
    code, out, err = run_exit(capsys, "fit", str(path), "--model", "homogeneous")
    assert (code, out) == (2, "")
    assert err.strip().endswith(f"row 4 (line 5): {message}")


def test_exact_data_report_zero_errors_without_nan(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """Data written by ``mumodel solve --mu 0.6 --sigma 0.3`` (17 digits: exact)."""
    code, out, _ = run_exit(capsys, "solve", "--mu", "0.6", "--sigma", "0.3", "--format", "csv")
    assert code == 0
    rows = [line.split(",") for line in out.strip().splitlines()]
    head = rows[0]
    fm, p = head.index("filled_mass"), head.index("P")
    path = tmp_path / "exact.csv"
    path.write_text("filled_mass,apparent_mass\n" + "".join(f"{r[fm]},{r[p]}\n" for r in rows[1:]))
    code, out, err = run_exit(capsys, "fit", str(path), "--model", "homogeneous")
    assert code == 0, err
    assert re.search(r"(?i)\bnan\b", out) is None, out
    assert "undefined" not in out
    assert "chi2 = 0" in out


def test_a_subnormal_grain_mass_is_refused_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """5e-324 g is below the lightest grain the fit takes (squares of such masses underflow);
    40 g / 5e-324 g once gave a NaN grain count and a ValueError traceback."""
    data = tmp_path / "d.csv"
    data.write_text("filled_mass,apparent_mass\n10,8\n20,15\n30,21\n40,25\n")
    code, _, err = run_exit(capsys, "fit", str(data), "--model", "homogeneous", "--mass", "5e-324")
    assert code == 2
    assert err.count("\n") == 1
    assert "--mass must lie in [1e-30, 1e+30] g (got 5e-324)" in err


def test_data_lighter_than_the_fit_resolves_is_refused_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Masses of 1e-300 g have squares that underflow: the covariance divided by zero, with
    NumPy's warnings on stderr."""
    data = tmp_path / "d.csv"
    data.write_text("filled_mass,apparent_mass\n0,0\n1e-300,1e-300\n2e-300,1.9e-300\n")
    code = main(["fit", str(data), "--model", "homogeneous", "--mass", "1e-30"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1
    assert "row 2 (line 3): filled_mass must be 0 or at least 1e-30 g (got 1e-300)" in err


def test_a_plot_of_many_points_draws_a_thinned_subset_and_says_so() -> None:
    from mumodel.numeric.figures.fitplot import PLOT_POINTS, draw_fit
    from mumodel.numeric.fit import MeasuredCurve, fit_curve

    n = PLOT_POINTS + 3
    x = np.linspace(10.0, 500.0, n)
    y = 80.0 * -np.expm1(-x / 150.0)
    res = fit_curve(MeasuredCurve(x, y, None), "homogeneous", FitSetup())
    fig = draw_fit(res)
    top = fig.axes[0]
    drawn = [np.asarray(ln.get_xdata()) for ln in top.get_lines() if ln.get_marker() == "o"]
    assert [d.size for d in drawn] == [PLOT_POINTS]
    assert (drawn[0][0], drawn[0][-1]) == (x[0], x[-1])  # evenly spaced, both ends
    legend = top.get_legend()
    assert legend is not None
    labels = [t.get_text() for t in legend.get_texts()]
    assert any(f"{PLOT_POINTS} of {n} points drawn" in t for t in labels)


def test_a_grain_mass_too_small_names_the_bound_that_works(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # 1000010 g of 10 g grains is 100001 grains, one more than the fit builds: the bound is
    # 1000010 / 100000 = 10.0001 g, printed so that it is itself allowed
    data = tmp_path / "deep.csv"
    data.write_text("filled_mass,apparent_mass\n10,5\n20,9\n1000010,50\n", encoding="utf-8")
    code, _, err = run_exit(capsys, "fit", str(data), "--model", "homogeneous")
    assert code == 2
    assert "must be at least 10.0001 g for these data (got 10 g)" in err
    assert "needs 100001 grains" in err
