"""``mumodel reproduce`` and the atomic writers it relies on."""

from __future__ import annotations

import json
import os
import threading
from pathlib import Path

import pytest

import mumodel.numeric.cli.reproduce as rep
from mumodel.numeric.cli import main
from mumodel.numeric.errors import InternalError, MuModelError
from mumodel.numeric.figures import REPRODUCED
from mumodel.numeric.io import (
    MARKER,
    atomic_path,
    staged_tree,
    write_csv,
    write_json,
    write_text,
)


def _leftovers(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if p.name.startswith("."))


@pytest.mark.slow
@pytest.mark.parametrize("via", ["figures", "sub"])
def test_an_out_path_through_dot_dot_is_the_folder_it_names(tmp_path: Path, via: str) -> None:
    """out/figures/.. is out: the build folder went inside the target and the swap failed
    after the work (74, "Device or resource busy"); out/sub/.. made sub and then refused."""
    out = tmp_path / "out"
    argv = ["reproduce", "--skip", "derivation,audit", "--figures", "4", "--format", "png",
            "--quiet"]  # fmt: skip
    assert main([*argv, "--out", str(out)]) == 0
    assert main([*argv, "--out", str(out / via / "..")]) == 0
    assert sorted(p.name for p in out.iterdir()) == [MARKER, "SUMMARY.md", "figures",
                                                    "summary.json"]  # fmt: skip
    assert _leftovers(tmp_path) == []


def test_a_part_skipped_twice_is_listed_once_and_no_details_point_to_skipped_files(
    tmp_path: Path,
) -> None:
    """--skip audit,audit was kept as written in summary.json, and with every part skipped
    SUMMARY.md still pointed to audit/audit.md and figures/*.json."""
    out = tmp_path / "out"
    argv = ["reproduce", "--out", str(out), "--skip", "derivation,audit,audit,figures", "--quiet"]
    assert main(argv) == 0
    assert json.loads((out / "summary.json").read_text())["skipped"] == [
        "derivation", "audit", "figures"
    ]  # fmt: skip
    summary = (out / "SUMMARY.md").read_text()
    assert "(status `ambiguous`; audit skipped; figures skipped)." in summary
    assert "Details:" not in summary


def test_figures_only_run_writes_summary(tmp_path: Path) -> None:
    out = tmp_path / "out"
    argv = ["reproduce", "--out", str(out), "--skip", "derivation,audit", "--figures", "4,kj"]
    assert main(argv) == 0
    summary = (out / "SUMMARY.md").read_text()
    assert summary.startswith("# mu-model: what matched the paper and what did not")
    assert "## Did not match" in summary
    assert "claim:fig4-maximum" in summary  # the figures' verdict, the audit skipped
    assert "skipped (`--skip derivation`)" in summary
    for n in (4, "kj"):
        assert (out / "figures" / f"fig{n}.png").is_file()
        assert (out / "figures" / f"fig{n}.csv").is_file()
    data = json.loads((out / "summary.json").read_text())
    assert {f["status"] for f in data["figures"]} <= {"agrees", "differs", "ambiguous"}
    assert (out / MARKER).is_file()
    assert _leftovers(tmp_path) == []


def test_full_reproduce(reproduced: Path) -> None:
    out = reproduced  # written by the command with its defaults (conftest.py)
    assert any((out / "derivation").glob("*.tex"))
    for name in ("audit.md", "audit.json", "audit.tex", "audit.txt"):
        assert (out / "audit" / name).stat().st_size > 0
    for name in REPRODUCED:  # every figure but janssen2d by default, in both formats
        for ext in ("png", "pdf", "csv", "json", "caption.txt"):
            assert (out / "figures" / f"{name}.{ext}").is_file()
    assert not list((out / "figures").glob("janssen2d.*"))
    summary = (out / "SUMMARY.md").read_text()
    # a statement the figures illustrate is the audit's entry, listed once
    assert summary.count("**claim:fig4-maximum**") == 1
    # the poured packings' verdict is in the summary, read from their caption
    caption = (out / "figures" / "janssen2d-small.caption.txt").read_text().strip()
    assert "## Poured 2D packings" in summary
    assert caption in summary
    assert ".building-" not in summary  # messages name the final folder, not the stage
    # and its files relative to it: the summary stays true when the folder is moved
    assert str(out) not in summary
    assert "- `derivation/`: `mu-model-derivation.pdf`, `mu-model-derivation.tex`\n" in summary
    assert _leftovers(out.parent) == []


def test_summary_lists_a_statement_once_from_the_audit() -> None:
    from mumodel.numeric.verdicts import findings
    from mumodel.symbolic.audit import AuditEntry

    fake = AuditEntry("num:overweight-80.8", "Sec. 2.2", "80.8 g", "x", "differs", "fake")
    res = rep.ReproduceResult(Path("o"), audit=[fake], findings=list(findings()))
    text = rep.summary_markdown(res)
    assert text.count("**num:overweight-80.8**") == 1
    assert "Model: x. Fake." in text  # the audit's entry, not the figures' copy
    assert "**claim:fig4-maximum**" in text  # a verdict the audit did not report


def test_failure_midway_leaves_no_output(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import mumodel.numeric.figures as figs

    def boom(*a: object, **k: object) -> None:
        raise RuntimeError("simulated failure while drawing")

    monkeypatch.setattr(figs, "figure_data", boom)
    out = tmp_path / "out"
    # the figures are drawn in a child process; its failure is the run's (an internal error)
    with pytest.raises(InternalError, match="simulated"):
        rep.reproduce(out, skip=("derivation", "audit"))
    assert not out.exists()
    assert _leftovers(tmp_path) == []
    # where nothing may fork (another thread runs) they are drawn here: the same error
    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        with pytest.raises(InternalError, match="simulated"):
            rep.reproduce(out, skip=("derivation", "audit"))
    finally:
        stop.set()
        t.join()
    assert not out.exists()
    assert _leftovers(tmp_path) == []


def test_previous_output_is_replaced_whole(tmp_path: Path) -> None:
    out = tmp_path / "out"
    rep.reproduce(out, skip=("derivation", "audit"), formats=(), only=("fig4",))
    listed = (out / MARKER).read_text().split("files:\n", 1)[1].split()
    assert "SUMMARY.md" in listed
    assert "figures/fig4.csv" in listed
    (out / "figures" / "fig4.csv").write_text("edited by hand, but a file mumodel wrote")
    rep.reproduce(out, skip=("derivation", "audit"), formats=("png",), only=("fig4", "fig5"))
    assert (out / "figures" / "fig4.png").is_file()
    assert (out / "figures" / "fig5.png").is_file()
    assert "edited by hand" not in (out / "figures" / "fig4.csv").read_text()
    assert _leftovers(tmp_path) == []


def test_user_file_in_a_previous_output_is_never_deleted(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    rep.reproduce(out, skip=("derivation", "audit"), formats=(), only=("fig5",))
    (out / "figures" / "notes.txt").write_text("mine")
    assert main(["reproduce", "--out", str(out), "--skip", "derivation,audit"]) == 2
    err = capsys.readouterr().err
    assert "holds files mumodel did not write (figures/notes.txt)" in err
    assert (out / "figures" / "notes.txt").read_text() == "mine"


def test_old_marker_without_a_list_is_not_trusted(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / MARKER).write_text("x")
    (out / "stale.txt").write_text("old run")
    with pytest.raises(MuModelError, match=r"stale\.txt"):
        rep.reproduce(out, skip=("derivation", "audit"), formats=())
    assert (out / "stale.txt").read_text() == "old run"


def test_a_subset_of_figures_in_one_format(tmp_path: Path) -> None:
    out = tmp_path / "out"
    argv = ["reproduce", "--out", str(out), "--skip", "derivation,audit", "--figures", "kj,5"]
    assert main([*argv, "--format", "svg"]) == 0
    drawn = sorted(p.name for p in (out / "figures").iterdir())
    assert drawn == [
        f"fig{n}.{ext}" for n in ("5", "kj") for ext in ("caption.txt", "csv", "json", "svg")
    ]
    assert "`.svg`" in (out / "SUMMARY.md").read_text()


def test_foreign_folder_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "notes.txt").write_text("mine")
    assert main(["reproduce", "--out", str(tmp_path), "--skip", "derivation,audit"]) == 2
    assert "not empty and was not written by mumodel" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--skip", "everything"], "skip must list parts among derivation, audit, figures"),
        (["--skip", "derivation,,audit"], "skip must be names separated by commas"),
        (["--skip", ""], "skip must list at least one of derivation, audit, figures"),
        (
            ["--figures", "4,,6"],
            "argument --figures: figure names must be separated by single commas",
        ),
        # the figure list is shared with figures --only: its message named 'only'
        (["--figures", ""], "argument --figures: list at least one figure, e.g. 4,6"),
    ],
)
def test_bad_skip_or_figures(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: list[str], needle: str
) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["reproduce", "--out", str(tmp_path / "out"), *args])
    assert exc.value.code == 2
    assert needle in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_figures_to_draw_and_no_figures_are_refused_together(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "out"
    assert main(["reproduce", "--out", str(out), "--skip", "figures", "--figures", "4"]) == 2
    err = capsys.readouterr().err
    assert err == (
        "mumodel: error: --figures names figures to draw and --skip figures draws none: give one\n"
    )
    assert not out.exists()


def test_atomic_path_keeps_the_old_file_on_failure(tmp_path: Path) -> None:
    target = tmp_path / "a.txt"
    target.write_text("old")

    def half_write() -> None:
        with atomic_path(target) as tmp:
            tmp.write_text("half written")
            raise ValueError("half")

    with pytest.raises(ValueError, match="half"):
        half_write()
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]
    write_text(target, "new")
    assert target.read_text() == "new"
    assert oct(target.stat().st_mode & 0o777) == oct(0o666 & ~_umask())


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def test_write_csv_refuses_ragged_rows(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="row has 1 cells"):
        write_csv(tmp_path / "t.csv", ["a", "b"], [[1]])
    assert not (tmp_path / "t.csv").exists()
    text = write_csv(tmp_path / "t.csv", ["a"], [[0.1 + 0.2], [float("nan")]]).read_text()
    assert text.splitlines() == ["a", "0.30000000000000004", '""']  # NaN: an empty cell


def test_write_json_refuses_a_number_that_is_not_finite(tmp_path: Path) -> None:
    target = tmp_path / "p.json"
    target.write_text("old")
    with pytest.raises(InternalError, match=r"p\.json: Out of range float"):
        write_json(target, {"ok": 1.0, "bad": [float("inf")]})
    assert target.read_text() == "old"  # nothing written: the file is replaced whole or not
    assert [p.name for p in tmp_path.iterdir()] == ["p.json"]


def test_staged_tree_refuses_a_file(tmp_path: Path) -> None:
    f = tmp_path / "f"
    f.write_text("x")
    with pytest.raises(MuModelError, match="not a directory"), staged_tree(f):
        pass


def test_sigterm_removes_the_half_built_tree(tmp_path: Path) -> None:
    import signal

    from mumodel.numeric.interrupt import Interrupted, stop_on_signals

    out = tmp_path / "out"

    def terminated_midway() -> None:
        with stop_on_signals(), staged_tree(out) as stage:
            (stage / "part.txt").write_text("half")
            os.kill(os.getpid(), signal.SIGTERM)

    with pytest.raises(Interrupted) as exc:
        terminated_midway()
    assert exc.value.status == 128 + signal.SIGTERM
    assert not out.exists()
    assert _leftovers(tmp_path) == []
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
