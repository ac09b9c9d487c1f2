"""Generate the numeric kernels (``numeric/_kernels.py``) from the derived expressions.

The numeric side never calls SymPy: it imports the generated module.  Every kernel has an
explicit, documented argument order (a tuple written here, never taken from a set), and
``tests/model/test_kernels.py`` checks that the checked-in module is what this generator writes.
The module also holds ``grain_rows``, the coefficients of the three balances of a grain of the
full static problem (:mod:`mumodel.symbolic.model.statics`) that the envelope's linear
programmes are built from.

Regenerate with ``python -m mumodel.symbolic.codegen numeric/_kernels.py``.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from mumodel.symbolic.derivation.checks import verify_equal
from mumodel.symbolic.model import contact as c
from mumodel.symbolic.model import continuum as cont
from mumodel.symbolic.model import homogeneous as hom
from mumodel.symbolic.model import statics as st
from mumodel.symbolic.model.disk import CONTACT_UNKNOWNS, contact_coefficients
from mumodel.symbolic.model.recursion import (
    Q,
    recursion_eta_form,
    recursion_p_form_named,
    transfer,
    wall_force,
)
from mumodel.symbolic.model.recursion import eta as eta_ib
from mumodel.symbolic.model.sensitivity import (
    b_sym,
    c_sym,
    profile_partials,
    recursion_partials,
    theta_partial,
)
from mumodel.symbolic.symbols import N, P, alpha, alpha_s, d, g, i, m, m_s, mu, mu_s, sigma
from mumodel.symbolic.symbols import mu_w as mu_w_pos

__all__ = ["GRAIN_UNKNOWNS", "Kernel", "grain_row_specs", "kernel_specs", "render_module"]


@dataclass(frozen=True)
class Kernel:
    """A named expression and the order of its arguments."""

    name: str
    args: tuple[sp.Symbol, ...]
    expr: sp.Expr
    doc: str


def _s(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


def kernel_specs() -> list[Kernel]:
    """The kernels, in the order they are written."""
    mu_, alpha_, sigma_, m_, g_ = _s("mu"), _s("alpha"), _s("sigma"), _s("m"), _s("g")
    mu_p, alpha_p, p_prev = _s("mu_prev"), _s("alpha_prev"), _s("P_prev")
    eta_, eta_p, mu_w, d_ = _s("eta"), _s("eta_prev"), _s("mu_w"), _s("d")
    p_, n_ = _s("P"), _s("N")
    contact = {mu[i]: mu_, alpha[i]: alpha_, mu[i - 1]: mu_p, alpha[i - 1]: alpha_p}
    grain = {sigma[i]: sigma_, m[i]: m_, g: g_, P[i - 1]: p_prev, P[i]: p_, N[i]: n_}
    rec = sp.expand(recursion_p_form_named(i).xreplace(contact).xreplace(grain))
    rec = sp.collect(rec, p_prev, evaluate=False)
    gain = sp.simplify(rec[p_prev])
    source = sp.simplify(rec[sp.Integer(1)])
    homog = {
        mu_s: mu_,
        alpha_s: alpha_,
        mu_w_pos: mu_w,
        m_s: m_,
        g: g_,
        d: d_,
    }
    defs = {
        hom.eta_sym: hom.eta_h,
        hom.vartheta_sym: hom.vartheta_h,
        cont.zeta_sym: cont.zeta_paper,
    }

    # ln((eta+mu_w)/(eta-mu_w)) = 2 atanh(mu_w/eta) for 0 < mu_w < eta: the same number,
    # but accurate to rounding as mu_w -> 0, where the quotient form loses all digits
    log_form = cont.log_ratio()
    atanh_form = 2 * sp.atanh(mu_w_pos / hom.eta_sym)
    verify_equal(
        log_form,
        atanh_form,
        domain={
            mu_w_pos: (Fraction(1, 50), Fraction(1, 2)),
            hom.eta_sym: (Fraction(1), Fraction(5)),
        },
    )

    def homo(e: sp.Expr) -> sp.Expr:
        return e.xreplace({log_form: atanh_form}).xreplace(defs).xreplace(homog)

    vt_form = _vartheta_theta_form(gain, source, sigma_, (mu_p, alpha_p), (mu_, alpha_))

    moment = (
        (mu[i] * P[i] - mu[i - 1] * P[i - 1] - sigma[i] * N[i]).xreplace(contact).xreplace(grain)
    )
    base = [
        Kernel("vartheta", (mu_, alpha_), c.vartheta_of(mu_, alpha_), "sin(alpha) - mu cos(alpha)"),
        Kernel("theta", (mu_, alpha_), c.theta_of(mu_, alpha_), "cos(alpha) + mu sin(alpha)"),
        Kernel(
            "eta", (mu_, alpha_), c.eta_of(mu_, alpha_), "(1 + mu tan(alpha))/(tan(alpha) - mu)"
        ),
        Kernel(
            "transfer",
            (eta_p, eta_, sigma_),
            transfer(i).xreplace({eta_ib[i - 1]: eta_p, eta_ib[i]: eta_, sigma[i]: sigma_}),
            "factor t_i of the paper's product T",
        ),
        Kernel(
            "closed_source",
            (m_, eta_, sigma_),
            (recursion_eta_form(i).subs(Q[i - 1], 0) / g).xreplace(
                {m[i]: m_, eta_ib[i]: eta_, sigma[i]: sigma_}
            ),
            "summand m_k/(eta_k + sigma_k) of eq. (4) (without g)",
        ),
        Kernel(
            "recursion_gain",
            (sigma_, mu_p, alpha_p, mu_, alpha_),
            gain,
            "coefficient of P_{i-1,i} in the recursion for P_{i,i+1}",
        ),
        Kernel(
            "recursion_source",
            (m_, g_, sigma_, mu_, alpha_),
            source,
            "P_{i,i+1} of the recursion when P_{i-1,i} = 0",
        ),
        Kernel(
            "recursion_gain_vt",
            (sigma_, _s("vartheta_prev"), _s("theta_prev"), _s("vartheta"), _s("theta")),
            vt_form[0],
            "recursion_gain with vartheta and theta of both contacts computed once per contact",
        ),
        Kernel(
            "recursion_source_vt",
            (m_, g_, sigma_, _s("vartheta"), _s("theta")),
            vt_form[1],
            "recursion_source with vartheta and theta of the contact computed once per contact",
        ),
        Kernel(
            "wall_force",
            (p_prev, mu_p, alpha_p, p_, mu_, alpha_),
            wall_force(i).xreplace(contact).xreplace(grain),
            "N_i from the horizontal balance of grain i",
        ),
        Kernel(
            "moment_residual",
            (p_prev, mu_p, p_, mu_, sigma_, n_),
            moment,
            "torque on grain i divided by the radius (zero if the moment balance holds)",
        ),
        Kernel(
            "saturation",
            (m_, g_, mu_, mu_w, alpha_),
            homo(hom.P_saturation()),
            "saturated contact force of the homogeneous packing",
        ),
        Kernel(
            "decay", (mu_, mu_w, alpha_), homo(hom.decay_per_grain()), "decay factor t per grain"
        ),
        Kernel("zeta", (alpha_,), homo(cont.zeta_paper), "(1 + sin(alpha))/cos(alpha)"),
        Kernel("lambda_paper", (mu_, mu_w, alpha_, d_), homo(cont.lambda_paper()), "eq. (6)"),
        Kernel(
            "lambda_depth",
            (mu_, mu_w, alpha_, d_),
            homo(cont.lambda_depth()),
            "decay length in real depth",
        ),
        Kernel(
            "kJ_paper", (mu_, mu_w, alpha_), homo(cont.kJ_paper()), "Janssen coefficient, eq. (9)"
        ),
        Kernel(
            "kJ_depth",
            (mu_, mu_w, alpha_),
            homo(cont.kJ_depth()),
            "Janssen coefficient from the decay length in real depth",
        ),
    ]
    return [*base, *sensitivity_kernels()]


def sensitivity_kernels() -> list[Kernel]:
    """Partial derivatives of the recursion and of eq. (10) for the fit's Jacobian.

    ``dR/dP_{i-1,i}`` is the gain of the recursion: it is verified equal to the kernel
    ``recursion_gain`` instead of being generated twice.
    """
    mu_, alpha_, sigma_, m_, g_ = _s("mu"), _s("alpha"), _s("sigma"), _s("m"), _s("g")
    mu_p, alpha_p, p_prev = _s("mu_prev"), _s("alpha_prev"), _s("P_prev")
    b_, c_, i_ = _s("b"), _s("c"), _s("i")
    contact = {mu[i]: mu_, alpha[i]: alpha_, mu[i - 1]: mu_p, alpha[i - 1]: alpha_p}
    grain = {sigma[i]: sigma_, m[i]: m_, g: g_, P[i - 1]: p_prev}
    part = {k: v.xreplace(contact).xreplace(grain) for k, v in recursion_partials(i).items()}
    gain = sp.collect(
        sp.expand(recursion_p_form_named(i).xreplace(contact).xreplace(grain)),
        p_prev,
        evaluate=False,
    )[p_prev]
    verify_equal(part["P_prev"], gain, angles=(alpha_, alpha_p))
    prof = {k: v.xreplace({b_sym: b_, c_sym: c_, i: i_}) for k, v in profile_partials(i).items()}
    if prof["mu0"] != 1:
        raise AssertionError("d mu_{i,i+1}/d mu0 of eq. (10) is expected to be 1")
    full = (p_prev, m_, g_, sigma_, mu_p, alpha_p, mu_, alpha_)
    return [
        Kernel(
            "recursion_dmu",
            full,
            part["mu"],
            "dP_{i,i+1}/dmu_{i,i+1} of the recursion at fixed P_{i-1,i}",
        ),
        Kernel(
            "recursion_dmu_prev",
            (p_prev, sigma_, mu_p, alpha_p, mu_, alpha_),
            part["mu_prev"],
            "dP_{i,i+1}/dmu_{i-1,i} of the recursion at fixed P_{i-1,i}",
        ),
        Kernel(
            "recursion_dsigma",
            full,
            part["sigma"],
            "dP_{i,i+1}/dsigma_i of the recursion at fixed P_{i-1,i}",
        ),
        Kernel(
            "theta_dmu",
            (alpha_,),
            theta_partial(i).xreplace(contact),
            "dtheta_{i,i+1}/dmu_{i,i+1}",
        ),
        Kernel("profile_db", (c_, i_), prof["b"], "dmu_{i,i+1}/db of eq. (10); dmu/dmu0 = 1"),
        Kernel("profile_dc", (b_, c_, i_), prof["c"], "dmu_{i,i+1}/dc of eq. (10)"),
    ]


def _vartheta_theta_form(
    gain: sp.Expr,
    source: sp.Expr,
    sigma_: sp.Symbol,
    upper: tuple[sp.Symbol, sp.Symbol],
    lower: tuple[sp.Symbol, sp.Symbol],
) -> tuple[sp.Expr, sp.Expr]:
    """The recursion's gain and source in terms of ``vartheta`` and ``theta`` of the contacts.

    Numerator and denominator of the gain are affine in ``sigma``; their coefficients are
    read off (value at ``sigma = 0`` and derivative) and identified, by identity checks, as
    ``theta`` and ``vartheta`` of the upper contact (numerator) and of the lower contact
    (denominator), which gives ``gain = (theta_prev - sigma vartheta_prev) / (theta + sigma
    vartheta)`` and ``source = m g / (theta + sigma vartheta)``.  Both forms are checked
    against the recursion after substituting the definitions back.
    """
    vt_p, th_p, vt_, th_ = (_s(n) for n in ("vartheta_prev", "theta_prev", "vartheta", "theta"))
    num, den = sp.fraction(sp.together(gain))
    found: dict[sp.Symbol, sp.Expr] = {}
    for part, (mu_x, alpha_x), (vt_x, th_x), sign in (
        (num, upper, (vt_p, th_p), -1),
        (den, lower, (vt_, th_), 1),
    ):
        part = sp.expand(part)
        if sp.expand(sp.diff(part, sigma_, 2)) != 0:
            raise ValueError("the recursion gain is not affine in sigma")
        verify_equal(part.subs(sigma_, 0), c.theta_of(mu_x, alpha_x), angles=[alpha_x])
        verify_equal(sp.diff(part, sigma_), sign * c.vartheta_of(mu_x, alpha_x), angles=[alpha_x])
        found[th_x] = c.theta_of(mu_x, alpha_x)
        found[vt_x] = c.vartheta_of(mu_x, alpha_x)
    gain_vt = (th_p - sigma_ * vt_p) / (th_ + sigma_ * vt_)
    m_, g_ = _s("m"), _s("g")
    source_vt = g_ * m_ / (th_ + sigma_ * vt_)
    verify_equal(gain_vt.xreplace(found), gain, angles=[upper[1], lower[1]])
    verify_equal(source_vt.xreplace(found), source, angles=[lower[1]])
    return gain_vt, source_vt


GRAIN_UNKNOWNS = ("P_prev", "F_prev", "P", "F", "N", "W", "C_prev", "C", "Cw")
"""Unknowns of grain ``i``'s balances, in the order their coefficients are written: the upper
contact ``(i-1, i)``, the lower contact ``(i, i+1)``, the wall, the rolling couples."""


def grain_row_specs() -> dict[str, dict[str, sp.Expr]]:
    """Coefficients of the horizontal, vertical and moment balances of grain ``i``.

    Read off :func:`mumodel.symbolic.model.statics.balance_of_grain` (with rolling couples)
    by differentiation in every unknown of :data:`GRAIN_UNKNOWNS`, as functions of the angles
    ``alpha_prev`` (contact ``i-1``) and ``alpha`` (contact ``i``); zero coefficients are
    left out.  Checked here: every balance is linear in the unknowns, and what remains at
    zero unknowns is ``-m_i g`` in the vertical balance and 0 in the others, so that the
    right sides in mass units are ``0, m_i, 0``.
    """
    a_prev, a = _s("alpha_prev"), _s("alpha")
    unknowns = dict(
        zip(
            GRAIN_UNKNOWNS,
            (P[i - 1], st.F[i - 1], P[i], st.F[i], N[i], st.W[i], st.C[i - 1], st.C[i], st.Cw[i]),
            strict=True,
        )
    )
    angles = {alpha[i - 1]: a_prev, alpha[i]: a}
    weight = {"horizontal": 0, "vertical": -m[i] * g, "moment": 0}
    rows: dict[str, dict[str, sp.Expr]] = {}
    for name, expr in zip(weight, st.balance_of_grain(i, rolling=True), strict=True):
        coeffs = {k: sp.diff(expr, u) for k, u in unknowns.items()}
        rest = expr.xreplace({u: 0 for u in unknowns.values()})
        linear = sum((cf * unknowns[k] for k, cf in coeffs.items()), rest)
        if sp.expand(expr - linear) != 0 or sp.expand(rest - weight[name]) != 0:
            raise AssertionError(f"the {name} balance is not linear with right side {weight[name]}")
        row = {k: cf.xreplace(angles) for k, cf in coeffs.items() if cf != 0}
        extra = set().union(*(cf.free_symbols for cf in row.values())) - {a_prev, a}
        if extra:
            raise AssertionError(f"the {name} coefficients depend on {sorted(map(str, extra))}")
        rows[name] = row
    return rows


def _render_table(
    signature: str,
    doc: list[str],
    rows: dict[str, dict[str, sp.Expr]],
    printer: PythonCodePrinter,
) -> list[str]:
    """A function ``signature`` returning the coefficient table ``rows`` (balance -> unknown ->
    expression), numbers as Python floats, with the docstring lines ``doc``."""
    out = ["", "", f"def {signature}:", f'    """{doc[0]}', *doc[1:], '    """', "    return {"]
    for name, row in rows.items():
        cells = ", ".join(
            f"{k!r}: {float(cf)!r}" if cf.is_Number else f"{k!r}: {printer.doprint(cf)}"
            for k, cf in row.items()
        )
        out.append(f"        {name!r}: {{{cells}}},")
    out.append("    }")
    return out


def _render_grain_rows() -> list[str]:
    doc = [
        "Coefficients of grain i's horizontal, vertical and moment balances.",
        "",
        "    Angles in radians: alpha_prev of contact (i-1, i), alpha of contact (i, i+1).",
        "    Keys, in this order where nonzero: " + ", ".join(GRAIN_UNKNOWNS) + ".",
        "    Right sides in mass units: 0, m_i, 0.  Python floats (math), one grain at a time.",
    ]
    printer = PythonCodePrinter({"fully_qualified_modules": True})
    return _render_table("grain_rows(alpha_prev, alpha)", doc, grain_row_specs(), printer)[1:]


def _render_contact_coefficients() -> list[str]:
    doc = [
        "Coefficients of one contact's unknowns in a disk's x, y and moment balances.",
        "",
        "    n = (n_x, n_y): unit normal from the disk to the other body; rho: the couple's lever",
        "    over the disk's radius; s: +1 for grain i of the contact, -1 for grain j (which",
        "    passes -n).  Keys, in this order where nonzero: " + ", ".join(CONTACT_UNKNOWNS) + ".",
        "    Arrays broadcast (one entry per contact); right sides 0, m, 0 in mass units.",
    ]
    printer = NumPyPrinter({"fully_qualified_modules": True})
    return _render_table("contact_coefficients(n_x, n_y, rho, s)", doc,
                         contact_coefficients(), printer)  # fmt: skip


def render_module() -> str:
    """Source text of ``numeric/_kernels.py``."""
    printer = NumPyPrinter({"fully_qualified_modules": True})
    out = [
        '"""Numeric kernels generated from the SymPy derivation. DO NOT EDIT.',
        "",
        "Generated by ``python -m mumodel.symbolic.codegen numeric/_kernels.py``; a test checks",
        "that this file is current.  Each kernel broadcasts over NumPy arrays; its argument",
        "order is the documented tuple ``ARGS[name]``.  ``grain_rows`` (at the end) holds the",
        "coefficients of a grain's balances in the full static problem, ``contact_coefficients``",
        "those of one contact in the balances of a disk of any packing.",
        '"""',
        "",
        "# ruff: noqa",
        "# mypy: ignore-errors",
        "from __future__ import annotations",
        "",
        "import math",
        "",
        "import numpy",
        "",
    ]
    specs = kernel_specs()
    out.append("ARGS = {")
    for k in specs:
        out.append(f"    {k.name!r}: {tuple(a.name for a in k.args)!r},")
    out.append("}")
    out.append("")
    for k in specs:
        extra = k.expr.free_symbols - set(k.args)
        if extra:
            raise AssertionError(f"kernel {k.name} uses {sorted(map(str, extra))} outside its args")
        argnames = ", ".join(a.name for a in k.args)
        body = printer.doprint(k.expr)
        out += [
            "",
            f"def {k.name}({argnames}):",
            f'    """{k.doc}.',
            "",
            f"    Arguments, in order: ({argnames}).",
            f"    Expression: {sp.sstr(k.expr)}",
            '    """',
            f"    return {body}",
            "",
        ]
    out += _render_grain_rows()
    out += _render_contact_coefficients()
    return "\n".join(out).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    """Write the kernel module to the path given (default ``numeric/_kernels.py``)."""
    args = sys.argv[1:] if argv is None else argv
    target = Path(args[0] if args else "numeric/_kernels.py")
    target.write_text(render_module(), encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
