"""Admissible-force envelopes of the zigzag column: the full static problem as linear programmes.

Every contact ``i`` carries a normal force ``P[i] >= 0`` and an independent tangential force
``F[i]``; every wall contact a normal force ``N[i] >= 0`` and a tangential force ``W[i]``; with
rolling resistance a couple ``r C[i]`` per contact and ``r Cw[i]`` per wall contact.  The
balances of grain ``i`` (local frame, forces in mass units; derived in
:mod:`mumodel.symbolic.model.statics`, whose coefficients are generated into
:func:`mumodel.numeric._kernels.grain_rows`)::

    horizontal  N_i - sin a' P_{i-1} + cos a' F_{i-1} - sin a P_i + cos a F_i = 0
    vertical    W_i - cos a' P_{i-1} - sin a' F_{i-1} + cos a P_i + sin a F_i = m_i
    moment      F_i - F_{i-1} - W_i + C_i + C_{i-1} + Cw_i = 0          (with --torque)

with ``a = alpha_i``, ``a' = alpha_{i-1}`` (the top contact's angle for grain 0) and
``P_{-1} = P_0`` given.  Cones: ``paper`` (``0 <= F <= mu_max P``, ``0 <= W <= sigma_max N``:
exactly the set of mu-model solutions over all profiles in the bounds) or ``coulomb``
(``|F| <= mu_max P``, ``|W| <= sigma_max N``).  Rolling: ``|C| <= R P``, ``|Cw| <= R N``.

For every contact the minimum and the maximum of ``P[i]`` is a linear programme, solved by
HiGHS in units of the mean grain mass, warm-started from the previous contact's optimum
(:mod:`mumodel.numeric.envelope_lp`, which checks every optimum against every constraint).

* A maximum is ``unbounded`` exactly when a self-stress ray exists: a configuration of the
  unloaded column that can be added in any amount (:func:`self_stress`, a linear programme
  on the recession cone, decided before any maximum is solved).  A minimum never is
  (``P >= 0``).
* Every contact force is capped at :data:`CAP_FACTOR` times the load, so that HiGHS works
  with numbers it resolves.  An optimum with every force below the cap is the optimum
  without it.  A finite maximum that needs a force at the cap (wedged configurations can
  grow by a constant factor per grain) is reported as ``at_least`` with the value of a
  checked configuration below the cap: a lower bound, never a claim of unboundedness.

Variable order (documented, fixed): ``P_0..P_{N-1}, F_0..F_{N-1}, N_0..N_{N-1},
W_0..W_{N-1}, F_{-1}``, then with rolling ``C_{-1}, C_0..C_{N-1}, Cw_0..Cw_{N-1}``.

Examples
--------
>>> prob = StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25, P0=0.0)
>>> env = envelope(prob)
>>> [round(float(x), 3) for x in env.lower]  # the mu-model at mu = 0.65, sigma = 0.25
[8.139, 13.023, 15.953]
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from scipy.sparse import csr_matrix

from mumodel.numeric import _kernels as kern
from mumodel.numeric.envelope_lp import (
    TOLERANCE,
    Programmes,
    SolverFailureError,
    extreme,
    violation,
)
from mumodel.numeric.errors import InadmissibleError, ParameterError, check_int
from mumodel.numeric.frozen import FrozenArrays, short_repr
from mumodel.numeric.limits import (
    CAP_FACTOR,
    ENVELOPE_GRAINS_MAX,
    ENVELOPE_ROLLING_GRAINS_MAX,
    RANGES,
    check_flag,
    check_static_problem,
)
from mumodel.numeric.packing import Packing
from mumodel.numeric.paper import ENVELOPE, FIG4
from mumodel.numeric.pool import check_executor, result, run
from mumodel.numeric.result import ForceProfile

__all__ = [
    "CAP_FACTOR",
    "CONES",
    "MAX_GRAINS",
    "MAX_GRAINS_ROLLING",
    "RAY_THRESHOLD",
    "RESIDUAL_TOLERANCE",
    "STATUSES_MAX",
    "STATUSES_MIN",
    "Envelope",
    "Layout",
    "LinearSystem",
    "SolverFailureError",
    "StaticProblem",
    "envelope",
    "finite_or_none",
    "grain_rows",
    "linear_system",
    "require_problem",
    "self_stress",
    "witness",
]

Array = NDArray[np.float64]

CONES = ("paper", "coulomb")
MAX_GRAINS = ENVELOPE_GRAINS_MAX
"""Largest column the envelope accepts (:data:`mumodel.numeric.limits.ENVELOPE_GRAINS_MAX`)."""
MAX_GRAINS_ROLLING = ENVELOPE_ROLLING_GRAINS_MAX
"""Largest column with rolling resistance
(:data:`mumodel.numeric.limits.ENVELOPE_ROLLING_GRAINS_MAX`)."""
RESIDUAL_TOLERANCE = TOLERANCE
"""Largest constraint violation accepted of every configuration, relative to the size of the
balances of the grains it concerns (:func:`mumodel.numeric.envelope_lp.violation`)."""


def finite_or_none(x: float) -> float | None:
    """``x`` as a float, or ``None`` (JSON's ``null``) where it is not finite (an unbounded
    maximum).

    Examples
    --------
    >>> finite_or_none(np.float64(2.5)), finite_or_none(math.nan)
    (2.5, None)
    """
    return float(x) if math.isfinite(x) else None


def _row(a: Array) -> Array:
    """The first configuration of a packing's ``(K, N)`` array."""
    row: Array = a[0]
    return row


@dataclass(frozen=True)
class StaticProblem:
    """A column of ``N`` grains with bounds on friction instead of fixed coefficients.

    The column is one :class:`~mumodel.numeric.packing.Packing` (one configuration) whose
    friction coefficients are the bounds: ``column.mu``, ``column.sigma`` and
    ``column.top_mu`` are the Coulomb bounds ``mu_max``, ``sigma_max`` and ``top_mu_max``.
    With the paper's cones and no moment balance, the same column solved by the mu-model
    (every coefficient at its bound) is one of the admissible configurations.

    Attributes
    ----------
    column : Packing
        Angles, masses, overweight and the friction bounds, of shape ``(1, N)`` and ``(1,)``.
    cones : {"paper", "coulomb"}
        Friction senses of the paper, or full Coulomb cones.
    torque : bool
        Impose the moment balance of every grain.
    rolling : float or None
        Rolling resistance ``R`` (needs ``torque``); ``None`` for none.

    Examples
    --------
    >>> from mumodel.numeric import solve
    >>> prob = StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25)
    >>> env, P = envelope(prob), solve(prob.column).P[0]
    >>> bool(np.all((env.lower <= P) & (P <= env.upper)))
    True
    """

    __repr__ = short_repr

    column: Packing
    cones: str = "paper"
    torque: bool = False
    rolling: float | None = None

    def __post_init__(self) -> None:
        check_static_problem(self, CONES)

    @property
    def alpha(self) -> Array:
        """Contact angles (rad), one per grain."""
        return _row(self.column.alpha)

    @property
    def mass(self) -> Array:
        """Grain masses (g)."""
        return _row(self.column.m)

    @property
    def load(self) -> float:
        """The column's load (g): the overweight and the grains' weight, the unit of its
        programmes and of the cap :data:`CAP_FACTOR` times it."""
        return self.P0 + float(self.mass.sum())

    @property
    def mu_max(self) -> Array:
        """Coulomb bounds of the contacts ``(i, i+1)``."""
        return _row(self.column.mu)

    @property
    def sigma_max(self) -> Array:
        """Coulomb bounds of the wall contacts."""
        return _row(self.column.sigma)

    @property
    def top_alpha(self) -> float:
        """Angle of the top contact ``(-1, 0)`` (rad)."""
        return float(self.column.top_alpha[0])

    @property
    def top_mu_max(self) -> float:
        """Coulomb bound of the top contact."""
        return float(self.column.top_mu[0])

    @property
    def P0(self) -> float:
        """Overweight: the normal force of the top contact."""
        return float(self.column.P0[0])

    @classmethod
    def fig4(
        cls,
        grains: int | None = None,
        cones: str = "paper",
        torque: bool = False,
        rolling: float | None = None,
    ) -> StaticProblem:
        """Fig. 4's column (its mass, angle and overweight; its top ``grains``, all of them by
        default), with the friction bounded by the largest coefficients of its printed profile
        (``ENVELOPE``).

        Examples
        --------
        >>> p = StaticProblem.fig4(grains=6, torque=True)
        >>> p.grains, p.P0 == FIG4.overweight, float(p.mu_max[0]) == ENVELOPE.mu_max
        (6, True, True)
        """
        return cls.build(
            grains=FIG4.grains if grains is None else grains, mu_max=ENVELOPE.mu_max,
            sigma_max=ENVELOPE.sigma_max, mass=FIG4.mass, alpha_deg=FIG4.alpha_deg,
            P0=FIG4.overweight, cones=cones, torque=torque, rolling=rolling,
        )  # fmt: skip

    @classmethod
    def build(
        cls,
        *,
        grains: int,
        mu_max: float,
        sigma_max: float,
        mass: float = 10.0,
        alpha_deg: float = 45.0,
        P0: float = 0.0,
        top_mu_max: float | None = None,
        top_alpha_deg: float | None = None,
        cones: str = "paper",
        torque: bool = False,
        rolling: float | None = None,
    ) -> StaticProblem:
        """Validate scalar parameters of a homogeneous column: the friction bounds and the
        rolling resistance by the envelope's :data:`~mumodel.numeric.limits.RANGES`, the
        column itself by :meth:`Packing.profile
        <mumodel.numeric.packing.Packing.profile>` (``mu0 = mu_max``, ``sigma = sigma_max``,
        ``top_mu = top_mu_max``).

        Examples
        --------
        >>> StaticProblem.build(grains=2, mu_max=0.5, sigma_max=0.2, rolling=0.1)
        Traceback (most recent call last):
        ...
        mumodel.numeric.errors.ParameterError: rolling needs the moment balance (torque=True)
        """
        grains = check_int("grains", grains, 1, MAX_GRAINS)
        table = RANGES["envelope"]
        mu = table["mu-max"].check("mu_max", mu_max)
        sg = table["sigma-max"].check("sigma_max", sigma_max)
        tmu = mu if top_mu_max is None else table["top-mu-max"].check("top_mu_max", top_mu_max)
        r = None
        if rolling is not None:
            r = table["rolling"].check("rolling", rolling)
            if not torque:
                raise ParameterError("rolling needs the moment balance (torque=True)")
            if grains > MAX_GRAINS_ROLLING:
                raise ParameterError(
                    f"grains must be an integer in [1, {MAX_GRAINS_ROLLING}] with rolling "
                    f"resistance (got {grains})"
                )
        column = Packing.profile(
            grains=int(grains), mu0=mu, sigma=sg, alpha_deg=alpha_deg, mass=mass, P0=P0,
            top_mu=tmu, top_alpha_deg=top_alpha_deg,
        )  # fmt: skip
        return cls(column, cones, check_flag("torque", torque), r)

    @property
    def grains(self) -> int:
        """Number of grains ``N``."""
        return self.column.shape[1]

    def filled_mass(self) -> Array:
        """Mass of grains ``0..i``."""
        return np.cumsum(self.mass)

    def describe(self) -> dict[str, Any]:
        """JSON-friendly parameters."""
        return {
            "grains": self.grains,
            "mass": float(self.mass[0]),
            "alpha_deg": math.degrees(float(self.alpha[0])),
            "mu_max": float(self.mu_max[0]),
            "sigma_max": float(self.sigma_max[0]),
            "overweight": self.P0,
            "top_mu_max": self.top_mu_max,
            "top_alpha_deg": math.degrees(self.top_alpha),
            "cones": self.cones,
            "torque": self.torque,
            "rolling": self.rolling,
            "units": "forces in g (force / g), masses in g",
        }

    def truncated(self, grains: int) -> StaticProblem:
        """The top ``grains`` grains of this column."""
        return dataclasses.replace(self, column=self.column.top(grains))


@dataclass(frozen=True)
class Layout:
    """Positions of the unknowns in the variable vector (see the module docstring)."""

    grains: int
    rolling: bool

    @property
    def size(self) -> int:
        """Number of unknowns."""
        return 4 * self.grains + 1 + (2 * self.grains + 1 if self.rolling else 0)

    def P(self, i: int) -> int:
        return i

    def F(self, i: int) -> int:
        """``F_i``; ``i = -1`` is the top contact."""
        return 4 * self.grains if i < 0 else self.grains + i

    def N(self, i: int) -> int:
        return 2 * self.grains + i

    def W(self, i: int) -> int:
        return 3 * self.grains + i

    def C(self, i: int) -> int:
        """Rolling couple of contact ``i`` (``-1..N-1``)."""
        return 4 * self.grains + 2 + i

    def Cw(self, i: int) -> int:
        return 5 * self.grains + 2 + i


def grain_rows(a_prev: float, a: float) -> dict[str, dict[str, float]]:
    """Coefficients of grain ``i``'s balances in its unknowns (right sides: 0, ``m_i``, 0).

    Keys of the inner dicts, in this order where the coefficient is not zero: ``P_prev,
    F_prev, P, F, N, W, C_prev, C, Cw``.  Generated from the SymPy balances
    (:func:`mumodel.symbolic.codegen.grain_row_specs`).

    Examples
    --------
    >>> grain_rows(0.5, 0.5)["moment"]
    {'F_prev': -1.0, 'F': 1.0, 'W': -1.0, 'C_prev': 1.0, 'C': 1.0, 'Cw': 1.0}
    """
    rows: dict[str, dict[str, float]] = kern.grain_rows(a_prev, a)
    return rows


@dataclass(frozen=True)
class LinearSystem:
    """``a_eq x = b_eq``, ``a_ub x <= b_ub``, ``lower <= x <= upper`` (infinite where
    unbounded)."""

    __repr__ = short_repr

    a_eq: csr_matrix
    b_eq: Array
    a_ub: csr_matrix
    b_ub: Array
    lower: Array
    upper: Array
    layout: Layout

    @property
    def bounds_array(self) -> Array:
        """``(lower, upper)`` as an ``(n, 2)`` array."""
        return np.column_stack([self.lower, self.upper])


class _Rows:
    def __init__(self) -> None:
        self.r: list[int] = []
        self.c: list[int] = []
        self.v: list[float] = []
        self.rhs: list[float] = []

    def add(self, coeffs: dict[int, float], rhs: float) -> None:
        row = len(self.rhs)
        for col, val in coeffs.items():
            self.r.append(row)
            self.c.append(col)
            self.v.append(val)
        self.rhs.append(rhs)

    def matrix(self, ncols: int) -> tuple[csr_matrix, Array]:
        shape = (len(self.rhs), ncols)
        from scipy.sparse import coo_matrix  # deferred: SciPy costs 0.3 s of start-up

        mat = coo_matrix((self.v, (self.r, self.c)), shape=shape).tocsr()
        return mat, np.asarray(self.rhs, dtype=np.float64)


def linear_system(prob: StaticProblem) -> LinearSystem:
    """The balances and cones of ``prob`` as a linear system.

    Every contact force is capped at :data:`CAP_FACTOR` times the load ``P0 + sum(m)``.
    """
    n = prob.grains
    lay = Layout(n, prob.rolling is not None)
    p0 = prob.P0
    eq, ub = _Rows(), _Rows()
    for i in range(n):
        a_prev = prob.top_alpha if i == 0 else float(prob.alpha[i - 1])
        rows = grain_rows(a_prev, float(prob.alpha[i]))
        names = ["horizontal", "vertical"] + (["moment"] if prob.torque else [])
        for name in names:
            coeffs: dict[int, float] = {}
            rhs = float(prob.mass[i]) if name == "vertical" else 0.0
            for key, val in rows[name].items():
                if key == "P_prev":
                    if i == 0:
                        rhs -= val * p0
                        continue
                    col = lay.P(i - 1)
                elif key in ("C", "C_prev", "Cw"):
                    if not lay.rolling:
                        continue
                    col = {"C": lay.C(i), "C_prev": lay.C(i - 1), "Cw": lay.Cw(i)}[key]
                else:
                    col = {
                        "F_prev": lay.F(i - 1), "P": lay.P(i), "F": lay.F(i),
                        "N": lay.N(i), "W": lay.W(i),
                    }[key]  # fmt: skip
                coeffs[col] = coeffs.get(col, 0.0) + val
            eq.add(coeffs, rhs)
    lower, upper = np.full(lay.size, -np.inf), np.full(lay.size, np.inf)
    paper = prob.cones == "paper"
    cap = CAP_FACTOR * prob.load
    for i in range(n):
        lower[lay.P(i)], upper[lay.P(i)] = 0.0, cap
        lower[lay.N(i)] = 0.0
        mu, sg = float(prob.mu_max[i]), float(prob.sigma_max[i])
        ub.add({lay.F(i): 1.0, lay.P(i): -mu}, 0.0)
        ub.add({lay.W(i): 1.0, lay.N(i): -sg}, 0.0)
        if paper:
            lower[lay.F(i)] = lower[lay.W(i)] = 0.0
        else:
            ub.add({lay.F(i): -1.0, lay.P(i): -mu}, 0.0)
            ub.add({lay.W(i): -1.0, lay.N(i): -sg}, 0.0)
    top = prob.top_mu_max * p0
    lower[lay.F(-1)], upper[lay.F(-1)] = (0.0, top) if paper else (-top, top)
    if lay.rolling:
        rr = float(prob.rolling or 0.0)
        lower[lay.C(-1)], upper[lay.C(-1)] = -rr * p0, rr * p0
        for i in range(n):
            for sign in (1.0, -1.0):
                ub.add({lay.C(i): sign, lay.P(i): -rr}, 0.0)
                ub.add({lay.Cw(i): sign, lay.N(i): -rr}, 0.0)
    a_eq, b_eq = eq.matrix(lay.size)
    a_ub, b_ub = ub.matrix(lay.size)
    return LinearSystem(a_eq, b_eq, a_ub, b_ub, lower, upper, lay)


def _state(sys_: LinearSystem, x: Array, unit: float = 1.0) -> ForceProfile:
    """``x`` (in the system's units) as a witness in units of ``unit`` g, with its largest
    relative violation (:func:`mumodel.numeric.envelope_lp.violation`); its couples are zeros
    without rolling."""
    lay, n = sys_.layout, sys_.layout.grains
    worst = violation(sys_.a_eq, sys_.b_eq, sys_.a_ub, sys_.b_ub, sys_.lower, sys_.upper, x)
    y = x * unit
    zeros = np.zeros(n)
    return ForceProfile(
        P=y[:n].copy(),
        F=y[n : 2 * n].copy(),
        N=y[2 * n : 3 * n].copy(),
        W=y[3 * n : 4 * n].copy(),
        F_top=float(y[lay.F(-1)]),
        C=y[lay.C(0) : lay.C(0) + n].copy() if lay.rolling else zeros,
        Cw=y[lay.Cw(0) : lay.Cw(0) + n].copy() if lay.rolling else zeros.copy(),
        C_top=float(y[lay.C(-1)]) if lay.rolling else 0.0,
        residual=worst,
    )


STATUSES_MIN = ("optimal", "at_most")
"""``optimal``; ``at_most``: every optimum found needs a contact force at the cap, so the
minimum is at most the value shown (not met by any column the tests know)."""
STATUSES_MAX = ("optimal", "at_least", "unbounded")
"""``optimal``; ``at_least``: finite (no self-stress ray) but beyond the cap of
:data:`CAP_FACTOR` times the load, at least the value shown (a checked configuration
attains it); ``unbounded``: a self-stress ray raises the contact force without limit."""


@dataclass(frozen=True)
class Envelope(FrozenArrays):
    """Minimum and maximum of every contact force ``P_{i,i+1}`` over the admissible set.

    Attributes
    ----------
    problem : StaticProblem
    lower, upper : ndarray (N,)
        The extremes (``nan`` where the maximum is unbounded); read with the statuses.
    status_min, status_max : tuple of str
        Per contact, one of :data:`STATUSES_MIN` and :data:`STATUSES_MAX`.
    residual : float
        Largest relative constraint violation of the configurations attaining the values
        (each checked against :data:`RESIDUAL_TOLERANCE`).
    """

    problem: StaticProblem
    lower: Array
    upper: Array
    status_min: tuple[str, ...]
    status_max: tuple[str, ...]
    residual: float

    def as_dict(self) -> dict[str, Any]:
        """The JSON payload of ``mumodel envelope``."""

        return {
            "parameters": self.problem.describe(),
            "filled_mass": self.problem.filled_mass().tolist(),
            "min": [finite_or_none(v) for v in self.lower],
            "max": [finite_or_none(v) for v in self.upper],
            "status_min": list(self.status_min),
            "status_max": list(self.status_max),
            "residual": self.residual,
        }


def _first_infeasible(prob: StaticProblem) -> int:
    """Smallest ``k`` such that grains ``0..k`` admit no configuration (bisection)."""
    lo, hi = 0, prob.grains - 1  # column of hi+1 grains is infeasible
    while lo < hi:
        mid = (lo + hi) // 2
        _, sub, _ = _scaled(prob.truncated(mid + 1))
        if sub.solve_cost(np.zeros(sub.size), "a configuration").status == "infeasible":
            hi = mid
        else:
            lo = mid + 1
    return lo


def _infeasible_error(prob: StaticProblem) -> InadmissibleError:
    k = _first_infeasible(prob)
    return InadmissibleError(
        f"no admissible force configuration: the column of grains 0..{k} cannot be held at "
        f"contact ({k},{k + 1}) with these bounds ({prob.cones} cones"
        f"{', moment balance' if prob.torque else ''}"
        f"{f', rolling {prob.rolling:g}' if prob.rolling is not None else ''})"
    )


def _scaled(prob: StaticProblem) -> tuple[LinearSystem, Programmes, float]:
    """The system and the programmes of ``prob`` in units of its mean grain mass (forces near
    the top of order 1, so that HiGHS's absolute tolerances are small against every grain's
    balances), and that unit."""
    unit = float(prob.mass.mean())
    sys_ = linear_system(dataclasses.replace(prob, column=prob.column.scaled(unit)))
    lp = Programmes(sys_.a_eq, sys_.b_eq, sys_.a_ub, sys_.b_ub, sys_.lower, sys_.upper)
    return sys_, lp, unit


def _extreme(
    lp: Programmes, sys_: LinearSystem, contact: int, sense: float
) -> tuple[str, Array, float]:
    """``(status, checked configuration, its relative violation)`` of one extreme (statuses
    as in :class:`Envelope`), by :func:`~mumodel.numeric.envelope_lp.extreme` with every
    contact force capped and the sum of the contact forces as the second stage's cost."""
    n = sys_.layout.grains
    settle = np.zeros(lp.size)
    settle[:n] = 1.0
    what = f"{'min' if sense > 0 else 'max'} P at contact {contact}"
    return extreme(lp, sys_.layout.P(contact), sense, np.arange(n), settle, what)


RAY_WINDOW = 3
"""A self-stress ray through contact ``i`` is looked for among the contacts ``i - 3 .. i + 3``
(the rays of these columns load one to three neighbouring contacts)."""
RAY_THRESHOLD = 1e-6
"""A ray counts when its normal force at the contact is at least this (its largest is 1)."""


def _can_start(prob: StaticProblem, k: int) -> bool:
    """Whether grain ``k`` can be the top of a self-stress: loaded only through contact
    ``k`` and its wall, with no weight (a necessary condition for any ray whose first loaded
    contact is ``k``).

    Per unit ``P_k`` with ``f = F_k / P_k`` (``s, c`` the sine and cosine of contact ``k``):
    the wall carries ``N = s - c f >= 0`` and ``W = -(c + s f)``, so the wall's cone needs
    ``|c + s f| <= sigma N`` (with the paper's senses ``W >= 0``, impossible for ``f >= 0``);
    the moment balance needs ``|f (1 + s) + c| <= R (1 + N)`` (the couples of contact ``k``
    and of the wall; ``R = 0`` without rolling).  Each is linear in ``f``: the condition is
    an intersection of intervals.
    """
    s, c = math.sin(float(prob.alpha[k])), math.cos(float(prob.alpha[k]))
    mu, sg = float(prob.mu_max[k]), float(prob.sigma_max[k])
    # rows (a, b): a f <= b
    rows = [(1.0, mu), (-1.0, 0.0 if prob.cones == "paper" else mu), (c, s)]
    if prob.cones == "paper":
        rows.append((s, -c))  # W >= 0
    rows += [(s + sg * c, sg * s - c), (-s + sg * c, sg * s + c)]
    if prob.torque:
        r = float(prob.rolling or 0.0)
        rows += [(1 + s + r * c, r * (1 + s) - c), (-(1 + s) + r * c, r * (1 + s) + c)]
    lo, hi, eps = -math.inf, math.inf, 1e-12
    for a_, b_ in rows:
        if a_ > eps:
            hi = min(hi, b_ / a_)
        elif a_ < -eps:
            lo = max(lo, b_ / a_)
        elif b_ < -eps:
            return False
    return lo <= hi + eps


def _window_ray(prob: StaticProblem, i: int) -> tuple[bool, float]:
    """A checked self-stress with ``P[i] > 0`` among the contacts near ``i``:
    ``(found, its relative violation)``."""
    n = prob.grains
    lo, hi = max(0, i - RAY_WINDOW), min(n - 1, i + RAY_WINDOW)
    last = min(hi + 1, n - 1)  # the grain below contact hi carries it, if there is one
    k = slice(lo, last + 1)
    c = prob.column
    top_alpha = c.top_alpha if lo == 0 else c.alpha[:, lo - 1]
    unloaded = Packing(
        c.mu[:, k], c.sigma[:, k], c.alpha[:, k], np.ones((1, last + 1 - lo)), np.zeros(1),
        top_alpha, np.zeros(1),
    )  # fmt: skip
    sub = dataclasses.replace(prob, column=unloaded)
    sys_ = linear_system(sub)
    lower = np.where(np.isfinite(sys_.lower), 0.0, -np.inf)
    upper = np.where(np.isfinite(sys_.upper), 0.0, np.inf)
    m = sub.grains
    upper[:m] = 1.0  # no cap in the cone: the box only normalises the ray
    if last > hi:
        upper[m - 1] = 0.0  # the window's last contact carries nothing
    cone = Programmes(
        sys_.a_eq, np.zeros(sys_.a_eq.shape[0]), sys_.a_ub, np.zeros(sys_.a_ub.shape[0]),
        lower, upper,
    )  # fmt: skip
    try:
        sol = cone.solve(i - lo, -1.0)
    except SolverFailureError:
        return False, 0.0
    if sol.status != "optimal":
        return False, 0.0
    return bool(sol.x[i - lo] >= RAY_THRESHOLD), sol.violation


def require_problem(prob: object) -> StaticProblem:
    """``prob`` when it is a :class:`StaticProblem`, else a :class:`ParameterError` naming
    ``prob`` (the argument of every programme on the column)."""
    if not isinstance(prob, StaticProblem):
        raise ParameterError(
            f"prob must be a StaticProblem (StaticProblem.build; got {type(prob).__name__})"
        )
    return prob


def self_stress(prob: StaticProblem) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Which maxima are unbounded, and which are proven finite, on the recession cone.

    The maximum of ``P[i]`` is unbounded exactly when the unloaded column (no weight, no
    overweight, every bound that scales with a load zero) admits a self-stress with
    ``P[i] > 0``: a configuration that can be added to any other in any amount.  The cone
    has no loads and no cap in it: its coefficients are the balances' sines and cosines and
    the friction bounds.

    * Proven finite: no grain at or above contact ``i`` can be the top of a self-stress
      (:func:`_can_start`, closed form).  With the paper's senses no grain can (its wall
      would pull it down), so every maximum is finite; with the moment balance and no
      rolling, grain ``k`` can only if ``tan(45 deg - alpha/2) <= min(mu_max, sigma_max)``.
    * Unbounded: a self-stress with ``P[i] >= RAY_THRESHOLD`` is found among the contacts
      ``i - RAY_WINDOW .. i + RAY_WINDOW`` (a linear programme on that piece of the cone, its
      optimum checked against every constraint to the tolerance).
    * Neither: a self-stress could start above ``i`` but none near ``i`` loads it.

    Returns
    -------
    unbounded, finite : ndarray of bool (N,)

    Examples
    --------
    >>> prob = StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25, cones="coulomb")
    >>> [m.tolist() for m in self_stress(prob)]  # atan 0.65 + atan 0.25 > 90 - 45 degrees
    [[True, True, True], [False, False, False]]
    >>> [m.tolist() for m in self_stress(dataclasses.replace(prob, torque=True))]
    [[False, False, False], [True, True, True]]
    """
    n = require_problem(prob).grains
    starts = np.array([_can_start(prob, k) for k in range(n)])
    finite = ~np.logical_or.accumulate(starts)
    unbounded = np.zeros(n, dtype=bool)
    cache: dict[bytes, bool] = {}
    for i in (int(k) for k in np.flatnonzero(~finite)):
        lo, hi = max(0, i - RAY_WINDOW), min(n - 1, i + RAY_WINDOW + 1)
        key = (
            b"".join(
                np.asarray(a[lo : hi + 1]).tobytes()
                for a in (prob.alpha, prob.mu_max, prob.sigma_max)
            )
            + repr((i - lo, lo == 0, hi == n - 1, prob.top_alpha if lo == 0 else 0)).encode()
        )
        if key not in cache:
            cache[key] = _window_ray(prob, i)[0]
        unbounded[i] = cache[key]
    return unbounded, finite


def envelope(
    prob: StaticProblem,
    *,
    progress: Callable[[int], object] | None = None,
    executor: Executor | None = None,
) -> Envelope:
    """Minimum and maximum of every ``P_{i,i+1}`` (up to ``2N`` linear programmes).

    The unbounded maxima are decided first (:func:`self_stress`); the other ``2N`` extremes
    are solved in two sweeps from the bottom contact up, each warm-started from the previous
    optimum (:class:`~mumodel.numeric.envelope_lp.Programmes`).  Statuses: see
    :class:`Envelope`.

    Parameters
    ----------
    progress : callable, optional
        Called with the number of programmes finished since its last call (the maxima swept
        by a worker count when they are done).
    executor : concurrent.futures.Executor, optional
        Where the maxima are swept while this process solves the minima
        (:func:`mumodel.numeric.pool.process_pool`, say); without one both sweeps run here.

    Raises
    ------
    InadmissibleError
        No configuration exists; names the first contact where none does.
    """
    check_executor(executor)
    n = require_problem(prob).grains
    unbounded, _ = self_stress(prob)
    jobs_min = [(i, 1.0) for i in reversed(range(n))]
    jobs_max = [(i, -1.0) for i in reversed(range(n)) if not unbounded[i]]
    tick = progress or (lambda k: None)
    tick(n - len(jobs_max))
    if executor is not None and jobs_max:
        task = run(executor, "envelope maxima", _sweep, prob, jobs_max, None)
        mins = _sweep(prob, jobs_min, tick)
        maxs = result(task, "envelope maxima")
        tick(len(maxs))
    else:
        mins = _sweep(prob, jobs_min, tick)
        maxs = _sweep(prob, jobs_max, tick)
    if any(st == "infeasible" for st, _, _ in (*mins.values(), *maxs.values())):
        raise _infeasible_error(prob)
    lower, upper = np.full(n, np.nan), np.full(n, np.nan)
    smin, smax = [], []
    worst = 0.0
    for i in range(n):
        st, value, residual = mins[i]
        smin.append(st)
        lower[i] = value
        worst = max(worst, residual)
        if unbounded[i]:
            smax.append("unbounded")
            continue
        st, value, residual = maxs[i]
        smax.append(st)
        upper[i] = value
        worst = max(worst, residual)
    return Envelope(prob, lower, upper, tuple(smin), tuple(smax), worst)


PARALLEL_GRAINS = 100
"""Columns from this length on are worth sweeping their maxima in a worker process (below,
starting one costs more than it saves)."""


def _sweep(
    prob: StaticProblem,
    jobs: list[tuple[int, float]],
    tick: Callable[[int], object] | None,
) -> dict[int, tuple[str, float, float]]:
    """``{contact: (status, value in g, violation)}`` of the extremes ``jobs``, in order, on
    one warm-started HiGHS model; ``tick(1)`` after each."""
    sys_, lp, unit = _scaled(prob)
    out: dict[int, tuple[str, float, float]] = {}
    for contact, sense in jobs:
        st, x, worst = _extreme(lp, sys_, contact, sense)
        if st == "infeasible":
            out[contact] = (st, math.nan, 0.0)
            break
        # P >= 0 is a constraint: an optimum a hair below 0 (the solver's tolerance, checked
        # by the violation) is the bound 0, not a contact in tension
        value = float(x[sys_.layout.P(contact)]) * unit
        out[contact] = (st, value if value > 0 else 0.0, worst)
        if tick is not None:
            tick(1)
    return out


def witness(prob: StaticProblem, contact: int, sense: str = "min") -> ForceProfile:
    """The force configuration that attains the minimum (or maximum) of ``P`` at ``contact``.

    For a maximum beyond the cap (status ``at_least``) it is the configuration that attains
    the lower bound.

    Examples
    --------
    >>> prob = StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25, torque=True)
    >>> w = witness(prob, 2)
    >>> bool(w.residual < 1e-9), round(float(w.P[2]), 3)
    (True, 20.585)
    """
    n = require_problem(prob).grains
    contact = check_int("witness contact", contact, 0, n - 1)
    if sense not in ("min", "max"):
        raise ParameterError(f"sense must be min or max (got {sense!r})")
    if sense == "max" and self_stress(prob)[0][contact]:
        raise InadmissibleError(
            f"the maximum of P at contact {contact} is unbounded (a self-stress ray exists)"
        )
    sys_, lp, unit = _scaled(prob)
    st, x, _ = _extreme(lp, sys_, int(contact), 1.0 if sense == "min" else -1.0)
    if st == "infeasible":
        raise _infeasible_error(prob)
    return _state(sys_, x, unit)
