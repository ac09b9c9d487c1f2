"""Audit entries for the paper's continuum (Janssen) equations.

Eqs. (1), (6) with the definitions after it, (5), (7), (8) and (9), each
against the exact discrete solution of the homogeneous column.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from typing import Any

import sympy as sp

from mumodel.numeric.comparison import fixed, sig
from mumodel.numeric.janssen import kj_curve
from mumodel.symbolic.audit.context import AuditContext, homogeneous_numbers
from mumodel.symbolic.audit.entry import AuditConsistencyError, AuditEntry, MissingError
from mumodel.symbolic.audit.helpers import (
    ETA,
    HOM_DOMAIN,
    LAMBDA_DOMAIN,
    VT,
    contact_coefficients,
    eq_ref,
    equal_or_reason,
    paper_source_tex,
    printed_value,
    read_relation,
    tex,
)
from mumodel.symbolic.latex.printer import paper_latex
from mumodel.symbolic.model import contact as c
from mumodel.symbolic.model.continuum import htilde_sym, zeta_geometry, zeta_sym
from mumodel.symbolic.model.homogeneous import P_homogeneous, P_saturation, decay_per_grain
from mumodel.symbolic.model.recursion import recursion_p_form_named
from mumodel.symbolic.parsing.safeparse import Relation
from mumodel.symbolic.parsing.source import Equation
from mumodel.symbolic.parsing.tables import LAMBDA, homogeneous_table, local_table
from mumodel.symbolic.symbols import (
    P0,
    P,
    alpha,
    alpha_s,
    d,
    g,
    h,
    i,
    m,
    m_s,
    mu,
    mu_s,
    mu_w,
    rho,
    sigma,
)

# the printed definition of the effective height, in the prose after eq. (6)
_HTILDE = r"\$\s*(\\tilde\s*\{?\s*h\s*\}?\s*=[^$]*)\$"


def _janssen_law(ctx: AuditContext, label: str, table: Any) -> tuple[Equation, Relation, Relation]:
    """Eq. (``label``) and its two relations, ``p(z) = ...`` and ``lambda = ...``."""
    eq = ctx.equation(label)
    if len(eq.relations) != 2:
        raise MissingError(
            eq_ref(label) + " does not have the two relations p(z) = ... and lambda = ..."
        )
    return eq, read_relation(eq.relations[0], table), read_relation(eq.relations[1], table)


def eq_janss(ctx: AuditContext) -> AuditEntry:
    z, p0, lam, R, muw, kJ = sp.symbols("z p_0 lambda R mu k_J", positive=True)
    table = local_table({"z": z, "p_0": p0, "lambda": lam, "R": R, "mu": muw, "k_J": kJ})
    eq, form, length = _janssen_law(ctx, "janss", table)
    at_contacts = form.rhs.subs(
        {p0: P_saturation(), lam: _homogeneous().lam_h, z: (i + 1) * d / zeta_sym}
    )
    ok, how = equal_or_reason(at_contacts, P_homogeneous(i).subs(P0, 0), domain=HOM_DOMAIN)
    cyl_ok = sp.simplify(length.rhs - R / (2 * muw * kJ)) == 0
    derived = (
        "$P_{i,i+1}=P_\\infty(1-e^{-h/\\lambda_h})$ at the depth $h=(i+1)d/\\zeta$ of contact "
        "$i$, $P_\\infty=\\frac{m g}{2\\mu_w\\vartheta}$, "
        "$\\lambda_h=d/(\\zeta\\ln\\frac{\\eta+\\mu_w}{\\eta-\\mu_w})$ (exact discrete solution "
        "without overweight)"
    )
    printed = f"{paper_source_tex(eq.relations[0])}, {paper_source_tex(eq.relations[1])}"
    if not ok:
        return AuditEntry(
            "eq:janss",
            "eq. (1)",
            printed,
            derived,
            "differs",
            f"The printed Janssen form does not match the model's exact profile: {how}.",
        )
    detail = (
        f"The exponential form is the model's exact profile without overweight ({how}): "
        "$p_0=P_\\infty$, $\\lambda=\\lambda_h$, $z$ the depth. "
    )
    if cyl_ok:
        detail += (
            "The length $\\lambda=R/(2\\mu k_J)$ is Janssen's result for a cylinder when $R$ is "
            "its radius; the text calls $R$ the width of the silo -- if the width (diameter) is "
            "meant, Janssen's length is $R/(4\\mu k_J)$. The 1D model cannot test the cylinder."
        )
        status = "ambiguous"
    else:
        detail += (
            f"The printed length {tex(length.rhs)} is not Janssen's $R/(2\\mu k_J)$ for a "
            "cylinder of radius $R$."
        )
        status = "differs"
    return AuditEntry("eq:janss", "eq. (1)", printed, derived, status, detail)


def _homogeneous_defs(ctx: AuditContext) -> dict[str, Relation]:
    eq = ctx.equation("lambda")
    out: dict[str, Relation] = {}
    table = homogeneous_table()
    for text in eq.following:
        rel = read_relation(text, table)
        if rel.head in ("eta", "vartheta", "zeta"):
            out[rel.head] = rel
    htilde = _htilde_text(ctx)
    if not htilde:
        raise MissingError("the definition of the effective height after eq. (6) was not found")
    out["htilde"] = read_relation(htilde, table)
    missing = {"eta", "vartheta", "zeta", "htilde"} - set(out)
    if missing:
        raise MissingError(f"definitions after eq. (6) not found: {sorted(missing)}")
    return out


@dataclass(frozen=True)
class _Homogeneous:
    """Derived continuum quantities (all from the discrete solution, no paper formula used)."""

    lam_h: sp.Expr
    """Decay length in the depth: ``P = P_infty (1 - exp(-h / lam_h))`` at the contacts."""
    rho_line: sp.Expr
    """Mass per unit height of the column, ``m zeta / d``."""
    s: sp.Expr
    """Factor of the effective height ``htilde = s h``."""
    lam: sp.Expr
    """Decay length in the effective height, ``s lam_h``."""


@cache
def _homogeneous() -> _Homogeneous:
    """The :class:`_Homogeneous` quantities, derived on first use (not at import)."""
    lam_h = d / (zeta_sym * sp.log(sp.cancel(1 / decay_per_grain())))
    first = P_homogeneous(sp.Integer(0)).subs(P0, 0)  # P_{0,1} without overweight
    rho_line = m_s * zeta_sym / d
    # effective height htilde = s h that makes eq. (5)'s initial slope the first contact force
    # per grain height: rho g s = P_{0,1} zeta / d
    s = sp.simplify(first * zeta_sym / (d * rho_line * g))
    return _Homogeneous(lam_h=lam_h, rho_line=rho_line, s=s, lam=sp.simplify(s * lam_h))


def _printed(ctx: AuditContext, label: str, head: str | None = None) -> Relation:
    """The first relation of eq. (``label``); if ``head`` is given, it must define ``head``."""
    rel = read_relation(ctx.equation(label).relations[0], homogeneous_table())
    if head is not None and rel.head != head:
        raise MissingError(eq_ref(label) + f" does not define {head}")
    return rel


def _htilde_text(ctx: AuditContext) -> str:
    """The printed definition of the effective height after eq. (6) ("" if absent)."""
    m_ht = re.search(_HTILDE, ctx.paper.prose_after("lambda"))
    return str(m_ht.group(1)) if m_ht else ""


def eq_lambda(ctx: AuditContext) -> list[AuditEntry]:
    out: list[AuditEntry] = []
    defs = _homogeneous_defs(ctx)
    # definitions of eta, vartheta, zeta
    horiz, vert = contact_coefficients()
    scal = {mu[i]: mu_s, alpha[i]: alpha_s}
    derived_defs = {
        "eta": (
            sp.Mul(vert.xreplace(scal), sp.Pow(horiz.xreplace(scal), -1), evaluate=False),
            "ratio of the vertical to the horizontal force coefficient",
        ),
        "vartheta": (horiz.xreplace(scal), "horizontal force coefficient of a contact"),
        "zeta": (
            zeta_geometry(),
            "chute width over the height per grain: $d=D(1+\\sin\\alpha)$, spacing $D\\cos\\alpha$",
        ),
    }
    for name in ("eta", "vartheta", "zeta"):
        rel = defs[name]
        dv, why = derived_defs[name]
        ok, how = equal_or_reason(
            rel.rhs,
            dv,
            angles=(alpha_s,),
            domain={mu_s: (Fraction(1, 50), Fraction(1, 10))},
        )
        out.append(
            AuditEntry(
                f"eq:lambda.{name}",
                "definition after eq. (6)",
                paper_source_tex(ctx_text(ctx, name)),
                f"${paper_latex(sp.Symbol(name))}={paper_latex(dv)}$",
                "agrees" if ok else "differs",
                f"{why[0].upper()}{why[1:]}: {how}.",
            )
        )
    eq = ctx.equation("lambda")
    lam_rel = _printed(ctx, "lambda", "lambda")
    H = _homogeneous()
    ok, how = equal_or_reason(lam_rel.rhs, H.lam, domain=LAMBDA_DOMAIN)
    out.append(
        AuditEntry(
            "eq:lambda",
            "eq. (6)",
            paper_source_tex(eq.relations[0]),
            f"$\\lambda=s\\lambda_h={paper_latex(H.lam)}$",
            "agrees" if ok else "differs",
            (
                "The exact discrete decay $t^{\\,i}$, $t=\\frac{\\eta-\\mu_w}{\\eta+\\mu_w}$, over "
                "the grain height $d/\\zeta$ is $e^{-h/\\lambda_h}$ with "
                f"${paper_latex(sp.Symbol('lambda_h'))}={paper_latex(H.lam_h)}$. Matching the "
                "initial slope of eq. (5) to the first contact force per grain height "
                "($\\rho=m\\zeta/d$) fixes the effective height $\\tilde h=s h$ with "
                f"$s={paper_latex(H.s)}$; then $\\lambda=s\\lambda_h$. The printed $\\lambda$ "
                f"equals it ({how}): it is a length in the effective height, consistent with "
                "$\\tilde h=h/(\\vartheta(\\eta+\\mu_w))$ -- not with the printed $\\tilde h$ "
                "(eq:lambda.htilde)."
            )
            if ok
            else f"The printed lambda is not $s\\lambda_h$: {how}.",
        )
    )
    # effective height
    ht = defs["htilde"]
    ratio = sp.simplify(ht.rhs / (H.s * h))
    try:  # a value at the parameters of Fig. 4: the identities above do not need the caption
        vals = homogeneous_numbers(ctx)
        at_fig4 = f"{sig(float(ratio.subs(vals)))} at the parameters of Fig. 4"
    except MissingError as exc:
        at_fig4 = f"not evaluated at the parameters of Fig. 4: {exc}"
    ok_h, how_h = equal_or_reason(ht.rhs, H.s * h, domain={**HOM_DOMAIN, VT: (1, 3)})
    # at tan(alpha) = mu: vartheta -> 0 with theta = eta vartheta fixed.  1/lambda -> 0, so
    # eq. (5) tends to rho g htilde (1 - e^{-x/lambda} ~ x/lambda): the limit is rho g htilde(0).
    th, vt_ = sp.symbols("theta_0 vartheta_0", positive=True)
    on_tan = {ETA: th / vt_, VT: vt_}
    inv_lam = (1 / lam_rel.rhs.xreplace(on_tan)).replace(
        lambda e: isinstance(e, sp.log), lambda e: sp.log(sp.cancel(e.args[0]))
    )
    if sp.simplify(sp.cancel(inv_lam).subs(vt_, 0)) != 0:
        raise MissingError("the printed lambda does not diverge at tan(alpha) = mu")
    lim_pr = rho * g * sp.cancel(ht.rhs.xreplace(on_tan)).subs(vt_, 0)
    lim_co = rho * g * sp.cancel((H.s * h).xreplace(on_tan)).subs(vt_, 0)
    theta_tan = sp.simplify(c.theta_of(sp.tan(alpha_s), alpha_s))
    lim_pr_a, lim_co_a = lim_pr.subs(th, theta_tan), lim_co.subs(th, theta_tan)
    ph1 = _printed(ctx, "ph1").rhs
    limits = (
        f"At $\\tan\\alpha=\\mu$ ($\\vartheta\\to0$ with $\\eta\\vartheta=\\theta="
        f"{paper_latex(theta_tan)}$, $\\lambda\\to\\infty$) eq. (5) tends to "
        f"$\\rho g\\tilde h$: with the printed $\\tilde h$ to {tex(lim_pr_a)}, with the derived "
        f"one to {tex(lim_co_a)}; the printed eq. (7) is {tex(ph1)} (eq:ph1)."
    )
    if ok_h:
        detail = f"The printed effective height is the derived one ({how_h}). {limits}"
    else:
        detail = (
            "The derived form is the factor $s$ of eq:lambda. The "
            f"printed $\\tilde h$ is {tex(ratio)} times it ({at_fig4}), so with the printed "
            f"$\\tilde h$ the exponent of eq. (5) is that factor times the exact "
            f"$h/\\lambda_h$. {limits}"
        )
        if sp.simplify(lim_pr_a - ph1) != 0 and sp.simplify(lim_co_a - ph1) == 0:
            detail += " Only the derived effective height is consistent with eq. (7)."
    out.append(
        AuditEntry(
            "eq:lambda.htilde",
            "effective height after eq. (6)",
            paper_source_tex(ctx_text(ctx, "htilde")),
            f"$\\tilde h={paper_latex(H.s * h)}$",
            "agrees" if ok_h else "differs",
            detail,
        )
    )
    return out


def ctx_text(ctx: AuditContext, name: str) -> str:
    """The printed LaTeX of a definition after eq. (6)."""
    if name == "htilde":
        return _htilde_text(ctx)
    for text in ctx.equation("lambda").following:
        if re.match(r"\s*\\" + name + r"\b", text):
            return str(text)
    return ""


def eq_ph(ctx: AuditContext) -> list[AuditEntry]:
    out: list[AuditEntry] = []
    H = _homogeneous()
    rel = _printed(ctx, "ph", "P")
    defs = _homogeneous_defs(ctx)
    lam_p = _printed(ctx, "lambda").rhs
    ht_p = defs["htilde"].rhs
    printed_P = rel.rhs.xreplace({LAMBDA: lam_p, htilde_sym: ht_p, rho: H.rho_line})
    consistent_P = rel.rhs.xreplace({LAMBDA: lam_p, htilde_sym: H.s * h, rho: H.rho_line})
    exact = P_saturation() * (1 - sp.exp(-h / H.lam_h))
    # exponent: printed htilde / lambda against the exact h / lambda_h
    exp_ratio = sp.factor(sp.simplify((ht_p / lam_p) / (h / H.lam_h)))
    ok_exp = exp_ratio == 1
    # numbers at Fig. 4 parameters, depth of 10 grains, and the discrete solution from the solver
    f = ctx.fig4
    num = homogeneous_numbers(ctx)
    grains = 10
    depth = {h: grains * d / zeta_sym}
    pv = printed_value(
        printed_P.subs(depth).subs(num).subs(d, 1), f"{eq_ref('ph')} with {eq_ref('lambda')}"
    )
    cv = printed_value(
        consistent_P.subs(depth).subs(num).subs(d, 1), f"{eq_ref('ph')} with {eq_ref('lambda')}"
    )
    ev = float(exact.subs(depth).subs(num).subs(d, 1))
    solver = float(ctx.solve(P0=0.0).P[0, grains - 1])
    if abs(solver - ev) > 1e-9 * max(1.0, abs(ev)):
        raise AuditConsistencyError(
            f"the exact homogeneous profile ({ev}) and the solver ({solver}) disagree"
        )
    out.append(
        AuditEntry(
            "eq:ph",
            "eq. (5) with eq. (6) and the printed effective height",
            paper_source_tex(ctx.equation("ph").relations[0]),
            f"$P={paper_latex(sp.Symbol('P_infty'))}(1-e^{{-h/\\lambda_h}})$ at the contact "
            "depths (exact discrete solution)",
            "agrees" if ok_exp else "differs",
            (
                "The exponent $\\tilde h/\\lambda$ with the printed $\\tilde h$ and "
                "$\\lambda$ is the exact $h/\\lambda_h$ (simplification)."
                if ok_exp
                else (
                    "With the printed $\\tilde h$ the exponent $\\tilde h/\\lambda$ is "
                    f"{tex(exp_ratio)} times the exact $h/\\lambda_h$ "
                    "(see eq:lambda.htilde). At the parameters of Fig. 4 "
                    f"($\\mu={sig(f.mu0)}$, $\\mu_w={sig(f.sigma)}$, "
                    f"$\\alpha={sig(f.alpha_deg)}^\\circ$, "
                    f"$m={sig(f.mass)}$ g), {grains} grains deep: eq. (5) as printed gives "
                    f"{fixed(pv)} g, with the derived $\\tilde h=h/(\\vartheta(\\eta+\\mu_w))$ "
                    f"{fixed(cv)} g, the discrete model (solver) {fixed(solver)} g (the "
                    "remaining gap is "
                    "the saturation approximation, eq:ph.saturation)."
                )
            ),
        )
    )
    # amplitude
    x = sp.Symbol("x", positive=True)
    # saturation: the decaying exponential of eq. (5) dropped (its limit at great depth)
    amp = printed_P.replace(lambda e: isinstance(e, sp.exp), lambda e: sp.Integer(0))
    ratio = sp.simplify(amp / P_saturation())
    series = sp.series(ratio.subs(mu_w, x * ETA), x, 0, 2).removeO()
    amp_v = printed_value(amp.subs(num).subs(d, 1), f"the saturation of {eq_ref('ph')}")
    sat_v = float(P_saturation().subs(num))
    exact_amp = sp.simplify(ratio - 1) == 0
    out.append(
        AuditEntry(
            "eq:ph.saturation",
            "eq. (5): the saturation value $\\rho g\\lambda$",
            "$\\rho g\\lambda$ (the limit of eq. (5), $\\rho=m\\zeta/d$)",
            f"$P_\\infty={paper_latex(P_saturation())}$ (fixed point of the recursion)",
            "agrees" if exact_amp else "differs",
            (
                f"$\\rho g\\lambda/P_\\infty={paper_latex(ratio)}"
                f"={paper_latex(series)}+O(x^2)$ with $x=\\mu_w/\\eta$: the continuum form "
                "reproduces the saturation only to leading order in $\\mu_w/\\eta$ (an "
                f"approximation the paper does not state). At the parameters of Fig. 4: "
                f"$\\rho g\\lambda={fixed(amp_v)}$ g against the exact "
                f"$P_\\infty={fixed(sat_v)}$ g, {fixed(100 * (1 - amp_v / sat_v), 1)} % "
                f"below it. The paper's overweight {f.text_value()} (Sec. 2.2) equals the exact "
                "$P_\\infty$ to its printed precision, not $\\rho g\\lambda$, and by Sec. 3.1 an "
                "overweight is a column at its saturated pressure: the continuum formula's "
                "saturation has a relative error of first order in $\\mu_w/\\eta$, which the "
                "continuum limit makes, not an error of the algebra."
            ),
        )
    )
    return out


def eq_ph1(ctx: AuditContext) -> AuditEntry:
    eq = ctx.equation("ph1")
    rel = _printed(ctx, "ph1")
    D = sp.Symbol("D", positive=True)
    at_tan = sp.simplify(
        recursion_p_form_named(i).subs({mu[i]: sp.tan(alpha[i]), mu[i - 1]: sp.tan(alpha[i - 1])})
    )
    # homogeneous: gain 1, source m g / theta(tan alpha): P_i = (i+1) m g cos(alpha)
    hom = at_tan.subs({alpha[i]: alpha_s, alpha[i - 1]: alpha_s, m[i]: m_s, sigma[i]: mu_w})
    gain = sp.simplify(sp.diff(hom, P[i - 1]))
    source = sp.simplify(hom.subs(P[i - 1], 0))
    derived = (i + 1) * source
    ok_struct = gain == 1
    printed = rel.rhs.subs({rho: m_s / (D * sp.cos(alpha_s)), h: (i + 1) * D * sp.cos(alpha_s)})
    ok, how = equal_or_reason(printed, derived, angles=(alpha_s,))
    f = ctx.fig4
    dev, nmax = ctx.tan_alpha_deviations(f.alpha_deg)
    return AuditEntry(
        "eq:ph1",
        "eq. (7)",
        paper_source_tex(eq.relations[0]),
        f"$P_{{i,i+1}}={paper_latex(derived)}$ at $\\mu=\\tan\\alpha$, depth "
        "$h=(i+1)D\\cos\\alpha$, $\\rho=m/(D\\cos\\alpha)$",
        "agrees" if ok and ok_struct else "differs",
        (
            "At $\\mu=\\tan\\alpha$ the recursion has gain 1 and adds "
            f"{tex(source)} per grain ({how}). Solver at $\\mu=\\tan\\alpha$, "
            f"{f.grains} grains: $N_i=0$ to {sig(nmax, 2)} g, $P$ equal to $(i+1)m\\cos\\alpha$ "
            f"to {sig(dev, 2)} g. (Eq. (5) reaches this limit only with the derived effective "
            "height, see eq:lambda.htilde.)"
        )
        if ok and ok_struct
        else f"The printed eq. (7) is not the limit of the recursion at tan(alpha) = mu: {how}.",
    )


def eq_myjanss(ctx: AuditContext) -> tuple[AuditEntry, Relation]:
    z, p0, lam, muw, kJ, rb = sp.symbols("z p_0 lambda mu k_J rho_b", positive=True)
    table = local_table({"z": z, "p_0": p0, "lambda": lam, "mu": muw, "k_J": kJ, "d": d})
    eq, form, length = _janssen_law(ctx, "myjanss", table)
    zz = sp.Symbol("z")
    p = sp.Function("p")
    sol = sp.dsolve(
        sp.Eq(d * p(zz).diff(zz), rb * g * d - 2 * muw * kJ * p(zz)), p(zz), ics={p(0): 0}
    ).rhs.subs(zz, z)
    lam_d = d / (2 * muw * kJ)
    ok_l, how_l = equal_or_reason(length.rhs, lam_d)
    ok_f, how_f = equal_or_reason(form.rhs.subs({p0: rb * g * lam_d, lam: lam_d}), sol)
    ok = ok_l and ok_f
    return (
        AuditEntry(
            "eq:myjanss",
            "eq. (8)",
            f"{paper_source_tex(eq.relations[0])}, {paper_source_tex(eq.relations[1])}",
            f"$p(z)={paper_latex(sol)}$ (slice balance $d\\,p'=\\rho_b g d-2\\mu k_J p$, $p(0)=0$)",
            "agrees" if ok else "differs",
            (
                "Janssen's slice balance between two parallel walls a distance $d$ apart, "
                f"solved by dsolve: length {how_l}; profile {how_f}. Here $\\mu$ is the wall "
                "friction ($\\mu_w$ in eq. (9)), not the grain-grain $\\mu$ of the model."
            )
            if ok
            else (
                f"The printed slab Janssen law is not the slice-balance solution: {how_l}; {how_f}."
            ),
        ),
        length,
    )


def eq_kj(ctx: AuditContext, myjanss_length: Relation | None) -> list[AuditEntry]:
    eq = ctx.equation("kj")
    rel = _printed(ctx, "kj", "k_J")
    lam_rel = _printed(ctx, "lambda")
    kJ = sp.Symbol("k_J", positive=True)
    if myjanss_length is None:
        raise MissingError("eq. (8) could not be read")
    janssen_len = myjanss_length.rhs.xreplace(
        {s: mu_w for s in myjanss_length.rhs.free_symbols if s.name == "mu"}
        | {s: kJ for s in myjanss_length.rhs.free_symbols if s.name == "k_J"}
    )
    sols = sp.solve(sp.Eq(lam_rel.rhs, janssen_len), kJ)
    ok, how = (False, "eq. (6) = eq. (8) has no unique solution for k_J")
    if len(sols) == 1:
        ok, how = equal_or_reason(rel.rhs, sols[0], domain=LAMBDA_DOMAIN)
    out = [
        AuditEntry(
            "eq:kj",
            "eq. (9)",
            paper_source_tex(eq.relations[0]),
            f"$k_J={paper_latex(sols[0])}$ (eq. (6) $=d/(2\\mu_w k_J)$)"
            if len(sols) == 1
            else "no unique k_J",
            "agrees" if ok else "differs",
            (
                f"Solving the printed {eq_ref('lambda')} = the printed $\\lambda$ of "
                f"{eq_ref('myjanss')} (with $\\mu\\to\\mu_w$) for $k_J$ gives the printed "
                f"{eq_ref('kj')}: {how}."
            )
            if ok
            else f"E{eq_ref('kj')[1:]} does not follow from {eq_ref('lambda')} and "
            f"{eq_ref('myjanss')}: {how}.",
        )
    ]
    return out


def eq_kj_length(ctx: AuditContext) -> AuditEntry:
    eq = ctx.equation("kj")
    rel = _printed(ctx, "kj", "k_J")
    # which length is compared

    f = ctx.fig4
    a = math.radians(f.alpha_deg)
    vals = homogeneous_numbers(ctx)
    k_depth = sp.simplify(zeta_sym * sp.log(1 / decay_per_grain()) / (2 * mu_w))
    kp = printed_value(rel.rhs.subs(vals), eq_ref("kj"))
    kd = float(k_depth.subs(vals))
    curve = kj_curve([f.mu0], [f.sigma], a)
    kp_num, kd_num = float(curve.kJ_paper[0, 0]), float(curve.kJ_depth[0, 0])
    if not math.isclose(kd, kd_num, rel_tol=1e-9):
        raise AuditConsistencyError(f"k_J (depth) symbolic {kd} and numeric {kd_num} disagree")
    model_kp = float(ctx.results["kJ"].subs({mu_s: f.mu0, mu_w: f.sigma, alpha_s: a}))
    if not math.isclose(model_kp, kp_num, rel_tol=1e-9):
        raise AuditConsistencyError(
            f"k_J (paper) symbolic {model_kp} and numeric {kp_num} disagree"
        )
    same, how = equal_or_reason(rel.rhs, k_depth, domain=LAMBDA_DOMAIN)
    if same:
        return AuditEntry(
            "eq:kj.length",
            "eq. (9): which lengths are compared",
            paper_source_tex(eq.relations[0]),
            f"$k_J={paper_latex(k_depth)}$",
            "agrees",
            f"The printed k_J is the depth-based coefficient ({how}).",
        )
    return AuditEntry(
        "eq:kj.length",
        "eq. (9): which lengths are compared",
        paper_source_tex(eq.relations[0]),
        f"$k_J={paper_latex(k_depth)}$ (from the decay length in depth "
        "$\\lambda_h=d/(2\\mu_w k_J)$)",
        "differs",
        "Eq. (9) equates the paper's $\\lambda$, a length in the effective height "
        "$\\tilde h$ (eq:lambda), with the Janssen length of eq. (8), a length in the "
        "depth $z$. The model's pressure decays as $e^{-h/\\lambda_h}$ in the depth, so the "
        f"depth-based coefficient is {tex(k_depth)}. At $\\mu={sig(f.mu0)}$, "
        f"$\\mu_w={sig(f.sigma)}$, $\\alpha={sig(f.alpha_deg)}^\\circ$: printed eq. (9) gives "
        f"{fixed(kp, 4)}, the depth-based $k_J$ {fixed(kd, 4)} (numeric kernels: "
        f"{fixed(kp_num, 4)} "
        f"and {fixed(kd_num, 4)}).",
    )
