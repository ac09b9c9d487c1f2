"""A function run in a forked child process: its result or its error back through a pipe.

:func:`forked` forks this process (``os.fork``), runs ``target(*args)`` in the child and
sends what it returns back to the parent through a pipe; while it runs, the child may send
intermediate objects with :func:`report` (partial results, say).  The parent reads them with
:meth:`Child.receive` and the final value with :meth:`Child.result`; :func:`ready` tells
which of several children have something to read.  Objects travel pickled (the child is a
copy of this process, so it is trusted); the target itself is never pickled, so it may be
any callable, a closure included.  Shared memory mapped before the fork (an anonymous
``mmap``) is the way to hand large arrays back without copying them.

The error policy stays with the parent:

* a :class:`~mumodel.numeric.errors.MuModelError` raised in the child is raised in the
  parent with the same class and the same one-line message;
* any other exception in the child becomes an
  :class:`~mumodel.numeric.errors.InternalError` naming the child, the exception's type and
  its message, on one line;
* a child that ends without a result (killed, or crashed) gives an ``InternalError`` naming
  its exit code or its signal -- unless this process was itself stopped by a signal
  (:mod:`.interrupt`), which is then raised instead.

The child's life:

* SIGINT, SIGTERM and SIGHUP (:data:`.interrupt.SIGNALS`) are blocked across the fork, so
  the parent's handlers never run in the child; the child sets them to their default actions
  (a stop that reaches the process group ends it at once) before it unblocks them;
* it closes the parent's ends of the pipes of every other live child and the descriptors it
  is given (``close_in_child``), so an end of file still means what it should;
* it leaves with ``os._exit``: the parent's ``atexit`` handlers and finalisers never run in
  it and the parent's buffered output is never flushed twice.

Leaving the ``with`` block of :func:`forked` kills the child if it still runs (SIGKILL) and
reaps it, whatever the reason (an error, a stop), so no child outlives its parent's block.
Fork only where :func:`can_fork` (POSIX, and no other Python thread running: forking a
threaded process may deadlock the child, and Python 3.12 warns about it).

Examples
--------
>>> def square(x):
...     return x * x
>>> with forked(square, 7, name="square") as child:
...     child.result()
49
>>> def count(n):
...     for i in range(n):
...         report(i)
...     return "done"
>>> with forked(count, 2) as child:
...     [child.receive(), child.receive(), child.receive()]
[('report', 0), ('report', 1), ('result', 'done')]
>>> from mumodel.numeric.errors import ParameterError
>>> def refuse():
...     raise ParameterError("grains must be an integer >= 1 (got 0)")
>>> try:
...     with forked(refuse) as child:
...         child.result()
... except ParameterError as exc:
...     print(type(exc).__name__, exc)
ParameterError grains must be an integer >= 1 (got 0)
"""

from __future__ import annotations

import contextlib
import os
import pickle
import select
import signal
import struct
import threading
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any, Generic, Literal, NoReturn, TypeVar

from mumodel.numeric.errors import InternalError, MuModelError
from mumodel.numeric.interrupt import SIGNALS, raise_if_interrupted

__all__ = [
    "Child",
    "can_fork",
    "children_started",
    "forked",
    "ready",
    "report",
    "run_here",
    "usable_cores",
]

T = TypeVar("T")

_HEADER = struct.Struct("<Q")
"""Every frame is its length (8 bytes) and a pickle of ``(kind, payload...)``."""

_open: dict[int, Child[Any]] = {}
"""Parent-side read ends of the live children (closed in every new child)."""

_channel: list[int] = []
"""In a child: the write end of its pipe to the parent (empty in the parent)."""

_started: list[int] = []
"""Pids of the children this process forked (for :func:`children_started`)."""


def run_here(target: Callable[..., T], *args: Any, name: str = "child process") -> T:
    """``target(*args)`` in this process, with the error policy of a forked child.

    For the callers' in-process fallback (where :func:`can_fork` is false): a
    :class:`~mumodel.numeric.errors.MuModelError` keeps its class with its message on one
    line, and any other exception becomes the same
    :class:`~mumodel.numeric.errors.InternalError` a child's would.

    Examples
    --------
    >>> run_here(sum, [1, 2, 3], name="sum")
    6
    >>> try:
    ...     run_here(int, "x", name="parse")
    ... except InternalError as exc:
    ...     print(exc)
    internal error: parse: ValueError: invalid literal for int() with base 10: 'x'
    """
    try:
        return target(*args)
    except MuModelError as exc:
        raise _rebuilt(type(exc), _one_line(exc)) from exc
    except Exception as exc:
        text = _one_line(exc)
        kind = type(exc).__name__ + (f": {text}" if text else "")
        raise InternalError(f"internal error: {name}: {kind}") from exc


def _rebuilt(cls: type[MuModelError], text: str) -> MuModelError:
    """An error of class ``cls`` with the message ``text`` (the base class if ``cls`` cannot
    be built from a message alone)."""
    try:
        return cls(text)
    except Exception:
        return MuModelError(text)


def usable_cores() -> int:
    """The cores this process may run on (its CPU affinity), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - platforms without affinity
        return max(1, os.cpu_count() or 1)


def can_fork() -> bool:
    """Whether :func:`forked` may be used: ``os.fork`` exists and no other thread runs."""
    return hasattr(os, "fork") and threading.active_count() == 1


def children_started() -> int:
    """How many children this process has forked so far (the benchmarks count their memory)."""
    return len(_started)


def report(obj: object) -> None:
    """In a child of :func:`forked`: send ``obj`` to the parent now (:meth:`Child.receive`).

    Blocks while the pipe is full (until the parent reads).
    """
    if not _channel:
        raise RuntimeError("report() is for the target of forked(), in the child")
    _write_all(_channel[0], _frame(("report", obj)))


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


def _frame(obj: object) -> bytes:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    return _HEADER.pack(len(data)) + data


PIPE_BYTES = 1 << 20
"""The capacity asked for the pipes (Linux: ``F_SETPIPE_SZ``, 1 MiB, the default cap for
unprivileged processes): fewer switches between child and parent for large results."""


def _widen(fd: int) -> None:
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX: no fork either
        return
    setsize = getattr(fcntl, "F_SETPIPE_SZ", None)  # Linux only
    if setsize is not None:
        with contextlib.suppress(OSError):  # a lower system cap keeps the default size
            fcntl.fcntl(fd, setsize, PIPE_BYTES)


def _error_frame(cls: type[MuModelError], text: str) -> bytes:
    try:
        return _frame(("error", cls, text))
    except Exception:  # a class pickle cannot name (a local one): the base class
        return _frame(("error", MuModelError, text))


def _internal_frame(exc: BaseException) -> bytes:
    text = _one_line(exc)
    return _frame(("internal", type(exc).__name__ + (f": {text}" if text else "")))


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view) :]


def _read_exact(fd: int, size: int) -> bytearray | None:
    """``size`` bytes, or None at an end of file (a frame cut short counts as one).

    Read into one buffer: a pipe gives at most its capacity per read.
    """
    buf = bytearray(size)
    view = memoryview(buf)
    done = 0
    while done < size:
        got = os.readv(fd, [view[done:]])
        if not got:
            return None
        done += got
    return buf


class Child(Generic[T]):
    """The parent's handle on a child of :func:`forked` (``pid``, ``name``)."""

    def __init__(self, pid: int, fd: int, name: str) -> None:
        self.pid = pid
        self.name = name
        self._fd = fd
        self._status: int | None = None  # the exit code once reaped (-n: signal n)
        self._done = False

    def fileno(self) -> int:
        """The read end of the child's pipe (for ``select``)."""
        return self._fd

    @property
    def exitcode(self) -> int | None:
        """The exit code once the child is reaped, ``-n`` if signal ``n`` ended it."""
        return self._status

    def receive(self) -> tuple[Literal["report", "result"], Any]:
        """The child's next message: ``("report", obj)`` for each :func:`report`, then
        ``("result", value)`` with what the target returned.

        Blocks until it comes.  Raises the child's error (module docstring), or an
        ``InternalError`` if it ended without a result or after it.
        """
        if self._done:
            raise InternalError(f"internal error: {self.name} has already sent its result")
        head = _read_exact(self._fd, _HEADER.size)
        body = None if head is None else _read_exact(self._fd, _HEADER.unpack(head)[0])
        if body is None:
            self._died()
        msg = pickle.loads(body)
        kind = msg[0]
        if kind == "report":
            return "report", msg[1]
        self._done = True
        self._reap()
        if kind == "result":
            return "result", msg[1]
        if kind == "error":
            cls, text = msg[1], msg[2]
            if isinstance(cls, type) and issubclass(cls, MuModelError):
                raise _rebuilt(cls, text)
            raise MuModelError(text)
        raise InternalError(f"internal error: {self.name}: {msg[1]}")

    def result(self) -> T:
        """What the target returned (reports not yet received are skipped)."""
        while True:
            kind, value = self.receive()
            if kind == "result":
                return value  # type: ignore[no-any-return]

    def _died(self) -> NoReturn:
        self._done = True
        status = self._reap()
        raise_if_interrupted()  # a stop that ended the child too is the stop, not an error
        if status is None:
            how = "an unknown status"
        elif status < 0:
            try:
                name = signal.Signals(-status).name
            except ValueError:
                name = "unknown"
            how = f"signal {-status} ({name})"
        else:
            how = f"exit code {status}"
        raise InternalError(
            f"internal error: {self.name} (pid {self.pid}) ended without a result: {how}"
        )

    def _reap(self) -> int | None:
        """Wait for the child to end (even through a stop, raised once it is reaped)."""
        if self._status is not None:
            return self._status
        pending: BaseException | None = None
        while True:
            try:
                _, raw = os.waitpid(self.pid, 0)
            except ChildProcessError:  # reaped elsewhere
                break
            except BaseException as exc:  # a stop while waiting: reap first, then raise
                pending = pending or exc
                continue
            self._status = os.waitstatus_to_exitcode(raw)
            break
        if pending is not None:
            raise pending
        return self._status

    def close(self) -> None:
        """Kill the child if it still runs, reap it and close the pipe (idempotent)."""
        try:
            if self._status is None:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(self.pid, signal.SIGKILL)
                self._reap()
        finally:
            if _open.pop(self._fd, None) is not None:
                os.close(self._fd)


def ready(children: Iterable[Child[Any]], timeout: float | None = None) -> list[Child[Any]]:
    """The children with something to read (a message or their end), waiting at most
    ``timeout`` seconds (None: until one has)."""
    poll = select.poll()
    by_fd = {}
    for c in children:
        poll.register(c.fileno(), select.POLLIN | select.POLLHUP | select.POLLERR)
        by_fd[c.fileno()] = c
    if not by_fd:
        return []
    events = poll.poll(None if timeout is None else max(0, int(timeout * 1000)))
    return [by_fd[fd] for fd, _ in events]


def _run_child(
    fd: int, target: Callable[..., Any], args: Sequence[Any], close: Sequence[int], mask: Any
) -> NoReturn:
    code = 1
    try:
        for sig in SIGNALS:
            signal.signal(sig, signal.SIG_DFL)
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        # the parent's pipes to its other children, the given descriptors, and (in a child
        # of a child) the parent's own channel to its parent: none may stay open here
        for other in [*_open, *close, *_channel]:
            with contextlib.suppress(OSError):
                os.close(other)
        _open.clear()
        _started.clear()
        _channel[:] = [fd]
        try:
            value = target(*args)
        except MuModelError as exc:
            frame = _error_frame(type(exc), _one_line(exc))
        except BaseException as exc:  # reported to the parent, which owns the error policy
            frame = _internal_frame(exc)
        else:
            try:
                frame = _frame(("result", value))
            except Exception as exc:  # a result that cannot be pickled
                frame = _internal_frame(exc)
        _write_all(fd, frame)
        code = 0
    except BaseException:
        pass
    finally:
        os._exit(code)


@contextlib.contextmanager
def forked(
    target: Callable[..., T],
    *args: Any,
    name: str = "child process",
    close_in_child: Sequence[int] = (),
) -> Iterator[Child[T]]:
    """Run ``target(*args)`` in a forked child; yield its :class:`Child` handle.

    ``name`` names the child in error messages; ``close_in_child`` are descriptors the child
    closes before it calls the target (e.g. the parent's write end of a pipe the child
    reads, so that it sees an end of file).  Leaving the block kills the child if it still
    runs and reaps it.
    """
    if not can_fork():
        raise RuntimeError("forked() needs os.fork and no other thread running")
    held: list[Child[T]] = []
    try:
        mask = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)  # before the pipe exists
        try:
            rfd, wfd = os.pipe()
            try:
                _widen(wfd)
                pid = os.fork()
            except BaseException:
                os.close(rfd)
                os.close(wfd)
                raise
            if pid == 0:
                os.close(rfd)
                _run_child(wfd, target, args, close_in_child, mask)
            os.close(wfd)
            child: Child[T] = Child(pid, rfd, name)
            held.append(child)
            _open[rfd] = child
            _started.append(pid)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, mask)  # a pending stop raises here
        yield child
    finally:
        for c in held:
            c.close()
