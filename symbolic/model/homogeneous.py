"""Homogeneous packing: mu, sigma = mu_w, alpha and m the same everywhere.

The recursion ``Q_i = a + t Q_{i-1}`` with constant ``a = m g/(eta + mu_w)`` and
``t = (eta - mu_w)/(eta + mu_w)`` has the exact solution

.. math:: Q_i = Q_\\infty + (Q_{-1} - Q_\\infty)\\, t^{\\,i+1},\\qquad
          Q_\\infty = \\frac{m g}{2\\mu_w},\\quad P_\\infty = \\frac{m g}{2\\mu_w\\vartheta}.
"""

from __future__ import annotations

import sympy as sp

from mumodel.symbolic.model import contact as c
from mumodel.symbolic.symbols import P0, alpha_s, g, i, m_s, mu_s, mu_w

__all__ = [
    "P_homogeneous",
    "P_saturation",
    "decay_per_grain",
    "eta_h",
    "source_h",
    "theta_h",
    "vartheta_h",
]

eta_h = c.eta_of(mu_s, alpha_s)
vartheta_h = c.vartheta_of(mu_s, alpha_s)
theta_h = c.theta_of(mu_s, alpha_s)
eta_sym = sp.Symbol("eta", positive=True)
vartheta_sym = sp.Symbol("vartheta", positive=True)


def decay_per_grain(eta: sp.Expr = eta_sym) -> sp.Expr:
    """Ratio ``t = (eta - mu_w)/(eta + mu_w)``: per grain, the gap to saturation shrinks by it."""
    return (eta - mu_w) / (eta + mu_w)


def source_h(eta: sp.Expr = eta_sym) -> sp.Expr:
    """The constant source ``a = m g/(eta + mu_w)`` of the homogeneous recursion."""
    return m_s * g / (eta + mu_w)


def P_saturation(vartheta: sp.Expr = vartheta_sym) -> sp.Expr:
    """Saturation value of the contact force, ``m g / (2 mu_w vartheta)``."""
    return m_s * g / (2 * mu_w * vartheta)


def P_homogeneous(
    idx: sp.Expr = i, eta: sp.Expr = eta_sym, vartheta: sp.Expr = vartheta_sym
) -> sp.Expr:
    """Exact discrete ``P_{i,i+1}`` of the homogeneous packing with overweight ``P_0``.

    The top contact is taken to be like the others (``vartheta_{-1,0} = vartheta``).
    """
    ps = P_saturation(vartheta)
    return ps + (P0 - ps) * decay_per_grain(eta) ** (idx + 1)
