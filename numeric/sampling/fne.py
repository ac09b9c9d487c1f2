"""The force network ensemble of the column: the flat measure on its admissible forces.

Every admissible force configuration of a :class:`~mumodel.numeric.envelope.StaticProblem`
is equally likely: the measure is uniform (Lebesgue) on the polytope of the unknowns of
:func:`~mumodel.numeric.envelope.linear_system` -- ``P_i, F_i, N_i, W_i`` of every grain,
``F_{-1,0}`` of the top contact (fixed at 0 without overweight) and, with rolling resistance,
the couples -- restricted to its affine hull (the balances, the fixed coordinates and the
inequalities that hold with equality everywhere).  Its dimension is the number of unknowns
minus the rank of those equalities.  The envelope's cap of every contact force at
:data:`~mumodel.numeric.envelope.UNBOUNDED_FACTOR` times the load is not part of the measure:
boundedness is decided without it (:func:`~.polytope.chart`), and an unbounded polytope
(full Coulomb cones admit self-stress) is sampled only under a stated cap ``force_cap``
(every coordinate at most that many g in magnitude).

The polytope is built in units of the column's load ``P0 + sum(m)`` (a scale factor: the
flat measure stays flat) and the draws are reported in g.

Examples
--------
>>> from mumodel.numeric.envelope import StaticProblem
>>> fp = force_polytope(StaticProblem.build(grains=2, mu_max=0.65, sigma_max=0.25, P0=10.0))
>>> fp.chart.dimension, fp.unknowns, fp.chart.rank, fp.names[:3]
(5, 9, 4, ('P_0', 'P_1', 'F_0'))
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.envelope import Layout, StaticProblem, linear_system
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.limits import RANGES, SAMPLE_DRAWS_BYTES_MAX
from mumodel.numeric.sampling.chains import extend_chains, start_chains
from mumodel.numeric.sampling.diagnostics import ESS_MIN, RHAT_MAX, Summary, summarise
from mumodel.numeric.sampling.hitandrun import ChainState
from mumodel.numeric.sampling.hopsy_chains import HopsyChains
from mumodel.numeric.sampling.measure import MEASURE, SAMPLERS
from mumodel.numeric.sampling.polytope import Chart, Polytope, UnboundedError, chart

__all__ = [
    "MEASURE",
    "SAMPLERS",
    "ForcePolytope",
    "Run",
    "RunSpec",
    "coordinate_names",
    "force_polytope",
    "sample",
]

Array = NDArray[np.float64]


def coordinate_names(lay: Layout) -> tuple[str, ...]:
    """Names of the unknowns in the order of :class:`~mumodel.numeric.envelope.Layout`."""
    n = lay.grains
    names = [f"{k}_{i}" for k in "PFNW" for i in range(n)] + ["F_top"]
    if lay.rolling:
        names += ["C_top"] + [f"C_{i}" for i in range(n)] + [f"Cw_{i}" for i in range(n)]
    return tuple(names)


@dataclass(frozen=True)
class ForcePolytope:
    """The admissible set of a problem, in units of its ``load``, and its chart."""

    problem: StaticProblem
    polytope: Polytope
    chart: Chart
    load: float
    names: tuple[str, ...]
    force_cap: float | None
    bounded: bool

    @property
    def unknowns(self) -> int:
        """Number of force coordinates."""
        return self.polytope.size


def _polytope(prob: StaticProblem, cap: float | None) -> tuple[Polytope, float, Layout]:
    load = prob.P0 + float(prob.mass.sum())
    scaled = dataclasses.replace(prob, mass=prob.mass / load, P0=prob.P0 / load)
    sys_ = linear_system(scaled)
    lo = sys_.bounds_array[:, 0].copy()
    hi = sys_.bounds_array[:, 1].copy()
    n = sys_.layout.grains
    hi[[sys_.layout.P(i) for i in range(n)]] = np.inf  # the envelope's numerical cap
    if cap is not None:
        c = cap / load
        lo, hi = np.maximum(lo, -c), np.minimum(hi, c)
    poly = Polytope(
        np.asarray(sys_.a_eq.toarray(), dtype=np.float64), sys_.b_eq,
        np.asarray(sys_.a_ub.toarray(), dtype=np.float64), sys_.b_ub, lo, hi,
    )  # fmt: skip
    return poly, load, sys_.layout


def force_polytope(prob: StaticProblem, force_cap: float | None = None) -> ForcePolytope:
    """The admissible set of ``prob`` (see the module docstring).

    Raises
    ------
    ParameterError
        The polytope is unbounded and no ``force_cap`` is given, or the cap is not > 0.
    """
    if force_cap is not None and not (math.isfinite(force_cap) and force_cap > 0):
        raise ParameterError(f"force-cap must be a finite number > 0 (got {force_cap!r})")
    poly, load, lay = _polytope(prob, None)
    names = coordinate_names(lay)
    try:
        ch = chart(poly)
        bounded = True
    except UnboundedError:
        if force_cap is None:
            raise ParameterError(
                "the admissible forces are unbounded (self-stresses the cones admit grow "
                "without limit), so the flat measure has no normalisation: give --force-cap X "
                "(every force at most X g)"
            ) from None
        bounded = False
    if force_cap is not None:
        poly, load, lay = _polytope(prob, force_cap)
        ch = chart(poly)
    return ForcePolytope(prob, poly, ch, load, names, force_cap, bounded)


@dataclass(frozen=True)
class RunSpec:
    """How to sample: ``chains`` chains of ``samples`` recorded draws each, or (``samples``
    None) until every contact's P has bulk and tail ESS >= ``ess`` and R-hat <= 1.01, at most
    ``max_steps`` steps per chain after the warm-up.  ``thin`` and ``warm_up`` None: the
    dimension d gives them (``d``: one step per coordinate on average, and ``20 d^2``, at
    least 5000).  ``sampler``: one of :data:`SAMPLERS`."""

    chains: int = 4
    samples: int | None = None
    ess: int = ESS_MIN
    max_steps: int = 2_000_000
    seed: int = 0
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
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise ParameterError(f"{field} must be an integer (got {value!r})")
            interval = table[field.replace("_", "-")]
            if value not in interval:
                why = ": R-hat compares chains" if field == "chains" else ""
                raise ParameterError(f"{field} must lie in {interval} (got {value}){why}")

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
class Run:
    """Draws of the force network ensemble and their diagnostics.

    Attributes
    ----------
    polytope : ForcePolytope
    draws : ndarray (chains, draws, unknowns)
        Every recorded configuration, in g.
    summary : Summary
        Statistics of every contact's ``P`` (quantities in contact order).
    thin, warm_up, steps : int
        Steps between recorded draws, warm-up steps and steps after it, per chain.
    target_met : bool
        Whether ``--ess`` mode reached its target (always True with a fixed ``samples``).
    memory_capped : bool
        Whether ``--ess`` mode stopped at the cap of recorded draws (:func:`most_draws`)
        rather than at ``max_steps``.
    """

    polytope: ForcePolytope
    spec: RunSpec
    draws: Array
    summary: Summary
    thin: int
    warm_up: int
    steps: int
    target_met: bool
    memory_capped: bool = False

    @property
    def P(self) -> Array:
        """The contact forces ``(grains, chains, draws)``, g."""
        n = self.polytope.problem.grains
        return np.moveaxis(self.draws[..., :n], -1, 0)

    @property
    def converged(self) -> bool:
        """R-hat <= 1.01 and bulk and tail ESS >= 400 for every contact's ``P``."""
        return self.summary.converged


def most_draws(fp: ForcePolytope, chains: int) -> int:
    """Most recorded draws per chain within :data:`~mumodel.numeric.limits.SAMPLE_DRAWS_BYTES_MAX`
    (at least 4)."""
    return max(4, SAMPLE_DRAWS_BYTES_MAX // (chains * max(fp.polytope.size, 1) * 8))


def _forces(fp: ForcePolytope, ys: Array) -> Array:
    return np.asarray(fp.chart.point(ys) * fp.load, dtype=np.float64)


def _met(s: Summary, target: int) -> bool:
    return bool(
        np.all(s.rhat <= RHAT_MAX) and s.ess_bulk.min() >= target and s.ess_tail.min() >= target
    )


def _chains(ch: Chart, spec: RunSpec, warm: int, thin: int) -> Callable[[int], Array]:
    """Start and warm up ``spec``'s chains; returns ``extend(k)``, the next ``k`` recorded
    states of every chain ``(chains, k, d)``, by :mod:`.hitandrun` or by hopsy."""
    if spec.sampler == "hopsy":
        hop = HopsyChains(ch, spec.seed, spec.chains, warm)
        return lambda k: hop.advance(k, thin)
    states: list[ChainState] = start_chains(ch, spec.seed, spec.chains, warm, spec.workers)

    def extend(k: int) -> Array:
        nonlocal states
        states, ys = extend_chains(ch, states, k, thin, spec.workers)
        return ys

    return extend


def sample(
    fp: ForcePolytope, spec: RunSpec, progress: Callable[[int], object] | None = None
) -> Run:
    """Sample the flat measure on ``fp`` (hit-and-run chains, :mod:`.chains`).

    ``progress(k)`` is called with the steps per chain done since its last call (warm-up
    included); :meth:`RunSpec.budget` is their most."""
    d = fp.chart.dimension
    n = fp.problem.grains
    thin, warm = spec.steps(d)
    most = most_draws(fp, spec.chains)
    if spec.samples is not None and spec.samples > most:
        raise ParameterError(
            f"samples must be at most {most} with {spec.chains} chains of this column "
            f"({fp.polytope.size} coordinates; the recorded draws are capped at "
            f"{SAMPLE_DRAWS_BYTES_MAX >> 20} MiB)"
        )
    tick = progress if progress is not None else (lambda k: None)
    extend = _chains(fp.chart, spec, warm, thin)
    tick(warm)
    first = spec.samples if spec.samples is not None else max(100, -(-4 * spec.ess // spec.chains))
    first = min(first, max(4, spec.max_steps // thin), most) if spec.samples is None else first
    parts = [_forces(fp, extend(first))]
    tick(first * thin)
    while True:
        draws = np.concatenate(parts, axis=1)
        summary = summarise(np.moveaxis(draws[..., :n], -1, 0))
        total = draws.shape[1]
        if spec.samples is not None:
            return Run(fp, spec, draws, summary, thin, warm, total * thin, True)
        if _met(summary, spec.ess):
            return Run(fp, spec, draws, summary, thin, warm, total * thin, True)
        left = min(spec.max_steps // thin, most) - total
        if left <= 0:
            capped = most < spec.max_steps // thin
            return Run(fp, spec, draws, summary, thin, warm, total * thin, False, capped)
        worst = min(float(summary.ess_bulk.min()), float(summary.ess_tail.min()))
        want = total * (1.25 * spec.ess / max(worst, 1.0) - 1.0)
        more = int(min(left, max(total // 2, min(3 * total, want))))
        parts.append(_forces(fp, extend(max(more, 1))))
        tick(max(more, 1) * thin)
