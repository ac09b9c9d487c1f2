"""Envelopes on a contact network: the minimum and maximum of linear quantities of the forces.

A quantity is a linear function ``q @ x`` of the unknowns ``x = (N, T)``
(:mod:`mumodel.numeric.network.statics`): a contact's normal force, a boundary's load (the sum
of its contacts' normal forces; the floor's is the apparent mass), or any user vector.  Each
extreme is a linear programme over the same polyhedron, solved by
:class:`~mumodel.numeric.envelope_lp.Programmes` (HiGHS, warm-started between quantities,
every optimum checked against every constraint), in units of the packing's load, with every
normal force capped at :data:`~mumodel.numeric.envelope.CAP_FACTOR` times the load, as for the
column:

* a maximum is ``unbounded`` exactly when a ray exists: a configuration of the unloaded
  packing (no weight, pistons at zero) in the cones with ``q @ x > 0`` (a linear programme on
  the recession cone, ``q @ x <= 1``: its optimum is 0 or 1);
* a maximum that needs a force at the cap without a ray is ``at_least`` (a checked value);
* an empty polyhedron is refused (:class:`~mumodel.numeric.errors.InadmissibleError`),
  naming the first grain (from the top) that cannot be held by its own contacts, where one
  exists.

Examples
--------
>>> from mumodel.numeric.network.packing import Boundary, Network
>>> floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
>>> net = Network.build([(0.0, 1.0, 1.0, 2.0)], [floor], [(0, -1)])
>>> env = network_envelope(network_system(net), [boundary_load(net, 0)])
>>> env.lower.tolist(), env.upper.tolist(), env.status_max
([2.0], [2.0], ('optimal',))
>>> env.witness_min.tolist()  # N and T of the one contact at the minimum
[[2.0, 0.0]]
"""

from __future__ import annotations

import contextlib
import itertools
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linprog
from scipy.sparse import csr_matrix, hstack, identity, vstack

from mumodel.numeric.envelope import CAP_FACTOR
from mumodel.numeric.envelope_lp import Programmes
from mumodel.numeric.errors import InadmissibleError
from mumodel.numeric.network.packing import Boundary, Network
from mumodel.numeric.network.statics import NetworkSystem, network_system
from mumodel.numeric.pool import process_pool, result, run

__all__ = [
    "NetworkEnvelope",
    "Quantity",
    "boundary_load",
    "contact_normal",
    "floor_boundary",
    "network_envelope",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Quantity:
    """A linear quantity ``cost @ x`` of the forces, with a name for reports."""

    name: str
    cost: Array


def contact_normal(net: Network, k: int) -> Quantity:
    """The normal force of contact ``k``."""
    cost = np.zeros(2 * net.contacts)
    cost[k] = 1.0
    return Quantity(f"N {net.contact_name(k)}", cost)


def boundary_load(net: Network, b: int) -> Quantity:
    """The load on boundary ``b``: the sum of its contacts' normal forces (for a floor, the
    apparent mass)."""
    cost = np.zeros(2 * net.contacts)
    cost[net.boundary_contacts(b)] = 1.0
    name = net.boundaries[b].name or f"boundary {b}"
    return Quantity(f"load on {name}", cost)


def floor_boundary(net: Network) -> int:
    """The fixed boundary whose inward normal points most nearly up (the floor)."""
    fixed = [b for b, bd in enumerate(net.boundaries) if bd.load is None]
    if not fixed:
        raise InadmissibleError("the packing has no fixed boundary to call a floor")
    return max(fixed, key=lambda b: net.boundaries[b].normal[1])


@dataclass(frozen=True)
class NetworkEnvelope:
    """Minimum and maximum of every quantity (g; NaN where unbounded) and their statuses.

    ``witness_min[q]`` and ``witness_max[q]`` are force configurations ``x = (N, T)`` (g)
    attaining quantity ``q``'s minimum and maximum (each checked against every constraint);
    a row of NaN where the maximum is unbounded.
    """

    quantities: tuple[Quantity, ...]
    lower: Array
    upper: Array
    status_min: tuple[str, ...]
    status_max: tuple[str, ...]
    residual: float
    witness_min: Array
    witness_max: Array

    def as_rows(self) -> list[dict[str, Any]]:
        """One JSON-friendly row per quantity."""

        def val(v: float) -> float | None:
            return float(v) if np.isfinite(v) else None

        return [
            {
                "quantity": q.name,
                "min": val(lo),
                "max": val(hi),
                "status_min": smin,
                "status_max": smax,
            }
            for q, lo, hi, smin, smax in zip(
                self.quantities,
                self.lower,
                self.upper,
                self.status_min,
                self.status_max,
                strict=True,
            )
        ]


def _has_ray(sys_: NetworkSystem, cost: Array) -> bool:
    """Whether the recession cone holds a direction with ``cost @ x > 0`` (see above)."""
    a_ub = vstack([sys_.a_ub, csr_matrix(cost[None, :])]).tocsr()
    b_ub = np.r_[np.zeros(sys_.a_ub.shape[0]), 1.0]
    bounds = [
        (0.0 if np.isfinite(lo) else None, 0.0 if np.isfinite(hi) else None)
        for lo, hi in zip(sys_.lower, sys_.upper, strict=True)
    ]
    res = linprog(-cost, A_ub=a_ub, b_ub=b_ub, A_eq=sys_.a_eq,
                  b_eq=np.zeros(sys_.a_eq.shape[0]), bounds=bounds, method="highs")  # fmt: skip
    return bool(res.status == 0 and -float(res.fun) > 0.5)


def _first_unheld(net: Network, torque: bool) -> int | None:
    """The first grain, from the top, whose own contacts cannot balance it (forces on its
    contacts free in their cones, the other bodies ignored), or None."""
    for g in np.argsort(-net.xy[:, 1], kind="stable"):
        ks = np.flatnonzero((net.pair[:, 0] == g) | (net.pair[:, 1] == g))
        pair = net.pair[ks].copy()
        other = np.where(pair[:, 0] == g, pair[:, 1], pair[:, 0])
        # each contact seen from g, the other body as a fixed boundary along the same normal
        normals = net.normals()[ks] * np.where(pair[:, 0] == g, 1.0, -1.0)[:, None]
        sense = net.sense[ks] * np.where(pair[:, 0] == g, 1, -1)
        bounds = []
        for k, n in enumerate(normals):
            b = net.boundaries[-1 - int(other[k])] if other[k] < 0 else None
            load = b.load if b is not None else None
            bounds.append(Boundary((0.0, 0.0), tuple(-n), float(net.mu[ks[k]]), load))
        one = Network(net.xy[[g]], net.radius[[g]], net.mass[[g]], tuple(bounds),
                      np.c_[np.zeros(ks.size, dtype=np.intp), -1 - np.arange(ks.size)],
                      net.mu[ks], sense)  # fmt: skip
        s = network_system(one, torque)
        res = linprog(np.zeros(s.size), A_ub=s.a_ub, b_ub=s.b_ub, A_eq=s.a_eq, b_eq=s.b_eq,
                      bounds=list(zip(s.lower, s.upper, strict=True)), method="highs")  # fmt: skip
        if res.status == 2:
            return int(g)
    return None


_NEAR_CAP = 1e-6
"""A normal force within this fraction of the cap counts as at the cap."""
_SETTLE = 1e-9
"""Relative slack of an optimum kept while a second programme moves the forces off the cap."""


def _columns(sys_: NetworkSystem, quantities: Sequence[Quantity]) -> tuple[Programmes, list[int]]:
    """One HiGHS model over ``(N, T, q)``: a quantity that is one unknown is read from its
    column; any other gets a column ``q_j`` with the row ``q_j - cost_j @ x = 0``, so that
    every objective, and every bound the second stage puts on it, is one column's."""
    net = sys_.network
    n = sys_.size
    cols: list[int] = []
    extra: list[Array] = []
    for q in quantities:
        nz = np.flatnonzero(q.cost)
        if nz.size == 1 and q.cost[nz[0]] == 1.0:
            cols.append(int(nz[0]))
        else:
            cols.append(n + len(extra))
            extra.append(q.cost)
    m = len(extra)
    scale = max(net.load(), 1e-300)
    a_eq = sys_.a_eq
    b_eq = sys_.b_eq / scale
    a_ub = sys_.a_ub
    if m:
        link = hstack([csr_matrix(-np.asarray(extra)), identity(m, format="csr")])
        a_eq = vstack([hstack([a_eq, csr_matrix((a_eq.shape[0], m))]), link]).tocsr()
        b_eq = np.r_[b_eq, np.zeros(m)]
        a_ub = hstack([a_ub, csr_matrix((a_ub.shape[0], m))]).tocsr()
    upper = np.r_[sys_.upper, np.full(m, np.inf)]
    upper[: net.contacts] = np.minimum(upper[: net.contacts], CAP_FACTOR)
    lower = np.r_[sys_.lower, np.full(m, -np.inf)]
    lp = Programmes(a_eq, b_eq, a_ub, np.zeros(a_ub.shape[0]), lower, upper)
    return lp, cols


def _at_cap(x: Array, contacts: int) -> bool:
    return bool(np.any(x[:contacts] >= CAP_FACTOR * (1 - _NEAR_CAP)))


def _extreme(
    lp: Programmes, col: int, sense: float, contacts: int, what: str
) -> tuple[str, Array, float]:
    """``(status, checked optimum, its violation)``: ``optimal``, ``beyond`` (a force stays at
    the cap) or ``infeasible``.  An optimum with a force at the cap is re-examined: a second
    programme keeps the quantity within :data:`_SETTLE` of it and minimises the sum of the
    normal forces; if that moves every force off the cap, the optimum is the uncapped one."""
    sol = lp.solve(col, sense)
    if sol.status == "infeasible":
        return "infeasible", sol.x, 0.0
    x = sol.x
    if not _at_cap(x, contacts):
        return "optimal", x, sol.violation
    value = float(x[col])
    if col < contacts and value >= CAP_FACTOR * (1 - _NEAR_CAP):
        return "beyond", x, sol.violation
    slack = _SETTLE * max(abs(value), 1.0)
    lo, hi = float(lp.lower[col]), float(lp.upper[col])
    if sense > 0:
        lp.set_bounds(col, lo, min(value + slack, hi))
    else:
        lp.set_bounds(col, max(value - slack, lo), hi)
    cost = np.zeros(lp.size)
    cost[:contacts] = 1.0
    try:
        settled = lp.solve_cost(cost, f"{what}, away from the cap")
    finally:
        lp.set_bounds(col, lo, hi)
    if settled.status == "optimal" and not _at_cap(settled.x, contacts):
        return "optimal", x, sol.violation
    return "beyond", x, sol.violation


def network_envelope(
    sys_: NetworkSystem,
    quantities: Sequence[Quantity],
    progress: Callable[[int], object] | None = None,
    workers: int = 1,
    executor: Executor | None = None,
) -> NetworkEnvelope:
    """The envelope of every quantity over the admissible forces of ``sys_``.

    With ``workers > 1`` the quantities are split into that many contiguous parts, each swept
    by its own warm-started model: the first here, the others on ``executor`` (a process pool
    of ``workers - 1`` when none is given, :mod:`mumodel.numeric.pool`).  Each optimum is
    checked wherever it is found, so the result does not depend on the split but for which
    optimal configuration a witness is.

    Raises
    ------
    InadmissibleError
        No force configuration holds the packing under its load.
    """
    qs = list(quantities)
    w = max(1, min(int(workers), len(qs)))
    if w == 1:
        return _sweep(sys_, qs, progress)
    bounds = np.linspace(0, len(qs), w + 1).round().astype(int)
    parts = [qs[a:b] for a, b in itertools.pairwise(bounds)]
    with contextlib.ExitStack() as stack:
        if executor is None:
            executor = stack.enter_context(process_pool(w - 1))
        tasks = [run(executor, "network envelope", _sweep, sys_, part) for part in parts[1:]]
        done = [_sweep(sys_, parts[0], progress)]
        for task, part in zip(tasks, parts[1:], strict=True):
            done.append(result(task, "network envelope"))
            if progress is not None:
                progress(len(part))
    return NetworkEnvelope(
        tuple(qs), np.concatenate([e.lower for e in done]),
        np.concatenate([e.upper for e in done]),
        tuple(s for e in done for s in e.status_min), tuple(s for e in done for s in e.status_max),
        max(e.residual for e in done), np.concatenate([e.witness_min for e in done]),
        np.concatenate([e.witness_max for e in done]),
    )  # fmt: skip


def _sweep(
    sys_: NetworkSystem,
    quantities: Sequence[Quantity],
    progress: Callable[[int], object] | None = None,
) -> NetworkEnvelope:
    """The envelope of ``quantities`` by one model, warm-started from one to the next."""
    net = sys_.network
    scale = max(net.load(), 1e-300)
    lp, cols = _columns(sys_, quantities)
    lo, hi, smin, smax = [], [], [], []
    wmin: list[Array] = []
    wmax: list[Array] = []
    worst = 0.0
    for q, col in zip(quantities, cols, strict=True):
        for sense in (1.0, -1.0):
            what = f"{'min' if sense > 0 else 'max'} of {q.name}"
            status, x, viol = _extreme(lp, col, sense, net.contacts, what)
            if status == "infeasible":
                g = _first_unheld(net, sys_.torque)
                where = (
                    "" if g is None else f": grain {int(net.ids[g])} cannot be held by its contacts"
                )
                raise InadmissibleError(
                    f"no admissible force configuration holds the packing under its load{where}"
                )
            worst = max(worst, viol)
            value = float(x[col]) * scale
            forces = np.asarray(x[: sys_.size], dtype=np.float64) * scale
            if sense > 0:
                lo.append(value)
                smin.append("at_most" if status == "beyond" else "optimal")
                wmin.append(forces)
            elif status == "beyond" and _has_ray(sys_, q.cost):
                hi.append(float("nan"))
                smax.append("unbounded")
                wmax.append(np.full(sys_.size, np.nan))
            else:
                hi.append(value)
                smax.append("at_least" if status == "beyond" else "optimal")
                wmax.append(forces)
        if progress is not None:
            progress(1)
    shape = (len(quantities), sys_.size)
    return NetworkEnvelope(
        tuple(quantities), np.array(lo), np.array(hi), tuple(smin), tuple(smax), worst,
        np.asarray(wmin, dtype=np.float64).reshape(shape),
        np.asarray(wmax, dtype=np.float64).reshape(shape),
    )  # fmt: skip
