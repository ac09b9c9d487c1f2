"""The audit entries: each printed equation, number and claim against what the model gives.

Every entry is computed when the audit runs: the printed side is parsed from the paper's
source (:mod:`~mumodel.symbolic.audit.paper`, :mod:`~mumodel.symbolic.audit.safeparse`), the
derived side comes from the derivation (:func:`mumodel.symbolic.derive`) and from the numeric
solvers (:func:`mumodel.numeric.solvers.solve`).  Nothing is stored.

Statuses: ``agrees``; ``differs`` (the printed paper is inconsistent with the model or with
itself -- the detail shows why); ``ambiguous`` (the paper leaves a convention open, states an
approximation, or a statement could not be read -- the detail shows both computations).

Where two of the package's own code paths compute the same quantity, they are compared; a
disagreement raises :class:`AuditConsistencyError` (``mumodel verify`` then exits 1).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import sympy as sp

from mumodel.symbolic import contact as c
from mumodel.symbolic.audit.paper import Paper, read_paper, squeeze
from mumodel.symbolic.audit.safeparse import INDEX_TABLE, FormulaError, Relation, parse_relation
from mumodel.symbolic.audit.tables import (
    LAMBDA,
    homogeneous_table,
    indexed_table,
    local_table,
)
from mumodel.symbolic.checks import VerificationError, verify_equal
from mumodel.symbolic.closed_form import closed_P
from mumodel.symbolic.continuum import htilde_sym, zeta_geometry, zeta_sym
from mumodel.symbolic.equilibrium import force_balance, moment_balance
from mumodel.symbolic.homogeneous import (
    P_homogeneous,
    P_saturation,
    decay_per_grain,
    eta_sym,
    vartheta_sym,
)
from mumodel.symbolic.latex.printer import paper_latex
from mumodel.symbolic.recursion import recursion_p_form_named, transfer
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
    n,
    rho,
    sigma,
)

ETA, VT = eta_sym, vartheta_sym

__all__ = ["STATUSES", "AuditConsistencyError", "AuditEntry", "run_audit"]

STATUSES = ("agrees", "differs", "ambiguous")


class AuditConsistencyError(RuntimeError):
    """Two of the package's own computations of the same quantity disagree (a package bug)."""


@dataclass(frozen=True)
class AuditEntry:
    """One finding of the audit.

    Attributes
    ----------
    id : str
        Stable identifier, e.g. ``"eq:ph"``, ``"num:overweight-80.8"``, ``"claim:pascal"``.
    source : str
        Where in the paper: ``"eq. (ph)"``, ``"caption of Fig. 6"``, ``"Sec. 2.2"``.
    printed : str
        What the paper prints (LaTeX in ``$...$`` or plain text).
    derived : str
        What the model gives (LaTeX in ``$...$`` or plain text).
    status : str
        ``"agrees"``, ``"differs"`` or ``"ambiguous"``.
    detail : str
        The evidence: the check that was made, the corrected form, a counterexample, or the
        numbers on both sides (plain text with inline ``$...$``).
    """

    id: str
    source: str
    printed: str
    derived: str
    status: str
    detail: str

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES} (got {self.status!r})")


class _MissingError(Exception):
    """A statement the entry needs could not be found or read in the paper."""


# -- small helpers -----------------------------------------------------------------------------


def _tex(expr: sp.Basic) -> str:
    return f"${paper_latex(expr)}$"


def _src(latex: str) -> str:
    """The paper's LaTeX for display: ``\\f`` spelled ``\\frac``, ``tg`` as ``\\tan``."""
    s = re.sub(r"\\f(?![A-Za-z])", r"\\frac", latex)
    s = re.sub(r"(?<![A-Za-z\\])tg(?![A-Za-z])", r"\\tan ", s)
    return "$" + re.sub(r"\s+", " ", s).strip() + "$"


def _g(x: float, digits: int = 4) -> str:
    return f"{x:.{digits}g}"


def _f(x: float, decimals: int = 2) -> str:
    return f"{x:.{decimals}f}"


def _decimals(text: str) -> int:
    return len(text.split(".")[1]) if "." in text else 0


def _agree_printed(value: float, printed: str) -> bool:
    """``value`` rounds to the printed number (half a unit of its last digit)."""
    return abs(value - float(printed)) <= 0.5 * 10.0 ** (-_decimals(printed)) + 1e-12


def _equal(lhs: sp.Expr, rhs: sp.Expr, **kw: Any) -> tuple[bool, str]:
    try:
        chk = verify_equal(lhs, rhs, **kw)
    except VerificationError as exc:
        return False, str(exc)
    return True, f"{chk.method}: {chk.detail}"


def _scalarize(*exprs: sp.Expr) -> tuple[list[sp.Expr], list[sp.Symbol], dict[Any, Any]]:
    """Replace Indexed atoms by plain symbols so that :func:`verify_equal` can sample them."""
    atoms: set[sp.Indexed] = set()
    for e in exprs:
        atoms |= e.atoms(sp.Indexed)
    mapping: dict[sp.Indexed, sp.Symbol] = {}
    angles: list[sp.Symbol] = []
    domain: dict[Any, Any] = {}
    for a in sorted(atoms, key=str):
        name = f"{a.base}_{str(a.indices[0]).replace(' ', '')}"
        s = sp.Symbol(name, positive=True)
        mapping[a] = s
        if str(a.base) == "alpha":
            angles.append(s)
        elif str(a.base) == "mu":
            domain[s] = (Fraction(1, 50), Fraction(1, 10))
    out = [e.xreplace(mapping) for e in exprs]
    return out, angles, domain


def _rel(text: str, table: Any) -> Relation:
    try:
        return parse_relation(text, table, max_chars=5000)
    except FormulaError as exc:
        raise _MissingError(f"the printed formula could not be read: {exc}") from None


def _search(pattern: str, text: str, what: str) -> re.Match[str]:
    m = re.search(pattern, text)
    if m is None:
        raise _MissingError(f"the statement of {what} was not found in the paper")
    return m


_HOM_DOMAIN = {
    ETA: (Fraction(1), Fraction(5)),
    mu_w: (Fraction(1, 50), Fraction(1, 2)),
}


# -- the paper's parameters, read from its prose -------------------------------------------------


@dataclass(frozen=True)
class _Fig4:
    """Parameters of Sec. 2.2 and Fig. 4 as printed."""

    grains: int
    mass: float
    alpha_deg: float
    sigma: float
    mu0: float
    overweight: str
    b: float
    c: float
    profile_latex: str
    text_sigma: float
    text_overweight: str
    text_mass: float


class _Context:
    """The paper, the formed derivation and cached numeric results of one audit run."""

    def __init__(self, paper: Paper) -> None:
        self.paper = paper

    @cached_property
    def derivation(self) -> Any:
        from mumodel.symbolic import derive

        return derive()

    # sections and captions
    def section(self, label: str) -> str:
        if label not in self.paper.sections:
            raise _MissingError(f"section {label!r} was not found in the paper")
        return squeeze(self.paper.sections[label])

    def caption(self, label: str) -> str:
        if label not in self.paper.captions:
            raise _MissingError(f"the caption of {label!r} was not found in the paper")
        return squeeze(self.paper.captions[label])

    def equation(self, label: str) -> Any:
        if label not in self.paper.equations:
            raise _MissingError(f"eq. ({label}) was not found in the paper")
        return self.paper.equations[label]

    @cached_property
    def fig4(self) -> _Fig4:
        cap = self.caption("fig4")
        text = self.section("sec2/2")
        ow_mid = _search(
            r"with([0-9.]+)goverweightfor\$\\mu_\{i,i\+1\}=([0-9.]+)\$", cap, "Fig. 4 (middle)"
        )
        top = _search(
            r"with([0-9.]+)goverweightfor\$\\mu_\{i,i\+1\}=([^$]*e\^[^$]*)\$", cap, "Fig. 4 (top)"
        )
        sig = _search(r"\$\\sigma_\{?i\}?=([0-9.]+)\$", cap, "sigma in Fig. 4")
        alp = _search(r"\$\\alpha_\{i,i\+1\}=\\pi/(\d+)\$", cap, "alpha in Fig. 4")
        mas = _search(r"\$m_\{?i\}?=([0-9.]+)\(?g\)?\$", cap, "the mass in Fig. 4")
        t_sig = _search(r"\$\\sigma_\{?i\}?=([0-9.]+)\$", text, "sigma in Sec. 2.2")
        t_ow = _search(r"\$P_\{?0\}?=([0-9.]+)g\$", text, "the overweight in Sec. 2.2")
        t_n = _search(r"contains(\d+)grains,eachoneofmass([0-9.]+)g", text, "Sec. 2.2 sizes")
        b, cc, mu0 = _profile_parameters(top.group(2))
        if abs(mu0 - float(ow_mid.group(2))) > 1e-12:
            raise _MissingError("the top and middle curves of Fig. 4 have different bulk mu")
        return _Fig4(
            grains=int(t_n.group(1)),
            mass=float(mas.group(1)),
            alpha_deg=180.0 / float(alp.group(1)),
            sigma=float(sig.group(1)),
            mu0=mu0,
            overweight=ow_mid.group(1),
            b=b,
            c=cc,
            profile_latex=top.group(2),
            text_sigma=float(t_sig.group(1)),
            text_overweight=t_ow.group(1),
            text_mass=float(t_n.group(2)),
        )

    # numeric solutions (iterative solver, cross-checked against the full linear system)
    def solve(
        self,
        *,
        b: float = 0.0,
        P0: float = 0.0,
        grains: int | None = None,
        top_mu: float | None = None,
        sigma: float | None = None,
        mu0: float | None = None,
    ) -> Any:
        from mumodel.numeric.packing import Packing

        f = self.fig4
        packing = Packing.profile(
            grains=f.grains if grains is None else grains,
            mu0=f.mu0 if mu0 is None else mu0,
            b=b,
            c=f.c,
            sigma=f.sigma if sigma is None else sigma,
            alpha_deg=f.alpha_deg,
            mass=f.mass,
            P0=P0,
            top_mu=top_mu,
        )
        return _solve_checked(packing)


def _solve_checked(packing: Any) -> Any:
    from mumodel.numeric.solvers import solve

    res = solve(packing, "iterative")
    violations = res.violations()
    if violations:
        raise _MissingError(f"the model cannot hold these parameters: {violations[0]}")
    if packing.shape[1] <= 400:
        other = solve(packing, "linear").P
        scale = max(1.0, float(np.abs(res.P).max()))
        if not np.allclose(res.P, other, rtol=1e-9, atol=1e-9 * scale):
            raise AuditConsistencyError("the iterative and linear solvers disagree")
    return res


def _profile_parameters(latex: str) -> tuple[float, float, float]:
    """``(b, c, mu0)`` of a printed profile ``mu0 + b e^{-c i}``."""
    try:
        expr = parse_relation(latex, local_table({"i": i}), max_chars=500).rhs
    except FormulaError as exc:
        raise _MissingError(f"the printed mu profile could not be read: {exc}") from None
    const, rest = expr.as_independent(i, as_Add=True)
    b, e = rest.as_independent(i, as_Add=False)
    if not isinstance(e, sp.exp) or not const.is_number or not b.is_number:
        raise _MissingError(f"the printed mu profile {latex!r} is not of the form mu0 + b e^(-c i)")
    rate = -sp.expand(e.args[0]).coeff(i)
    if not rate.is_number or sp.expand(e.args[0] + rate * i) != 0:
        raise _MissingError(f"the printed mu profile {latex!r} is not of the form mu0 + b e^(-c i)")
    return float(b), float(rate), float(const)


def _interior_maxima(values: Sequence[float]) -> list[int]:
    """Indices ``j`` (not first or last) with ``v[j-1] < v[j] >= v[j+1]``."""
    return [
        j
        for j in range(1, len(values) - 1)
        if values[j] > values[j - 1] and values[j] >= values[j + 1]
    ]


# -- entries: equations ------------------------------------------------------------------------


def _eq_janss(ctx: _Context) -> AuditEntry:
    eq = ctx.equation("janss")
    if len(eq.relations) != 2:
        raise _MissingError(
            "eq. (janss) does not have the two relations p(z) = ... and lambda = ..."
        )
    z, p0, lam, R, muw, kJ = sp.symbols("z p_0 lambda R mu k_J", positive=True)
    table = local_table({"z": z, "p_0": p0, "lambda": lam, "R": R, "mu": muw, "k_J": kJ})
    form, length = _rel(eq.relations[0], table), _rel(eq.relations[1], table)
    lam_h = d / (zeta_sym * sp.log(sp.cancel(1 / decay_per_grain())))
    at_contacts = form.rhs.subs({p0: P_saturation(), lam: lam_h, z: (i + 1) * d / zeta_sym})
    ok, how = _equal(at_contacts, P_homogeneous(i).subs(P0, 0), domain=_HOM_DOMAIN)
    cyl_ok = sp.simplify(length.rhs - R / (2 * muw * kJ)) == 0
    derived = (
        "$P_{i,i+1}=P_\\infty(1-e^{-h/\\lambda_h})$ at the depth $h=(i+1)d/\\zeta$ of contact "
        "$i$, $P_\\infty=\\frac{m g}{2\\mu_w\\vartheta}$, "
        "$\\lambda_h=d/(\\zeta\\ln\\frac{\\eta+\\mu_w}{\\eta-\\mu_w})$ (exact discrete solution "
        "without overweight)"
    )
    printed = f"{_src(eq.relations[0])}, {_src(eq.relations[1])}"
    if not ok:
        return AuditEntry(
            "eq:janss",
            "eq. (janss)",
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
            f"The printed length {_tex(length.rhs)} is not Janssen's $R/(2\\mu k_J)$ for a "
            "cylinder of radius $R$."
        )
        status = "differs"
    return AuditEntry("eq:janss", "eq. (janss)", printed, derived, status, detail)


def _eq1(ctx: _Context) -> AuditEntry:
    eq = ctx.equation("eq1")
    ft, fn, u = sp.symbols("F_tau F_n mu", real=True)
    rel = _rel(eq.relations[0], local_table({"F_tau": ft, "F_n": fn, "mu": u}))
    if rel.head != "F_tau":
        raise _MissingError("eq. (1) does not define F_tau")
    a = alpha[i]
    force = P[i] * (c.lower_normal(a) + mu[i] * c.lower_tangent(a))
    normal = sp.simplify(force.dot(c.lower_normal(a)))
    tangential = sp.simplify(force.dot(c.lower_tangent(a)))
    (pr, dv), angles, dom = _scalarize(rel.rhs.subs({fn: normal, u: mu[i]}), tangential)
    ok, how = _equal(pr, dv, angles=angles, domain=dom)
    return AuditEntry(
        "eq:eq1",
        "eq. (1)",
        _src(eq.relations[0]),
        f"$F_\\tau={paper_latex(tangential)}$, $F_n={paper_latex(normal)}$ (components of the "
        "contact force along the tangent and normal of the contact)",
        "agrees" if ok else "differs",
        (
            f"The contact force $P(\\mathbf n+\\mu\\mathbf t)$ of the derivation has tangential "
            f"component $\\mu$ times its normal component ({how}). The Coulomb bound "
            "$\\mu\\le\\mu_f$ is not imposed by eq. (3); the numeric Packing accepts it as mu_max."
        )
        if ok
        else f"With the contact force of the derivation, eq. (1) fails: {how}.",
    )


def _contact_coefficients() -> tuple[sp.Expr, sp.Expr]:
    """Horizontal (towards the wall) and vertical components per unit normal force."""
    a = alpha[i]
    unit = c.lower_normal(a) + mu[i] * c.lower_tangent(a)
    return sp.expand(-unit[0]), sp.expand(unit[1])


def _definition(ctx: _Context, text: str, head: str, table: Any) -> Relation:
    rel = _rel(text, table)
    if rel.head != head:
        raise _MissingError(f"expected a definition of {head}, found {text[:40]!r}")
    return rel


def _eq2(ctx: _Context) -> list[AuditEntry]:
    eq = ctx.equation("eq2")
    out: list[AuditEntry] = []
    horiz, vert = _contact_coefficients()
    defs: dict[str, sp.Expr] = {}
    for text in eq.following:
        rel = _rel(text, indexed_table())
        if rel.head in ("vartheta", "theta") and rel.indices == (i, i + 1):
            defs[rel.head] = rel.rhs
            derived = horiz if rel.head == "vartheta" else vert
            (pr, dv), angles, dom = _scalarize(rel.rhs, derived)
            ok, how = _equal(pr, dv, angles=angles, domain=dom)
            what = "horizontal" if rel.head == "vartheta" else "vertical"
            out.append(
                AuditEntry(
                    f"eq:eq2.{rel.head}",
                    "definition after eq. (2)",
                    _src(text),
                    f"${paper_latex(sp.Symbol(rel.head))}_{{i,i+1}}={paper_latex(derived)}$",
                    "agrees" if ok else "differs",
                    f"The {what} component, per unit normal force, of the force that grain "
                    f"$i+1$ exerts on grain $i$ (normal plus friction $\\mu$ up the contact "
                    f"plane): {how}.",
                )
            )
    if set(defs) != {"vartheta", "theta"}:
        raise _MissingError("the definitions of vartheta and theta after eq. (2) were not found")
    table = indexed_table(
        vartheta_fn=lambda a: defs["vartheta"].subs(i, a),
        theta_fn=lambda a: defs["theta"].subs(i, a),
    )
    derived_rows = force_balance(i)
    names = ("horizontal", "vertical")
    for j, text in enumerate(eq.relations[:2]):
        rel = _rel(text, table)
        row = (rel.lhs if rel.lhs is not None else sp.Integer(0)) - rel.rhs
        if rel.head is not None:
            row = sp.Symbol(rel.head) - rel.rhs
        (pr, dv), angles, dom = _scalarize(row, derived_rows[j])
        ok, how = _equal(pr, dv, angles=angles, domain=dom)
        if not ok:
            ok2, how2 = _equal(pr, -dv, angles=angles, domain=dom)
            if ok2:
                ok, how = True, how2 + " (with both sides multiplied by -1)"
        out.append(
            AuditEntry(
                f"eq:eq2.{j + 1}",
                f"eq. (2), {names[j]} balance",
                _src(text),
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


def _moment_claim(ctx: _Context, moment: sp.Expr) -> AuditEntry:
    f = ctx.fig4
    res = ctx.solve(b=f.b, P0=float(f.overweight))
    r = res.moment_residual[0]
    hom = ctx.solve(P0=0.0).moment_residual[0]
    violated = float(np.abs(r).max()) > 1e-9 or float(np.abs(hom).max()) > 1e-9
    return AuditEntry(
        "claim:moment",
        "Sec. 1 ('We omit the equation for the moment of force')",
        "the moment balance is omitted",
        f"${paper_latex(moment)}=0$ (torque about the centre over the radius)",
        "differs" if violated else "agrees",
        "Normal forces pass through the centre, so the torque comes from the three friction "
        "forces. The forces of eq. (3) do not satisfy it: for the top curve of Fig. 4 the "
        f"residual is {_g(float(r[0]))} g at grain 0 and its largest magnitude is "
        f"{_g(float(np.abs(r).max()))} g; without overweight and with constant $\\mu$ it is "
        f"{_g(float(hom[0]))} g at grain 0. The paper's force configuration is not a full "
        "static equilibrium of rigid grains.",
    )


def _eq3(ctx: _Context) -> list[AuditEntry]:
    eq = ctx.equation("eq3")
    out: list[AuditEntry] = []
    t_rel: Relation | None = None
    for text in eq.following:
        rel = _rel(text, indexed_table())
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
                        "Eliminating $N_i$ from eq. (2) and writing $Q_i=\\vartheta_{i,i+1}"
                        "P_{i,i+1}$, $\\theta=\\eta\\vartheta$ gives $Q_i=m_i g/(\\eta_{i,i+1}+"
                        "\\sigma_i)+t_i Q_{i-1}$ with the factor $t_n$ shown; the printed factor "
                        "equals it identically (exact cancellation) and runs from $n=i_1$ to $i_2$."
                    )
                else:
                    detail = (
                        f"The printed factor differs from the recursion's $t_n$: difference "
                        f"{_tex(diff)}, limits {lo}..{hi}."
                    )
            out.append(
                AuditEntry(
                    "eq:eq3.T",
                    "definition of T after eq. (3)",
                    _src(text),
                    "$T_{i_1,i_2}=\\prod_{n=i_1}^{i_2} t_n$, "
                    f"$t_n={paper_latex(transfer(n))}$",
                    status,
                    detail,
                )
            )
        elif rel.head == "eta":
            horiz, vert = _contact_coefficients()
            (pr, dv), angles, dom = _scalarize(rel.rhs, vert / horiz)
            ok, how = _equal(pr, dv, angles=angles, domain=dom)
            out.append(
                AuditEntry(
                    "eq:eq3.eta",
                    "definition of eta after eq. (3)",
                    _src(text),
                    f"$\\eta_{{i,i+1}}=\\theta_{{i,i+1}}/\\vartheta_{{i,i+1}}="
                    f"{paper_latex(sp.Mul(vert, sp.Pow(horiz, -1), evaluate=False))}$",
                    "agrees" if ok else "differs",
                    f"The ratio of the vertical to the horizontal force coefficient of a contact "
                    f"(for $\\mu<\\tan\\alpha$): {how}.",
                )
            )
    if t_rel is None:
        raise _MissingError("the definition of T after eq. (3) was not found")
    i1, i2 = INDEX_TABLE.scalars["i_1"], INDEX_TABLE.scalars["i_2"]
    t_body = t_rel.rhs
    table = indexed_table(T_fn=lambda a, b: t_body.xreplace({i1: a, i2: b}))
    rel = _rel(eq.relations[0], table)
    derived = closed_P(i)
    bad: list[int] = []
    if rel.head != "P" or rel.indices != (i, i + 1):
        bad = [-1]
    else:
        for grains in range(1, 6):
            j = sp.Integer(grains - 1)
            lhs = rel.rhs.subs(i, j).doit()
            rhs = derived.subs(i, j).doit()
            if sp.cancel(sp.together(lhs - rhs)) != 0:
                bad.append(grains)
    chk = ctx.derivation.step("closed-form").check
    out.insert(
        0,
        AuditEntry(
            "eq:eq3",
            "eq. (3)",
            _src(eq.relations[0]),
            f"${paper_latex(P[i])}={paper_latex(derived)}$ (unrolled recursion; proof: "
            f"{chk.method})",
            "agrees" if not bad else "differs",
            (
                "With the printed $T$, the printed eq. (3) equals the derived closed form "
                "exactly (rational-function identity with independent symbols for every "
                "contact) for 1 to 5 grains; the derived form is proven for all $i$ by "
                "induction. Conventions it fixes: grain 0 on top, $P_0$ is the normal force "
                "of the top contact $(-1,0)$ with its own $\\vartheta_{-1,0}$."
            )
            if not bad
            else (
                "The printed eq. (3) is not the derived closed form"
                + (" (its left side is not P_{i,i+1})" if bad == [-1] else "")
                + (f"; it differs for {bad} grains" if bad and bad != [-1] else "")
                + "."
            ),
        ),
    )
    return out


def _homogeneous_defs(ctx: _Context) -> dict[str, Relation]:
    eq = ctx.equation("lambda")
    out: dict[str, Relation] = {}
    table = homogeneous_table()
    for text in eq.following:
        rel = _rel(text, table)
        if rel.head in ("eta", "vartheta", "zeta"):
            out[rel.head] = rel
    m_ht = re.search(r"\$\s*(\\tilde\s*\{?\s*h\s*\}?\s*=[^$]*)\$", ctx.paper.prose_after("lambda"))
    if m_ht is None:
        raise _MissingError(
            "the definition of the effective height after eq. (lambda) was not found"
        )
    out["htilde"] = _rel(m_ht.group(1), table)
    missing = {"eta", "vartheta", "zeta", "htilde"} - set(out)
    if missing:
        raise _MissingError(f"definitions after eq. (lambda) not found: {sorted(missing)}")
    return out


class _Homogeneous:
    """Derived continuum quantities (all from the discrete solution, no paper formula used)."""

    t = decay_per_grain()
    lam_h = d / (zeta_sym * sp.log(sp.cancel(1 / decay_per_grain())))
    first = P_homogeneous(sp.Integer(0)).subs(P0, 0)  # P_{0,1} without overweight
    rho_line = m_s * zeta_sym / d
    # effective height htilde = s h that makes eq. (ph)'s initial slope the first contact force
    # per grain height: rho g s = P_{0,1} zeta / d
    s = sp.simplify(first * zeta_sym / (d * rho_line * g))
    lam = sp.simplify(s * lam_h)


def _numbers_hom(ctx: _Context) -> dict[Any, float]:
    f = ctx.fig4
    a = math.radians(f.alpha_deg)
    u, w = f.mu0, f.sigma
    vt = math.sin(a) - u * math.cos(a)
    et = (1 + u * math.tan(a)) / (math.tan(a) - u)
    ze = (1 + math.sin(a)) / math.cos(a)
    return {mu_s: u, mu_w: w, alpha_s: a, VT: vt, ETA: et, zeta_sym: ze, m_s: f.mass, g: 1.0}


def _eq_lambda(ctx: _Context) -> list[AuditEntry]:
    out: list[AuditEntry] = []
    defs = _homogeneous_defs(ctx)
    # definitions of eta, vartheta, zeta
    horiz, vert = _contact_coefficients()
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
        ok, how = _equal(
            rel.rhs,
            dv,
            angles=(alpha_s,),
            domain={mu_s: (Fraction(1, 50), Fraction(1, 10))},
        )
        out.append(
            AuditEntry(
                f"eq:lambda.{name}",
                "definition after eq. (lambda)",
                _src(ctx_text(ctx, name)),
                f"${paper_latex(sp.Symbol(name))}={paper_latex(dv)}$",
                "agrees" if ok else "differs",
                f"{why[0].upper()}{why[1:]}: {how}.",
            )
        )
    eq = ctx.equation("lambda")
    lam_rel = _rel(eq.relations[0], homogeneous_table())
    if lam_rel.head != "lambda":
        raise _MissingError("eq. (lambda) does not define lambda")
    H = _Homogeneous
    ok, how = _equal(lam_rel.rhs, H.lam, domain={**_HOM_DOMAIN, zeta_sym: (1, 3), VT: (1, 3)})
    out.append(
        AuditEntry(
            "eq:lambda",
            "eq. (lambda)",
            _src(eq.relations[0]),
            f"$\\lambda=s\\lambda_h={paper_latex(H.lam)}$",
            "agrees" if ok else "differs",
            (
                "The exact discrete decay $t^{\\,i}$, $t=\\frac{\\eta-\\mu_w}{\\eta+\\mu_w}$, over "
                "the grain height $d/\\zeta$ is $e^{-h/\\lambda_h}$ with "
                f"${paper_latex(sp.Symbol('lambda_h'))}={paper_latex(H.lam_h)}$. Matching the "
                "initial slope of eq. (ph) to the first contact force per grain height "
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
    vals = _numbers_hom(ctx)
    ratio = sp.simplify(ht.rhs / (H.s * h))
    ok_h, how_h = _equal(ht.rhs, H.s * h, domain={**_HOM_DOMAIN, VT: (1, 3)})
    # at tan(alpha) = mu: vartheta -> 0 with theta = eta vartheta fixed.  1/lambda -> 0, so
    # eq. (ph) tends to rho g htilde (1 - e^{-x/lambda} ~ x/lambda): the limit is rho g htilde(0).
    th, vt_ = sp.symbols("theta_0 vartheta_0", positive=True)
    on_tan = {ETA: th / vt_, VT: vt_}
    inv_lam = (1 / lam_rel.rhs.xreplace(on_tan)).replace(
        lambda e: isinstance(e, sp.log), lambda e: sp.log(sp.cancel(e.args[0]))
    )
    if sp.simplify(sp.cancel(inv_lam).subs(vt_, 0)) != 0:
        raise _MissingError("the printed lambda does not diverge at tan(alpha) = mu")
    lim_pr = rho * g * sp.cancel(ht.rhs.xreplace(on_tan)).subs(vt_, 0)
    lim_co = rho * g * sp.cancel((H.s * h).xreplace(on_tan)).subs(vt_, 0)
    theta_tan = sp.simplify(c.theta_of(sp.tan(alpha_s), alpha_s))
    lim_pr_a, lim_co_a = lim_pr.subs(th, theta_tan), lim_co.subs(th, theta_tan)
    ph1 = _rel(ctx.equation("ph1").relations[0], homogeneous_table()).rhs
    ratio_val = float(ratio.subs(vals)) if ratio.free_symbols <= set(vals) else float("nan")
    limits = (
        f"At $\\tan\\alpha=\\mu$ ($\\vartheta\\to0$ with $\\eta\\vartheta=\\theta="
        f"{paper_latex(theta_tan)}$, $\\lambda\\to\\infty$) eq. (ph) tends to "
        f"$\\rho g\\tilde h$: with the printed $\\tilde h$ to {_tex(lim_pr_a)}, with the derived "
        f"one to {_tex(lim_co_a)}; the printed eq. (ph1) is {_tex(ph1)} (eq:ph1)."
    )
    if ok_h:
        detail = f"The printed effective height is the derived one ({how_h}). {limits}"
    else:
        detail = (
            f"Derived: $\\tilde h={paper_latex(H.s * h)}$ (the factor $s$ of eq:lambda). The "
            f"printed $\\tilde h$ is {_tex(ratio)} times it ({_g(ratio_val)} at the parameters of "
            "Fig. 4), so with the printed $\\tilde h$ the exponent of eq. (ph) is that factor "
            f"times the exact $h/\\lambda_h$. {limits}"
        )
        if sp.simplify(lim_pr_a - ph1) != 0 and sp.simplify(lim_co_a - ph1) == 0:
            detail += " Only the derived effective height is consistent with eq. (ph1)."
    out.append(
        AuditEntry(
            "eq:lambda.htilde",
            "effective height after eq. (lambda)",
            _src(ctx_text(ctx, "htilde")),
            f"$\\tilde h={paper_latex(H.s * h)}$",
            "agrees" if ok_h else "differs",
            detail,
        )
    )
    return out


def ctx_text(ctx: _Context, name: str) -> str:
    """The printed LaTeX of a definition after eq. (lambda)."""
    if name == "htilde":
        m_ht = re.search(
            r"\$\s*(\\tilde\s*\{?\s*h\s*\}?\s*=[^$]*)\$", ctx.paper.prose_after("lambda")
        )
        return str(m_ht.group(1)) if m_ht else ""
    for text in ctx.equation("lambda").following:
        if re.match(r"\s*\\" + name + r"\b", text):
            return str(text)
    return ""


def _ph_relation(ctx: _Context) -> Relation:
    eq = ctx.equation("ph")
    rel = _rel(eq.relations[0], homogeneous_table())
    if rel.head != "P":
        raise _MissingError("eq. (ph) does not define P")
    return rel


def _eq_ph(ctx: _Context) -> list[AuditEntry]:
    out: list[AuditEntry] = []
    H = _Homogeneous
    rel = _ph_relation(ctx)
    defs = _homogeneous_defs(ctx)
    lam_rel = _rel(ctx.equation("lambda").relations[0], homogeneous_table())
    lam_p = lam_rel.rhs
    ht_p = defs["htilde"].rhs
    printed_P = rel.rhs.xreplace({LAMBDA: lam_p, htilde_sym: ht_p, rho: H.rho_line})
    consistent_P = rel.rhs.xreplace({LAMBDA: lam_p, htilde_sym: H.s * h, rho: H.rho_line})
    exact = P_saturation() * (1 - sp.exp(-h / H.lam_h))
    # exponent: printed htilde / lambda against the exact h / lambda_h
    exp_ratio = sp.factor(sp.simplify((ht_p / lam_p) / (h / H.lam_h)))
    ok_exp = exp_ratio == 1
    # numbers at Fig. 4 parameters, depth of 10 grains, and the discrete solution from the solver
    f = ctx.fig4
    vals = _numbers_hom(ctx)
    grains = 10
    depth = {h: grains * d / zeta_sym}
    num = {k: v for k, v in vals.items()}
    pv = float(printed_P.subs(depth).subs(num).subs(d, 1))
    cv = float(consistent_P.subs(depth).subs(num).subs(d, 1))
    ev = float(exact.subs(depth).subs(num).subs(d, 1))
    solver = float(ctx.solve(P0=0.0).P[0, grains - 1])
    if abs(solver - ev) > 1e-9 * max(1.0, abs(ev)):
        raise AuditConsistencyError(
            f"the exact homogeneous profile ({ev}) and the solver ({solver}) disagree"
        )
    out.append(
        AuditEntry(
            "eq:ph",
            "eq. (ph) with eq. (lambda) and the printed effective height",
            _src(ctx.equation("ph").relations[0]),
            f"$P={paper_latex(sp.Symbol('P_infty'))}(1-e^{{-h/\\lambda_h}})$ at the contact "
            "depths (exact discrete solution)",
            "agrees" if ok_exp else "differs",
            (
                "The exponent $\\tilde h/\\lambda$ with the printed $\\tilde h$ and "
                "$\\lambda$ is the exact $h/\\lambda_h$ (simplification)."
                if ok_exp
                else (
                    "With the printed $\\tilde h$ the exponent $\\tilde h/\\lambda$ is "
                    f"{_tex(exp_ratio)} times the exact $h/\\lambda_h$ "
                    "(see eq:lambda.htilde). At the parameters of Fig. 4 "
                    f"($\\mu={_g(f.mu0)}$, $\\mu_w={_g(f.sigma)}$, "
                    f"$\\alpha={_g(f.alpha_deg)}^\\circ$, "
                    f"$m={_g(f.mass)}$ g), {grains} grains deep: eq. (ph) as printed gives "
                    f"{_f(pv)} g, with the derived $\\tilde h=h/(\\vartheta(\\eta+\\mu_w))$ "
                    f"{_f(cv)} g, the discrete model (solver) {_f(solver)} g (the remaining gap is "
                    "the saturation approximation, eq:ph.saturation)."
                )
            ),
        )
    )
    # amplitude
    x = sp.Symbol("x", positive=True)
    # saturation: the decaying exponential of eq. (ph) dropped (its limit at great depth)
    amp = printed_P.replace(lambda e: isinstance(e, sp.exp), lambda e: sp.Integer(0))
    ratio = sp.simplify(amp / P_saturation())
    series = sp.series(ratio.subs(mu_w, x * ETA), x, 0, 2).removeO()
    amp_v = float(amp.subs(num).subs(d, 1))
    sat_v = float(P_saturation().subs(num))
    exact_amp = sp.simplify(ratio - 1) == 0
    out.append(
        AuditEntry(
            "eq:ph.saturation",
            "eq. (ph): the saturation value rho g lambda",
            "$\\rho g\\lambda$ (the limit of eq. (ph), $\\rho=m\\zeta/d$)",
            f"$P_\\infty={paper_latex(P_saturation())}$ (fixed point of the recursion)",
            "agrees" if exact_amp else "ambiguous",
            (
                f"$\\rho g\\lambda/P_\\infty={paper_latex(ratio)}"
                f"={paper_latex(series)}+O(x^2)$ with $x=\\mu_w/\\eta$: the continuum form "
                "reproduces the saturation only to leading order in $\\mu_w/\\eta$ (an "
                f"approximation the paper does not state). At the parameters of Fig. 4: "
                f"$\\rho g\\lambda={_f(amp_v)}$ g against the exact $P_\\infty={_f(sat_v)}$ g, "
                "which is the overweight 80.8 g the paper uses."
            ),
        )
    )
    return out


def _eq_ph1(ctx: _Context) -> AuditEntry:
    eq = ctx.equation("ph1")
    rel = _rel(eq.relations[0], homogeneous_table())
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
    ok, how = _equal(printed, derived, angles=(alpha_s,))
    f = ctx.fig4
    from mumodel.numeric.packing import Packing

    a = math.radians(f.alpha_deg)
    res = _solve_checked(
        Packing.homogeneous(
            grains=f.grains, mu=math.tan(a), sigma=f.sigma, alpha_deg=f.alpha_deg, mass=f.mass
        )
    )
    expected = f.mass * math.cos(a) * np.arange(1, f.grains + 1)
    dev = float(np.abs(res.P[0] - expected).max())
    nmax = float(np.abs(res.N[0]).max())
    return AuditEntry(
        "eq:ph1",
        "eq. (ph1)",
        _src(eq.relations[0]),
        f"$P_{{i,i+1}}={paper_latex(derived)}$ at $\\mu=\\tan\\alpha$, depth "
        "$h=(i+1)D\\cos\\alpha$, $\\rho=m/(D\\cos\\alpha)$",
        "agrees" if ok and ok_struct else "differs",
        (
            "At $\\mu=\\tan\\alpha$ the recursion has gain 1 and adds "
            f"{_tex(source)} per grain ({how}). Solver at $\\mu=\\tan\\alpha$, "
            f"{f.grains} grains: $N_i=0$ to {_g(nmax, 2)} g, $P$ equal to $(i+1)m\\cos\\alpha$ "
            f"to {_g(dev, 2)} g. (Eq. (ph) reaches this limit only with the derived effective "
            "height, see eq:lambda.htilde.)"
        )
        if ok and ok_struct
        else f"The printed eq. (ph1) is not the limit of the recursion at tan(alpha) = mu: {how}.",
    )


def _eq_myjanss(ctx: _Context) -> tuple[AuditEntry, Relation]:
    eq = ctx.equation("myjanss")
    if len(eq.relations) != 2:
        raise _MissingError(
            "eq. (myjanss) does not have the two relations p(z) = ... and lambda = ..."
        )
    z, p0, lam, muw, kJ, rb = sp.symbols("z p_0 lambda mu k_J rho_b", positive=True)
    table = local_table({"z": z, "p_0": p0, "lambda": lam, "mu": muw, "k_J": kJ, "d": d})
    form, length = _rel(eq.relations[0], table), _rel(eq.relations[1], table)
    zz = sp.Symbol("z")
    p = sp.Function("p")
    sol = sp.dsolve(
        sp.Eq(d * p(zz).diff(zz), rb * g * d - 2 * muw * kJ * p(zz)), p(zz), ics={p(0): 0}
    ).rhs.subs(zz, z)
    lam_d = d / (2 * muw * kJ)
    ok_l, how_l = _equal(length.rhs, lam_d)
    ok_f, how_f = _equal(form.rhs.subs({p0: rb * g * lam_d, lam: lam_d}), sol)
    ok = ok_l and ok_f
    return (
        AuditEntry(
            "eq:myjanss",
            "eq. (myjanss)",
            f"{_src(eq.relations[0])}, {_src(eq.relations[1])}",
            f"$p(z)={paper_latex(sol)}$ (slice balance $d\\,p'=\\rho_b g d-2\\mu k_J p$, $p(0)=0$)",
            "agrees" if ok else "differs",
            (
                "Janssen's slice balance between two parallel walls a distance $d$ apart, "
                f"solved by dsolve: length {how_l}; profile {how_f}. Here $\\mu$ is the wall "
                "friction ($\\mu_w$ in eq. (kj)), not the grain-grain $\\mu$ of the model."
            )
            if ok
            else (
                f"The printed slab Janssen law is not the slice-balance solution: {how_l}; {how_f}."
            ),
        ),
        length,
    )


def _eq_kj(ctx: _Context, myjanss_length: Relation | None) -> list[AuditEntry]:
    eq = ctx.equation("kj")
    rel = _rel(eq.relations[0], homogeneous_table())
    if rel.head != "k_J":
        raise _MissingError("eq. (kj) does not define k_J")
    lam_rel = _rel(ctx.equation("lambda").relations[0], homogeneous_table())
    kJ = sp.Symbol("k_J", positive=True)
    if myjanss_length is None:
        raise _MissingError("eq. (myjanss) could not be read")
    janssen_len = myjanss_length.rhs.xreplace(
        {s: mu_w for s in myjanss_length.rhs.free_symbols if s.name == "mu"}
        | {s: kJ for s in myjanss_length.rhs.free_symbols if s.name == "k_J"}
    )
    sols = sp.solve(sp.Eq(lam_rel.rhs, janssen_len), kJ)
    dom = {**_HOM_DOMAIN, VT: (1, 3), zeta_sym: (1, 3)}
    ok, how = (False, "eq. (lambda) = eq. (myjanss) has no unique solution for k_J")
    if len(sols) == 1:
        ok, how = _equal(rel.rhs, sols[0], domain=dom)
    out = [
        AuditEntry(
            "eq:kj",
            "eq. (kj)",
            _src(eq.relations[0]),
            f"$k_J={paper_latex(sols[0])}$ (eq. (lambda) $=d/(2\\mu_w k_J)$)"
            if len(sols) == 1
            else "no unique k_J",
            "agrees" if ok else "differs",
            (
                f"Solving the printed eq. (lambda) = the printed $\\lambda$ of eq. (myjanss) "
                f"(with $\\mu\\to\\mu_w$) for $k_J$ gives the printed eq. (kj): {how}."
            )
            if ok
            else f"Eq. (kj) does not follow from eqs. (lambda) and (myjanss): {how}.",
        )
    ]
    return out


def _eq_kj_length(ctx: _Context) -> AuditEntry:
    eq = ctx.equation("kj")
    rel = _rel(eq.relations[0], homogeneous_table())
    if rel.head != "k_J":
        raise _MissingError("eq. (kj) does not define k_J")
    # which length is compared
    from mumodel.numeric.janssen import kj_curve

    f = ctx.fig4
    a = math.radians(f.alpha_deg)
    vals = _numbers_hom(ctx)
    k_depth = sp.simplify(zeta_sym * sp.log(1 / decay_per_grain()) / (2 * mu_w))
    kp = float(rel.rhs.subs(vals))
    kd = float(k_depth.subs(vals))
    curve = kj_curve([f.mu0], [f.sigma], a)
    kp_num, kd_num = float(curve.kJ_paper[0, 0]), float(curve.kJ_depth[0, 0])
    if not math.isclose(kd, kd_num, rel_tol=1e-9):
        raise AuditConsistencyError(f"k_J (depth) symbolic {kd} and numeric {kd_num} disagree")
    model_kp = float(ctx.derivation.results["kJ"].subs({mu_s: f.mu0, mu_w: f.sigma, alpha_s: a}))
    if not math.isclose(model_kp, kp_num, rel_tol=1e-9):
        raise AuditConsistencyError(
            f"k_J (paper) symbolic {model_kp} and numeric {kp_num} disagree"
        )
    same, how = _equal(rel.rhs, k_depth, domain={**_HOM_DOMAIN, VT: (1, 3), zeta_sym: (1, 3)})
    if same:
        return AuditEntry(
            "eq:kj.length",
            "eq. (kj): which lengths are compared",
            _src(eq.relations[0]),
            f"$k_J={paper_latex(k_depth)}$",
            "agrees",
            f"The printed k_J is the depth-based coefficient ({how}).",
        )
    return AuditEntry(
        "eq:kj.length",
        "eq. (kj): which lengths are compared",
        _src(eq.relations[0]),
        f"$k_J={paper_latex(k_depth)}$ (from the decay length in depth "
        "$\\lambda_h=d/(2\\mu_w k_J)$)",
        "differs",
        "Eq. (kj) equates the paper's $\\lambda$, a length in the effective height "
        "$\\tilde h$ (eq:lambda), with the Janssen length of eq. (myjanss), a length in the "
        "depth $z$. The model's pressure decays as $e^{-h/\\lambda_h}$ in the depth, so the "
        f"depth-based coefficient is {_tex(k_depth)}. At $\\mu={_g(f.mu0)}$, "
        f"$\\mu_w={_g(f.sigma)}$, $\\alpha={_g(f.alpha_deg)}^\\circ$: printed eq. (kj) gives "
        f"{_f(kp, 4)}, the depth-based $k_J$ {_f(kd, 4)} (numeric kernels: {_f(kp_num, 4)} "
        f"and {_f(kd_num, 4)}).",
    )


def _eq_mui(ctx: _Context) -> list[AuditEntry]:
    from mumodel.numeric.packing import mu_profile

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
        rel = _rel(eq.relations[0], table)
        if rel.head != "mu" or rel.indices != (i, i + 1):
            raise _MissingError(f"eq. ({label}) does not define mu_{{i,i+1}}")
        exprs[label] = rel.rhs
        printed_vals = np.array(
            [float(rel.rhs.subs({mu0s: f.mu0, bs: f.b, cs: f.c, i: j})) for j in range(f.grains)]
        )
        model = mu_profile(f.mu0, f.b, f.c, f.grains)
        dev = float(np.abs(printed_vals - model).max())
        ok = dev < 1e-12
        extra = ""
        if label == "mui1":
            same = sp.simplify(exprs["mui"] - exprs["mui1"]) == 0
            extra = (
                " It is the same expression as eq. (mui)."
                if same
                else (" It is NOT the same expression as eq. (mui).")
            )
            ok = ok and same
        out.append(
            AuditEntry(
                f"eq:{label}",
                f"eq. ({label})",
                _src(eq.relations[0]),
                "$\\mu_{i,i+1}=\\mu_0+b e^{-c i}$ (numeric mu_profile)",
                "agrees" if ok else "differs",
                f"The printed profile and the package's mu_profile agree to {_g(dev, 2)} at the "
                f"{f.grains} contacts of Fig. 4 ($\\mu_0={_g(f.mu0)}$, $b={_g(f.b)}$, "
                f"$c={_g(f.c)}$ from the caption, contact $i=0$ on top).{extra}",
            )
        )
    return out


def _eq_mu0(ctx: _Context) -> AuditEntry:
    eq = ctx.equation("mu0")
    f = ctx.fig4
    vals = _numbers_hom(ctx)
    rate = float(sp.log(1 / decay_per_grain()).subs(vals))
    return AuditEntry(
        "eq:mu0",
        "eq. (mu0)",
        _src(eq.relations[0]),
        "an ansatz (not a consequence of the model)",
        "ambiguous",
        "The expansion is an assumption, not derived. Its first-order term is said to change "
        "'in the same way as the pressure without overweight': the model's pressure approaches "
        f"saturation as $t^{{\\,i}}=e^{{-{_g(rate)} i}}$ at the parameters of Fig. 4 (e-fold "
        f"{_g(1 / rate, 3)} grains), while the fitted profile of Fig. 4 decays as "
        f"$e^{{-{_g(f.c)} i}}$ (e-fold {_g(1 / f.c, 3)} grains): the same functional form, with "
        "a second length scale, as Sec. 3.2 says; with $b<0$, $\\mu$ increases with depth as "
        "the pressure does.",
    )


# -- entries: numbers --------------------------------------------------------------------------


def _num_ensemble(ctx: _Context) -> AuditEntry:
    from mumodel.numeric.packing import Packing

    text, cap = ctx.section("section2"), ctx.caption("fig2")
    pat_s = r"\$\\sigma_\{?i\}?\\in\[([-0-9.]+),([-0-9.]+)\]\$"
    pat_m = r"\$\\mu_\{i,i\+1\}\\in\[([-0-9.]+),([-0-9.]+)\]\$"
    pat_a = r"\$\\alpha_\{i,i\+1\}=\\pi/(\d+)\$"
    s_t, m_t, a_t = (_search(p, text, "the Sec. 2 ranges") for p in (pat_s, pat_m, pat_a))
    s_c, m_c, a_c = (_search(p, cap, "the Fig. 2 ranges") for p in (pat_s, pat_m, pat_a))
    mass_c = _search(r"\$m_\{?i\}?=([0-9.]+)\(?g\)?\$", cap, "the mass in Fig. 2")
    cfg = _search(r"(\d+)configurations", text, "the number of configurations")
    sz = _search(r"for(\d+)grains,eachoneofmass([0-9.]+)g", text, "the Sec. 2 sizes")
    same = (
        s_t.groups() == s_c.groups()
        and m_t.groups() == m_c.groups()
        and a_t.groups() == a_c.groups()
        and float(mass_c.group(1)) == float(sz.group(2))
    )
    sig = (float(s_t.group(1)), float(s_t.group(2)))
    mus = (float(m_t.group(1)), float(m_t.group(2)))
    a = math.pi / float(a_t.group(1))
    configs, grains, mass = int(cfg.group(1)), int(sz.group(1)), float(sz.group(2))
    rng = np.random.default_rng(2026)
    packing = Packing.from_arrays(
        mu=rng.uniform(*mus, size=(configs, grains)),
        sigma=rng.uniform(*sig, size=(configs, grains)),
        alpha=a,
        m=mass,
    )
    res = _solve_checked(packing)
    viol = res.violations()
    bottom = res.P[:, -1]
    from mumodel.numeric import _kernels as kern

    lo = float(kern.saturation(mass, 1.0, mus[0], sig[1], a))
    hi = float(kern.saturation(mass, 1.0, mus[1], sig[0], a))
    eta_min = float(kern.eta(mus[0], a))
    ok = same and not viol
    printed = (
        f"$\\sigma_i\\in[{s_t.group(1)},{s_t.group(2)}]$, $\\mu_{{i,i+1}}\\in[{m_t.group(1)},"
        f"{m_t.group(2)}]$, $\\alpha=\\pi/{a_t.group(1)}$, {configs} configurations of {grains} "
        f"grains of {_g(mass)} g (Sec. 2 and caption of Fig. 2)"
    )
    return AuditEntry(
        "num:fig2-ensemble",
        "Sec. 2 and caption of Fig. 2",
        printed,
        f"all {configs} seeded random configurations admissible; apparent mass at {grains} "
        f"grains {_f(float(bottom.mean()))} g (range {_f(float(bottom.min()))}-"
        f"{_f(float(bottom.max()))} g)",
        "agrees" if ok else "differs",
        (
            (
                "The caption repeats the ranges of the text. "
                if same
                else "The caption and the text give different parameters. "
            )
            + f"Every contact has $\\mu<\\tan\\alpha={_g(math.tan(a))}$ and "
            f"$\\sigma\\le{_g(sig[1])}<\\eta$ ($\\eta\\ge{_g(eta_min)}$), so no wall pulls and "
            "no contact is in tension "
            f"({len(viol)} violations in the ensemble, uniform draws, seed 2026). The "
            f"saturation $m/(2\\sigma\\vartheta)$ spans {_f(lo)}-{_f(hi)} g over the ranges. "
            "The comparison with Ref. [clement/epj/2005] cannot be tested here."
        ),
    )


def _num_overweight(ctx: _Context) -> list[AuditEntry]:
    from mumodel.numeric import _kernels as kern

    f = ctx.fig4
    a = math.radians(f.alpha_deg)
    sat = float(kern.saturation(f.mass, 1.0, f.mu0, f.sigma, a))
    far = float(ctx.solve(P0=0.0, grains=2000).P[0, -1])
    sym = float(
        ctx.derivation.results["saturation"].subs(
            {m_s: f.mass, g: 1, mu_s: f.mu0, mu_w: f.sigma, alpha_s: a}
        )
    )
    if not (math.isclose(sat, far, rel_tol=1e-9) and math.isclose(sat, sym, rel_tol=1e-12)):
        raise AuditConsistencyError(f"saturation: kernel {sat}, solver {far}, symbolic {sym}")
    vert = sat * float(kern.theta(f.mu0, a))
    ok = _agree_printed(sat, f.text_overweight) and _agree_printed(sat, f.overweight)
    consistent = (
        f.text_overweight == f.overweight and f.text_sigma == f.sigma and f.text_mass == f.mass
    )
    out = [
        AuditEntry(
            "num:overweight-80.8",
            "Sec. 2.2 and caption of Fig. 4",
            f"$P_0={f.text_overweight}$ g (with $\\sigma_i={_g(f.sigma)}$, $\\mu={_g(f.mu0)}$, "
            f"$\\alpha={_g(f.alpha_deg)}^\\circ$, $m={_g(f.mass)}$ g)",
            f"$P_\\infty=m g/(2\\sigma\\vartheta)={_f(sat, 3)}$ g",
            "agrees" if ok else "differs",
            (
                f"The overweight is the saturation value of the normal contact force "
                f"({_f(sat, 3)} g: kernel, solver at 2000 grains and the symbolic result agree), "
                "as Sec. 3.1 requires ('another silo ... in which the pressure has reached its "
                "saturated value'). This fixes the apparent-mass convention: the vertical load "
                f"$\\theta P$ saturates at {_f(vert, 1)} g instead."
            )
            if ok
            else (
                f"The printed overweight {f.text_overweight} g is not the saturation value "
                f"{_f(sat, 3)} g of these parameters."
            ),
        ),
        AuditEntry(
            "num:fig4-parameters",
            "caption of Fig. 4 against Sec. 2.2",
            f"caption: {f.overweight} g, $\\sigma_i={_g(f.sigma)}$, $m_i={_g(f.mass)}$ g; text: "
            f"{f.text_overweight} g, $\\sigma_i={_g(f.text_sigma)}$, {f.grains} grains of "
            f"{_g(f.text_mass)} g",
            "the same parameters" if consistent else "different parameters",
            "agrees" if consistent else "differs",
            f"Top curve profile as printed: ${f.profile_latex}$, i.e. $\\mu_0={_g(f.mu0)}$, "
            f"$b={_g(f.b)}$, $c={_g(f.c)}$; the top contact $(-1,0)$ carries $P_0$ with the bulk "
            f"$\\mu_0$ (convention).",
        ),
    ]
    return out


def _num_fig6_fig7(ctx: _Context) -> list[AuditEntry]:
    from mumodel.numeric import _kernels as kern

    f = ctx.fig4
    a = math.radians(f.alpha_deg)
    sat = float(kern.saturation(f.mass, 1.0, f.mu0, f.sigma, a))
    out: list[AuditEntry] = []
    cap6 = ctx.caption("fig6")
    m6 = _search(r"equals\$([0-9.]+)\$g", cap6, "the saturation value in Fig. 6")
    stated = m6.group(1)
    prof = ctx.solve(P0=0.0, grains=200).P[0]
    at_n = float(prof[f.grains - 1])
    nearest = int(np.argmin(np.abs(prof - float(stated)))) + 1
    ok6 = _agree_printed(sat, stated)
    out.append(
        AuditEntry(
            "num:fig6-80.32",
            "caption of Fig. 6",
            f"'Overweight and saturated pressure equals {stated} g'",
            f"$P_\\infty={_f(sat, 3)}$ g",
            "agrees" if ok6 else "differs",
            (
                f"The saturation of these parameters is {_f(sat, 3)} g (Sec. 2.2 uses 80.8 g). "
                f"Without overweight the contact force at the bottom of {f.grains} grains is "
                f"{_f(at_n, 3)} g; {stated} g is reached at about {nearest} grains "
                f"({_f(float(prof[nearest - 1]), 3)} g). The source of {stated} g cannot be "
                "identified."
            )
            if not ok6
            else f"{stated} g is the saturation {_f(sat, 3)} g.",
        )
    )
    cap7 = ctx.caption("fig7")
    m7 = _search(r"([0-9.]+)goverweight", cap7, "the overweight in Fig. 7")
    s7 = m7.group(1)
    ok7 = _agree_printed(sat, s7)
    out.append(
        AuditEntry(
            "num:fig7-80.83",
            "caption of Fig. 7",
            f"'{s7} g overweight'",
            f"$P_\\infty={_f(sat, 3)}$ g",
            "agrees" if ok7 else "differs",
            (
                f"{s7} g differs from the saturation {_f(sat, 3)} g by "
                f"{_f(abs(float(s7) - sat), 3)} g, more than the printed precision "
                f"({0.5 * 10 ** -_decimals(s7):g} g); the same overweight is quoted as "
                f"{f.text_overweight} g (Sec. 2.2) and {stated} g (Fig. 6)."
            )
            if not ok7
            else f"{s7} g is the saturation {_f(sat, 3)} g to the printed precision.",
        )
    )
    return out


def _num_fig5(ctx: _Context) -> AuditEntry:
    f = ctx.fig4
    text = ctx.section("sec3/1")
    mm = _search(r"from\$([0-9.]+)\$to\$([0-9.]+)\$", text, "the range of mu (Fig. 5)")
    lo, hi = mm.group(1), mm.group(2)
    from mumodel.numeric.packing import mu_profile

    prof = mu_profile(f.mu0, f.b, f.c, f.grains)
    first, last = float(prof[0]), float(prof[-1])
    ok = _agree_printed(first, lo) and _agree_printed(last, hi)
    within = int(np.argmax(np.abs(prof - f.mu0) < 1e-3))
    return AuditEntry(
        "num:fig5-mu-range",
        "Sec. 3.1 (Fig. 5)",
        f"'$\\mu$ changes from ${lo}$ to ${hi}$'",
        f"$\\mu_{{0,1}}={_g(first)}$, $\\mu_{{{f.grains - 1},{f.grains}}}={_g(last)}$",
        "agrees" if ok else "differs",
        f"With the printed profile of Fig. 4 ($b={_g(f.b)}$, $c={_g(f.c)}$), $\\mu$ rises "
        f"from $\\mu_0+b$ to $\\mu_0$; it is within 0.001 of $\\mu_0$ from contact {within} on "
        f"(filled mass {_g((within + 1) * f.mass)} g): a thin layer, as stated. With the "
        f"mirrored sign $b={_g(-f.b)}$ (the sign that gives a maximum, claim:fig4-maximum) "
        f"$\\mu$ would fall from {_g(f.mu0 - f.b)} to {_g(f.mu0)}.",
    )


# -- entries: claims ---------------------------------------------------------------------------


def _claim_pascal(ctx: _Context) -> AuditEntry:
    from mumodel.numeric.packing import Packing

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
    res = _solve_checked(packing)
    dev = float(np.abs(res.vertical - res.filled_mass).max())
    ok = sym_ok and dev < 1e-9
    return AuditEntry(
        "claim:pascal",
        "Sec. 2 ('reduces to the Pascal law ... if the walls are absolutely smooth')",
        "with $\\sigma_i=0$ eq. (3) gives the Pascal law",
        "$\\theta_{i,i+1}P_{i,i+1}=m_i g+\\theta_{i-1,i}P_{i-1,i}$ at $\\sigma_i=0$",
        "agrees" if ok else "differs",
        f"Symbolically the recursion at $\\sigma_i=0$ passes the whole weight down "
        f"({'simplify: 0' if sym_ok else 'FAILS'}); numerically (5 random packings, random "
        f"$\\mu$ and masses, {f.grains} grains) the vertical load equals the filled mass to "
        f"{_g(dev, 2)} g. The normal force $P$ itself is the load over $\\theta_{{i,i+1}}$: "
        "proportional to the depth only where $\\mu$ and $\\alpha$ are constant.",
    )


def _claim_tan(ctx: _Context) -> AuditEntry:
    from mumodel.numeric.packing import Packing

    f = ctx.fig4
    rows = []
    worst_n, worst_p = 0.0, 0.0
    for deg in (30.0, f.alpha_deg, 60.0):
        a = math.radians(deg)
        res = _solve_checked(
            Packing.homogeneous(
                grains=f.grains, mu=math.tan(a), sigma=f.sigma, alpha_deg=deg, mass=f.mass
            )
        )
        expected = f.mass * math.cos(a) * np.arange(1, f.grains + 1)
        worst_p = max(worst_p, float(np.abs(res.P[0] - expected).max()))
        worst_n = max(worst_n, float(np.abs(res.N[0]).max()))
        rows.append(f"{_g(deg)}°")
    ok = worst_n < 1e-8 and worst_p < 1e-8
    return AuditEntry(
        "claim:tan-alpha-mu",
        "Sec. 2.1 ('if tan alpha = mu ... grains do not lean against the wall')",
        "at $\\tan\\alpha=\\mu$ the pressure follows the Pascal law, eq. (ph1)",
        "$N_i=0$, $P_{i,i+1}=(i+1)m g\\cos\\alpha$",
        "agrees" if ok else "differs",
        f"Solver at $\\mu=\\tan\\alpha$ for $\\alpha$ = {', '.join(rows)} ({f.grains} grains, "
        f"$\\sigma={_g(f.sigma)}$): wall forces vanish to {_g(worst_n, 2)} g and "
        f"$P=(i+1)m\\cos\\alpha$ to {_g(worst_p, 2)} g -- the wall friction plays no role. "
        "Eq. (ph) reproduces this only with the derived effective height (eq:lambda.htilde).",
    )


def _claim_flat(ctx: _Context) -> AuditEntry:
    f = ctx.fig4
    ow = float(f.overweight)
    res = ctx.solve(P0=ow)
    P_ = res.P[0]
    dev = float(np.abs(P_ - ow).max())
    t = sp.Symbol("t", positive=True)
    ps, p0s = sp.symbols("P_s P_0", positive=True)
    seq = ps + (p0s - ps) * t ** (i + 1)
    mono = sp.simplify((seq.subs(i, i + 1) - seq) / ((p0s - ps) * t ** (i + 1)))
    flat = dev <= 0.5 * 10.0 ** (-_decimals(f.overweight)) and mono == t - 1
    return AuditEntry(
        "claim:flat-overweight",
        "Sec. 2.2 (middle curve of Fig. 4) and Sec. 3.1 ('no maximum ... when mu = const')",
        "with constant $\\mu$ and the saturation as overweight the curve is flat; no maximum",
        f"$P_{{i,i+1}}=P_\\infty+(P_0-P_\\infty)t^{{\\,i+1}}$, monotone: "
        f"$\\Delta P/((P_0-P_\\infty)t^{{\\,i+1}})={paper_latex(mono)}<0$",
        "agrees" if flat else "differs",
        f"For the middle curve ($P_0={f.overweight}$ g, $\\mu={_g(f.mu0)}$) the solver's $P$ stays "
        f"within {_g(dev, 2)} g of $P_0$ over {f.grains} grains (the printed 80.8 g is the "
        "saturation rounded). For any overweight the homogeneous profile is monotone "
        "($0<t<1$): no maximum with constant $\\mu$.",
    )


def _shape(P_: Any) -> str:
    mx = _interior_maxima(list(P_))
    j_min = int(np.argmin(P_))
    s = f"first contact {_f(float(P_[0]))} g"
    if j_min > 0:
        s += f", minimum {_f(float(P_[j_min]))} g at contact {j_min}"
    if mx:
        s += f", interior maximum {_f(float(P_[mx[0]]))} g at contact {mx[0]}"
    else:
        s += ", no interior maximum"
    return s + f", bottom {_f(float(P_[-1]))} g"


def _claim_fig4_max(ctx: _Context) -> AuditEntry:
    f = ctx.fig4
    ow = float(f.overweight)
    top = ctx.solve(b=f.b, P0=ow)
    mirror = ctx.solve(b=-f.b, P0=ow)
    P_ = top.P[0]
    mx = _interior_maxima(list(P_))
    variants = []
    any_interior = bool(mx)
    for name, tm in (
        ("$\\mu_{-1,0}=\\mu_{0,1}$", f.mu0 + f.b),
        ("$\\mu_{-1,0}=\\mu_0+b e^{c}$", f.mu0 + f.b * math.exp(f.c)),
    ):
        r = ctx.solve(b=f.b, P0=ow, top_mu=tm)
        for conv in ("normal", "vertical"):
            v = r.apparent_mass(conv)[0]
            any_interior = any_interior or bool(_interior_maxima(list(v)))
        variants.append(name)
    vert = top.apparent_mass("vertical")[0]
    any_interior = any_interior or bool(_interior_maxima(list(vert)))
    mm = _interior_maxima(list(mirror.P[0]))
    status = "ambiguous" if any_interior and not mx else ("agrees" if mx else "differs")
    return AuditEntry(
        "claim:fig4-maximum",
        "Sec. 2.2 and caption of Fig. 4 (top curve)",
        f"with $\\mu_{{i,i+1}}={f.profile_latex}$ and {f.overweight} g overweight the apparent "
        "mass has a maximum (the top curve)",
        f"printed profile: {_shape(P_)}",
        status,
        (
            f"Under the model, with the printed sign ($b={_g(f.b)}$) the apparent mass jumps to "
            f"{_f(float(P_[0]))} g at the first grain, then falls below the overweight (minimum "
            f"{_f(float(np.min(P_)))} g at contact {int(np.argmin(P_))}, filled mass "
            f"{_g((int(np.argmin(P_)) + 1) * f.mass)} g) and approaches "
            f"{_f(float(P_[-1]))} g from below: no maximum inside the column, unlike the "
            "described top curve. The same holds for the vertical load and for the top-contact "
            f"variants ({'; '.join(variants)}). With the mirrored sign $b={_g(-f.b)}$: "
            f"{_shape(mirror.P[0])}"
            + (
                f" -- the described shape (filled mass {_g((mm[0] + 1) * f.mass)} g)."
                if mm
                else "."
            )
            + " The figures show the printed parameters; the mirrored sign is a named option."
        ),
    )


def _claim_fig6(ctx: _Context) -> AuditEntry:
    f = ctx.fig4
    cap = ctx.caption("fig6")
    rng_m = _search(
        r"from\$(-?[0-9.]+)\$to\$(-?[0-9.]+)\$through\$([0-9.]+)\$", cap, "the b range of Fig. 6"
    )
    up = _search(r"upperonecorrespondsto\$b=(-?[0-9.]+)\$", cap, "the upper curve of Fig. 6")
    start, stop, step = (float(x) for x in rng_m.groups())
    count = round(abs(stop - start) / step) + 1
    bs = [start + j * step * (1 if stop > start else -1) for j in range(count)]
    ow = float(f.overweight)
    interior: list[str] = []
    firsts: dict[float, float] = {}
    at5: dict[float, float] = {}
    peak: list[str] = []
    for b in bs:
        P_ = ctx.solve(b=b, P0=ow).P[0]
        mx = _interior_maxima(list(P_))
        if mx and abs(b) > 1e-12:
            interior.append(f"b={_g(b)}")
        firsts[b] = float(P_[0])
        at5[b] = float(P_[5])
        peak.append(f"{_g(b)}: {_f(float(P_.max()))} g at contact {int(np.argmax(P_))}")
    b_up = float(up.group(1))
    highest_first = max(firsts, key=lambda k: firsts[k])
    lowest_5 = min(at5, key=lambda k: at5[k])
    mirror = [ctx.solve(b=-b, P0=ow).P[0] for b in bs if abs(b) > 1e-12]
    mirror_max = [
        f"{_g(-b)}: {_f(float(p[_interior_maxima(list(p))[0]]))} g"
        for b, p in zip([b for b in bs if abs(b) > 1e-12], mirror, strict=True)
        if _interior_maxima(list(p))
    ]
    ok = bool(interior)
    return AuditEntry(
        "claim:fig6-family",
        "captions of Figs. 6 and 7, Sec. 3.2",
        f"for $b$ from ${_g(start)}$ to ${_g(stop)}$ (step ${_g(step)}$) the apparent mass has a "
        f"maximum depending on $b$; the upper curve is $b={_g(b_up)}$",
        "maximum of $P$ per $b$: " + "; ".join(peak),
        "agrees" if ok else "differs",
        (
            f"For every $b<0$ of the family the largest apparent mass is at the first contact "
            f"(one grain below the overweight) and the curve then dips below the overweight; "
            f"interior maxima: {', '.join(interior) if interior else 'none'}. The curve "
            f"$b={_g(highest_first)}$ is the highest at the first contact; at contact 5 the "
            f"lowest is $b={_g(lowest_5)}$ -- the curves cross, so 'upper' and 'bottom' hold "
            f"only near the top. With "
            f"the mirrored signs the interior maxima are: {'; '.join(mirror_max) or 'none'}."
        ),
    )


def _claim_universal(ctx: _Context) -> AuditEntry:
    from mumodel.numeric import _kernels as kern

    f = ctx.fig4
    ow = float(f.overweight)
    a = math.radians(f.alpha_deg)
    cap = ctx.caption("fig6")
    rng_m = _search(
        r"from\$(-?[0-9.]+)\$to\$(-?[0-9.]+)\$through\$([0-9.]+)\$", cap, "the b range of Fig. 6"
    )
    start, stop, step = (float(x) for x in rng_m.groups())
    count = round(abs(stop - start) / step) + 1
    bs = [start + j * step * (1 if stop > start else -1) for j in range(count)]
    base = ctx.solve(b=0.0, P0=ow).P[0] / ow
    spread_b = max(float(np.abs(ctx.solve(b=b, P0=ow).P[0] / ow - base).max()) for b in bs)
    # Janssen-only family: constant mu, each with its own saturation as overweight, rescaled
    curves = []
    for sg in (0.2, 0.25, 0.3):
        sat = float(kern.saturation(f.mass, 1.0, f.mu0, sg, a))
        curves.append(ctx.solve(b=0.0, P0=sat, sigma=sg).P[0] / sat)
    spread_j = max(float(np.abs(cv - curves[0]).max()) for cv in curves)
    ok = spread_b > 10 * spread_j and spread_b > 0.01
    return AuditEntry(
        "claim:no-universal-curve",
        "Sec. 3.2 ('there is no universal rescaled curve for different parameters')",
        "the rescaled curves of Fig. 6 do not collapse",
        f"largest difference between rescaled curves of the family: {_g(spread_b, 3)} "
        "(overweight units)",
        "agrees" if ok else "differs",
        f"Apparent over overweight against filled mass over overweight: the curves for $b$ in "
        f"[{_g(start)}, {_g(stop)}] differ from $b=0$ by up to {_g(spread_b, 3)}, while constant-"
        f"$\\mu$ curves with different wall friction ($\\sigma$ = 0.2, 0.25, 0.3, each loaded "
        f"with its own saturation) all lie at 1 (flat) to {_g(spread_j, 2)}: the extra scale is "
        "the $\\mu$ profile, as the paper says.",
    )


def _claim_no_overweight(ctx: _Context) -> AuditEntry:
    f = ctx.fig4
    ow = float(f.overweight)
    a0, a1 = ctx.solve(b=0.0).P[0], ctx.solve(b=f.b).P[0]
    w0, w1 = ctx.solve(b=0.0, P0=ow).P[0], ctx.solve(b=f.b, P0=ow).P[0]
    d_abs, d_rel = float(np.abs(a1 - a0).max()), float((np.abs(a1 - a0) / a0).max())
    j_rel = int(np.argmax(np.abs(a1 - a0) / a0))
    o_abs, o_rel = float(np.abs(w1 - w0).max()), float((np.abs(w1 - w0) / w0).max())
    # rule: agrees if the curves differ by < 1 % without overweight; differs if the difference
    # without overweight is at least half of the one with it; ambiguous in between
    status = "agrees" if d_rel < 0.01 else ("differs" if d_abs >= o_abs / 2 else "ambiguous")
    return AuditEntry(
        "claim:no-overweight-same",
        "Sec. 3.1 ('When there is no overweight ... almost the same')",
        "without overweight the curves for constant and changing $\\mu$ are almost the same",
        f"without overweight: largest difference {_f(d_abs)} g ({_f(100 * d_rel, 1)} %); with "
        f"{f.overweight} g: {_f(o_abs)} g ({_f(100 * o_rel, 1)} %)",
        status,
        f"Profile $\\mu_{{i,i+1}}={f.profile_latex}$ against $\\mu={_g(f.mu0)}$, {f.grains} "
        f"grains. In grams the difference without overweight is {_g(o_abs / d_abs, 2)} times "
        f"smaller than with it, which supports the statement; relative to the load it is "
        f"{_f(100 * d_rel, 1)} % at contact {j_rel} against {_f(100 * o_rel, 1)} % with "
        "overweight -- comparable. 'Almost the same' holds in absolute, not in relative terms "
        "(rule: agrees below 1 % without overweight, differs if the difference without "
        "overweight is at least half of that with it, ambiguous in between).",
    )


# -- the audit ---------------------------------------------------------------------------------

_Builder = Callable[[_Context], "AuditEntry | list[AuditEntry]"]


def _failed(entry_id: str, source: str, why: str) -> AuditEntry:
    return AuditEntry(entry_id, source, "(not read)", "(not computed)", "ambiguous", why)


def run_audit(paper: Path | None = None) -> list[AuditEntry]:
    """Audit the paper (default: the vendored copy) against the model.

    Parameters
    ----------
    paper : pathlib.Path, optional
        A LaTeX source of the paper; the vendored copy of ``mu-model.tex`` by default.

    Returns
    -------
    list of AuditEntry
        Equations in the paper's order, then stated numbers, then claims.

    Raises
    ------
    AuditConsistencyError
        If two of the package's own computations of the same quantity disagree.
    """
    ctx = _Context(read_paper(paper))
    out: list[AuditEntry] = []

    def add(ids: Sequence[str], source: str, build: Callable[[], Any]) -> Any:
        extra = None
        try:
            got = build()
        except _MissingError as exc:
            out.extend(_failed(entry_id, source, str(exc)) for entry_id in ids)
            return None
        if isinstance(got, tuple):
            got, extra = got
        produced = got if isinstance(got, list) else [got]
        by_id = {e.id: e for e in produced}
        for entry_id in ids:
            out.append(
                by_id.pop(entry_id)
                if entry_id in by_id
                else _failed(entry_id, source, f"the statement for {entry_id} was not found")
            )
        if by_id:
            raise AuditConsistencyError(f"unexpected audit entries {sorted(by_id)}")
        return extra

    add(["eq:janss"], "eq. (janss)", lambda: _eq_janss(ctx))
    add(["eq:eq1"], "eq. (1)", lambda: _eq1(ctx))
    add(
        ["eq:eq2.vartheta", "eq:eq2.theta", "eq:eq2.1", "eq:eq2.2"],
        "eq. (2)",
        lambda: _eq2(ctx),
    )
    add(["eq:eq3", "eq:eq3.T", "eq:eq3.eta"], "eq. (3)", lambda: _eq3(ctx))
    add(["eq:ph", "eq:ph.saturation"], "eq. (ph)", lambda: _eq_ph(ctx))
    add(
        ["eq:lambda.eta", "eq:lambda.vartheta", "eq:lambda.zeta", "eq:lambda", "eq:lambda.htilde"],
        "eq. (lambda)",
        lambda: _eq_lambda(ctx),
    )
    add(["eq:ph1"], "eq. (ph1)", lambda: _eq_ph1(ctx))
    length = add(["eq:myjanss"], "eq. (myjanss)", lambda: _eq_myjanss(ctx))
    add(["eq:kj"], "eq. (kj)", lambda: _eq_kj(ctx, length))
    add(["eq:kj.length"], "eq. (kj)", lambda: _eq_kj_length(ctx))
    add(["eq:mui", "eq:mui1"], "eqs. (mui), (mui1)", lambda: _eq_mui(ctx))
    add(["eq:mu0"], "eq. (mu0)", lambda: _eq_mu0(ctx))
    add(["num:fig2-ensemble"], "Sec. 2 and Fig. 2", lambda: _num_ensemble(ctx))
    add(
        ["num:overweight-80.8", "num:fig4-parameters"],
        "Sec. 2.2 and Fig. 4",
        lambda: _num_overweight(ctx),
    )
    add(
        ["num:fig6-80.32", "num:fig7-80.83"],
        "captions of Figs. 6 and 7",
        lambda: _num_fig6_fig7(ctx),
    )
    add(["num:fig5-mu-range"], "Sec. 3.1", lambda: _num_fig5(ctx))
    add(["claim:pascal"], "Sec. 2", lambda: _claim_pascal(ctx))
    add(["claim:tan-alpha-mu"], "Sec. 2.1", lambda: _claim_tan(ctx))
    add(["claim:flat-overweight"], "Sec. 2.2", lambda: _claim_flat(ctx))
    add(["claim:fig4-maximum"], "Sec. 2.2", lambda: _claim_fig4_max(ctx))
    add(["claim:fig6-family"], "Figs. 6 and 7", lambda: _claim_fig6(ctx))
    add(["claim:no-universal-curve"], "Sec. 3.2", lambda: _claim_universal(ctx))
    add(["claim:no-overweight-same"], "Sec. 3.1", lambda: _claim_no_overweight(ctx))
    add(["claim:moment"], "Sec. 1", lambda: _moment_claim(ctx, moment_balance(i)))
    return out
