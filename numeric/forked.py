"""Work in a forked process beside this one: its result, or its error, comes back through a pipe.

Two cores pay only when two processes work: NumPy's reductions and SymPy hold the GIL, so a
thread cannot run them beside the main one.  :func:`forked` starts ``target(*args)`` in a
child made by ``fork`` (it inherits the imported modules and every cache, so it starts at
once) and yields a :class:`Child`; :meth:`Child.result` waits for the value.

* The child takes the default action of SIGINT, SIGTERM and SIGHUP, so a stop that reaches
  the process group ends it; leaving the ``with`` block kills it if it still runs, so no
  child outlives its parent's work, whatever ends that work.
* The child leaves with ``os._exit``: it never runs this process's ``atexit`` handlers or
  flushes its buffers, and writes nothing but through the pipe.
* A :class:`~mumodel.numeric.errors.MuModelError` raised in the child is raised again in
  the parent with its class and message; any other exception becomes an
  :class:`~mumodel.numeric.errors.InternalError` with a one-line message; a child that ends
  without a result (killed) gives a one-line error naming its exit status.

:func:`can_fork` says whether forking is safe here (a platform with ``fork``, and no other
thread running: a fork copies only the calling thread, and locks held by the others would
stay locked in the child); callers run the work in-process otherwise, with the same result.

Examples
--------
>>> if can_fork():
...     with forked(sum, [1, 2, 3], name="sum") as child:
...         child.result()
... else:
...     6
6
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import threading
from collections.abc import Callable, Iterator
from typing import Any, Generic, TypeVar

from mumodel.numeric.errors import InternalError, MuModelError

__all__ = ["Child", "can_fork", "forked", "usable_cores"]

T = TypeVar("T")

_SIGNALS = tuple(
    s for s in (getattr(signal, n, None) for n in ("SIGINT", "SIGTERM", "SIGHUP")) if s is not None
)


def usable_cores() -> int:
    """The cores this process may run on (its CPU affinity), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - platforms without affinity
        return max(1, os.cpu_count() or 1)


def can_fork() -> bool:
    """Whether :func:`forked` may run here: ``fork`` exists and only this thread runs."""
    return hasattr(os, "fork") and threading.active_count() == 1


class Child(Generic[T]):
    """A running child; :meth:`result` waits for its value (once)."""

    def __init__(self, proc: Any, conn: Any, name: str) -> None:
        self._proc, self._conn, self._name = proc, conn, name

    def result(self) -> T:
        """The child's return value; raises the child's error (one line)."""
        try:
            kind, payload = self._conn.recv()
        except EOFError:
            self._proc.join()
            raise MuModelError(
                f"{self._name}: the worker process ended without a result "
                f"(exit status {self._proc.exitcode})"
            ) from None
        self._proc.join()
        if kind == "error":
            raise payload
        if kind == "internal":
            raise InternalError(str(payload))
        value: T = payload
        return value


@contextlib.contextmanager
def forked(target: Callable[..., T], *args: Any, name: str) -> Iterator[Child[T]]:
    """Run ``target(*args)`` in a forked child while the ``with`` block runs.

    Parameters
    ----------
    target : callable
        Called in the child; its return value must pickle.
    *args
        Its arguments (the child inherits them: they are not pickled).
    name : str
        What the work is, for error messages.

    Raises
    ------
    RuntimeError
        If :func:`can_fork` is false (callers check it first).
    """
    if not can_fork():
        raise RuntimeError("forked() needs fork and a single running thread (see can_fork)")
    ctx = multiprocessing.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(send, target, args, name), daemon=True)
    proc.start()
    send.close()
    try:
        yield Child(proc, recv, name)
    finally:
        if proc.is_alive():
            proc.kill()
        proc.join()
        recv.close()


def _child(conn: Any, target: Callable[..., Any], args: tuple[Any, ...], name: str) -> None:
    for sig in _SIGNALS:
        signal.signal(sig, signal.SIG_DFL)
    try:
        value = target(*args)
        conn.send(("ok", value))
    except BaseException as exc:  # reported to the parent, which owns the error policy
        message = f"{name}: {' '.join(str(exc).split()) or type(exc).__name__}"
        try:
            if isinstance(exc, MuModelError):
                conn.send(("error", type(exc)(message)))
            else:
                conn.send(("internal", message))
        except Exception:  # an error that does not pickle: its message still goes back
            conn.send(("internal", message))
    finally:
        conn.close()
        os._exit(0)
