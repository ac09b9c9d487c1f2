"""Audit entries for the paper's displayed equations of the discrete model.

Eq. (2) (the friction law), eq. (3) (the force balances), eq. (4) (the closed form) with the
definitions that follow them, and the friction profiles eqs. (10), (12) and (mu0).  The
continuum and Janssen equations are in :mod:`~mumodel.symbolic.audit.janssen`.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from mumodel.numeric.comparison import sig
from mumodel.numeric.packing import mu_profile
from mumodel.symbolic.audit.context import AuditContext, homogeneous_numbers
from mumodel.symbolic.audit.entry import AuditEntry, MissingError
from mumodel.symbolic.audit.helpers import (
    contact_coefficients,
    eq_ref,
    equal_or_reason,
    paper_source_tex,
    printed_value,
    read_relation,
    scalarize,
    tex,
)
from mumodel.symbolic.latex.printer import paper_latex
from mumodel.symbolic.model import contact as c
from mumodel.symbolic.model.closed_form import closed_P
from mumodel.symbolic.model.equilibrium import force_balance
from mumodel.symbolic.model.finite_sums import written_out
from mumodel.symbolic.model.homogeneous import decay_per_grain
from mumodel.symbolic.model.recursion import transfer
from mumodel.symbolic.parsing.safeparse import INDEX_TABLE, Relation
from mumodel.symbolic.parsing.tables import indexed_table, local_table
from mumodel.symbolic.symbols import P, alpha, i, mu, n


def eq1(ctx: AuditContext) -> AuditEntry:
    eq = ctx.equation("eq1")
    ft, fn, u = sp.symbols("F_tau F_n mu", real=True)
    rel = read_relation(eq.relations[0], local_table({"F_tau": ft, "F_n": fn, "mu": u}))
    if rel.head != "F_tau":
        raise MissingError("eq. (2) does not define F_tau")
    a = alpha[i]
    force = P[i] * (c.lower_normal(a) + mu[i] * c.lower_tangent(a))
    normal = sp.simplify(force.dot(c.lower_normal(a)))
    tangential = sp.simplify(force.dot(c.lower_tangent(a)))
    (pr, dv), angles, dom = scalarize(rel.rhs.subs({fn: normal, u: mu[i]}), tangential)
    ok, how = equal_or_reason(pr, dv, angles=angles, domain=dom)
    return AuditEntry(
        "eq:eq1",
        "eq. (2)",
        paper_source_tex(eq.relations[0]),
        f"$F_\\tau={paper_latex(tangential)}$, $F_n={paper_latex(normal)}$ (components of the "
        "contact force along the tangent and normal of the contact)",
        "agrees" if ok else "differs",
        (
            f"The contact force $P(\\mathbf n+\\mu\\mathbf t)$ of the derivation has tangential "
            f"component $\\mu$ times its normal component ({how}). The Coulomb bound "
            "$\\mu\\le\\mu_f$ is not imposed by eq. (4); the numeric Packing accepts it as mu_max."
        )
        if ok
        else f"With the contact force of the derivation, eq. (2) fails: {how}.",
    )


def eq2(ctx: AuditContext) -> list[AuditEntry]:
    eq = ctx.equation("eq2")
    out: list[AuditEntry] = []
    horiz, vert = contact_coefficients()
    defs: dict[str, sp.Expr] = {}
    for text in eq.following:
        rel = read_relation(text, indexed_table())
        if rel.head in ("vartheta", "theta") and rel.indices == (i, i + 1):
            defs[rel.head] = rel.rhs
            derived = horiz if rel.head == "vartheta" else vert
            (pr, dv), angles, dom = scalarize(rel.rhs, derived)
            ok, how = equal_or_reason(pr, dv, angles=angles, domain=dom)
            what = "horizontal" if rel.head == "vartheta" else "vertical"
            out.append(
                AuditEntry(
                    f"eq:eq2.{rel.head}",
                    "definition after eq. (3)",
                    paper_source_tex(text),
                    f"${paper_latex(sp.Symbol(rel.head))}_{{i,i+1}}={paper_latex(derived)}$",
                    "agrees" if ok else "differs",
                    f"The {what} component, per unit normal force, of the force that grain "
                    f"$i+1$ exerts on grain $i$ (normal plus friction $\\mu$ up the contact "
                    f"plane): {how}.",
                )
            )
    if set(defs) != {"vartheta", "theta"}:
        raise MissingError("the definitions of vartheta and theta after eq. (3) were not found")
    table = indexed_table(
        vartheta_fn=lambda a: defs["vartheta"].subs(i, a),
        theta_fn=lambda a: defs["theta"].subs(i, a),
    )
    derived_rows = force_balance(i)
    names = ("horizontal", "vertical")
    for j, text in enumerate(eq.relations[:2]):
        rel = read_relation(text, table)
        row = (rel.lhs if rel.lhs is not None else sp.Integer(0)) - rel.rhs
        if rel.head is not None:
            row = sp.Symbol(rel.head) - rel.rhs
        (pr, dv), angles, dom = scalarize(row, derived_rows[j])
        ok, how = equal_or_reason(pr, dv, angles=angles, domain=dom)
        if not ok:
            ok2, how2 = equal_or_reason(pr, -dv, angles=angles, domain=dom)
            if ok2:
                ok, how = True, how2 + " (with both sides multiplied by -1)"
        out.append(
            AuditEntry(
                f"eq:eq2.{j + 1}",
                f"eq. (3), {names[j]} balance",
                paper_source_tex(text),
                f"${paper_latex(sp.collect(derived_rows[j], [P[i], P[i - 1]]))}=0$",
                "agrees" if ok else "differs",
                (
                    f"Sum of the {names[j]} components of the seven forces on grain $i$ "
                    f"(weight, wall normal and friction, two contacts), with the printed "
                    f"$\\vartheta$, $\\theta$ substituted: {how}."
                )
                if ok
                else f"The printed {names[j]} balance differs from the sum of the forces: {how}.",
            )
        )
    return out


def eq3(ctx: AuditContext) -> list[AuditEntry]:
    eq = ctx.equation("eq3")
    out: list[AuditEntry] = []
    t_rel: Relation | None = None
    for text in eq.following:
        rel = read_relation(text, indexed_table())
        if rel.head == "T":
            t_rel = rel
            body = rel.rhs
            ok = isinstance(body, sp.Product)
            detail = "the printed right side is not a product over n"
            status = "differs"
            if ok:
                var, lo, hi = body.limits[0]
                factor = body.function.xreplace({var: n})
                diff = sp.cancel(sp.together(factor - transfer(n)))
                limits_ok = (lo, hi) == (INDEX_TABLE.scalars["i_1"], INDEX_TABLE.scalars["i_2"])
                if diff == 0 and limits_ok:
                    status = "agrees"
                    detail = (
                        "Eliminating $N_i$ from eq. (3) and writing $Q_i=\\vartheta_{i,i+1}"
                        "P_{i,i+1}$, $\\theta=\\eta\\vartheta$ gives $Q_i=m_i g/(\\eta_{i,i+1}+"
                        "\\sigma_i)+t_i Q_{i-1}$ with the factor $t_n$ shown; the printed factor "
                        "equals it identically (exact cancellation) and runs from $n=i_1$ to $i_2$."
                    )
                else:
                    detail = (
                        f"The printed factor differs from the recursion's $t_n$: difference "
                        f"{tex(diff)}, limits {lo}..{hi}."
                    )
            out.append(
                AuditEntry(
                    "eq:eq3.T",
                    "definition of T after eq. (4)",
                    paper_source_tex(text),
                    "$T_{i_1,i_2}=\\prod_{n=i_1}^{i_2} t_n$, "
                    f"$t_n={paper_latex(transfer(n))}$",
                    status,
                    detail,
                )
            )
        elif rel.head == "eta":
            horiz, vert = contact_coefficients()
            (pr, dv), angles, dom = scalarize(rel.rhs, vert / horiz)
            ok, how = equal_or_reason(pr, dv, angles=angles, domain=dom)
            out.append(
                AuditEntry(
                    "eq:eq3.eta",
                    "definition of $\\eta$ after eq. (4)",
                    paper_source_tex(text),
                    f"$\\eta_{{i,i+1}}=\\theta_{{i,i+1}}/\\vartheta_{{i,i+1}}="
                    f"{paper_latex(sp.Mul(vert, sp.Pow(horiz, -1), evaluate=False))}$",
                    "agrees" if ok else "differs",
                    f"The ratio of the vertical to the horizontal force coefficient of a contact "
                    f"(for $\\mu<\\tan\\alpha$): {how}.",
                )
            )
    if t_rel is None:
        raise MissingError("the definition of T after eq. (4) was not found")
    i1, i2 = INDEX_TABLE.scalars["i_1"], INDEX_TABLE.scalars["i_2"]
    t_body = t_rel.rhs
    table = indexed_table(T_fn=lambda a, b: t_body.xreplace({i1: a, i2: b}))
    rel = read_relation(eq.relations[0], table)
    derived = closed_P(i)
    bad: list[int] = []
    if rel.head != "P" or rel.indices != (i, i + 1):
        bad = [-1]
    else:
        for grains in range(1, 6):
            j = sp.Integer(grains - 1)
            lhs = written_out(rel.rhs.subs(i, j))
            rhs = written_out(derived.subs(i, j))
            if sp.cancel(sp.together(lhs - rhs)) != 0:
                bad.append(grains)
    chk = ctx.closed_form_step.check
    out.insert(
        0,
        AuditEntry(
            "eq:eq3",
            "eq. (4)",
            paper_source_tex(eq.relations[0]),
            f"${paper_latex(P[i])}={paper_latex(derived)}$ (unrolled recursion; proof: "
            f"{chk.method})",
            "agrees" if not bad else "differs",
            (
                "With the printed $T$, the printed eq. (4) equals the derived closed form "
                "exactly (rational-function identity with independent symbols for every "
                "contact) for 1 to 5 grains; the derived form is proven for all $i$ by "
                "induction. Conventions it fixes: grain 0 on top, $P_0$ is the normal force "
                "of the top contact $(-1,0)$ with its own $\\vartheta_{-1,0}$."
            )
            if not bad
            else (
                "The printed eq. (4) is not the derived closed form"
                + (" (its left side is not P_{i,i+1})" if bad == [-1] else "")
                + (f"; it differs for {bad} grains" if bad and bad != [-1] else "")
                + "."
            ),
        ),
    )
    return out


def eq_mui(ctx: AuditContext) -> list[AuditEntry]:

    f = ctx.fig4
    mu0s, bs, cs = sp.symbols("mu_0 b c", real=True)
    table = indexed_table()
    table = type(table)(
        {**table.scalars, "mu_0": mu0s, "b": bs, "c": cs}, table.contact, table.grain, table.pair
    )
    out: list[AuditEntry] = []
    exprs: dict[str, sp.Expr] = {}
    for label in ("mui", "mui1"):
        eq = ctx.equation(label)
        rel = read_relation(eq.relations[0], table)
        if rel.head != "mu" or rel.indices != (i, i + 1):
            raise MissingError(eq_ref(label) + " does not define mu_{i,i+1}")
        exprs[label] = rel.rhs
        printed_vals = np.array(
            [
                printed_value(rel.rhs.subs({mu0s: f.mu0, bs: f.b, cs: f.c, i: j}), eq_ref("mui"))
                for j in range(f.grains)
            ]
        )
        model = mu_profile(f.mu0, f.b, f.c, f.grains)
        dev = float(np.abs(printed_vals - model).max())
        ok = dev < 1e-12
        extra = ""
        if label == "mui1":
            same = sp.simplify(exprs["mui"] - exprs["mui1"]) == 0
            extra = (
                " It is the same expression as eq. (10)."
                if same
                else (" It is NOT the same expression as eq. (10).")
            )
            ok = ok and same
        out.append(
            AuditEntry(
                f"eq:{label}",
                eq_ref(label),
                paper_source_tex(eq.relations[0]),
                "$\\mu_{i,i+1}=\\mu_0+b e^{-c i}$ (numeric mu_profile)",
                "agrees" if ok else "differs",
                f"The printed profile and the package's mu_profile agree to {sig(dev, 2)} at the "
                f"{f.grains} contacts of Fig. 4 ($\\mu_0={sig(f.mu0)}$, $b={sig(f.b)}$, "
                f"$c={sig(f.c)}$ from the caption, contact $i=0$ on top).{extra}",
            )
        )
    return out


def eq_mu0(ctx: AuditContext) -> AuditEntry:
    eq = ctx.equation("mu0")
    f = ctx.fig4
    vals = homogeneous_numbers(ctx)
    rate = float(sp.log(1 / decay_per_grain()).subs(vals))
    return AuditEntry(
        "eq:mu0",
        "eq. (11)",
        paper_source_tex(eq.relations[0]),
        "an ansatz (not a consequence of the model)",
        "ambiguous",
        "The expansion is an assumption, not derived. Its first-order term is said to change "
        "'in the same way as the pressure without overweight': the model's pressure approaches "
        f"saturation as $t^{{\\,i}}=e^{{-{sig(rate)} i}}$ at the parameters of Fig. 4 (e-fold "
        f"{sig(1 / rate, 3)} grains), while the fitted profile of Fig. 4 decays as "
        f"$e^{{-{sig(f.c)} i}}$ (e-fold {sig(1 / f.c, 3)} grains): the same functional form, with "
        "a second length scale, as Sec. 3.2 says; with $b<0$, $\\mu$ increases with depth as "
        "the pressure does.",
    )
