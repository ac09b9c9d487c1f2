"""Coordinate hit-and-run on a chart ``{y : g y <= h}`` (:mod:`.polytope`) in its rounded
frame ``y = shift + T z`` (:mod:`.rounding`): uniform samples of the flat measure.

One step from ``z``: a coordinate ``k`` uniform among the ``d``, the chord
``{z + t e_k : g_z (z + t e_k) <= h_z}`` = ``[t_lo, t_hi]``, and ``t`` uniform on it.  Each
step is reversible with respect to the flat measure (the direction ``e_k`` and ``-e_k`` are
alike), which is therefore stationary, and the map ``z -> y`` is affine, so the flat measure
in ``z`` is the flat measure in ``y`` (Smith 1984; coordinate hit-and-run with rounding,
CHRR: Haraldsdóttir et al., Bioinformatics 33, 1741 (2017)).  In the frame of the maximum-
volume inscribed ellipsoid the polytope is round, whatever its aspect in the forces, and a
step costs one column of ``g_z``: ``O(r)`` operations instead of ``O(r d)`` for a random
direction.  Only the states after the warm-up are recorded, every ``thin`` steps.

The randomness of chain ``j`` is one SFC64 stream, ``SeedSequence(seed, spawn_key=(j,))``, of
uniforms: two per step (the coordinate, ``floor(d u)``, and the point on the chord), drawn
:data:`BLOCK` steps at a time.  NumPy fills them in sequence, so a chain depends only on the
seed, its number and the polytope: not on the process or the worker that runs it, nor on how
its steps are split into calls of :func:`advance`.  The slacks ``h_z - g_z z`` are updated
step by step and recomputed from ``z`` whenever the step count is a multiple of
:data:`BLOCK` (and checked: a point outside the polytope beyond rounding is an internal
error).

A chain starts at ``START_PULL v``, ``v`` the vertex that minimises a random linear cost
(HiGHS) in the frame, whose origin is the ellipsoid's centre: interior points spread over the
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

from mumodel.numeric.errors import InternalError
from mumodel.numeric.sampling.measure import START_PULL
from mumodel.numeric.sampling.polytope import Chart

__all__ = ["BLOCK", "START_PULL", "ChainState", "advance", "generator", "start", "warm_up"]

Array = NDArray[np.float64]

BLOCK = 512
"""Steps whose random numbers are drawn at once (fixed: part of a chain's definition)."""


_CHUNK = 64
"""Steps whose rows of ``g_z`` are gathered at once (``3 * _CHUNK`` rows per chain in memory;
the draws do not depend on it)."""

_OUTSIDE = 1e-9
"""Largest slack below zero (relative to the largest right side) that counts as rounding."""


def generator(seed: int, chain: int) -> np.random.Generator:
    """The random stream of chain ``chain``."""
    return np.random.Generator(np.random.SFC64(np.random.SeedSequence(seed, spawn_key=(chain,))))


@dataclass(frozen=True)
class ChainState:
    """Where a chain is: its point ``z`` in the rounded frame and slacks ``h_z - g_z z``, its
    stream's state, its steps so far and its first point (in the chart's ``y``)."""

    z: Array
    slack: Array
    rng: Mapping[str, Any]
    steps: int
    start: Array


def start(ch: Chart, seed: int, chain: int) -> ChainState:
    """Chain ``chain``'s first point (see the module docstring)."""
    rng = generator(seed, chain)
    fr = ch.frame
    d = ch.dimension
    if d == 0:
        z = np.zeros(0)
        return ChainState(z, fr.h.copy(), rng.bit_generator.state, 0, z)
    cost = rng.standard_normal(d)
    res = linprog(cost, A_ub=fr.g, b_ub=fr.h, bounds=[(None, None)] * d, method="highs")
    if res.status != 0:
        raise InternalError(f"internal error: starting vertex of chain {chain}: {res.message}")
    z0 = START_PULL * np.asarray(res.x, dtype=np.float64)
    if np.any(fr.g @ z0 >= fr.h):  # the vertex's rounding put it outside: the centre side
        z0 = 0.5 * z0
    return ChainState(z0, fr.h - fr.g @ z0, rng.bit_generator.state, 0, fr.point(z0))


def _columns(ch: Chart) -> tuple[Array, Array, Array]:
    """``(g_z^T, 1/g_z^T where > 0 else NaN, 1/g_z^T where < 0 else NaN)``, one row per
    coordinate: a step along ``e_k`` reads row ``k``."""
    gt = np.ascontiguousarray(ch.frame.g.T)
    inv = np.divide(1.0, gt, out=np.full_like(gt, np.nan), where=gt != 0)
    return gt, np.where(gt > 0, inv, np.nan), np.where(gt < 0, inv, np.nan)


def _run(
    ch: Chart, states: Sequence[ChainState], steps: int, thin: int
) -> tuple[list[ChainState], Array]:
    """``steps`` steps of every chain of ``states`` (in lockstep: their step counts must be
    equal); the states (in the chart's ``y``) at step counts divisible by ``thin``,
    ``(chains, recorded, d)``.

    The chains are stepped together (one NumPy operation per step for all of them), but each
    chain's arithmetic is its own: elementwise updates, exact minima and products of one
    chain's vector (never of the stacked chains, whose BLAS kernel may depend on how many
    there are), so a chain gives the same numbers, bit for bit, alone or in any group.
    """
    d, c = ch.dimension, len(states)
    fr = ch.frame
    n0 = states[0].steps if states else 0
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
    gt, inv_hi, inv_lo = _columns(ch)
    z = np.stack([st.z for st in states])
    s = np.stack([st.slack for st in states])
    flat_z = z.reshape(-1)  # a view: chain i's coordinate k is flat_z[i * d + k]
    offsets = np.arange(c) * d
    k, n = 0, n0
    fmin, fmax = np.fmin.reduce, np.fmax.reduce
    scale = max(1.0, float(np.abs(fr.h).max(initial=0.0)))
    prod = np.empty_like(s)
    while n < n0 + steps:
        if n % BLOCK == 0:
            s = np.stack([fr.h - fr.g @ z[i] for i in range(c)])  # per chain: see below
            if not bool(np.isfinite(s).all()) or float(s.min()) < -_OUTSIDE * scale:
                raise InternalError("internal error: hit-and-run left the polytope")
            np.maximum(s, 0.0, out=s)  # rounding: a point on a face stays on it, never past
        m = min(BLOCK - n % BLOCK, n0 + steps - n)
        u = np.stack([rngs[i].random((m, 2)) for i in range(c)], axis=1)  # (m, c, 2)
        ks = np.minimum((u[..., 0] * d).astype(np.intp), d - 1)
        where = u[..., 1]  # (m, c): the point on each step's chord
        for j0 in range(0, m, _CHUNK):
            # the rows every step of the chunk reads, gathered at once (steps, c, r): the same
            # numbers as gathered step by step, fewer NumPy calls per step
            part = ks[j0 : j0 + _CHUNK]
            his, los, cols, at = inv_hi[part], inv_lo[part], gt[part], part + offsets
            for j in range(part.shape[0]):
                # the chord's ends: the smallest s/g over the rows the step approaches
                # (g > 0) and the largest over the others; NaN marks the rows left out,
                # which fmin and fmax skip
                t_hi = fmin(np.multiply(s, his[j], out=prod), axis=1)
                t_lo = fmax(np.multiply(s, los[j], out=prod), axis=1)
                t = t_lo + (t_hi - t_lo) * where[j0 + j]
                flat_z[at[j]] += t
                s -= np.multiply(t[:, None], cols[j], out=prod)
                if (n + j0 + j + 1) % thin == 0:
                    for i in range(c):
                        out[i, k] = fr.point(z[i])
                    k += 1
        n += m
    if k != recorded:  # pragma: no cover - the count above is exact
        raise InternalError("internal error: hit-and-run recorded a wrong number of states")
    new = [
        replace(st, z=z[i].copy(), slack=s[i].copy(), rng=rngs[i].bit_generator.state, steps=n)
        for i, st in enumerate(states)
    ]
    return new, out


def warm_up(ch: Chart, states: Sequence[ChainState], steps: int) -> list[ChainState]:
    """Run ``steps`` steps of every chain and forget them: the chains leave their starts."""
    out, _ = _run(ch, states, steps, max(steps, 1) + 1)
    return out


def advance(
    ch: Chart, states: Sequence[ChainState], draws: int, thin: int
) -> tuple[list[ChainState], Array]:
    """The next ``draws`` recorded states of every chain (``draws * thin`` steps, in lockstep)
    and the states after them: ``(states, (chains, draws, d))``."""
    n0 = states[0].steps if states else 0
    steps = draws * thin - n0 % thin if n0 % thin else draws * thin
    return _run(ch, states, steps, thin)
