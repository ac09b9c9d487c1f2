"""Tasks on a process pool: their results and errors, a worker that dies, clean-up, signals,
and the same error policy in process."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path

import pytest

from mumodel.numeric.errors import InadmissibleError, InternalError, MuModelError, OutputError
from mumodel.numeric.interrupt import stop_on_signals
from mumodel.numeric.pool import children_started, process_pool, result, run, usable_cores


def _exists(pid: int) -> bool:
    """The process exists (a zombie counts: it was not reaped)."""
    return Path(f"/proc/{pid}").exists()


def _fails_with(kind: str) -> None:
    if kind == "model":
        raise InadmissibleError("contact (2,3)\nis not compressive")
    if kind == "bug":
        raise KeyError("a bug")
    if kind == "disk":
        raise OSError(28, "No space left on device", "/out/fig4.png")
    if kind == "kill":
        os.kill(os.getpid(), signal.SIGKILL)
    if kind == "term":
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)
    os._exit(3)


def _pid_then_sleep(seconds: float) -> int:
    time.sleep(seconds)
    return os.getpid()


def test_the_result_comes_back_from_a_worker() -> None:
    with process_pool(2) as pool:
        assert pool is not None
        pid = result(run(pool, "pid", _pid_then_sleep, 0.0), "pid")
    assert pid != os.getpid()


@pytest.mark.parametrize("kind", ["model", "bug", "disk"])
def test_a_worker_reports_an_error_as_this_process_would(kind: str) -> None:
    """In process (no executor) and in a worker the same failure is the same error: a model
    error keeps its class and its message on one line, a bug is an internal error naming
    the task, and a full disk an output error (it was an internal one, 70 instead of 74)."""
    with pytest.raises(MuModelError) as here:
        result(run(None, "work", _fails_with, kind), "work")
    with process_pool(1) as pool, pytest.raises(MuModelError) as there:
        result(run(pool, "work", _fails_with, kind), "work")
    assert type(here.value) is type(there.value)
    assert str(here.value) == str(there.value)
    if kind == "model":
        assert type(here.value) is InadmissibleError
        assert str(here.value) == "contact (2,3) is not compressive"
    elif kind == "disk":
        assert type(here.value) is OutputError
        assert str(here.value) == (
            "work: cannot write output (/out/fig4.png): No space left on device"
        )
    else:
        assert type(here.value) is InternalError
        assert str(here.value) == "internal error: work: KeyError: 'a bug'"


@pytest.mark.parametrize(
    ("kind", "needle"),
    [("kill", "ended without a result: signal 9 (SIGKILL)"), ("exit", "exit code 3")],
)
def test_a_worker_that_dies_is_a_one_line_internal_error(kind: str, needle: str) -> None:
    with process_pool(1) as pool, pytest.raises(InternalError) as exc:
        result(run(pool, "w", _fails_with, kind), "w")
    assert str(exc.value).startswith("internal error: w ended without a result: ")
    assert needle in str(exc.value)
    assert "\n" not in str(exc.value)


def _fail_while_a_worker_sleeps() -> list[int]:
    with process_pool(2) as pool:
        run(pool, "sleep", _pid_then_sleep, 60.0)
        assert pool is not None
        pids = list(pool._processes or ())  # type: ignore[attr-defined]
        assert len(pids) == 2
        assert all(_exists(p) for p in pids)
        raise RuntimeError(f"failed here {' '.join(map(str, pids))}")


def test_an_error_here_kills_and_reaps_the_workers() -> None:
    started = children_started()
    with pytest.raises(RuntimeError, match="failed here") as exc:
        _fail_while_a_worker_sleeps()
    pids = [int(p) for p in str(exc.value).split()[2:]]
    assert children_started() == started + 2
    assert not any(_exists(p) for p in pids)


def test_the_workers_take_the_default_signal_actions() -> None:
    """Inside the command line's policy (a handler that raises) a worker still dies of a
    SIGTERM sent to it, as the default action does."""
    with stop_on_signals():
        with process_pool(1) as pool, pytest.raises(InternalError, match=r"signal 15 \(SIGTERM\)"):
            result(run(pool, "w", _fails_with, "term"), "w")
        assert signal.getsignal(signal.SIGTERM) not in (signal.SIG_DFL, None)


def test_a_pool_forks_at_its_first_task_and_not_while_another_thread_runs() -> None:
    started = children_started()
    with process_pool(2):
        pass
    assert children_started() == started
    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        with process_pool(2) as pool:
            assert pool is None
            assert result(run(pool, "pid", _pid_then_sleep, 0.0), "pid") == os.getpid()
    finally:
        stop.set()
        t.join()
    with process_pool(0) as pool:
        assert pool is None


def test_usable_cores_counts_the_affinity() -> None:
    """The cores this process may run on: its affinity set where the platform has one."""
    expected = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    assert usable_cores() >= 1
    if expected is not None:
        assert usable_cores() == expected


def test_an_executor_that_is_none_or_takes_no_tasks_is_a_parameter_error() -> None:
    """Both read as a bug of the package ("internal error: ... AttributeError")."""
    from concurrent.futures import ThreadPoolExecutor

    from mumodel.numeric.errors import ParameterError

    with pytest.raises(ParameterError, match=r"^executor must be a concurrent\.futures\.Exec"):
        run("pool", "square", pow, 7, 2)  # type: ignore[arg-type]
    closed = ThreadPoolExecutor(1)
    closed.shutdown()
    with pytest.raises(ParameterError, match=r"^executor takes no more tasks: cannot schedule"):
        result(run(closed, "square", pow, 7, 2), "square")
