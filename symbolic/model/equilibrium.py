"""Per-grain equilibrium derived from the contact forces as vectors (paper eq. (3), and torque).

The forces on grain ``i`` (local frame, see :mod:`mumodel.symbolic.model.contact`):

* weight ``(0, -m_i g)`` at the centre;
* wall: normal ``N_i (1, 0)`` and friction ``sigma_i N_i (0, 1)`` at ``(-r, 0)``;
* contact ``i`` (grain below): ``P_{i,i+1} (n + mu_{i,i+1} t)`` with the lower normal and tangent;
* contact ``i-1`` (grain above): ``P_{i-1,i} (n + mu_{i-1,i} t)`` with the upper ones.

Friction is mobilised in the sense the paper's eq. (3) implies: on the upper grain of a contact
it points up the contact plane (it holds the grain up), on the lower grain down, and the wall
friction holds every grain up.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from mumodel.symbolic.model import contact as c
from mumodel.symbolic.symbols import F, N, P, W, alpha, g, m, mu, r, sigma

__all__ = [
    "Force",
    "force_balance",
    "general_forces",
    "grain_forces",
    "moment_balance",
    "third_law_residual",
    "torques_over_radius",
]


@dataclass(frozen=True)
class Force:
    """A force on a grain: a name, its vector and its point of application (local frame)."""

    name: str
    vector: sp.Matrix
    point: sp.Matrix


def general_forces(i: sp.Expr) -> list[Force]:
    """Forces on grain ``i`` with independent tangential forces (local frame).

    The order of :func:`grain_forces`, which is this with ``F = mu P`` and ``W = sigma N``; the
    tangential magnitudes ``F[i]``, ``F[i-1]``, ``W[i]`` are free.
    """
    lo, up = alpha[i], alpha[i - 1]
    zero = sp.Matrix([0, 0])
    wall = sp.Matrix([-r, 0])
    return [
        Force("weight", sp.Matrix([0, -m[i] * g]), zero),
        Force("wall normal", sp.Matrix([N[i], 0]), wall),
        Force("wall tangential", sp.Matrix([0, W[i]]), wall),
        Force("lower normal", P[i] * c.lower_normal(lo), c.lower_point(lo, r)),
        Force("lower tangential", F[i] * c.lower_tangent(lo), c.lower_point(lo, r)),
        Force("upper normal", P[i - 1] * c.upper_normal(up), c.upper_point(up, r)),
        Force("upper tangential", F[i - 1] * c.upper_tangent(up), c.upper_point(up, r)),
    ]


def grain_forces(i: sp.Expr) -> list[Force]:
    """All forces on grain ``i`` in its local frame, in a fixed documented order.

    Order: weight, wall normal, wall friction, lower contact (normal + friction), upper contact
    (normal + friction).

    Examples
    --------
    >>> [f.name for f in grain_forces(sp.Symbol("i"))][:3]
    ['weight', 'wall normal', 'wall friction']
    """
    tangential = {F[i]: mu[i] * P[i], F[i - 1]: mu[i - 1] * P[i - 1], W[i]: sigma[i] * N[i]}
    return [
        Force(f.name.replace("tangential", "friction"), f.vector.xreplace(tangential), f.point)
        for f in general_forces(i)
    ]


def force_balance(i: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """Horizontal and vertical components of the net force on grain ``i`` (both vanish).

    Derived by summing :func:`grain_forces`; compare with the paper's eq. (3).
    """
    total = sp.Matrix([0, 0])
    for f in grain_forces(i):
        total += f.vector
    return sp.expand(total[0]), sp.expand(total[1])


def moment_balance(i: sp.Expr) -> sp.Expr:
    """Net torque about the centre of grain ``i`` divided by the radius ``r``.

    The paper omits this equation.  Normal forces pass through the centre; only the three
    friction forces contribute, giving ``mu_{i,i+1} P_{i,i+1} - mu_{i-1,i} P_{i-1,i} -
    sigma_i N_i``.
    """
    tau = sp.Integer(0)
    for f in grain_forces(i):
        tau += f.point[0] * f.vector[1] - f.point[1] * f.vector[0]
    return c.pythagorean(tau / r)


def torques_over_radius(forces: list[Force]) -> list[sp.Expr]:
    """The nonzero torques of ``forces`` about the grain's centre, over the radius ``r``.

    In the order of ``forces``, each with ``sin^2 + cos^2 = 1`` applied
    (:func:`~mumodel.symbolic.model.contact.pythagorean`); the normal forces and the weight,
    which pass through the centre, are left out.

    Examples
    --------
    >>> torques_over_radius(general_forces(sp.Symbol("i")))
    [-W[i], F[i], -F[i - 1]]
    """
    torques = (
        c.pythagorean((f.point[0] * f.vector[1] - f.point[1] * f.vector[0]) / r) for f in forces
    )
    return [t for t in torques if t != 0]


def third_law_residual(i: sp.Expr) -> tuple[sp.Matrix, sp.Matrix]:
    """Check Newton's third law at contact ``i`` between mirrored neighbours.

    Returns the sum of the force that grain ``i+1`` exerts on grain ``i`` and the force that
    grain ``i`` exerts on grain ``i+1`` (mapped from the mirrored frame of grain ``i+1``), and
    the difference of the two contact points (global frame, centre of ``i`` at the origin).
    Both vanish.
    """
    a = alpha[i]
    on_upper = P[i] * (c.lower_normal(a) + mu[i] * c.lower_tangent(a))
    on_lower_local = P[i] * (c.upper_normal(a) + mu[i] * c.upper_tangent(a))
    mirror = sp.diag(-1, 1)
    on_lower = mirror * on_lower_local
    centre_lower = 2 * r * sp.Matrix([sp.sin(a), -sp.cos(a)])
    point_upper = c.lower_point(a, r)
    point_lower = centre_lower + mirror * c.upper_point(a, r)
    return sp.simplify(on_upper + on_lower), sp.simplify(point_upper - point_lower)
