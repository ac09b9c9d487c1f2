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
from collections.abc import Callable, Mapping
from concurrent.futures import Executor
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.envelope import Layout, StaticProblem, linear_system, require_problem
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.frozen import FrozenArrays
from mumodel.numeric.limits import PARAMETERS, RANGES
from mumodel.numeric.sampling.diagnostics import Summary
from mumodel.numeric.sampling.measure import MEASURE, SAMPLERS
from mumodel.numeric.sampling.polytope import Chart, Polytope, capped_chart
from mumodel.numeric.sampling.run import RunSpec, run_chains
from mumodel.numeric.sampling.run import most_draws as run_most_draws

__all__ = [
    "MEASURE",
    "SAMPLERS",
    "ForcePolytope",
    "Run",
    "RunSpec",
    "coordinate_names",
    "force_polytope",
    "sample",
    "unknowns",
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
class ForcePolytope(FrozenArrays):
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
    load = prob.load
    scaled = dataclasses.replace(prob, column=prob.column.scaled(load))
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


def unknowns(prob: StaticProblem) -> int:
    """The number of unknowns of the admissible set of ``prob`` (its draws' coordinates),
    without building the set's chart."""
    return _polytope(prob, None)[0].size


def force_polytope(
    prob: StaticProblem, force_cap: float | None = None, names: Mapping[str, str] = PARAMETERS
) -> ForcePolytope:
    """The admissible set of ``prob`` (see the module docstring); the messages call the cap
    ``names["force_cap"]``.

    Raises
    ------
    ParameterError
        The polytope is unbounded and no ``force_cap`` is given, or the cap is not > 0; more
        grains than :data:`~mumodel.numeric.limits.SAMPLE_GRAINS_MAX` (150 grains took 52 s
        to set up, 300 did not finish in 120 s).
    """
    RANGES["sample"]["grains"].check("grains", require_problem(prob).grains)  # as the CLI
    angles = RANGES["sample"]["alpha"]
    for name, values in (
        ("alpha", require_problem(prob).alpha),
        ("top_alpha", np.array([prob.top_alpha])),
    ):
        degrees = np.degrees(np.asarray(values, dtype=np.float64))
        k = angles.first_outside(degrees)
        if k is not None:
            where = f" degrees at grain {k}" if name == "alpha" else " degrees"
            angles.check(name, float(degrees[k]), where)
    _, load, lay = _polytope(prob, None)
    poly, ch, bounded = capped_chart(lambda cap: _polytope(prob, cap)[0], force_cap, load, names)
    return ForcePolytope(prob, poly, ch, load, coordinate_names(lay), force_cap, bounded)


@dataclass(frozen=True)
class Run(FrozenArrays):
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
    """Most recorded draws per chain of ``fp`` (:func:`.run.most_draws`)."""
    return run_most_draws(fp.polytope.size, chains)


def sample(
    fp: ForcePolytope,
    spec: RunSpec | None = None,
    progress: Callable[[int], object] | None = None,
    executor: Executor | None = None,
) -> Run:
    """Sample the flat measure on ``fp`` until every contact's ``P`` converges
    (:func:`.run.run_chains`; ``spec``, default :class:`RunSpec`, ``progress`` and
    ``executor`` as there)."""
    if not isinstance(fp, ForcePolytope):
        raise ParameterError(
            f"fp must be a ForcePolytope (force_polytope; got {type(fp).__name__})"
        )
    spec = RunSpec() if spec is None else spec
    n = fp.problem.grains
    out = run_chains(
        fp.chart, fp.load, spec, lambda x: np.moveaxis(x[..., :n], -1, 0), "this column",
        progress, executor,
    )  # fmt: skip
    return Run(fp, spec, out.draws, out.summary, out.thin, out.warm_up, out.steps,
               out.target_met, out.memory_capped)  # fmt: skip
