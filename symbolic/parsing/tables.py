"""What the paper's names mean: the symbol tables of the audit and of ``check-formula``.

Each table maps the names of a printed formula onto the derivation's symbols
(:mod:`mumodel.symbolic.symbols`, the abstract contact functions of
:mod:`mumodel.symbolic.model.recursion`, and the homogeneous symbols ``eta``, ``vartheta``,
``zeta``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import sympy as sp

from mumodel.symbolic.model import closed_form
from mumodel.symbolic.model.continuum import htilde_sym, zeta_sym
from mumodel.symbolic.model.homogeneous import eta_sym, vartheta_sym
from mumodel.symbolic.model.recursion import eta, theta, vartheta
from mumodel.symbolic.parsing.safeparse import INDEX_TABLE, SymbolTable
from mumodel.symbolic.symbols import (
    P0,
    N,
    P,
    alpha,
    alpha_s,
    d,
    g,
    h,
    lam,
    m,
    m_s,
    mu,
    mu_s,
    mu_w,
    rho,
    theta_s,
)
from mumodel.symbolic.symbols import sigma as sigma_base

__all__ = [
    "LAMBDA",
    "THETA_H",
    "homogeneous_table",
    "indexed_table",
    "local_table",
]

LAMBDA = lam
"""The paper's lambda as a name (eq. (5) before eq. (6) is substituted)."""
THETA_H = theta_s
"""The homogeneous theta as a name."""

ContactFn = Callable[[sp.Expr], sp.Expr]


def indexed_table(
    *,
    vartheta_fn: ContactFn | None = None,
    theta_fn: ContactFn | None = None,
    eta_fn: ContactFn | None = None,
    T_fn: Callable[[sp.Expr, sp.Expr], sp.Expr] | None = None,
) -> SymbolTable:
    """Names of eqs. (2) and (3): ``P_{i,i+1}``, ``\\mu_{i,i+1}``, ``\\sigma_i``, ``N_i``, ...

    The contact functions default to the abstract ``vartheta[j]``, ``theta[j]``, ``eta[j]`` and
    ``T`` to the derivation's product; the audit passes the *printed* definitions instead.
    """
    scalars: dict[str, sp.Expr] = {"g": g, "P_0": P0, **INDEX_TABLE.scalars}
    contact: dict[str, ContactFn] = {
        "mu": lambda a: mu[a],
        "alpha": lambda a: alpha[a],
        "P": lambda a: P[a],
        "vartheta": vartheta_fn or (lambda a: vartheta[a]),
        "theta": theta_fn or (lambda a: theta[a]),
        "eta": eta_fn or (lambda a: eta[a]),
    }
    grain: dict[str, ContactFn] = {
        "sigma": lambda a: sigma_base[a],
        "N": lambda a: N[a],
        "m": lambda a: m[a],
    }
    return SymbolTable(scalars, contact, grain, {"T": T_fn or closed_form.T})


def homogeneous_table(extra: Mapping[str, sp.Expr] | None = None) -> SymbolTable:
    """Names of the homogeneous packing (Sec. 2.1): ``\\mu``, ``\\mu_w``, ``\\alpha``, ``\\eta``...

    ``\\sigma`` is read as the wall friction ``mu_w`` (the paper writes ``sigma_i = mu_w``).
    """
    scalars: dict[str, sp.Expr] = {
        "mu": mu_s,
        "mu_w": mu_w,
        "sigma": mu_w,
        "alpha": alpha_s,
        "eta": eta_sym,
        "vartheta": vartheta_sym,
        "theta": THETA_H,
        "zeta": zeta_sym,
        "d": d,
        "h": h,
        "htilde": htilde_sym,
        "rho": rho,
        "g": g,
        "m": m_s,
        "lambda": LAMBDA,
        "P_0": P0,
    }
    scalars.update(extra or {})
    return SymbolTable(scalars)


def local_table(names: Mapping[str, sp.Expr]) -> SymbolTable:
    """A table of plain names (for eqs. (1) and (2), the mu profile ...)."""
    return SymbolTable(dict(names))
