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

import pytest

from mumodel.numeric.cli import EXIT_IO, main
from mumodel.numeric.errors import MuModelError, OutputError
from mumodel.numeric.interrupt import Interrupted, stop_on_signals
from mumodel.numeric.io import MARKER, STAGE_PREFIX, atomic_path, staged_tree, write_text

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


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


@pytest.mark.parametrize("sig", [signal.SIGHUP, signal.SIGTERM, signal.SIGINT])
def test_a_stop_signal_to_reproduce_removes_its_staging(tmp_path: Path, sig: int) -> None:
    out = tmp_path / "out"
    proc = _start("reproduce", "--out", str(out), "--skip", "derivation,audit")
    _wait_for(lambda: any(".out.building-" in n for n in _hidden(tmp_path)), proc)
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
    _wait_for(lambda: out.is_dir() and any(STAGE_PREFIX in n for n in _hidden(out)), proc)
    time.sleep(0.5)
    proc.send_signal(signal.SIGHUP)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGHUP
    assert "Traceback" not in err
    assert not out.exists()  # made by the run, empty again, removed


def _alive(pid: int) -> bool:
    """The process exists and is not a zombie waiting to be reaped."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


@pytest.mark.tex
def test_sigterm_during_pdflatex_stops_it_and_leaves_nothing(
    tmp_path: Path, children_of: Callable[[int], list[int]]
) -> None:
    """On a terminal ``derive --pdf`` shows pdflatex's runs as progress; a SIGTERM while
    pdflatex runs kills it with its process group and leaves nothing behind."""
    out = tmp_path / "d"
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 30, 100, 0, 0))
    proc = subprocess.Popen(
        [*CLI, "derive", "--pdf", "--out", str(out)],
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
    for pid in seen:  # killed with its process group (its entry goes once init reaps it)
        deadline = time.monotonic() + 10
        while _alive(pid) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not _alive(pid)
    assert [p.name for p in out.iterdir() if p.name.startswith(".mumodel-tex-")] == []
    assert not (out / "mu-model-derivation.pdf").exists()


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


def test_stale_staging_folders_of_a_killed_run_are_removed(tmp_path: Path) -> None:
    dead = _dead_pid()
    out = tmp_path / "out"
    building = tmp_path / f".out.building-{dead}-abc"
    building.mkdir()
    (building / "half.png").write_text("partial")
    alive = tmp_path / f".out.building-{os.getppid()}-xyz"  # a running process: kept
    alive.mkdir()
    figs = tmp_path / "figs"
    figs.mkdir()
    stale_stage = figs / f"{STAGE_PREFIX}{dead}-q"
    stale_stage.mkdir()
    stale_tmp = figs / f".fig5.csv.{dead}-r.csv"
    stale_tmp.write_text("partial")
    assert main(["figures", "--out", str(figs), "--only", "5", "--format", "png"]) == 0
    assert not stale_stage.exists()
    assert not stale_tmp.exists()
    with staged_tree(out) as stage:
        (stage / "a.txt").write_text("x")
    assert not building.exists()
    assert alive.is_dir()


def test_previous_output_moved_aside_by_a_killed_run_is_restored(tmp_path: Path) -> None:
    out = tmp_path / "out"
    with staged_tree(out) as stage:
        (stage / "a.txt").write_text("first")
    aside = tmp_path / f".out.old-{_dead_pid()}-k"
    aside.mkdir()
    os.rename(out, aside / "previous")  # killed between the two renames of the swap
    with pytest.raises(RuntimeError, match="fail"), staged_tree(out):
        raise RuntimeError("fail")
    assert (out / "a.txt").read_text() == "first"
    assert not aside.exists()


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
