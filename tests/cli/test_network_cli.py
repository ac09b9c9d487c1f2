"""``mumodel network`` end to end: the summary, envelopes, JSON and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from cli_run import run_exit as run
from hand_packings import write_pyramid


@pytest.fixture
def pyramid(tmp_path: Path) -> Path:
    return write_pyramid(tmp_path)


def test_info_counts_unknowns_rank_and_indeterminacy(
    capsys: pytest.CaptureFixture[str], pyramid: Path
) -> None:
    code, out, err = run(capsys, "network", "info", str(pyramid), "--torque", "--format", "json")
    assert code == 0, err
    s = json.loads(out)
    assert (s["grains"], s["contacts"], s["unknowns"], s["balances"]) == (3, 6, 12, 9)
    assert s["rank"] == 9
    assert s["indeterminacy"] == 3
    assert s["boundary_contacts"] == {"floor": 2, "left": 1, "right": 1}


def test_rolling_adds_a_couple_per_contact_to_the_unknowns(
    capsys: pytest.CaptureFixture[str], pyramid: Path
) -> None:
    code, out, err = run(capsys, "network", "info", str(pyramid), "--torque", "--rolling",
                         "0.1", "--format", "json")  # fmt: skip
    assert code == 0, err
    s = json.loads(out)
    assert (s["unknowns"], s["balances"], s["rank"], s["rolling_resistance"]) == (18, 9, 9, 0.1)


def test_a_frictionless_pyramid_has_its_hand_forces_as_a_zero_width_envelope(
    capsys: pytest.CaptureFixture[str], pyramid: Path
) -> None:
    code, out, err = run(capsys, "network", "envelope", str(pyramid), "--mu", "0",
                         "--quantity", "contacts", "--format", "json")  # fmt: skip
    assert code == 0, err
    rows = {r["quantity"]: r for r in json.loads(out)["envelope"]}
    hand = {"N 10-12": 0.625, "N 10-floor": 1.5, "N 10-left": 0.375}  # 2 N cos = 1, sin 0.6
    for name, value in hand.items():
        assert rows[name]["min"] == pytest.approx(value, abs=1e-12)
        assert rows[name]["max"] == pytest.approx(value, abs=1e-12)


def test_every_grains_total_contact_force_is_a_named_quantity(
    capsys: pytest.CaptureFixture[str], pyramid: Path
) -> None:
    code, out, err = run(capsys, "network", "envelope", str(pyramid), "--mu", "0",
                         "--quantity", "grains", "--format", "json")  # fmt: skip
    assert code == 0, err
    rows = {r["quantity"]: (r["min"], r["max"]) for r in json.loads(out)["envelope"]}
    # sums of the hand forces: 0.625 + 1.5 + 0.375 under a lower grain, 2 * 0.625 on top
    hand = {"total N on grain 10": 2.5, "total N on grain 11": 2.5, "total N on grain 12": 1.25}
    assert rows == pytest.approx({k: (v, v) for k, v in hand.items()}, abs=1e-12)


def test_the_floor_load_is_the_default_quantity(
    capsys: pytest.CaptureFixture[str], pyramid: Path
) -> None:
    code, out, _ = run(capsys, "network", "envelope", str(pyramid), "--format", "csv")
    assert code == 0
    name, lo, hi, *_ = out.splitlines()[1].split(",")
    assert name == "load on floor"  # frictionless walls: the floor carries the whole weight
    assert float(lo) == pytest.approx(3.0, abs=1e-12)
    assert float(hi) == pytest.approx(3.0, abs=1e-12)


def test_an_envelope_as_a_table_does_not_compute_the_rank_its_json_reports(
    capsys: pytest.CaptureFixture[str], pyramid: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The rank is a dense SVD (8 s of an 18 s envelope of 1000 grains) that only the JSON
    shows: a table or CSV run had computed it too."""
    from mumodel.numeric.network.statics import NetworkSystem

    calls: list[int] = []
    true_rank = NetworkSystem.rank

    def counted(self: NetworkSystem) -> int:
        calls.append(1)
        return true_rank(self)

    monkeypatch.setattr(NetworkSystem, "rank", counted)
    code, _, err = run(capsys, "network", "envelope", str(pyramid), "--torque", "--format", "csv")
    assert (code, calls) == (0, []), err
    code, out, err = run(
        capsys, "network", "envelope", str(pyramid), "--torque", "--format", "json"
    )
    assert code == 0, err
    assert json.loads(out)["packing"]["rank"] == 9  # as info reports it
    assert calls == [1]


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--mu", "-1"], "--mu must lie in [0, 100]"),
        (["--gap", "2"], "--gap must lie in [0, 1] mean radii"),
        (["--density", "0"], "--density must lie in (0,"),
        (["--torque", "--rolling", "-1"], "--rolling must lie in [0, 100]"),
        (["--rolling", "0.1"], "--rolling needs the moment balance (--torque)"),
    ],
)
def test_bad_options_are_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], pyramid: Path, argv: list[str], needle: str
) -> None:
    code, out, err = run(capsys, "network", "envelope", str(pyramid), *argv)
    assert code == 2
    assert out == ""
    assert needle in err.strip().splitlines()[-1]


def test_info_reports_a_packing_whose_masses_the_programmes_do_not_resolve(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """``info`` solves no programme, so it reports grain masses 1e7 apart; ``envelope`` and
    ``sample`` refuse them in one line."""
    d = write_pyramid(tmp_path)
    rows = (d / "grains.csv").read_text(encoding="utf-8").splitlines()
    rows[-1] = rows[-1].rsplit(",", 1)[0] + ",1e7"  # the top grain 1e7 times the others
    (d / "grains.csv").write_text("\n".join(rows) + "\n", encoding="utf-8")
    code, out, err = run(capsys, "network", "info", str(d), "--torque", "--format", "json")
    assert code == 0, err
    assert json.loads(out)["rank"] == 9  # as for equal masses: the rank holds no mass
    for command in ("envelope", "sample"):
        code, out, err = run(capsys, "network", command, str(d))
        assert (code, out) == (2, "")
        assert "masses must lie within a factor 1e+06" in err.strip().splitlines()[-1]


def test_a_missing_folder_is_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    code, _, err = run(capsys, "network", "info", str(tmp_path / "nowhere"))
    assert code == 2
    assert "not a folder of grains.csv" in err
    assert "Traceback" not in err


def test_sample_converges_on_the_floor_load_and_names_what_is_fixed(
    capsys: pytest.CaptureFixture[str], pyramid: Path
) -> None:
    code, out, err = run(capsys, "network", "sample", str(pyramid), "--seed", "1",
                         "--format", "json")  # fmt: skip
    assert code == 0, err
    data = json.loads(out)
    assert data["convergence"]["converged"] is True
    # frictionless walls pin the floor load at the weight (the envelope says so too)
    assert {"quantity": "floor load", "value": pytest.approx(3.0)} in data["fixed"]
    assert all(q["rhat"] <= 1.01 for q in data["quantities"])
    assert data["measure"]["dimension"] > 0


def test_sampling_a_packing_beyond_the_cap_is_refused_before_the_set_up(
    capsys: pytest.CaptureFixture[str], pyramid: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A packing of 1980 unknowns spent 271 s and 1.2 GB before the first step, one of 3308
    more than 600 s; the cap refuses at once (lowered here to below the pyramid's 12)."""
    from mumodel.numeric import limits

    monkeypatch.setattr(limits, "NETWORK_SAMPLE_UNKNOWNS_MAX", 11)
    code, _, err = run(capsys, "network", "sample", str(pyramid), "--torque")
    assert code == 2
    assert err.strip() == (
        "mumodel: error: the packing's balances have 12 unknowns; the force network ensemble "
        "is drawn for at most 11 (setting its polytope up holds dense matrices: minutes and "
        "more than a GB beyond); sample a smaller packing"
    )


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["sample", "--force-cap", "1e20"], "--force-cap must be at most 1e+06 times the load"),
        (["draw", "--forces", "fne-sample", "--rolling", "0.1"], "--rolling needs the moment"),
        (["info", "--rolling", "0.1"], "--rolling needs the moment balance (--torque)"),
    ],
)
def test_the_library_checks_name_the_options_on_the_command_line(
    capsys: pytest.CaptureFixture[str], pyramid: Path, tmp_path: Path, argv: list[str], needle: str
) -> None:
    out = ["--out", str(tmp_path / "x.png")] if argv[0] == "draw" else []
    code, _, err = run(capsys, "network", argv[0], str(pyramid), *argv[1:], *out)
    assert code == 2
    assert err.strip().splitlines()[-1].startswith("mumodel: error: " + needle)


def test_sample_with_one_chain_is_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], pyramid: Path
) -> None:
    code, _, err = run(capsys, "network", "sample", str(pyramid), "--chains", "1")
    assert code == 2
    assert "R-hat" in err
