"""Audit entries for the numbers the paper states: parameters, overweights, saturations."""

from __future__ import annotations

import math

import numpy as np

from mumodel.numeric import _kernels as kern
from mumodel.numeric.comparison import agrees_at_printed_precision, decimals
from mumodel.numeric.ensemble import ensemble_packing
from mumodel.numeric.packing import mu_profile
from mumodel.numeric.paper import FIG2, stated_number_id
from mumodel.symbolic.audit.context import AuditContext, Fig4Statement, solve_checked
from mumodel.symbolic.audit.entry import AuditConsistencyError, AuditEntry
from mumodel.symbolic.audit.helpers import find_statement, fixed, sig
from mumodel.symbolic.symbols import alpha_s, g, m_s, mu_s, mu_w


def _saturation(f: Fig4Statement) -> float:
    """The saturation ``m g / (2 sigma vartheta)`` at the parameters of Fig. 4 (``g = 1``)."""

    return float(kern.saturation(f.mass, 1.0, f.mu0, f.sigma, math.radians(f.alpha_deg)))


def num_ensemble(ctx: AuditContext) -> AuditEntry:

    text, cap = ctx.section("section2"), ctx.caption("fig2")
    pat_s = r"\$\\sigma_\{?i\}?\\in\[([-0-9.]+),([-0-9.]+)\]\$"
    pat_m = r"\$\\mu_\{i,i\+1\}\\in\[([-0-9.]+),([-0-9.]+)\]\$"
    pat_a = r"\$\\alpha_\{i,i\+1\}=\\pi/(\d+)\$"
    s_t, m_t, a_t = (find_statement(p, text, "the Sec. 2 ranges") for p in (pat_s, pat_m, pat_a))
    s_c, m_c, a_c = (find_statement(p, cap, "the Fig. 2 ranges") for p in (pat_s, pat_m, pat_a))
    mass_c = find_statement(r"\$m_\{?i\}?=([0-9.]+)\(?g\)?\$", cap, "the mass in Fig. 2")
    cfg = find_statement(r"(\d+)configurations", text, "the number of configurations")
    sz = find_statement(r"for(\d+)grains,eachoneofmass([0-9.]+)g", text, "the Sec. 2 sizes")
    same = (
        s_t.groups() == s_c.groups()
        and m_t.groups() == m_c.groups()
        and a_t.groups() == a_c.groups()
        and float(mass_c.group(1)) == float(sz.group(2))
    )
    sigmas = (float(s_t.group(1)), float(s_t.group(2)))
    mus = (float(m_t.group(1)), float(m_t.group(2)))
    a = math.pi / float(a_t.group(1))
    configs, grains, mass = int(cfg.group(1)), int(sz.group(1)), float(sz.group(2))

    # the same seeded draws as the Fig. 2 of `mumodel figures`
    packing = ensemble_packing(configs, grains, mus, sigmas, a, mass, FIG2.seed)
    res = solve_checked(packing)
    viol = res.violations()
    bottom = res.P[:, -1]

    lo = float(kern.saturation(mass, 1.0, mus[0], sigmas[1], a))
    hi = float(kern.saturation(mass, 1.0, mus[1], sigmas[0], a))
    eta_min = float(kern.eta(mus[0], a))
    ok = same and not viol
    printed = (
        f"$\\sigma_i\\in[{s_t.group(1)},{s_t.group(2)}]$, $\\mu_{{i,i+1}}\\in[{m_t.group(1)},"
        f"{m_t.group(2)}]$, $\\alpha=\\pi/{a_t.group(1)}$, {configs} configurations of {grains} "
        f"grains of {sig(mass)} g (Sec. 2 and caption of Fig. 2)"
    )
    return AuditEntry(
        "num:fig2-ensemble",
        "Sec. 2 and caption of Fig. 2",
        printed,
        f"all {configs} seeded random configurations admissible; apparent mass at {grains} "
        f"grains {fixed(float(bottom.mean()))} g (range {fixed(float(bottom.min()))}-"
        f"{fixed(float(bottom.max()))} g)",
        "agrees" if ok else "differs",
        (
            (
                "The caption repeats the ranges of the text. "
                if same
                else "The caption and the text give different parameters. "
            )
            + f"Every contact has $\\mu<\\tan\\alpha={sig(math.tan(a))}$ and "
            f"$\\sigma\\le{sig(sigmas[1])}<\\eta$ ($\\eta\\ge{sig(eta_min)}$), so no wall "
            "pulls and "
            "no contact is in tension "
            f"({len(viol)} violations in the ensemble, uniform draws, seed {FIG2.seed}). The "
            f"saturation $m/(2\\sigma\\vartheta)$ spans {fixed(lo)}-{fixed(hi)} g over the ranges. "
            "The comparison with Ref. [clement/epj/2005] cannot be tested here."
        ),
    )


def num_overweight(ctx: AuditContext) -> list[AuditEntry]:

    f = ctx.fig4
    a = math.radians(f.alpha_deg)
    sat = _saturation(f)
    far = float(ctx.solve(P0=0.0, grains=2000).P[0, -1])
    sym = float(
        ctx.results["saturation"].subs({m_s: f.mass, g: 1, mu_s: f.mu0, mu_w: f.sigma, alpha_s: a})
    )
    if not (math.isclose(sat, far, rel_tol=1e-9) and math.isclose(sat, sym, rel_tol=1e-12)):
        raise AuditConsistencyError(f"saturation: kernel {sat}, solver {far}, symbolic {sym}")
    vert = sat * float(kern.theta(f.mu0, a))
    ok = agrees_at_printed_precision(sat, f.text_overweight) and agrees_at_printed_precision(
        sat, f.overweight
    )
    consistent = (
        f.text_overweight == f.overweight and f.text_sigma == f.sigma and f.text_mass == f.mass
    )
    out = [
        AuditEntry(
            stated_number_id("overweight"),
            "Sec. 2.2 and caption of Fig. 4",
            f"$P_0={f.text_overweight}$ g (with $\\sigma_i={sig(f.sigma)}$, $\\mu={sig(f.mu0)}$, "
            f"$\\alpha={sig(f.alpha_deg)}^\\circ$, $m={sig(f.mass)}$ g)",
            f"$P_\\infty=m g/(2\\sigma\\vartheta)={fixed(sat, 3)}$ g",
            "agrees" if ok else "differs",
            (
                f"The overweight is the saturation value of the normal contact force "
                f"({fixed(sat, 3)} g: kernel, solver at 2000 grains and the symbolic "
                "result agree), "
                "as Sec. 3.1 requires ('another silo ... in which the pressure has reached its "
                "saturated value'). This fixes the apparent-mass convention: the vertical load "
                f"$\\theta P$ saturates at {fixed(vert, 1)} g instead."
            )
            if ok
            else (
                f"The printed overweight {f.text_overweight} g is not the saturation value "
                f"{fixed(sat, 3)} g of these parameters."
            ),
        ),
        AuditEntry(
            "num:fig4-parameters",
            "caption of Fig. 4 against Sec. 2.2",
            f"caption: {f.overweight} g, $\\sigma_i={sig(f.sigma)}$, $m_i={sig(f.mass)}$ g; text: "
            f"{f.text_overweight} g, $\\sigma_i={sig(f.text_sigma)}$, {f.grains} grains of "
            f"{sig(f.text_mass)} g",
            "the same parameters" if consistent else "different parameters",
            "agrees" if consistent else "differs",
            f"Top curve profile as printed: ${f.profile_latex}$, i.e. $\\mu_0={sig(f.mu0)}$, "
            f"$b={sig(f.b)}$, $c={sig(f.c)}$; the top contact $(-1,0)$ carries $P_0$ with the bulk "
            f"$\\mu_0$ (convention).",
        ),
    ]
    return out


def num_fig6_fig7(ctx: AuditContext) -> list[AuditEntry]:
    f = ctx.fig4
    sat = _saturation(f)
    out: list[AuditEntry] = []
    cap6 = ctx.caption("fig6")
    m6 = find_statement(r"equals\$([0-9.]+)\$g", cap6, "the saturation value in Fig. 6")
    stated = m6.group(1)
    prof = ctx.solve(P0=0.0, grains=200).P[0]
    at_n = float(prof[f.grains - 1])
    nearest = int(np.argmin(np.abs(prof - float(stated)))) + 1
    ok6 = agrees_at_printed_precision(sat, stated)
    out.append(
        AuditEntry(
            stated_number_id("fig6"),
            "caption of Fig. 6",
            f"'Overweight and saturated pressure equals {stated} g'",
            f"$P_\\infty={fixed(sat, 3)}$ g",
            "agrees" if ok6 else "differs",
            (
                f"The saturation of these parameters is {fixed(sat, 3)} g (Sec. 2.2 uses "
                f"{f.text_overweight} g). "
                f"Without overweight the contact force at the bottom of {f.grains} grains is "
                f"{fixed(at_n, 3)} g; {stated} g is reached at about {nearest} grains "
                f"({fixed(float(prof[nearest - 1]), 3)} g). The source of {stated} g cannot be "
                "identified."
            )
            if not ok6
            else f"{stated} g is the saturation {fixed(sat, 3)} g.",
        )
    )
    cap7 = ctx.caption("fig7")
    m7 = find_statement(r"([0-9.]+)goverweight", cap7, "the overweight in Fig. 7")
    s7 = m7.group(1)
    ok7 = agrees_at_printed_precision(sat, s7)
    out.append(
        AuditEntry(
            stated_number_id("fig7"),
            "caption of Fig. 7",
            f"'{s7} g overweight'",
            f"$P_\\infty={fixed(sat, 3)}$ g",
            "agrees" if ok7 else "differs",
            (
                f"{s7} g differs from the saturation {fixed(sat, 3)} g by "
                f"{fixed(abs(float(s7) - sat), 3)} g, more than the printed precision "
                f"({0.5 * 10 ** -decimals(s7):g} g); the same overweight is quoted as "
                f"{f.text_overweight} g (Sec. 2.2) and {stated} g (Fig. 6)."
            )
            if not ok7
            else f"{s7} g is the saturation {fixed(sat, 3)} g to the printed precision.",
        )
    )
    return out


def num_fig5(ctx: AuditContext) -> AuditEntry:
    f = ctx.fig4
    text = ctx.section("sec3/1")
    mm = find_statement(r"from\$([0-9.]+)\$to\$([0-9.]+)\$", text, "the range of mu (Fig. 5)")
    lo, hi = mm.group(1), mm.group(2)

    prof = mu_profile(f.mu0, f.b, f.c, f.grains)
    first, last = float(prof[0]), float(prof[-1])
    ok = agrees_at_printed_precision(first, lo) and agrees_at_printed_precision(last, hi)
    within = int(np.argmax(np.abs(prof - f.mu0) < 1e-3))
    return AuditEntry(
        "num:fig5-mu-range",
        "Sec. 3.1 (Fig. 5)",
        f"'$\\mu$ changes from ${lo}$ to ${hi}$'",
        f"$\\mu_{{0,1}}={sig(first)}$, $\\mu_{{{f.grains - 1},{f.grains}}}={sig(last)}$",
        "agrees" if ok else "differs",
        f"With the printed profile of Fig. 4 ($b={sig(f.b)}$, $c={sig(f.c)}$), $\\mu$ rises "
        f"from $\\mu_0+b$ to $\\mu_0$; it is within 0.001 of $\\mu_0$ from contact {within} on "
        f"(filled mass {sig((within + 1) * f.mass)} g): a thin layer, as stated. With the "
        f"mirrored sign $b={sig(-f.b)}$ (the sign that gives a maximum, claim:fig4-maximum) "
        f"$\\mu$ would fall from {sig(f.mu0 - f.b)} to {sig(f.mu0)}.",
    )
