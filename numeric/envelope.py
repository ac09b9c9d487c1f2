"""Admissible-force envelopes of the zigzag column: the full static problem as linear programmes.

Every contact ``i`` carries a normal force ``P[i] >= 0`` and an independent tangential force
``F[i]``; every wall contact a normal force ``N[i] >= 0`` and a tangential force ``W[i]``; with
rolling resistance a couple ``r C[i]`` per contact and ``r Cw[i]`` per wall contact.  The
balances of grain ``i`` (local frame, forces in mass units; derived in
:mod:`mumodel.symbolic.model.statics`, whose coefficients a test compares with :func:`grain_rows`)::

    horizontal  N_i - sin a' P_{i-1} + cos a' F_{i-1} - sin a P_i + cos a F_i = 0
    vertical    W_i - cos a' P_{i-1} - sin a' F_{i-1} + cos a P_i + sin a F_i = m_i
    moment      F_i - F_{i-1} - W_i + C_i + C_{i-1} + Cw_i = 0          (with --torque)

with ``a = alpha_i``, ``a' = alpha_{i-1}`` (the top contact's angle for grain 0) and
``P_{-1} = P_0`` given.  Cones: ``paper`` (``0 <= F <= mu_max P``, ``0 <= W <= sigma_max N``:
exactly the set of mu-model solutions over all profiles in the bounds) or ``coulomb``
(``|F| <= mu_max P``, ``|W| <= sigma_max N``).  Rolling: ``|C| <= R P``, ``|Cw| <= R N``.

For every contact the minimum and the maximum of ``P[i]`` is a linear programme solved by
``scipy.optimize.linprog(method="highs")``, in units of the column's load; optima are
polished (the balances re-solved grain by grain) and their residuals checked.  A maximum is
``unbounded`` when HiGHS finds a ray (a self-stress the walls can wedge without limit) or when
it needs a force at the cap of :data:`UNBOUNDED_FACTOR` times the load.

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
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from scipy.sparse import csr_matrix

from mumodel.numeric.errors import InadmissibleError, MuModelError, ParameterError
from mumodel.numeric.limits import ENVELOPE_GRAINS_MAX, check_static_problem

__all__ = [
    "CONES",
    "MAX_GRAINS",
    "RESIDUAL_TOLERANCE",
    "UNBOUNDED_FACTOR",
    "Envelope",
    "ForceState",
    "Layout",
    "LinearSystem",
    "StaticProblem",
    "envelope",
    "grain_rows",
    "linear_system",
    "witness",
]

Array = NDArray[np.float64]

CONES = ("paper", "coulomb")
MAX_GRAINS = ENVELOPE_GRAINS_MAX
"""Largest column the envelope accepts (2N programmes of about 4N variables each)."""
RESIDUAL_TOLERANCE = 1e-9
"""Relative balance residual above which an optimum is rejected."""
UNBOUNDED_FACTOR = 1e6
"""Cap of every contact force, in units of the column's load (overweight + weight).  A maximum
that needs a force at the cap is reported as unbounded: wedged self-stresses can grow by a
constant factor per grain, and bounds beyond a million times the load mean nothing physically
(and are beyond what HiGHS resolves in double precision)."""


class SolverFailureError(MuModelError):
    """HiGHS returned a point that does not satisfy the balances to the tolerance."""


def _finite(name: str, value: float) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number (got {value!r})") from None
    if not math.isfinite(x):
        raise ParameterError(f"{name} must be a finite number (got {value!r})")
    return x


def _nonneg(name: str, value: float) -> float:
    x = _finite(name, value)
    if x < 0:
        raise ParameterError(f"{name} must be >= 0 (got {x:g})")
    return x


def _angle(name: str, deg: float) -> float:
    x = _finite(name, deg)
    if not 0 < x < 90:
        raise ParameterError(f"{name} must lie in (0, 90) degrees (got {x:g})")
    return math.radians(x)


@dataclass(frozen=True)
class StaticProblem:
    """A column of ``N`` grains with bounds on friction instead of fixed coefficients.

    Attributes
    ----------
    alpha, mass, mu_max, sigma_max : ndarray (N,)
        Contact angles (rad), grain masses (g), Coulomb bounds of contacts and walls.
    top_alpha, top_mu_max, P0 : float
        Angle and friction bound of the top contact ``(-1, 0)``, and its normal force.
    cones : {"paper", "coulomb"}
        Friction senses of the paper, or full Coulomb cones.
    torque : bool
        Impose the moment balance of every grain.
    rolling : float or None
        Rolling resistance ``R`` (needs ``torque``); ``None`` for none.
    """

    alpha: Array
    mass: Array
    mu_max: Array
    sigma_max: Array
    top_alpha: float
    top_mu_max: float
    P0: float
    cones: str = "paper"
    torque: bool = False
    rolling: float | None = None

    def __post_init__(self) -> None:
        check_static_problem(self, CONES)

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
        """Validate scalar parameters of a homogeneous column.

        Examples
        --------
        >>> StaticProblem.build(grains=2, mu_max=0.5, sigma_max=0.2, rolling=0.1)
        Traceback (most recent call last):
        ...
        mumodel.numeric.errors.ParameterError: rolling needs the moment balance (--torque)
        """
        if isinstance(grains, bool) or not isinstance(grains, (int, np.integer)):
            raise ParameterError(f"grains must be an integer in [1, {MAX_GRAINS}] (got {grains!r})")
        if not 1 <= grains <= MAX_GRAINS:
            raise ParameterError(f"grains must be an integer in [1, {MAX_GRAINS}] (got {grains})")
        if cones not in CONES:
            raise ParameterError(f"cones must be one of {', '.join(CONES)} (got {cones!r})")
        mu = _nonneg("mu-max", mu_max)
        sg = _nonneg("sigma-max", sigma_max)
        m = _finite("mass", mass)
        if m <= 0:
            raise ParameterError(f"mass must be > 0 (got {m:g})")
        a = _angle("alpha", alpha_deg)
        ta = a if top_alpha_deg is None else _angle("top-alpha", top_alpha_deg)
        tmu = mu if top_mu_max is None else _nonneg("top-mu-max", top_mu_max)
        p0 = _nonneg("overweight", P0)
        r = None
        if rolling is not None:
            r = _nonneg("rolling", rolling)
            if not torque:
                raise ParameterError("rolling needs the moment balance (--torque)")
        n = int(grains)
        full = np.full
        return cls(
            full(n, a), full(n, m), full(n, mu), full(n, sg), ta, tmu, p0, cones, bool(torque), r
        )

    @property
    def grains(self) -> int:
        """Number of grains ``N``."""
        return int(self.alpha.shape[0])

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
        k = slice(0, grains)
        return StaticProblem(
            self.alpha[k], self.mass[k], self.mu_max[k], self.sigma_max[k], self.top_alpha,
            self.top_mu_max, self.P0, self.cones, self.torque, self.rolling,
        )  # fmt: skip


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

    Keys of the inner dicts: ``P_prev, F_prev, P, F, N, W, C_prev, C, Cw``.

    Examples
    --------
    >>> grain_rows(0.5, 0.5)["moment"]
    {'F': 1.0, 'F_prev': -1.0, 'W': -1.0, 'C': 1.0, 'C_prev': 1.0, 'Cw': 1.0}
    """
    sp_, cp_, s, c = math.sin(a_prev), math.cos(a_prev), math.sin(a), math.cos(a)
    return {
        "horizontal": {"N": 1.0, "P_prev": -sp_, "F_prev": cp_, "P": -s, "F": c},
        "vertical": {"W": 1.0, "P_prev": -cp_, "F_prev": -sp_, "P": c, "F": s},
        "moment": {"F": 1.0, "F_prev": -1.0, "W": -1.0, "C": 1.0, "C_prev": 1.0, "Cw": 1.0},
    }


@dataclass(frozen=True)
class LinearSystem:
    """``a_eq x = b_eq``, ``a_ub x <= b_ub``, ``bounds`` (one pair per unknown)."""

    a_eq: csr_matrix
    b_eq: Array
    a_ub: csr_matrix
    b_ub: Array
    bounds: list[tuple[float | None, float | None]]
    layout: Layout

    @cached_property
    def bounds_array(self) -> Array:
        """``bounds`` as an ``(n, 2)`` array, infinite where unbounded."""
        return np.array(
            [
                (-np.inf if lo is None else lo, np.inf if hi is None else hi)
                for lo, hi in self.bounds
            ],
            dtype=np.float64,
        )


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

    Every contact force is capped at :data:`UNBOUNDED_FACTOR` times the load ``P0 + sum(m)``.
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
    bounds: list[tuple[float | None, float | None]] = [(None, None)] * lay.size
    paper = prob.cones == "paper"
    cap = UNBOUNDED_FACTOR * (prob.P0 + float(prob.mass.sum()))
    for i in range(n):
        bounds[lay.P(i)] = (0.0, cap)
        bounds[lay.N(i)] = (0.0, None)
        mu, sg = float(prob.mu_max[i]), float(prob.sigma_max[i])
        ub.add({lay.F(i): 1.0, lay.P(i): -mu}, 0.0)
        ub.add({lay.W(i): 1.0, lay.N(i): -sg}, 0.0)
        if paper:
            bounds[lay.F(i)] = (0.0, None)
            bounds[lay.W(i)] = (0.0, None)
        else:
            ub.add({lay.F(i): -1.0, lay.P(i): -mu}, 0.0)
            ub.add({lay.W(i): -1.0, lay.N(i): -sg}, 0.0)
    top = prob.top_mu_max * p0
    bounds[lay.F(-1)] = (0.0, top) if paper else (-top, top)
    if lay.rolling:
        rr = float(prob.rolling or 0.0)
        bounds[lay.C(-1)] = (-rr * p0, rr * p0)
        for i in range(n):
            for sign in (1.0, -1.0):
                ub.add({lay.C(i): sign, lay.P(i): -rr}, 0.0)
                ub.add({lay.Cw(i): sign, lay.N(i): -rr}, 0.0)
    a_eq, b_eq = eq.matrix(lay.size)
    a_ub, b_ub = ub.matrix(lay.size)
    return LinearSystem(a_eq, b_eq, a_ub, b_ub, bounds, lay)


@dataclass(frozen=True)
class ForceState:
    """One admissible force configuration (mass units).

    Attributes
    ----------
    P, F, N, W : ndarray (N,)
        Normal and tangential forces of contact ``i`` and of the wall on grain ``i``.
    F_top : float
        Tangential force of the top contact.
    C, Cw : ndarray (N,)
        Rolling couples over the radius (zeros without rolling).
    C_top : float
        Couple of the top contact.
    residual : float
        Largest balance residual relative to the largest force or weight.
    """

    P: Array
    F: Array
    N: Array
    W: Array
    F_top: float
    C: Array
    Cw: Array
    C_top: float
    residual: float

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly form."""
        return {
            "P": self.P.tolist(), "F": self.F.tolist(), "N": self.N.tolist(),
            "W": self.W.tolist(), "F_top": self.F_top, "C": self.C.tolist(),
            "Cw": self.Cw.tolist(), "C_top": self.C_top, "residual": self.residual,
        }  # fmt: skip


def _state(sys_: LinearSystem, x: Array) -> ForceState:
    lay, n = sys_.layout, sys_.layout.grains
    scale = max(float(np.abs(x).max(initial=0.0)), float(np.abs(sys_.b_eq).max(initial=0.0)), 1.0)
    res_eq = float(np.abs(sys_.a_eq @ x - sys_.b_eq).max(initial=0.0))
    res_ub = float(np.maximum(sys_.a_ub @ x - sys_.b_ub, 0.0).max(initial=0.0))
    lo, hi = sys_.bounds_array[:, 0], sys_.bounds_array[:, 1]
    res_b = float(
        max(np.maximum(lo - x, 0).max(initial=0.0), np.maximum(x - hi, 0).max(initial=0.0))
    )
    zeros = np.zeros(n)
    sl = slice(0, n)
    return ForceState(
        P=x[sl].copy(),
        F=x[n : 2 * n].copy(),
        N=x[2 * n : 3 * n].copy(),
        W=x[3 * n : 4 * n].copy(),
        F_top=float(x[lay.F(-1)]),
        C=x[lay.C(0) : lay.C(0) + n].copy() if lay.rolling else zeros,
        Cw=x[lay.Cw(0) : lay.Cw(0) + n].copy() if lay.rolling else zeros.copy(),
        C_top=float(x[lay.C(-1)]) if lay.rolling else 0.0,
        residual=max(res_eq, res_ub, res_b) / scale,
    )


def _solve(sys_: LinearSystem, cost: Array, options: dict[str, Any] | None = None) -> Any:
    from scipy.optimize import linprog  # deferred: SciPy costs 0.3 s of start-up

    return linprog(
        cost,
        A_ub=sys_.a_ub,
        b_ub=sys_.b_ub,
        A_eq=sys_.a_eq,
        b_eq=sys_.b_eq,
        bounds=sys_.bounds_array,
        method="highs",
        options=_ATTEMPTS[0] if options is None else options,
    )


# HiGHS's dual simplex with devex pricing first (about 1.5x faster here than its default
# pricing, same optima); on a solve error or a residual above the tolerance the programme is
# solved again without presolve (slower, but its residuals stay near rounding)
_ATTEMPTS: tuple[dict[str, Any], ...] = (
    {"simplex_dual_edge_weight_strategy": "devex"},
    {"presolve": False},
)

_STATUS = {0: "optimal", 2: "infeasible", 3: "unbounded"}


@dataclass(frozen=True)
class Envelope:
    """Minimum and maximum of every contact force ``P_{i,i+1}`` over the admissible set.

    Attributes
    ----------
    problem : StaticProblem
    lower, upper : ndarray (N,)
        The extremes (``nan`` where the programme has no optimum, see the statuses).
    status_min, status_max : tuple of str
        ``optimal``, ``unbounded`` or ``infeasible`` per contact.
    residual : float
        Largest relative balance residual of the optima (each checked against
        :data:`RESIDUAL_TOLERANCE`).
    """

    problem: StaticProblem
    lower: Array
    upper: Array
    status_min: tuple[str, ...]
    status_max: tuple[str, ...]
    residual: float

    def as_dict(self) -> dict[str, Any]:
        """The JSON payload of ``mumodel envelope``."""

        def opt(a: Array) -> list[float | None]:
            return [None if not math.isfinite(v) else float(v) for v in a]

        return {
            "parameters": self.problem.describe(),
            "filled_mass": self.problem.filled_mass().tolist(),
            "min": opt(self.lower),
            "max": opt(self.upper),
            "status_min": list(self.status_min),
            "status_max": list(self.status_max),
            "residual": self.residual,
        }


def _first_infeasible(prob: StaticProblem) -> int:
    """Smallest ``k`` such that grains ``0..k`` admit no configuration (bisection)."""
    lo, hi = 0, prob.grains - 1  # column of hi+1 grains is infeasible
    while lo < hi:
        mid = (lo + hi) // 2
        sub = linear_system(prob.truncated(mid + 1))
        if _solve(sub, np.zeros(sub.layout.size)).status == 2:
            hi = mid
        else:
            lo = mid + 1
    return lo


@dataclass(frozen=True)
class _Polisher:
    """Per grain: the columns of the unknowns its balances determine, the inverse of their
    coefficient matrix, and the coefficients of the other unknowns (built once per system)."""

    dep: tuple[tuple[int, ...], ...]
    inverse: tuple[Array, ...]
    known: tuple[tuple[tuple[int, ...], Array], ...]
    rhs: tuple[Array, ...]


def _polisher(prob: StaticProblem, lay: Layout) -> _Polisher:
    dep_names = ["F", "N", "W"] if prob.torque else ["N", "W"]
    names = ["horizontal", "vertical"] + (["moment"] if prob.torque else [])
    deps, invs, knowns, rhss = [], [], [], []
    for i in range(prob.grains):
        a_prev = prob.top_alpha if i == 0 else float(prob.alpha[i - 1])
        rows = grain_rows(a_prev, float(prob.alpha[i]))
        col = {
            "F_prev": lay.F(i - 1), "P": lay.P(i), "F": lay.F(i), "N": lay.N(i), "W": lay.W(i),
            "P_prev": lay.P(i - 1) if i > 0 else -1,
            "C": lay.C(i) if lay.rolling else -2, "C_prev": lay.C(i - 1) if lay.rolling else -2,
            "Cw": lay.Cw(i) if lay.rolling else -2,
        }  # fmt: skip
        mat = np.zeros((len(names), len(dep_names)))
        rhs = np.zeros(len(names))
        other_cols = sorted({col[k] for r in rows.values() for k in r if k not in dep_names} - {-2})
        coef = np.zeros((len(names), len(other_cols)))
        for r, name in enumerate(names):
            rhs[r] = float(prob.mass[i]) if name == "vertical" else 0.0
            for key, val in rows[name].items():
                if key in dep_names:
                    mat[r, dep_names.index(key)] = val
                elif col[key] == -1:  # the overweight
                    rhs[r] -= val * prob.P0
                elif col[key] != -2:
                    coef[r, other_cols.index(col[key])] += val
        deps.append(tuple(col[k] for k in dep_names))
        invs.append(np.asarray(np.linalg.inv(mat), dtype=np.float64))
        knowns.append((tuple(other_cols), coef))
        rhss.append(rhs)
    return _Polisher(tuple(deps), tuple(invs), tuple(knowns), tuple(rhss))


def _polish(pol: _Polisher, x: Array) -> Array:
    """Recompute the unknowns the balances determine, grain by grain from the top.

    HiGHS satisfies the balances to its feasibility tolerance (about 1e-8 on long columns).
    The balances of grain ``i`` fix ``N_i, W_i`` (and ``F_i`` with the moment balance) given
    the rest; solving them exactly leaves the optimised ``P`` unchanged and moves the others by
    that tolerance, after which every balance holds to rounding.
    """
    y = x.copy()
    for dep, inv, (cols, coef), rhs in zip(pol.dep, pol.inverse, pol.known, pol.rhs, strict=True):
        y[list(dep)] = inv @ (rhs - coef @ y[list(cols)])
    return y


def _optimum(pol: _Polisher, sys_: LinearSystem, cost: Array, what: str) -> tuple[str, Array]:
    """``(status, polished optimum)`` of one programme; retries without presolve if needed."""
    message = ""
    for options in _ATTEMPTS:
        res = _solve(sys_, cost, options)
        if res.status == 2:
            return "infeasible", np.zeros(0)
        if res.status == 3 or (res.status == 0 and _at_cap(sys_, res.x)):
            return "unbounded", np.zeros(0)
        message = str(res.message)
        if res.status == 0:
            x = _polish(pol, res.x)
            residual = _state(sys_, x).residual
            if residual <= RESIDUAL_TOLERANCE:
                return "optimal", x
            message = f"the optimum violates the balances by {residual:.3g} (relative)"
    raise SolverFailureError(f"{what}: {message}; tolerance {RESIDUAL_TOLERANCE:g}")


def _check(sys_: LinearSystem, x: Array, what: str) -> float:
    state = _state(sys_, x)
    if state.residual > RESIDUAL_TOLERANCE:
        raise SolverFailureError(
            f"the optimum of {what} violates the balances by {state.residual:.3g} (relative); "
            f"tolerance {RESIDUAL_TOLERANCE:g}"
        )
    return state.residual


def _infeasible_error(prob: StaticProblem) -> InadmissibleError:
    k = _first_infeasible(prob)
    return InadmissibleError(
        f"no admissible force configuration: the column of grains 0..{k} cannot be held at "
        f"contact ({k},{k + 1}) with these bounds ({prob.cones} cones"
        f"{', moment balance' if prob.torque else ''}"
        f"{f', rolling {prob.rolling:g}' if prob.rolling is not None else ''})"
    )


def _scaled(prob: StaticProblem) -> tuple[StaticProblem, float]:
    """``prob`` in units of its load ``P0 + sum(m)`` (HiGHS is most accurate at forces ~ 1)."""
    load = prob.P0 + float(prob.mass.sum())
    return dataclasses.replace(prob, mass=prob.mass / load, P0=prob.P0 / load), load


def _at_cap(sys_: LinearSystem, x: Array) -> bool:
    n = sys_.layout.grains
    cap = sys_.bounds[0][1]
    return cap is not None and bool(np.any(x[:n] >= cap * (1 - 1e-9)))


def envelope(prob: StaticProblem) -> Envelope:
    """Minimum and maximum of every ``P_{i,i+1}`` (``2N`` linear programmes).

    A maximum is ``unbounded`` when HiGHS finds a ray or when the optimum needs a contact force
    at the cap of :data:`UNBOUNDED_FACTOR` times the load (no finite bound below the cap; by
    convexity an optimum with every cap inactive is the optimum without caps).

    Raises
    ------
    InadmissibleError
        No configuration exists; names the first contact where none does.
    """
    scaled, load = _scaled(prob)
    sys_ = linear_system(scaled)
    pol = _polisher(scaled, sys_.layout)
    n, size = prob.grains, sys_.layout.size
    lower, upper = np.full(n, np.nan), np.full(n, np.nan)
    smin: list[str] = []
    smax: list[str] = []
    worst = 0.0
    for i in range(n):
        cost = np.zeros(size)
        cost[sys_.layout.P(i)] = 1.0
        for sense, target, status in ((1.0, lower, smin), (-1.0, upper, smax)):
            what = f"{'min' if sense > 0 else 'max'} P at contact {i}"
            st, x = _optimum(pol, sys_, sense * cost, what)
            if st == "infeasible":
                raise _infeasible_error(prob)
            status.append(st)
            if st == "optimal":
                worst = max(worst, _check(sys_, x, what))
                target[i] = x[sys_.layout.P(i)] * load
    return Envelope(prob, lower, upper, tuple(smin), tuple(smax), worst)


def witness(prob: StaticProblem, contact: int, sense: str = "min") -> ForceState:
    """The force configuration that attains the minimum (or maximum) of ``P`` at ``contact``.

    Examples
    --------
    >>> prob = StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25, torque=True)
    >>> w = witness(prob, 2)
    >>> bool(w.residual < 1e-9), round(float(w.P[2]), 3)
    (True, 20.585)
    """
    n = prob.grains
    if isinstance(contact, bool) or not isinstance(contact, (int, np.integer)):
        raise ParameterError(f"witness contact must be an integer in [0, {n - 1}]")
    if not 0 <= contact < n:
        raise ParameterError(f"witness contact must be an integer in [0, {n - 1}] (got {contact})")
    if sense not in ("min", "max"):
        raise ParameterError(f"sense must be min or max (got {sense!r})")
    scaled, load = _scaled(prob)
    sys_ = linear_system(scaled)
    cost = np.zeros(sys_.layout.size)
    cost[sys_.layout.P(contact)] = 1.0 if sense == "min" else -1.0
    st, x = _optimum(_polisher(scaled, sys_.layout), sys_, cost, f"{sense} P at contact {contact}")
    if st == "infeasible":
        raise _infeasible_error(prob)
    if st == "unbounded":
        raise InadmissibleError(f"the {sense}imum of P at contact {contact} is unbounded")
    state = _state(sys_, x * load)
    return dataclasses.replace(state, residual=_state(sys_, x).residual)
