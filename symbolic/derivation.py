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

Every displayed line of every step is verified before the step is constructed: the line's
abstract symbols are replaced by their definitions (:class:`~mumodel.symbolic.steps.Definition`,
shown ones are displayed with the step, hidden ones refer to earlier steps) and the two sides are
compared by :func:`~mumodel.symbolic.checks.verify_equal`; a line whose left side is a limit is
checked as a limit, a right side with an ``O(...)`` term as a series.  Paper equations are cited
by their printed number: the source labels janss, eq1, eq2, eq3, ph, lambda, ph1, myjanss, kj,
mui, mu0, mui1 are the printed Eqs. (1) to (12).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from fractions import Fraction
from typing import Any

import sympy as sp

from mumodel.symbolic import contact as c
from mumodel.symbolic import continuum as cont
from mumodel.symbolic import homogeneous as hom
from mumodel.symbolic.checks import Check, Domain, VerificationError, verify_equal
from mumodel.symbolic.closed_form import (
    closed_P,
    induction_residual,
    peel_product,
    peel_sum,
    unrolled_agreement,
)
from mumodel.symbolic.equilibrium import (
    force_balance,
    grain_forces,
    moment_balance,
    third_law_residual,
)
from mumodel.symbolic.latex.nodes import OrderedProduct, OrderedSum
from mumodel.symbolic.recursion import (
    Q,
    eta,
    recursion_eta_form,
    recursion_p_form,
    recursion_p_form_named,
    theta,
    transfer,
    vartheta,
    wall_force,
)
from mumodel.symbolic.statics_steps import statics_section
from mumodel.symbolic.steps import Definition, Step, expand_definitions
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
    k,
    m,
    m_s,
    mu,
    mu_s,
    mu_w,
    n,
    r,
    rho,
    sigma,
)

__all__ = ["PAPER_NUMBERS", "Derivation", "NotFormedError", "derive"]

UNROLLED_GRAINS = 6
"""The closed form is compared with the recursion unrolled for 1..UNROLLED_GRAINS grains."""

# admissible domain of the homogeneous symbols: 0 < mu < tan(alpha) needs alpha > 45 deg when
# mu can reach 1; the rational points use alpha = 2 atan(t), t in (1/20, 19/20).
HOMOGENEOUS_DOMAIN: Domain = {
    mu_s: (Fraction(1, 50), Fraction(1, 5)),
    mu_w: (Fraction(1, 50), Fraction(1, 2)),
}

PAPER_NUMBERS = {
    "janss": 1,
    "eq1": 2,
    "eq2": 3,
    "eq3": 4,
    "ph": 5,
    "lambda": 6,
    "ph1": 7,
    "myjanss": 8,
    "kj": 9,
    "mui": 10,
    "mu0": 11,
    "mui1": 12,
}
"""Printed equation number of each labelled equation of the paper (order of its source)."""

# display symbols (abstract; tied to their meaning by Definitions)
T = sp.Function("T")
"""The paper's product :math:`T_{i_1,i_2}` as an abstract function (see ``closed-form``)."""
t_c = sp.IndexedBase("t")
P_inf = sp.Symbol("P_infty", positive=True)
N_inf = sp.Symbol("N_infty", positive=True)
t_h = sp.Symbol("t", positive=True)
lam = sp.Symbol("lambda", positive=True)
lam_h = sp.Symbol("lambda_h", positive=True)
htilde = sp.Symbol("htilde", positive=True)
htilde_pr = sp.Symbol("htilde_printed", positive=True)
zeta_s = cont.zeta_sym
eta_s, vt_s, th_s = hom.eta_sym, hom.vartheta_sym, sp.Symbol("theta", positive=True)
D = sp.Symbol("D", positive=True)
x_s = sp.Symbol("x", positive=True)
h_i = sp.Symbol("h_i", positive=True)
k_J = sp.Symbol("k_J", positive=True)
k_Jh = sp.Symbol("k_J_depth", positive=True)
tau_i = sp.Symbol("tau_i", real=True)
F_x = sp.Symbol("F_x", real=True)
F_y = sp.Symbol("F_y", real=True)
P_fun = sp.Function("P")
P_printed = sp.Function("P_printed")
i1, i2 = sp.symbols("i_1 i_2", integer=True)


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


def _contact(*js: sp.Expr, shown: str = "") -> list[Definition]:
    """Definitions of vartheta and theta at contacts ``js``.

    ``shown`` names what is displayed at the first contact: ``"vartheta"``, ``"theta"``,
    ``"both"`` or nothing.
    """
    out = []
    for n_j, j in enumerate(js):
        first = n_j == 0
        vt_show = first and shown in ("vartheta", "both")
        th_show = first and shown in ("theta", "both")
        out.append(
            Definition(vartheta[j], S_(sp.sin(alpha[j]), -mu[j] * sp.cos(alpha[j])), vt_show)
        )
        out.append(Definition(theta[j], S_(sp.cos(alpha[j]), mu[j] * sp.sin(alpha[j])), th_show))
    return out


def _eta_defs(*js: sp.Expr) -> list[Definition]:
    return [Definition(eta[j], theta[j] / vartheta[j], shown=False) for j in js]


S_ = OrderedSum
M_ = OrderedProduct


def _explicit(expr: sp.Basic) -> sp.Basic:
    if isinstance(expr, sp.MatrixExpr):
        return sp.ImmutableMatrix(expr.as_explicit())
    if isinstance(expr, sp.MatrixBase):
        return sp.ImmutableMatrix(expr)
    return expr


_STRENGTH = ["identity", "rational points", "numeric (50 digits)"]


def _verify_pair(lhs: sp.Basic, rhs: sp.Basic, verify_kw: dict[str, Any]) -> Check:
    """Verify expanded ``lhs == rhs`` (componentwise for matrices, limits and series too)."""
    lhs, rhs = _explicit(lhs), _explicit(rhs)
    if isinstance(lhs, sp.MatrixBase):
        if not isinstance(rhs, sp.MatrixBase) or lhs.shape != rhs.shape:
            raise VerificationError("a matrix equals a matrix of the same shape only")
        checks = [_verify_pair(a, b, verify_kw) for a, b in zip(lhs, rhs, strict=True)]
        worst = max(checks, key=lambda ch: _STRENGTH.index(ch.method))
        return Check(worst.method, f"{worst.detail}, for each component")
    if rhs.has(sp.Order):
        (order,) = rhs.atoms(sp.Order)
        (var,) = order.variables
        power = sp.degree(order.expr, var)
        series = sp.series(lhs, var, 0, power).removeO()
        verify_equal(series, rhs.removeO(), **verify_kw)
        return Check(
            "series",
            f"series in ${sp.latex(var)}$ about 0 to order {power - 1}, coefficients equal",
        )
    return verify_equal(lhs, rhs, **verify_kw)


class Derivation:
    """The ordered, verified steps of the mu-model derivation.

    Call :meth:`form` to run every step; each displayed line is verified before its step is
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

    def latex(self, name: str) -> str:
        """LaTeX of the result ``name`` in the paper's notation.

        Examples
        --------
        >>> derive().latex("zeta")
        '\\\\frac{\\\\sin {\\\\alpha} + 1}{\\\\cos {\\\\alpha}}'
        """
        from mumodel.symbolic.latex.printer import paper_latex

        return paper_latex(self.results[name])

    def _repr_latex_(self) -> str:
        if self._steps is None:
            return r"$\text{Derivation (not formed)}$"
        return "\n".join(s._repr_latex_() for s in self._steps)

    # -- forming -------------------------------------------------------------------------
    def builders(self) -> list[Callable[[], Step | list[Step]]]:
        """The step builders in document order."""
        return [
            self._third_law,
            self._balance,
            self._moment,
            self._wall_force,
            self._recursion,
            self._eta,
            self._recursion_eta,
            self._closed_form,
            self._one_grain,
            self._induction,
            self._two_grains,
            self._homogeneous,
            self._continuum,
            self._janssen,
            self._limits,
            lambda: statics_section(self._step).steps,
        ]

    def form(self) -> Derivation:
        """Run and verify every step (idempotent). Returns ``self``."""
        if self._steps is not None:
            return self
        steps: list[Step] = []
        for build in self.builders():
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
        lhs: sp.Basic,
        rhs: sp.Basic,
        *,
        paper: str = "",
        check: Check | None = None,
        extra: Sequence[tuple[sp.Basic | None, sp.Basic]] = (),
        extra_checks: Sequence[Check | None] = (),
        where: Sequence[Definition] = (),
        **verify_kw: Any,
    ) -> Step:
        """Verify every displayed line, then construct the step.

        A line is verified after :func:`expand_definitions` with ``where``; a given ``check``
        (or entry of ``extra_checks``) replaces the verification of that line and must have been
        computed by the caller.  A ``None`` left side continues the chain of the line before:
        its right side is compared with the right side of that line.
        """
        where = tuple(where)
        given = list(extra_checks) + [None] * (len(extra) - len(extra_checks))
        lines = [
            (lhs, rhs, check),
            *((a, b, chk) for (a, b), chk in zip(extra, given, strict=True)),
        ]
        checks: list[Check] = []
        head: sp.Basic = lhs
        try:
            for number, (a, b, chk) in enumerate(lines, start=1):
                # a continuation line "= b" is checked against the right side before it
                head = a if a is not None else lines[number - 2][1]
                if chk is None:
                    # a series is compared as written: its O(...) term fixes the variable
                    defs = () if b.has(sp.Order) else where
                    try:
                        chk = _verify_pair(
                            expand_definitions(head, defs), expand_definitions(b, defs), verify_kw
                        )
                    except VerificationError as exc:
                        raise VerificationError(f"line {number}: {exc}") from exc
                    if head.has(sp.Limit):
                        chk = Check("limit", f"SymPy limit, then {chk.method} ({chk.detail})")
                    elif where and chk.method != "series":
                        chk = Check(chk.method, f"{chk.detail} after substituting the definitions")
                checks.append(chk)
        except VerificationError as exc:
            raise VerificationError(f"step {key!r} ({title}) failed verification: {exc}") from exc
        return Step(
            key,
            title,
            statement,
            lhs,
            rhs,
            checks[0],
            paper,
            extra=tuple(extra),
            extra_checks=tuple(checks[1:]),
            where=where,
        )

    @staticmethod
    def _require(
        key: str, display: sp.Basic, reference: sp.Basic, where: Sequence[Definition]
    ) -> None:
        """The displayed form, definitions substituted, is identically ``reference``."""
        diff = sp.simplify(sp.expand(expand_definitions(display, where) - reference))
        if diff != 0:
            raise VerificationError(
                f"step {key!r} failed verification: displayed form differs from the derived "
                f"one by {diff}"
            )

    # -- geometry and balances -------------------------------------------------------------
    def _third_law(self) -> Step:
        a = alpha[i]
        on_upper = c.lower_normal(a) + mu[i] * c.lower_tangent(a)
        on_lower_local = c.upper_normal(a) + mu[i] * c.upper_tangent(a)
        mirror = sp.MatrixSymbol("M", 2, 2)
        lhs = sp.MatMul(P[i], sp.ImmutableMatrix(on_upper), evaluate=False)
        rhs = sp.MatMul(-1, mirror, P[i], sp.ImmutableMatrix(on_lower_local), evaluate=False)
        point_upper = sp.MatMul(r, sp.ImmutableMatrix([sp.sin(a), -sp.cos(a)]), evaluate=False)
        point_lower = sp.MatAdd(
            sp.MatMul(2 * r, sp.ImmutableMatrix([sp.sin(a), -sp.cos(a)]), evaluate=False),
            sp.MatMul(mirror, r, sp.ImmutableMatrix(c.upper_point(a, 1)), evaluate=False),
            evaluate=False,
        )
        where = [Definition(mirror, sp.ImmutableMatrix(sp.diag(-1, 1)))]
        force, point = third_law_residual(i)
        if force.norm() != 0 or point.norm() != 0:
            raise VerificationError("step 'third-law' failed verification: residual not zero")
        return self._step(
            "third-law",
            "Action and reaction at a contact",
            "Grains alternate between the two walls, so the frame of grain $i+1$ is the mirror "
            "image ($x\\to-x$, matrix $M$) of the frame of grain $i$. The force that grain $i+1$ "
            "exerts on grain $i$ (normal $P_{i,i+1}$ along the line of centres, friction "
            "$\\mu_{i,i+1}P_{i,i+1}$ along the contact plane; left) is minus the force that "
            "grain $i$ exerts on grain $i+1$, computed in the frame of $i+1$ and mirrored into "
            "the frame of $i$ (right); both act at the same point, the second line (positions "
            "relative to the centre of grain $i$, radius $r$).",
            lhs,
            rhs,
            extra=((point_upper, point_lower),),
            where=where,
        )

    def _balance(self) -> list[Step]:
        forces = grain_forces(i)
        horizontal, vertical = force_balance(i)
        comps_x = [sp.expand(f.vector[0]) for f in forces if f.vector[0] != 0]
        comps_y = [sp.expand(f.vector[1]) for f in forces if f.vector[1] != 0]
        paper_x = S_(N[i], -P[i - 1] * vartheta[i - 1], -P[i] * vartheta[i])
        paper_y = S_(-m[i] * g, sigma[i] * N[i], -P[i - 1] * theta[i - 1], P[i] * theta[i])
        return [
            self._step(
                "balance-horizontal",
                "Horizontal force balance",
                "The net horizontal force $F_x$ on grain $i$ is the sum of the horizontal "
                "components of the seven forces of Table~\\ref{tab:forces} (first line, in the "
                "order of the table). Written with the paper's $\\vartheta$ it is the first line "
                "of the paper's Eq.~(3); equilibrium requires $F_x=0$.",
                F_x,
                S_(*comps_x),
                extra=((None, paper_x),),
                where=[
                    Definition(F_x, horizontal, shown=False),
                    *_contact(i, i - 1, shown="vartheta"),
                ],
                paper="eq2",
            ),
            self._step(
                "balance-vertical",
                "Vertical force balance",
                "Likewise the net vertical force $F_y$; with the paper's $\\theta$ it is the "
                "second line of the paper's Eq.~(3), and equilibrium requires $F_y=0$.",
                F_y,
                S_(*comps_y),
                extra=((None, paper_y),),
                where=[Definition(F_y, vertical, shown=False), *_contact(i, i - 1, shown="theta")],
                paper="eq2",
            ),
        ]

    def _moment(self) -> Step:
        torques = []
        for f in grain_forces(i):
            tz = sp.simplify(f.point[0] * f.vector[1] - f.point[1] * f.vector[0])
            if tz != 0:
                torques.append(sp.simplify(tz / r))
        tau = moment_balance(i) * r
        return self._step(
            "moment",
            "Moment balance (omitted by the paper)",
            "Normal forces pass through the centre of the grain, so the torque $\\tau_i$ about "
            "the centre, divided by the radius $r$, comes from the three friction forces alone "
            "(wall, lower contact, upper contact). Equilibrium requires $\\tau_i=0$; the paper "
            "omits this equation, and its solution does not satisfy it in general.",
            tau_i / r,
            S_(*torques),
            where=[Definition(tau_i, tau, shown=False)],
        )

    # -- elimination and recursion ---------------------------------------------------------
    def _wall_force(self) -> Step:
        return self._step(
            "wall-force",
            "Elimination of the wall force",
            "Solving the horizontal balance, Eq.~\\eqref{eq:balance-horizontal}, for $N_i$:",
            N[i],
            S_(P[i - 1] * vartheta[i - 1], P[i] * vartheta[i]),
            where=[Definition(N[i], wall_force(i), shown=False), *_contact(i, i - 1)],
        )

    def _recursion(self) -> Step:
        rhs = rhs_recursion_abstract(i)
        return self._step(
            "recursion",
            "First-order recursion",
            "Substituting $N_i$ into the vertical balance, Eq.~\\eqref{eq:balance-vertical}, "
            "and solving for $P_{i,i+1}$ gives a first-order recursion. Its denominator stays "
            "positive also where $\\tan\\alpha=\\mu$ and $\\vartheta$ vanishes.",
            P[i],
            rhs,
            where=[Definition(P[i], recursion_p_form(i), shown=False), *_contact(i, i - 1)],
        )

    def _eta(self) -> Step:
        u = mu[i]
        a = alpha[i]
        return self._step(
            "eta",
            "The ratio $\\eta$",
            "For $\\mu_{i,i+1}<\\tan\\alpha_{i,i+1}$ the ratio of $\\theta$ to $\\vartheta$ is "
            "the paper's $\\eta_{i,i+1}$ (defined after its Eq.~(4)); from here on "
            "$\\eta_{i,i+1}=\\theta_{i,i+1}/\\vartheta_{i,i+1}$.",
            theta[i] / vartheta[i],
            S_(sp.cos(a), u * sp.sin(a)) / S_(sp.sin(a), -u * sp.cos(a)),
            extra=((None, S_(1, u * sp.tan(a)) / S_(sp.tan(a), -u)),),
            where=_contact(i),
            paper="eq3",
            angles=(a,),
            domain={u: (Fraction(1, 50), Fraction(1, 10))},
        )

    def _recursion_eta(self) -> Step:
        rhs = S_(m[i] * g / (eta[i] + sigma[i]), M_(t_c[i], Q[i - 1]))
        return self._step(
            "recursion-eta",
            "Recursion for $Q_i$",
            "With $Q_i=\\vartheta_{i,i+1}P_{i,i+1}$ and $\\theta=\\eta\\vartheta$ the recursion "
            "\\eqref{eq:recursion} becomes linear; its factor $t_i$ is the factor of the paper's "
            "product $T$.",
            Q[i],
            rhs,
            where=[
                Definition(Q[i], M_(vartheta[i], P[i])),
                Definition(t_c[i], transfer(i)),
                Definition(Q[i - 1], vartheta[i - 1] * P[i - 1], shown=False),
                Definition(P[i], rhs_recursion_abstract(i), shown=False),
                *_eta_defs(i, i - 1),
            ],
        )

    # -- closed form and its proof ---------------------------------------------------------------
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
        where = [Definition(T(i1, i2), sp.Product(transfer(n), (n, i1, i2)))]
        rhs = closed_display(i)
        self._require("closed-form", rhs, closed_P(i), where)
        chk = Check(
            "induction + unrolled recursion",
            "induction step for general $i$ reduced to 0 by simplification after peeling the "
            "last term of the sum and the last factor of the products (Eq.~\\eqref{eq:closed-"
            "form-induction}); exact agreement with the recursion unrolled for 1 to "
            f"{UNROLLED_GRAINS} grains with distinct symbols for every contact "
            "(Eq.~\\eqref{eq:two-grains} shows two); the display with $T$ equals the proven "
            "expression identically",
        )
        return self._step(
            "closed-form",
            "Closed form of the contact forces",
            "Unrolling the recursion from the top contact, whose normal force is the "
            "overweight $P_0$, gives the paper's Eq.~(4). An empty product ($i_2<i_1$) is 1.",
            P[i],
            rhs,
            paper="eq3",
            check=chk,
            where=where,
        )

    def _one_grain(self) -> Step:
        closed0 = closed_P(sp.Integer(0)).doit()
        recursion0 = rhs_recursion_abstract(sp.Integer(0), top=P0)
        return self._step(
            "one-grain",
            "Base case: a single grain",
            "For $i=0$ the sum in Eq.~\\eqref{eq:closed-form} has one term and $T_{1,0}=1$; "
            "the result is the recursion \\eqref{eq:recursion} for the first grain with "
            "$P_{-1,0}=P_0$ (second line).",
            P[0],
            S_(*_by_mass(closed0)),
            extra=((None, recursion0),),
            where=[Definition(P[0], closed0, shown=False), *_eta_defs(0, -1)],
        )

    def _induction(self) -> Step:
        where = [
            Definition(T(i1, i2), sp.Product(transfer(n), (n, i1, i2)), shown=False),
            Definition(t_c[i], transfer(i), shown=False),
            Definition(Q[i], vartheta[i] * P[i], shown=False),
            Definition(P[i], closed_P(i), shown=False),
            Definition(Q[i - 1], vartheta[i - 1] * P[i - 1], shown=False),
            Definition(P[i - 1], closed_P(i - 1), shown=False),
        ]
        term = m[k] / (eta[k] + sigma[k])
        line1 = S_(g * sp.Sum(term * T(k + 1, i), (k, 0, i)), P0 * vartheta[-1] * T(0, i))
        inner = S_(
            g * sp.Sum(term * T(k + 1, i - 1), (k, 0, i - 1)), P0 * vartheta[-1] * T(0, i - 1)
        )
        head = m[i] * g / (eta[i] + sigma[i])
        line2 = S_(head, M_(t_c[i], inner))
        line3 = S_(head, M_(t_c[i], Q[i - 1]))
        # line 1 -> line 2: peel the last term of the sum and the last factor of the products
        first = expand_definitions(line1, where)
        peeled = first.replace(lambda e: isinstance(e, sp.Sum), lambda e: peel_sum(e))
        peeled = peeled.replace(  # the empty product T_{i+1,i} of the peeled term
            lambda e: isinstance(e, sp.Product) and e.limits[0][1] == e.limits[0][2] + 1,
            lambda e: sp.Integer(1),
        )
        peeled = peeled.replace(
            lambda e: isinstance(e, sp.Product) and e.limits[0][2] == i, lambda e: peel_product(e)
        )
        peeled = peeled.replace(lambda e: isinstance(e, sp.Sum), lambda e: sp.factor_terms(e))
        second = expand_definitions(line2, where)
        residual = sp.simplify(sp.expand(peeled - second))
        if residual != 0:
            raise VerificationError(
                f"step 'closed-form-induction' failed verification: peeling leaves {residual}"
            )
        peel_check = Check(
            "identity",
            "simplify(lhs - rhs) = 0 after peeling the last term of the sum and the last "
            "factor of each product ($i\\ge 1$)",
        )
        return self._step(
            "closed-form-induction",
            "Induction step",
            "Multiply Eq.~\\eqref{eq:closed-form} by $\\vartheta_{i,i+1}$ (first line), take the "
            "term $k=i$ out of the sum ($T_{i+1,i}=1$) and the last factor $t_i$ out of every "
            "product (second line): the bracket is Eq.~\\eqref{eq:closed-form} at $i-1$ times "
            "$\\vartheta_{i-1,i}$, i.e.\\ $Q_{i-1}$ (third line). This is the recursion "
            "\\eqref{eq:recursion-eta}: if Eq.~\\eqref{eq:closed-form} holds at $i-1$ it holds at "
            "$i$, and with the base case \\eqref{eq:one-grain} it holds for every $i\\ge 0$.",
            Q[i],
            line1,
            extra=((None, line2), (None, line3)),
            extra_checks=(peel_check, None),
            where=where,
        )

    def _two_grains(self) -> Step:
        t0, t1 = t_c[0], t_c[1]
        sum_form = S_(
            m[0] * g * T(1, 1) / (eta[0] + sigma[0]),
            m[1] * g * T(2, 1) / (eta[1] + sigma[1]),
            M_(P0, vartheta[-1], T(0, 1)),
        )
        products = S_(
            m[0] * g * t1 / (eta[0] + sigma[0]),
            m[1] * g / (eta[1] + sigma[1]),
            M_(t0, t1, vartheta[-1], P0),
        )
        nested = S_(
            m[1] * g / (eta[1] + sigma[1]),
            M_(t1, S_(m[0] * g / (eta[0] + sigma[0]), M_(t0, vartheta[-1], P0))),
        )
        q = vartheta[-1] * P0
        for j in range(2):
            q = recursion_eta_form(sp.Integer(j)).subs(Q[j - 1], q)
        where = [
            Definition(T(i1, i2), sp.Product(transfer(n), (n, i1, i2)), shown=False),
            Definition(t0, transfer(sp.Integer(0)), shown=False),
            Definition(t1, transfer(sp.Integer(1)), shown=False),
            Definition(P[1], closed_P(sp.Integer(1)), shown=False),
        ]
        self._require("two-grains", nested, q, where)
        return self._step(
            "two-grains",
            "Independent check: two grains",
            f"Eq.~\\eqref{{eq:closed-form}} at $i=1$ times $\\vartheta_{{1,2}}$, with its sum "
            f"written out (first line) and its products $T_{{2,1}}=1$, $T_{{1,1}}=t_1$, "
            f"$T_{{0,1}}=t_0t_1$ (second line), equals the recursion \\eqref{{eq:recursion-eta}} "
            f"applied twice from $Q_{{-1}}=\\vartheta_{{-1,0}}P_0$ (third line). The same "
            f"agreement is checked for 1 to {UNROLLED_GRAINS} grains, every contact with its "
            f"own symbols.",
            M_(vartheta[1], P[1]),
            sum_form,
            extra=((None, products), (None, nested)),
            where=where,
        )

    # -- homogeneous packing -----------------------------------------------------------------
    def _homogeneous(self) -> list[Step]:
        e, vt = hom.eta_sym, hom.vartheta_sym
        p_h = hom.P_homogeneous(i)
        q_rec = hom.source_h() + hom.decay_per_grain() * vt * hom.P_homogeneous(i - 1)
        defs = [
            Definition(t_h, hom.decay_per_grain()),
            Definition(P_inf, hom.P_saturation()),
        ]
        hidden = [Definition(dd.symbol, dd.value, shown=False) for dd in defs]
        display = P_inf + (P0 - P_inf) * t_h ** (i + 1)
        self._require("homogeneous", display, p_h, defs)
        sol_check = verify_equal(vt * p_h, q_rec)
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
            self._step(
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
            self._step(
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
            self._step(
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
            self._step(
                "decay",
                "Decay per grain",
                "The distance to saturation shrinks by the factor $t$ per grain.",
                (P[i + 1] - P_inf) / (P[i] - P_inf),
                hom.decay_per_grain(),
                where=[*ph, *hidden],
            ),
        ]

    # -- continuum limit ---------------------------------------------------------------------
    def _continuum(self) -> list[Step]:
        e, vt, z = hom.eta_sym, hom.vartheta_sym, cont.zeta_sym
        lam_d = cont.lambda_depth()
        lam_p = cont.lambda_paper()
        hidden = [
            Definition(t_h, hom.decay_per_grain(), shown=False),
            Definition(P_inf, hom.P_saturation(), shown=False),
            Definition(lam_h, lam_d, shown=False),
            Definition(lam, lam_p, shown=False),
            Definition(rho, m_s * z / d, shown=False),
        ]
        dom = {mu_w: (Fraction(1, 50), Fraction(1, 2)), e: (Fraction(1), Fraction(5))}
        ratio_exact = 2 * x_s / (S_(1, x_s) * sp.log(S_(1, x_s) / (1 - x_s)))
        return [
            self._step(
                "zeta",
                "Geometry: $\\zeta$ and the line density",
                "Grains of diameter $D$ touching both walls fill a chute of width "
                "$d=D(1+\\sin\\alpha)$ and are $D\\cos\\alpha$ apart in height: the paper's "
                "$\\zeta$ (defined after its Eq.~(6)) is $d$ over the vertical spacing, $i$ "
                "grains fill the depth $h=i\\,d/\\zeta$, and the mass per unit height is "
                "$\\rho=m\\zeta/d$ (third and fourth lines).",
                d / (D * sp.cos(alpha_s)),
                S_(1, sp.sin(alpha_s)) / sp.cos(alpha_s),
                extra=((None, z), (rho, m_s / (D * sp.cos(alpha_s))), (None, m_s * z / d)),
                where=[
                    Definition(d, D * S_(1, sp.sin(alpha_s))),
                    Definition(z, cont.zeta_paper, shown=False),
                    Definition(rho, m_s / (D * sp.cos(alpha_s)), shown=False),
                ],
                paper="lambda",
                angles=(alpha_s,),
            ),
            self._step(
                "lambda-depth",
                "Decay length in real depth",
                "Writing the decay $t^{\\,i}$ of Eq.~\\eqref{eq:homogeneous} at the depth "
                "$h=i\\,d/\\zeta$ as an exponential defines the decay length in depth, "
                "$\\lambda_h$.",
                t_h ** (h * z / d),
                sp.exp(-h / lam_h),
                where=[Definition(lam_h, lam_d), hidden[0]],
                domain=dom,
            ),
            self._step(
                "P-depth",
                "Continuum profile in real depth",
                "Without overweight, at the depth $h_i$ of contact $i$, the exact discrete "
                "solution is the Janssen form with $\\lambda_h$ and the saturation value "
                "$P_\\infty$, exactly at every contact.",
                P[i],
                P_inf * (1 - sp.exp(-h_i / lam_h)),
                where=[
                    Definition(h_i, M_(i + 1, d / z)),
                    Definition(P[i], hom.P_homogeneous(i).subs(P0, 0), shown=False),
                    *hidden,
                ],
                domain=dom,
            ),
            self._step(
                "lambda-paper",
                "The paper's $\\lambda$",
                "The paper's $\\lambda$, its Eq.~(6) (first line), is $\\lambda_h$ divided by "
                "$\\vartheta(\\eta+\\mu_w)$ (second line): it is a length in the effective "
                "height $\\tilde h$, not in the depth $h$.",
                lam,
                lam_p,
                extra=((None, lam_h / (vt * (e + mu_w))),),
                where=hidden,
                paper="lambda",
            ),
            self._step(
                "htilde-consistent",
                "Effective height consistent with the discrete solution",
                "The exponent of the paper's Eq.~(5) equals the exact $h/\\lambda_h$ when the "
                "effective height is $\\tilde h=h/(\\vartheta(\\eta+\\mu_w))$.",
                htilde / lam,
                h / lam_h,
                where=[Definition(htilde, cont.htilde_consistent()), *hidden],
                paper="lambda",
            ),
            self._step(
                "htilde-printed",
                "Exponent with the printed effective height",
                "With the effective height printed after the paper's Eq.~(6), "
                "$\\tilde h_{\\mathrm{printed}}=h\\vartheta(\\mu_w+\\eta)$, the exponent is "
                "$(\\vartheta(\\eta+\\mu_w))^2$ times the exact one.",
                htilde_pr / lam,
                M_(sp.Pow(vt * (e + mu_w), 2, evaluate=False), h / lam_h),
                where=[Definition(htilde_pr, cont.htilde_paper()), *hidden],
                paper="lambda",
            ),
            self._step(
                "slope",
                "Initial slope",
                "With the consistent $\\tilde h$ and $\\rho=m\\zeta/d$ the slope of the paper's "
                "Eq.~(5) at the top equals the first contact force per grain height.",
                sp.Subs(sp.Derivative(P_fun(h), h), h, 0),
                z * P[0] / d,
                extra=((None, m_s * g * z / (d * vt * (e + mu_w))),),
                where=[
                    Definition(P_fun(h), rho * g * lam * (1 - sp.exp(-htilde / lam))),
                    Definition(htilde, cont.htilde_consistent(), shown=False),
                    Definition(P[0], hom.P_homogeneous(sp.Integer(0)).subs(P0, 0), shown=False),
                    *hidden,
                ],
            ),
            self._step(
                "saturation-ratio",
                "Saturation of the paper's Eq.~(5) against the exact saturation",
                "The saturation $\\rho g\\lambda$ of the paper's Eq.~(5) equals the exact "
                "$P_\\infty$ only to leading order in $x=\\mu_w/\\eta$.",
                rho * g * lam / P_inf,
                ratio_exact,
                extra=((None, 1 - x_s + sp.O(x_s**2)),),
                where=[Definition(x_s, mu_w / e), *hidden],
                domain=dom,
            ),
        ]

    def _janssen(self) -> list[Step]:
        e, vt, z = hom.eta_sym, hom.vartheta_sym, cont.zeta_sym
        printed = M_(vt * z / 2, e / mu_w + 1, sp.log((e / mu_w + 1) / (e / mu_w - 1)))
        dom = {mu_w: (Fraction(1, 50), Fraction(1, 2)), e: (Fraction(1), Fraction(5))}
        hidden = [
            Definition(lam_h, cont.lambda_depth(), shown=False),
            Definition(lam, cont.lambda_paper(), shown=False),
        ]
        return [
            self._step(
                "kJ-paper",
                "Janssen coefficient (paper)",
                "Comparing the paper's $\\lambda$ with the Janssen length of a slab, "
                "$d/(2\\mu_w k_J)$ (the paper's Eq.~(8)), gives $k_J$; the last line is the "
                "paper's Eq.~(9) as printed.",
                k_J,
                d / (2 * mu_w * lam),
                extra=(
                    (None, vt * z * (e + mu_w) * cont.log_ratio() / (2 * mu_w)),
                    (None, printed),
                ),
                where=[Definition(k_J, cont.kJ_paper(), shown=False), *hidden],
                paper="kj",
                domain=dom,
            ),
            self._step(
                "kJ-depth",
                "Janssen coefficient (depth-based)",
                "Comparing instead the decay length in real depth, $\\lambda_h$, with "
                "$d/(2\\mu_w k_J)$.",
                k_Jh,
                d / (2 * mu_w * lam_h),
                extra=((None, z * cont.log_ratio() / (2 * mu_w)),),
                where=[Definition(k_Jh, cont.kJ_depth(), shown=False), *hidden],
                domain=dom,
            ),
        ]

    # -- limits ------------------------------------------------------------------------------
    def _limits(self) -> list[Step]:
        at_tan = [
            Definition(mu[i], sp.tan(alpha[i])),
            Definition(mu[i - 1], sp.tan(alpha[i - 1]), shown=False),
        ]
        rec = Definition(P[i], recursion_p_form_named(i), shown=False)
        cos_h = sp.cos(alpha_s)
        col = (i + 1) * m_s * g * cos_h
        step_rec = (m_s * g + col.subs(i, i - 1) / cos_h) * cos_h
        col_check = verify_equal(col, step_rec)
        if col.subs(i, -1) != 0:
            raise VerificationError("step 'ph1' failed verification: P_{-1,0} is not 0")
        col_check = Check(
            col_check.method,
            f"{col_check.detail}: the right side satisfies Eq.~\\eqref{{eq:tan-alpha-mu}} for "
            "equal angles and vanishes at $i=-1$",
        )
        e, z = hom.eta_sym, cont.zeta_sym
        vt_lim = 1 / (e * cos_h)
        lim_defs = [
            Definition(vt_s, vt_lim),
            Definition(P_printed(h), rho * g * lam * (1 - sp.exp(-htilde_pr / lam))),
            Definition(P_fun(h), rho * g * lam * (1 - sp.exp(-htilde / lam)), shown=False),
            Definition(htilde, cont.htilde_consistent(), shown=False),
            Definition(htilde_pr, cont.htilde_paper(), shown=False),
            Definition(lam, cont.lambda_paper(), shown=False),
        ]
        del z
        return [
            self._step(
                "smooth-walls",
                "Smooth walls: Pascal's law",
                "With $\\sigma_i=0$ the vertical load $\\theta_{i,i+1}P_{i,i+1}$ grows by the "
                "weight of each grain: the whole weight reaches the bottom (Pascal's law).",
                M_(theta[i], P[i]),
                S_(m[i] * g, M_(theta[i - 1], P[i - 1])),
                where=[Definition(sigma[i], sp.Integer(0)), rec, *_contact(i, i - 1)],
            ),
            self._step(
                "tan-alpha-mu",
                "Grains that do not lean on the wall",
                "At $\\mu_{i,i+1}=\\tan\\alpha_{i,i+1}$ (and likewise at the contact above) "
                "the recursion \\eqref{eq:recursion} adds $m_i g$ per grain to the vertical "
                "load, because $\\vartheta=0$ (no wall force) and $\\theta=1/\\cos\\alpha$.",
                P[i],
                (m[i] * g + P[i - 1] / sp.cos(alpha[i - 1])) * sp.cos(alpha[i]),
                extra=((vartheta[i], sp.Integer(0)), (theta[i], 1 / sp.cos(alpha[i]))),
                where=[*at_tan, rec, *_contact(i, i - 1)],
                angles=(alpha[i], alpha[i - 1]),
            ),
            self._step(
                "ph1",
                "Homogeneous column at $\\tan\\alpha=\\mu$: the paper's Eq.~(7)",
                "Without overweight and with equal angles the recursion "
                "\\eqref{eq:tan-alpha-mu} gives $P_{i,i+1}=(i+1)\\,m g\\cos\\alpha$: with the "
                "depth $h=(i+1)D\\cos\\alpha$ of contact $i$ and $\\rho=m/(D\\cos\\alpha)$ this is "
                "the paper's Eq.~(7).",
                P[i],
                M_(i + 1, m_s, g, cos_h),
                check=col_check,
                extra=((None, rho * g * h * cos_h),),
                where=[
                    Definition(P[i], col, shown=False),
                    Definition(h, M_(i + 1, D, cos_h)),
                    Definition(rho, m_s / (D * cos_h)),
                ],
                paper="ph1",
                angles=(alpha_s,),
            ),
            self._step(
                "ph-limit",
                "The paper's Eq.~(5) at $\\tan\\alpha=\\mu$",
                "As $\\mu\\to\\tan\\alpha$, $\\vartheta\\to0$ and $\\eta=\\theta/\\vartheta\\to"
                "\\infty$ with $\\theta\\to1/\\cos\\alpha$, so "
                "$\\vartheta=1/(\\eta\\cos\\alpha)$ in "
                "the limit $\\eta\\to\\infty$. With the consistent $\\tilde h$ the paper's Eq.~(5) "
                "tends to its Eq.~(7) (first line); with the printed $\\tilde h$ it tends to "
                "$\\rho g h/\\cos\\alpha$ instead (second line), contradicting Eq.~(7).",
                sp.Limit(P_fun(h), e, sp.oo),
                rho * g * h * cos_h,
                extra=((sp.Limit(P_printed(h), e, sp.oo), rho * g * h / cos_h),),
                where=lim_defs,
                paper="ph",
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


def rhs_recursion_abstract(idx: sp.Expr, top: sp.Expr | None = None) -> sp.Expr:
    """The recursion for ``P_{idx,idx+1}`` with abstract theta and vartheta (paper notation).

    ``top`` replaces ``P_{idx-1,idx}`` (``P_0`` for the first grain).
    """
    above = P[idx - 1] if top is None else top
    num = S_(m[idx] * g, above * S_(theta[idx - 1], -sigma[idx] * vartheta[idx - 1]))
    return num / S_(theta[idx], sigma[idx] * vartheta[idx])


def closed_display(idx: sp.Expr) -> sp.Expr:
    """The paper's Eq. (4) as printed: with the abstract product ``T`` and its term order."""
    s = sp.Sum(m[k] * T(k + 1, idx) / (eta[k] + sigma[k]), (k, 0, idx))
    return S_(g / vartheta[idx] * s, M_(P0, T(0, idx), vartheta[-1] / vartheta[idx]))


def written_out(idx: sp.Integer) -> list[sp.Expr]:
    """The terms of ``vartheta_{idx,idx+1}`` times Eq. (4) at a fixed ``idx``, written out."""
    terms = [
        (g * m[j] * sp.Product(transfer(n), (n, j + 1, idx)) / (eta[j] + sigma[j])).doit()
        for j in range(int(idx) + 1)
    ]
    return [*terms, (P0 * vartheta[-1] * sp.Product(transfer(n), (n, 0, idx))).doit()]


def _by_mass(expr: sp.Expr) -> list[sp.Expr]:
    """The terms of a written-out Eq. (4) ordered as in the paper: by grain, overweight last."""

    def key(term: sp.Expr) -> tuple[int, str]:
        grains = sorted(int(a.indices[0]) for a in term.atoms(sp.Indexed) if str(a.base) == "m")
        return (grains[0] if grains else 10**6), sp.srepr(term)

    return sorted(sp.Add.make_args(expr), key=key)


_CACHE: Derivation | None = None


def derive() -> Derivation:
    """The formed derivation (formed once per process and cached)."""
    global _CACHE
    if _CACHE is None:
        _CACHE = Derivation().form()
    return _CACHE


__all__ += ["HOMOGENEOUS_DOMAIN", "mu_s"]
