"""The chunks of an ensemble swept here and by an executor's workers, folded in configuration
order.

Without an executor every chunk (whole blocks, :mod:`.sweep`) is swept here, one after the
other, on one :class:`~.sweep.Workspace`.  With one (:mod:`mumodel.numeric.pool`), runs of
consecutive chunks are tasks: a task sweeps its chunks on a workspace of its own and returns
each chunk's partial statistics (unit sums and extremes, :class:`~.sweep.ChunkPart`), the
histogram counters of the whole task (as :class:`Spans`) and, for exact quantiles, the task's
values.  The
executor is given the tasks from the first on, one more whenever all of its tasks have
started (so it holds about one waiting task beyond its busy workers) and at most
:data:`WINDOW` beyond the first not yet folded, so the partial results held here stay
bounded.  While the first is not done, this process sweeps the last task nobody has taken, on
its own workspace, whose counters are the total and whose values go straight into the store:
this process works too, and what it sweeps is never sent anywhere.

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

from collections.abc import Callable
from concurrent.futures import Executor, Future
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.ensemble.histogram import Histogram
from mumodel.numeric.ensemble.spec import EnsembleSpec
from mumodel.numeric.ensemble.sweep import ChunkPart, Shift, Workspace
from mumodel.numeric.pool import result, run

__all__ = ["TASKS", "WINDOW", "Spans", "sweep_chunks", "tasks_of"]

Array = NDArray[np.float64]
Counts = NDArray[np.int32]


@dataclass(frozen=True)
class Spans:
    """Histogram counters in little room: per depth, the bins from the first to the last that
    count anything (``first``, ``stop``), their counts one depth after the other
    (``values``, 16 bits when they fit).  A chunk's values fill a few of the bins of each
    depth (about a tenth for the paper's Fig. 2 ensemble), so a task's counters are sent back
    as these rather than as the whole array.

    Examples
    --------
    >>> counts = np.array([0, 2, 0, 1, 0, 0, 0, 5], dtype=np.int32)  # two depths of 4 bins
    >>> sp = Spans.of(counts, 4)
    >>> sp.first.tolist(), sp.stop.tolist(), sp.values.tolist()
    ([1, 3], [4, 4], [2, 0, 1, 5])
    >>> total = np.ones(8, dtype=np.int32)
    >>> sp.add_to(total, 4)
    >>> total.tolist()
    [1, 3, 1, 2, 1, 1, 1, 6]
    """

    first: NDArray[np.int64]
    stop: NDArray[np.int64]
    values: NDArray[np.integer[Any]]

    @classmethod
    def of(cls, counts: Counts, bins: int) -> Spans:
        """The spans of ``counts`` (flat, depth-major, ``bins`` per depth)."""
        rows = counts.reshape(-1, bins)
        hit = rows != 0
        first = np.where(hit.any(axis=1), hit.argmax(axis=1), 0)
        stop = np.maximum(first, bins - hit[:, ::-1].argmax(axis=1))
        wide = int(rows.max(initial=0)) > np.iinfo(np.uint16).max
        values = np.concatenate(
            [
                rows[i, a:b]
                for i, (a, b) in enumerate(zip(first.tolist(), stop.tolist(), strict=True))
            ]
        )
        return cls(first, stop, values if wide else values.astype(np.uint16))

    def add_to(self, counts: Counts, bins: int) -> None:
        """Add these counters to ``counts`` (integers: exact in any order)."""
        rows = counts.reshape(-1, bins)
        k = 0
        for i, (a, b) in enumerate(zip(self.first.tolist(), self.stop.tolist(), strict=True)):
            rows[i, a:b] += self.values[k : k + b - a]
            k += b - a


_Result = tuple[list[ChunkPart], Spans | None, Array | None]
"""What a task returns: its chunks' parts, its counters, its values."""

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


def _task(job: _Job, first: int, last: int) -> _Result:
    """Chunks ``first .. last - 1`` on a workspace of their own (in a worker)."""
    ws = Workspace(job.spec, job.width, job.hist)
    origin = first * job.width
    stop = min(last * job.width, job.spec.configs)
    store = np.empty((job.spec.grains, stop - origin)) if job.values else None
    parts = [job.chunk(ws, j, store, origin) for j in range(first, last)]
    spans = None if ws.counts is None or job.hist is None else Spans.of(ws.counts, job.hist.bins)
    return parts, spans, store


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
    """Sweep every chunk of ``width`` configurations (here, and on ``executor`` if given),
    calling ``fold(part)`` in configuration order and writing the values into ``store`` when
    given; returns the histogram counters (None without a histogram)."""
    chunks = -(-spec.configs // width)
    job = _Job(spec, width, unit, convention, shift, hist, store is not None)
    ws = Workspace(spec, width, hist)  # this process's: its counters are the total
    if executor is None or chunks == 1:
        for j in range(chunks):
            fold(job.chunk(ws, j, store, 0))
        return ws.counts

    per = tasks_of(chunks)
    tasks = [(j, min(j + per, chunks)) for j in range(0, chunks, per)]
    lo, hi = 0, len(tasks)  # tasks[lo:hi] are not taken yet: the executor's from lo on,
    got: dict[int, Future[_Result]] = {}  # this process's from hi - 1 down
    remote: set[int] = set()
    folded = 0
    while folded < len(tasks):
        # one more task for the executor whenever all of its own have started (a worker is
        # free, or its queue is short), within the window
        while (
            lo < hi
            and lo - folded < WINDOW
            and all(got[k].running() or got[k].done() for k in remote)
        ):
            got[lo] = run(executor, "ensemble worker", _task, job, *tasks[lo])
            remote.add(lo)
            lo += 1
        if lo < hi and not got[folded].done():  # sweep the last task here meanwhile
            hi -= 1
            parts = [job.chunk(ws, j, store, 0) for j in range(*tasks[hi])]
            got[hi] = Future()
            got[hi].set_result((parts, None, None))
            continue
        remote.discard(folded)
        parts, counts, values = result(got.pop(folded), "ensemble worker")
        first = tasks[folded][0] * width
        if store is not None and values is not None:
            store[:, first : first + values.shape[1]] = values
        if ws.counts is not None and counts is not None and hist is not None:
            counts.add_to(ws.counts, hist.bins)  # integers: the order does not matter
        for part in parts:
            fold(part)
        folded += 1
    return ws.counts
