"""Audit entries for the numbers the paper states: parameters, overweights, saturations."""

from __future__ import annotations

import math

from mumodel.numeric import _kernels as kern
from mumodel.numeric.comparison import fixed, sig
from mumodel.numeric.ensemble import ensemble_packing
from mumodel.numeric.paper import FIG2
from mumodel.numeric.verdicts import (
    fig5_mu_range,
    saturation_of,
    stated_fig6,
    stated_fig7,
    stated_overweight,
)
from mumodel.symbolic.audit.context import AuditContext, solve_checked
from mumodel.symbolic.audit.entry import AuditConsistencyError, AuditEntry, MissingError
from mumodel.symbolic.audit.helpers import UNIT, find_statement, printed_number
from mumodel.symbolic.symbols import alpha_s, g, m_s, mu_s, mu_w


def num_ensemble(ctx: AuditContext) -> AuditEntry:

    text, cap = ctx.section("section2"), ctx.caption("fig2")
    pat_s = r"\$\\sigma_\{?i\}?\\in\[([-0-9.]+),([-0-9.]+)\]\$"
    pat_m = r"\$\\mu_\{i,i\+1\}\\in\[([-0-9.]+),([-0-9.]+)\]\$"
    pat_a = r"\$\\alpha_\{i,i\+1\}=\\pi/(\d+)\$"
    s_t, m_t, a_t = (find_statement(p, text, "the Sec. 2 ranges") for p in (pat_s, pat_m, pat_a))
    s_c, m_c, a_c = (find_statement(p, cap, "the Fig. 2 ranges") for p in (pat_s, pat_m, pat_a))
    mass_c = find_statement(rf"\$m_\{{?i\}}?=([0-9.]+){UNIT}", cap, "the mass in Fig. 2")
    cfg = find_statement(r"(\d+)configurations", text, "the number of configurations")
    sz = find_statement(r"for(\d+)grains,eachoneofmass([0-9.]+)g", text, "the Sec. 2 sizes")
    sigmas = tuple(
        printed_number(t, "a sigma bound of Sec. 2", "coefficient") for t in s_t.groups()
    )
    mus = tuple(printed_number(t, "a mu bound of Sec. 2", "coefficient") for t in m_t.groups())
    a = math.pi / printed_number(a_t.group(1), "alpha = pi/n of Sec. 2", "pi over")
    configs = int(printed_number(cfg.group(1), "the configurations of Sec. 2", "configurations"))
    grains = int(printed_number(sz.group(1), "the grains of Sec. 2", "grains"))
    mass = printed_number(sz.group(2), "the mass of Sec. 2", "mass")
    caption_mass = printed_number(mass_c.group(1), "the mass of Fig. 2", "mass")

    same = (
        s_t.groups() == s_c.groups()
        and m_t.groups() == m_c.groups()
        and a_t.groups() == a_c.groups()
        and caption_mass == mass
    )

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
    """The overweight of Sec. 2.2 (the verdict of :mod:`mumodel.numeric.verdicts`, after the
    kernel, the solver at 2000 grains and the symbolic saturation are checked equal), and the
    caption of Fig. 4 against the text."""
    ctx.require_text()
    f = ctx.fig4
    text_sigma = f.text_sigma
    if text_sigma is None:  # require_text has raised for it
        raise MissingError("sigma of Sec. 2.2 was not read")
    a = math.radians(f.alpha_deg)
    sat = saturation_of(f)
    far = float(ctx.solve(P0=0.0, grains=2000).P[0, -1])
    sym = float(
        ctx.results["saturation"].subs({m_s: f.mass, g: 1, mu_s: f.mu0, mu_w: f.sigma, alpha_s: a})
    )
    if not (math.isclose(sat, far, rel_tol=1e-9) and math.isclose(sat, sym, rel_tol=1e-12)):
        raise AuditConsistencyError(f"saturation: kernel {sat}, solver {far}, symbolic {sym}")
    pairs = (  # compared as printed (the overweights) or as numbers, shown as printed
        ("the overweight", f.text_overweight, f.overweight, f"{f.text_overweight} g",
         f"{f.overweight} g"),
        ("$\\sigma_i$", text_sigma, f.sigma, sig(text_sigma), sig(f.sigma)),
        ("the grain mass", f.text_mass, f.mass, f"{sig(f.text_mass)} g", f"{sig(f.mass)} g"),
    )  # fmt: skip
    unlike = [f"{what} ({shown_text} in the text, {shown_caption} in the caption)"
              for what, text, caption, shown_text, shown_caption in pairs
              if text != caption]  # fmt: skip
    if f.top_overweight not in (None, f.overweight):  # the caption against itself
        unlike.append(f"the caption's overweights ({f.overweight} g for the middle curve, "
                      f"{f.top_overweight} g for the top curve)")  # fmt: skip
    consistent = not unlike
    return [
        stated_overweight(f),
        AuditEntry(
            "num:fig4-parameters",
            "caption of Fig. 4 against Sec. 2.2",
            f"caption: {f.overweight} g, $\\sigma_i={sig(f.sigma)}$, $m_i={sig(f.mass)}$ g; text: "
            f"{f.text_overweight} g, $\\sigma_i={sig(text_sigma)}$, {f.grains} grains of "
            f"{sig(f.text_mass)} g",
            "the same parameters" if consistent else "different parameters",
            "agrees" if consistent else "differs",
            ("" if consistent else f"They differ in {', '.join(unlike)}. ")
            + f"Top curve profile as printed: ${f.profile_latex}$, i.e. $\\mu_0={sig(f.mu0)}$, "
            f"$b={sig(f.b)}$, $c={sig(f.c)}$; the top contact $(-1,0)$ carries $P_0$ with the bulk "
            f"$\\mu_0$ (convention).",
        ),
    ]


def fig6_fig7_overweights(ctx: AuditContext) -> tuple[str, str]:
    """The saturation the caption of Fig. 6 prints (its overweight too) and the overweight of
    Fig. 7, as printed."""
    m6 = find_statement(
        rf"equals\$([0-9.]+){UNIT}", ctx.caption("fig6"), "the saturation value in Fig. 6"
    )
    m7 = find_statement(
        rf"([0-9.]+){UNIT}overweight", ctx.caption("fig7"), "the overweight in Fig. 7"
    )
    printed_number(m6.group(1), "the saturation of Fig. 6", "overweight")
    printed_number(m7.group(1), "the overweight of Fig. 7", "overweight")
    return m6.group(1), m7.group(1)


def num_fig6_fig7(ctx: AuditContext) -> list[AuditEntry]:
    """The saturation of the caption of Fig. 6 and the overweight of Fig. 7, as printed."""
    fig6, fig7 = fig6_fig7_overweights(ctx)
    return [stated_fig6(ctx.fig4, fig6), stated_fig7(ctx.fig4, fig7, fig6)]


def num_fig5(ctx: AuditContext) -> AuditEntry:
    """The range of mu that Sec. 3.1 states for Fig. 5, as printed."""
    text = ctx.section("sec3/1")
    mm = find_statement(r"from\$([0-9.]+)\$to\$([0-9.]+)\$", text, "the range of mu (Fig. 5)")
    for bound in mm.groups():
        printed_number(bound, "a bound of the range of mu of Fig. 5", "coefficient")
    return fig5_mu_range(ctx.fig4, mm.group(1), mm.group(2))
