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
step and recomputed from ``y`` whenever the step count is a multiple of :data:`BLOCK` (and
checked: a point outside the polytope beyond rounding is an internal error).

A chain starts at ``centre + START_PULL (v - centre)``, ``v`` the vertex that minimises a
random linear cost (HiGHS), ``centre`` the Chebyshev centre: interior points spread over the
polytope, so that the chains' agreement (R-hat) means something.

Examples
--------
>>> import numpy as np
>>> from mumodel.numeric.sampling.polytope import Polytope, chart
>>> box = chart(Polytope(np.zeros((0, 2)), np.zeros(0), np.zeros((0, 2)), np.zeros(0),
...                      np.zeros(2), np.array([1.0, 2.0])))
>>> states = warm_up(box, [start(box, seed=1, chain=j) for j in range(3)], 2000)
>>> states, ys = advance(box, states, draws=500, thin=2)
>>> ys.shape, bool(np.all((ys >= 0) & (ys <= [1.0, 2.0])))
((3, 500, 2), True)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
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

_OUTSIDE = 1e-9
"""Largest slack below zero (relative to the largest right side) that counts as rounding."""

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
    rng: Mapping[str, Any]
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


def _run(
    ch: Chart, states: Sequence[ChainState], steps: int, thin: int
) -> tuple[list[ChainState], Array]:
    """``steps`` steps of every chain of ``states`` (in lockstep: their step counts must be
    equal); the states at step counts divisible by ``thin``, ``(chains, recorded, d)``.

    The chains are stepped together (one NumPy operation per step for all of them), but each
    chain's arithmetic is its own: products per chain, elementwise updates and exact minima,
    so a chain gives the same numbers, bit for bit, alone or in any group.
    """
    d, c = ch.dimension, len(states)
    n0 = states[0].steps
    if any(st.steps != n0 for st in states):
        raise InternalError("internal error: chains stepped together must be in lockstep")
    first = -(-n0 // thin) * thin if n0 % thin else n0 + thin
    recorded = max(0, (n0 + steps - first) // thin + 1) if steps else 0
    out = np.empty((c, recorded, d))
    if d == 0 or c == 0:
        return [replace(st, steps=n0 + steps) for st in states], out
    rngs = []
    for st in states:
        rng = np.random.Generator(np.random.SFC64())
        rng.bit_generator.state = st.rng
        rngs.append(rng)
    rounds = [st.rounding for st in states]
    bs = [ch.g @ r for r in rounds]
    y = np.stack([st.y for st in states])
    s = np.stack([st.slack for st in states])
    k, n, nan = 0, n0, np.nan
    fmin, fmax = np.fmin.reduce, np.fmax.reduce
    scale = max(1.0, float(np.abs(ch.h).max(initial=0.0)))
    while n < n0 + steps:
        if n % BLOCK == 0:
            s = np.stack([ch.h - ch.g @ y[i] for i in range(c)])
            if not bool(np.isfinite(s).all()) or float(s.min()) < -_OUTSIDE * scale:
                raise InternalError("internal error: hit-and-run left the polytope")
            np.maximum(s, 0.0, out=s)  # rounding: a point on a face stays on it, never past
        m = min(BLOCK - n % BLOCK, n0 + steps - n)
        gu = np.empty((m, c, ch.g.shape[0]))
        lw = np.empty((m, c, d))
        u = np.empty((m, c))
        for i in range(c):
            z = rngs[i].standard_normal((m, d + 1))
            gu[:, i] = z[:, :d] @ bs[i].T
            lw[:, i] = z[:, :d] @ rounds[i].T
            u[:, i] = ndtr(z[:, d])
        inv = 1.0 / gu
        pos = gu > 0
        # the chord's ends: the smallest s/gu over the rows the direction approaches (gu > 0)
        # and the largest over the others; NaN marks the rows left out, which fmin and fmax
        # skip (the same minima as masking, with fewer operations per step)
        inv_hi = np.where(pos, inv, nan)
        inv_lo = np.where(pos, nan, inv)
        for j in range(m):
            t_hi = fmin(s * inv_hi[j], axis=1)
            t_lo = fmax(s * inv_lo[j], axis=1)
            t = (t_lo + (t_hi - t_lo) * u[j])[:, None]
            y += t * lw[j]
            s -= t * gu[j]
            if (n + j + 1) % thin == 0:
                out[:, k] = y
                k += 1
        n += m
    if k != recorded:  # pragma: no cover - the count above is exact
        raise InternalError("internal error: hit-and-run recorded a wrong number of states")
    new = [
        replace(st, y=y[i].copy(), slack=s[i].copy(), rng=rngs[i].bit_generator.state, steps=n)
        for i, st in enumerate(states)
    ]
    return new, out


def warm_up(ch: Chart, states: Sequence[ChainState], steps: int) -> list[ChainState]:
    """Run ``steps`` steps of every chain in :data:`WARM_UP_PHASES` phases, each twice as long
    as the one before; after each, a chain's rounding ``L`` becomes the Cholesky factor of
    the covariance of the second half of its phase's states plus the covariance of the
    polytope's largest inscribed ball (every direction keeps at least that width, so a phase
    that explored a direction too little does not freeze it).  Better rounding mixes faster,
    so each phase estimates the next one's better."""
    d = ch.dimension
    unit = steps / (2**WARM_UP_PHASES - 1)
    floor = np.eye(d) * ch.radius**2 / (d + 2)  # the variance of the inscribed ball
    out = list(states)
    for k in range(WARM_UP_PHASES):
        per = round(unit * 2 ** (k + 1)) - round(unit * 2**k)
        out, ys = _run(ch, out, max(per, 0), 1)
        ys = ys[:, ys.shape[1] // 2 :]
        if d == 0 or ys.shape[1] <= 2 * d:
            continue
        for i in range(len(out)):
            cov = np.atleast_2d(np.cov(ys[i], rowvar=False)) + floor
            try:
                rounding = np.asarray(np.linalg.cholesky(cov), dtype=np.float64)
            except np.linalg.LinAlgError:
                continue
            if np.all(np.isfinite(rounding)):
                out[i] = replace(out[i], rounding=rounding)
    return out


def advance(
    ch: Chart, states: Sequence[ChainState], draws: int, thin: int
) -> tuple[list[ChainState], Array]:
    """The next ``draws`` recorded states of every chain (``draws * thin`` steps, in lockstep)
    and the states after them: ``(states, (chains, draws, d))``."""
    n0 = states[0].steps if states else 0
    steps = draws * thin - n0 % thin if n0 % thin else draws * thin
    return _run(ch, states, steps, thin)
