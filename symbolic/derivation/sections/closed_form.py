"""The closed form of the contact forces (the paper's Eq. (4)) and its proof."""

from __future__ import annotations

from functools import cache

import sympy as sp

from mumodel.symbolic.derivation.checks import Check, VerificationError
from mumodel.symbolic.derivation.display import (
    M_,
    S_,
    T,
    by_mass,
    closed_display,
    eta_defs,
    i1,
    i2,
    rhs_recursion_abstract,
    t_c,
)
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.steps import Definition, Step, expand_definitions
from mumodel.symbolic.derivation.verify import require_identity, verified_step
from mumodel.symbolic.model.closed_form import closed_P, induction_residual, unrolled_agreement
from mumodel.symbolic.model.finite_sums import normal_form, opaque, shifted_down
from mumodel.symbolic.model.recursion import (
    Q,
    eta,
    recursion_eta_form,
    transfer,
    vartheta,
)
from mumodel.symbolic.symbols import (
    P0,
    P,
    g,
    i,
    k,
    m,
    n,
    sigma,
)

UNROLLED_GRAINS = 6
"""The closed form is compared with the recursion unrolled for 1..UNROLLED_GRAINS grains."""


@cache
def build_closed_form() -> Step:
    """The closed form with its proof (formed once per process: the audit reuses it)."""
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
    require_identity("closed-form", rhs, closed_P(i), where)
    chk = Check(
        "induction + unrolled recursion",
        "induction step for general $i$ reduced to 0 over a common denominator after "
        "peeling the last term of the sum and the last factor of the products "
        "(Eq.~\\eqref{eq:closed-form-induction}); exact agreement with the recursion "
        "unrolled for 1 to "
        f"{UNROLLED_GRAINS} grains with distinct symbols for every contact "
        "(Eq.~\\eqref{eq:two-grains} shows two); the display with $T$ equals the proven "
        "expression identically",
    )
    return verified_step(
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


def build_one_grain() -> Step:
    closed0 = closed_P(sp.Integer(0)).doit()
    recursion0 = rhs_recursion_abstract(sp.Integer(0), top=P0)
    return verified_step(
        "one-grain",
        "Base case: a single grain",
        "For $i=0$ the sum in Eq.~\\eqref{eq:closed-form} has one term and $T_{1,0}=1$; "
        "the result is the recursion \\eqref{eq:recursion} for the first grain with "
        "$P_{-1,0}=P_0$ (second line).",
        P[0],
        S_(*by_mass(closed0)),
        extra=((None, recursion0),),
        where=[Definition(P[0], closed0, shown=False), *eta_defs(0, -1)],
    )


def build_induction() -> Step:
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
    inner = S_(g * sp.Sum(term * T(k + 1, i - 1), (k, 0, i - 1)), P0 * vartheta[-1] * T(0, i - 1))
    head = m[i] * g / (eta[i] + sigma[i])
    line2 = S_(head, M_(t_c[i], inner))
    line3 = S_(head, M_(t_c[i], Q[i - 1]))
    # line 1 -> line 2: peel the last term of the sum and the last factor of the products
    peeled = shifted_down(expand_definitions(line1, where), i)
    second = expand_definitions(line2, where)
    residual = sp.cancel(opaque(normal_form(peeled - second))[0]) if peeled is not None else None
    if residual != 0:
        raise VerificationError(
            f"step 'closed-form-induction' failed verification: peeling leaves {residual}"
        )
    peel_check = Check(
        "identity",
        "lhs - rhs = 0 over a common denominator after peeling the last term of the sum "
        "and the last factor of each product and moving the factors free of the summation "
        "variable out of the sums, the sums and products then independent variables "
        "($i\\ge 1$)",
    )
    return verified_step(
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


def build_two_grains() -> Step:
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
    require_identity("two-grains", nested, q, where)
    return verified_step(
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


SECTION = Section(
    "closed_form",
    "The closed form (the paper's Eq.~(4)) and its proof",
    "sec:closed",
    (
        "The recursion is solved from the top. The proof has a base case "
        "\\eqref{eq:one-grain}, an induction step \\eqref{eq:closed-form-induction} and, as an "
        "independent check, the recursion unrolled for small columns with distinct symbols for "
        "every contact \\eqref{eq:two-grains}."
    ),
    (
        build_closed_form,
        build_one_grain,
        build_induction,
        build_two_grains,
    ),
)
