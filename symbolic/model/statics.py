"""The full static problem of the zigzag column: independent tangential forces and torques.

The mu-model fixes the tangential forces (``F = mu P`` at the contacts, ``W = sigma N`` at the
walls) and drops the moment balance.  Here every contact ``i`` carries a normal force ``P[i]``
and an independent tangential force ``F[i]`` (along the same tangents as the mu-model's
friction, :mod:`mumodel.symbolic.model.contact`), every wall contact a normal force ``N[i]`` and a
tangential force ``W[i]`` (up the wall), and optionally rolling resistance: a couple ``r C[i]``
at every contact and ``r Cw[i]`` at every wall contact.  Grain ``i`` has three balances
(horizontal, vertical, moment over the radius).

Contact ``-1`` is the top contact (normal force ``P_0``, tangential ``F[-1]``, couple
``r C[-1]``).  Forces in mass units (``g`` appears explicitly).

Examples
--------
>>> from mumodel.symbolic.symbols import i
>>> moment_of_grain(i)
C[i - 1] + C[i] + Cw[i] - F[i - 1] + F[i] - W[i]

The column result: summing the moment and vertical balances of grains ``0..i`` gives the
first integral :func:`column_invariant`, and Coulomb's bound then gives :func:`column_bound`.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

from mumodel.symbolic.model import contact as c
from mumodel.symbolic.model.equilibrium import Force, force_balance, general_forces, moment_balance
from mumodel.symbolic.symbols import P0, F, N, P, W, alpha, g, mu, r, sigma

__all__ = [
    "C",
    "Cw",
    "F",
    "Mtot",
    "R",
    "W",
    "balance_of_grain",
    "column_bound",
    "column_invariant",
    "column_invariant_value",
    "column_upper_bound",
    "contact_couple_torques",
    "counts",
    "general_forces",
    "implied_mu_limit",
    "moment_of_grain",
    "mu_max",
    "mu_model_residuals",
    "summed_moment",
    "summed_vertical",
    "torque_step",
    "torque_transfer",
    "unknowns_of_grain",
]

C = sp.IndexedBase("C", real=True)
"""Rolling couple of contact ``i`` over the radius, as it acts in either grain's local frame."""
Cw = sp.IndexedBase("Cw", real=True)
"""Rolling couple of the wall on grain ``i`` over the radius (local frame)."""
R = sp.Symbol("R", nonnegative=True)
"""Rolling resistance: ``|C| <= R P``, ``|Cw| <= R N`` (dimensionless)."""
mu_max = sp.Symbol("mu_max", positive=True)
"""Coulomb's bound of the contact friction, ``|F| <= mu_max P``."""
Mtot = sp.Symbol("M_i", positive=True)
"""Filled mass: the mass of grains ``0..i``."""


def _torque(f: Force) -> sp.Expr:
    return sp.expand(f.point[0] * f.vector[1] - f.point[1] * f.vector[0])


def contact_couple_torques() -> tuple[sp.Expr, sp.Expr]:
    """Torques of a contact couple on its two grains, each in its own local frame.

    A couple at contact ``i`` is represented by two opposite forces ``+-q (0, 1)`` applied at
    ``+-e (1, 0)`` about the contact point (global frame = frame of the upper grain ``i``).
    By Newton's third law grain ``i+1`` feels the opposite forces at the same points; they are
    mapped into its mirrored frame (``x -> -x``, centre at ``2 r (sin a, -cos a)``).  Returns
    the torques (about each centre) on grain ``i`` and on grain ``i+1``: they are **equal**, so
    in local frames a rolling couple enters the moment balances of both grains with the same
    sign (a tangential force enters with opposite signs).
    """
    a = alpha[0]
    q, e = sp.symbols("q e", positive=True)
    point = c.lower_point(a, r)
    centre_lower = 2 * r * sp.Matrix([sp.sin(a), -sp.cos(a)])
    mirror = sp.diag(-1, 1)
    pairs = [
        (point + sp.Matrix([e, 0]), sp.Matrix([0, q])),
        (point - sp.Matrix([e, 0]), sp.Matrix([0, -q])),
    ]
    on_upper = [Force("couple", f, p) for p, f in pairs]
    on_lower = [Force("couple", mirror * (-f), mirror * (p - centre_lower)) for p, f in pairs]
    return (
        sp.simplify(sum((_torque(f) for f in on_upper), sp.Integer(0))),
        sp.simplify(sum((_torque(f) for f in on_lower), sp.Integer(0))),
    )


@lru_cache(maxsize=64)
def balance_of_grain(i: sp.Expr, rolling: bool = False) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Horizontal force, vertical force and torque over the radius on grain ``i`` (all vanish).

    With ``rolling`` the couples ``C[i]``, ``C[i-1]`` (same sign in both grains' frames, see
    :func:`contact_couple_torques`) and ``Cw[i]`` are added to the moment.  Cached per
    grain (the column checks ask for the same grains again and again).
    """
    total = sp.Matrix([0, 0])
    tau = sp.Integer(0)
    for f in general_forces(i):
        total += f.vector
        tau += _torque(f)
    moment = c.pythagorean(tau / r)
    if rolling:
        moment = moment + C[i] + C[i - 1] + Cw[i]
    return sp.expand(total[0]), sp.expand(total[1]), moment


def moment_of_grain(i: sp.Expr) -> sp.Expr:
    """Torque over the radius on grain ``i`` with rolling couples (the general moment balance)."""
    return balance_of_grain(i, rolling=True)[2]


def unknowns_of_grain(i: sp.Expr, rolling: bool = False) -> list[sp.Expr]:
    """The unknowns that belong to grain ``i``: its lower contact and its wall contact."""
    out = [P[i], F[i], N[i], W[i]]
    return [*out, C[i], Cw[i]] if rolling else out


def counts(n: int, torque: bool = True, rolling: bool = False) -> tuple[int, int]:
    """``(unknowns, equations)`` of a column of ``n`` grains; the top normal force is given.

    Unknowns: ``P, F, N, W`` of every grain, the top tangential force ``F[-1]`` and, with
    rolling, ``C, Cw`` of every grain and the top couple ``C[-1]``.  Equations: two or three
    balances per grain.  Their difference is the degree of static indeterminacy.

    Examples
    --------
    >>> counts(50)
    (201, 150)
    >>> counts(50, torque=False)
    (201, 100)
    """
    unknowns = 4 * n + 1 + (2 * n + 1 if rolling else 0)
    return unknowns, (3 if torque else 2) * n


def mu_model_residuals(i: sp.Expr) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """General balances at ``F = mu P``, ``W = sigma N`` minus the mu-model's balances.

    All three vanish: the mu-model is this special case (and its torque is
    :func:`mumodel.symbolic.model.equilibrium.moment_balance`, which it does not impose).
    """
    sub = {F[i]: mu[i] * P[i], F[i - 1]: mu[i - 1] * P[i - 1], W[i]: sigma[i] * N[i]}
    h, v, t = (e.xreplace(sub) for e in balance_of_grain(i))
    h0, v0 = force_balance(i)
    return (
        sp.expand(h - h0),
        sp.expand(v - v0),
        sp.expand(t - moment_balance(i)),
    )


def summed_moment(top: int, i: int, rolling: bool = False) -> sp.Expr:
    """Sum of the moment balances of grains ``top..i`` (expanded)."""
    return sp.expand(
        sum((balance_of_grain(k, rolling)[2] for k in range(top, i + 1)), sp.Integer(0))
    )


def summed_vertical(top: int, i: int) -> sp.Expr:
    """Sum of the vertical balances of grains ``top..i`` (expanded)."""
    return sp.expand(sum((balance_of_grain(k)[1] for k in range(top, i + 1)), sp.Integer(0)))


def column_invariant(i: sp.Expr) -> sp.Expr:
    """``P_{i,i+1} cos a_i + F_{i,i+1}(1 + sin a_i)`` that the column fixes (R = 0).

    Summing the vertical and the moment balances of grains ``0..i`` eliminates every wall
    force: this combination equals ``M_i g + P_0 cos a_{-1} + F_{-1,0}(1 + sin a_{-1})``
    (:func:`column_invariant_value`).
    """
    return P[i] * sp.cos(alpha[i]) + F[i] * (1 + sp.sin(alpha[i]))


def column_invariant_value() -> sp.Expr:
    """Right side of the first integral: filled mass times g plus the top contact's share."""
    return Mtot * g + P0 * sp.cos(alpha[-1]) + F[-1] * (1 + sp.sin(alpha[-1]))


def column_bound(i: sp.Expr, top_tangential: sp.Expr) -> sp.Expr:
    """Lower bound of ``P_{i,i+1}`` from the first integral and ``F <= mu_max P``.

    ``top_tangential`` is the smallest admissible ``F_{-1,0}``: ``0`` for the paper's cones,
    ``-mu_top P_0`` for Coulomb cones.  The bound grows linearly with the filled mass: no
    saturation.
    """
    value = column_invariant_value().xreplace({F[-1]: top_tangential})
    return value / (sp.cos(alpha[i]) + mu_max * (1 + sp.sin(alpha[i])))


def column_upper_bound(i: sp.Expr) -> sp.Expr:
    """Upper bound of ``P_{i,i+1}`` for the paper's cones and equal angles (``F_i >= F_{-1}``).

    With ``W >= 0`` the moment balance gives ``F_i >= F_{-1}``, and with ``alpha_i =
    alpha_{-1}`` the first integral then gives ``P_i cos a_i <= M_i g + P_0 cos a_{-1}``.
    """
    return (Mtot * g + P0 * sp.cos(alpha[-1])) / sp.cos(alpha[i])


# -- the torque-consistent mu-model -------------------------------------------------------------
@lru_cache(maxsize=8)
def torque_step(i: sp.Expr) -> dict[sp.Expr, sp.Expr]:
    """``P_{i,i+1}, F_{i,i+1}, N_i`` from the state of the contact above, at ``W_i = sigma_i N_i``.

    The three balances of grain ``i`` are linear in the three unknowns; the solution is unique
    because the determinant ``(1 + sigma cos a)cos a + sigma sin a (1 + sin a)`` is positive.
    Cached per index; do not mutate the returned dict.
    """
    balances = [e.xreplace({W[i]: sigma[i] * N[i]}) for e in balance_of_grain(i)]
    unknowns = [P[i], F[i], N[i]]
    matrix, rhs = sp.linear_eq_to_matrix(balances, unknowns)
    sol = matrix.LUsolve(rhs)
    return {k: sp.factor(sp.cancel(val)) for k, val in zip(unknowns, sol, strict=True)}


@lru_cache(maxsize=8)
def torque_transfer(i: sp.Expr) -> tuple[sp.Matrix, sp.Matrix]:
    """``(A_i, b_i)`` of the linear recursion ``(P_i, F_i) = A_i (P_{i-1}, F_{i-1}) + b_i``."""
    sol = torque_step(i)
    x = [P[i - 1], F[i - 1]]
    rows = [sol[P[i]], sol[F[i]]]
    a = sp.Matrix([[_circle_ratio(sp.diff(e, v)) for v in x] for e in rows])
    b = sp.Matrix([_circle_ratio(e.xreplace({v: 0 for v in x})) for e in rows])
    return a, b


def _circle_ratio(expr: sp.Expr) -> sp.Expr:
    """A ratio of polynomials in sines and cosines, both reduced by ``sin^2 + cos^2 = 1``."""
    num, den = sp.fraction(sp.cancel(expr))
    return sp.factor(c.pythagorean(num) / c.pythagorean(den))


def implied_mu_limit(a: sp.Expr, s: sp.Expr) -> sp.Expr:
    """Limit of the implied ``mu_i = F_i / P_i`` deep in a homogeneous column.

    The transfer matrix of a homogeneous column has the eigenvalue 1 (the first integral is a
    left eigenvector); deep in the column ``(P_i, F_i)`` grows along its right eigenvector,
    whose ratio ``F/P`` is returned.
    """
    ai, _ = torque_transfer(sp.Symbol("j", integer=True))
    j = sp.Symbol("j", integer=True)
    hom = ai.xreplace({alpha[j]: a, alpha[j - 1]: a, sigma[j]: s})
    vec = (hom - sp.eye(2)).nullspace()
    if len(vec) != 1:
        raise ValueError("the homogeneous transfer matrix has no single eigenvector for 1")
    return sp.simplify(vec[0][1] / vec[0][0])
