"""The homogeneous packing: exact discrete solution, saturation, decay."""

from __future__ import annotations

import sympy as sp

from mumodel.symbolic.derivation.checks import Check, verify_equal
from mumodel.symbolic.derivation.display import (
    M_,
    S_,
    N_inf,
    P_inf,
    t_h,
    tau_i,
)
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.steps import Definition, Step
from mumodel.symbolic.derivation.verify import require_identity, verified_step
from mumodel.symbolic.model import homogeneous as hom
from mumodel.symbolic.model.equilibrium import (
    moment_balance,
)
from mumodel.symbolic.symbols import (
    P0,
    N,
    P,
    g,
    i,
    m_s,
    mu,
    mu_s,
    mu_w,
    r,
    sigma,
)


def build_homogeneous() -> list[Step]:
    e, vt = hom.eta_sym, hom.vartheta_sym
    p_h = hom.P_homogeneous(i)
    q_rec = hom.source_h() + hom.decay_per_grain() * vt * hom.P_homogeneous(i - 1)
    defs = [
        Definition(t_h, hom.decay_per_grain()),
        Definition(P_inf, hom.P_saturation()),
    ]
    hidden = [Definition(dd.symbol, dd.value, shown=False) for dd in defs]
    display = P_inf + (P0 - P_inf) * t_h ** (i + 1)
    require_identity("homogeneous", display, p_h, defs)
    # t**(i + 1) and t**i are independent to a rational identity and simplification does not
    # decide them either: the recursion is checked at exact rational points at once
    sol_check = verify_equal(vt * p_h, q_rec, try_identity=False)
    sol_check = Check(
        sol_check.method,
        f"{sol_check.detail}: the right side satisfies the homogeneous recursion "
        "$\\vartheta P_{i,i+1}=m g/(\\eta+\\mu_w)+t\\,\\vartheta P_{i-1,i}$ for every $i$",
    )
    sat_check = verify_equal(
        vt * hom.P_saturation(),
        hom.source_h() + hom.decay_per_grain() * vt * hom.P_saturation(),
    )
    sat_check = Check(sat_check.method, f"{sat_check.detail}: fixed point of the recursion")
    ph = [
        Definition(P[i], p_h, shown=False),
        Definition(P[i + 1], hom.P_homogeneous(i + 1), shown=False),
    ]
    return [
        verified_step(
            "homogeneous",
            "Homogeneous packing: exact discrete solution",
            "With $\\mu_{i,i+1}=\\mu$, $\\sigma_i=\\mu_w$, $\\alpha_{i,i+1}=\\alpha$, "
            "$m_i=m$ and a top contact like the others, the recursion "
            "\\eqref{eq:recursion-eta} has constant coefficients, and its solution "
            "starts from $P_{-1,0}=P_0$ (second line).",
            P[i],
            display,
            check=sol_check,
            extra=((P[-1], P0),),
            where=[*defs, Definition(P[-1], hom.P_homogeneous(sp.Integer(-1)), shown=False)],
        ),
        verified_step(
            "saturation",
            "Saturation",
            "For $\\mu_w>0$ the factor $t$ lies in $(0,1)$ and the forces saturate at the "
            "fixed point of the recursion (second line). At saturation the wall friction "
            "$\\mu_w N_\\infty$ of each grain, with $N_\\infty=2\\vartheta P_\\infty$ from "
            "Eq.~\\eqref{eq:wall-force}, carries exactly its weight (third line).",
            P_inf,
            hom.P_saturation(),
            check=sat_check,
            extra=(
                (M_(vt, P_inf), S_(m_s * g / (e + mu_w), M_(t_h, vt, P_inf))),
                (mu_w * N_inf, m_s * g),
            ),
            where=[*hidden, Definition(N_inf, 2 * vt * P_inf)],
        ),
        verified_step(
            "moment-saturated",
            "The moment balance at saturation",
            "In the saturated homogeneous column the friction forces of the two grain "
            "contacts cancel in the torque \\eqref{eq:moment} and the wall friction is "
            "left over: the torque about the centre of every grain is $-m g r$, not zero.",
            tau_i / r,
            -mu_w * N_inf,
            extra=((None, -m_s * g),),
            where=[
                Definition(P[i - 1], P_inf),
                Definition(P[i], P_inf),
                Definition(tau_i, moment_balance(i) * r, shown=False),
                Definition(mu[i], mu_s, shown=False),
                Definition(mu[i - 1], mu_s, shown=False),
                Definition(sigma[i], mu_w, shown=False),
                Definition(N[i], 2 * vt * P_inf, shown=False),
                Definition(N_inf, 2 * vt * P_inf, shown=False),
                *hidden,
            ],
        ),
        verified_step(
            "decay",
            "Decay per grain",
            "The distance to saturation shrinks by the factor $t$ per grain.",
            (P[i + 1] - P_inf) / (P[i] - P_inf),
            hom.decay_per_grain(),
            where=[*ph, *hidden],
        ),
    ]


SECTION = Section(
    "homogeneous",
    "Homogeneous packing",
    "sec:homogeneous",
    (
        "Constant $\\mu$, $\\sigma_i=\\mu_w$, $\\alpha$ and $m$: the recursion has constant "
        "coefficients and is solved exactly."
    ),
    (build_homogeneous,),
)
