"""Limits: smooth walls, grains that do not lean on the wall, Eq. (7)."""

from __future__ import annotations

import sympy as sp

from mumodel.symbolic.derivation.checks import Check, VerificationError, verify_equal
from mumodel.symbolic.derivation.display import (
    M_,
    S_,
    P_fun,
    P_printed,
    contact_defs,
    htilde,
    htilde_pr,
    vt_s,
)
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.steps import Definition, Step
from mumodel.symbolic.derivation.verify import verified_step
from mumodel.symbolic.model import continuum as cont
from mumodel.symbolic.model import homogeneous as hom
from mumodel.symbolic.model.recursion import (
    recursion_p_form_named,
    theta,
    vartheta,
)
from mumodel.symbolic.symbols import (
    D,
    P,
    alpha,
    alpha_s,
    g,
    h,
    i,
    lam,
    m,
    m_s,
    mu,
    rho,
    sigma,
)


def build_limits() -> list[Step]:
    at_tan = [
        Definition(mu[i], sp.tan(alpha[i])),
        Definition(mu[i - 1], sp.tan(alpha[i - 1]), shown=False),
    ]
    rec = Definition(P[i], recursion_p_form_named(i), shown=False)
    cos_h = sp.cos(alpha_s)
    col = (i + 1) * m_s * g * cos_h
    step_rec = (m_s * g + col.subs(i, i - 1) / cos_h) * cos_h
    col_check = verify_equal(col, step_rec)
    if col.subs(i, -1) != 0:
        raise VerificationError("step 'ph1' failed verification: P_{-1,0} is not 0")
    col_check = Check(
        col_check.method,
        f"{col_check.detail}: the right side satisfies Eq.~\\eqref{{eq:tan-alpha-mu}} for "
        "equal angles and vanishes at $i=-1$",
    )
    e, z = hom.eta_sym, cont.zeta_sym
    vt_lim = 1 / (e * cos_h)
    lim_defs = [
        Definition(vt_s, vt_lim),
        Definition(P_printed(h), rho * g * lam * (1 - sp.exp(-htilde_pr / lam))),
        Definition(P_fun(h), rho * g * lam * (1 - sp.exp(-htilde / lam)), shown=False),
        Definition(htilde, cont.htilde_consistent(), shown=False),
        Definition(htilde_pr, cont.htilde_paper(), shown=False),
        Definition(lam, cont.lambda_paper(), shown=False),
    ]
    del z
    return [
        verified_step(
            "smooth-walls",
            "Smooth walls: Pascal's law",
            "With $\\sigma_i=0$ the vertical load $\\theta_{i,i+1}P_{i,i+1}$ grows by the "
            "weight of each grain: the whole weight reaches the bottom (Pascal's law).",
            M_(theta[i], P[i]),
            S_(m[i] * g, M_(theta[i - 1], P[i - 1])),
            where=[Definition(sigma[i], sp.Integer(0)), rec, *contact_defs(i, i - 1)],
        ),
        verified_step(
            "tan-alpha-mu",
            "Grains that do not lean on the wall",
            "At $\\mu_{i,i+1}=\\tan\\alpha_{i,i+1}$ (and likewise at the contact above) "
            "the recursion \\eqref{eq:recursion} adds $m_i g$ per grain to the vertical "
            "load, because $\\vartheta=0$ (no wall force) and $\\theta=1/\\cos\\alpha$.",
            P[i],
            (m[i] * g + P[i - 1] / sp.cos(alpha[i - 1])) * sp.cos(alpha[i]),
            extra=((vartheta[i], sp.Integer(0)), (theta[i], 1 / sp.cos(alpha[i]))),
            where=[*at_tan, rec, *contact_defs(i, i - 1)],
            angles=(alpha[i], alpha[i - 1]),
        ),
        verified_step(
            "ph1",
            "Homogeneous column at $\\tan\\alpha=\\mu$: the paper's Eq.~(7)",
            "Without overweight and with equal angles the recursion "
            "\\eqref{eq:tan-alpha-mu} gives $P_{i,i+1}=(i+1)\\,m g\\cos\\alpha$: with the "
            "depth $h=(i+1)D\\cos\\alpha$ of contact $i$ and $\\rho=m/(D\\cos\\alpha)$ this is "
            "the paper's Eq.~(7).",
            P[i],
            M_(i + 1, m_s, g, cos_h),
            check=col_check,
            extra=((None, rho * g * h * cos_h),),
            where=[
                Definition(P[i], col, shown=False),
                Definition(h, M_(i + 1, D, cos_h)),
                Definition(rho, m_s / (D * cos_h)),
            ],
            paper="ph1",
            angles=(alpha_s,),
        ),
        verified_step(
            "ph-limit",
            "The paper's Eq.~(5) at $\\tan\\alpha=\\mu$",
            "As $\\mu\\to\\tan\\alpha$, $\\vartheta\\to0$ and $\\eta=\\theta/\\vartheta\\to"
            "\\infty$ with $\\theta\\to1/\\cos\\alpha$, so "
            "$\\vartheta=1/(\\eta\\cos\\alpha)$ in "
            "the limit $\\eta\\to\\infty$. With the consistent $\\tilde h$ the paper's Eq.~(5) "
            "tends to its Eq.~(7) (first line); with the printed $\\tilde h$ it tends to "
            "$\\rho g h/\\cos\\alpha$ instead (second line), contradicting Eq.~(7).",
            sp.Limit(P_fun(h), e, sp.oo),
            rho * g * h * cos_h,
            extra=((sp.Limit(P_printed(h), e, sp.oo), rho * g * h / cos_h),),
            where=lim_defs,
            paper="ph",
        ),
    ]


SECTION = Section(
    "limits",
    "Limits",
    "sec:limits",
    "Smooth walls and grains that do not lean on the wall.",
    (build_limits,),
)
