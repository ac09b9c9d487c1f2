"""The chunks of an ensemble swept by an executor's workers and folded in configuration order.

Without an executor every chunk (whole blocks, :mod:`.sweep`) is swept here, one after the
other, on one :class:`~.sweep.Workspace`.  With one (:mod:`mumodel.numeric.pool`), runs of
consecutive chunks are tasks: a task sweeps its chunks on a workspace of its own and returns
each chunk's partial statistics (unit sums and extremes, :class:`~.sweep.ChunkPart`), the
histogram counters of the whole task and, for exact quantiles, the chunk's values.  At most
:data:`WINDOW` tasks are submitted beyond the first not yet folded, so the partial results
held here stay bounded whatever the number of configurations.

The parts are folded in configuration order (``fold``, which adds the unit sums unit after
unit and reports progress), the integer counters are summed and the extremes taken, so no
result depends on the executor, its number of workers, the task size or which worker swept
which chunk.  One chunk is swept here even with an executor.

Examples
--------
>>> tasks_of(13), tasks_of(1000)
(1, 32)
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from concurrent.futures import Executor, Future
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.ensemble.histogram import Histogram
from mumodel.numeric.ensemble.spec import EnsembleSpec
from mumodel.numeric.ensemble.sweep import ChunkPart, Shift, Workspace
from mumodel.numeric.pool import result, run

__all__ = ["TASKS", "WINDOW", "sweep_chunks", "tasks_of"]

Array = NDArray[np.float64]
Counts = NDArray[np.int32]

TASKS = 32
"""Chunks are grouped into at most this many tasks (one counter array comes back per task)."""

WINDOW = 16
"""Tasks submitted beyond the first one not yet folded."""


def tasks_of(chunks: int) -> int:
    """Chunks per task: one, or as many as keep the tasks within :data:`TASKS`."""
    return max(1, -(-int(chunks) // TASKS))


@dataclass(frozen=True)
class _Job:
    """What every task needs (sent to the workers once per task)."""

    spec: EnsembleSpec
    width: int
    unit: int
    convention: str
    shift: Shift
    hist: Histogram | None
    values: bool

    def chunk(self, ws: Workspace, j: int, store: Array | None, origin: int) -> ChunkPart:
        start = j * self.width
        stop = min(start + self.width, self.spec.configs)
        return ws.sweep(start, stop, self.convention, self.shift, self.unit, store, origin)


def _task(job: _Job, first: int, last: int) -> tuple[list[ChunkPart], Counts | None, Array | None]:
    """Chunks ``first .. last - 1`` on a workspace of their own (in a worker)."""
    ws = Workspace(job.spec, job.width, job.hist)
    origin = first * job.width
    stop = min(last * job.width, job.spec.configs)
    store = np.empty((job.spec.grains, stop - origin)) if job.values else None
    parts = [job.chunk(ws, j, store, origin) for j in range(first, last)]
    return parts, ws.counts, store


def sweep_chunks(
    spec: EnsembleSpec,
    width: int,
    unit: int,
    convention: str,
    shift: Shift,
    hist: Histogram | None,
    store: Array | None,
    executor: Executor | None,
    fold: Callable[[ChunkPart], None],
) -> Counts | None:
    """Sweep every chunk of ``width`` configurations (on ``executor`` if given), calling
    ``fold(part)`` in configuration order and writing the values into ``store`` when given;
    returns the histogram counters (None without a histogram)."""
    chunks = -(-spec.configs // width)
    job = _Job(spec, width, unit, convention, shift, hist, store is not None)
    if executor is None or chunks == 1:
        ws = Workspace(spec, width, hist)
        for j in range(chunks):
            fold(job.chunk(ws, j, store, 0))
        return ws.counts
    per = tasks_of(chunks)
    bounds = [(j, min(j + per, chunks)) for j in range(0, chunks, per)]
    total = None if hist is None else hist.new_counts()
    pending: deque[tuple[int, Future[tuple[list[ChunkPart], Counts | None, Array | None]]]]
    pending = deque()
    ahead = iter(bounds)
    try:
        for first, last in ahead:
            pending.append((first, run(executor, "ensemble worker", _task, job, first, last)))
            if len(pending) > WINDOW:
                break
        while pending:
            first, future = pending.popleft()
            parts, counts, values = result(future, "ensemble worker")
            if store is not None and values is not None:
                store[:, first * width : first * width + values.shape[1]] = values
            if total is not None and counts is not None:
                total += counts  # integers: the order of the sum does not matter
            for part in parts:
                fold(part)
            for nxt in ahead:
                pending.append((nxt[0], run(executor, "ensemble worker", _task, job, *nxt)))
                break
    finally:
        for _, future in pending:
            future.cancel()
    return total
