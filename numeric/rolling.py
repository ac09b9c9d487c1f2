"""Rolling resistance and saturation: what a depth-independent column needs, with the
envelope's machinery.

A column *saturated* at ``P_inf`` carries the same force state at every depth: every contact
``P = P_inf`` with the same tangential force ``F`` and couple ``C``, every wall the same
``N, W, Cw``.  Such a state is one grain's balances with the contact above equal to the
contact below (:func:`flat_state`): a linear programme of eight unknowns, built from the
envelope's own system (:func:`mumodel.numeric.envelope.linear_system`) with those equalities
added.  Admissibility grows with the rolling resistance ``R`` (larger couples are allowed),
so the smallest admissible ``R`` is found by bisection (:func:`saturation_threshold`).

``R* = sigma vartheta / (1 + vartheta)`` (:func:`r_star`) is something else: the rolling
resistance that balances the torque of the mu-model's *own* saturated state (``F = mu P``,
``W = sigma N``, every couple at its bound).  A flat column at the mu-model's ``P_inf`` is
admissible from a smaller ``R`` (the envelope lets ``F`` and ``W`` move inside their cones).

Examples
--------
>>> round(r_star(mu=0.65, sigma=0.25, alpha_deg=45.0), 4)
0.0496
>>> thr = saturation_threshold(80.81, mass=10.0, alpha_deg=45.0, mu_max=0.65, sigma_max=0.25)
>>> round(thr, 3)
0.036
"""

from __future__ import annotations

import functools
import math

import numpy as np

from mumodel.numeric.envelope import StaticProblem, linear_system
from mumodel.numeric.envelope_lp import Programmes
from mumodel.numeric.errors import ParameterError, finite_real, shown
from mumodel.numeric.limits import RANGES

__all__ = ["flat_state", "r_star", "saturation_threshold"]

THRESHOLD_STEP = 1e-7
"""Resolution of the bisection in ``R``."""


def r_star(*, mu: float, sigma: float, alpha_deg: float) -> float:
    """``sigma vartheta / (1 + vartheta)`` with ``vartheta = sin a - mu cos a``: the rolling
    resistance that balances the torque of the mu-model's saturated state (derivation,
    step ``rolling-saturation``)."""
    table = RANGES["solve"]
    mu, sigma = table["mu"].check("mu", mu), table["sigma"].check("sigma", sigma)
    a = math.radians(table["alpha"].check("alpha_deg", alpha_deg))
    vt = math.sin(a) - mu * math.cos(a)
    if not vt > 0:
        raise ParameterError(
            f"mu must be below tan(alpha) = {math.tan(a):.6g} (got {shown(mu)}): the mu-model "
            "saturates only there"
        )
    return sigma * vt / (1 + vt)


def flat_state(
    P_inf: float,
    rolling: float,
    *,
    mass: float,
    alpha_deg: float,
    mu_max: float,
    sigma_max: float,
    cones: str = "paper",
) -> bool:
    """Whether a column saturated at ``P_inf`` (every grain alike) is admissible.

    One grain of the envelope's system with the moment balance and rolling resistance
    ``rolling``, its upper contact carrying ``P_inf`` (the overweight of a one-grain column,
    whose top friction and couple are bounded by the cones of ``P_inf``) and its lower
    contact held equal: ``P_0 = P_inf``, ``F_0 = F_{-1}``, ``C_0 = C_{-1}``.
    """
    P_inf = finite_real("P_inf", P_inf)
    if P_inf < 0:  # the programme would name it the overweight it is held as
        raise ParameterError(f"P_inf must be >= 0 (got {shown(P_inf)})")
    prob = StaticProblem.build(
        grains=1, mu_max=mu_max, sigma_max=sigma_max, mass=mass, alpha_deg=alpha_deg,
        P0=P_inf, cones=cones, torque=True, rolling=rolling,
    )  # fmt: skip
    # deferred: SciPy costs 0.2 s of start-up, and verify and check-formula, which import
    # the derivation (and so this module), never solve a programme
    from scipy.sparse import csr_matrix, vstack

    sys_ = linear_system(prob)
    lay = sys_.layout
    size = lay.size
    same = csr_matrix(
        (
            [1.0, -1.0, 1.0, -1.0],
            ([0, 0, 1, 1], [lay.F(0), lay.F(-1), lay.C(0), lay.C(-1)]),
        ),
        shape=(2, size),
    )
    b = sys_.bounds_array.copy()
    b[lay.P(0)] = (P_inf, P_inf)
    lp = Programmes(
        vstack([sys_.a_eq, same]).tocsr(), np.r_[sys_.b_eq, 0.0, 0.0], sys_.a_ub, sys_.b_ub,
        b[:, 0], b[:, 1],
    )  # fmt: skip
    return lp.solve_cost(np.zeros(size), "a saturated grain").status == "optimal"


def saturation_threshold(
    P_inf: float,
    *,
    mass: float,
    alpha_deg: float,
    mu_max: float,
    sigma_max: float,
    cones: str = "paper",
    r_max: float = 1.0,
) -> float:
    """The smallest rolling resistance at which a column saturated at ``P_inf`` is
    admissible (:func:`flat_state`), to :data:`THRESHOLD_STEP`; ``inf`` if none up to
    ``r_max`` is."""
    r_max = RANGES["envelope"]["rolling"].check("r_max", r_max)
    ok = functools.partial(
        flat_state, P_inf, mass=mass, alpha_deg=alpha_deg, mu_max=mu_max, sigma_max=sigma_max,
        cones=cones,
    )  # fmt: skip
    if ok(0.0):
        return 0.0
    if not ok(r_max):
        return math.inf
    lo, hi = 0.0, r_max
    while hi - lo > THRESHOLD_STEP:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return hi
