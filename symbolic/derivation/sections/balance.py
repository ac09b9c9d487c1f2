"""Force and moment balance of one grain, summed from the force vectors."""

from __future__ import annotations

import sympy as sp

from mumodel.symbolic.derivation.display import (
    S_,
    F_x,
    F_y,
    contact_defs,
    tau_i,
)
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.steps import Definition, Step
from mumodel.symbolic.derivation.verify import verified_step
from mumodel.symbolic.model.equilibrium import (
    force_balance,
    grain_forces,
    moment_balance,
    torques_over_radius,
)
from mumodel.symbolic.model.recursion import (
    theta,
    vartheta,
)
from mumodel.symbolic.symbols import (
    N,
    P,
    g,
    i,
    m,
    r,
    sigma,
)


def build_balance() -> list[Step]:
    forces = grain_forces(i)
    horizontal, vertical = force_balance(i)
    comps_x = [sp.expand(f.vector[0]) for f in forces if f.vector[0] != 0]
    comps_y = [sp.expand(f.vector[1]) for f in forces if f.vector[1] != 0]
    paper_x = S_(N[i], -P[i - 1] * vartheta[i - 1], -P[i] * vartheta[i])
    paper_y = S_(-m[i] * g, sigma[i] * N[i], -P[i - 1] * theta[i - 1], P[i] * theta[i])
    return [
        verified_step(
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
                *contact_defs(i, i - 1, shown="vartheta"),
            ],
            paper="eq2",
        ),
        verified_step(
            "balance-vertical",
            "Vertical force balance",
            "Likewise the net vertical force $F_y$; with the paper's $\\theta$ it is the "
            "second line of the paper's Eq.~(3), and equilibrium requires $F_y=0$.",
            F_y,
            S_(*comps_y),
            extra=((None, paper_y),),
            where=[Definition(F_y, vertical, shown=False), *contact_defs(i, i - 1, shown="theta")],
            paper="eq2",
        ),
    ]


def build_moment() -> Step:
    torques = torques_over_radius(grain_forces(i))
    tau = moment_balance(i) * r
    return verified_step(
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


SECTION = Section(
    "balance",
    "Force and moment balance",
    "sec:balance",
    (
        "Summing the forces of Table~\\ref{tab:forces} gives the two force balances of the "
        "paper's Eq.~(3); their torques give the moment balance, which the paper omits."
    ),
    (
        build_balance,
        build_moment,
    ),
)
