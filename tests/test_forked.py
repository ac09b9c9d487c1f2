"""The forked worker: results, errors, a killed child, clean-up, and when forking is refused."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

from mumodel.numeric.errors import InadmissibleError, InternalError, MuModelError
from mumodel.numeric.forked import can_fork, forked, usable_cores

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")


def _pid_and_square(x: int) -> tuple[int, int]:
    return os.getpid(), x * x


def _raise_inadmissible() -> None:
    raise InadmissibleError("contact (3,4) is not compressive")


def _raise_bug() -> None:
    raise KeyError("a bug\nover two lines")


def _die() -> None:
    os.kill(os.getpid(), signal.SIGKILL)


def _sleep() -> int:
    time.sleep(60)
    return 0


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie still answers kill(0); its state in /proc says whether it still runs
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as fh:
            return fh.read().split()[2] != "Z"
    except OSError:
        return False


def test_result_comes_from_another_process() -> None:
    with forked(_pid_and_square, 7, name="square") as child:
        pid, value = child.result()
    assert value == 49
    assert pid != os.getpid()


def test_package_errors_keep_their_class_and_one_line_message() -> None:
    with (
        forked(_raise_inadmissible, name="ensemble") as child,
        pytest.raises(InadmissibleError) as ei,
    ):
        child.result()
    assert str(ei.value) == "ensemble: contact (3,4) is not compressive"


def test_other_errors_become_internal_errors_on_one_line() -> None:
    with forked(_raise_bug, name="audit") as child, pytest.raises(InternalError) as ei:
        child.result()
    assert "\n" not in str(ei.value)
    assert str(ei.value).startswith("audit: ")


def test_a_killed_child_is_reported_with_its_exit_status() -> None:
    with forked(_die, name="figures") as child, pytest.raises(MuModelError) as ei:
        child.result()
    assert "ended without a result" in str(ei.value)
    assert f"exit status {-signal.SIGKILL}" in str(ei.value)


def _fail_beside(pids: list[int]) -> None:
    with forked(_sleep, name="sleeper") as child:
        pids.append(child._proc.pid)
        assert _alive(pids[0])
        raise RuntimeError("the parent failed")


def test_leaving_the_block_kills_a_running_child() -> None:
    pids: list[int] = []
    with pytest.raises(RuntimeError, match="the parent failed"):
        _fail_beside(pids)
    assert len(pids) == 1
    assert not _alive(pids[0])


def test_no_fork_while_another_thread_runs() -> None:
    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        assert not can_fork()
        with pytest.raises(RuntimeError, match="single running thread"), forked(sum, [1], name="x"):
            pass
    finally:
        stop.set()
        t.join()
    assert can_fork()


def test_usable_cores_is_positive() -> None:
    assert usable_cores() >= 1
