"""Independent hit-and-run chains run by worker processes.

With ``W`` workers the process forks ``W - 1`` children (:mod:`mumodel.numeric.forked`, the
ensemble's machinery) and runs chains itself too: worker ``k`` runs chains ``k, k + W, ...``
(stepped together, :func:`~.hitandrun.advance`) and sends their new states and draws back.
A chain depends only on the seed, its number and the polytope (:mod:`.hitandrun`; BLAS runs
on one thread in every worker, so its sums are the same everywhere and the workers do not
compete for the cores through its threads), and the parent files every result under its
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

from mumodel.numeric.forked import can_fork, forked, ready, run_here
from mumodel.numeric.sampling.hitandrun import ChainState, advance, start, warm_up
from mumodel.numeric.sampling.polytope import Chart

__all__ = ["extend_chains", "start_chains"]

Array = NDArray[np.float64]


def _spread(
    jobs: Sequence[int], work: Callable[[Sequence[int]], list[object]], workers: int
) -> dict[int, object]:
    """``{j: result}`` for every job; ``work(group)`` returns the results of a group of jobs,
    and worker ``k`` runs the group ``jobs[k::W]`` (see the module docstring).  The result
    does not depend on ``workers``."""
    w = max(1, min(int(workers), len(jobs)))
    if w == 1 or not can_fork():
        return dict(zip(jobs, run_here(work, jobs, name="sampling chains"), strict=True))

    def serve(k: int) -> list[object]:
        return work(jobs[k::w])

    out: dict[int, object] = {}
    with contextlib.ExitStack() as stack:
        live = {
            stack.enter_context(forked(serve, k, name=f"sampling worker {k}")): k
            for k in range(1, w)
        }
        out.update(zip(jobs[0::w], run_here(serve, 0, name="sampling worker 0"), strict=True))
        while live:
            for child in ready(list(live)):
                k = live.pop(child)
                out.update(zip(jobs[k::w], child.result(), strict=True))
    return out


def start_chains(
    ch: Chart, seed: int, chains: int, warm_up_steps: int, workers: int
) -> list[ChainState]:
    """Every chain's start and warm-up (:func:`~.hitandrun.warm_up`)."""

    def work(group: Sequence[int]) -> list[object]:
        with threadpool_limits(1, user_api="blas"):
            return list(warm_up(ch, [start(ch, seed, j) for j in group], warm_up_steps))

    done = _spread(range(chains), work, workers)
    return [done[j] for j in range(chains)]  # type: ignore[misc]


def extend_chains(
    ch: Chart, states: Sequence[ChainState], draws: int, thin: int, workers: int
) -> tuple[list[ChainState], Array]:
    """``draws`` more recorded states of every chain: ``(new states, (chains, draws, d))``."""

    def work(group: Sequence[int]) -> list[object]:
        with threadpool_limits(1, user_api="blas"):
            new, ys = advance(ch, [states[j] for j in group], draws, thin)
        return list(zip(new, ys, strict=True))

    done = _spread(range(len(states)), work, workers)
    pairs: list[tuple[ChainState, Array]] = [done[j] for j in range(len(states))]  # type: ignore[misc]
    return [p[0] for p in pairs], np.stack([p[1] for p in pairs])
