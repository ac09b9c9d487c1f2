"""The chunked ensemble on worker processes: exact independence of chunk size and workers,
the tile's arithmetic against the generated kernels, stable std for huge forces, bounds up front."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from bench_cases import find_baseline

from mumodel.numeric import _kernels as kern
from mumodel.numeric.cli import main
from mumodel.numeric.ensemble import (
    BLOCK,
    EnsembleSpec,
    draw_packings,
    ensemble_stats,
    run_ensemble,
)
from mumodel.numeric.ensemble.draws import draw_uniform
from mumodel.numeric.ensemble.histogram import COUNTER_BUDGET, histogram_bins
from mumodel.numeric.ensemble.sweep import Workspace
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.packing import Packing
from mumodel.numeric.paper import FIG2
from mumodel.numeric.pool import process_pool
from mumodel.numeric.solvers import solve

MU = (0.63, 0.73)  # Sec. 2 of the paper (Fig. 2)
SG = (0.25, 0.27)


def _fields(st: object) -> list[np.ndarray]:
    return [np.asarray(getattr(st, f)) for f in ("mean", "std", "minimum", "maximum", "quantiles")]


@pytest.mark.parametrize("method", ["exact", "histogram"])
def test_results_are_exactly_the_same_for_every_chunk_size_and_worker_count(method: str) -> None:
    """Tolerance: none. Every statistic is bit for bit the same (the unit sums are added in
    configuration order, and every value is computed by the same elementwise operations)."""
    spec = EnsembleSpec(configs=5 * BLOCK + 37, grains=150, seed=11)
    runs = []
    for chunk, workers in [(None, 1), (1, 1), (BLOCK, 2), (3 * BLOCK, 3), (10**6, 2), (1, 8)]:
        with process_pool(workers if workers > 1 else 0) as pool:
            runs.append(run_ensemble(spec, chunk=chunk, executor=pool, quantile_method=method))
    for other in runs[1:]:
        for a, b in zip(_fields(runs[0]), _fields(other), strict=True):
            np.testing.assert_array_equal(a, b)


def test_the_vertical_load_is_as_independent_of_chunks() -> None:
    spec = EnsembleSpec(configs=2 * BLOCK + 3, grains=70, seed=4, overweight=80.8)
    a = run_ensemble(spec, chunk=BLOCK, convention="vertical")
    with process_pool(2) as pool:
        b = run_ensemble(spec, executor=pool, convention="vertical")
    for x, y in zip(_fields(a), _fields(b), strict=True):
        np.testing.assert_array_equal(x, y)


def test_tile_is_the_generated_kernels_bit_for_bit() -> None:
    """The in-place tile arithmetic against the kernels called as functions (same order of
    operations, so equal bits), and against the mu-form kernels of the recursion."""
    spec = EnsembleSpec(configs=300, grains=130, seed=5, overweight=3.0)
    width = 300
    ws = Workspace(spec, width, None)
    store = np.empty((spec.grains, width))
    ws.sweep(0, width, "normal", None, 1, store=store)
    mu, sigma = draw_packings(spec)
    vt, th = kern.vartheta(mu, spec.alpha), kern.theta(mu, spec.alpha)
    vt_up = np.concatenate([vt[:, :1], vt[:, :-1]], axis=1)
    th_up = np.concatenate([th[:, :1], th[:, :-1]], axis=1)
    gain = kern.recursion_gain_vt(sigma, vt_up, th_up, vt, th)
    source = kern.recursion_source_vt(spec.mass, 1.0, sigma, vt, th)
    P = np.empty_like(mu)
    prev = np.full(width, spec.overweight)
    for i in range(spec.grains):
        prev = gain[:, i] * prev + source[:, i]
        P[:, i] = prev
    np.testing.assert_array_equal(store.T, P)
    mu_up = np.concatenate([mu[:, :1], mu[:, :-1]], axis=1)
    a = spec.alpha
    np.testing.assert_allclose(gain, kern.recursion_gain(sigma, mu_up, a, mu, a), rtol=1e-14)
    np.testing.assert_allclose(source, kern.recursion_source(10.0, 1.0, sigma, mu, a), rtol=1e-14)


def test_a_piece_of_a_block_is_drawn_on_its_own() -> None:
    """PCG64.advance reproduces the block's stream from any configuration on."""
    whole = draw_uniform(3, 0, 2 * BLOCK + 10, 17)
    for start, stop in [(5, 9), (BLOCK - 1, BLOCK + 2), (BLOCK + 7, 2 * BLOCK + 10)]:
        np.testing.assert_array_equal(draw_uniform(3, start, stop, 17), whole[start:stop])


def test_std_of_huge_forces_is_finite_and_right() -> None:
    """P0 = 1e160: squares of the forces overflow a double, the shifted, scaled sums do not.
    Reference: the iterative solver's forces divided by 1e160 before numpy.std."""
    spec = EnsembleSpec(configs=100, grains=10, seed=2, overweight=1e160)
    st = run_ensemble(spec)
    mu, sigma = draw_packings(spec)
    P = solve(Packing.from_arrays(mu=mu, sigma=sigma, P0=1e160), "iterative").P
    np.testing.assert_allclose(st.std, (P / 1e160).std(axis=0) * 1e160, rtol=1e-9)
    np.testing.assert_allclose(st.mean, (P / 1e160).mean(axis=0) * 1e160, rtol=1e-12)
    assert np.all(np.isfinite(st.std))
    assert np.all(st.std > 0)


def test_cli_json_for_a_huge_overweight(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["ensemble", "--overweight", "1e160", "--configs", "100", "--grains", "10"]
    assert main([*args, "--format", "json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert all(math.isfinite(x) and x > 0 for x in out["std"])


@pytest.mark.parametrize(
    ("change", "needle"),
    [
        ({"overweight": 1e300}, "overweight must be <= "),
        ({"mass": 1e300}, "mass must be <= "),
        ({"grains": 10**6 + 1}, "grains must be an integer from 1 to 1000000"),
        ({"configs": 2**31}, "configs must be an integer from 1 to 2147483647"),
    ],
)
def test_sizes_and_magnitudes_are_refused_up_front(change: dict[str, float], needle: str) -> None:
    with pytest.raises(ParameterError) as exc:
        EnsembleSpec(**change)  # type: ignore[arg-type]
    assert needle in str(exc.value)
    assert "\n" not in str(exc.value)


def test_the_largest_admissible_overweight_keeps_every_force_finite() -> None:
    """The bound the error states is admissible, and its forces are finite."""
    with pytest.raises(ParameterError) as exc:
        EnsembleSpec(configs=20, grains=30, overweight=1e305)
    top = float(str(exc.value).split("<= ")[1].split(" g")[0])
    st = run_ensemble(EnsembleSpec(configs=20, grains=30, overweight=top * 0.999))
    assert np.all(np.isfinite(st.maximum))
    assert np.all(np.isfinite(st.std))


def test_histogram_bins_follow_the_counter_budget() -> None:
    assert histogram_bins(2048, 1000) == 2048
    assert histogram_bins(10**6, 5000) == COUNTER_BUDGET // 5000
    assert histogram_bins(2048, 10**6) == 4
    st = run_ensemble(
        EnsembleSpec(configs=40, grains=5000), quantile_method="histogram", bins=10**6
    )
    assert st.quantile_bins == COUNTER_BUDGET // 5000
    assert st.to_dict()["quantile_bins"] == st.quantile_bins


@pytest.mark.slow
def test_long_packings_stay_under_the_memory_cap() -> None:
    """The issue's case (10 x 10^6 wanted 15 GiB): 90 configurations of 10^5 grains, the
    histogram method, under an address-space limit of 1 GiB."""
    code = (
        "import resource, sys\n"
        "resource.setrlimit(resource.RLIMIT_AS, (2**30, 2**30))\n"
        "from mumodel.numeric.cli import main\n"
        "sys.exit(main(['ensemble', '--configs', '90', '--grains', '100000', '--format', "
        "'csv', '--workers', '2']))\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=600
    )
    assert proc.returncode == 0, proc.stderr[-500:]
    assert len(proc.stdout.splitlines()) == 100_001


def test_spec_is_frozen_and_starts_from_the_fig2_defaults() -> None:
    spec = EnsembleSpec()
    assert (spec.configs, spec.grains, spec.mass, spec.seed) == (
        FIG2.configs,
        FIG2.grains,
        FIG2.mass,
        FIG2.seed,
    )
    assert spec.alpha == math.radians(FIG2.alpha_deg)
    with pytest.raises(dataclasses.FrozenInstanceError):
        spec.configs = 5  # type: ignore[misc]
    with pytest.raises(ParameterError, match="sigma range HI must be < eta"):
        spec.replace(sigma_range=(0.2, 5.0))


def test_flat_parameters_build_the_same_spec() -> None:
    a = ensemble_stats(60, 9, MU, SG, math.pi / 4, 10.0, 8)
    b = run_ensemble(EnsembleSpec(configs=60, grains=9, seed=8))
    np.testing.assert_array_equal(a.mean, b.mean)


def test_cli_seed_defaults_to_the_fig2_seed(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["ensemble", "--format", "json", "--no-quantiles"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["parameters"]["seed"] == FIG2.seed
    ref = run_ensemble(EnsembleSpec(), quantiles=())
    np.testing.assert_array_equal(out["mean"], ref.mean)


def test_the_named_baseline_is_found_above_a_folder(tmp_path: Path) -> None:
    root = tmp_path
    script = root / "shared" / "bench" / "ensemble_baseline.py"
    script.parent.mkdir(parents=True)
    script.write_text("pass\n")
    inner = root / "repo" / "numeric"
    inner.mkdir(parents=True)
    assert find_baseline(inner / "bench.py") == script
    assert find_baseline(Path("/")) is None
