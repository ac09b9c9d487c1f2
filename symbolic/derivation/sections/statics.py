"""Verified derivation steps of the full static problem (a section of the derivation document).

:func:`statics_section` returns the section's title, label, introduction and steps.  The steps
are built with the derivation's step maker (``Derivation._step``: every displayed line is
verified after substituting the step's definitions), passed in so that this module does not
import the derivation.

>>> from mumodel.symbolic.derivation import derive
>>> derive().step("column-bound").check.method
'identity'
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import sympy as sp

from mumodel.numeric.experiments import saturation
from mumodel.numeric.paper import ENVELOPE, FIG4
from mumodel.numeric.rolling import saturation_threshold
from mumodel.symbolic.derivation.checks import Check, VerificationError
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.steps import Definition, Step
from mumodel.symbolic.derivation.verify import verified_step
from mumodel.symbolic.latex.nodes import OrderedProduct, OrderedSum, plain
from mumodel.symbolic.model import statics as st
from mumodel.symbolic.model.contact import vartheta_of
from mumodel.symbolic.model.equilibrium import torques_over_radius
from mumodel.symbolic.model.finite_sums import normal_form, opaque, shifted_down
from mumodel.symbolic.model.recursion import linear_root, theta, vartheta
from mumodel.symbolic.symbols import P0, N, P, alpha, alpha_s, g, i, k, m, m_s, mu, n, r, sigma

__all__ = ["FIRST_STEP", "INTRO", "LABEL", "TITLE", "StaticsSection", "statics_section"]

TITLE = "The full static problem: moment balance, Coulomb's bound and rolling resistance"
LABEL = "sec:statics"
FIRST_STEP = "statics-balance"
"""Key of the section's first step (the document starts the section there)."""
INTRO = (
    "The paper fixes the friction forces ($F=\\mu P$ at the contacts, $W=\\sigma N$ at the "
    "walls) and omits the moment balance. Here every contact carries a normal force and an "
    "independent tangential force $F_{i,i+1}$ (positive up the contact plane on the upper "
    "grain), every wall contact a normal force $N_i$ and a tangential force $W_i$ (positive "
    "up), and the three balances of every grain are imposed. Coulomb's bound is "
    "$|F_{i,i+1}|\\le\\mu_{\\max}P_{i,i+1}$, $|W_i|\\le\\sigma_{\\max}N_i$ (the paper's friction "
    "senses restrict to $F,W\\ge0$). The admissible forces form a polytope; "
    "\\texttt{mumodel envelope} computes the range of every contact force over it."
)

StepMaker = Callable[..., Step]

F_x = sp.Symbol("F_x", real=True)
F_y = sp.Symbol("F_y", real=True)
tau_i = sp.Symbol("tau_i", real=True)
tau_up = sp.Symbol("tau_upper", real=True)
tau_lo = sp.Symbol("tau_lower", real=True)
q_s, e_s = sp.symbols("q e", positive=True)
n_u = sp.Symbol("n_u", positive=True)
n_e = sp.Symbol("n_e", positive=True)
n_mu = sp.Symbol("n_e^mu", positive=True)
B = sp.IndexedBase("B")
D = sp.IndexedBase("D", positive=True)
beta = sp.IndexedBase("beta", positive=True)
J = sp.IndexedBase("J", real=True)
t_r = sp.IndexedBase("kappa", real=True)  # the recursion's factor (tau is the torque)
u_r = sp.IndexedBase("u", real=True)
P_inf = sp.Symbol("P_infty", positive=True)
N_inf = sp.Symbol("N_infty", positive=True)
R_star = sp.Symbol("R^*", positive=True)
zeta_s = sp.Symbol("zeta", positive=True)
vt_s = sp.Symbol("vartheta", positive=True)
sigma_s = sp.Symbol("sigma", positive=True)

S_ = OrderedSum
M_ = OrderedProduct
UNROLLED = 5
"""Column sums and closed forms are also checked written out for 1..UNROLLED grains."""


@dataclass(frozen=True)
class StaticsSection:
    """A section of the derivation document: title, label, introduction and verified steps."""

    title: str
    label: str
    intro: str
    steps: list[Step]


def _sin(j: sp.Expr) -> sp.Expr:
    return sp.sin(alpha[j])


def _cos(j: sp.Expr) -> sp.Expr:
    return sp.cos(alpha[j])


def _plain(expr: sp.Basic) -> sp.Basic:
    return plain(expr)


def _column_check(closed: sp.Expr, term: sp.Expr, what: str) -> Check:
    """``closed(i) = sum_{k=0}^{i} term(k)``: base case, induction step and written out."""
    closed, term = _plain(closed), _plain(term)
    base = sp.simplify(closed.xreplace({i: 0}).doit() - term.xreplace({k: 0}))
    step = _induction_step(closed, closed.xreplace({i: i - 1}) + term.xreplace({k: i}))
    if base != 0 or step != 0:
        raise VerificationError(f"{what}: induction fails (base {base}, step {step})")
    for top in range(UNROLLED):
        total = sum((term.xreplace({k: j}) for j in range(top + 1)), sp.Integer(0))
        if sp.simplify(sp.expand(closed.xreplace({i: top}).doit() - total)) != 0:
            raise VerificationError(f"{what}: written out for {top + 1} grains it differs")
    return Check(
        "induction + unrolled recursion",
        "base case $i=0$ and induction step (last term of each sum peeled off) reduce to 0; "
        f"equal to the sum written out for 1 to {UNROLLED} grains",
    )


def _comps(vectors: list[sp.Expr]) -> list[sp.Expr]:
    return [sp.expand(v) for v in vectors if v != 0]


def _balance(make: StepMaker) -> Step:
    forces = st.general_forces(i)
    h, v, t = st.balance_of_grain(i)
    torques = torques_over_radius(forces)
    return make(
        "statics-balance",
        "Balances with independent tangential forces",
        "The forces of Table~\\ref{tab:forces} with the friction magnitudes $\\mu P$, "
        "$\\sigma N$ replaced by unknowns $F$, $W$ (same directions). Horizontal and vertical "
        "force and the torque about the centre over the radius; all three vanish in "
        "equilibrium.",
        F_x,
        S_(*_comps([f.vector[0] for f in forces])),
        extra=(
            (F_y, S_(*_comps([f.vector[1] for f in forces]))),
            (tau_i / r, S_(*torques)),
        ),
        where=[
            Definition(F_x, h, shown=False),
            Definition(F_y, v, shown=False),
            Definition(tau_i, r * t, shown=False),
        ],
    )


def _mu_model(make: StepMaker) -> Step:
    vt = [Definition(vartheta[j], S_(_sin(j), -mu[j] * _cos(j))) for j in (i, i - 1)]
    th = [Definition(theta[j], S_(_cos(j), mu[j] * _sin(j))) for j in (i, i - 1)]
    h, v, t = st.balance_of_grain(i)
    return make(
        "statics-mu-model",
        "The $\\mu$-model as a special case",
        "At $F_{i,i+1}=\\mu_{i,i+1}P_{i,i+1}$ and $W_i=\\sigma_iN_i$ the force balances are the "
        "paper's Eq.~(3) (first two lines); the torque (third line) is the one the paper "
        "omits, Eq.~\\eqref{eq:moment}, and it does not vanish in general.",
        F_x,
        S_(N[i], -P[i - 1] * vartheta[i - 1], -P[i] * vartheta[i]),
        extra=(
            (F_y, S_(-m[i] * g, sigma[i] * N[i], -P[i - 1] * theta[i - 1], P[i] * theta[i])),
            (tau_i / r, S_(mu[i] * P[i], -mu[i - 1] * P[i - 1], -sigma[i] * N[i])),
        ),
        where=[
            Definition(st.F[i], mu[i] * P[i]),
            Definition(st.F[i - 1], mu[i - 1] * P[i - 1]),
            Definition(st.W[i], sigma[i] * N[i]),
            Definition(F_x, h, shown=False),
            Definition(F_y, v, shown=False),
            Definition(tau_i, r * t, shown=False),
            *[d for pair in zip(vt, th, strict=True) for d in pair],
        ],
    )


def _rank_check(grains: int) -> None:
    """The 3n balances are independent (full row rank) at seeded rational angles."""
    unknowns = [x for j in range(grains) for x in st.unknowns_of_grain(sp.Integer(j))]
    unknowns.append(st.F[-1])
    eqs = [e for j in range(grains) for e in st.balance_of_grain(sp.Integer(j))]
    # the angles 2 atan(t) with rational t: their sines and cosines are rational
    circle = {}
    for j in range(-1, grains):
        t = sp.Rational(3 + j, 11 + 2 * j)
        circle[sp.sin(alpha[j])] = 2 * t / (1 + t**2)
        circle[sp.cos(alpha[j])] = (1 - t**2) / (1 + t**2)
    mat = sp.Matrix([[sp.diff(e, x).xreplace(circle) for x in unknowns] for e in eqs])
    if mat.rank() != 3 * grains:
        raise VerificationError(
            f"step 'statics-count': the balances of {grains} grains are dependent"
        )


def _count(make: StepMaker) -> Step:
    for grains in range(1, 5):
        _rank_check(grains)
    return make(
        "statics-count",
        "Static indeterminacy",
        "A column of $n$ grains with the top normal force $P_0$ given has $n_u=4n+1$ "
        "unknowns ($P,F,N,W$ per grain and the top tangential force $F_{-1,0}$) and "
        "$n_e=3n$ balances, independent (the coefficient matrix has full rank $3n$ for "
        "$n=1,\\dots,4$ at rational angles): it is indeterminate of degree $n+1$ (first "
        "line). The $\\mu$-model drops the $n$ moment balances and adds $F=\\mu P$ at $n+1$ "
        "contacts and $W=\\sigma N$ at $n$ walls: as many equations as unknowns (second line).",
        n_u - n_e,
        n + 1,
        extra=((n_u - n_mu, sp.Integer(0)),),
        where=[
            Definition(n_u, 4 * n + 1),
            Definition(n_e, 3 * n),
            Definition(n_mu, S_(2 * n, n + 1, n)),
        ],
    )


def _couple(make: StepMaker) -> Step:
    up, lo = st.contact_couple_torques()
    return make(
        "couple-third-law",
        "A contact couple in the two grains' frames",
        "A rolling couple at contact $i$, represented by forces $\\pm q$ at distances $\\pm e$ "
        "from the contact point, acts on grain $i$ and, reversed, on grain $i+1$; mapped into "
        "the mirrored frame of grain $i+1$ its torque there (second line) equals its torque "
        "on grain $i$ (first line). So a couple $rC_{i,i+1}$ enters both grains' moment "
        "balances with the same sign, while a tangential force enters them with opposite "
        "signs.",
        tau_up,
        2 * e_s * q_s,
        extra=((tau_lo, 2 * e_s * q_s),),
        where=[Definition(tau_up, up, shown=False), Definition(tau_lo, lo, shown=False)],
    )


def _rolling(make: StepMaker) -> Step:
    t = st.moment_of_grain(i)
    return make(
        "rolling-moment",
        "Moment balance with rolling resistance",
        "Rolling resistance: a couple $rC_{i,i+1}$ at every contact and $rC^{w}_{i}$ at every "
        "wall contact, bounded by $|C_{i,i+1}|\\le RP_{i,i+1}$ and $|C^{w}_{i}|\\le RN_i$ with "
        "$R\\ge0$ dimensionless. $R=0$ is the rigid grain without rolling resistance. The "
        "admissible set grows with $R$ and stays within the one without moment balance, but no "
        "bound on $R$ in $\\mu_{\\max}$ and $\\sigma_{\\max}$ alone gives that one back: "
        "\\texttt{mumodel envelope} finds columns where $R=\\mu_{\\max}$, and others where "
        "even $R=\\max(\\mu_{\\max},\\sigma_{\\max})$, still raise a minimum (checked "
        "numerically, not proven here; the README gives the columns).",
        tau_i / r,
        S_(st.F[i], -st.F[i - 1], -st.W[i], st.C[i], st.C[i - 1], st.Cw[i]),
        where=[Definition(tau_i, r * t, shown=False)],
    )


def _column_moment(make: StepMaker) -> Step:
    term = st.F[k] - st.F[k - 1] - st.W[k]
    closed = S_(st.F[i], -st.F[-1], -sp.Sum(st.W[k], (k, 0, i)))
    chk = _column_check(closed, term, "column-moment")
    term_r = st.F[k] - st.F[k - 1] - st.W[k] + st.C[k] + st.C[k - 1] + st.Cw[k]
    closed_r = S_(
        st.F[i], -st.F[-1], -sp.Sum(st.W[k], (k, 0, i)), st.C[-1], st.C[i],
        2 * sp.Sum(st.C[k], (k, 0, i - 1)), sp.Sum(st.Cw[k], (k, 0, i)),
    )  # fmt: skip
    chk_r = _column_check(closed_r, term_r, "column-moment (rolling)")
    return make(
        "column-moment",
        "Moment balance of the column above a contact",
        "Summing the moment balances of grains $0..i$: without rolling resistance the "
        "tangential forces telescope and the wall friction of all grains above contact $i$ "
        "must be carried by the tangential force of that contact (first line). Rolling "
        "couples do not telescope: each couple between two grains above contact $i$ counts "
        "twice (second line).",
        sp.Sum(term, (k, 0, i)),
        closed,
        check=chk,
        extra=((sp.Sum(term_r, (k, 0, i)), closed_r),),
        extra_checks=(chk_r,),
    )


def _column_vertical(make: StepMaker) -> Step:
    _, v, _ = st.balance_of_grain(k)
    term = sp.expand(v)
    closed = S_(
        P[i] * _cos(i), st.F[i] * _sin(i), -P[-1] * _cos(-1), -st.F[-1] * _sin(-1),
        -g * sp.Sum(m[k], (k, 0, i)), sp.Sum(st.W[k], (k, 0, i)),
    )  # fmt: skip
    chk = _column_check(closed, term, "column-vertical")
    return make(
        "column-vertical",
        "Vertical balance of the column above a contact",
        "Summing the vertical balances of grains $0..i$ ($P_{-1,0}=P_0$ is the overweight, "
        "$F_{-1,0}$ the tangential force of the top contact):",
        sp.Sum(sp.Symbol("F_y_k"), (k, 0, i)),
        closed,
        check=chk,
        where=[Definition(sp.Symbol("F_y_k"), term, shown=False)],
    )


def _invariant_value() -> sp.Expr:
    return S_(st.Mtot * g, P0 * _cos(-1), st.F[-1] * (1 + _sin(-1)))


def _invariant(make: StepMaker) -> Step:
    sum_w = sp.Sum(st.W[k], (k, 0, i))
    sum_m = sp.Sum(m[k], (k, 0, i))
    f_i = st.F[-1] + sum_w
    p_i = (g * sum_m - sum_w + P0 * _cos(-1) + st.F[-1] * _sin(-1) - st.F[i] * _sin(i)) / _cos(i)
    return make(
        "column-invariant",
        "A first integral of the column",
        "Adding the two column sums, both zero in equilibrium (the first solved for "
        "$F_{i,i+1}$, the second for $P_{i,i+1}$, both substituted), eliminates every wall "
        "force: the combination on the left grows by exactly the weight of each grain, "
        "whatever the walls carry. $M_i$ is the filled mass.",
        S_(P[i] * _cos(i), st.F[i] * (1 + _sin(i))),
        _invariant_value(),
        where=[
            Definition(st.Mtot, sum_m),
            Definition(P[i], p_i, shown=False),
            Definition(st.F[i], f_i, shown=False),
            Definition(P[-1], P0, shown=False),
        ],
    )


def _paper_bound() -> tuple[float, float, float]:
    """The bound at the bottom of Fig. 4's column (paper cones, ``F_{-1,0} = 0``) and the slope."""
    a = sp.pi * sp.Rational(int(FIG4.alpha_deg), 180)
    vals = {
        st.Mtot: sp.Rational(FIG4.grains) * sp.nsimplify(FIG4.mass),
        g: 1, P0: sp.nsimplify(FIG4.overweight), st.mu_max: sp.nsimplify(ENVELOPE.mu_max),
        alpha[i]: a, alpha[-1]: a,
    }  # fmt: skip
    bound = st.column_bound(i, sp.Integer(0)).xreplace(vals)
    slope = (1 / (sp.cos(a) + st.mu_max * (1 + sp.sin(a)))).xreplace(vals)
    sat = FIG4.mass / (2 * FIG4.sigma * (sp.sin(a) - sp.nsimplify(FIG4.mu0) * sp.cos(a)))
    return float(bound), float(slope), float(sat)


def _bound(make: StepMaker) -> Step:
    f_i = (_invariant_value() - P[i] * _cos(i)) / (1 + _sin(i))
    den = S_(_cos(i), st.mu_max * (1 + _sin(i)))
    bval, slope, sat = _paper_bound()
    return make(
        "column-bound",
        "Coulomb's bound: no saturation",
        "With the first integral, $P_{i,i+1}$ exceeds the bound $B_i$ by a multiple of "
        "$\\mu_{\\max}P_{i,i+1}-F_{i,i+1}\\ge0$ (first line), so $P_{i,i+1}\\ge B_i$ for every "
        "admissible configuration; $F_{-1,0}\\ge0$ with the paper's friction senses, "
        "$F_{-1,0}\\ge-\\mu_{\\max}P_0$ with full cones. $B_i$ grows linearly with the filled "
        "mass (second line): \\textbf{within this model, with the moment balance of rigid "
        "grains without rolling resistance, the contact force cannot saturate}. What does the "
        "work is the model's contact law and geometry: point contacts between circular grains, "
        "no rolling resistance, exactly one wall contact and two neighbour contacts per grain, "
        "and no friction from front and back plates (which real quasi-2D cells have). For "
        "Fig.~4's column ($\\alpha=45^\\circ$, "
        f"$\\mu_{{\\max}}={ENVELOPE.mu_max:g}$, $P_0={FIG4.overweight:g}$\\,g, "
        f"{FIG4.grains} grains of {FIG4.mass:g}\\,g) the bound at the bottom contact is "
        f"{bval:.2f}\\,g, growing by {slope:.4f}\\,g per gram filled, against the "
        f"$\\mu$-model's saturation {sat:.2f}\\,g. The linear programmes of "
        "\\texttt{mumodel envelope --torque} attain $B_i$ from the contact $(2,3)$ down.",
        P[i] - B[i],
        M_(1 + _sin(i), S_(st.mu_max * P[i], -st.F[i])) / den,
        extra=((sp.Limit(B[i] / st.Mtot, st.Mtot, sp.oo), g / den),),
        where=[
            Definition(B[i], _invariant_value() / den),
            Definition(st.F[i], f_i, shown=False),
        ],
    )


def _flat_thresholds() -> dict[str, float]:
    """The smallest R admitting a column flat at the mu-model's saturation, per cone type."""
    sat = saturation(FIG4)
    return {
        cones: saturation_threshold(
            sat,
            mass=FIG4.mass,
            alpha_deg=FIG4.alpha_deg,
            mu_max=ENVELOPE.mu_max,
            sigma_max=ENVELOPE.sigma_max,
            cones=cones,
        )
        for cones in ("paper", "coulomb")
    }


def _rolling_saturation(make: StepMaker) -> Step:
    flat = _flat_thresholds()
    a = sp.pi * sp.nsimplify(FIG4.alpha_deg) / 180
    at_fig4 = {
        sigma_s: sp.nsimplify(FIG4.sigma),
        vt_s: vartheta_of(sp.nsimplify(FIG4.mu0), a),
    }
    r_star = sigma_s * vt_s / S_(1, vt_s)  # the third line, evaluated for the prose
    r_fig4 = float(sp.N(plain(r_star).xreplace(at_fig4), 20))
    uniform = {
        P[i - 1]: P[i], st.F[i - 1]: st.F[i], alpha[i - 1]: alpha[i], st.C[i - 1]: st.C[i],
    }  # fmt: skip
    _, v, t = st.balance_of_grain(i, rolling=True)
    w_i = linear_root(v.xreplace(uniform), st.W[i])
    cw = linear_root(t.xreplace(uniform), st.Cw[i])
    return make(
        "rolling-saturation",
        "Saturation needs rolling resistance",
        "In a saturated column every grain is alike ($P_{i-1,i}=P_{i,i+1}$, "
        "$F_{i-1,i}=F_{i,i+1}$, $C_{i-1,i}=C_{i,i+1}$, equal angles): the vertical balance "
        "gives $W_i=m_ig$ (first line) and the moment balance then needs the couples to carry "
        "the weight's torque (second line), so no saturated state exists at $R=0$. With "
        "$|C|\\le RP_\\infty$, $|C^{w}|\\le RN_\\infty$ the couples of a given state suffice "
        "when $R\\ge m g/(2P_\\infty+N_\\infty)$. For the $\\mu$-model's own saturated state "
        "($F=\\mu P$, $W=\\sigma N$: $P_\\infty=mg/(2\\sigma\\vartheta)$, $N_\\infty=mg/\\sigma$) "
        f"this is $R^*$ of the third line, {r_fig4:.4f} for Fig.~4's packing ($\\sigma="
        f"{FIG4.sigma:g}$, $\\mu={FIG4.mu0:g}$, $\\alpha={FIG4.alpha_deg:g}^\\circ$). "
        "$R^*$ is what that particular state needs, not what "
        "saturation needs: with $F$ and $W$ free in their cones a column flat at the same "
        f"$P_\\infty$ is admissible from a smaller $R$ ({flat['paper']:.4f} with the paper's "
        f"senses, {flat['coulomb']:.4f} with full cones; "
        "\\texttt{mumodel.numeric.rolling.saturation\\_threshold}, a linear programme), and "
        "any $R>0$ levels the minimum off in deep columns.",
        st.W[i],
        m[i] * g,
        extra=(
            (S_(2 * st.C[i], st.Cw[i]), m[i] * g),
            (R_star, r_star),
        ),
        where=[
            Definition(st.W[i], w_i, shown=False),
            Definition(st.Cw[i], cw, shown=False),
            Definition(R_star, m_s * g / S_(2 * P_inf, N_inf)),
            Definition(P_inf, m_s * g / (2 * sigma_s * vt_s)),
            Definition(N_inf, m_s * g / sigma_s),
        ],
    )


def _torque_recursion(make: StepMaker) -> Step:
    sol = st.torque_step(i)
    a = alpha[i]
    return make(
        "torque-recursion",
        "The torque-consistent $\\mu$-model",
        "Given the wall mobilisation $W_i=\\sigma_iN_i$ and the top contact ($P_0$ and "
        "$F_{-1,0}$), the three balances of grain $i$ are linear in $N_i$, $F_{i,i+1}$, "
        "$P_{i,i+1}$ with determinant $D_i\\cos\\alpha_{i,i+1}>0$: the moment balance fixes "
        "the contact friction. The third line is the first integral "
        "\\eqref{eq:column-invariant} grain by grain. The implied friction coefficient is "
        "$\\mu_{i,i+1}=F_{i,i+1}/P_{i,i+1}$ (\\texttt{mumodel solve --torque}).",
        N[i],
        S_(
            m[i] * g * sp.sin(a),
            P[i - 1] * sp.sin(beta[i]),
            -M_(st.F[i - 1], S_(1, sp.cos(beta[i]))),
        )
        / D[i],
        extra=(
            (st.F[i], S_(st.F[i - 1], sigma[i] * N[i])),
            (
                P[i],
                S_(
                    m[i] * g,
                    P[i - 1] * _cos(i - 1),
                    st.F[i - 1] * S_(1, _sin(i - 1)),
                    -st.F[i] * S_(1, _sin(i)),
                )
                / _cos(i),
            ),
        ),
        where=[
            Definition(D[i], S_(_cos(i), sigma[i] * S_(1, _sin(i)))),
            Definition(beta[i], S_(alpha[i - 1], alpha[i])),
            Definition(N[i], sol[N[i]], shown=False),
            Definition(st.F[i], sol[st.F[i]], shown=False),
            Definition(P[i], sol[P[i]], shown=False),
        ],
    )


def _tau_i(j: sp.Expr) -> sp.Expr:
    return M_(S_(1, _sin(j)), S_(_cos(j - 1), -sigma[j] * S_(1, _sin(j - 1)))) / M_(
        S_(1, _sin(j - 1)), S_(_cos(j), sigma[j] * S_(1, _sin(j)))
    )


def _scalar_closed(idx: sp.Expr) -> sp.Expr:
    return sp.Sum(u_r[k] * sp.Product(t_r[n], (n, k + 1, idx)), (k, 0, idx)) + P0 * sp.Product(
        t_r[n], (n, 0, idx)
    )


def _induction_step(closed: sp.Expr, recursion: sp.Expr) -> sp.Expr:
    """``closed(i) - recursion`` with the last terms of the sums and products of
    ``closed(i)`` peeled off, over a common denominator with the sums and products as
    independent variables (0 proves the step)."""
    peeled = shifted_down(closed, i)
    if peeled is None:  # pragma: no cover - the limits of these closed forms are peeled
        raise VerificationError(f"the limits of {closed} cannot be peeled")
    flat, back = opaque(normal_form(peeled - recursion))
    return back(sp.cancel(flat))


def _scalar_induction() -> sp.Expr:
    """``closed(i) - (tau_i closed(i-1) + u_i)`` after peeling (as for the paper's Eq. 4)."""
    return _induction_step(_scalar_closed(i), t_r[i] * _scalar_closed(i - 1) + u_r[i])


def _scalar(make: StepMaker) -> Step:
    sol = st.torque_step(i)
    f_prev = (J[i - 1] - P[i - 1] * _cos(i - 1)) / (1 + _sin(i - 1))
    p_i = sp.factor(sp.cancel(sol[P[i]].xreplace({st.F[i - 1]: f_prev})))
    u_i = sp.factor(sp.cancel(p_i.xreplace({P[i - 1]: 0})))
    closed = S_(
        sp.Sum(u_r[k] * sp.Product(t_r[n], (n, k + 1, i)), (k, 0, i)),
        P0 * sp.Product(t_r[n], (n, 0, i)),
    )
    residual = _scalar_induction()
    if residual != 0:
        raise VerificationError(f"step 'torque-scalar': induction residual {residual}")
    c_plain = _plain(closed)
    for top in range(UNROLLED):
        x = P0
        for j in range(top + 1):
            x = t_r[j] * x + u_r[j]
        if sp.expand(c_plain.xreplace({i: top}).doit() - x) != 0:
            raise VerificationError(f"step 'torque-scalar': written out for {top + 1} grains")
    chk = Check(
        "induction + unrolled recursion",
        "induction step (last term of the sum and last factor of the products peeled off) "
        "reduces to 0; equal to the recursion written out with distinct symbols for 1 to "
        f"{UNROLLED} grains",
    )
    return make(
        "torque-scalar",
        "Closed form of the torque-consistent forces",
        "Eliminating $F_{i-1,i}$ with the first integral $J_{i-1}$ (the right side of "
        "\\eqref{eq:column-invariant} for contact $i-1$, with $J_{-1}=P_0\\cos\\alpha_{-1,0}+"
        "F_{-1,0}(1+\\sin\\alpha_{-1,0})$) leaves a scalar first-order linear recursion (first "
        "line; $u_i$ collects the terms without $P_{i-1,i}$, linear in $m_i$ and $J_{i-1}$); "
        "its solution has the structure of the paper's Eq.~(4) with the factors "
        "$\\kappa_n$ (second line). For a general profile nothing simpler exists: the ordered "
        "products of $\\kappa_n$ are the general solution of a first-order linear recursion "
        "with variable coefficients.",
        P[i],
        S_(M_(t_r[i], P[i - 1]), u_r[i]),
        extra=((P[i], closed),),
        extra_checks=(chk,),
        where=[
            Definition(t_r[i], _tau_i(i)),
            Definition(u_r[i], u_i, shown=False),
            Definition(P[i], p_i, shown=False),
        ],
    )


def _homogeneous(make: StepMaker) -> Step:
    a, s = alpha_s, sigma_s
    amat, _ = st.torque_transfer(i)
    hom = amat.xreplace({alpha[i]: a, alpha[i - 1]: a, sigma[i]: s})
    lhs = sp.MatMul(
        sp.MatAdd(sp.MatrixSymbol("A", 2, 2), -sp.Identity(2), evaluate=False),
        sp.ImmutableMatrix([1, sp.tan(a)]),
        evaluate=False,
    )
    return make(
        "torque-homogeneous",
        "Homogeneous column: the implied friction tends to $\\tan\\alpha$",
        "For constant $\\alpha$ and $\\sigma_i=\\sigma$ the transfer matrix $A$ of "
        "$(P_{i,i+1},F_{i,i+1})$ has the eigenvalue 1 with eigenvector $(1,\\tan\\alpha)$ "
        "(first line; the first integral is its left eigenvector) and the eigenvalue "
        "$\\kappa$ of the second line, $|\\kappa|<1$. Deep in the column the forces grow along "
        "that eigenvector, linearly with the filled mass, and the implied friction "
        "$F/P\\to\\tan\\alpha$: every Coulomb bound $\\mu_{\\max}<\\tan\\alpha$ fails at a "
        "finite depth (\\texttt{mumodel solve --torque --mu-max}). With the paper's "
        "$\\zeta=(1+\\sin\\alpha)/\\cos\\alpha$ the decay factor is $(1-\\sigma\\zeta)/"
        "(1+\\sigma\\zeta)$.",
        lhs,
        sp.ImmutableMatrix([0, 0]),
        extra=((t_r[i], S_(1, -s * zeta_s) / S_(1, s * zeta_s)),),
        where=[
            Definition(sp.MatrixSymbol("A", 2, 2), sp.ImmutableMatrix(hom), shown=False),
            Definition(
                t_r[i], _tau_i(i).xreplace({alpha[i]: a, alpha[i - 1]: a, sigma[i]: s}), shown=False
            ),
            Definition(zeta_s, S_(1, sp.sin(a)) / sp.cos(a)),
        ],
        angles=(a,),
    )


def statics_section(make: StepMaker) -> StaticsSection:
    """The verified steps of the full static problem, with the section's title and intro.

    ``make`` is the derivation's step maker (``Derivation._step``).
    """
    builders: list[Callable[[StepMaker], Step]] = [
        _balance,
        _mu_model,
        _count,
        _column_moment,
        _column_vertical,
        _invariant,
        _bound,
        _couple,
        _rolling,
        _rolling_saturation,
        _torque_recursion,
        _scalar,
        _homogeneous,
    ]
    return StaticsSection(TITLE, LABEL, INTRO, [b(make) for b in builders])


def build_statics() -> list[Step]:
    """The steps of the section, each verified like every other step of the derivation."""
    return statics_section(verified_step).steps


SECTION = Section("statics", TITLE, LABEL, INTRO, (build_statics,))
