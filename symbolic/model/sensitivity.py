"""Derivatives of the recursion for ``P_{i,i+1}`` with respect to the contact parameters.

A fit needs ``dP_{i,i+1}/dq`` for every parameter ``q`` of the packing.  The recursion
(:func:`mumodel.symbolic.model.recursion.recursion_p_form_named`)

.. math:: P_{i,i+1} = R(P_{i-1,i}, \\mu_{i-1,i}, \\mu_{i,i+1}, \\sigma_i)

differentiated along the chain gives the forward-mode sensitivity recursion

.. math:: \\frac{dP_{i,i+1}}{dq} = \\frac{\\partial R}{\\partial \\mu_{i,i+1}}
          \\frac{d\\mu_{i,i+1}}{dq} + \\frac{\\partial R}{\\partial \\mu_{i-1,i}}
          \\frac{d\\mu_{i-1,i}}{dq} + \\frac{\\partial R}{\\partial \\sigma_i}
          \\frac{d\\sigma_i}{dq} + \\frac{\\partial R}{\\partial P_{i-1,i}}
          \\frac{dP_{i-1,i}}{dq},

whose coefficients are the partial derivatives derived here (``dR/dP_{i-1,i}`` is the gain of
the recursion).  The profile of eq. (10), ``mu_{i,i+1} = mu0 + b e^{-c i}``, supplies
``d mu_{i,i+1}/dq`` for ``q`` in ``(mu0, b, c)``.

Examples
--------
>>> import sympy as sp
>>> sp.simplify(profile_partials()["mu0"])
1
"""

from __future__ import annotations

import sympy as sp

from mumodel.symbolic.model import contact as c
from mumodel.symbolic.model.recursion import recursion_p_form_named
from mumodel.symbolic.symbols import P, alpha, i, mu, sigma

__all__ = [
    "PROFILE_PARAMETERS",
    "RECURSION_VARIABLES",
    "b_sym",
    "c_sym",
    "mu0_sym",
    "profile",
    "profile_partials",
    "recursion_partials",
    "theta_partial",
]

mu0_sym = sp.Symbol("mu0", real=True)
b_sym = sp.Symbol("b", real=True)
c_sym = sp.Symbol("c", real=True)

PROFILE_PARAMETERS = ("mu0", "b", "c")
"""Parameters of eq. (10), in the order of :func:`profile_partials`."""

RECURSION_VARIABLES = ("mu", "mu_prev", "sigma", "P_prev")
"""Variables of the recursion that :func:`recursion_partials` differentiates by, in order:
``mu_{i,i+1}``, ``mu_{i-1,i}``, ``sigma_i``, ``P_{i-1,i}``."""


def profile(index: sp.Expr = i) -> sp.Expr:
    """Eq. (10): ``mu0 + b exp(-c i)``."""
    return mu0_sym + b_sym * sp.exp(-c_sym * index)


def profile_partials(index: sp.Expr = i) -> dict[str, sp.Expr]:
    """``{q: d mu_{i,i+1} / dq}`` for ``q`` in :data:`PROFILE_PARAMETERS`."""
    expr = profile(index)
    syms = {"mu0": mu0_sym, "b": b_sym, "c": c_sym}
    return {name: sp.diff(expr, syms[name]) for name in PROFILE_PARAMETERS}


def recursion_partials(index: sp.Expr = i) -> dict[str, sp.Expr]:
    """``{v: dR/dv}`` of the recursion for ``P_{i,i+1}``, ``v`` in :data:`RECURSION_VARIABLES`.

    Expressed in the indexed symbols ``mu[i]``, ``mu[i-1]``, ``sigma[i]``, ``P[i-1]`` (and
    ``alpha``, ``m``, ``g``).
    """
    rhs = recursion_p_form_named(index)
    wrt = {
        "mu": mu[index],
        "mu_prev": mu[index - 1],
        "sigma": sigma[index],
        "P_prev": P[index - 1],
    }
    return {name: sp.factor(sp.diff(rhs, wrt[name])) for name in RECURSION_VARIABLES}


def theta_partial(index: sp.Expr = i) -> sp.Expr:
    """``d theta_{i,i+1} / d mu_{i,i+1}`` (the vertical load ``theta P`` needs it)."""
    return sp.diff(c.theta_of(mu[index], alpha[index]), mu[index])
