"""Worker processes: a standard process pool, and one error policy for what runs in it.

Every parallel computation of the package (the ensemble's chunks, the sampling chains, the
envelope's maxima, the audit's halves, the figures of ``reproduce``) takes an optional
:class:`concurrent.futures.Executor` and runs in this process without one.  Any executor
does: :func:`process_pool` makes the one the command line uses (``--workers``), a
:class:`concurrent.futures.ProcessPoolExecutor` with the ``fork`` start method, and a
``distributed`` client's ``get_executor()`` works as well.  What is submitted is a
module-level function with picklable arguments, wrapped in :func:`call`.

The error policy is the same in a worker as in this process:

* a :class:`~mumodel.numeric.errors.MuModelError` keeps its class and its message, on one
  line (exit status 2, 70, ... on the command line, as in process);
* an :class:`OSError` (a full disk, an unwritable file) becomes an
  :class:`~mumodel.numeric.errors.OutputError` (exit status 74) naming the task;
* any other exception becomes an :class:`~mumodel.numeric.errors.InternalError` naming the
  task, the exception's type and its message, on one line (:func:`call`);
* a worker that dies gives an ``InternalError`` naming its exit code or its signal
  (:func:`result`) -- unless this process was itself stopped by a signal
  (:mod:`.interrupt`), which is then raised instead.

The pool's workers take the default action for SIGINT, SIGTERM and SIGHUP (a stop sent to
the process group ends them at once), leaving the ``with`` block of :func:`process_pool`
through an exception (a stop, an error) kills the workers that still run, and a worker
whose parent ends without clean-up (SIGKILL) is killed by the system (:func:`die_with`),
so none outlives the command.

Examples
--------
>>> from mumodel.numeric.errors import ParameterError
>>> with process_pool(1) as ex:
...     result(ex.submit(call, "square", pow, 7, 2), "square")
49
>>> def refuse():
...     raise ParameterError("grains must be an integer >= 1 (got 0)")
>>> try:
...     call("column", refuse)
... except ParameterError as exc:
...     print(type(exc).__name__, exc)
ParameterError grains must be an integer >= 1 (got 0)
>>> try:
...     call("parse", int, "x")
... except InternalError as exc:
...     print(exc)
internal error: parse: ValueError: invalid literal for int() with base 10: 'x'
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any, TypeVar

from mumodel.numeric.errors import InternalError, MuModelError, OutputError, ParameterError
from mumodel.numeric.interrupt import SIGNALS, raise_if_interrupted
from mumodel.numeric.limits import WORKERS_MAX

if TYPE_CHECKING:  # concurrent.futures and multiprocessing load when a computation runs
    from concurrent.futures import Executor, Future

__all__ = [
    "MAX_WORKERS",
    "call",
    "check_executor",
    "children_started",
    "default_stop_signals",
    "default_workers",
    "die_with",
    "process_pool",
    "result",
    "run",
    "usable_cores",
]

T = TypeVar("T")

MAX_WORKERS = WORKERS_MAX
"""Most worker processes a command starts (``--workers``)."""

_started: set[int] = set()
"""Pids of the workers the pools of this process started (for :func:`children_started`)."""


def usable_cores() -> int:
    """The cores this process may run on (its CPU affinity), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - platforms without affinity
        return max(1, os.cpu_count() or 1)


def default_workers() -> int:
    """The cores this process may use, at most :data:`MAX_WORKERS`."""
    return min(MAX_WORKERS, usable_cores())


def children_started() -> int:
    """How many worker processes the pools of this process have started so far (the
    benchmarks count their memory)."""
    return len(_started)


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


def _rebuilt(cls: type[MuModelError], text: str) -> MuModelError:
    try:
        return cls(text)
    except Exception:  # a class that cannot be built from a message alone
        return MuModelError(text)


def _internal(name: str, exc: Exception) -> InternalError:
    text = _one_line(exc)
    kind = type(exc).__name__ + (f": {text}" if text else "")
    return InternalError(f"internal error: {name}: {kind}")


def call(name: str, target: Callable[..., T], *args: Any) -> T:
    """``target(*args)`` under the error policy of the module docstring (``name`` names the
    task in an internal error).  Submit this, not ``target``: it runs in the worker."""
    try:
        return target(*args)
    except MuModelError as exc:
        raise _rebuilt(type(exc), _one_line(exc)) from None
    except OSError as exc:  # a full disk, an unwritable file: an output error (74), not ours
        where = f" ({exc.filename})" if exc.filename else ""
        raise OutputError(f"{name}: cannot write output{where}: {exc.strerror or exc}") from None
    except Exception as exc:
        raise _internal(name, exc) from None


def check_executor(executor: object) -> None:
    """Refuse an ``executor`` that is neither None nor has ``submit`` (a
    :class:`ParameterError` naming it); every computation that takes one checks it first, so
    a wrong one is refused even where no task would be submitted."""
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise ParameterError(
            f"executor must be a concurrent.futures.Executor or None (got "
            f"{type(executor).__name__})"
        )


def run(executor: Executor | None, name: str, target: Callable[..., T], *args: Any) -> Future[T]:
    """``target(*args)`` submitted to ``executor`` through :func:`call`, or run here at once
    when there is none (a finished future holds its result or its error)."""
    from concurrent.futures import Future

    if executor is not None:
        check_executor(executor)
        try:
            future = executor.submit(call, name, target, *args)
        except Exception as exc:  # a broken or shut-down pool refuses tasks: the future holds why
            future = Future()
            if isinstance(exc, RuntimeError) and "shutdown" in str(exc):
                exc = ParameterError(f"executor takes no more tasks: {_one_line(exc)}")
            future.set_exception(exc)
        # for a dead worker's end: a copy of the process pool's table of its workers (pid ->
        # Process; the pool empties its own as it shuts down) and the pool's thread
        table = getattr(executor, "_processes", None)
        future.workers = dict(table) if table else None  # type: ignore[attr-defined]
        future.manager = getattr(executor, "_executor_manager_thread", None)  # type: ignore[attr-defined]
        # a stop that lands while submit forks the workers is swallowed in the fork's
        # callbacks (os.register_at_fork): it is recorded, and raised here, in the main
        # thread (a done callback that submits more runs in the pool's own thread)
        if threading.current_thread() is threading.main_thread():
            raise_if_interrupted()
        return future
    done: Future[T] = Future()
    try:
        done.set_result(call(name, target, *args))
    except MuModelError as exc:
        done.set_exception(exc)
    return done


def result(future: Future[T], name: str) -> T:
    """What ``future`` holds, under the error policy (module docstring)."""
    from concurrent.futures import BrokenExecutor

    try:
        return future.result()
    except MuModelError as exc:
        raise _rebuilt(type(exc), _one_line(exc)) from None
    except BrokenExecutor:
        raise_if_interrupted()  # a stop that ended the workers too is the stop, not an error
        how = _how(future)
        raise InternalError(f"internal error: {name} ended without a result: {how}") from None
    except Exception as exc:  # the executor's own failure (an argument it cannot send, ...)
        raise _internal(name, exc) from None


def default_stop_signals() -> None:
    """In a worker process: the default action for the stop signals (a stop sent to the
    process group ends it at once, without the parent's handlers)."""
    for sig in SIGNALS:
        signal.signal(sig, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, SIGNALS)


_PR_SET_PDEATHSIG = 1
"""``prctl`` option of Linux: the signal a process receives when its parent ends."""


def die_with(parent: int) -> None:
    """In a worker process: end it (SIGKILL) when ``parent`` ends, however it ends.

    A parent killed by SIGKILL (the out-of-memory killer, a notebook kernel restarted) runs
    no clean-up, and a worker blocked on the pool's queue would wait for tasks for ever.
    Linux's ``prctl(PR_SET_PDEATHSIG)`` has no wrapper in the standard library, hence
    :mod:`ctypes`; elsewhere this does nothing.  A parent that ended before the call is
    seen by the worker's parent pid having changed.
    """
    if not sys.platform.startswith("linux"):  # pragma: no cover - Linux only
        return
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):  # pragma: no cover - a libc without prctl
        return
    if os.getppid() != parent:
        os._exit(128 + signal.SIGKILL)


def _worker_start(parent: int) -> None:
    """The pool's initializer: the default stop actions, and no life beyond ``parent``."""
    default_stop_signals()
    die_with(parent)


def _how(future: Any) -> str:
    """The exit code or signal of a worker that died (the one not stopped by the pool)."""
    manager = getattr(future, "manager", None)
    if manager is not None:  # a broken pool's thread stops and reaps every worker, then ends
        manager.join(timeout=10.0)  # a loaded machine may take a while
    procs = (getattr(future, "workers", None) or {}).values()
    codes = [p.exitcode for p in procs if p.exitcode not in (None, 0)]
    own = [c for c in codes if c != -signal.SIGTERM] or codes
    if not own:
        return "a worker process ended abruptly"
    code = own[0]
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = "unknown"
        return f"signal {-code} ({name})"
    return f"exit code {code}"


@contextlib.contextmanager
def process_pool(workers: int) -> Iterator[Executor | None]:
    """A pool of ``workers`` processes for the block, or None (run in process) for none or
    where forking is unsafe (no ``fork``, or another thread runs).

    The workers are forked when the first task is submitted (all of them at once, before the
    pool starts its own thread), so a block that submits nothing forks nothing.
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    if (
        workers < 1
        or "fork" not in multiprocessing.get_all_start_methods()
        or threading.active_count() > 1
    ):
        yield None
        return
    pool = ProcessPoolExecutor(
        max_workers=workers,
        mp_context=multiprocessing.get_context("fork"),
        initializer=_worker_start,
        initargs=(os.getpid(),),
    )
    try:
        yield pool
    except BaseException:  # kill the workers that still run (SIGKILL); shutdown reaps them
        for p in list((pool._processes or {}).values()):
            with contextlib.suppress(Exception):
                p.kill()
        raise
    finally:
        _started.update(pool._processes or ())  # the pool's workers, pid -> Process
        pool.shutdown(wait=True, cancel_futures=True)
