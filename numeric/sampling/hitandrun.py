"""Hit-and-run on a chart ``{y : g y <= h}`` (:mod:`.polytope`): uniform samples of the flat
measure.

One step from ``y``: a direction ``u = L w`` with ``w`` standard normal, the chord
``{y + t u : g (y + t u) <= h}`` = ``[t_lo, t_hi]``, and ``t`` uniform on it.  For any fixed
``L`` the direction's law is symmetric (``u`` and ``-u`` alike), so each step is reversible
with respect to the flat measure, which is therefore stationary (Smith 1984).  ``L`` rounds
the polytope: during the warm-up it is re-estimated in phases as the Cholesky factor of the
covariance of the chain's own warm-up states, then it is fixed; only the states after the
warm-up are recorded, every ``thin`` steps.

The randomness of chain ``j`` is one SFC64 stream, ``SeedSequence(seed, spawn_key=(j,))``, of
standard normals: ``d + 1`` per step (``w``, and ``Phi(z)`` as the uniform of the chord), drawn
:data:`BLOCK` steps at a time.  NumPy fills normals in sequence, so a chain depends only on the
seed, its number and the polytope: not on the process or the worker that runs it, nor on how
its steps are split into calls of :func:`advance`.  The slacks ``h - g y`` are updated step by
step and recomputed from ``y`` whenever the step count is a multiple of :data:`BLOCK`.

A chain starts at ``centre + START_PULL (v - centre)``, ``v`` the vertex that minimises a
random linear cost (HiGHS), ``centre`` the Chebyshev centre: interior points spread over the
polytope, so that the chains' agreement (R-hat) means something.

Examples
--------
>>> import numpy as np
>>> from mumodel.numeric.sampling.polytope import Polytope, chart
>>> box = chart(Polytope(np.zeros((0, 2)), np.zeros(0), np.zeros((0, 2)), np.zeros(0),
...                      np.zeros(2), np.array([1.0, 2.0])))
>>> state = start(box, seed=1, chain=0)
>>> state, ys = advance(box, warm_up(box, state, 2000), draws=500, thin=2)
>>> ys.shape, bool(np.all((ys >= 0) & (ys <= [1.0, 2.0])))
((500, 2), True)
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linprog
from scipy.special import ndtr

from mumodel.numeric.errors import InternalError
from mumodel.numeric.sampling.polytope import Chart

__all__ = ["BLOCK", "START_PULL", "ChainState", "advance", "generator", "start", "warm_up"]

Array = NDArray[np.float64]

BLOCK = 512
"""Steps whose random numbers are drawn at once (fixed: part of a chain's definition)."""

START_PULL = 0.9
"""A chain starts this fraction of the way from the Chebyshev centre to a random vertex."""

WARM_UP_PHASES = 5
"""Phases of the warm-up (doubling lengths); ``L`` is re-estimated at the end of each."""


def generator(seed: int, chain: int) -> np.random.Generator:
    """The random stream of chain ``chain``."""
    return np.random.Generator(np.random.SFC64(np.random.SeedSequence(seed, spawn_key=(chain,))))


@dataclass(frozen=True)
class ChainState:
    """Where a chain is: its point ``y`` and slacks ``h - g y``, its rounding ``L``, its
    stream's state, its steps so far and its first point."""

    y: Array
    slack: Array
    rounding: Array
    rng: dict[str, Any]
    steps: int
    start: Array


def start(ch: Chart, seed: int, chain: int) -> ChainState:
    """Chain ``chain``'s first point (see the module docstring)."""
    rng = generator(seed, chain)
    d = ch.dimension
    if d == 0:
        z = np.zeros(0)
        return ChainState(z, ch.h.copy(), np.zeros((0, 0)), rng.bit_generator.state, 0, z)
    cost = rng.standard_normal(d)
    res = linprog(cost, A_ub=ch.g, b_ub=ch.h, bounds=[(None, None)] * d, method="highs")
    if res.status != 0:
        raise InternalError(f"internal error: starting vertex of chain {chain}: {res.message}")
    y0 = ch.centre + START_PULL * (np.asarray(res.x, dtype=np.float64) - ch.centre)
    if np.any(ch.g @ y0 >= ch.h):  # the vertex's rounding put it outside: the centre side
        y0 = ch.centre + 0.5 * START_PULL * (np.asarray(res.x) - ch.centre)
    rounding = np.eye(d) * ch.radius
    return ChainState(y0, ch.h - ch.g @ y0, rounding, rng.bit_generator.state, 0, y0.copy())


def _run(ch: Chart, state: ChainState, steps: int, thin: int) -> tuple[ChainState, Array]:
    """``steps`` steps from ``state``; the states at step counts divisible by ``thin``."""
    d = ch.dimension
    n0 = state.steps
    first = -(-n0 // thin) * thin if n0 % thin else n0 + thin
    recorded = max(0, (n0 + steps - first) // thin + 1) if steps else 0
    out = np.empty((recorded, d))
    if d == 0:
        return replace(state, steps=n0 + steps), out
    rng = np.random.Generator(np.random.SFC64())
    rng.bit_generator.state = state.rng
    lo_round = state.rounding
    b = ch.g @ lo_round
    y = state.y.copy()
    s = state.slack.copy()
    k = 0
    n = n0
    inf = np.inf
    while n < n0 + steps:
        if n % BLOCK == 0:
            s = ch.h - ch.g @ y
        m = min(BLOCK - n % BLOCK, n0 + steps - n)
        z = rng.standard_normal((m, d + 1))
        w = z[:, :d]
        u = ndtr(z[:, d])
        gu = w @ b.T
        lw = w @ lo_round.T
        inv = 1.0 / gu
        pos = gu > 0
        for j in range(m):
            r = s * inv[j]
            pj = pos[j]
            t_hi = np.where(pj, r, inf).min()
            t_lo = np.where(pj, -inf, r).max()
            if not t_lo <= 0.0 <= t_hi:
                raise InternalError("internal error: hit-and-run left the polytope")
            t = t_lo + (t_hi - t_lo) * u[j]
            y += t * lw[j]
            s -= t * gu[j]
            if (n + j + 1) % thin == 0:
                out[k] = y
                k += 1
        n += m
    if k != recorded:  # pragma: no cover - the count above is exact
        raise InternalError("internal error: hit-and-run recorded a wrong number of states")
    new = replace(state, y=y, slack=s, rng=rng.bit_generator.state, steps=n)
    return new, out


def warm_up(ch: Chart, state: ChainState, steps: int) -> ChainState:
    """Run ``steps`` steps in :data:`WARM_UP_PHASES` phases, each twice as long as the one
    before; after each, the rounding ``L`` becomes the Cholesky factor of the covariance of
    the second half of the phase's states plus the covariance of the polytope's largest
    inscribed ball (every direction keeps at least that width, so a phase that explored a
    direction too little does not freeze it).  Better rounding mixes faster, so each phase
    estimates the next one's better."""
    d = ch.dimension
    unit = steps / (2**WARM_UP_PHASES - 1)
    floor = np.eye(d) * ch.radius**2 / (d + 2)  # the variance of the inscribed ball
    for k in range(WARM_UP_PHASES):
        per = round(unit * 2 ** (k + 1)) - round(unit * 2**k)
        state, ys = _run(ch, state, max(per, 0), 1)
        ys = ys[ys.shape[0] // 2 :]
        if d == 0 or ys.shape[0] <= 2 * d:
            continue
        cov = np.atleast_2d(np.cov(ys, rowvar=False)) + floor
        try:
            rounding = np.linalg.cholesky(cov)
        except np.linalg.LinAlgError:
            continue
        if np.all(np.isfinite(rounding)):
            state = replace(state, rounding=rounding)
    return state


def advance(ch: Chart, state: ChainState, draws: int, thin: int) -> tuple[ChainState, Array]:
    """The next ``draws`` recorded states (``draws * thin`` steps) and the state after them."""
    steps = draws * thin - state.steps % thin if state.steps % thin else draws * thin
    return _run(ch, state, steps, thin)
