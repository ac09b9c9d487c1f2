"""Geometry and the contact forces as vectors (the third law at a contact)."""

from __future__ import annotations

import sympy as sp

from mumodel.symbolic.derivation.checks import VerificationError
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.steps import Definition, Step
from mumodel.symbolic.derivation.verify import verified_step
from mumodel.symbolic.model import contact as c
from mumodel.symbolic.model.equilibrium import (
    third_law_residual,
)
from mumodel.symbolic.symbols import (
    P,
    alpha,
    i,
    mu,
    r,
)


def build_third_law() -> Step:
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
    return verified_step(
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


SECTION = Section(
    "geometry",
    "Geometry and contact forces",
    "sec:geometry",
    (
        "Each grain touches one wall and its two neighbours (Fig.~1 of the paper). In the "
        "local frame of grain $i$ ($x$ horizontal, pointing away from the wall the grain "
        "touches, $y$ up) the seven forces of Table~\\ref{tab:forces} act on it; $r$ is the "
        "grain radius. These vectors are the only input of the derivation: everything below is "
        "computed from them."
    ),
    (build_third_law,),
)
