"""The balance of a disk with contacts at arbitrary points, in one global frame.

A contact at the unit normal ``n`` (from the disk's centre towards the contact point, at the
distance of the radius ``r``) presses with a normal force ``N`` (compressive: along ``-n``) and
a tangential force ``T`` along ``t = (-n_y, n_x)``.  Its torque about the centre is
``r n x (-n N + t T) = r T``: normal forces pass through the centre.  The disk's three
balances are the sums over its contacts, with the weight ``m g`` downwards; the numeric
assembly of any packing (:mod:`mumodel.numeric.network.statics`) writes these coefficients row
by row, and a test compares them.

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

__all__ = ["contact_force", "contact_torque", "disk_balance", "i", "zigzag_case"]

Contact = tuple[sp.Matrix, sp.Expr, sp.Expr]
"""``(n, N, T)``: unit normal, normal and tangential force of one contact."""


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
    for n, normal, tangential in contacts:
        f = contact_force(n, normal, tangential)
        fx += f[0]
        fy += f[1]
        tau += contact_torque(n, normal, tangential)
    return sp.expand(fx), sp.expand(fy), sp.expand(tau)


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
