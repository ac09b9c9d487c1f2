"""Elimination of the wall force N_i and the first-order recursion for P_{i,i+1}."""

from __future__ import annotations

import sympy as sp

from mumodel.symbolic.model import contact as c
from mumodel.symbolic.model.equilibrium import force_balance
from mumodel.symbolic.symbols import N, P, alpha, g, m, mu, sigma

__all__ = [
    "Q",
    "eta",
    "linear_root",
    "recursion_eta_form",
    "recursion_p_form",
    "theta",
    "transfer",
    "vartheta",
    "wall_force",
]

# abstract contact functions per contact (used by the closed form and its proof)
eta = sp.IndexedBase("eta", positive=True)
vartheta = sp.IndexedBase("vartheta", positive=True)
theta = sp.IndexedBase("theta", positive=True)
Q = sp.IndexedBase("Q", real=True)
"""``Q[i] = vartheta_{i,i+1} P_{i,i+1}``: the horizontal push of contact ``i`` (up to friction)."""


def linear_root(eq: sp.Expr, x: sp.Expr) -> sp.Expr:
    """The root of ``eq = 0`` in ``x`` for an ``eq`` linear in ``x``: ``-b/a`` for ``a x + b``.

    Examples
    --------
    >>> linear_root(2 * N[0] - P[0], N[0])
    P[0]/2
    """
    matrix, rhs = sp.linear_eq_to_matrix([eq], [x])
    return rhs[0] / matrix[0]


def wall_force(i: sp.Expr) -> sp.Expr:
    """``N_i`` solved from the horizontal balance of grain ``i``."""
    horizontal, _ = force_balance(i)
    return sp.expand(linear_root(horizontal, N[i]))


def recursion_p_form(i: sp.Expr) -> sp.Expr:
    """``P_{i,i+1}`` in terms of ``P_{i-1,i}`` after eliminating ``N_i``.

    Written with theta and vartheta so that it stays finite at ``tan alpha = mu``:

    .. math:: P_{i,i+1} = \\frac{m_i g + P_{i-1,i}(\\theta_{i-1,i} - \\sigma_i\\vartheta_{i-1,i})}
              {\\theta_{i,i+1} + \\sigma_i \\vartheta_{i,i+1}}
    """
    _, vertical = force_balance(i)
    eq = vertical.subs(N[i], wall_force(i))
    return sp.cancel(linear_root(eq, P[i]))


def recursion_p_form_named(i: sp.Expr) -> sp.Expr:
    """:func:`recursion_p_form` written with the paper's theta and vartheta."""
    th, vt = c.theta_of(mu[i], alpha[i]), c.vartheta_of(mu[i], alpha[i])
    thp, vtp = c.theta_of(mu[i - 1], alpha[i - 1]), c.vartheta_of(mu[i - 1], alpha[i - 1])
    return (m[i] * g + P[i - 1] * (thp - sigma[i] * vtp)) / (th + sigma[i] * vt)


def transfer(i: sp.Expr) -> sp.Expr:
    """Factor of the paper's product T: ``(eta_{i-1,i} - sigma_i)/(eta_{i,i+1} + sigma_i)``."""
    return (eta[i - 1] - sigma[i]) / (eta[i] + sigma[i])


def recursion_eta_form(i: sp.Expr) -> sp.Expr:
    """``Q_i`` in terms of ``Q_{i-1}``: ``Q_i = m_i g/(eta_i + sigma_i) + t_i Q_{i-1}``."""
    return m[i] * g / (eta[i] + sigma[i]) + transfer(i) * Q[i - 1]
