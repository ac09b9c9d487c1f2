"""Elimination of the wall force: the first-order recursion for the contact forces."""

from __future__ import annotations

from fractions import Fraction

import sympy as sp

from mumodel.symbolic.derivation.display import (
    M_,
    S_,
    contact_defs,
    eta_defs,
    rhs_recursion_abstract,
    t_c,
)
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.steps import Definition, Step
from mumodel.symbolic.derivation.verify import verified_step
from mumodel.symbolic.model.recursion import (
    Q,
    eta,
    recursion_p_form,
    theta,
    transfer,
    vartheta,
    wall_force,
)
from mumodel.symbolic.symbols import (
    N,
    P,
    alpha,
    g,
    i,
    m,
    mu,
    sigma,
)


def build_wall_force() -> Step:
    return verified_step(
        "wall-force",
        "Elimination of the wall force",
        "Solving the horizontal balance, Eq.~\\eqref{eq:balance-horizontal}, for $N_i$:",
        N[i],
        S_(P[i - 1] * vartheta[i - 1], P[i] * vartheta[i]),
        where=[Definition(N[i], wall_force(i), shown=False), *contact_defs(i, i - 1)],
    )


def build_recursion() -> Step:
    rhs = rhs_recursion_abstract(i)
    return verified_step(
        "recursion",
        "First-order recursion",
        "Substituting $N_i$ into the vertical balance, Eq.~\\eqref{eq:balance-vertical}, "
        "and solving for $P_{i,i+1}$ gives a first-order recursion. Its denominator stays "
        "positive also where $\\tan\\alpha=\\mu$ and $\\vartheta$ vanishes.",
        P[i],
        rhs,
        where=[Definition(P[i], recursion_p_form(i), shown=False), *contact_defs(i, i - 1)],
    )


def build_eta() -> Step:
    u = mu[i]
    a = alpha[i]
    return verified_step(
        "eta",
        "The ratio $\\eta$",
        "For $\\mu_{i,i+1}<\\tan\\alpha_{i,i+1}$ the ratio of $\\theta$ to $\\vartheta$ is "
        "the paper's $\\eta_{i,i+1}$ (defined after its Eq.~(4)); from here on "
        "$\\eta_{i,i+1}=\\theta_{i,i+1}/\\vartheta_{i,i+1}$.",
        theta[i] / vartheta[i],
        S_(sp.cos(a), u * sp.sin(a)) / S_(sp.sin(a), -u * sp.cos(a)),
        extra=((None, S_(1, u * sp.tan(a)) / S_(sp.tan(a), -u)),),
        where=contact_defs(i),
        paper="eq3",
        angles=(a,),
        domain={u: (Fraction(1, 50), Fraction(1, 10))},
    )


def build_recursion_eta() -> Step:
    rhs = S_(m[i] * g / (eta[i] + sigma[i]), M_(t_c[i], Q[i - 1]))
    return verified_step(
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
            *eta_defs(i, i - 1),
        ],
    )


SECTION = Section(
    "recursion",
    "Elimination of the wall force: a first-order recursion",
    "sec:recursion",
    (
        "The horizontal balance fixes the wall force; the vertical balance then links each "
        "contact force to the one above it."
    ),
    (
        build_wall_force,
        build_recursion,
        build_eta,
        build_recursion_eta,
    ),
)
