"""The balance of a disk with contacts at arbitrary points, in one global frame.

A contact at the unit normal ``n`` (from the disk's centre towards the contact point, at the
distance of the radius ``r``) presses with a normal force ``N`` (compressive: along ``-n``) and
a tangential force ``T`` along ``t = (-n_y, n_x)``.  Its torque about the centre is
``r n x (-n N + t T) = r T``: normal forces pass through the centre.  The disk's three
balances are the sums over its contacts, with the weight ``m g`` downwards; the numeric
assembly of any packing (:mod:`mumodel.numeric.network.statics`) writes these coefficients row
by row, and a test compares them.

With rolling resistance a contact also carries a couple: ``r* K`` on the disk (``-r* K`` on
the other body, by Newton's third law for couples), ``r*`` the contact's lever (the reduced
radius ``r_i r_j / (r_i + r_j)``, ``r_i`` at a boundary) and ``K`` the couple over it, a
force; over the disk's radius it adds ``rho K`` to the moment balance, ``rho = r*/r``.
:func:`contact_coefficients` reads the coefficients of one contact's ``(N, T, K)`` in the
three balances off :func:`disk_balance`; they are generated into the numeric assembly.

The zigzag's balances are the special case of three contacts (:func:`zigzag_case`): in grain
``i``'s local frame the wall is at ``n = (-1, 0)``, the lower contact at ``(sin a, -cos a)``
and the upper one at ``(sin a', cos a')``, with ``T = -W_i``, ``F_i`` and ``-F_{i-1}``.

Examples
--------
>>> nx, ny, N, T = sp.symbols("n_x n_y N T", real=True)
>>> contact_force(sp.Matrix([nx, ny]), N, T).T
Matrix([[-N*n_x - T*n_y, -N*n_y + T*n_x]])
>>> [sp.simplify(e) for e in zigzag_case(i)]
[0, 0, 0]
"""

from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

from mumodel.symbolic.model.statics import balance_of_grain
from mumodel.symbolic.symbols import F, N, P, W, alpha, g, i, m

__all__ = [
    "CONTACT_UNKNOWNS",
    "contact_coefficients",
    "contact_force",
    "contact_torque",
    "disk_balance",
    "i",
    "zigzag_case",
]

Contact = tuple[sp.Matrix, sp.Expr, sp.Expr] | tuple[sp.Matrix, sp.Expr, sp.Expr, sp.Expr]
"""``(n, N, T)`` or ``(n, N, T, c)``: unit normal, normal and tangential force of one contact,
and its couple over the disk's radius (0 when left out)."""

CONTACT_UNKNOWNS = ("N", "T", "K")
"""A contact's unknowns in the order of :func:`contact_coefficients`."""


def contact_force(n: sp.Matrix, normal: sp.Expr, tangential: sp.Expr) -> sp.Matrix:
    """The force of a contact on the disk: ``-n N + t T``, ``t = (-n_y, n_x)``."""
    t = sp.Matrix([-n[1], n[0]])
    return sp.Matrix(-n * normal + t * tangential)


def contact_torque(n: sp.Matrix, normal: sp.Expr, tangential: sp.Expr) -> sp.Expr:
    """Torque of the contact about the centre, over the radius (``n`` a unit vector)."""
    f = contact_force(n, normal, tangential)
    return sp.expand(n[0] * f[1] - n[1] * f[0])


def disk_balance(contacts: Sequence[Contact], mass: sp.Expr) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Net horizontal force, vertical force and torque over the radius on the disk (all
    vanish in equilibrium); forces in mass units, the weight ``mass g`` downwards."""
    fx, fy, tau = sp.Integer(0), -mass * g, sp.Integer(0)
    for n, normal, tangential, *couple in contacts:
        f = contact_force(n, normal, tangential)
        fx += f[0]
        fy += f[1]
        tau += contact_torque(n, normal, tangential) + sum(couple, sp.Integer(0))
    return sp.expand(fx), sp.expand(fy), sp.expand(tau)


def contact_coefficients() -> dict[str, dict[str, sp.Expr]]:
    """Coefficients of one contact's ``N``, ``T``, ``K`` in the ``x``, ``y`` and moment
    balances of a disk, as functions of the unit normal ``(n_x, n_y)`` from the disk to the
    other body (``n_x^2 + n_y^2 = 1`` used) and of the side: ``rho`` (the lever over the
    disk's radius) times ``s``
    (``+1`` for the disk that is grain ``i`` of the contact, ``-1`` for grain ``j``).

    Read off :func:`disk_balance` of the one contact by differentiation; grain ``j`` uses
    the same formulas at ``-n`` (its force ``n N - t T`` is ``-n' N + t' T`` with ``n' =
    -n``, ``t' = -t``) and ``s = -1``.  Checked: each balance is linear in the unknowns
    with nothing else left but the weight.

    Examples
    --------
    >>> contact_coefficients()["moment"]
    {'T': 1, 'K': rho*s}
    """
    nx, ny, rho, s = sp.symbols("n_x n_y rho s", real=True)
    normal, tangential, couple = sp.symbols("N T K", real=True)
    unknowns = dict(zip(CONTACT_UNKNOWNS, (normal, tangential, couple), strict=True))
    rows = disk_balance([(sp.Matrix([nx, ny]), normal, tangential, s * rho * couple)], m[i])
    weight = (0, -m[i] * g, 0)
    out: dict[str, dict[str, sp.Expr]] = {}
    for name, expr, w in zip(("x", "y", "moment"), rows, weight, strict=True):
        coeffs = {k: sp.diff(expr, u) for k, u in unknowns.items()}
        rest = sp.expand(expr - sum((c * unknowns[k] for k, c in coeffs.items()), sp.S.Zero))
        if rest != w or any(c.has(*unknowns.values()) for c in coeffs.values()):
            raise AssertionError(f"the {name} balance of a contact is not linear")
        unit = {k: sp.expand(c.subs(nx**2, 1 - ny**2)) for k, c in coeffs.items()}  # |n| = 1
        out[name] = {k: c for k, c in unit.items() if c != 0}
    return out


def zigzag_case(k: sp.Expr) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """The disk balance with the zigzag's three contacts of grain ``k`` minus the zigzag's
    own balances (:func:`~mumodel.symbolic.model.statics.balance_of_grain`): all zero."""
    lo, up = alpha[k], alpha[k - 1]
    contacts: list[Contact] = [
        (sp.Matrix([-1, 0]), N[k], -W[k]),
        (sp.Matrix([sp.sin(lo), -sp.cos(lo)]), P[k], F[k]),
        (sp.Matrix([sp.sin(up), sp.cos(up)]), P[k - 1], -F[k - 1]),
    ]
    fx, fy, tau = disk_balance(contacts, m[k])
    zx, zy, zt = balance_of_grain(k)
    return (
        sp.simplify(fx - zx),
        sp.simplify(fy - zy),
        sp.simplify(tau - zt),
    )
