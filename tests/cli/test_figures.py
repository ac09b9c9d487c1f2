"""Figures 2-7: data against direct solver runs, files, captions, CLI and atomicity."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest

from mumodel.numeric.cli import main
from mumodel.numeric.ensemble import draw_packings
from mumodel.numeric.figures import REPRODUCED, figure_data, make_figures
from mumodel.numeric.figures.data import FIG2_SEED, FIG3_CHOICES, FigureOptions
from mumodel.numeric.packing import Packing
from mumodel.numeric.paper import FIG2
from mumodel.numeric.solvers import solve


def _csv(path: Path) -> tuple[list[str], list[list[str]]]:
    rows = list(csv.reader(io.StringIO(path.read_text(encoding="utf-8"))))
    return rows[0], rows[1:]


def _col(header: list[str], rows: list[list[str]], name: str) -> np.ndarray:
    j = header.index(name)
    return np.array([float(r[j]) for r in rows])


@pytest.fixture(scope="module")
def figdir(reproduced: Path) -> Path:
    """The default figures, in both formats, as the main job writes them (conftest.py: one
    run for the whole suite); ``figures`` with options and subsets is tested below."""
    return reproduced / "figures"


def test_all_files_written(figdir: Path) -> None:
    for name in REPRODUCED:
        for ext in ("png", "pdf", "csv", "json", "caption.txt"):
            assert (figdir / f"{name}.{ext}").stat().st_size > 0, f"{name}.{ext}"
    assert not list(figdir.glob("janssen2d.*"))  # drawn only when asked for
    assert sorted(p.name for p in figdir.iterdir() if p.name.startswith(".")) == []


def test_the_small_janssen2d_instance_is_not_told_from_a_line_as_its_docstring_says(
    figdir: Path,
) -> None:
    """Its five minima scatter (README): a straight line fits them as well as the Janssen
    law, here by numpy's least squares on the CSV against the law at the JSON's parameters."""
    meta = json.loads((figdir / "janssen2d-small.json").read_text(encoding="utf-8"))
    assert meta["parameters"]["spec"]["widths"] == [4.0]
    rec = meta["parameters"]["fits"]["4"]["envelope_min"]
    assert rec["verdict"] == "not told from a straight line"
    header, rows = _csv(figdir / "janssen2d-small.csv")
    z, y = _col(header, rows, "filled_mass"), _col(header, rows, "envelope_min")
    law = rec["p_inf"] * (1 - np.exp(-z / rec["decay_length"]))
    design = np.stack([np.ones_like(z), z], axis=1)
    line = design @ np.linalg.lstsq(design, y, rcond=None)[0]
    assert np.sum((y - line) ** 2) <= np.sum((y - law) ** 2)


def test_png_size_fits_a_paper_column(figdir: Path) -> None:
    img = matplotlib.image.imread(figdir / "fig4.png")
    assert img.shape[:2] == (780, 1020)  # 2.6 x 3.4 in at 300 dpi
    assert (figdir / "fig4.pdf").read_bytes().startswith(b"%PDF")


def test_fig4_data_match_the_linear_solver(figdir: Path) -> None:
    head, rows = _csv(figdir / "fig4.csv")
    cases = {
        "no_overweight": Packing.profile(grains=50),
        "overweight_mu_const": Packing.profile(grains=50, P0=80.8),
        "overweight_mu_profile": Packing.profile(grains=50, b=-0.1, c=0.5, P0=80.8),
        "overweight_mu_profile_other_sign": Packing.profile(grains=50, b=0.1, c=0.5, P0=80.8),
    }
    for col, packing in cases.items():
        np.testing.assert_allclose(_col(head, rows, col), solve(packing, "linear").P[0], rtol=1e-12)
    np.testing.assert_allclose(_col(head, rows, "filled_mass"), 10.0 * np.arange(1, 51))


def test_fig2_data_match_the_linear_solver(figdir: Path) -> None:
    head, rows = _csv(figdir / "fig2.csv")
    mu, sigma = draw_packings(FIG2.configs, FIG2.grains, FIG2.mu_range, FIG2.sigma_range, FIG2_SEED)
    P = solve(Packing.from_arrays(mu=mu, sigma=sigma, alpha=math.pi / 4, m=10.0), "linear").P
    np.testing.assert_allclose(_col(head, rows, "mean"), P.mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(_col(head, rows, "std"), P.std(axis=0), rtol=1e-9)
    np.testing.assert_allclose(_col(head, rows, "q0.95"), np.quantile(P, 0.95, axis=0), rtol=1e-12)
    params = json.loads((figdir / "fig2.json").read_text())["parameters"]
    assert params["configs"]["value"] == 100
    assert params["seed"]["value"] == FIG2_SEED


def test_fig3_data_match_eq_kj_by_hand(figdir: Path) -> None:
    head, rows = _csv(figdir / "fig3.csv")
    mu, w = _col(head, rows, "mu"), _col(head, rows, "mu_w")
    a = math.radians(FIG3_CHOICES.alpha_deg)
    eta = (1 + mu * math.tan(a)) / (math.tan(a) - mu)
    vt = math.sin(a) - mu * math.cos(a)
    zeta = (1 + math.sin(a)) / math.cos(a)
    x = eta / w
    kj = vt * zeta / 2 * (x + 1) * np.log((x + 1) / (x - 1))  # eq. (kj) as printed
    np.testing.assert_allclose(_col(head, rows, "kJ_paper"), kj, rtol=1e-12)
    depth = zeta * np.log((eta + w) / (eta - w)) / (2 * w)
    np.testing.assert_allclose(_col(head, rows, "kJ_depth"), depth, rtol=1e-12)
    assert sorted(set(mu.tolist())) == sorted(FIG3_CHOICES.mu)


def test_fig5_is_the_printed_profile(figdir: Path) -> None:
    head, rows = _csv(figdir / "fig5.csv")
    i = _col(head, rows, "i")
    np.testing.assert_allclose(_col(head, rows, "mu"), 0.65 - 0.1 * np.exp(-0.5 * i), rtol=1e-15)


def test_fig6_rescaled_by_the_caption_overweight(figdir: Path) -> None:
    head, rows = _csv(figdir / "fig6.csv")
    b = _col(head, rows, "b")
    assert sorted(set(np.round(b, 12).tolist())) == pytest.approx(np.linspace(-0.2, 0, 11).tolist())
    sel = np.isclose(b, -0.2)
    P = solve(Packing.profile(grains=50, b=-0.2, c=0.5, P0=80.32), "closed").P[0]
    np.testing.assert_allclose(_col(head, rows, "apparent_over_P0")[sel], P / 80.32, rtol=1e-12)
    np.testing.assert_allclose(
        _col(head, rows, "filled_over_P0")[sel], 10 * np.arange(1, 51) / 80.32
    )


def test_fig7_maxima_match_direct_runs(figdir: Path) -> None:
    _head, rows = _csv(figdir / "fig7.csv")
    printed = [r for r in rows if r[0] == "printed"]
    assert len(printed) == 11
    for r in printed:
        b = float(r[1])
        P = solve(Packing.profile(grains=50, b=b, c=0.5, P0=80.83), "linear").P[0]
        assert float(r[2]) == pytest.approx(P.max(), rel=1e-12)
        assert int(r[3]) == int(np.argmax(P))
    locations = {r[4] for r in printed if float(r[1]) != 0}
    assert locations == {"first contact"}  # printed sign: boundary maxima only
    mirrored = [r for r in rows if r[0] == "mirrored" and float(r[1]) > 0]
    assert {r[4] for r in mirrored} == {"interior"}


def test_fne_bands_lie_inside_the_envelope_and_the_caption_states_convergence(
    figdir: Path,
) -> None:
    header, rows = _csv(figdir / "fne.csv")
    lo, hi = _col(header, rows, "envelope_min"), _col(header, rows, "envelope_max")
    tol = 1e-9 * hi.max()
    # the moment balance only narrows the paper-cones polytope, and the mu-model ensemble's
    # packings are points of it: every band lies inside its envelope (an LP, not the sampler)
    for key in ("fne_paper", "fne_paper_torque", "mu_model"):
        q05, mean, q95 = (_col(header, rows, f"{key}_{s}") for s in ("q05", "mean", "q95"))
        assert np.all(lo - tol <= q05), key
        assert np.all(q05 <= mean), key
        assert np.all(mean <= q95), key
        assert np.all(q95 <= hi + tol), key
    meta = json.loads((figdir / "fne.json").read_text(encoding="utf-8"))
    diag = meta["parameters"]["diagnostics"]
    caption = (figdir / "fne.caption.txt").read_text(encoding="utf-8")
    for d in diag.values():
        assert d["converged"] == (
            d["rhat_max"] <= 1.01 and min(d["ess_bulk_min"], d["ess_tail_min"]) >= 400
        )
    said = "converged at every contact" in caption and "NOT converged" not in caption
    assert said == all(d["converged"] for d in diag.values())
    assert said  # the figure's chains run to convergence, as `sample` does by default


def test_captions_say_where_the_model_differs(figdir: Path) -> None:
    cap4 = (figdir / "fig4.caption.txt").read_text()
    assert "does NOT give the paper's described shape" in cap4
    assert "b = -0.1 as printed" in cap4
    cap6 = (figdir / "fig6.caption.txt").read_text()
    assert "80.32" in cap6
    assert "saturation is 80.81 g" in cap6
    meta = json.loads((figdir / "fig4.json").read_text())
    assert meta["caption"] == cap4.strip()
    assert meta["findings"][0]["status"] == "differs"
    assert meta["parameters"]["b"]["b_sign"] == "printed"


def test_mirrored_sign_is_named_never_silent(tmp_path: Path) -> None:
    assert (
        main(
            [
                "figures",
                "--out",
                str(tmp_path),
                "--only",
                "4",
                "--b-sign",
                "mirrored",
                "--format",
                "png",
            ]
        )
        == 0
    )
    cap = (tmp_path / "fig4.caption.txt").read_text()
    assert "MIRRORED" in cap
    assert "not the paper's value" in cap
    head, rows = _csv(tmp_path / "fig4.csv")
    P = solve(Packing.profile(grains=50, b=0.1, c=0.5, P0=80.8), "linear").P[0]
    np.testing.assert_allclose(_col(head, rows, "overweight_mu_profile"), P, rtol=1e-12)
    assert json.loads((tmp_path / "fig4.json").read_text())["parameters"]["b"]["value"] == 0.1


def test_vertical_option(tmp_path: Path) -> None:
    d = figure_data("fig4", FigureOptions(convention="vertical"))
    res = solve(Packing.profile(grains=50, P0=80.8), "linear")
    j = d.columns.index("overweight_mu_const")
    np.testing.assert_allclose([r[j] for r in d.rows], res.vertical[0], rtol=1e-12)


def test_failing_run_leaves_no_partial_files(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    keep = tmp_path / "fig2.csv"
    keep.write_text("old\n")
    import mumodel.numeric.figures.data as data

    def boom(options: FigureOptions) -> None:
        raise RuntimeError("simulated failure in fig6")

    monkeypatch.setattr(data, "fig6", boom)
    with pytest.raises(RuntimeError, match="simulated"):
        make_figures(tmp_path, formats=("png",))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig2.csv"]
    assert keep.read_text() == "old\n"
    with pytest.raises(RuntimeError, match="simulated"):
        make_figures(tmp_path / "new", formats=())
    assert not (tmp_path / "new").exists()  # a folder made for a failed run is removed


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--format", "gif"], "format must be among png, pdf, svg"),
        (["--only", "9"], "figures are 2 to 7"),
        (
            ["--only", "4,,6"],
            "argument --only: figure names must be separated by single commas (got '4,,6')",
        ),
        (["--b-sign", "flipped"], "invalid choice"),
        (["--workers", "0"], "--workers must be an integer >= 1, <= 8 (got 0)"),
    ],
)
def test_bad_input(
    args: list[str], needle: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["figures", "--out", str(tmp_path / "x"), *args])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("mumodel: error:")
    assert needle in err
    assert not (tmp_path / "x").exists()


def test_workers_draw_the_same_bytes_as_this_process(tmp_path: Path) -> None:
    """Two worker processes (figures submitted slow ones first, written in order) against
    this process alone: every file the same, byte for byte, in both image formats."""
    only = ["--only", "5,envelope", "--format", "png,svg"]
    assert main(["figures", "--out", str(tmp_path / "one"), "--workers", "1", *only]) == 0
    assert main(["figures", "--out", str(tmp_path / "two"), "--workers", "2", *only]) == 0
    one = sorted(p.name for p in (tmp_path / "one").iterdir())
    assert one == sorted(p.name for p in (tmp_path / "two").iterdir())
    assert len(one) == 2 * 5  # png, svg, csv, json and caption of each
    for name in one:
        assert (tmp_path / "one" / name).read_bytes() == (tmp_path / "two" / name).read_bytes()


def test_a_figure_failing_in_a_worker_names_the_figure_and_writes_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import mumodel.numeric.figures.data as data

    def boom(options: FigureOptions) -> None:
        raise RuntimeError("simulated failure in fig5")

    monkeypatch.setattr(data, "fig5", boom)  # the forked workers see it too
    out = tmp_path / "out"
    assert main(["figures", "--out", str(out), "--workers", "2", "--only", "4,5"]) == 70
    assert capsys.readouterr().err == (
        "mumodel: internal error: fig5: RuntimeError: simulated failure in fig5\n"
    )
    assert not out.exists()


def test_the_envelope_caption_says_from_which_contact_the_rigid_minimum_is_the_bound(
    figdir: Path,
) -> None:
    # the caption called the minimum B_i everywhere; the top contacts lie above it
    header, rows = _csv(figdir / "envelope.csv")
    low, bound = _col(header, rows, "paper_torque_min"), _col(header, rows, "column_bound")
    above = np.flatnonzero(~np.isclose(low, bound, rtol=1e-6))
    start = int(above[-1]) + 1 if above.size else 0
    assert start > 0  # Fig. 4's column: the top's own constraints hold it above B_i there
    caption = (figdir / "envelope.caption.txt").read_text(encoding="utf-8")
    assert f"column bound B_i from contact ({start},{start + 1}) down" in caption
