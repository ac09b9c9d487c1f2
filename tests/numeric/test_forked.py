"""A function in a forked child: its result, its errors, a killed child, clean-up, signals."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from mumodel.numeric.errors import InadmissibleError, InternalError, MuModelError
from mumodel.numeric.forked import Child, can_fork, children_started, forked, ready, report
from mumodel.numeric.interrupt import stop_on_signals


def _exists(pid: int) -> bool:
    """The process exists (a zombie counts: it was not reaped)."""
    return Path(f"/proc/{pid}").exists()


def test_the_result_comes_back_from_a_closure() -> None:
    base = np.arange(5.0)

    def work(k: float) -> tuple[int, np.ndarray]:
        return os.getpid(), base * k

    before = children_started()
    with forked(work, 3.0, name="worker") as child:
        pid, values = child.result()
    assert pid == child.pid != os.getpid()  # it ran in the child
    np.testing.assert_array_equal(values, base * 3.0)
    assert child.exitcode == 0
    assert children_started() == before + 1
    assert not _exists(child.pid)  # reaped


def test_reports_arrive_in_order_then_the_result() -> None:
    def work(n: int) -> str:
        for i in range(n):
            report(np.full(50_000, i))  # 400 kB each: more than a pipe holds
        return "done"

    with forked(work, 4) as child:
        got = [child.receive() for _ in range(5)]
    assert [k for k, _ in got] == ["report"] * 4 + ["result"]
    assert [int(v[0]) for _, v in got[:4]] == [0, 1, 2, 3]
    assert got[4][1] == "done"


def test_report_outside_a_child_is_refused() -> None:
    with pytest.raises(RuntimeError, match="in the child"):
        report(1)


def test_a_model_error_keeps_its_class_and_one_line_message() -> None:
    def work() -> None:
        raise InadmissibleError("inadmissible: configuration 7: contact (3,4)\nis not compressive")

    with pytest.raises(InadmissibleError) as exc, forked(work) as child:
        child.result()
    assert str(exc.value) == "inadmissible: configuration 7: contact (3,4) is not compressive"
    assert type(exc.value) is InadmissibleError


def test_an_unexpected_error_is_an_internal_error_naming_the_child() -> None:
    def work() -> None:
        missing: dict[str, int] = {}
        missing["missing"]

    with pytest.raises(InternalError) as exc, forked(work, name="ensemble worker 1") as child:
        child.result()
    assert str(exc.value) == "internal error: ensemble worker 1: KeyError: 'missing'"


@pytest.mark.parametrize(
    ("how", "needle"),
    [("kill", "ended without a result: signal 9 (SIGKILL)"), ("exit", "exit code 3")],
)
def test_a_child_that_dies_without_a_result_is_a_one_line_error(how: str, needle: str) -> None:
    def work() -> None:
        if how == "kill":
            os.kill(os.getpid(), signal.SIGKILL)
        os._exit(3)

    with pytest.raises(InternalError) as exc, forked(work, name="w") as child:
        child.result()
    assert needle in str(exc.value)
    assert f"w (pid {child.pid})" in str(exc.value)
    assert "\n" not in str(exc.value)


def test_an_error_in_the_parent_kills_and_reaps_the_child() -> None:
    def work() -> None:
        time.sleep(60)

    def fail_while_the_child_runs() -> Child[None]:
        with forked(work) as child:
            assert _exists(child.pid)
            raise RuntimeError(f"parent failed {child.pid}")

    with pytest.raises(RuntimeError, match="parent failed") as exc:
        fail_while_the_child_runs()
    pid = int(str(exc.value).split()[-1])
    assert not _exists(pid)


def test_the_child_takes_the_default_signal_actions() -> None:
    """Inside the command line's policy (a handler that raises) the child still dies of a
    SIGTERM sent to it, as the default action does."""

    def work() -> None:
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)

    with stop_on_signals():
        with pytest.raises(InternalError, match=r"signal 15 \(SIGTERM\)"), forked(work) as child:
            child.result()
        assert signal.getsignal(signal.SIGTERM) not in (signal.SIG_DFL, None)


def test_the_child_never_runs_atexit_nor_flushes_the_parents_buffers() -> None:
    code = (
        "import atexit, sys\n"
        "from mumodel.numeric.forked import forked\n"
        "atexit.register(lambda: print('atexit ran'))\n"
        "sys.stdout.write('buffered\\n')\n"  # a pipe: held in the buffer, not yet written
        "with forked(lambda: 5) as child:\n"
        "    print(child.result())\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=60
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == ["buffered", "5", "atexit ran"]


def test_the_child_closes_what_it_is_told_and_the_other_childrens_pipes() -> None:
    r, w = os.pipe()
    try:

        def drain() -> bytes:
            with os.fdopen(r, "rb") as f:
                return f.read()  # an end of file only if no process holds w

        def fds() -> list[str]:  # what every descriptor of the child points to
            out = []
            for fd in os.listdir("/proc/self/fd"):
                with contextlib.suppress(OSError):  # the listing's own, closed by now
                    out.append(os.readlink(f"/proc/self/fd/{fd}"))
            return out

        with forked(drain, close_in_child=(w,)) as reader, forked(fds) as other:
            os.write(w, b"chunk numbers")
            os.close(w)
            w = -1
            assert reader.result() == b"chunk numbers"
            pipe = os.readlink(f"/proc/self/fd/{reader.fileno()}")  # e.g. pipe:[123]
            assert pipe.startswith("pipe:")
            assert pipe not in other.result()
    finally:
        os.close(r)
        if w >= 0:
            os.close(w)


def test_ready_says_which_child_has_something_to_read() -> None:
    def slow() -> int:
        time.sleep(0.5)
        return 1

    with forked(slow) as a, forked(lambda: 2) as b:
        assert ready([a, b], timeout=20) == [b]
        assert b.result() == 2
        assert ready([a], timeout=0) == []
        assert a.result() == 1


def test_no_fork_while_another_thread_runs() -> None:
    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        assert not can_fork()
        with pytest.raises(RuntimeError, match="no other thread"), forked(lambda: 1):
            pass
    finally:
        stop.set()
        t.join()
    assert can_fork()


def test_model_errors_of_unknown_classes_stay_model_errors() -> None:
    class LocalError(MuModelError):
        pass

    def work() -> None:
        raise LocalError("one line")

    with pytest.raises(MuModelError, match="one line"), forked(work) as child:
        child.result()


def test_usable_cores_counts_the_affinity() -> None:
    """The cores this process may run on: its affinity set where the platform has one."""
    from mumodel.numeric.forked import usable_cores

    expected = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    assert usable_cores() >= 1
    if expected is not None:
        assert usable_cores() == expected


def _open_files() -> set[str]:
    """What this process's descriptors point to (``pipe:[inode]`` for a pipe)."""
    out = set()
    for n in os.listdir("/proc/self/fd"):
        with contextlib.suppress(OSError):  # the listing's own descriptor is gone by now
            out.add(os.readlink(f"/proc/self/fd/{n}"))
    return out


def _middle() -> tuple[str, set[str]]:
    """A child that forks a grandchild: its own channel, and the grandchild's open files."""
    from mumodel.numeric import forked as forked_module

    channel = os.readlink(f"/proc/self/fd/{forked_module._channel[0]}")
    with forked(_open_files, name="grandchild") as grand:
        return channel, grand.result()


@pytest.mark.skipif(not Path("/proc/self/fd").is_dir(), reason="needs /proc")
def test_a_grandchild_does_not_hold_its_parents_channel() -> None:
    """Else the top process would not see the end of a middle child that died while its own
    child still ran."""
    with forked(_middle, name="middle") as child:
        channel, grand_files = child.result()
    assert channel.startswith("pipe:")
    assert channel not in grand_files


def _fails_with(kind: str) -> None:
    if kind == "model":
        raise InadmissibleError("contact (2,3)\nis not compressive")
    raise KeyError("a bug")


@pytest.mark.parametrize("kind", ["model", "bug"])
def test_in_process_fallback_reports_like_a_child(kind: str) -> None:
    """run_here (no fork) and forked (a child) turn the same failure into the same error."""
    from mumodel.numeric.forked import run_here

    with pytest.raises(MuModelError) as here:
        run_here(_fails_with, kind, name="work")
    with forked(_fails_with, kind, name="work") as child, pytest.raises(MuModelError) as there:
        child.result()
    assert type(here.value) is type(there.value)
    assert str(here.value) == str(there.value)
    assert type(here.value) is (InadmissibleError if kind == "model" else InternalError)
