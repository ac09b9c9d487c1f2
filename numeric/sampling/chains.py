"""Independent hit-and-run chains run by worker processes.

With ``W`` workers the process forks ``W - 1`` children (:mod:`mumodel.numeric.forked`, the
ensemble's machinery) and runs chains itself too: worker ``k`` runs chains ``k, k + W, ...``
and sends each chain's new state and draws back.  A chain depends only on the seed, its
number and the polytope (:mod:`.hitandrun`; BLAS runs on one thread in every worker, so
its sums are the same everywhere and the workers do not compete for the cores through its
threads), and the parent files every result under its
chain's number, so the draws are the same, bit for bit, for any number of workers.  One
worker, or a process where forking is unsafe, runs every chain in process.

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
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from mumodel.numeric.forked import Child, can_fork, forked, ready, run_here
from mumodel.numeric.sampling.hitandrun import ChainState, advance, start, warm_up
from mumodel.numeric.sampling.polytope import Chart

__all__ = ["extend_chains", "start_chains"]

Array = NDArray[np.float64]


def _spread(jobs: Sequence[int], work: Callable[[int], object], workers: int) -> dict[int, object]:
    """``{j: work(j)}`` for every job, computed by ``workers`` workers (see the module
    docstring); the result does not depend on ``workers``."""
    w = max(1, min(int(workers), len(jobs)))
    if w == 1 or not can_fork():
        return {j: run_here(work, j, name=f"chain {j}") for j in jobs}

    def serve(k: int) -> dict[int, object]:
        return {j: work(j) for j in jobs[k::w]}

    out: dict[int, object] = {}
    with contextlib.ExitStack() as stack:
        live: list[Child[dict[int, object]]] = [
            stack.enter_context(forked(serve, k, name=f"sampling worker {k}")) for k in range(1, w)
        ]
        out.update(run_here(serve, 0, name="sampling worker 0"))
        while live:
            for child in ready(live):
                out.update(child.result())
                live.remove(child)
    return out


def start_chains(
    ch: Chart, seed: int, chains: int, warm_up_steps: int, workers: int
) -> list[ChainState]:
    """Every chain's start and warm-up (:func:`~.hitandrun.warm_up`)."""

    def work(j: int) -> ChainState:
        with threadpool_limits(1, user_api="blas"):
            return warm_up(ch, start(ch, seed, j), warm_up_steps)

    done = _spread(range(chains), work, workers)
    return [done[j] for j in range(chains)]  # type: ignore[misc]


def extend_chains(
    ch: Chart, states: Sequence[ChainState], draws: int, thin: int, workers: int
) -> tuple[list[ChainState], Array]:
    """``draws`` more recorded states of every chain: ``(new states, (chains, draws, d))``."""

    def work(j: int) -> tuple[ChainState, Array]:
        with threadpool_limits(1, user_api="blas"):
            return advance(ch, states[j], draws, thin)

    done = _spread(range(len(states)), work, workers)
    pairs: list[tuple[ChainState, Array]] = [done[j] for j in range(len(states))]  # type: ignore[misc]
    return [p[0] for p in pairs], np.stack([p[1] for p in pairs])
