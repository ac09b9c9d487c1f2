"""The mu-model derivation as an object with an explicit ``form`` step.

>>> from mumodel.symbolic import derive
>>> dv = derive()
>>> dv.step("closed-form").check.method
'induction + unrolled recursion'
>>> dv.results["saturation"]
g*m/(2*mu_w*(-mu*cos(alpha) + sin(alpha)))

Before :meth:`Derivation.form` is called the results are not available:

>>> Derivation().results
Traceback (most recent call last):
...
mumodel.symbolic.derivation.NotFormedError: call Derivation.form() first
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

import sympy as sp
from mumodel.symbolic import contact as c
from mumodel.symbolic import continuum as cont
from mumodel.symbolic import homogeneous as hom
from mumodel.symbolic.checks import Check, Domain, VerificationError, verify_equal
from mumodel.symbolic.closed_form import closed_P, induction_residual, unrolled_agreement
from mumodel.symbolic.equilibrium import force_balance, moment_balance, third_law_residual
from mumodel.symbolic.recursion import (
    Q,
    eta,
    recursion_eta_form,
    recursion_p_form,
    recursion_p_form_named,
    theta,
    vartheta,
    wall_force,
)
from mumodel.symbolic.steps import Step
from mumodel.symbolic.symbols import (
    P0,
    N,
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

__all__ = ["Derivation", "NotFormedError", "derive"]

UNROLLED_GRAINS = 6
"""The closed form is compared with the recursion unrolled for 1..UNROLLED_GRAINS grains."""

# admissible domain of the homogeneous symbols: 0 < mu < tan(alpha) needs alpha > 45 deg when
# mu can reach 1; the rational points use alpha = 2 atan(t), t in (1/20, 19/20).
HOMOGENEOUS_DOMAIN: Domain = {
    mu_s: (Fraction(1, 50), Fraction(1, 5)),
    mu_w: (Fraction(1, 50), Fraction(1, 2)),
}


class NotFormedError(RuntimeError):
    """A result of a :class:`Derivation` was read before :meth:`Derivation.form`."""


def _vt(j: sp.Expr) -> sp.Expr:
    return c.vartheta_of(mu[j], alpha[j])


def _th(j: sp.Expr) -> sp.Expr:
    return c.theta_of(mu[j], alpha[j])


def _homogeneous_defs() -> dict[sp.Symbol, sp.Expr]:
    return {
        hom.eta_sym: hom.eta_h,
        hom.vartheta_sym: hom.vartheta_h,
        cont.zeta_sym: cont.zeta_paper,
    }


class Derivation:
    """The ordered, verified steps of the mu-model derivation.

    Call :meth:`form` to run every step; each step's equation is verified before the step is
    stored, and a failing verification raises :class:`VerificationError` naming the step.

    Attributes
    ----------
    steps : list of Step
        The steps in document order (after :meth:`form`).
    results : dict
        Named results as SymPy expressions over the documented symbols of
        :mod:`mumodel.symbolic.symbols` (after :meth:`form`).
    """

    def __init__(self) -> None:
        self._steps: list[Step] | None = None
        self._results: dict[str, sp.Expr] | None = None

    # -- read-only results -------------------------------------------------------------
    @property
    def steps(self) -> list[Step]:
        if self._steps is None:
            raise NotFormedError("call Derivation.form() first")
        return list(self._steps)

    @property
    def results(self) -> dict[str, sp.Expr]:
        if self._results is None:
            raise NotFormedError("call Derivation.form() first")
        return dict(self._results)

    def step(self, key: str) -> Step:
        """The step with identifier ``key``."""
        for s in self.steps:
            if s.key == key:
                return s
        raise KeyError(key)

    def _repr_latex_(self) -> str:
        if self._steps is None:
            return r"$\text{Derivation (not formed)}$"
        return "\n".join(s._repr_latex_() for s in self._steps)

    # -- forming -------------------------------------------------------------------------
    def form(self) -> Derivation:
        """Run and verify every step (idempotent). Returns ``self``."""
        if self._steps is not None:
            return self
        steps: list[Step] = []
        builders: list[Callable[[], Step | list[Step]]] = [
            self._balance,
            self._third_law,
            self._moment,
            self._wall_force,
            self._recursion,
            self._eta,
            self._recursion_eta,
            self._closed_form,
            self._one_grain,
            self._homogeneous,
            self._continuum,
            self._janssen,
            self._limits,
        ]
        for build in builders:
            out = build()
            steps.extend(out if isinstance(out, list) else [out])
        self._steps = steps
        self._results = self._collect()
        return self

    @staticmethod
    def _step(
        key: str,
        title: str,
        statement: str,
        lhs: sp.Expr,
        rhs: sp.Expr,
        *,
        paper: str = "",
        check: Check | None = None,
        **verify_kw: object,
    ) -> Step:
        try:
            chk = check if check is not None else verify_equal(lhs, rhs, **verify_kw)  # type: ignore[arg-type]
        except VerificationError as exc:
            raise VerificationError(f"step {key!r} ({title}) failed verification: {exc}") from exc
        return Step(key, title, statement, lhs, rhs, chk, paper)

    # -- the steps ---------------------------------------------------------------------
    def _balance(self) -> list[Step]:
        horizontal, vertical = force_balance(i)
        printed_h = N[i] - P[i - 1] * _vt(i - 1) - P[i] * _vt(i)
        printed_v = -m[i] * g + sigma[i] * N[i] - P[i - 1] * _th(i - 1) + P[i] * _th(i)
        return [
            self._step(
                "balance-horizontal",
                "Horizontal force balance",
                "Summing the horizontal components of the seven forces on grain $i$ "
                "(weight, wall normal and friction, normal and friction forces of the two "
                "grain contacts) gives the first line of eq. (2).",
                horizontal,
                printed_h,
                paper="eq2",
            ),
            self._step(
                "balance-vertical",
                "Vertical force balance",
                "The vertical components give the second line of eq. (2).",
                vertical,
                printed_v,
                paper="eq2",
            ),
        ]

    def _third_law(self) -> Step:
        force, point = third_law_residual(i)
        total = force.norm() ** 2 + point.norm() ** 2
        return self._step(
            "third-law",
            "Action and reaction at a contact",
            "With the frame of grain $i+1$ mirrored ($x\\to-x$, grains alternate walls), the "
            "forces that grains $i$ and $i+1$ exert on each other cancel and act at the same "
            "point; the squared norm of the residual force plus that of the residual "
            "position vanishes.",
            sp.simplify(total),
            sp.Integer(0),
        )

    def _moment(self) -> Step:
        tau = moment_balance(i)
        expected = mu[i] * P[i] - mu[i - 1] * P[i - 1] - sigma[i] * N[i]
        return self._step(
            "moment",
            "Moment balance (omitted by the paper)",
            "Normal forces pass through the centre, so the torque about the centre, divided "
            "by the radius $r$, comes from the three friction forces alone. The paper omits "
            "this equation; its solution does not satisfy it in general.",
            tau,
            expected,
        )

    def _wall_force(self) -> Step:
        return self._step(
            "wall-force",
            "Elimination of the wall force",
            "The horizontal balance gives the wall force $N_i$.",
            N[i],
            wall_force(i),
            check=verify_equal(wall_force(i), P[i - 1] * _vt(i - 1) + P[i] * _vt(i)),
        )

    def _recursion(self) -> Step:
        return self._step(
            "recursion",
            "First-order recursion",
            "Substituting $N_i$ into the vertical balance and solving for $P_{i,i+1}$ gives a "
            "first-order recursion, finite also where $\\tan\\alpha=\\mu$.",
            P[i],
            recursion_p_form_named(i),
            check=verify_equal(recursion_p_form(i), recursion_p_form_named(i)),
        )

    def _eta(self) -> Step:
        a, u = sp.Symbol("alpha", positive=True), sp.Symbol("mu", positive=True)
        return self._step(
            "eta",
            "The ratio eta",
            "For $\\mu<\\tan\\alpha$ the ratio of $\\theta$ to $\\vartheta$ is the "
            "paper's $\\eta$.",
            c.theta_of(u, a) / c.vartheta_of(u, a),
            c.eta_of(u, a),
            paper="eq3",
            angles=(a,),
            domain={u: (Fraction(1, 50), Fraction(1, 10))},
        )

    def _recursion_eta(self) -> Step:
        # P-recursion with theta = eta * vartheta and Q = vartheta * P, contact functions abstract
        p_form = (m[i] * g + P[i - 1] * (theta[i - 1] - sigma[i] * vartheta[i - 1])) / (
            theta[i] + sigma[i] * vartheta[i]
        )
        q_from_p = (vartheta[i] * p_form).subs(
            {
                P[i - 1]: Q[i - 1] / vartheta[i - 1],
                theta[i]: eta[i] * vartheta[i],
                theta[i - 1]: eta[i - 1] * vartheta[i - 1],
            }
        )
        return self._step(
            "recursion-eta",
            "Recursion for Q",
            "With $Q_i=\\vartheta_{i,i+1}P_{i,i+1}$ and $\\theta=\\eta\\vartheta$ the recursion "
            "becomes linear with the factor of the paper's product $T$.",
            Q[i],
            recursion_eta_form(i),
            check=verify_equal(q_from_p, recursion_eta_form(i)),
        )

    def _closed_form(self) -> Step:
        residual = induction_residual()
        if residual != 0:
            raise VerificationError(f"step 'closed-form' failed: induction residual {residual}")
        for grains in range(1, UNROLLED_GRAINS + 1):
            diff = unrolled_agreement(grains)
            if diff != 0:
                raise VerificationError(
                    f"step 'closed-form' failed: unrolled recursion for {grains} grains differs"
                )
        chk = Check(
            "induction + unrolled recursion",
            "induction step for general $i$ reduced to 0 by simplification after peeling the "
            "last term of the sum and the last factor of the products; exact agreement with "
            f"the recursion unrolled for 1 to {UNROLLED_GRAINS} grains with distinct symbols "
            "for every contact",
        )
        return self._step(
            "closed-form",
            "Closed form of the contact forces",
            "Unrolling the recursion from the top contact, whose normal force is the "
            "overweight $P_0$, gives the paper's eq. (3).",
            P[i],
            closed_P(i),
            paper="eq3",
            check=chk,
        )

    def _one_grain(self) -> Step:
        closed0 = closed_P(sp.Integer(0)).doit()
        defs = {
            eta[0]: _th(0) / _vt(0),
            eta[-1]: _th(-1) / _vt(-1),
            vartheta[0]: _vt(0),
            vartheta[-1]: _vt(-1),
        }
        recursion0 = recursion_p_form_named(sp.Integer(0)).subs(P[-1], P0)
        return self._step(
            "one-grain",
            "A single grain",
            "For one grain eq. (3) reduces to the recursion's first step.",
            closed0.xreplace(defs),
            recursion0,
            angles=(alpha[0], alpha[-1]),
            domain={
                mu[0]: (Fraction(1, 50), Fraction(1, 10)),
                mu[-1]: (Fraction(1, 50), Fraction(1, 10)),
            },
        )

    def _homogeneous(self) -> list[Step]:
        e, vt = hom.eta_sym, hom.vartheta_sym
        p_h = hom.P_homogeneous(i)
        q_rec = hom.source_h() + hom.decay_per_grain() * vt * hom.P_homogeneous(i - 1)
        steps = [
            self._step(
                "homogeneous",
                "Homogeneous packing: exact discrete solution",
                "With $\\mu_{i,i+1}=\\mu$, $\\sigma_i=\\mu_w$, $\\alpha_{i,i+1}=\\alpha$, "
                "$m_i=m$ and a top contact like the others, the recursion has constant "
                "coefficients. The expression below satisfies it for every $i$ "
                "(checked) and equals $P_0$ at $i=-1$.",
                P[i],
                p_h,
                check=verify_equal(vt * p_h, q_rec),
            ),
            self._step(
                "saturation",
                "Saturation",
                "For $\\mu_w>0$ the factor $t$ lies in $(0,1)$ and the forces saturate at the "
                "fixed point of the recursion.",
                sp.Symbol("P_infty"),
                hom.P_saturation(),
                check=verify_equal(
                    vt * hom.P_saturation(),
                    hom.source_h() + hom.decay_per_grain() * vt * hom.P_saturation(),
                ),
            ),
            self._step(
                "decay",
                "Decay per grain",
                "The distance to saturation shrinks by the factor $t$ per grain.",
                (hom.P_homogeneous(i + 1) - hom.P_saturation())
                / (hom.P_homogeneous(i) - hom.P_saturation()),
                hom.decay_per_grain(),
            ),
        ]
        del e
        return steps

    def _continuum(self) -> list[Step]:
        e, vt, z = hom.eta_sym, hom.vartheta_sym, cont.zeta_sym
        grains_to_depth = h * z / d
        t = hom.decay_per_grain()
        lam_d = cont.lambda_depth()
        lam_p = cont.lambda_paper()
        x = sp.Symbol("x", positive=True)
        ratio = (rho * g * lam_p).subs(rho, m_s * z / d) / hom.P_saturation()
        series = sp.series(ratio.subs(mu_w, x * e), x, 0, 2).removeO()
        return [
            self._step(
                "zeta",
                "Geometry: zeta",
                "Grains of diameter $D$ touching both walls fill a chute of width "
                "$d=D(1+\\sin\\alpha)$ and are $D\\cos\\alpha$ apart in height, so $i$ grains "
                "fill the depth $h=i\\,d/\\zeta$.",
                cont.zeta_geometry(),
                cont.zeta_paper,
                paper="lambda",
            ),
            self._step(
                "lambda-depth",
                "Decay length in real depth",
                "Writing $t^{\\,i}=e^{-h/\\lambda_h}$ with $i=h\\zeta/d$ defines the decay "
                "length in depth.",
                sp.expand_log(grains_to_depth * sp.log(t), force=True),
                sp.expand_log(-h / lam_d, force=True),
            ),
            self._step(
                "P-depth",
                "Continuum profile in real depth",
                "At the depth $h=(i+1)d/\\zeta$ of contact $i$ the exact discrete solution "
                "without overweight reads as the Janssen form with $\\lambda_h$ and the "
                "saturation value $P_\\infty$ (exact at every contact).",
                hom.P_homogeneous(i).subs(P0, 0),
                (hom.P_saturation() * (1 - sp.exp(-h / lam_d))).subs(h, (i + 1) * d / z),
                domain={mu_w: (Fraction(1, 50), Fraction(1, 2)), e: (Fraction(1), Fraction(5))},
            ),
            self._step(
                "lambda-paper",
                "The paper's lambda",
                "The paper's $\\lambda$ (eq. lambda) is $\\lambda_h$ divided by "
                "$\\vartheta(\\eta+\\mu_w)$: it is a length in the effective height "
                "$\\tilde h$, not in $h$.",
                lam_p,
                lam_d / (vt * (e + mu_w)),
                paper="lambda",
            ),
            self._step(
                "htilde-consistent",
                "Effective height consistent with the discrete solution",
                "Exponents agree, $\\tilde h/\\lambda=h/\\lambda_h$, when "
                "$\\tilde h=h/(\\vartheta(\\eta+\\mu_w))$; the printed "
                "$\\tilde h=h\\vartheta(\\mu_w+\\eta)$ gives $\\tilde h/\\lambda="
                "(\\vartheta(\\eta+\\mu_w))^2 h/\\lambda_h$ instead.",
                cont.htilde_consistent() / lam_p,
                h / lam_d,
                paper="lambda",
            ),
            self._step(
                "htilde-printed",
                "Exponent with the printed effective height",
                "The exponent that the printed effective height gives.",
                cont.htilde_paper() / lam_p,
                (vt * (e + mu_w)) ** 2 * h / lam_d,
                paper="lambda",
            ),
            self._step(
                "slope",
                "Initial slope",
                "With the consistent $\\tilde h$ and $\\rho=m\\zeta/d$ the slope of eq. (ph) at "
                "the top equals the first contact force per grain height, "
                "$P_{0,1}\\zeta/d=m g\\zeta/(d\\,\\vartheta(\\eta+\\mu_w))$.",
                sp.diff(
                    cont.P_continuum_paper(cont.htilde_consistent(), lam_p).subs(rho, m_s * z / d),
                    h,
                ).subs(h, 0),
                hom.P_homogeneous(sp.Integer(0)).subs(P0, 0) * z / d,
            ),
            self._step(
                "saturation-ratio",
                "Saturation of eq. (ph) against the exact saturation",
                "The saturation $\\rho g\\lambda$ of eq. (ph) equals the exact $P_\\infty$ "
                "only to leading order in $x=\\mu_w/\\eta$: their ratio is $1-x+O(x^2)$.",
                series,
                1 - x,
            ),
        ]

    def _janssen(self) -> list[Step]:
        e, vt, z = hom.eta_sym, hom.vartheta_sym, cont.zeta_sym
        printed = vt * z / 2 * (e / mu_w + 1) * sp.log((e / mu_w + 1) / (e / mu_w - 1))
        dom = {mu_w: (Fraction(1, 50), Fraction(1, 2)), e: (Fraction(1), Fraction(5))}
        return [
            self._step(
                "kJ-paper",
                "Janssen coefficient (paper)",
                "Comparing the paper's $\\lambda$ with the slab Janssen length "
                "$d/(2\\mu_w k_J)$ (eq. myjanss) gives eq. (kj).",
                cont.kJ_paper(),
                printed,
                paper="kj",
                domain=dom,
            ),
            self._step(
                "kJ-depth",
                "Janssen coefficient (depth-based)",
                "Comparing instead the decay length in real depth, $\\lambda_h$, with "
                "$d/(2\\mu_w k_J)$.",
                cont.kJ_depth(),
                z * cont.log_ratio() / (2 * mu_w),
                domain=dom,
            ),
        ]

    def _limits(self) -> list[Step]:
        smooth = recursion_p_form_named(i).subs(sigma[i], 0)
        at_tan = {mu[i]: sp.tan(alpha[i]), mu[i - 1]: sp.tan(alpha[i - 1])}
        ta = recursion_p_form_named(i).subs(at_tan)
        cos_h = sp.cos(alpha_s)
        theta_tan = c.theta_of(sp.tan(alpha_s), alpha_s)
        return [
            self._step(
                "smooth-walls",
                "Smooth walls: Pascal's law",
                "With $\\sigma_i=0$ the vertical load $\\theta_{i,i+1}P_{i,i+1}$ grows by the "
                "weight of each grain: the whole weight reaches the bottom (Pascal's law).",
                _th(i) * smooth,
                m[i] * g + _th(i - 1) * P[i - 1],
            ),
            self._step(
                "tan-alpha-mu",
                "Grains that do not lean on the wall",
                "At $\\mu_{i,i+1}=\\tan\\alpha_{i,i+1}$ one has $\\vartheta=0$ (no wall force) and "
                "$\\theta=1/\\cos\\alpha$, and the recursion adds $m_i g\\cos\\alpha_{i,i+1}$ "
                "per grain (for equal angles).",
                ta,
                (m[i] * g + P[i - 1] / sp.cos(alpha[i - 1])) * sp.cos(alpha[i]),
                angles=(alpha[i], alpha[i - 1]),
            ),
            self._step(
                "ph1",
                "Homogeneous column at tan alpha = mu (eq. ph1)",
                "Hence, without overweight, $P=\\rho g h\\cos\\alpha$ at the depth "
                "$h=(i+1)D\\cos\\alpha$ with $\\rho=m/(D\\cos\\alpha)$: eq. (ph1).",
                (i + 1) * m_s * g / theta_tan,
                rho * g * h * cos_h,
                check=verify_equal(
                    (i + 1) * m_s * g / theta_tan,
                    (rho * g * h * cos_h).subs(
                        {rho: m_s / (sp.Symbol("D") * cos_h), h: (i + 1) * sp.Symbol("D") * cos_h}
                    ),
                    angles=(alpha_s,),
                ),
                paper="ph1",
            ),
        ]

    def _collect(self) -> dict[str, sp.Expr]:
        defs = _homogeneous_defs()
        return {
            "vartheta": hom.vartheta_h,
            "theta": hom.theta_h,
            "eta": hom.eta_h,
            "zeta": cont.zeta_paper,
            "recursion": recursion_p_form_named(i),
            "P": closed_P(i),
            "saturation": hom.P_saturation().xreplace(defs),
            "decay": hom.decay_per_grain().xreplace(defs),
            "lambda": cont.lambda_paper().xreplace(defs),
            "lambda_depth": cont.lambda_depth().xreplace(defs),
            "htilde": cont.htilde_consistent().xreplace(defs),
            "htilde_printed": cont.htilde_paper().xreplace(defs),
            "kJ": cont.kJ_paper().xreplace(defs),
            "kJ_depth": cont.kJ_depth().xreplace(defs),
            "moment": moment_balance(i),
        }


_CACHE: Derivation | None = None


def derive() -> Derivation:
    """The formed derivation (formed once per process and cached)."""
    global _CACHE
    if _CACHE is None:
        _CACHE = Derivation().form()
    return _CACHE


__all__ += ["HOMOGENEOUS_DOMAIN", "mu_s"]
