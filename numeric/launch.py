"""The ``mumodel`` console script: a stop that arrives while the command starts up ends it
quietly.

Importing the command line takes a few tenths of a second (NumPy, the subcommands).  Python's
own SIGINT handler would turn a Ctrl-C in that time into a ``KeyboardInterrupt`` traceback;
:func:`main` first installs a handler that leaves at once with ``mumodel: interrupted by
SIGINT`` and status ``128 + n`` (nothing has been written yet), then imports the command line,
whose own policy (:mod:`mumodel.numeric.interrupt`) takes over when the work starts.

The import of :mod:`mumodel.numeric.cli` is deferred on purpose: it is the start-up this
module guards.  ``import mumodel.numeric`` itself imports nothing heavy (its names are loaded
on first use).
"""

from __future__ import annotations

import os
import signal
from types import FrameType

from mumodel.numeric.interrupt import SIGNALS, Interrupted

__all__ = ["main"]


def _stopped(signum: int, frame: FrameType | None) -> None:
    os.write(2, f"mumodel: interrupted by {Interrupted(signum).name}\n".encode())
    os._exit(Interrupted(signum).status)


def main() -> int:
    """Run the command line with the arguments of the process (the console script)."""
    for sig in SIGNALS:
        signal.signal(sig, _stopped)
    from mumodel.numeric.cli import main as run_command_line

    return run_command_line()
