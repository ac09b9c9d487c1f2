"""The janssen2d figure: poured packings' floor loads inside their envelopes, Janssen fits
recomputed from the plotted data, a caption that prints the data's numbers, and its place in
the registry and the command line."""

from __future__ import annotations

import csv
import io
import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.optimize import curve_fit

import mumodel.numeric.figures.janssen2d_data as janssen2d_data
from mumodel.numeric.cli import main
from mumodel.numeric.cli.figures import figure_list
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.figures import FIGURES, REPRODUCED
from mumodel.numeric.figures.data import FigureData, FigureOptions
from mumodel.numeric.figures.janssen2d_data import (
    CURVES,
    SATURATION_SPAN,
    Janssen2dSpec,
    janssen2d_figure,
)
from mumodel.numeric.limits import PACK_GRAINS_MAX
from mumodel.numeric.network.envelope import boundary_load, floor_boundary, network_envelope
from mumodel.numeric.network.pour import PourSpec, pour
from mumodel.numeric.network.statics import network_system

# one worker draws the tiny instance (about 3 s) for every test of the module that reads it
pytestmark = pytest.mark.xdist_group("janssen2d-tiny")

TINY = Janssen2dSpec(widths=(4.0,), layers=4, levels=3, fne_max_grains=16)
"""Three pours of 5, 11 and 16 grains, each sampled: about 2 s."""


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    """The tiny instance through the command line (the default one takes longer)."""
    out = tmp_path_factory.mktemp("j2d")
    mp = pytest.MonkeyPatch()
    mp.setattr(janssen2d_data, "janssen2d_figure", lambda options: janssen2d_figure(options, TINY))
    try:
        assert main(["figures", "--only", "janssen2d", "--out", str(out), "--format", "png"]) == 0
    finally:
        mp.undo()
    return out, json.loads((out / "janssen2d.json").read_text(encoding="utf-8"))


def _table(out: Path) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO((out / "janssen2d.csv").read_text(encoding="utf-8"))))


def _col(rows: list[dict[str, str]], name: str) -> np.ndarray:
    return np.array([float(r[name]) if r[name] != "" else math.nan for r in rows])


def test_the_files_are_written_and_the_png_is_a_picture(tiny: tuple[Path, Any]) -> None:
    out, meta = tiny
    names = sorted(p.name for p in out.iterdir())
    assert names == [f"janssen2d.{e}" for e in ("caption.txt", "csv", "json", "png")]
    assert (out / "janssen2d.png").read_bytes().startswith(b"\x89PNG")
    assert meta["parameters"]["spec"]["fill_levels"] == {"4": [5, 11, 16]}


def test_the_band_holds_the_engine_and_the_ensemble(tiny: tuple[Path, Any]) -> None:
    out, _ = tiny
    rows = _table(out)
    assert [r["status_max"] for r in rows] == ["optimal"] * 3
    lo, hi = _col(rows, "envelope_min"), _col(rows, "envelope_max")
    weight = _col(rows, "filled_mass")
    # the engine balances its grains only to its residuals (below 1e-4 of a grain's weight,
    # tests/network/test_network_pour.py): allow 1e-4 of the packing's weight
    tol = 1e-4 * weight
    engine = _col(rows, "engine")
    assert np.all(lo - tol <= engine)
    assert np.all(engine <= hi + tol)
    # the ensemble's draws are admissible configurations: their mean and quantiles lie in the
    # envelope up to the sampler's check of every draw (1e-9 of the load)
    mean, q05, q95 = (_col(rows, f"fne_{s}") for s in ("mean", "q05", "q95"))
    assert np.all(np.isfinite(mean))
    eps = 1e-8 * weight
    assert np.all(lo - eps <= q05)
    assert np.all(q05 <= mean)
    assert np.all(mean <= q95)
    assert np.all(q95 <= hi + eps)


def test_the_envelope_is_that_of_a_fresh_pour(tiny: tuple[Path, Any]) -> None:
    out, _ = tiny
    row = _table(out)[-1]
    p = pour(PourSpec(grains=int(row["grains"]), width=float(row["width"]), seed=TINY.seed))
    net = p.network
    floor = floor_boundary(net)
    env = network_envelope(network_system(net, torque=True), [boundary_load(net, floor)])
    assert float(row["envelope_min"]) == pytest.approx(float(env.lower[0]), rel=1e-9)
    assert float(row["envelope_max"]) == pytest.approx(float(env.upper[0]), rel=1e-9)
    engine = float(p.normal[net.boundary_contacts(floor)].sum())
    assert float(row["engine"]) == pytest.approx(engine, rel=1e-12)
    assert float(row["filled_mass"]) == pytest.approx(float(net.mass.sum()), rel=1e-12)


def _law(z: np.ndarray, p_inf: float, lam: float) -> np.ndarray:
    return np.asarray(p_inf * (1 - np.exp(-z / lam)))


def test_the_fits_are_recomputed_from_the_plotted_data(tiny: tuple[Path, Any]) -> None:
    """SciPy's curve_fit (Levenberg-Marquardt, another optimiser than the package's
    trust-region fit) on the CSV's columns gives the fitted parameters of the JSON."""
    out, meta = tiny
    rows = _table(out)
    z = _col(rows, "filled_mass")
    fits = meta["parameters"]["fits"]["4"]
    checked = 0
    for key in CURVES:
        rec = fits[key]
        y = _col(rows, key)
        ok = np.isfinite(y)
        assert rec["points"] == int(ok.sum())
        assert rec["z_max"] == pytest.approx(float(z[ok].max()))
        if rec["verdict"] == "fit rejected":
            continue
        (p_inf, lam), cov = curve_fit(
            _law,
            z[ok],
            y[ok],
            p0=[rec["p_inf"] * 1.1, rec["decay_length"] * 0.9],
            maxfev=20000,
            # curve_fit's default tolerances (1.5e-8 on the cost) leave a loosely determined
            # decay length off by ~1e-5; converged as tightly as the package's fit, the two
            # optimisers must agree
            ftol=1e-14,
            xtol=1e-14,
            gtol=1e-14,
        )
        assert p_inf == pytest.approx(rec["p_inf"], rel=1e-5)
        assert lam == pytest.approx(rec["decay_length"], rel=1e-5)
        per_height = meta["parameters"]["fits"]["4"]["mass_per_height"]
        assert rec["decay_depth"] == pytest.approx(lam / per_height, rel=1e-5)
        # the verdict's rule on this path: a bend a line does not fit as well, and the data
        # spanning 3 decay lengths taken one standard error (curve_fit's, scaled by the
        # residual variance as the package's) above the estimate
        design = np.stack([np.ones(int(ok.sum())), z[ok]], axis=1)
        line = design @ np.linalg.lstsq(design, y[ok], rcond=None)[0]
        bend = np.sum((y[ok] - line) ** 2) > np.sum((y[ok] - _law(z[ok], p_inf, lam)) ** 2)
        spans = float(z[ok].max()) >= SATURATION_SPAN * (lam + math.sqrt(cov[1, 1]))
        assert (rec["verdict"] == "saturates") == (bend and spans)
        assert (rec["verdict"] == "not told from a straight line") == (not bend)
        checked += 1
    assert checked >= 1  # the engine's curve is fitted at least


def test_the_caption_prints_the_numbers_of_the_data(tiny: tuple[Path, Any]) -> None:
    out, meta = tiny
    caption = (out / "janssen2d.caption.txt").read_text(encoding="utf-8").strip()
    assert caption == meta["caption"]
    labels = {"envelope_min": "minimum", "envelope_max": "maximum", "engine": "engine",
              "fne_mean": "FNE mean"}  # fmt: skip
    for key, rec in meta["parameters"]["fits"]["4"].items():
        if key not in labels:
            continue
        if rec["verdict"] == "fit rejected":
            assert f"{labels[key]}: fit rejected ({rec['rejected_because']})" in caption
            continue
        m = re.search(
            rf"{labels[key]}: p_inf = ([\d.e+]+) g, lambda = ([\d.e+]+) g \(([\d.e+]+) d deep\), "
            rf"([a-z ]+)[;.]",
            caption,
        )
        assert m is not None, key
        assert float(m.group(1)) == pytest.approx(rec["p_inf"], rel=5e-3)
        assert float(m.group(2)) == pytest.approx(rec["decay_length"], rel=5e-3)
        assert float(m.group(3)) == pytest.approx(rec["decay_depth"], rel=5e-3)
        assert m.group(4) == rec["verdict"]
    diag = meta["parameters"]["fne"]["diagnostics"]
    assert len(diag) == 3
    m = re.search(
        r"R-hat at most ([\d.]+), bulk ESS at least (\d+), tail ESS at least (\d+)", caption
    )
    assert m is not None
    assert float(m.group(1)) == pytest.approx(max(d["rhat_max"] for d in diag), abs=5e-4)
    assert int(m.group(2)) == round(min(d["ess_bulk_min"] for d in diag))
    assert int(m.group(3)) == round(min(d["ess_tail_min"] for d in diag))
    met = all(d["target_met"] for d in diag)
    assert ("target met" in caption) == met
    assert f"to ESS {TINY.ess}" in caption
    per = _col(_table(out), "contacts_per_grain")
    assert f"Contacts per grain: {per.min():.2f} to {per.max():.2f}" in caption
    saturating = [w for w, r in meta["parameters"]["fits"].items()
                  if r["envelope_min"]["verdict"] == "saturates"]  # fmt: skip
    assert ("is not shown to saturate within the data at any width" in caption) == (not saturating)


def test_registry_and_command_line_list_it_and_reproduce_draws_only_the_small_one(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert "janssen2d" in FIGURES
    assert "janssen2d" not in REPRODUCED
    assert "janssen2d-small" in REPRODUCED
    assert set(REPRODUCED) | {"janssen2d"} == set(FIGURES)
    assert figure_list("janssen2d,4,janssen2d-small") == ["janssen2d", "fig4", "janssen2d-small"]
    with pytest.raises(SystemExit):
        main(["figures", "--help"])
    assert "janssen2d-small" in capsys.readouterr().out


def test_a_bad_spec_is_one_error_naming_the_parameter() -> None:
    with pytest.raises(ParameterError, match=r"width must lie in"):
        Janssen2dSpec(widths=(1.0,))
    with pytest.raises(ParameterError, match=r"levels must be an integer >= 3"):
        Janssen2dSpec(levels=2)
    with pytest.raises(ParameterError, match=r"grains must lie in"):
        Janssen2dSpec(widths=(20.0,), layers=PACK_GRAINS_MAX // 20 + 1)  # one grain too many
    with pytest.raises(ParameterError, match=r"fne_max_grains must be an integer >= 0"):
        Janssen2dSpec(fne_max_grains=-1)
    with pytest.raises(ParameterError, match=r"levels must be at most layers \* width = 4 "):
        Janssen2dSpec(widths=(4.0,), layers=1, levels=5)


def test_packings_beyond_the_ensemble_limit_have_no_ensemble_point() -> None:
    spec = Janssen2dSpec(widths=(4.0,), layers=3, levels=3, fne_max_grains=0)
    data: FigureData = janssen2d_figure(FigureOptions(), spec)
    j = data.columns.index("fne_mean")
    assert [r[j] for r in data.rows] == [None, None, None]
    why = data.columns.index("fne")
    assert {r[why] for r in data.rows} == {"not sampled (more than 0 grains)"}
    assert data.parameters["fne"]["diagnostics"] == []
    assert data.parameters["fits"]["4"]["fne_mean"]["verdict"] == "fit rejected"
    assert "ensemble runs" not in data.caption


def test_an_infeasible_or_unbounded_level_is_said_so_not_plotted(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The envelope's two answers that are not numbers reach the table and the caption: a
    packing no exact configuration holds (the engine balances only to its residuals) and an
    unbounded maximum (here stood in for by replacing the real envelope's answers)."""
    import dataclasses

    import mumodel.numeric.figures.janssen2d_data as mod
    from mumodel.numeric.errors import InadmissibleError

    real = network_envelope

    def fake(sys_: Any, quantities: Any) -> Any:
        grains = sys_.network.grains
        if grains == 3:
            raise InadmissibleError("no admissible force configuration holds the packing")
        env = real(sys_, quantities)
        if grains == 6:
            return dataclasses.replace(env, upper=np.array([math.nan]), status_max=("unbounded",))
        return env

    monkeypatch.setattr(mod, "network_envelope", fake)
    spec = Janssen2dSpec(widths=(4.0,), layers=3, levels=4, fne_max_grains=12)
    assert spec.fill_levels(4.0) == (3, 6, 9, 12)
    data = janssen2d_figure(FigureOptions(), spec)
    col = {name: [r[j] for r in data.rows] for j, name in enumerate(data.columns)}
    assert col["status_max"][:2] == ["infeasible", "unbounded"]
    assert col["envelope_min"][0] is None
    assert col["envelope_max"][:2] == [None, None]
    assert col["fne_mean"][:2] == [None, None]  # neither is sampled
    assert col["fne"] == [
        "not sampled (infeasible)",
        "not sampled (unbounded)",
        "sampled",
        "sampled",
    ]
    assert all(v is not None for v in col["engine"])
    assert "unbounded at 6 grains (width 4 d)" in data.caption
    assert "at 3 grains (width 4 d): no envelope there" in data.caption
    rec = data.parameters["fits"]["4"]["envelope_max"]
    assert rec["verdict"] == "does not saturate (maximum unbounded)"
    assert "maximum: does not saturate (maximum unbounded)" in data.caption
    from mumodel.numeric.figures.render import draw

    texts = [t.get_text() for t in draw(data).axes[0].texts]
    assert texts == ["max\nunbounded"]  # marked at the top, not drawn as a value
