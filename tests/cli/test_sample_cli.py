"""``mumodel sample`` end to end: JSON keys, exit statuses, bad input, saved draws."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from cli_run import run_exit as run


def test_json_echoes_the_inputs_and_states_the_measure(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "sample", "--grains", "3", "--ess", "400", "--seed", "1",
                         "--format", "json")  # fmt: skip
    assert code == 0, err
    data = json.loads(out)
    assert {"parameters", "measure", "sampler", "convergence", "contacts",
            "force_distribution", "neighbour_correlation"} <= set(data)  # fmt: skip
    assert data["parameters"]["grains"] == 3
    assert data["parameters"]["seed"] == 1
    m = data["measure"]
    assert m["description"].startswith("uniform")
    assert m["dimension"] == m["unknowns"] - m["rank_of_equalities"] == 7
    assert data["convergence"]["converged"] is True
    c = data["contacts"]
    assert [r["contact"] for r in c] == [0, 1, 2]
    for r in c:
        assert r["envelope_min"] <= r["q05"] <= r["q50"] <= r["q95"] <= r["envelope_max"]
        assert r["rhat"] <= 1.01
        assert min(r["ess_bulk"], r["ess_tail"]) >= 400
    assert len(data["neighbour_correlation"]) == 2
    band = data["force_distribution"]["bands"][0]
    assert sum(band["counts"]) == band["draws"]


def test_a_script_with_the_default_run_spec_draws_what_the_command_draws(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """RunSpec() had seed 0 and 2 million steps against the command's 2004 and 5 million."""
    from mumodel.numeric.envelope import StaticProblem
    from mumodel.numeric.sampling.fne import force_polytope, sample
    from mumodel.numeric.sampling.run import RunSpec

    code, out, err = run(capsys, "sample", "--grains", "2", "--format", "json")
    assert code == 0, err
    data = json.loads(out)
    assert data["parameters"]["seed"] == RunSpec().seed
    assert data["parameters"]["max_steps"] == RunSpec().max_steps
    prob = StaticProblem.build(grains=2, mu_max=0.65, sigma_max=0.25, P0=80.8)  # its defaults
    here = sample(force_polytope(prob))
    assert [r["mean"] for r in data["contacts"]] == pytest.approx(here.summary.mean, rel=1e-12)


def test_a_short_run_is_flagged_not_converged_with_exit_1(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, err = run(capsys, "sample", "--grains", "3", "--samples", "20", "--format",
                         "json")  # fmt: skip
    assert code == 1
    assert json.loads(out)["convergence"]["converged"] is False
    lines = err.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith("mumodel: not converged:")
    assert "ESS" in lines[0]


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--chains", "1"], "chains must be an integer >= 2"),
        (["--ess", "0"], "ess must be an integer >= 1"),
        (["--samples", "2"], "samples must be an integer >= 4"),
        (["--cones", "coulomb"], "force-cap"),
        (["--force-cap", "0"], "--force-cap must lie in (0, "),
        (["--grains", "201"], "grains must be an integer >= 1, <= 200"),
        (["--workers", "0"], "workers must be an integer >= 1"),
        (["--alpha", "90"], "--alpha must lie in [0.001, 89.999] degrees"),
        (["--alpha", "89.99999"], "--alpha must lie in [0.001, 89.999] degrees (got 89.99999)"),
        (["--alpha", "1e-4"], "--alpha must lie in [0.001, 89.999] degrees (got 1e-4)"),
        (  # 6e7 g is within the programmes' reach, its double for the repeated run is not
            ["--cones", "coulomb", "--force-cap", "6e7"],
            "--force-cap must be at most 500000 times the load of 100.8 g, 5.04e+07 g (got 6e+07)",
        ),
        (
            ["--cones", "coulomb", "--force-cap", "1e10"],
            "--force-cap must be at most 500000 times the load of 100.8 g, 5.04e+07 g (got 1e+10)",
        ),
        (["--samples", "10", "--ess", "10"], "not allowed with argument"),
        (["--save-samples", "out.txt"], "--save-samples must name a .npz file"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], argv: list[str], needle: str
) -> None:
    code, out, err = run(capsys, "sample", "--grains", "2", *argv)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert lines[-1].startswith("mumodel: error:")
    assert needle in lines[-1]
    assert "Traceback" not in err


def test_chains_one_names_r_hat(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "sample", "--chains", "1")
    assert code == 2
    assert "R-hat" in err


def test_saved_draws_hold_every_coordinate(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    target = tmp_path / "draws.npz"
    code, out, _ = run(capsys, "sample", "--grains", "2", "--samples", "30", "--save-samples",
                       str(target), "--format", "csv")  # fmt: skip
    assert code == 1  # 30 draws per chain: not converged, and the draws are still saved
    with np.load(target) as z:
        forces, names = z["forces"], list(z["coordinates"])
        meta = json.loads(str(z["metadata"]))
    assert forces.shape == (4, 30, 9)
    assert names[:2] == ["P_0", "P_1"]
    assert meta["measure"]["dimension"] == 5
    assert out.splitlines()[0].startswith("i,filled_mass,envelope_min,mean,mean_mcse")


def test_a_capped_unbounded_run_reports_the_doubled_cap(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = run(capsys, "sample", "--grains", "2", "--cones", "coulomb", "--force-cap",
                       "400", "--samples", "200", "--format", "json")  # fmt: skip
    data = json.loads(out)
    assert code in (0, 1)
    assert data["measure"]["bounded"] is False
    assert data["measure"]["force_cap"] == 400.0
    cap = data["cap_doubled"]
    assert cap["force_cap"] == 800.0
    assert len(cap["relative_change_of_mean"]) == 2
    assert data["contacts"][0]["envelope_max"] is None


def test_compare_ensemble_adds_the_mu_model_statistics(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = run(capsys, "sample", "--grains", "2", "--samples", "100",
                       "--compare-ensemble")  # fmt: skip
    assert code == 1
    header = out.splitlines()[1].split()
    assert header[-5:] == ["ens_mean", "ens_std", "ens_q05", "ens_q50", "ens_q95"]


def test_the_hopsy_engine_is_named_in_the_json(capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("hopsy")  # the optional extra; CI installs it
    code, out, err = run(
        capsys, "sample", "--grains", "3", "--sampler", "hopsy", "--format", "json"
    )
    assert code == 0, err
    data = json.loads(out)
    assert data["sampler"]["engine"] == "hopsy"
    assert data["convergence"]["converged"] is True


def test_the_command_line_starts_without_loading_the_sampler() -> None:
    # the rounding's PolyRound and pandas cost a second of start-up: only `sample` loads them
    code = (
        "import sys, mumodel.numeric.cli as c; c.build_parser(); "
        "print(sorted(m for m in ('pandas', 'PolyRound', 'hopsy') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_a_samples_file_that_cannot_be_written_is_named_by_its_option(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    link = tmp_path / "draws.npz"
    link.symlink_to(tmp_path / "elsewhere.npz")
    code, out, err = run(capsys, "sample", "--grains", "2", "--samples", "20", "--quiet",
                         "--save-samples", str(link))  # fmt: skip
    assert (code, out) == (74, "")
    assert err.startswith(f"mumodel: error: --save-samples: {link} is a symbolic link")
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "elsewhere.npz").exists()


def test_a_column_fixed_to_one_point_is_summarised_exactly_not_as_an_internal_error(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Without friction the admissible set is one point: every draw is the same, so the
    standard errors are 0 and R-hat 1 (arviz-stats alone divides 0 by 0 there)."""
    code, out, err = run(capsys, "sample", "--grains", "2", "--samples", "4", "--mu-max", "0",
                         "--sigma-max", "0", "--quiet", "--format", "json")  # fmt: skip
    assert code == 1  # 16 draws are fewer than the ESS the criterion asks for
    rows = json.loads(out)["contacts"]
    assert [r["rhat"] for r in rows] == [1.0, 1.0]
    assert [r["mean_mcse"] for r in rows] == [0.0, 0.0]
    assert err.startswith("mumodel: not converged: bulk ESS 16")
    assert err.count("\n") == 1


def test_an_infinite_r_hat_is_said_in_one_line_and_nothing_is_printed(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from mumodel.numeric.cli.sample import unmixed_status

    assert unmixed_status(np.array([1.0, 1.2]), ["a", "b"]) is None
    assert unmixed_status(np.array([1.0, np.inf]), ["a", "b"]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith("mumodel: not converged: b stays at one value in each chain")
    assert captured.err.count("\n") == 1


def test_a_samples_file_in_a_folder_that_takes_no_files_is_refused_before_sampling(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """/proc takes no new files, even from root: refused at once (exit 74), nothing printed,
    instead of after the chains have run."""
    code, out, err = run(capsys, "sample", "--grains", "3", "--quiet",
                         "--save-samples", "/proc/mumodel-draws.npz")  # fmt: skip
    assert (code, out) == (74, "")
    assert err.startswith("mumodel: error: --save-samples /proc/mumodel-draws.npz: cannot write")
    assert err.count("\n") == 1


@pytest.mark.parametrize("kind", ["under a file", "a folder"])
def test_a_samples_path_that_cannot_be_a_file_is_refused_before_sampling(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
    kind: str,
) -> None:  # fmt: skip
    """A path under a file, or an existing folder named like the file: refused at once (it
    was after about 7 s of sampling)."""
    import mumodel.numeric.sampling.fne as fne

    def no_sampling(*args: object, **kwargs: object) -> None:
        raise AssertionError("the chains ran")

    monkeypatch.setattr(fne, "sample", no_sampling)
    (tmp_path / "data.csv").write_text("x\n", encoding="utf-8")
    (tmp_path / "draws.npz").mkdir()
    target = tmp_path / ("data.csv/x.npz" if kind == "under a file" else "draws.npz")
    code, out, err = run(capsys, "sample", "--grains", "3", "--quiet",
                         "--save-samples", str(target))  # fmt: skip
    assert (code, out) == (74, "")
    assert err.startswith("mumodel: error: --save-samples")
    assert err.count("\n") == 1


def test_a_force_cap_below_every_admissible_configuration_names_the_cap(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # two grains of 1 g under 100 g: the bottom contact carries more than 1e-3 g whatever
    # the friction
    code, out, err = run(capsys, "sample", "--grains", "2", "--force-cap", "1e-3")
    assert code == 2
    assert out == ""
    assert err.strip() == (
        "mumodel: error: no admissible configuration has every force at most --force-cap = 0.001 g "
        "(the load is 100.8 g): raise --force-cap"
    )


@pytest.mark.parametrize(
    ("argv", "bound"),
    [(("sample",), "at most 500000 times the load"),
     (("network", "sample"), "at most 1e+06 times the packing's load")],
)  # fmt: skip
def test_the_force_caps_help_states_the_bound_relative_to_the_load(
    capsys: pytest.CaptureFixture[str], argv: tuple[str, ...], bound: str
) -> None:
    # a cap beyond these is refused (the balances are lost in HiGHS's tolerances): the help
    # says so, not only the absolute range of every force
    code, out, _ = run(capsys, *argv, "--help")
    assert code == 0
    assert bound in " ".join(out.split())


def test_hopsy_with_several_workers_is_refused_naming_the_options(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, _, err = run(capsys, "sample", "--sampler", "hopsy", "--workers", "2")
    assert code == 2
    assert err.startswith("mumodel: error: --workers must be 1 with --sampler hopsy")


def test_too_many_samples_are_refused_before_the_chart_is_built(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """The cap on recorded draws needs only the number of unknowns: at 200 grains the chart
    took 89 s before the refusal."""
    import mumodel.numeric.sampling.fne as fne

    def no_chart(*args: object, **kwargs: object) -> None:
        raise AssertionError("the chart was built")

    monkeypatch.setattr(fne, "force_polytope", no_chart)
    code, out, err = run(capsys, "sample", "--quiet", "--grains", "200", "--samples", "1000000",
                         "--chains", "64")  # fmt: skip
    assert (code, out) == (2, "")
    # 4N + 1 = 801 unknowns (P, F, N, W of every grain, the top contact's F); 8-byte doubles
    most = 256 * 2**20 // (64 * 801 * 8)
    assert err.strip().splitlines()[-1] == (
        f"mumodel: error: --samples must be at most {most} with 64 chains of this column (801 "
        "coordinates; the recorded draws are capped at 256 MiB)"
    )
