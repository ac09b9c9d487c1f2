"""The force network ensemble of a packing: the flat measure on its admissible forces.

The admissible set of :mod:`mumodel.numeric.network.statics` (balances, cones, pistons) is a
polytope in the contact forces ``x = (N, T)``; the ensemble makes every point of it equally
likely (uniform in ``x``, restricted to the affine hull of the balances), as for the column
(:mod:`mumodel.numeric.sampling.fne`), and samples it with the same rounded chains and the same
loop (:func:`mumodel.numeric.sampling.run.run_chains`).  The run waits for the floor load and
the distribution of ``f = N / <N>`` (``<N>`` the mean normal force of the grain contacts of
the same configuration; the fractions of contacts in the bins of :data:`F_BINS`) to converge;
every contact's normal force is summarised too.  Quantities that do not vary over the
polytope (a floor load pinned by frictionless walls, say) are reported as fixed, without
diagnostics (when all of them are pinned, there is nothing to wait for: the draws stand as
drawn).  An unbounded polytope needs a cap on every force (``force_cap``).

Examples
--------
>>> from mumodel.numeric.network.packing import Boundary, Network
>>> from mumodel.numeric.network.statics import network_system
>>> from mumodel.numeric.sampling.run import RunSpec
>>> floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
>>> walls = [Boundary((-1.0, 0.0), (1.0, 0.0), 0.2, name="left"),
...          Boundary((3.0, 0.0), (-1.0, 0.0), 0.2, name="right")]
>>> net = Network.build([(0.0, 1.0, 1.0, 1.0), (2.0, 1.0, 1.0, 1.0)], [floor, *walls],
...                     [(0, 1), (0, -1), (1, -1), (0, -2), (1, -3)])
>>> run = sample_network(network_polytope(network_system(net), force_cap=100.0),
...                      RunSpec(samples=200, seed=1))
>>> run.draws.shape[:2], run.names   # one grain contact: f = 1 always, its bins are fixed
((4, 200), ('floor load',))
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping
from concurrent.futures import Executor
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import limits  # the cap read at call time, from its one module
from mumodel.numeric.errors import InadmissibleError, ParameterError
from mumodel.numeric.frozen import FrozenArrays
from mumodel.numeric.limits import PARAMETERS
from mumodel.numeric.network.envelope import floor_boundary, unheld
from mumodel.numeric.network.statics import NetworkSystem, idle_piston, require_resolvable
from mumodel.numeric.sampling.diagnostics import Summary, summarise
from mumodel.numeric.sampling.polytope import Chart, Polytope, capped_chart
from mumodel.numeric.sampling.run import RunSpec, run_chains

__all__ = ["F_BINS", "NetworkPolytope", "NetworkRun", "network_polytope", "sample_network"]

Array = NDArray[np.float64]

F_BINS = np.array([0.0, 0.5, 1.0, 1.5, np.inf])
"""Bins of ``f = N / <N>`` whose fractions the run waits for (wide, so every one is filled)."""


@dataclass(frozen=True)
class NetworkPolytope(FrozenArrays):
    """The admissible forces of a network in units of its load, and their chart."""

    system: NetworkSystem
    polytope: Polytope
    chart: Chart
    load: float
    force_cap: float | None
    bounded: bool


def _load(sys_: NetworkSystem) -> float:
    """The unit of the polytope: the packing's load (g)."""
    return max(sys_.network.load(), 1e-300)


def _polytope(sys_: NetworkSystem, cap: float | None) -> tuple[Polytope, float]:
    load = _load(sys_)
    lo, hi = sys_.lower.copy(), sys_.upper.copy()
    if cap is not None:
        c = cap / load
        lo, hi = np.maximum(lo, -c), np.minimum(hi, c)
    poly = Polytope(sys_.a_eq.toarray(), sys_.b_eq / load, sys_.a_ub.toarray(), sys_.b_ub, lo, hi)
    return poly, load


def network_polytope(
    sys_: NetworkSystem, force_cap: float | None = None, names: Mapping[str, str] = PARAMETERS
) -> NetworkPolytope:
    """The admissible set of ``sys_`` (bounded, or capped by ``force_cap`` g); the messages
    call the cap ``names["force_cap"]``.

    Raises
    ------
    DataError
        Loads the programmes do not resolve (:func:`~.statics.require_resolvable`).
    ParameterError
        Unbounded without a cap, a cap that is not a finite number > 0, or more unknowns
        than :data:`~mumodel.numeric.limits.NETWORK_SAMPLE_UNKNOWNS_MAX`.
    """
    if sys_.size > limits.NETWORK_SAMPLE_UNKNOWNS_MAX:
        raise ParameterError(
            f"the packing's balances have {sys_.size} unknowns; the force network ensemble "
            f"is drawn for at most {limits.NETWORK_SAMPLE_UNKNOWNS_MAX} (setting its polytope "
            "up holds dense matrices: minutes and more than a GB beyond); sample a smaller "
            "packing"
        )
    require_resolvable(sys_.network)
    if idle_piston(sys_.network):
        raise InadmissibleError(unheld(sys_))
    load = _load(sys_)
    poly, ch, bounded = capped_chart(
        lambda cap: _polytope(sys_, cap)[0], force_cap, load, names, empty=lambda: unheld(sys_)
    )
    return NetworkPolytope(sys_, poly, ch, load, force_cap, bounded)


def _observables(sys_: NetworkSystem) -> Callable[[Array], tuple[Array, list[str]]]:
    """``draws -> ((q, chains, draws), names)``: the floor load and the fractions of grain
    contacts in each bin of :data:`F_BINS`."""
    net = sys_.network
    floor = net.boundary_contacts(floor_boundary(net))
    grain = np.flatnonzero(net.pair[:, 1] >= 0)
    names = ["floor load"] + [
        f"fraction of f in [{a:g}, {b:g})" if math.isfinite(b) else f"fraction of f >= {a:g}"
        for a, b in itertools.pairwise(F_BINS)
    ]

    def observe(x: Array) -> tuple[Array, list[str]]:
        N = x[..., : net.contacts]
        out = [N[..., floor].sum(axis=-1)]
        if grain.size:
            mean = N[..., grain].mean(axis=-1, keepdims=True)
            f = np.divide(N[..., grain], mean, out=np.ones_like(N[..., grain]), where=mean > 0)
            which = np.digitize(f, F_BINS[1:-1])
            out += [(which == b).mean(axis=-1) for b in range(F_BINS.size - 1)]
        return np.stack(out), names[: len(out)]

    return observe


FLAT = 1e-9
"""A linear quantity whose gradient along the polytope's affine hull is below this fraction of
its norm is fixed by the balances (what is left is rounding in the chart's basis)."""


def _moving(chart: Chart, c: Array) -> NDArray[np.bool_]:
    """Which of the linear quantities ``c @ x`` (rows of ``c``) vary over the polytope: decided
    by the chart, so the scale of the forces and the draws at hand do not enter."""
    along = np.linalg.norm(c @ chart.basis, axis=1)
    return np.asarray(along > FLAT * np.linalg.norm(c, axis=1))


def _varying(q: Array) -> NDArray[np.bool_]:
    """Quantities that take more than one value over the draws."""
    flat = q.reshape(q.shape[0], -1)
    return np.asarray(np.ptp(flat, axis=1) > 0)


@dataclass(frozen=True)
class NetworkRun(FrozenArrays):
    """Draws of a network's force ensemble and their diagnostics.

    Attributes
    ----------
    draws : ndarray (chains, draws, unknowns)
        Every recorded configuration ``(N, T)``, in g.
    names : tuple of str
        The quantities the run waited for that vary (floor load, f-bin fractions; where
        all of them are fixed by the balances, the forces that vary, ``N i-j``, ``T i-j``).
    summary : Summary
        Their statistics, in the order of ``names``.
    fixed : tuple of (str, float)
        The quantities that take one value, with it: fixed by the balances (decided by the
        chart for the linear ones), or an f-bin fraction marked ``(in every draw)`` that no
        draw changed.
    contacts : Summary or None
        Every varying contact's normal force (``contact_index`` says which).
    contact_index : ndarray of int
    thin, warm_up, steps, target_met, memory_capped
        As for the column's run.
    """

    polytope: NetworkPolytope
    spec: RunSpec
    draws: Array
    names: tuple[str, ...]
    summary: Summary
    fixed: tuple[tuple[str, float], ...]
    contacts: Summary | None
    contact_index: NDArray[np.intp]
    thin: int
    warm_up: int
    steps: int
    target_met: bool
    memory_capped: bool

    @property
    def converged(self) -> bool:
        """R-hat <= 1.01 and both ESS >= 400 for every varying quantity waited for."""
        return self.summary.converged

    def __repr__(self) -> str:  # the draws and the polytope are as large as the packing
        chains, draws = self.draws.shape[:2]
        return (
            f"NetworkRun({self.polytope.system.network!r}, {chains} chains x {draws} draws, "
            f"waited for {list(self.names)[:3]}{'...' if len(self.names) > 3 else ''}, "
            f"converged={self.converged}, fixed={list(self.fixed)})"
        )


def sample_network(
    npol: NetworkPolytope,
    spec: RunSpec | None = None,
    progress: Callable[[int], object] | None = None,
    executor: Executor | None = None,
) -> NetworkRun:
    """Sample the flat measure on ``npol`` until its floor load and its f-distribution
    converge (``spec``, default :class:`~mumodel.numeric.sampling.run.RunSpec`,
    ``progress`` and ``executor`` as in :func:`~mumodel.numeric.sampling.run.run_chains`)."""
    if not isinstance(npol, NetworkPolytope):
        raise ParameterError(
            f"npol must be a NetworkPolytope (network_polytope; got {type(npol).__name__})"
        )
    spec = RunSpec() if spec is None else spec
    if npol.chart.dimension == 0:
        raise InadmissibleError(
            "the balances and cones admit exactly one force configuration (the packing is "
            "isostatic under them): nothing to sample; the envelope of every contact gives it"
        )
    observe = _observables(npol.system)
    net = npol.system.network
    unknowns = [f"{part} {net.contact_name(k)}" for part in ("N", "T", "K")
                for k in range(net.contacts)][: npol.system.size]  # fmt: skip

    size, contacts = npol.system.size, net.contacts
    # each force alone: its row of the basis is its gradient along the hull
    forces = np.asarray(np.linalg.norm(npol.chart.basis, axis=1) > FLAT)
    floor = np.zeros((1, size))
    floor[0, net.boundary_contacts(floor_boundary(net))] = 1.0
    floor_moves = bool(_moving(npol.chart, floor)[0])
    grain = np.flatnonzero(net.pair[:, 1] >= 0)
    # f = N / <N> over the grain contacts: one value when there is at most one of them or
    # none of their normal forces varies; else the bins a run sees vary, or stay as drawn
    f_fixed = grain.size <= 1 or not forces[grain].any()

    def waited(q: Array) -> NDArray[np.bool_]:
        keep = np.zeros(q.shape[0], dtype=bool)
        keep[0] = floor_moves
        if not f_fixed:
            keep[1:] = _varying(q[1:])
        return keep

    def reported(x: Array) -> Array:
        q, _ = observe(x)
        keep = waited(q)
        if keep.any():
            return q[keep]
        # the floor load and the f-distribution are fixed by the balances (frictionless
        # walls, say): the run waits for the forces that vary instead
        return np.asarray(np.moveaxis(x, -1, 0)[forces], dtype=np.float64)

    out = run_chains(npol.chart, npol.load, spec, reported, "this packing", progress, executor)
    q, names = observe(out.draws)
    keep = waited(q)
    summary = out.summary
    fixed = tuple(
        (names[k] + ("" if k == 0 or f_fixed else " (in every draw)"), float(q[k].flat[0]))
        for k in np.flatnonzero(~keep)
    )
    if not keep.any():
        names = [unknowns[k] for k in np.flatnonzero(forces)]
        keep = np.ones(len(names), dtype=bool)
    N = np.moveaxis(out.draws[..., :contacts], -1, 0)
    vary = np.flatnonzero(forces[:contacts])
    contacts_summary = summarise(N[vary]) if vary.size else None
    return NetworkRun(
        npol, spec, out.draws, tuple(names[k] for k in np.flatnonzero(keep)), summary, fixed,
        contacts_summary, vary, out.thin, out.warm_up, out.steps, out.target_met, out.memory_capped,
    )  # fmt: skip
