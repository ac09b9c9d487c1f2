"""Chains run until the reported statistics converge: the loop every force ensemble shares.

:func:`run_chains` starts :class:`RunSpec`'s chains on a chart (:mod:`.hitandrun`, or hopsy:
:mod:`.hopsy_chains`), records ``samples`` draws per chain, or (``--ess`` mode) extends them
until every reported quantity has R-hat <= 1.01 and bulk and tail ESS >= the target, within
``max_steps`` and the memory cap of recorded draws
(:data:`~mumodel.numeric.limits.SAMPLE_DRAWS_BYTES_MAX`).  The quantities reported are a
function of the draws (the column's contact forces; a network's floor load and force
histogram), so the same loop serves the column and any packing.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import Executor
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import ParameterError, check_int
from mumodel.numeric.frozen import FrozenArrays
from mumodel.numeric.limits import RANGES, SAMPLE_DRAWS_BYTES_MAX, check_seed
from mumodel.numeric.pool import check_executor
from mumodel.numeric.sampling.chains import extend_chains, start_chains
from mumodel.numeric.sampling.diagnostics import ESS_MIN, RHAT_MAX, Summary, summarise
from mumodel.numeric.sampling.hitandrun import ChainState
from mumodel.numeric.sampling.hopsy_chains import HopsyChains
from mumodel.numeric.sampling.measure import (
    CHAINS_DEFAULT,
    DEFAULT_SEED,
    MAX_STEPS_DEFAULT,
    SAMPLERS,
)
from mumodel.numeric.sampling.polytope import Chart

__all__ = ["ChainRun", "RunSpec", "check_draws", "most_draws", "run_chains"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class RunSpec:
    """How to sample: ``chains`` chains of ``samples`` recorded draws each, or (``samples``
    None) until every reported quantity has bulk and tail ESS >= ``ess`` and R-hat <= 1.01, at most
    ``max_steps`` steps per chain after the warm-up.  ``thin`` and ``warm_up`` None: the
    dimension d gives them (``d``: one step per coordinate on average, and ``20 d^2``, at
    least 5000).  ``sampler``: one of :data:`SAMPLERS`."""

    chains: int = CHAINS_DEFAULT
    samples: int | None = None
    ess: int = ESS_MIN
    max_steps: int = MAX_STEPS_DEFAULT
    seed: int = DEFAULT_SEED
    workers: int = 1
    thin: int | None = None
    warm_up: int | None = None
    sampler: str = "mumodel"

    def __post_init__(self) -> None:
        if self.sampler not in SAMPLERS:
            raise ParameterError(
                f"sampler must be one of {', '.join(SAMPLERS)} (got {self.sampler!r})"
            )
        if self.sampler == "hopsy" and self.workers != 1:
            raise ParameterError(
                f"workers must be 1 with the hopsy sampler (got {self.workers}): hopsy steps "
                "its chains in one process"
            )
        table = RANGES["sample"]
        for field in ("chains", "samples", "ess", "max_steps", "workers"):
            value = getattr(self, field)
            if value is None and field == "samples":
                continue
            interval = table[field.replace("_", "-")]
            try:  # frozen: the checked values are stored as plain ints
                object.__setattr__(
                    self, field, check_int(field, value, int(interval.lo), int(interval.hi))
                )
            except ParameterError as exc:
                why = ": R-hat compares chains" if field == "chains" else ""
                raise ParameterError(f"{exc}{why}") from None
        object.__setattr__(self, "seed", check_seed("seed", self.seed))
        most = int(table["max-steps"].hi)  # a chain's steps: 2**70 ran without end
        for field, least in (("thin", 1), ("warm_up", 0)):
            value = getattr(self, field)
            if value is not None:
                object.__setattr__(self, field, check_int(field, value, least, most))

    def budget(self, d: int) -> int:
        """Most steps per chain, warm-up included, for a polytope of dimension ``d``."""
        thin, warm = self.steps(d)
        if self.samples is not None:
            return warm + self.samples * thin
        return warm + max(4 * thin, self.max_steps // thin * thin)

    def steps(self, d: int) -> tuple[int, int]:
        """``(thin, warm-up steps)`` for a polytope of dimension ``d``."""
        thin = self.thin if self.thin is not None else max(1, d)
        warm = self.warm_up if self.warm_up is not None else max(5000, 20 * d * d)
        return thin, warm


@dataclass(frozen=True)
class ChainRun(FrozenArrays):
    """Recorded draws (``(chains, draws, unknowns)``, in the load's units), the summary of the
    reported quantities, steps per chain, and how the run ended."""

    draws: Array
    summary: Summary
    thin: int
    warm_up: int
    steps: int
    target_met: bool
    memory_capped: bool


def most_draws(size: int, chains: int) -> int:
    """Most recorded draws per chain of ``size`` coordinates within
    :data:`~mumodel.numeric.limits.SAMPLE_DRAWS_BYTES_MAX` (at least 4)."""
    return max(4, SAMPLE_DRAWS_BYTES_MAX // (chains * max(size, 1) * 8))


def check_draws(spec: RunSpec, size: int, what: str, name: str = "samples") -> None:
    """Refuse ``spec.samples`` beyond :func:`most_draws` of ``size`` coordinates (the
    polytope's unknowns, known before its chart is built); ``name`` is the parameter's name in
    the message.

    Raises
    ------
    ParameterError
        More draws per chain than the cap allows for ``what``.
    """
    most = most_draws(size, spec.chains)
    if spec.samples is not None and spec.samples > most:
        raise ParameterError(
            f"{name} must be at most {most} with {spec.chains} chains of {what} "
            f"({size} coordinates; the recorded draws are capped at "
            f"{SAMPLE_DRAWS_BYTES_MAX >> 20} MiB)"
        )


def _met(s: Summary, target: int) -> bool:
    if s.rhat.size == 0:  # nothing reported varies: nothing to wait for
        return True
    return bool(
        np.all(s.rhat <= RHAT_MAX) and s.ess_bulk.min() >= target and s.ess_tail.min() >= target
    )


def _chains(
    ch: Chart, spec: RunSpec, warm: int, thin: int, executor: Executor | None
) -> Callable[[int], Array]:
    """Start and warm up ``spec``'s chains; returns ``extend(k)``, the next ``k`` recorded
    states of every chain ``(chains, k, d)``, by :mod:`.hitandrun` or by hopsy."""
    if spec.sampler == "hopsy":
        hop = HopsyChains(ch, spec.seed, spec.chains, warm)
        return lambda k: hop.advance(k, thin)
    states: list[ChainState] = start_chains(
        ch, spec.seed, spec.chains, warm, spec.workers, executor
    )

    def extend(k: int) -> Array:
        nonlocal states
        states, ys = extend_chains(ch, states, k, thin, spec.workers, executor)
        return ys

    return extend


def run_chains(
    ch: Chart,
    scale: float,
    spec: RunSpec | None,
    reported: Callable[[Array], Array],
    what: str,
    progress: Callable[[int], object] | None = None,
    executor: Executor | None = None,
) -> ChainRun:
    """Sample the flat measure on the chart ``ch`` (draws ``ch.point(y) * scale``).

    ``reported(draws)`` gives the quantities whose convergence the run waits for, ``(q,
    chains, draws)``; ``what`` names the polytope in the memory cap's message.
    ``progress(k)`` is called with the steps per chain done since its last call (warm-up
    included); :meth:`RunSpec.budget` is their most.  The chains run in ``spec.workers``
    groups, on ``executor`` when one is given (a process pool, a dask client's executor):
    the draws are the same for any.  ``spec`` None is the default :class:`RunSpec`.
    """
    check_executor(executor)
    if spec is None:
        spec = RunSpec()
    elif not isinstance(spec, RunSpec):
        raise ParameterError(f"spec must be a RunSpec or None (got {type(spec).__name__})")
    if progress is not None and not callable(progress):  # found only after the warm-up
        raise ParameterError(f"progress must be callable or None (got {type(progress).__name__})")
    d = ch.dimension
    size = int(ch.origin.shape[0])
    thin, warm = spec.steps(d)
    check_draws(spec, size, what)
    most = most_draws(size, spec.chains)
    tick = progress if progress is not None else (lambda k: None)
    extend = _chains(ch, spec, warm, thin, executor)
    tick(warm)

    def forces(ys: Array) -> Array:
        return np.asarray(ch.point(ys) * scale, dtype=np.float64)

    first = spec.samples if spec.samples is not None else max(100, -(-4 * spec.ess // spec.chains))
    first = min(first, max(4, spec.max_steps // thin), most) if spec.samples is None else first
    parts = [forces(extend(first))]
    tick(first * thin)
    while True:
        draws = np.concatenate(parts, axis=1)
        summary = summarise(reported(draws))
        total = draws.shape[1]
        done = ChainRun(draws, summary, thin, warm, total * thin, True, False)
        if spec.samples is not None or _met(summary, spec.ess):
            return done
        left = min(spec.max_steps // thin, most) - total
        if left <= 0:
            capped = most < spec.max_steps // thin
            return ChainRun(draws, summary, thin, warm, total * thin, False, capped)
        worst = min(float(summary.ess_bulk.min()), float(summary.ess_tail.min()))
        want = total * (1.25 * spec.ess / max(worst, 1.0) - 1.0)
        more = int(min(left, max(total // 2, min(3 * total, want))))
        parts.append(forces(extend(max(more, 1))))
        tick(max(more, 1) * thin)
