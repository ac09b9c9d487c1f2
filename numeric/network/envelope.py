"""Envelopes on a contact network: the minimum and maximum of linear quantities of the forces.

A quantity is a linear function ``q @ x`` of the unknowns ``x = (N, T)``
(:mod:`mumodel.numeric.network.statics`): a contact's normal force, a boundary's load (the sum
of its contacts' normal forces; the floor's is the apparent mass), a grain's total contact
force (the sum of its contacts' normal forces), or any user vector.  Each
extreme is a linear programme over the same polyhedron, solved by
:class:`~mumodel.numeric.envelope_lp.Programmes` (HiGHS, warm-started between quantities,
every optimum checked against every constraint), in units of the packing's load, with every
normal force capped at :data:`~mumodel.numeric.limits.CAP_FACTOR` times the load, as for the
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
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linprog
from scipy.sparse import bmat, csr_matrix, diags, hstack, identity, vstack

from mumodel.numeric.envelope import finite_or_none
from mumodel.numeric.envelope_lp import TOLERANCE, Checker, Programmes, extreme
from mumodel.numeric.errors import InadmissibleError, ParameterError, check_int, real_array
from mumodel.numeric.frozen import FrozenArrays
from mumodel.numeric.limits import CAP_FACTOR, RANGES
from mumodel.numeric.network.packing import Boundary, Network
from mumodel.numeric.network.statics import (
    NetworkSystem,
    idle_piston,
    network_system,
    require_resolvable,
)
from mumodel.numeric.pool import MAX_WORKERS, check_executor, process_pool, result, run

__all__ = [
    "NetworkEnvelope",
    "Quantity",
    "boundary_load",
    "contact_normal",
    "floor_boundary",
    "grain_total",
    "network_envelope",
]

Array = NDArray[np.float64]
T = TypeVar("T")


@dataclass(frozen=True)
class Quantity:
    """A linear quantity ``cost @ x`` of the forces, with a name for reports."""

    name: str
    cost: Array

    def __repr__(self) -> str:  # the cost vector is as long as the unknowns
        return f"Quantity({self.name!r})"


def _normals(net: Network, contacts: int | NDArray[np.intp], name: str) -> Quantity:
    """The sum of the normal forces of ``contacts``."""
    cost = np.zeros(2 * net.contacts)
    cost[contacts] = 1.0
    return Quantity(name, cost)


def _bounds_of(sys_: NetworkSystem, cost: Array) -> tuple[float, float]:
    """The range of ``cost @ x`` that the bounds on ``x`` alone allow (the balances only
    narrow it): ``[0, inf)`` for a sum of normal forces."""
    c = np.zeros(sys_.size)
    c[: cost.size] = cost
    on = c != 0
    low = np.where(c > 0, sys_.lower, sys_.upper)[on] * c[on]  # finite or -inf
    high = np.where(c > 0, sys_.upper, sys_.lower)[on] * c[on]  # finite or +inf
    return float(low.sum()), float(high.sum())


def _index(name: str, value: object, size: int, what: str) -> int:
    """``value`` as an index in ``[0, size)`` (not counted from the end), else a
    :class:`ParameterError` naming ``name``."""
    if size == 0:
        raise ParameterError(f"{name}: the network has no {what}")
    return check_int(name, value, 0, size - 1)


def contact_normal(net: Network, k: int) -> Quantity:
    """The normal force of contact ``k`` (an index in ``[0, net.contacts)``)."""
    k = _index("k", k, net.contacts, "contacts")
    return _normals(net, k, f"N {net.contact_name(k)}")


def boundary_load(net: Network, b: int) -> Quantity:
    """The load on boundary ``b``: the sum of its contacts' normal forces (for a floor, the
    apparent mass); ``b`` an index in ``[0, len(net.boundaries))``."""
    b = _index("b", b, len(net.boundaries), "boundaries")
    return _normals(net, net.boundary_contacts(b), f"load on {net.boundary_name(b)}")


def grain_total(net: Network, g: int) -> Quantity:
    """The total contact force on grain ``g`` (an index): the sum of its contacts' normal
    forces.  It is linear in the forces, unlike the magnitudes of the contact forces, and
    ``radius / area`` times it is the trace of the grain's mean (Love-Weber) stress, because a
    disk's tangential forces are perpendicular to its branch vectors."""
    g = _index("g", g, net.grains, "grains")
    return _normals(net, net.grain_contacts(g), f"total N on grain {int(net.ids[g])}")


def floor_boundary(net: Network) -> int:
    """The fixed boundary whose inward normal points most nearly up (the floor)."""
    fixed = [b for b, bd in enumerate(net.boundaries) if bd.load is None]
    if not fixed:
        raise InadmissibleError("the packing has no fixed boundary to call a floor")
    return max(fixed, key=lambda b: net.boundaries[b].normal[1])


@dataclass(frozen=True)
class NetworkEnvelope(FrozenArrays):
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

    def __repr__(self) -> str:  # a notebook shows a few rows, not every witness
        rows = [f"{q.name}: [{lo:.6g}, {hi:.6g}]" for q, lo, hi in
                zip(self.quantities[:4], self.lower, self.upper, strict=False)]  # fmt: skip
        more = f", ... ({len(self.quantities)} quantities)" if len(self.quantities) > 4 else ""
        return f"NetworkEnvelope({'; '.join(rows)}{more})"

    def as_rows(self) -> list[dict[str, Any]]:
        """One JSON-friendly row per quantity."""

        return [
            {
                "quantity": q.name,
                "min": finite_or_none(lo),
                "max": finite_or_none(hi),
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


def _checked(quantities: Sequence[Quantity], sys_: NetworkSystem) -> list[Quantity]:
    """``quantities`` as a list, each cost a finite vector over the forces ``(N, T)`` (or
    over all the unknowns, couples included), else a :class:`ParameterError` naming it."""
    qs = list(quantities)
    if not qs:
        raise ParameterError("quantities must list at least one quantity")
    forces = 2 * sys_.network.contacts
    for q in qs:
        cost = np.asarray(q.cost)
        if cost.ndim != 1 or cost.size not in (forces, sys_.size) or not real_array(cost):
            couples = f", or {sys_.size} with the couples" if sys_.size > forces else ""
            raise ParameterError(
                f"quantity {q.name!r}: cost must be a vector of {forces} real numbers (N and T "
                f"of every contact{couples}; got shape {cost.shape})"
            )
        if not np.all(np.isfinite(cost)):
            raise ParameterError(f"quantity {q.name!r}: cost must be finite (it holds NaN or inf)")
    return qs


def _padded(cost: Array, sys_: NetworkSystem) -> Array:
    """A quantity's cost over ``(N, T)`` extended by zeros to the couples, if any."""
    return np.asarray(np.r_[cost, np.zeros(sys_.size - cost.size)], dtype=np.float64)


def _has_ray(sys_: NetworkSystem, cost: Array) -> bool:
    """Whether the recession cone holds a direction with ``cost @ x > 0`` (see above).

    The direction HiGHS returns is checked against every constraint of the cone to the
    envelope's relative tolerance: a wedge whose forces grow by a constant factor per grain
    passes HiGHS's absolute tolerance as a "ray" whose far end is below it, and is not one.
    """
    cost = _padded(cost, sys_)
    a_ub = vstack([sys_.a_ub, csr_matrix(cost[None, :])]).tocsr()
    b_ub = np.r_[np.zeros(sys_.a_ub.shape[0]), 1.0]
    lower = np.where(np.isfinite(sys_.lower), 0.0, -np.inf)
    upper = np.where(np.isfinite(sys_.upper), 0.0, np.inf)
    bounds = list(zip(lower, upper, strict=True))
    zero = np.zeros(sys_.a_eq.shape[0])
    res = linprog(-cost, A_ub=a_ub, b_ub=b_ub, A_eq=sys_.a_eq, b_eq=zero, bounds=bounds,
                  method="highs", options={"primal_feasibility_tolerance": 1e-10})  # fmt: skip
    if not (res.status == 0 and -float(res.fun) > 0.5):
        return False
    check = Checker(sys_.a_eq, zero, sys_.a_ub, sys_.b_ub, lower, upper)
    return check(np.asarray(res.x, dtype=np.float64)) <= TOLERANCE


def unheld(sys_: NetworkSystem) -> str:
    """Why no admissible force configuration holds the packing of ``sys_``: an idle piston,
    else the first grain from the top that its own contacts cannot balance, else no reason
    (the message of an envelope or a sample of an empty admissible set)."""
    net = sys_.network
    why = idle_piston(net)
    if why is None and (g := _first_unheld(net, sys_.torque, sys_.rolling)) is not None:
        why = f"grain {int(net.ids[g])} cannot be held by its contacts"
    where = "" if why is None else f": {why}"
    return f"no admissible force configuration holds the packing under its load{where}"


def _first_unheld(net: Network, torque: bool, rolling: Array | None) -> int | None:
    """The first grain, from the top, whose own contacts cannot balance it (forces on its
    contacts free in their cones, the other bodies ignored), or None."""
    for g in np.argsort(-net.xy[:, 1], kind="stable"):
        ks = np.flatnonzero((net.pair[:, 0] == g) | (net.pair[:, 1] == g))
        if ks.size == 0:  # nothing holds its weight
            return int(g)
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
                      net.mu[ks], sense, net.ids[[g]])  # fmt: skip
        s = network_system(one, torque, None if rolling is None else rolling[ks])
        res = linprog(np.zeros(s.size), A_ub=s.a_ub, b_ub=s.b_ub, A_eq=s.a_eq, b_eq=s.b_eq,
                      bounds=list(zip(s.lower, s.upper, strict=True)), method="highs")  # fmt: skip
        if res.status == 2:
            return int(g)
    return None


INTERIOR_CONTACTS = 8000
"""Networks from this many contacts solve every programme by the interior point without
crossover (:class:`~mumodel.numeric.envelope_lp.Programmes`): measured on poured packings,
the crossover to a vertex took 1 s at 3357 contacts and 270 s at 16 747, where the interior
point alone takes 20 s; below, the crossover's basis warm-starts the next programmes."""


def _cone_coordinates(sys_: NetworkSystem) -> tuple[csr_matrix, Array]:
    """``x = M y`` over ``y >= 0``: each contact's cone as the cone over its corners.

    A contact's admissible ``(N, T)`` (``(N, T, K)`` with rolling) form the cone ``N >= 0``,
    ``t_lo N <= T <= t_hi N`` (``t = -mu, mu``, or ``0, mu`` where ``T >= 0`` is imposed,
    ``-mu, 0`` where ``T <= 0`` is), and ``|K| <= R N``: the cone over the corners ``(1, t,
    k)`` of its cross-section, ``t`` in ``{t_hi, t_lo}`` and ``k`` in ``{-R, R}``.  Block ``c``
    of ``y`` holds every contact's weight on corner ``c``: ``N = sum_c y_c``, ``T = sum_c t_c
    y_c``, ``K = sum_c k_c y_c``, and each cone is exactly the image of ``y >= 0``.  A corner
    that repeats an earlier one (``mu = 0``, ``R = 0``) is fixed at 0.  Returns ``(M,
    caps)``: the caps ``y_c <= CAP`` (:data:`~mumodel.numeric.limits.CAP_FACTOR` times the
    load) hold every configuration with ``N <= CAP`` and keep every normal force below the
    number of corners times ``CAP``; a point with no ``y`` at its cap is an optimum without
    caps.

    In these coordinates the programme has equality rows only: HiGHS's simplex and interior
    point need no slack rows for the cone inequalities (measured at 2000 grains: the
    interior point twice as fast, the simplex three times)."""
    net = sys_.network
    C = net.contacts
    t_hi = np.where(net.sense >= 0, net.mu, 0.0)
    t_lo = np.where(net.sense <= 0, -net.mu, 0.0)
    rolling = sys_.rolling is not None
    r = sys_.rolling if sys_.rolling is not None else np.zeros(C)
    corners = [(t_hi, r), (t_lo, r)] + ([(t_hi, -r), (t_lo, -r)] if rolling else [])
    eye = identity(C, format="csr")
    blocks, caps = [], []
    for c, (t, k) in enumerate(corners):
        blocks.append(vstack([eye, diags(t)] + ([diags(k)] if rolling else [])))
        repeat = np.zeros(C, dtype=bool)
        for t0, k0 in corners[:c]:
            repeat |= (t == t0) & (k == k0)
        caps.append(np.where(repeat, 0.0, CAP_FACTOR))
    m = hstack(blocks, format="csr")
    m.eliminate_zeros()
    return m, np.concatenate(caps)


@dataclass(frozen=True)
class _Model:
    """The programme over ``(y, q)``: ``y`` the cone coordinates, ``q`` one column per
    quantity with the row ``q_j - cost_j @ M y = 0``, so that every objective, and every
    bound the second stage puts on it, is one column's."""

    lp: Programmes
    m: csr_matrix
    first: int
    check: Checker

    def forces(self, y: Array) -> Array:
        """``x = (N, T)`` of the programme's point ``y`` (in units of the load)."""
        return np.asarray(self.m @ y[: self.first], dtype=np.float64)


def _model(sys_: NetworkSystem, quantities: Sequence[Quantity]) -> _Model:
    net = sys_.network
    m, caps = _cone_coordinates(sys_)
    n = m.shape[1]
    k = len(quantities)
    scale = max(net.load(), 1e-300)
    costs = csr_matrix(np.asarray([_padded(q.cost, sys_) for q in quantities]).reshape(k, -1)) @ m
    a_eq = bmat([[sys_.a_eq @ m, None], [-costs, identity(k)]], format="csr")
    b_eq = np.r_[sys_.b_eq / scale, np.zeros(k)]
    lower = np.r_[np.zeros(n), np.full(k, -np.inf)]
    upper = np.r_[caps, np.full(k, np.inf)]
    cold = "interior" if net.contacts >= INTERIOR_CONTACTS else "ipm"
    lp = Programmes(a_eq, b_eq, csr_matrix((0, n + k)), np.zeros(0), lower, upper, cold=cold,
                    pricing="devex")  # fmt: skip
    capped_n = sys_.upper.copy()
    corners = m.shape[1] // net.contacts if net.contacts else 1
    capped_n[: net.contacts] = np.minimum(capped_n[: net.contacts], corners * CAP_FACTOR)
    check = Checker(sys_.a_eq, sys_.b_eq / scale, sys_.a_ub, sys_.b_ub, sys_.lower, capped_n)
    return _Model(lp, m, n, check)


BLOCKS = 2 * MAX_WORKERS
"""The quantities are swept in this many contiguous blocks (fewer where there are fewer
quantities), each by its own model started cold, whatever the number of workers: a
warm-started optimum depends on the programmes before it, so this is what makes the
envelope, witnesses and last digits included, the same for every ``workers`` and executor.
It is also faster, each block's model holding only its own quantities' columns: every
contact's envelope of 500 poured grains (828 contacts, ``--torque``) took 21.5 s on one
worker where one model for all took 29.9 s, and 15.4 s on two where two took 16.7 s."""


def network_envelope(
    sys_: NetworkSystem,
    quantities: Sequence[Quantity],
    progress: Callable[[int], object] | None = None,
    workers: int = 1,
    executor: Executor | None = None,
) -> NetworkEnvelope:
    """The envelope of every quantity over the admissible forces of ``sys_``.

    The quantities are swept in :data:`BLOCKS` fixed blocks, and with ``workers > 1`` the
    blocks are split into that many contiguous groups: the first swept here, the others on
    ``executor`` (a process pool of ``workers - 1`` when none is given,
    :mod:`mumodel.numeric.pool`).  The result is the same bits for any ``workers`` and any
    executor.

    Raises
    ------
    InadmissibleError
        No force configuration holds the packing under its load.
    DataError
        Loads the programmes do not resolve (:func:`~.statics.require_resolvable`).
    ParameterError
        ``workers`` is not an integer from 1 to :data:`~mumodel.numeric.limits.WORKERS_MAX`.
    """
    check_executor(executor)
    workers = int(RANGES["sample"]["workers"].check("workers", workers))
    require_resolvable(sys_.network)
    qs = _checked(quantities, sys_)
    blocks = _split(qs, BLOCKS)
    if len(blocks) <= 1:
        return _sweep(sys_, qs, progress)
    groups = _split(blocks, workers)
    with contextlib.ExitStack() as stack:
        if len(groups) > 1 and executor is None:
            executor = stack.enter_context(process_pool(len(groups) - 1))
        tasks = [run(executor, "network envelope", _sweeps, sys_, g) for g in groups[1:]]
        done = _sweeps(sys_, groups[0], progress)
        for task, group in zip(tasks, groups[1:], strict=True):
            done += result(task, "network envelope")
            if progress is not None:
                progress(sum(len(b) for b in group))
    return NetworkEnvelope(
        tuple(qs), np.concatenate([e.lower for e in done]),
        np.concatenate([e.upper for e in done]),
        tuple(s for e in done for s in e.status_min), tuple(s for e in done for s in e.status_max),
        max(e.residual for e in done), np.concatenate([e.witness_min for e in done]),
        np.concatenate([e.witness_max for e in done]),
    )  # fmt: skip


def _split(items: list[T], parts: int) -> list[list[T]]:
    """``items`` in ``min(parts, len(items))`` contiguous parts of near-equal length."""
    edges = np.linspace(0, len(items), min(parts, len(items)) + 1).round().astype(int)
    return [items[a:b] for a, b in itertools.pairwise(edges)]


def _sweeps(
    sys_: NetworkSystem,
    blocks: Sequence[Sequence[Quantity]],
    progress: Callable[[int], object] | None = None,
) -> list[NetworkEnvelope]:
    """The envelope of each block, each by its own model (:func:`_sweep`)."""
    return [_sweep(sys_, block, progress) for block in blocks]


def _sweep(
    sys_: NetworkSystem,
    quantities: Sequence[Quantity],
    progress: Callable[[int], object] | None = None,
) -> NetworkEnvelope:
    """The envelope of ``quantities`` by one model, warm-started from one to the next."""
    net = sys_.network
    scale = max(net.load(), 1e-300)
    model = _model(sys_, quantities)
    lp = model.lp
    capped = np.flatnonzero(lp.upper[: model.first] > 0)  # a side fixed at 0 has no cap
    settle = np.r_[np.ones(model.first), np.zeros(len(quantities))]  # the sum of the N
    lo, hi, smin, smax = [], [], [], []
    wmin: list[Array] = []
    wmax: list[Array] = []
    worst = 0.0
    for j, q in enumerate(quantities):
        col = model.first + j
        for sense in (1.0, -1.0):
            what = f"{'min' if sense > 0 else 'max'} of {q.name}"
            status, y, _ = extreme(lp, col, sense, capped, settle, what)
            if status == "infeasible":
                raise InadmissibleError(unheld(sys_))
            x = model.forces(y)
            worst = max(worst, model.check(x))
            # an optimum rounded past the range the bounds on the forces allow (a normal
            # force of -3e-9) is put back on it; + 0.0: a zero is shown as 0, not -0
            value = float(np.clip(float(y[col]) * scale, *_bounds_of(sys_, q.cost))) + 0.0
            forces = x * scale
            if sense > 0:
                lo.append(value)
                smin.append(status)
                wmin.append(forces)
            elif status == "at_least" and _has_ray(sys_, q.cost):
                hi.append(float("nan"))
                smax.append("unbounded")
                wmax.append(np.full(sys_.size, np.nan))
            else:
                hi.append(value)
                smax.append(status)
                wmax.append(forces)
        if hi[-1] < lo[-1]:  # a fixed quantity, its two programmes apart by rounding
            lo[-1], hi[-1], wmin[-1], wmax[-1] = hi[-1], lo[-1], wmax[-1], wmin[-1]
        if progress is not None:
            progress(1)
    shape = (len(quantities), sys_.size)
    return NetworkEnvelope(
        tuple(quantities), np.array(lo), np.array(hi), tuple(smin), tuple(smax), worst,
        np.asarray(wmin, dtype=np.float64).reshape(shape),
        np.asarray(wmax, dtype=np.float64).reshape(shape),
    )  # fmt: skip
