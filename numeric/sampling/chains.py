"""Independent hit-and-run chains, run here or by an executor's workers.

The chains are dealt to ``W`` groups (``workers``): group ``k`` holds chains ``k, k + W,
...``, stepped together (:func:`~.hitandrun.advance`).  Group 0 runs here and every other
group is one task of ``executor`` (:mod:`mumodel.numeric.pool`); without one, ``workers > 1``
starts a process pool of ``workers - 1`` for the call, as ``mumodel sample --workers`` does.
A chain depends only on the seed, its number and the polytope (:mod:`.hitandrun`; BLAS runs
on one thread in every task, so its sums are the same everywhere and the workers do not
compete for the cores through its threads), and every result is filed under its chain's
number, so the draws are the same, bit for bit, for any number of groups and any executor.

Examples
--------
>>> import numpy as np
>>> from mumodel.numeric.sampling.polytope import Polytope, chart
>>> box = chart(Polytope(np.zeros((0, 1)), np.zeros(0), np.zeros((0, 1)), np.zeros(0),
...                      np.zeros(1), np.ones(1)))
>>> states = start_chains(box, seed=3, chains=2, warm_up_steps=512, workers=1)
>>> states, ys = extend_chains(box, states, draws=100, thin=1, workers=2)
>>> ys.shape
(2, 100, 1)
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from mumodel.numeric.pool import process_pool, result, run
from mumodel.numeric.sampling.hitandrun import ChainState, advance, start, warm_up
from mumodel.numeric.sampling.polytope import Chart

__all__ = ["extend_chains", "start_chains"]

Array = NDArray[np.float64]
T = TypeVar("T")


def _spread(
    jobs: Sequence[int],
    work: Callable[..., list[Any]],
    args: Callable[[Sequence[int]], tuple[Any, ...]],
    workers: int,
    executor: Executor | None,
) -> dict[int, Any]:
    """``{j: result}`` for every job; ``work(*args(group))`` returns the results of a group
    of jobs, and group ``k`` is ``jobs[k::W]`` (see the module docstring).  The result does
    not depend on ``workers`` or ``executor``."""
    w = max(1, min(int(workers), len(jobs)))
    groups = [jobs[k::w] for k in range(w)]
    here = os.getpid()
    with contextlib.ExitStack() as stack:
        # BLAS on one thread for the whole call, set once here: threads of this process (a
        # ThreadPoolExecutor) share the setting, and limits they set and restored each in
        # turn left this process's BLAS on one thread after the call
        stack.enter_context(threadpool_limits(1, user_api="blas"))
        if executor is None and w > 1:
            executor = stack.enter_context(process_pool(w - 1))
        tasks = [run(executor, "sampling chains", _one_blas_thread, here, work, *args(g))
                 for g in groups[1:]]  # fmt: skip
        tasks.insert(0, run(None, "sampling chains", work, *args(groups[0])))  # here
        out: dict[int, Any] = {}
        for group, task in zip(groups, tasks, strict=True):
            done: list[Any] = result(task, "sampling chains")
            out.update(zip(group, done, strict=True))
    return out


def _one_blas_thread(caller: int, work: Callable[..., T], *args: Any) -> T:
    """``work(*args)`` with BLAS on one thread: in another process (a worker) it is limited
    here; in the caller's own process (a thread) the caller's limit already holds."""
    if os.getpid() == caller:
        return work(*args)
    with threadpool_limits(1, user_api="blas"):
        return work(*args)


def _warm_up(ch: Chart, seed: int, group: Sequence[int], steps: int) -> list[ChainState]:
    return list(warm_up(ch, [start(ch, seed, j) for j in group], steps))


def _advance(
    ch: Chart, states: Sequence[ChainState], draws: int, thin: int
) -> list[tuple[ChainState, Array]]:
    new, ys = advance(ch, list(states), draws, thin)
    return list(zip(new, ys, strict=True))


def start_chains(
    ch: Chart,
    seed: int,
    chains: int,
    warm_up_steps: int,
    workers: int,
    executor: Executor | None = None,
) -> list[ChainState]:
    """Every chain's start and warm-up (:func:`~.hitandrun.warm_up`), in ``workers`` groups
    (on ``executor`` when given)."""
    done = _spread(
        range(chains), _warm_up, lambda g: (ch, seed, list(g), warm_up_steps), workers, executor
    )
    return [done[j] for j in range(chains)]


def extend_chains(
    ch: Chart,
    states: Sequence[ChainState],
    draws: int,
    thin: int,
    workers: int,
    executor: Executor | None = None,
) -> tuple[list[ChainState], Array]:
    """``draws`` more recorded states of every chain: ``(new states, (chains, draws, d))``."""
    done = _spread(
        range(len(states)),
        _advance,
        lambda g: (ch, [states[j] for j in g], draws, thin),
        workers,
        executor,
    )
    pairs: list[tuple[ChainState, Array]] = [done[j] for j in range(len(states))]
    return [p[0] for p in pairs], np.stack([p[1] for p in pairs])
