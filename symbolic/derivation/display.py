"""Display symbols and helpers shared by the derivation's sections."""

from __future__ import annotations

import sympy as sp

from mumodel.symbolic.derivation.steps import Definition
from mumodel.symbolic.latex.nodes import OrderedProduct, OrderedSum
from mumodel.symbolic.model import continuum as cont
from mumodel.symbolic.model import homogeneous as hom
from mumodel.symbolic.model.recursion import (
    eta,
    theta,
    vartheta,
)
from mumodel.symbolic.symbols import (
    P0,
    P,
    alpha,
    g,
    k,
    m,
    mu,
    sigma,
    theta_s,
)

# display symbols (abstract; tied to their meaning by Definitions)
T = sp.Function("T")
"""The paper's product :math:`T_{i_1,i_2}` as an abstract function (see ``closed-form``)."""
t_c = sp.IndexedBase("t")
P_inf = sp.Symbol("P_infty", positive=True)
N_inf = sp.Symbol("N_infty", positive=True)
t_h = sp.Symbol("t", positive=True)
lam_h = sp.Symbol("lambda_h", positive=True)
htilde = cont.htilde_sym
htilde_pr = sp.Symbol("htilde_printed", positive=True)
zeta_s = cont.zeta_sym
eta_s, vt_s, th_s = hom.eta_sym, hom.vartheta_sym, theta_s
x_s = sp.Symbol("x", positive=True)
h_i = sp.Symbol("h_i", positive=True)
k_Jh = sp.Symbol("k_J_depth", positive=True)
tau_i = sp.Symbol("tau_i", real=True)
F_x = sp.Symbol("F_x", real=True)
F_y = sp.Symbol("F_y", real=True)
P_fun = sp.Function("P")
P_printed = sp.Function("P_printed")
i1, i2 = sp.symbols("i_1 i_2", integer=True)


def homogeneous_defs() -> dict[sp.Symbol, sp.Expr]:
    return {
        hom.eta_sym: hom.eta_h,
        hom.vartheta_sym: hom.vartheta_h,
        cont.zeta_sym: cont.zeta_paper,
    }


def contact_defs(*js: sp.Expr, shown: str = "") -> list[Definition]:
    """Definitions of vartheta and theta at contacts ``js``.

    ``shown`` names what is displayed at the first contact: ``"vartheta"``, ``"theta"``,
    ``"both"`` or nothing.
    """
    out = []
    for n_j, j in enumerate(js):
        first = n_j == 0
        vt_show = first and shown in ("vartheta", "both")
        th_show = first and shown in ("theta", "both")
        out.append(
            Definition(vartheta[j], S_(sp.sin(alpha[j]), -mu[j] * sp.cos(alpha[j])), vt_show)
        )
        out.append(Definition(theta[j], S_(sp.cos(alpha[j]), mu[j] * sp.sin(alpha[j])), th_show))
    return out


def eta_defs(*js: sp.Expr) -> list[Definition]:
    return [Definition(eta[j], theta[j] / vartheta[j], shown=False) for j in js]


S_ = OrderedSum
M_ = OrderedProduct


def rhs_recursion_abstract(idx: sp.Expr, top: sp.Expr | None = None) -> sp.Expr:
    """The recursion for ``P_{idx,idx+1}`` with abstract theta and vartheta (paper notation).

    ``top`` replaces ``P_{idx-1,idx}`` (``P_0`` for the first grain).
    """
    above = P[idx - 1] if top is None else top
    num = S_(m[idx] * g, above * S_(theta[idx - 1], -sigma[idx] * vartheta[idx - 1]))
    return num / S_(theta[idx], sigma[idx] * vartheta[idx])


def closed_display(idx: sp.Expr) -> sp.Expr:
    """The paper's Eq. (4) as printed: with the abstract product ``T`` and its term order."""
    s = sp.Sum(m[k] * T(k + 1, idx) / (eta[k] + sigma[k]), (k, 0, idx))
    return S_(g / vartheta[idx] * s, M_(P0, T(0, idx), vartheta[-1] / vartheta[idx]))


def by_mass(expr: sp.Expr) -> list[sp.Expr]:
    """The terms of a written-out Eq. (4) ordered as in the paper: by grain, overweight last."""

    def key(term: sp.Expr) -> tuple[int, str]:
        grains = sorted(int(a.indices[0]) for a in term.atoms(sp.Indexed) if str(a.base) == "m")
        return (grains[0] if grains else 10**6), sp.srepr(term)

    return sorted(sp.Add.make_args(expr), key=key)
