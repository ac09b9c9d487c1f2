"""The chunks of an ensemble swept by worker processes and folded in configuration order.

With ``W`` workers the process forks ``W - 1`` children (:mod:`mumodel.numeric.forked`)
and sweeps chunks itself too.  Chunks (whole blocks, :mod:`.sweep`) are handed out through
one pipe of chunk numbers that every worker reads: whoever is free takes the next one, so
the cores share the work whatever else runs on the machine.  The parent writes at most
``3 W`` numbers beyond the first chunk not yet folded, so the partial results it holds stay
bounded whatever the number of configurations.  A child sends each chunk's partial
statistics (unit sums and extremes, :class:`~.sweep.ChunkPart`) back as it finishes it.
What is large stays in memory mapped (shared) before the fork, which the children write in
place: each child's histogram counters, and for exact quantiles every value
(:func:`value_store`).

The parent folds the parts in configuration order (``fold``, which adds the unit sums unit
after unit and reports progress), sums the integer counters and takes the extremes, so no
result depends on the number of workers or on which worker swept which chunk.  One chunk,
one worker, or a process where forking is unsafe (another thread runs,
:func:`~mumodel.numeric.forked.can_fork`) sweeps in process, without a fork.

Examples
--------
>>> plan_workers(2, 1), plan_workers(1, 10)
(1, 1)
>>> value_store(2, 3, shared=True).shape
(2, 3)
"""

from __future__ import annotations

import contextlib
import mmap
import os
import select
import struct
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.ensemble.histogram import Histogram
from mumodel.numeric.ensemble.spec import EnsembleSpec
from mumodel.numeric.ensemble.sweep import ChunkPart, Shift, Workspace
from mumodel.numeric.errors import InternalError
from mumodel.numeric.forked import Child, can_fork, forked, ready, report, usable_cores

__all__ = ["MAX_WORKERS", "default_workers", "plan_workers", "sweep_chunks", "value_store"]

Array = NDArray[np.float64]
Counts = NDArray[np.int32]

MAX_WORKERS = 8
"""Most worker processes (each holds its own scratch arrays and counters)."""

_TOKEN = struct.Struct("<q")
"""A chunk number in the pipe (8 bytes: reads and writes of whole numbers are atomic)."""

_PER_WRITE = 512
"""Chunk numbers written at once (4096 bytes, ``PIPE_BUF``: one atomic write)."""


def default_workers() -> int:
    """The cores this process may use, at most :data:`MAX_WORKERS`."""
    return min(MAX_WORKERS, usable_cores())


def plan_workers(workers: int, chunks: int) -> int:
    """The workers that will run: at most one per chunk, and 1 (in process) where forking is
    unsafe."""
    w = max(1, min(int(workers), int(chunks)))
    return w if w > 1 and can_fork() else 1


def value_store(grains: int, configs: int, shared: bool) -> Array:
    """``(grains, configs)`` doubles for the values, in memory the children share when
    ``shared`` (an anonymous shared mapping: their writes are seen by the parent)."""
    if not shared:
        return np.empty((grains, configs))
    buf = mmap.mmap(-1, grains * configs * 8)
    return np.frombuffer(buf, dtype=np.float64).reshape(grains, configs)


def sweep_chunks(
    spec: EnsembleSpec,
    width: int,
    unit: int,
    convention: str,
    shift: Shift,
    hist: Histogram | None,
    store: Array | None,
    workers: int,
    fold: Callable[[ChunkPart], None],
) -> Counts | None:
    """Sweep every chunk of ``width`` configurations with ``workers`` workers (from
    :func:`plan_workers`), calling ``fold(part)`` in configuration order; returns the
    histogram counters summed over the workers (None without a histogram).

    ``store``, when given, must come from :func:`value_store` with ``shared`` set if
    ``workers > 1``.
    """
    k_total = spec.configs
    chunks = -(-k_total // width)

    def sweep(ws: Workspace, j: int) -> ChunkPart:
        start = j * width
        return ws.sweep(start, min(start + width, k_total), convention, shift, unit, store)

    if workers <= 1:
        ws = Workspace(spec, width, hist)
        for j in range(chunks):
            fold(sweep(ws, j))
        return ws.counts
    return _Pool(spec, width, hist, sweep, chunks, workers, fold).run()


def _take(fd: int, wait: bool) -> int | None:
    """The next chunk number from the pipe; -1 when there is none now (``wait`` False), None
    when the numbers have run out (the pipe is closed and empty)."""
    while True:
        try:
            raw = os.read(fd, _TOKEN.size)
        except BlockingIOError:
            if not wait:
                return -1
            select.select([fd], [], [])
            continue
        if not raw:
            return None
        if len(raw) != _TOKEN.size:  # pragma: no cover - whole numbers are read atomically
            raise InternalError("internal error: a chunk number was read in part")
        return int(_TOKEN.unpack(raw)[0])


class _Pool:
    """The parent's side: children, the pipe of chunk numbers, parts waiting to be folded."""

    def __init__(
        self,
        spec: EnsembleSpec,
        width: int,
        hist: Histogram | None,
        sweep: Callable[[Workspace, int], ChunkPart],
        chunks: int,
        workers: int,
        fold: Callable[[ChunkPart], None],
    ) -> None:
        self.spec, self.width, self.hist, self.sweep = spec, width, hist, sweep
        self.chunks, self.workers, self.fold = chunks, workers, fold
        self.window = 3 * workers
        self.issued = 0  # chunk numbers written to the pipe
        self.folded = 0  # chunks folded, in order
        self.waiting: dict[int, ChunkPart] = {}
        self.shared: NDArray[np.int32] | None = None
        if hist is not None:  # zeroed counters of every child, mapped before the fork
            size = (workers - 1) * hist.grains * hist.bins
            buf = mmap.mmap(-1, size * 4)
            self.shared = np.frombuffer(buf, dtype=np.int32).reshape(workers - 1, -1)
        self.read_fd = -1
        self.write_fd = -1

    def _counters(self, child: int) -> Counts | None:
        """Child ``child``'s (1, 2, ...) histogram counters, in the shared block."""
        return None if self.shared is None else self.shared[child - 1]

    def _serve(self, child: int) -> None:
        """A child: take chunk numbers until they run out, report each chunk's part; its
        histogram counters are in shared memory, so nothing else goes back."""
        ws = Workspace(self.spec, self.width, self.hist, self._counters(child))
        while (j := _take(self.read_fd, wait=True)) is not None:
            report((j, self.sweep(ws, j)))

    def _top_up(self) -> None:
        limit = min(self.chunks, self.folded + self.window)
        while self.issued < limit:
            stop = min(limit, self.issued + _PER_WRITE)
            data = b"".join(_TOKEN.pack(j) for j in range(self.issued, stop))
            os.write(self.write_fd, data)  # <= PIPE_BUF bytes: whole, never blocks here
            self.issued = stop
        if self.issued == self.chunks and self.write_fd >= 0:
            os.close(self.write_fd)  # the numbers have run out: the readers see the end
            self.write_fd = -1

    def _absorb(self, j: int, part: ChunkPart) -> None:
        self.waiting[j] = part
        while self.folded in self.waiting:
            self.fold(self.waiting.pop(self.folded))
            self.folded += 1

    def _receive(self, child: Child[None], live: list[Child[None]]) -> None:
        kind, value = child.receive()
        if kind == "report":
            self._absorb(*value)
        else:
            live.remove(child)

    def run(self) -> Counts | None:
        self.read_fd, self.write_fd = os.pipe()
        os.set_blocking(self.read_fd, False)
        try:
            with contextlib.ExitStack() as stack:
                live: list[Child[None]] = [
                    stack.enter_context(
                        forked(
                            self._serve,
                            i,
                            name=f"ensemble worker {i}",
                            close_in_child=(self.write_fd,),
                        )
                    )
                    for i in range(1, self.workers)
                ]
                self._top_up()
                ws = Workspace(self.spec, self.width, self.hist)
                while self.folded < self.chunks:
                    for child in ready(live, 0):
                        self._receive(child, live)
                    self._top_up()
                    j = _take(self.read_fd, wait=False)
                    if j is not None and j >= 0:
                        self._absorb(j, self.sweep(ws, j))
                        continue
                    if not live:
                        raise InternalError("internal error: ensemble chunks left unswept")
                    for child in ready(live):
                        self._receive(child, live)
                while live:  # every chunk is folded: wait for the children's ends (their
                    self._receive(live[0], live)  # counters are complete only then)
        finally:
            for fd in (self.read_fd, self.write_fd):
                if fd >= 0:
                    os.close(fd)
            self.read_fd = self.write_fd = -1
        if ws.counts is None or self.shared is None:
            return None
        total = ws.counts
        for counts in self.shared:  # integers: the order of the sum does not matter
            total += counts
        return total
