"""Many linear programmes over one polyhedron: HiGHS warm-started, every optimum checked.

The envelope of a column asks for the minimum and the maximum of each contact force over
the same set of admissible configurations: ``2N`` programmes that differ only in their
objective.  :class:`Programmes` passes the polyhedron to HiGHS (:mod:`highspy`) once and
changes only the objective between solves, so each solve starts from the previous optimal
basis (a neighbouring contact's optimum is a few pivots away).  The primal simplex is used
after an objective change: the previous basis stays primal feasible.

Every optimum HiGHS returns is checked here, not taken on trust (:func:`violation`):
each equality row, inequality row and bound must hold to :data:`TOLERANCE` times the
*size* of the rows it shares unknowns with.  The size of an equality row is the sum of the
magnitudes of its terms (``sum_k |a_jk x_k| + |b_j|``); an unknown's size is the largest
size of the equality rows it appears in; an inequality row's or a bound's size is the
largest size of its unknowns.  For the column this is the size of the balances of the
grain (or the two grains) a force acts on, so a force of 1000 g at the bottom of a deep
column and one of 10 g at the top are held to the same relative accuracy.  A point that
fails is refined to the exact vertex of HiGHS's basis (the active constraints solved as
one sparse square system); a solve that still fails is repeated from scratch with the dual
simplex and HiGHS's tightest tolerances, and then raises :class:`SolverFailureError` (an
internal error, exit status 70).

Examples
--------
>>> import numpy as np
>>> from scipy.sparse import csr_matrix
>>> lp = Programmes(
...     csr_matrix(np.array([[1.0, 1.0]])), np.array([1.0]),
...     csr_matrix((0, 2)), np.zeros(0), np.zeros(2), np.full(2, np.inf),
... )
>>> sol = lp.solve(0, -1.0)  # maximise x0 on x0 + x1 = 1, x >= 0
>>> sol.status, float(sol.x[0])
('optimal', 1.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import InternalError
from mumodel.numeric.interrupt import Interrupted, raise_if_interrupted, received
from mumodel.numeric.paper import ENVELOPE

if TYPE_CHECKING:
    from scipy.sparse import csr_matrix

__all__ = [
    "TOLERANCE",
    "Checker",
    "Programmes",
    "Solution",
    "SolverFailureError",
    "extreme",
    "violation",
]

Array = NDArray[np.float64]

TOLERANCE = ENVELOPE.tolerance
"""Largest violation of any constraint accepted of a returned point, relative to the size of
the balances it belongs to (see the module docstring)."""

_HIGHS_TOLERANCE = 1e-10
"""HiGHS's primal and dual feasibility tolerances (its smallest accepted values)."""

_REFINE = 1e-2
"""A point whose violation exceeds this fraction of the tolerance is refined to its vertex."""

_FAST = {
    "presolve": "off",  # presolve would discard the basis between solves
    "threads": 1,  # one solve at a time; the envelope runs its sweeps in processes
    "simplex_strategy": 4,  # primal simplex: the previous basis stays primal feasible
    "simplex_primal_edge_weight_strategy": 0,  # Dantzig pricing: fastest here, few pivots
    "primal_feasibility_tolerance": _HIGHS_TOLERANCE,
    "dual_feasibility_tolerance": _HIGHS_TOLERANCE,
}
_PRICING = {"dantzig": 0, "devex": 1}
"""HiGHS's primal pricing rules by name: Dantzig's is fastest on the column's envelope (a
neighbouring contact's optimum a few pivots away), devex on a contact network's (measured:
half the time of Dantzig's over 150 contacts of a 500-grain packing)."""

_CAREFUL = {
    "simplex_strategy": 1,  # dual simplex with steepest-edge pricing, from scratch
    "simplex_primal_edge_weight_strategy": -1,
}
_LAST_RESORT = {"solver": "ipm", "run_crossover": "on"}
"""The interior point with crossover, from scratch: where both simplex runs end without an
answer (a warm primal simplex called a capped, so bounded, column programme unbounded and
the dual one ended ``unknown``; HiGHS 1.16, mu 0.18, sigma 0.55, alpha 48.5 deg, rolling 0.5)."""


def _stop_when_signalled(event: Any) -> None:
    """HiGHS's interrupt callback: end the programme when a stopping signal has arrived.

    Entering this Python function runs the handlers of the signals that arrived meanwhile
    (the stop policy's handler raises :class:`~mumodel.numeric.interrupt.Interrupted` and
    records the signal); the programme ends, and :meth:`Programmes._run` raises the stop.
    """
    try:
        if received() is None:
            return
    except Interrupted:
        pass
    event.interrupt()


class SolverFailureError(InternalError):
    """HiGHS gave no point that satisfies the constraints to the tolerance (status 70)."""


@dataclass(frozen=True)
class Solution:
    """The outcome of one programme.

    Attributes
    ----------
    status : {"optimal", "infeasible"}
        ``infeasible``: the polyhedron is empty.
    x : ndarray
        The checked optimum (empty when infeasible).
    violation : float
        Its largest relative violation (:func:`violation`).
    """

    status: str
    x: Array
    violation: float


def _segment_max(indptr: NDArray[np.int32], values: Array, size: int) -> Array:
    """Largest of ``values[indptr[j]:indptr[j+1]]`` for each ``j`` (0 where empty)."""
    out = np.zeros(size)
    starts = indptr[:-1]
    nonempty = np.flatnonzero(indptr[1:] > starts)
    if nonempty.size:
        out[nonempty] = np.maximum.reduceat(values, starts[nonempty])
    return out


class Checker:
    """:func:`violation` for one system, with its sparsity structure prepared once."""

    def __init__(
        self,
        a_eq: csr_matrix,
        b_eq: Array,
        a_ub: csr_matrix,
        b_ub: Array,
        lower: Array,
        upper: Array,
    ) -> None:
        self.a_eq, self.b_eq, self.a_ub, self.b_ub = a_eq.tocsr(), b_eq, a_ub.tocsr(), b_ub
        self.lower, self.upper = lower, upper
        self._eq = abs(self.a_eq).tocsr()
        self._eq_cols = self._eq.tocsc()
        self._ub = abs(self.a_ub).tocsr()
        self.size = int(a_eq.shape[1])

    def __call__(self, x: Array) -> float:
        ax = np.abs(x)
        eq, cols = self._eq, self._eq_cols
        row_size = eq @ ax + np.abs(self.b_eq)
        # an unknown's size: the largest size of the equality rows it appears in
        var_size = _segment_max(cols.indptr, cols.data * row_size[cols.indices], self.size)
        var_size = np.maximum(var_size, ax)
        positive = var_size[var_size > 0]
        floor = float(positive.min()) if positive.size else 1.0
        var_size = np.maximum(var_size, floor)
        worst = 0.0
        if eq.shape[0]:
            eq_size = _segment_max(eq.indptr, eq.data * var_size[eq.indices], eq.shape[0])
            eq_size = np.maximum(eq_size, floor)  # a row of zeros (a frictionless moment)
            worst = max(worst, float(np.max(np.abs(self.a_eq @ x - self.b_eq) / eq_size)))
        ub = self._ub
        if ub.shape[0]:
            ub_size = _segment_max(ub.indptr, ub.data * var_size[ub.indices], ub.shape[0])
            ub_size = np.maximum(ub_size, floor)
            excess = np.maximum(self.a_ub @ x - self.b_ub, 0.0)
            worst = max(worst, float(np.max(excess / ub_size)))
        lo, hi = self.lower, self.upper
        below = np.where(np.isfinite(lo), lo - x, 0.0)
        above = np.where(np.isfinite(hi), x - hi, 0.0)
        worst = max(worst, float(np.max(np.maximum(np.maximum(below, above), 0.0) / var_size)))
        return worst


def violation(
    a_eq: csr_matrix,
    b_eq: Array,
    a_ub: csr_matrix,
    b_ub: Array,
    lower: Array,
    upper: Array,
    x: Array,
) -> float:
    """The largest violation of any constraint at ``x``, relative to its size.

    Sizes as in the module docstring; an unknown in no equality row has the size of its own
    magnitude (at least the smallest positive size of the system, so that a zero unknown
    that must stay zero is still held to the tolerance of its neighbours).

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.sparse import csr_matrix
    >>> a = csr_matrix(np.array([[1.0, -1.0]]))
    >>> no = csr_matrix((0, 2))
    >>> v = violation(a, np.array([0.0]), no, np.zeros(0), np.zeros(2), np.full(2, 1e4),
    ...               np.array([1000.0, 1000.001]))
    >>> round(v, 9)  # 0.001 against a balance of size 2000.001
    5e-07
    """
    return Checker(a_eq, b_eq, a_ub, b_ub, lower, upper)(x)


class Programmes(Checker):
    """One polyhedron ``a_eq x = b_eq, a_ub x <= b_ub, lower <= x <= upper`` held by HiGHS.

    :meth:`solve` minimises ``sense * x[column]``; :meth:`solve_cost` any linear objective.
    Bounds may be changed between solves (:meth:`set_bounds`); the basis is kept, and every
    optimum is checked (:class:`Checker`) with the current bounds.

    With ``cold="ipm"`` the first solve (which has no basis to start from) is HiGHS's
    interior-point method with crossover to a vertex, whose basis the following solves start
    from.  On a large degenerate polyhedron (a contact network of thousands of grains) the
    simplex from the slack basis pivots tens of thousands of times where the interior point
    converges in some forty iterations (measured: 1 s against 5 to 10 s at 2000 grains).
    With ``cold="interior"`` every solve is the interior point without crossover (no basis
    is kept): on the largest polyhedra the crossover costs far more than the interior point
    (measured at 10 000 grains: 20 s for the interior point, 270 s for its crossover), and
    the interior point's optimum is checked like any other.
    """

    def __init__(
        self,
        a_eq: csr_matrix,
        b_eq: Array,
        a_ub: csr_matrix,
        b_ub: Array,
        lower: Array,
        upper: Array,
        cold: str = "simplex",
        pricing: str = "dantzig",
    ) -> None:
        import highspy  # deferred: only a solve needs HiGHS
        from scipy.sparse import vstack

        self._hs = highspy
        lower, upper = np.array(lower, dtype=np.float64), np.array(upper, dtype=np.float64)
        super().__init__(a_eq, b_eq, a_ub, b_ub, lower, upper)  # copies: set_bounds changes them
        mat = vstack([self.a_eq, self.a_ub]).tocsc()
        self._rows = mat.tocsr()
        inf = highspy.kHighsInf
        lp = highspy.HighsLp()
        lp.num_col_ = self.size
        lp.num_row_ = int(mat.shape[0])
        lp.row_lower_ = np.r_[b_eq, np.full(a_ub.shape[0], -inf)]
        lp.row_upper_ = np.r_[b_eq, b_ub]
        lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
        lp.a_matrix_.start_ = mat.indptr
        lp.a_matrix_.index_ = mat.indices
        lp.a_matrix_.value_ = mat.data
        self._lp = lp
        self._cost = np.zeros(self.size)
        self._options = {**_FAST, "simplex_primal_edge_weight_strategy": _PRICING[pricing]}
        self._highs = self._new()
        self._cold = cold == "ipm"
        self._interior = cold == "interior"
        self.iterations = 0

    def _new(self, extra: dict[str, Any] | None = None) -> Any:
        """A HiGHS instance holding the model with the current bounds and objective."""
        h = self._hs.Highs()
        h.setOptionValue("output_flag", False)
        # HiGHS holds the main thread for as long as a programme takes (minutes for a large
        # packing), so Python's signal handlers would wait for it: its interrupt callbacks
        # call back into Python, which runs them there, and a stop ends the programme
        h.cbSimplexInterrupt += _stop_when_signalled
        h.cbIpmInterrupt += _stop_when_signalled
        for key, value in {**self._options, **(extra or {})}.items():
            h.setOptionValue(key, value)
        inf = self._hs.kHighsInf
        self._lp.col_lower_ = np.where(np.isfinite(self.lower), self.lower, -inf)
        self._lp.col_upper_ = np.where(np.isfinite(self.upper), self.upper, inf)
        self._lp.col_cost_ = self._cost
        h.passModel(self._lp)
        return h

    def set_bounds(self, column: int, lower: float, upper: float) -> None:
        """Change the bounds of one unknown (kept for the following solves)."""
        self.lower[column], self.upper[column] = lower, upper
        inf = self._hs.kHighsInf
        self._highs.changeColBounds(
            column,
            lower if math.isfinite(lower) else -inf,
            upper if math.isfinite(upper) else inf,
        )

    def set_upper(self, columns: NDArray[np.intp], upper: Array) -> None:
        """Change the upper bounds of several unknowns at once (kept for the following
        solves; every one finite)."""
        self.upper[columns] = upper
        cols = np.asarray(columns, dtype=np.int32)
        lower = np.where(np.isfinite(self.lower[columns]), self.lower[columns], -self._hs.kHighsInf)
        self._highs.changeColsBounds(
            int(cols.size), cols, lower.astype(np.float64), np.asarray(upper, dtype=np.float64)
        )

    def solve(self, column: int, sense: float, what: str | None = None) -> Solution:
        """Minimise ``sense * x[column]`` (``sense`` 1 for the minimum, -1 for the maximum);
        ``what`` names the programme in an error (by default the unknown's index)."""
        cost = np.zeros(self.size)
        cost[column] = sense
        if what is None:
            what = f"{'min' if sense > 0 else 'max'} of unknown {column}"
        return self.solve_cost(cost, what)

    def solve_cost(self, cost: Array, what: str) -> Solution:
        """Minimise ``cost @ x``; ``what`` names the programme in an error."""
        changed = np.flatnonzero(cost != self._cost)
        if changed.size:
            self._highs.changeColsCost(
                int(changed.size), changed.astype(np.int32), cost[changed].astype(np.float64)
            )
            self._cost = cost.copy()
        message = ""
        for stage in ("fast", "careful", "last resort"):
            if stage != "fast":  # from scratch: the dual simplex, then the interior point
                self._highs = self._new(_CAREFUL if stage == "careful" else _LAST_RESORT)
            status = self._run(stage)
            if status == "infeasible" and stage == "careful":
                return Solution("infeasible", np.zeros(0), 0.0)
            if status != "optimal":
                message = f"HiGHS returned {status}"
                continue
            x = np.asarray(self._highs.getSolution().col_value, dtype=np.float64)
            worst = self(x)
            if worst > TOLERANCE * _REFINE:
                y = self._vertex(x)
                refined = self(y)
                if refined < worst:
                    x, worst = y, refined
            if worst <= TOLERANCE:
                if stage != "fast":
                    for key, value in self._options.items():  # the basis stays for the next
                        self._highs.setOptionValue(key, value)
                    self._highs.setOptionValue("solver", "simplex")
                return Solution("optimal", x, worst)
            message = f"the optimum violates a constraint by {worst:.3g} (relative)"
        self._highs = self._new()  # the next programme starts afresh
        raise SolverFailureError(f"{what}: {message}; tolerance {TOLERANCE:g}")

    def _run(self, stage: str = "fast") -> str:
        """Run HiGHS on the current model (``stage`` "fast": the rule of this programme;
        otherwise the options the instance was made with, ``_CAREFUL`` or ``_LAST_RESORT``)."""
        h = self._highs
        if self._interior and stage == "fast":
            h.setOptionValue("solver", "ipm")
            h.setOptionValue("run_crossover", "off")
            h.run()
        elif self._cold and stage == "fast":
            h.setOptionValue("solver", "ipm")
            h.run()
            h.setOptionValue("solver", "simplex")
            self._cold = False
        else:
            h.run()
        raise_if_interrupted()  # a stop that ended the programme (_stop_when_signalled)
        info = h.getInfo()
        self.iterations += max(int(info.simplex_iteration_count), 0)
        st = h.getModelStatus()
        statuses = self._hs.HighsModelStatus
        if st == statuses.kOptimal:
            return "optimal"
        if st == statuses.kInfeasible:
            return "infeasible"
        return str(h.modelStatusToString(st)).lower()

    def _vertex(self, x: Array) -> Array:
        """The exact vertex of HiGHS's final basis: nonbasic unknowns at their bounds and
        nonbasic rows at theirs, solved as one square sparse system (``x`` if singular)."""
        from scipy.sparse import identity, vstack
        from scipy.sparse.linalg import splu

        basis = self._highs.getBasis()
        basic = int(self._hs.HighsBasisStatus.kBasic)
        col = np.array([int(s) for s in basis.col_status])
        row = np.array([int(s) for s in basis.row_status])
        upper_status = int(self._hs.HighsBasisStatus.kUpper)
        rows = np.flatnonzero(row != basic)
        row_rhs = np.r_[self.b_eq, self.b_ub][rows]  # equalities, and <= rows at their bound
        cols = np.flatnonzero(col != basic)
        col_rhs = np.where(col[cols] == upper_status, self.upper[cols], self.lower[cols])
        col_rhs = np.where(np.isfinite(col_rhs), col_rhs, x[cols])
        mat = vstack([self._rows[rows], identity(self.size, format="csr")[cols]]).tocsc()
        if mat.shape[0] != self.size:
            return x
        try:
            y = splu(mat).solve(np.r_[row_rhs, col_rhs])
        except RuntimeError:  # singular: keep HiGHS's point
            return x
        return np.asarray(y, dtype=np.float64)


NEAR_CAP = 1e-6
"""A capped unknown within this fraction of its cap counts as at the cap."""
SETTLE = 1e-9
"""Relative slack of an optimum kept while the second stage moves the other unknowns away
from their caps."""


def extreme(
    lp: Programmes,
    column: int,
    sense: float,
    capped: NDArray[np.intp],
    settle: Array,
    what: str,
) -> tuple[str, Array, float]:
    """``(status, checked optimum, its violation)`` of ``sense * x[column]`` minimised, where
    the unknowns ``capped`` have artificial upper bounds (caps) that keep every maximum
    finite.  Statuses: ``optimal``; ``at_most`` for a minimum and ``at_least`` for a maximum
    that needs an unknown at its cap (``x`` attains a bound on the extreme, not the extreme);
    ``infeasible``.

    An optimum with every capped unknown below its cap is the optimum without caps (a local
    optimum of a convex problem).  When HiGHS returns one with an unknown at its cap, a
    second programme keeps ``x[column]`` within :data:`SETTLE` of it and minimises
    ``settle @ x``: if that moves every capped unknown off its cap, the optimum is the
    uncapped one.
    """
    sol = lp.solve(column, sense, what)
    beyond = "at_most" if sense > 0 else "at_least"
    if sol.status == "infeasible":
        return "infeasible", sol.x, 0.0
    x = sol.x
    caps = lp.upper[capped]

    def at_cap(y: Array) -> bool:
        return bool(np.any(y[capped] >= caps * (1 - NEAR_CAP)))

    if not at_cap(x):
        return "optimal", x, sol.violation
    value = float(x[column])
    lo, hi = float(lp.lower[column]), float(lp.upper[column])
    if column in capped and value >= hi * (1 - NEAR_CAP):
        return beyond, x, sol.violation
    slack = SETTLE * max(abs(value), 1.0)
    if sense > 0:
        lp.set_bounds(column, lo, min(value + slack, hi))
    else:
        lp.set_bounds(column, max(value - slack, lo), hi)
    try:
        settled = lp.solve_cost(settle, f"{what}, away from the cap")
    finally:
        lp.set_bounds(column, lo, hi)
    if settled.status == "optimal" and not at_cap(settled.x):
        return "optimal", x, sol.violation
    # An optimum at the cap is only as exact as its balances there: an error of `violation`,
    # relative to forces near the cap, moves the objective by about violation * max|x|, and
    # an optimum that much below the uncapped one cannot be settled within SETTLE (a poured
    # packing's minimum sat 3e-7 below it).  Where that error exceeds the slack, ask again
    # with the caps halved: where the caps do not bind, the optimum stays within the error;
    # where they do, it moves by as much as the forces' reach.
    error = 4.0 * sol.violation * float(np.max(np.abs(x), initial=0.0))
    if error <= slack:
        return beyond, x, sol.violation
    lp.set_upper(capped, caps / 2)
    try:
        again = lp.solve(column, sense, f"{what}, caps halved")
    except SolverFailureError:  # no answer to the question: the cap may bind, as said
        return beyond, x, sol.violation
    finally:
        lp.set_upper(capped, caps)
    if again.status == "optimal" and abs(float(again.x[column]) - value) <= error + slack:
        return "optimal", x, sol.violation
    return beyond, x, sol.violation
