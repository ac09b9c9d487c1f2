"""The continuum limit: zeta, the decay lengths and the effective height."""

from __future__ import annotations

from fractions import Fraction

import sympy as sp

from mumodel.symbolic.derivation.display import (
    M_,
    S_,
    P_fun,
    P_inf,
    h_i,
    htilde,
    htilde_pr,
    lam_h,
    t_h,
    x_s,
)
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.steps import Definition, Step
from mumodel.symbolic.derivation.verify import verified_step
from mumodel.symbolic.model import continuum as cont
from mumodel.symbolic.model import homogeneous as hom
from mumodel.symbolic.symbols import (
    P0,
    D,
    P,
    alpha_s,
    d,
    g,
    h,
    i,
    lam,
    m_s,
    mu_w,
    rho,
)


def build_continuum() -> list[Step]:
    e, vt, z = hom.eta_sym, hom.vartheta_sym, cont.zeta_sym
    lam_d = cont.lambda_depth()
    lam_p = cont.lambda_paper()
    hidden = [
        Definition(t_h, hom.decay_per_grain(), shown=False),
        Definition(P_inf, hom.P_saturation(), shown=False),
        Definition(lam_h, lam_d, shown=False),
        Definition(lam, lam_p, shown=False),
        Definition(rho, m_s * z / d, shown=False),
    ]
    dom = {mu_w: (Fraction(1, 50), Fraction(1, 2)), e: (Fraction(1), Fraction(5))}
    ratio_exact = 2 * x_s / (S_(1, x_s) * sp.log(S_(1, x_s) / (1 - x_s)))
    return [
        verified_step(
            "zeta",
            "Geometry: $\\zeta$ and the line density",
            "Grains of diameter $D$ touching both walls fill a chute of width "
            "$d=D(1+\\sin\\alpha)$ and are $D\\cos\\alpha$ apart in height: the paper's "
            "$\\zeta$ (defined after its Eq.~(6)) is $d$ over the vertical spacing, $i$ "
            "grains fill the depth $h=i\\,d/\\zeta$, and the mass per unit height is "
            "$\\rho=m\\zeta/d$ (third and fourth lines).",
            d / (D * sp.cos(alpha_s)),
            S_(1, sp.sin(alpha_s)) / sp.cos(alpha_s),
            extra=((None, z), (rho, m_s / (D * sp.cos(alpha_s))), (None, m_s * z / d)),
            where=[
                Definition(d, D * S_(1, sp.sin(alpha_s))),
                Definition(z, cont.zeta_paper, shown=False),
                Definition(rho, m_s / (D * sp.cos(alpha_s)), shown=False),
            ],
            paper="lambda",
            angles=(alpha_s,),
        ),
        verified_step(
            "lambda-depth",
            "Decay length in real depth",
            "Writing the decay $t^{\\,i}$ of Eq.~\\eqref{eq:homogeneous} at the depth "
            "$h=i\\,d/\\zeta$ as an exponential defines the decay length in depth, "
            "$\\lambda_h$.",
            t_h ** (h * z / d),
            sp.exp(-h / lam_h),
            where=[Definition(lam_h, lam_d), hidden[0]],
            domain=dom,
            # a power with a symbolic exponent against an exponential: neither a rational
            # identity nor simplification decides it, so exact rational points at once
            try_identity=False,
        ),
        verified_step(
            "P-depth",
            "Continuum profile in real depth",
            "Without overweight, at the depth $h_i$ of contact $i$, the exact discrete "
            "solution is the Janssen form with $\\lambda_h$ and the saturation value "
            "$P_\\infty$, exactly at every contact.",
            P[i],
            P_inf * (1 - sp.exp(-h_i / lam_h)),
            where=[
                Definition(h_i, M_(i + 1, d / z)),
                Definition(P[i], hom.P_homogeneous(i).subs(P0, 0), shown=False),
                *hidden,
            ],
            domain=dom,
            # a power with a symbolic exponent against an exponential: neither a rational
            # identity nor simplification decides it, so exact rational points at once
            try_identity=False,
        ),
        verified_step(
            "lambda-paper",
            "The paper's $\\lambda$",
            "The paper's $\\lambda$, its Eq.~(6) (first line), is $\\lambda_h$ divided by "
            "$\\vartheta(\\eta+\\mu_w)$ (second line): it is a length in the effective "
            "height $\\tilde h$, not in the depth $h$.",
            lam,
            lam_p,
            extra=((None, lam_h / (vt * (e + mu_w))),),
            where=hidden,
            paper="lambda",
        ),
        verified_step(
            "htilde-consistent",
            "Effective height consistent with the discrete solution",
            "The exponent of the paper's Eq.~(5) equals the exact $h/\\lambda_h$ when the "
            "effective height is $\\tilde h=h/(\\vartheta(\\eta+\\mu_w))$.",
            htilde / lam,
            h / lam_h,
            where=[Definition(htilde, cont.htilde_consistent()), *hidden],
            paper="lambda",
        ),
        verified_step(
            "htilde-printed",
            "Exponent with the printed effective height",
            "With the effective height printed after the paper's Eq.~(6), "
            "$\\tilde h_{\\mathrm{printed}}=h\\vartheta(\\mu_w+\\eta)$, the exponent is "
            "$(\\vartheta(\\eta+\\mu_w))^2$ times the exact one.",
            htilde_pr / lam,
            M_(sp.Pow(vt * (e + mu_w), 2, evaluate=False), h / lam_h),
            where=[Definition(htilde_pr, cont.htilde_paper()), *hidden],
            paper="lambda",
        ),
        verified_step(
            "slope",
            "Initial slope",
            "With the consistent $\\tilde h$ and $\\rho=m\\zeta/d$ the slope of the paper's "
            "Eq.~(5) at the top equals the first contact force per grain height.",
            sp.Subs(sp.Derivative(P_fun(h), h), h, 0),
            z * P[0] / d,
            extra=((None, m_s * g * z / (d * vt * (e + mu_w))),),
            where=[
                Definition(P_fun(h), rho * g * lam * (1 - sp.exp(-htilde / lam))),
                Definition(htilde, cont.htilde_consistent(), shown=False),
                Definition(P[0], hom.P_homogeneous(sp.Integer(0)).subs(P0, 0), shown=False),
                *hidden,
            ],
        ),
        verified_step(
            "saturation-ratio",
            "Saturation of the paper's Eq.~(5) against the exact saturation",
            "The saturation $\\rho g\\lambda$ of the paper's Eq.~(5) equals the exact "
            "$P_\\infty$ only to leading order in $x=\\mu_w/\\eta$.",
            rho * g * lam / P_inf,
            ratio_exact,
            extra=((None, 1 - x_s + sp.O(x_s**2)),),
            where=[Definition(x_s, mu_w / e), *hidden],
            domain=dom,
        ),
    ]


SECTION = Section(
    "continuum",
    "Continuum limit: $\\lambda$ and the effective height",
    "sec:continuum",
    (
        "Grains are counted by depth. Two readings are kept side by side: the decay length "
        "$\\lambda_h$ in the real depth $h$, which the discrete solution gives exactly, and "
        "the paper's $\\lambda$ of its Eq.~(6), which is a length in the effective height "
        "$\\tilde h$."
    ),
    (build_continuum,),
)
