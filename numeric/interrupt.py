"""One signal policy for every command: SIGINT, SIGTERM and SIGHUP stop the work cleanly.

Inside :func:`stop_on_signals` the first of these signals raises :class:`Interrupted` (a
``BaseException``, like ``KeyboardInterrupt``), so every ``finally`` clause runs: staging
folders are removed (:mod:`mumodel.numeric.io`) and child processes (pdflatex, through
:func:`subprocess.run`) are killed.  Signals that arrive
while that clean-up runs are recorded, not raised, so the clean-up finishes.  The command line
then exits with status ``128 + signal``.

The few renames that move finished output into place run inside :func:`deferred`: a signal
then waits until they are done, so output is either still staged or completely in place.

A signal that lands inside a finaliser or a weakref callback (where Python can only print
"Exception ignored") is not printed and not lost: it is recorded, and
:func:`raise_if_interrupted`, which the writers call before they move output into place,
raises it again, so an interrupted run never publishes output and never exits 0.

Examples
--------
>>> import os, signal
>>> try:
...     with stop_on_signals():
...         os.kill(os.getpid(), signal.SIGHUP)
... except Interrupted as exc:
...     exc.status
129
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
from collections.abc import Iterator
from typing import Any

__all__ = [
    "SIGNALS",
    "Interrupted",
    "deferred",
    "raise_if_interrupted",
    "received",
    "settle",
    "stop_on_signals",
]

SIGNALS = tuple(
    s for s in (getattr(signal, n, None) for n in ("SIGINT", "SIGTERM", "SIGHUP")) if s is not None
)
"""The signals that stop a command."""

_received: list[int] = []


class Interrupted(BaseException):
    """The run was stopped by ``signum``; :attr:`status` is the exit status ``128 + signum``."""

    def __init__(self, signum: int, written: str = "") -> None:
        super().__init__(signum)
        self.signum = int(signum)
        self.written = written
        """What was written in full while the stop waited (:func:`deferred`), or ``""``."""

    @property
    def status(self) -> int:
        """``128 + signum``, the shell's convention."""
        return 128 + self.signum

    @property
    def name(self) -> str:
        """The signal's name, e.g. ``SIGTERM``."""
        try:
            return signal.Signals(self.signum).name
        except ValueError:
            return f"signal {self.signum}"


def received() -> int | None:
    """The first stopping signal received inside the current :func:`stop_on_signals`."""
    return _received[0] if _received else None


def raise_if_interrupted() -> None:
    """Raise :class:`Interrupted` if a stopping signal arrived (even one Python swallowed)."""
    if _received:
        raise Interrupted(_received[0])


def _handler(signum: int, frame: object) -> None:
    if _settled:  # the outcome is fixed: a stop now changes nothing
        return
    first = not _received
    _received.append(signum)
    if first and not _deferring:
        raise Interrupted(signum)


_deferring: list[int] = []
_settled: list[int] = []


def settle() -> None:
    """The outcome of the block is fixed (its status is known): from now until the block of
    :func:`stop_on_signals` ends, a stopping signal is ignored instead of raised.

    Without it a stop arriving while the status is being returned would escape every
    handler of the caller and end the process with a traceback.
    """
    _settled.append(1)


@contextlib.contextmanager
def deferred(written: str = "") -> Iterator[None]:
    """Hold stopping signals back while the block runs (moving finished output into place).

    A few renames must happen all or none; a signal that arrives meanwhile is recorded and
    raised as :class:`Interrupted` when the block ends, so the output is either still staged
    or completely in place, never half moved.  ``written`` names that output: a stop that
    waited for the block says it was written in full (:attr:`Interrupted.written`).
    """
    before = bool(_received)
    _deferring.append(1)
    try:
        yield
    finally:
        _deferring.pop()
    if not _deferring and _received:
        raise Interrupted(_received[0], "" if before else written)


@contextlib.contextmanager
def stop_on_signals(final: bool = False) -> Iterator[None]:
    """Install the policy of the module docstring for the duration of the block.

    Only the main thread can set signal handlers; elsewhere this does nothing.  With
    ``final`` (the process ends after the block) the stopping signals are ignored when the
    block ends, instead of getting their earlier handlers back, so no stop can land
    between the block and the exit.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if signal.getsignal(SIGNALS[0]) is _handler:  # nested: the outer block's policy holds
        yield
        return
    _received.clear()
    _settled.clear()
    previous = {s: signal.signal(s, _handler) for s in SIGNALS}
    unraisable = sys.unraisablehook

    def quiet_hook(info: Any) -> None:
        # the stop is recorded in _received and honoured at the next check: no
        # "Exception ignored ... Traceback" noise for it, nor for a library's finaliser that
        # fails on an object the stop left half-built (pyparsing's Forward.__del__ when a
        # stop lands while matplotlib imports it)
        if not isinstance(info.exc_value, Interrupted) and not _received:
            unraisable(info)

    sys.unraisablehook = quiet_hook
    try:
        yield
    finally:
        sys.unraisablehook = unraisable
        for s, old in previous.items():
            signal.signal(s, signal.SIG_IGN if final else old)
        _received.clear()  # outside the block a signal means the default again
        _settled.clear()
