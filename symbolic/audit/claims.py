"""Audit entries for the paper's claims that the model can test (Pascal law, maxima, ...)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import sympy as sp

from mumodel.numeric import _kernels as kern
from mumodel.numeric.comparison import decimals, sig
from mumodel.numeric.envelope import StaticProblem, witness
from mumodel.numeric.experiments import b_values
from mumodel.numeric.packing import Packing
from mumodel.numeric.paper import FIG6
from mumodel.numeric.rolling import r_star, saturation_threshold
from mumodel.numeric.verdicts import (
    fig6_family,
    moment_omitted,
    with_text,
)
from mumodel.symbolic.audit.context import AuditContext, solve_checked
from mumodel.symbolic.audit.entry import AuditConsistencyError, AuditEntry
from mumodel.symbolic.audit.helpers import find_statement, printed_number
from mumodel.symbolic.audit.stated_numbers import fig6_fig7_overweights
from mumodel.symbolic.latex.printer import paper_latex
from mumodel.symbolic.model import contact as c
from mumodel.symbolic.model import statics
from mumodel.symbolic.model.recursion import recursion_p_form_named
from mumodel.symbolic.symbols import P0, P, alpha, g, i, m, mu, sigma


def claim_pascal(ctx: AuditContext) -> AuditEntry:

    smooth = recursion_p_form_named(i).subs(sigma[i], 0)
    th_i = c.theta_of(mu[i], alpha[i])
    th_p = c.theta_of(mu[i - 1], alpha[i - 1])
    sym_ok = sp.cancel(sp.together(th_i * smooth - (m[i] * g + th_p * P[i - 1]))) == 0
    f = ctx.fig4
    rng = np.random.default_rng(7)
    packing = Packing.from_arrays(
        mu=rng.uniform(0.0, 0.9, size=(5, f.grains)),
        sigma=0.0,
        alpha=math.radians(f.alpha_deg),
        m=rng.uniform(5.0, 15.0, size=(5, f.grains)),
    )
    res = solve_checked(packing)
    dev = float(np.abs(res.vertical - res.filled_mass).max())
    ok = sym_ok and dev < 1e-9
    return AuditEntry(
        "claim:pascal",
        "Sec. 2 ('reduces to the Pascal law ... if the walls are absolutely smooth')",
        "with $\\sigma_i=0$ eq. (4) gives the Pascal law",
        "$\\theta_{i,i+1}P_{i,i+1}=m_i g+\\theta_{i-1,i}P_{i-1,i}$ at $\\sigma_i=0$",
        "agrees" if ok else "differs",
        f"Symbolically the recursion at $\\sigma_i=0$ passes the whole weight down "
        f"({'simplify: 0' if sym_ok else 'FAILS'}); numerically (5 random packings, random "
        f"$\\mu$ and masses, {f.grains} grains) the vertical load equals the filled mass to "
        f"{sig(dev, 2)} g. The normal force $P$ itself is the load over $\\theta_{{i,i+1}}$: "
        "proportional to the depth only where $\\mu$ and $\\alpha$ are constant.",
    )


def claim_tan(ctx: AuditContext) -> AuditEntry:
    f = ctx.fig4
    rows = []
    worst_n, worst_p = 0.0, 0.0
    for deg in (30.0, f.alpha_deg, 60.0):
        dev_p, dev_n = ctx.tan_alpha_deviations(deg)
        worst_p = max(worst_p, dev_p)
        worst_n = max(worst_n, dev_n)
        rows.append(f"{sig(deg)}°")
    ok = worst_n < 1e-8 and worst_p < 1e-8
    return AuditEntry(
        "claim:tan-alpha-mu",
        "Sec. 2.1 ('if $\\tan\\alpha=\\mu$ ... grains do not lean against the wall')",
        "at $\\tan\\alpha=\\mu$ the pressure follows the Pascal law, eq. (7)",
        "$N_i=0$, $P_{i,i+1}=(i+1)m g\\cos\\alpha$",
        "agrees" if ok else "differs",
        f"Solver at $\\mu=\\tan\\alpha$ for $\\alpha$ = {', '.join(rows)} ({f.grains} grains, "
        f"$\\sigma={sig(f.sigma)}$): wall forces vanish to {sig(worst_n, 2)} g and "
        f"$P=(i+1)m\\cos\\alpha$ to {sig(worst_p, 2)} g -- the wall friction plays no role. "
        "Eq. (5) reproduces this only with the derived effective height (eq:lambda.htilde).",
    )


def claim_flat(ctx: AuditContext) -> AuditEntry:
    f = ctx.fig4
    ow = float(f.overweight)
    res = ctx.solve(P0=ow)
    P_ = res.P[0]
    dev = float(np.abs(P_ - ow).max())
    t = sp.Symbol("t", positive=True)
    ps, p0s = sp.symbols("P_s P_0", positive=True)
    seq = ps + (p0s - ps) * t ** (i + 1)
    mono = sp.simplify((seq.subs(i, i + 1) - seq) / ((p0s - ps) * t ** (i + 1)))
    flat = dev <= 0.5 * 10.0 ** (-decimals(f.overweight)) and mono == t - 1
    return AuditEntry(
        "claim:flat-overweight",
        "Sec. 2.2 (middle curve of Fig. 4) and Sec. 3.1 ('no maximum ... when "
        "$\\mu=\\mathrm{const}$')",
        "with constant $\\mu$ and the saturation as overweight the curve is flat; no maximum",
        f"$P_{{i,i+1}}=P_\\infty+(P_0-P_\\infty)t^{{\\,i+1}}$, monotone: "
        f"$\\Delta P/((P_0-P_\\infty)t^{{\\,i+1}})={paper_latex(mono)}<0$",
        "agrees" if flat else "differs",
        f"For the middle curve ($P_0={f.overweight}$ g, $\\mu={sig(f.mu0)}$) the solver's "
        f"$P$ stays within {sig(dev, 2)} g of $P_0$ over {f.grains} grains (the printed "
        f"{f.overweight} g is the saturation rounded). For any overweight the homogeneous "
        "profile is monotone ($0<t<1$): no maximum with constant $\\mu$.",
    )


def _fig6_b_values(ctx: AuditContext) -> tuple[float, float, float, list[float]]:
    """``(start, stop, step, values)`` of the family of ``b`` in the caption of Fig. 6."""
    rng_m = find_statement(
        r"from\$(-?[0-9.]+)\$to\$(-?[0-9.]+)\$through\$([0-9.]+)\$",
        ctx.caption("fig6"),
        "the b range of Fig. 6",
    )
    start, stop = (printed_number(x, "a b bound of Fig. 6", "b") for x in rng_m.groups()[:2])
    step = printed_number(rng_m.group(3), "the b step of Fig. 6", "step")
    family = replace(FIG6, b_start=start, b_stop=stop, b_step=step)
    return start, stop, step, [float(b) for b in b_values(family)]


def claim_fig6(ctx: AuditContext) -> AuditEntry:
    """The b family of Figs. 6 and 7 as its caption prints it
    (:func:`mumodel.numeric.verdicts.fig6_family`)."""
    start, stop, step, _ = _fig6_b_values(ctx)
    up = find_statement(
        r"upperonecorrespondsto\$b=(-?[0-9.]+)\$", ctx.caption("fig6"), "the upper curve of Fig. 6"
    )
    upper = printed_number(up.group(1), "the b of the upper curve of Fig. 6", "b")
    fig6, fig7 = fig6_fig7_overweights(ctx)
    return fig6_family(ctx.fig4, start, stop, step, upper, float(fig6), float(fig7))


JANSSEN_WALL_FRICTIONS = (0.2, 0.25, 0.3)
"""Wall frictions of the constant-mu family that claim:no-universal-curve compares with (each
column loaded with its own saturation)."""


def claim_universal(ctx: AuditContext) -> AuditEntry:

    f = ctx.fig4
    ow = float(f.overweight)
    a = math.radians(f.alpha_deg)
    start, stop, _, bs = _fig6_b_values(ctx)
    base = ctx.solve(b=0.0, P0=ow).P[0] / ow
    spread_b = max(float(np.abs(ctx.solve(b=b, P0=ow).P[0] / ow - base).max()) for b in bs)
    # Janssen-only family: constant mu, each with its own saturation as overweight, rescaled
    curves = []
    for sg in JANSSEN_WALL_FRICTIONS:
        sat = float(kern.saturation(f.mass, 1.0, f.mu0, sg, a))
        curves.append(ctx.solve(b=0.0, P0=sat, sigma=sg).P[0] / sat)
    spread_j = max(float(np.abs(cv - curves[0]).max()) for cv in curves)
    ok = spread_b > 10 * spread_j and spread_b > 0.01
    return AuditEntry(
        "claim:no-universal-curve",
        "Sec. 3.2 ('there is no universal rescaled curve for different parameters')",
        "the rescaled curves of Fig. 6 do not collapse",
        f"largest difference between rescaled curves of the family: {sig(spread_b, 3)} "
        "(overweight units)",
        "agrees" if ok else "differs",
        f"Apparent over overweight against filled mass over overweight: the curves for $b$ in "
        f"[{sig(start)}, {sig(stop)}] differ from $b=0$ by up to {sig(spread_b, 3)}, "
        "while constant-"
        f"$\\mu$ curves with different wall friction ($\\sigma$ = "
        f"{', '.join(f'{s:g}' for s in JANSSEN_WALL_FRICTIONS)}, each loaded "
        f"with its own saturation) all lie at 1 (flat) to {sig(spread_j, 2)}: the extra scale is "
        "the $\\mu$ profile, as the paper says.",
    )


def moment_claim(ctx: AuditContext, moment: sp.Expr) -> AuditEntry:
    f = ctx.fig4
    verdict = moment_omitted(f)
    # the column result: the moment balance of the grains above a contact with Coulomb's bound
    a = math.radians(f.alpha_deg)
    p0 = float(f.overweight)
    values = {
        statics.Mtot: f.grains * f.mass, g: 1, P0: p0, statics.mu_max: f.mu0,
        alpha[i]: a, alpha[-1]: a,
    }  # fmt: skip
    bound = float(statics.column_bound(i, sp.Integer(0)).xreplace(values))
    slope = 1.0 / (math.cos(a) + f.mu0 * (1 + math.sin(a)))
    lp = witness(
        StaticProblem.build(
            grains=f.grains, mu_max=f.mu0, sigma_max=f.sigma, mass=f.mass,
            alpha_deg=f.alpha_deg, P0=p0, torque=True,
        ),
        f.grains - 1,
    )  # fmt: skip
    lp_min = float(lp.P[-1])
    if abs(lp_min - bound) > 1e-6 * bound:
        raise AuditConsistencyError(
            f"claim:moment: the column bound {bound} and the LP minimum {lp_min} differ"
        )
    vt = math.sin(a) - f.mu0 * math.cos(a)
    sat = f.mass / (2 * f.sigma * vt)
    r_st = r_star(mu=f.mu0, sigma=f.sigma, alpha_deg=f.alpha_deg)
    flat = saturation_threshold(
        sat, mass=f.mass, alpha_deg=f.alpha_deg, mu_max=f.mu0, sigma_max=f.sigma
    )
    return with_text(
        verdict,
        derived=f"${paper_latex(moment)}=0$ (torque about the centre over the radius)",
        detail=verdict.detail + " With the moment balance imposed the column "
        "cannot saturate within this model (point contacts between circular grains, no "
        "rolling resistance, exactly one wall contact and two neighbour contacts per grain, no "
        "friction from front and back plates): summing the moment and vertical balances of the "
        "grains above "
        "contact $i$ gives $P_{i,i+1}\\cos\\alpha+F_{i,i+1}(1+\\sin\\alpha)=M_ig+P_0\\cos\\alpha"
        "+F_{-1,0}(1+\\sin\\alpha)$ whatever the walls carry, so with $F\\le\\mu_{\\max}P$ "
        "and the paper's friction senses $P_{i,i+1}\\ge(M_ig+P_0\\cos\\alpha)/(\\cos\\alpha+"
        "\\mu_{\\max}(1+\\sin\\alpha))$, linear in the filled mass $M_i$ "
        f"({sig(slope, 4)} g per g at $\\mu_{{\\max}}={sig(f.mu0)}$). For the {f.grains}-grain "
        f"column of Fig. 4 with {sig(p0)} g overweight the bottom contact carries at least "
        f"{sig(bound, 5)} g (the linear programme of every admissible configuration attains "
        f"{sig(lp_min, 5)} g), against the $\\mu$-model's saturation {sig(sat, 4)} g. Rolling "
        "resistance $R>0$ lifts this: a column flat at that saturation is admissible from "
        f"$R={sig(flat, 3)}$ (paper senses; a linear programme), while "
        f"$R^*=\\sigma\\vartheta/(1+\\vartheta)={sig(r_st, 3)}$ is what the $\\mu$-model's own "
        "saturated state ($F=\\mu P$, $W=\\sigma N$) needs.",
    )
