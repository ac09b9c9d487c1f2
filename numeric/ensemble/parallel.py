"""The chunks of an ensemble swept here and by an executor's workers, folded in configuration
order.

Without an executor every chunk (whole blocks, :mod:`.sweep`) is swept here, one after the
other, on one :class:`~.sweep.Workspace`.  With one (:mod:`mumodel.numeric.pool`), runs of
consecutive chunks are tasks: a task sweeps its chunks on a workspace of its own and returns
each chunk's partial statistics (unit sums and extremes, :class:`~.sweep.ChunkPart`), the
histogram counters of the whole task (as :class:`Spans`) and, for exact quantiles, the task's
values.  The executor is given the tasks from the first on, one per worker (its
``_max_workers`` where it has one, as ``ProcessPoolExecutor`` does; else one), the next as
soon as one of them is done, and at most :data:`WINDOW` beyond the first not yet folded, so
the partial results held here stay bounded.  While the first is not done, this process sweeps
the last task nobody has taken, on its own workspace, whose counters are the total and whose
values go straight into the store: this process works too, and what it sweeps is never sent
anywhere.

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

import threading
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

    feed = _Feed(
        [(j, min(j + tasks_of(chunks), chunks)) for j in range(0, chunks, tasks_of(chunks))],
        executor,
        job,
    )
    feed.start(getattr(executor, "_max_workers", 1))
    while feed.folded < len(feed.tasks):
        head = feed.head()
        if head is None or not head.done():
            k = feed.back()
            if k is not None:  # sweep the last task nobody has taken, meanwhile
                parts = [job.chunk(ws, j, store, 0) for j in range(*feed.tasks[k])]
                feed.put(k, (parts, None, None))
                continue
        assert head is not None  # every task is taken: the first is someone's
        parts, counts, values = result(head, "ensemble worker")
        first = feed.tasks[feed.folded][0] * width
        if store is not None and values is not None:
            store[:, first : first + values.shape[1]] = values
        if ws.counts is not None and counts is not None and hist is not None:
            counts.add_to(ws.counts, hist.bins)  # integers: the order does not matter
        for part in parts:
            fold(part)
        feed.next_folded()
    return ws.counts


class _Feed:
    """Hands the tasks out: to the executor from the first on, the next one as soon as one of
    its own is done (from the future's callback, so no worker waits for this process), to this
    process from the last on; and keeps their futures until they are folded."""

    def __init__(self, tasks: list[tuple[int, int]], executor: Executor, job: _Job) -> None:
        self.tasks, self.executor, self.job = tasks, executor, job
        self.lock = threading.Lock()
        self.lo, self.hi = 0, len(tasks)  # tasks[lo:hi] are not taken yet
        self.folded = 0
        self.got: dict[int, Future[_Result]] = {}
        self.inflight = 0
        self.width = 1

    def start(self, workers: object) -> None:
        """Keep ``workers`` tasks on the executor (its ``_max_workers`` when it says, else 1)."""
        self.width = workers if isinstance(workers, int) and workers > 0 else 1
        self._top_up()

    def _top_up(self) -> None:
        while True:
            with self.lock:
                if (
                    self.inflight >= self.width
                    or self.lo >= self.hi
                    or self.lo - self.folded >= WINDOW
                ):
                    return
                k = self.lo
                self.lo += 1
                self.inflight += 1
                future = run(self.executor, "ensemble worker", _task, self.job, *self.tasks[k])
                self.got[k] = future
            future.add_done_callback(self._done)

    def _done(self, future: Future[_Result]) -> None:
        with self.lock:
            self.inflight -= 1
        self._top_up()

    def head(self) -> Future[_Result] | None:
        with self.lock:
            return self.got.get(self.folded)

    def back(self) -> int | None:
        """The last task nobody has taken, now this process's (None when there is none)."""
        with self.lock:
            if self.lo >= self.hi:
                return None
            self.hi -= 1
            return self.hi

    def put(self, k: int, value: _Result) -> None:
        done: Future[_Result] = Future()
        done.set_result(value)
        with self.lock:
            self.got[k] = done

    def next_folded(self) -> None:
        with self.lock:
            del self.got[self.folded]
            self.folded += 1
        self._top_up()
