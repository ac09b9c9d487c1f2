"""Continuum limit of the homogeneous packing: lambda, the effective height, and k_J.

Geometry (from the contact construction): grains of diameter ``D`` touching both walls of a
chute of width ``d`` have ``d = D (1 + sin alpha)``; successive grains are ``D cos alpha``
apart in height, so the depth of ``i`` grains is ``h = i d / zeta`` with the paper's
``zeta = (1 + sin alpha)/cos alpha``.  The line density of the column is
``rho = m / (D cos alpha) = m zeta / d``.

Two readings of the continuum limit are kept, clearly named:

* **depth-based** (``*_depth``): the exact discrete decay ``t**i`` written as
  ``exp(-h/lambda_depth)`` in the real depth ``h``;
* **paper** (``*_paper``): the paper's eq. (6) and eq. (9), where lambda is measured in
  the effective height ``htilde`` rather than in ``h``.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from mumodel.symbolic.model.homogeneous import eta_sym, vartheta_sym
from mumodel.symbolic.symbols import D, alpha_s, d, g, h, k_J, m_s, mu_w, rho

__all__ = [
    "P_continuum_paper",
    "htilde_consistent",
    "htilde_paper",
    "kJ_depth",
    "kJ_paper",
    "lambda_depth",
    "lambda_paper",
    "log_ratio",
    "rho_line",
    "zeta_geometry",
    "zeta_paper",
]

zeta_paper = (1 + sp.sin(alpha_s)) / sp.cos(alpha_s)


def zeta_geometry() -> sp.Expr:
    """``zeta = d / (vertical spacing)`` from ``d = D(1 + sin alpha)``, spacing ``D cos alpha``."""
    return sp.simplify(D * (1 + sp.sin(alpha_s)) / (D * sp.cos(alpha_s)))


rho_line = m_s * zeta_paper / d
"""Mass per unit height of the column, ``m zeta / d``."""

htilde_sym = sp.Symbol("htilde", positive=True)
zeta_sym = sp.Symbol("zeta", positive=True)


def log_ratio(eta: sp.Expr = eta_sym) -> sp.Expr:
    """``ln((eta + mu_w)/(eta - mu_w)) = -ln t``: the decay rate per grain."""
    return sp.log((eta + mu_w) / (eta - mu_w))


def lambda_depth(eta: sp.Expr = eta_sym, zeta: sp.Expr = zeta_sym) -> sp.Expr:
    """Decay length in real depth: ``t**i = exp(-h/lambda_depth)`` with ``i = h zeta/d``."""
    return d / (zeta * log_ratio(eta))


def lambda_paper(
    eta: sp.Expr = eta_sym, vartheta: sp.Expr = vartheta_sym, zeta: sp.Expr = zeta_sym
) -> sp.Expr:
    """The paper's eq. (6): ``d / (vartheta (eta + mu_w) zeta ln((eta+mu_w)/(eta-mu_w)))``."""
    return d / (vartheta * (eta + mu_w) * zeta * log_ratio(eta))


def htilde_paper(eta: sp.Expr = eta_sym, vartheta: sp.Expr = vartheta_sym) -> sp.Expr:
    """The paper's printed effective height ``htilde = h vartheta (mu_w + eta)``."""
    return h * vartheta * (mu_w + eta)


def htilde_consistent(eta: sp.Expr = eta_sym, vartheta: sp.Expr = vartheta_sym) -> sp.Expr:
    """The effective height for which ``htilde / lambda_paper = h / lambda_depth``.

    It is ``h / (vartheta (eta + mu_w))``: the printed factor inverted.
    """
    return h / (vartheta * (mu_w + eta))


def P_continuum_paper(htilde: sp.Expr = htilde_sym, lam: sp.Expr | None = None) -> sp.Expr:
    """The paper's eq. (5): ``rho g lambda (1 - exp(-htilde/lambda))``."""
    lam = lambda_paper() if lam is None else lam
    return rho * g * lam * (1 - sp.exp(-htilde / lam))


@cache
def kJ_paper(
    eta: sp.Expr = eta_sym, vartheta: sp.Expr = vartheta_sym, zeta: sp.Expr = zeta_sym
) -> sp.Expr:
    """k_J from ``lambda_paper = d / (2 mu_w k_J)`` (the paper's eq. (9))."""
    (sol,) = sp.solve(sp.Eq(lambda_paper(eta, vartheta, zeta), d / (2 * mu_w * k_J)), k_J)
    return sol


@cache
def kJ_depth(eta: sp.Expr = eta_sym, zeta: sp.Expr = zeta_sym) -> sp.Expr:
    """k_J from ``lambda_depth = d / (2 mu_w k_J)``: ``zeta ln((eta+mu_w)/(eta-mu_w))/(2 mu_w)``."""
    (sol,) = sp.solve(sp.Eq(lambda_depth(eta, zeta), d / (2 * mu_w * k_J)), k_J)
    return sol
