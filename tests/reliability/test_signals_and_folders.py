"""One signal policy, claimed output folders, stale staging folders, symbolic links.

SIGTERM during pdflatex, stop signals to reproduce and figures, a SIGINT Python swallows, a
file created during the run, and the folder rules of README, "Output folders".
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import pty
import signal
import struct
import subprocess
import sys
import termios
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from processes import alive

from mumodel.numeric import scratch
from mumodel.numeric.cli import EXIT_IO, main
from mumodel.numeric.errors import MuModelError, OutputError
from mumodel.numeric.interrupt import Interrupted, stop_on_signals
from mumodel.numeric.io import MARKER, atomic_path, staged_tree, write_text

CLI = [sys.executable, "-m", "mumodel.numeric.cli"]
ENV = dict(os.environ, MPLBACKEND="Agg")
# A reproduce run of one figure: the same staging, claims and renames as the full job, in a
# second instead of half a minute.
SMALL = ("--figures", "5", "--format", "png")


def _start(*argv: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [*CLI, *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV
    )


def _wait_for(cond: Callable[[], bool], proc: subprocess.Popen[str], seconds: float = 120) -> None:
    end = time.monotonic() + seconds
    while not cond():
        if proc.poll() is not None:
            _, err = proc.communicate()
            pytest.fail(f"finished before the signal (exit {proc.returncode}): {err}")
        if time.monotonic() > end:
            proc.kill()
            proc.communicate()
            pytest.fail("the run never reached the state to signal")
        time.sleep(0.02)


def _hidden(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def _scratch(folder: Path, role: str) -> bool:
    """``folder`` holds a scratch folder of this program for ``role``."""
    for p in folder.iterdir():
        record = scratch.owner(p)
        if record is not None and record["role"] == role:
            return True
    return False


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


@pytest.mark.parametrize("sig", [signal.SIGHUP, signal.SIGTERM, signal.SIGINT])
def test_a_stop_signal_to_reproduce_removes_its_staging(tmp_path: Path, sig: int) -> None:
    out = tmp_path / "out"
    proc = _start("reproduce", "--out", str(out), "--skip", "derivation,audit")
    _wait_for(lambda: _scratch(tmp_path, "build"), proc)
    time.sleep(0.5)  # inside the figures
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + sig
    assert err.strip().splitlines()[-1].startswith("mumodel: interrupted by SIG")
    assert "Traceback" not in err
    assert _hidden(tmp_path) == []  # no .building-, no .old-
    assert not out.exists()  # the claim is given back


def test_sighup_to_figures_removes_its_staging(tmp_path: Path) -> None:
    out = tmp_path / "figs"
    proc = _start("figures", "--out", str(out))
    _wait_for(lambda: out.is_dir() and _scratch(out, "stage"), proc)
    time.sleep(0.5)
    proc.send_signal(signal.SIGHUP)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGHUP
    assert "Traceback" not in err
    assert not out.exists()  # made by the run, empty again, removed


# A document whose pdflatex run lasts about 2 s (a TeX loop): the command line with the
# derivation's text replaced by it, and no audit, reaches pdflatex at once instead of after
# the audit and the derivation
SLOW_TEX = (
    "\\documentclass{article}\\begin{document}\\count255=0 \\loop\\advance\\count255 by 1 "
    "\\ifnum\\count255<4000000 \\repeat x\\end{document}\n"
)
SLOW_DERIVE = (
    "import sys\n"
    "import mumodel.symbolic.audit as audit\n"
    "import mumodel.symbolic.document as document\n"
    "audit.run_audit = lambda *args, **kwargs: []\n"
    f"document.render_document = lambda *args, **kwargs: {SLOW_TEX!r}\n"
    "from mumodel.numeric.cli import main\n"
    "raise SystemExit(main(sys.argv[1:]))\n"
)


@pytest.mark.tex
def test_sigterm_during_pdflatex_stops_it_and_leaves_nothing(
    tmp_path: Path, children_of: Callable[[int], list[int]]
) -> None:
    """On a terminal ``derive --pdf`` shows pdflatex's runs as progress; a SIGTERM while
    pdflatex runs kills it and leaves nothing behind: the previous .tex and PDF stay as they
    were (the new .tex had replaced the old and the PDF was deleted before pdflatex ran)."""
    out = tmp_path / "d"
    out.mkdir()
    (out / "mu-model-derivation.tex").write_text("an earlier derivation\n", encoding="utf-8")
    (out / "mu-model-derivation.pdf").write_bytes(b"%PDF of the earlier derivation")
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 30, 100, 0, 0))
    proc = subprocess.Popen(
        [sys.executable, "-c", SLOW_DERIVE, "derive", "--pdf", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=slave, text=True, env=ENV,
    )  # fmt: skip
    os.close(slave)
    os.set_blocking(master, False)
    shown = bytearray()
    seen: list[int] = []

    def pdflatex_running_and_shown() -> bool:
        with contextlib.suppress(BlockingIOError):
            shown.extend(os.read(master, 65536))
        kids = [
            k
            for k in children_of(proc.pid)
            if "pdflatex" in Path(f"/proc/{k}/cmdline").read_bytes().decode(errors="replace")
        ]
        seen.extend(kids)
        return bool(kids) and b"pdflatex run 1" in shown

    try:
        _wait_for(pdflatex_running_and_shown, proc, 300)
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=60)
        with contextlib.suppress(OSError):
            shown.extend(os.read(master, 65536))
    finally:
        os.close(master)
    assert proc.returncode == 128 + signal.SIGTERM
    assert "%|" in shown.decode(errors="replace")  # tqdm's bar, on the terminal only
    assert "Traceback" not in shown.decode(errors="replace")
    for pid in seen:  # killed and reaped
        deadline = time.monotonic() + 10
        while alive(pid) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not alive(pid)
    assert not _scratch(out, "tex")
    assert not _scratch(out, "stage")
    assert (out / "mu-model-derivation.tex").read_text(
        encoding="utf-8"
    ) == "an earlier derivation\n"
    assert (out / "mu-model-derivation.pdf").read_bytes() == b"%PDF of the earlier derivation"
    assert sorted(p.name for p in out.iterdir()) == [
        "mu-model-derivation.pdf",
        "mu-model-derivation.tex",
    ]


def test_a_finaliser_failing_after_a_stop_prints_nothing(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A stop that lands while a library builds an object can leave it half-built; its
    finaliser then fails (pyparsing's ``Forward.__del__``): that is the stop's doing, not news."""
    printed: list[object] = []
    monkeypatch.setattr(sys, "unraisablehook", printed.append)

    class HalfBuilt:
        def __init__(self) -> None:
            os.kill(os.getpid(), signal.SIGHUP)
            self.expr = None  # never reached

        def __del__(self) -> None:
            assert self.expr is None  # AttributeError: the stop came before the attribute

    stops: list[int] = []
    with stop_on_signals():
        try:
            HalfBuilt()
        except Interrupted as exc:  # the half-built object goes with the traceback, here
            stops.append(exc.signum)
    assert stops == [signal.SIGHUP]
    assert printed == []

    class Failing:
        def __del__(self) -> None:
            raise AttributeError("no stop: reported as usual")

    with stop_on_signals():
        Failing()
    assert len(printed) == 1


def test_a_swallowed_sigint_still_stops_the_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    printed: list[object] = []
    monkeypatch.setattr(sys, "unraisablehook", printed.append)  # "Exception ignored ..."
    finished: list[bool] = []

    class Finaliser:
        def __del__(self) -> None:
            os.kill(os.getpid(), signal.SIGINT)  # the handler raises inside __del__ ...
            finished.append(True)

    out = tmp_path / "out"

    def run() -> None:
        with stop_on_signals(), staged_tree(out) as stage:
            (stage / "part.txt").write_text("half")
            f = Finaliser()
            del f  # ... where Python can only swallow the exception, and goes on
            (stage / "more.txt").write_text("after the signal")

    with pytest.raises(Interrupted) as exc:
        run()
    assert finished == []  # the exception did fire inside the finaliser
    assert printed == []  # and was not printed as "Exception ignored ... Traceback"
    assert exc.value.status == 130  # the run stops at the swap with 128 + SIGINT
    assert not out.exists()
    assert _hidden(tmp_path) == []


_FORK_STOP = """
import os, signal, sys
from mumodel.numeric.cli import main
# the stop lands in a callback of the fork that starts the pool's workers, where Python
# swallows the exception its handler raises
os.register_at_fork(after_in_parent=lambda: os.kill(os.getpid(), signal.SIGINT))
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.parametrize(
    "argv",
    [
        ["ensemble", "--configs", "40000", "--grains", "10", "--workers", "2", "--format", "json"],
        ["sample", "--grains", "3", "--chains", "4", "--samples", "50", "--workers", "2"],
    ],
    ids=["ensemble", "sample"],
)
def test_a_stop_swallowed_while_the_workers_fork_prints_nothing(argv: list[str]) -> None:
    proc = subprocess.run([sys.executable, "-c", _FORK_STOP, *argv], capture_output=True,
                          text=True, env=ENV, timeout=120)  # fmt: skip
    assert proc.returncode == 130, proc.stderr
    assert proc.stdout == ""
    assert proc.stderr.strip().splitlines() == ["mumodel: interrupted by SIGINT"]


def test_a_file_created_during_the_run_is_kept(tmp_path: Path) -> None:
    out = tmp_path / "X"
    proc = _start("reproduce", "--out", str(out), "--skip", "derivation,audit", *SMALL)
    _wait_for(out.is_dir, proc)  # the target is claimed at once
    (out / "important.txt").write_text("data\n")
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == EXIT_IO
    line = err.strip()
    assert line.startswith("mumodel: error: --out ")
    assert "gained files during the run (important.txt)" in line
    assert "\n" not in line
    assert (out / "important.txt").read_text() == "data\n"
    assert _hidden(tmp_path) == []


def test_reproduce_refuses_a_symlinked_out(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    real = tmp_path / "real"
    real.mkdir()
    (tmp_path / "link").symlink_to(real)
    code = main(["reproduce", "--out", str(tmp_path / "link"), "--skip", "derivation,audit"])
    assert code == 2
    assert "is a symbolic link" in capsys.readouterr().err
    assert list(real.iterdir()) == []


def test_figures_write_through_a_linked_folder_but_refuse_linked_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    real = tmp_path / "real"
    real.mkdir()
    (tmp_path / "link").symlink_to(real)
    assert main(["figures", "--out", str(tmp_path / "link"), "--only", "5"]) == 0
    assert (real / "fig5.png").is_file()
    user = tmp_path / "user.csv"
    user.write_text("mine")
    (real / "fig5.csv").unlink()
    (real / "fig5.csv").symlink_to(user)
    capsys.readouterr()
    assert main(["figures", "--out", str(real), "--only", "5"]) == EXIT_IO
    assert "is a symbolic link" in capsys.readouterr().err
    assert user.read_text() == "mine"
    with pytest.raises(OutputError, match="symbolic link"), atomic_path(real / "fig5.csv"):
        pass


@pytest.mark.slow
def test_concurrent_reproduce_runs_on_one_target(tmp_path: Path) -> None:
    out = tmp_path / "out"
    procs = [_start("reproduce", "--out", str(out), "--skip", "derivation,audit", *SMALL)]
    _wait_for(out.is_dir, procs[0])
    procs.append(_start("reproduce", "--out", str(out), "--skip", "derivation,audit", *SMALL))
    for p in procs:
        _, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
    assert (out / "SUMMARY.md").is_file()
    assert (out / MARKER).read_text().startswith("written by mumodel")
    assert _hidden(tmp_path) == []


def test_an_empty_claim_is_given_back_on_failure(tmp_path: Path) -> None:
    out = tmp_path / "new"
    seen: list[bool] = []

    def run() -> None:
        with staged_tree(out):
            seen.append((out / MARKER).is_file())  # claimed while the run works
            raise MuModelError("boom")

    with pytest.raises(MuModelError, match="boom"):
        run()
    assert seen == [True]
    assert not out.exists()


def test_write_text_is_atomic_and_replaces(tmp_path: Path) -> None:
    target = tmp_path / "a.txt"
    write_text(target, "one")
    write_text(target, "two")
    assert target.read_text() == "two"
    assert _hidden(tmp_path) == []


@pytest.mark.slow
def test_sigint_late_in_the_run_never_exits_0_half_done(tmp_path: Path) -> None:
    """SIGINT at points spread over the last part of a run: the run stops with 130 (output
    absent, or complete when the signal came during the final renames) or had finished."""
    t0 = time.monotonic()
    first = _start(
        "reproduce", "--out", str(tmp_path / "timing"), "--skip", "derivation,audit", *SMALL
    )
    first.communicate(timeout=300)
    assert first.returncode == 0
    duration = time.monotonic() - t0
    for j, fraction in enumerate((0.7, 0.85, 0.95, 0.99)):
        out = tmp_path / f"run{j}"
        proc = _start("reproduce", "--out", str(out), "--skip", "derivation,audit", *SMALL)
        time.sleep(duration * fraction)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=300)
        seen = f"SIGINT at {fraction} of the run: exit {proc.returncode}, stderr {err!r}"
        assert "Exception ignored" not in err, seen
        assert "Traceback" not in err, seen
        complete = (out / "SUMMARY.md").is_file() and (out / MARKER).is_file()
        if proc.returncode == 0:
            assert complete, seen
            assert err == "", seen
        else:
            assert proc.returncode == 130, seen
            assert complete or not out.exists(), seen
        assert _hidden(tmp_path) == [], seen


def test_sigterm_while_highs_solves_a_long_programme_stops_the_command(tmp_path: Path) -> None:
    """HiGHS holds the main thread for a whole programme (minutes for the floor load of a
    2500-grain lattice): without its interrupt callback the SIGTERM waited for it."""
    width, grains = 50, 2500
    rows = "".join(f"{k},{k % width + 0.5},{k // width + 0.5},0.5\n" for k in range(grains))
    (tmp_path / "grains.csv").write_text("id,x,y,r\n" + rows, encoding="utf-8")
    (tmp_path / "boundaries.csv").write_text(
        f"id,x,y,nx,ny,mu\n-1,0,0,0,1,0.5\n-2,0,0,1,0,0.5\n-3,{width},0,-1,0,0.5\n", "utf-8"
    )
    proc = _start("network", "envelope", str(tmp_path), "--torque", "--quiet")
    try:
        time.sleep(4.0)  # the packing is read and its programme passed to HiGHS within 2 s
        assert proc.poll() is None, proc.communicate()
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=30)
    finally:
        proc.kill()  # (a no-op once it ended)
        proc.wait()
    assert (proc.returncode, err) == (128 + signal.SIGTERM, "mumodel: interrupted by SIGTERM\n")


def test_a_library_failing_while_the_stop_unwinds_it_is_reported_as_the_stop(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """matplotlib's PDF writer raised AttributeError from its own clean-up after a SIGINT."""
    import mumodel.numeric.cli.solve as solve_cli

    def handler(args: object) -> int:
        try:
            os.kill(os.getpid(), signal.SIGTERM)
        except Interrupted:
            raise AttributeError("'NoneType' object has no attribute 'pos'") from None
        return 0

    monkeypatch.setattr(solve_cli, "run", handler)
    assert main(["solve"]) == 128 + signal.SIGTERM
    assert capsys.readouterr().err == "mumodel: interrupted by SIGTERM\n"


def test_a_stop_after_the_outcome_is_settled_changes_nothing(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """SIGINT right after the status is known (the last bytecodes before the process exits)
    is ignored: the status stands and nothing is printed, no traceback."""
    import mumodel.numeric.cli as cli
    from mumodel.numeric import interrupt

    def settle_then_stop() -> None:
        interrupt.settle()
        os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(cli, "settle", settle_then_stop)
    assert main(["solve", "--grains", "3"]) == 0
    cap = capsys.readouterr()
    assert "interrupted" not in cap.err
    assert cap.out


def test_a_final_block_leaves_the_stops_ignored() -> None:
    """With final=True the process is about to exit: no stop may land between the block and
    the exit, so the stopping signals are ignored after it (instead of restored)."""
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)}
    try:
        with stop_on_signals(final=True):
            pass
        assert all(signal.getsignal(s) == signal.SIG_IGN for s in before)
        with stop_on_signals():
            pass
        assert signal.getsignal(signal.SIGINT) == signal.SIG_IGN  # what it found, restored
    finally:
        for s, handler in before.items():
            signal.signal(s, handler)


_STOP_DURING_START_UP = """\
import builtins, os, signal, sys
real = builtins.__import__
def imp(name, *args, **kwargs):
    if name == "mumodel.numeric.cli":  # the start-up's heavy import: the stop lands in it
        os.kill(os.getpid(), signal.{sig})
    return real(name, *args, **kwargs)
from mumodel.numeric.launch import main
builtins.__import__ = imp
sys.argv = ["mumodel", "solve"]
raise SystemExit(main())
"""


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_a_stop_while_the_command_starts_is_one_line(sig: str) -> None:
    """The console script's launcher: a stop during the imports, before the command's own
    policy is in force, ends the run with 128 + n and one line (no KeyboardInterrupt
    traceback), having written nothing."""
    proc = subprocess.run(
        [sys.executable, "-c", _STOP_DURING_START_UP.format(sig=sig)],
        capture_output=True,
        text=True,
        timeout=120,
        env=dict(os.environ, MPLBACKEND="Agg"),
    )
    assert proc.returncode == 128 + getattr(signal, sig)
    assert proc.stderr == f"mumodel: interrupted by {sig}\n"
    assert proc.stdout == ""


def test_the_console_script_is_the_launcher() -> None:
    import tomllib

    project = tomllib.loads((Path(__file__).parents[2] / "pyproject.toml").read_text("utf-8"))
    assert project["project"]["scripts"]["mumodel"] == "mumodel.numeric.launch:main"


def _plant(folder: Path, name: str, dead: int) -> list[Path]:
    """Files and folders a user keeps beside the output ``name`` whose names a clean-up by
    pattern would take for a dead run's temporaries (``.NAME.<digits>-...``, a dead process's
    id, this program's prefixes)."""
    folder.mkdir(parents=True, exist_ok=True)
    planted = [folder / f".{name}.2024-01-05.bak", folder / f".{name}.{dead}-notes.txt"]
    for path in planted:
        path.write_text("mine")
    tree = folder / f".{name}.{dead}-archive" / "sub"
    tree.mkdir(parents=True)
    (tree / "keep.txt").write_text("mine")
    planted.append(tree / "keep.txt")
    for look in (f".mumodel-stage-{dead}-{name}", f".mumodel-scratch-{dead}-{name}"):
        (folder / look).mkdir()
        (folder / look / "keep.txt").write_text("mine")
        planted.append(folder / look / "keep.txt")
    return planted


@pytest.mark.slow
def test_user_files_named_like_temporaries_survive_every_writer(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    dead = _dead_pid()
    data = tmp_path / "d.csv"
    data.write_text("filled_mass,apparent_mass\n10,8\n20,14\n30,19\n40,23\n")
    kept = _plant(tmp_path, "fit.png", dead)
    code = main(["fit", str(data), "--model", "homogeneous", "--plot", str(tmp_path / "fit.png")])
    assert code == 0, capsys.readouterr().err
    figs = tmp_path / "figs"
    kept += _plant(figs, "envelope.caption.txt", dead) + _plant(figs, "fig5.csv", dead)
    assert main(["figures", "--out", str(figs), "--only", "5,envelope"]) == 0
    kept += _plant(tmp_path, "out", dead)
    aside = tmp_path / f".out.old-{dead}-mine" / "previous"
    aside.mkdir(parents=True)
    (aside / "thesis.tex").write_text("mine")
    kept.append(aside / "thesis.tex")
    building = tmp_path / f".out.building-{dead}-mine"
    building.mkdir()
    (building / "draft.txt").write_text("mine")
    kept.append(building / "draft.txt")
    with staged_tree(tmp_path / "out") as stage:
        (stage / "a.txt").write_text("x")
    with staged_tree(tmp_path / "out") as stage:  # a second run replaces the first
        (stage / "a.txt").write_text("y")
    for path in kept:
        assert path.read_text() == "mine", path
    assert (tmp_path / "out" / "a.txt").read_text() == "y"
    assert not (tmp_path / "out" / "thesis.tex").exists()  # a user's folder is never moved in


_KILLED_INSIDE = """\
import os, sys
from pathlib import Path
from mumodel.numeric.io import atomic_path, staged_files, staged_tree
where, what = Path(sys.argv[1]), sys.argv[2]
if what == "file":
    with atomic_path(where / "fit.png") as tmp:
        tmp.write_text("half")
        os._exit(9)
if what == "files":
    with staged_files(where) as stage:
        stage.path("fig5.csv").write_text("half")
        os._exit(9)
if what == "tree":
    with staged_tree(where / "out") as stage:
        (stage / "a.txt").write_text("half")
        os._exit(9)
if what == "swap":  # killed between the swap's two renames: the previous output is aside
    real = os.rename
    calls = []
    def rename(a, b):
        calls.append(a)
        if len(calls) == 2:
            os._exit(9)
        real(a, b)
    os.rename = rename
    with staged_tree(where / "out") as stage:
        (stage / "a.txt").write_text("second")
"""


def _killed_inside(where: Path, what: str) -> None:
    proc = subprocess.run([sys.executable, "-c", _KILLED_INSIDE, str(where), what], check=False)
    assert proc.returncode == 9


@pytest.mark.parametrize("what", ["file", "files", "tree"])
def test_the_temporaries_of_a_killed_run_are_removed_by_the_next(tmp_path: Path, what: str) -> None:
    before = set(_hidden(tmp_path))
    _killed_inside(tmp_path, what)
    left = set(_hidden(tmp_path)) - before
    assert left, "the killed run left nothing behind"
    if what == "file":
        write_text(tmp_path / "fit.png", "whole")
    elif what == "files":
        assert main(["figures", "--out", str(tmp_path), "--only", "5", "--format", "png"]) == 0
    else:
        with staged_tree(tmp_path / "out") as stage:
            (stage / "a.txt").write_text("whole")
    assert set(_hidden(tmp_path)) == before
    if what == "tree":
        assert (tmp_path / "out" / "a.txt").read_text() == "whole"


def test_a_running_process_keeps_its_temporaries(tmp_path: Path) -> None:
    with atomic_path(tmp_path / "a.txt") as tmp:
        tmp.write_text("half")
        write_text(tmp_path / "b.txt", "another writer in the same folder meanwhile")
        assert tmp.read_text() == "half"
    assert (tmp_path / "a.txt").read_text() == "half"
    assert _hidden(tmp_path) == []


def test_a_previous_output_a_killed_run_moved_aside_is_put_back(tmp_path: Path) -> None:
    with staged_tree(tmp_path / "out") as stage:
        (stage / "a.txt").write_text("first")
    _killed_inside(tmp_path, "swap")
    assert not (tmp_path / "out").exists()  # killed with the previous output aside
    with pytest.raises(RuntimeError, match="fail"), staged_tree(tmp_path / "out"):
        raise RuntimeError("fail")
    assert (tmp_path / "out" / "a.txt").read_text() == "first"
    assert _hidden(tmp_path) == []


def test_a_marker_that_lists_paths_outside_its_folder_deletes_none_of_them(tmp_path: Path) -> None:
    # the marker is a plain file anyone can edit: a line naming a file elsewhere, by an
    # absolute path, by '..' or behind a linked folder, is no file of ours
    out = tmp_path / "out"
    with staged_tree(out) as stage:
        (stage / "a.txt").write_text("x")
    precious = [tmp_path / "elsewhere" / "absolute.txt", tmp_path / "beside.txt",
                tmp_path / "elsewhere" / "linked.txt"]  # fmt: skip
    precious[0].parent.mkdir()
    for path in precious:
        path.write_text("mine")
    with (out / MARKER).open("a", encoding="utf-8") as fh:
        fh.write(f"{precious[0]}\n../beside.txt\n../../beside.txt\nsub/../../beside.txt\n")
    with staged_tree(out) as stage:
        (stage / "a.txt").write_text("y")
    (out / "sub").symlink_to(tmp_path / "elsewhere")  # a link in a previous output: refused
    with pytest.raises(MuModelError, match="holds files mumodel did not write"), staged_tree(out):
        pass
    for path in precious:
        assert path.read_text() == "mine", path
    assert (out / "a.txt").read_text() == "y"


def test_a_listed_file_behind_a_linked_folder_is_not_deleted(tmp_path: Path) -> None:
    # the last guard of the deletion: a marker line inside the folder's name space whose
    # file lies elsewhere, through a link (the runs refuse such a folder before this)
    from mumodel.numeric.io import _remove_listed

    out, elsewhere = tmp_path / "out", tmp_path / "elsewhere"
    out.mkdir()
    elsewhere.mkdir()
    (elsewhere / "linked.txt").write_text("mine")
    (out / "sub").symlink_to(elsewhere)
    (out / "a.txt").write_text("x")
    (out / MARKER).write_text("written by mumodel\nfiles:\na.txt\nsub/linked.txt\n", "utf-8")
    _remove_listed(out)
    assert (elsewhere / "linked.txt").read_text() == "mine"
    assert not (out / "a.txt").exists()


def test_a_failed_write_leaves_none_of_the_folders_it_made(tmp_path: Path) -> None:
    from mumodel.numeric.io import check_writable, staged_files

    deep = tmp_path / "a" / "b" / "c"
    check_writable(deep)  # probes the nearest existing folder, makes nothing
    assert list(tmp_path.iterdir()) == []

    class WriterError(Exception):
        pass

    def half_written(stage: Callable[[Path], Any]) -> None:
        with stage(deep) as staged:
            target = staged.path("x.txt") if hasattr(staged, "path") else staged / "x.txt"
            target.write_text("half", "utf-8")
            raise WriterError

    for stage in (staged_files, staged_tree):
        with pytest.raises(WriterError):
            half_written(stage)
        assert list(tmp_path.iterdir()) == [], stage.__name__


def test_an_out_below_a_file_is_refused_naming_the_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "afile").write_text("mine", "utf-8")
    out = str(tmp_path / "afile" / "sub")
    for argv in (["derive", "--out", out], ["reproduce", "--out", out],
                 ["figures", "--only", "5", "--out", out]):  # fmt: skip
        assert main(argv) != 0
        err = capsys.readouterr().err
        assert f"{tmp_path / 'afile'} is not a folder" in err, (argv, err)
    assert (tmp_path / "afile").read_text("utf-8") == "mine"


def test_a_failed_write_through_dot_dot_keeps_the_existing_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from mumodel.numeric.io import staged_files

    monkeypatch.chdir(tmp_path)
    (tmp_path / "existing").mkdir()  # empty: rmdir would remove it

    def half_written() -> None:
        with staged_files("new/../existing/out") as staged:
            staged.path("a.txt").write_text("x", "utf-8")
            raise RuntimeError

    with pytest.raises(RuntimeError):
        half_written()
    assert (tmp_path / "existing").is_dir()
    assert list((tmp_path / "existing").iterdir()) == []


def _stop_at_the_first_rename(monkeypatch: pytest.MonkeyPatch, into: Path) -> None:
    """SIGTERM to this process at the first rename of a file into the folder ``into`` (one
    into a staging folder is not the output's)."""
    real = os.replace
    sent: list[int] = []

    def replace_and_stop(src: Any, dst: Any) -> None:
        if not sent and Path(dst).parent == into:
            sent.append(1)
            os.kill(os.getpid(), signal.SIGTERM)
        real(src, dst)

    monkeypatch.setattr(os, "replace", replace_and_stop)


def test_a_stop_that_waited_for_the_final_renames_says_the_output_is_complete(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Its status is still 128 + n, but "interrupted by SIGTERM" alone left a user to guess
    whether the output was the new one or none."""
    target = tmp_path / "a.txt"
    _stop_at_the_first_rename(monkeypatch, tmp_path)
    with pytest.raises(Interrupted) as info, stop_on_signals():
        write_text(target, "new")
    assert (info.value.status, info.value.written) == (143, str(target))
    assert target.read_text() == "new"


def test_the_command_line_names_the_output_a_waiting_stop_let_finish(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "figs"
    _stop_at_the_first_rename(monkeypatch, out)
    status = main(["figures", "--out", str(out), "--only", "kj", "--format", "png", "--quiet"])
    written = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    assert status == 143
    assert capsys.readouterr().err == (
        f"mumodel: interrupted by SIGTERM after {out}/ ({len(written)} files) was written in full\n"
    )
    assert "figkj.png" in written


def test_a_stop_while_a_file_is_staged_for_a_larger_output_claims_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A figure's file renamed into the staging folder is not the output: the stop discards
    the stage, so the message must not say the file was written."""
    out = tmp_path / "figs"
    real = os.replace
    sent: list[int] = []

    def replace_and_stop(src: Any, dst: Any) -> None:
        if not sent and scratch.PREFIX in str(Path(dst).parent):
            sent.append(1)
            os.kill(os.getpid(), signal.SIGTERM)
        real(src, dst)

    monkeypatch.setattr(os, "replace", replace_and_stop)
    status = main(["figures", "--out", str(out), "--only", "kj", "--format", "png", "--quiet"])
    assert (status, capsys.readouterr().err) == (143, "mumodel: interrupted by SIGTERM\n")
    assert sent
    assert not out.exists()
