"""``mumodel pack`` end to end: the files it writes, determinism, the step cap and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from cli_run import run_exit as run

from mumodel.numeric.limits import RANGES
from mumodel.numeric.network.settling import KE_MAX

FILES = ["boundaries.csv", "contacts.csv", "engine_forces.csv", "grains.csv", "pour.json"]
SMALL = ["--grains", "30", "--width", "5"]


def test_pack_writes_the_plain_format_that_network_reads(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "p"
    code, stdout, err = run(capsys, "pack", *SMALL, "--out", str(out), "--format", "json")
    assert code == 0, err
    assert sorted(p.name for p in out.iterdir()) == FILES
    s = json.loads(stdout)
    assert s["grains"] == 30
    assert s["kinetic_energy_per_grain"] < KE_MAX
    record = json.loads((out / "pour.json").read_text(encoding="utf-8"))
    assert record["engine"]["kinetic_energy_per_grain_max"] == KE_MAX
    assert (out / "boundaries.csv").read_text(encoding="utf-8").splitlines()[1:] == [
        "-1,0.0,0.0,0.0,1.0,0.5,,floor",
        "-2,0.0,0.0,1.0,0.0,0.5,,left",
        "-3,5.0,0.0,-1.0,0.0,0.5,,right",
    ]
    code, stdout, err = run(capsys, "network", "info", str(out), "--format", "json")
    assert code == 0, err
    info = json.loads(stdout)
    assert info["contacts_found_from_geometry"] is False  # the engine's contacts
    assert info["grains"] + len(info["rattlers"]) == 30
    assert info["load"] <= s["weight"] * (1 + 1e-12)  # rattlers' weight set aside


def test_pack_with_a_piston_writes_its_load(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "p"
    # a piston on 30 grains takes 65 000 steps to come to rest, on 16 grains 900
    code, _, err = run(
        capsys, "pack", "--grains", "16", "--width", "4", "--load", "12.5", "--out", str(out)
    )
    assert code == 0, err
    last = (out / "boundaries.csv").read_text(encoding="utf-8").splitlines()[-1].split(",")
    assert (last[0], last[4], last[6], last[7]) == ("-4", "-1.0", "12.5", "piston")


def test_the_same_options_write_the_same_bytes(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    for name in ("a", "b"):
        code, _, err = run(capsys, "pack", *SMALL, "--seed", "7", "--out", str(tmp_path / name))
        assert code == 0, err
    for f in FILES:
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f


def test_an_unsettled_pour_exits_1_and_writes_nothing(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "p"
    code, stdout, err = run(capsys, "pack", *SMALL, "--max-steps", "50", "--out", str(out))
    assert code == 1
    assert stdout == ""
    assert err.startswith("mumodel: not settled: the kinetic energy per grain is ")
    assert " after 50 steps " in err  # the cap, not one step more
    assert "nothing was written" in err
    assert not out.exists()


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--grains", "0"], "--grains must be an integer >= 1"),
        (["--width", "1"], "--width must lie in [2, 1000] mean diameters"),
        (["--polydispersity", "0.7"], "--polydispersity must lie in [0, 0.5]"),
        (["--mu", "-1"], "--mu must lie in [0, 10]"),
        (["--load", "0"], "--load must lie in [0.01, 250] g"),
        (["--load", "nan"], "--load must"),
        (["--max-steps", "0"], "--max-steps must be an integer >= 1"),
        (["--seed", "-1"], "--seed must be an integer >= 0"),
    ],
)
def test_bad_options_are_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, argv: list[str], needle: str
) -> None:
    code, out, err = run(capsys, "pack", "--out", str(tmp_path / "p"), *argv)
    assert code == 2
    assert out == ""
    assert needle in err.strip().splitlines()[-1]
    assert not (tmp_path / "p").exists()


def test_pack_help_states_every_range_and_the_settling_threshold(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = run(capsys, "pack", "--help")
    assert code == 0
    text = " ".join(out.split())
    for option, interval in RANGES["pack"].items():
        assert f"--{option}" in text
        assert str(interval) in text, (option, str(interval))
    assert f"below {KE_MAX:g} m g d" in text


def test_two_processes_write_the_same_bytes(tmp_path: Path) -> None:
    # separate interpreters with different hash seeds: nothing of the pour may depend on the
    # order of sets or dicts keyed by objects, or on addresses
    import os
    import subprocess
    import sys

    for name, hash_seed in (("a", "1"), ("b", "2")):
        env = dict(os.environ, PYTHONHASHSEED=hash_seed)
        code = "from mumodel.numeric.cli import main; raise SystemExit(main())"
        proc = subprocess.run(
            [sys.executable, "-c", code, "pack", *SMALL, "--seed", "4", "--out",
             str(tmp_path / name)],
            capture_output=True, text=True, env=env, check=False,
        )  # fmt: skip
        assert proc.returncode == 0, proc.stderr
    for f in FILES:
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f


def test_an_out_that_is_a_file_is_refused_before_the_pour(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """It was refused after the pour, 7 s at 1000 grains and up to 330 s at the cap."""
    import mumodel.numeric.network.pour as pour_module

    def no_pour(*args: object, **kwargs: object) -> None:
        raise AssertionError("the pour ran")

    monkeypatch.setattr(pour_module, "pour", no_pour)
    out = tmp_path / "taken"
    out.write_text("mine\n", encoding="utf-8")
    code, stdout, err = run(capsys, "pack", "--grains", "1000", "--width", "20", "--out", str(out))
    assert (code, stdout) == (2, "")
    assert err.strip() == f"mumodel: error: --out {out} exists and is not a directory"
    assert out.read_text(encoding="utf-8") == "mine\n"
