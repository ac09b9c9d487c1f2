"""The force network ensemble: the flat measure on the admissible forces, and one grain's
exact law of its contact force (a section of the derivation document).

>>> [s.key for s in build_fne()]
['fne-walls', 'fne-density', 'fne-mean']
"""

from __future__ import annotations

import sympy as sp

from mumodel.numeric.paper import ENVELOPE, FIG4
from mumodel.symbolic.derivation.checks import PIECEWISE_LINEAR, Check, VerificationError
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.steps import Step
from mumodel.symbolic.model.fne import one_grain_density
from mumodel.symbolic.model.statics import balance_of_grain
from mumodel.symbolic.symbols import F, N, P, W, alpha, g, m

__all__ = ["SECTION", "build_fne"]

TITLE = "The force network ensemble"
LABEL = "sec:fne"
INTRO = (
    "The balances and cones of the previous section leave a polytope of admissible forces in "
    "the coordinates $P_{i,i+1},F_{i,i+1},N_i,W_i$ and $F_{-1,0}$ ($4n+1$ unknowns); its "
    "dimension is the number of unknowns minus the rank of the equalities: $2n+1$ with the "
    "$2n$ force balances, $n+1$ with the moment balances too (the degree of indeterminacy "
    "above), one less without overweight, where $F_{-1,0}=0$. The force network ensemble "
    "(Snoeijer, Vlugt, van Hecke and van Saarloos 2004) makes every admissible configuration "
    "equally likely: the flat (Lebesgue) measure on the polytope, which "
    "\\texttt{mumodel sample} samples by hit-and-run in the null space of the balances. For "
    "one grain without overweight the law of $P_{0,1}$ is exact: the balances fix $N_0$ and "
    "$W_0$ as affine functions of $(P,F)=(P_{0,1},F_{0,1})$, so the flat measure is flat on "
    "a polygon of that plane (a constant Jacobian), and the density of $P$ is the polygon's "
    "section length over its area."
)

mean_P = sp.Symbol(r"\langle P_{0,1}\rangle")
ROOT2 = sp.Symbol(r"\sqrt{2}", positive=True)
"""sqrt(2) as the document shows it (the printer writes powers ``2^{1/2}``)."""


def _shown(expr: sp.Expr) -> sp.Expr:
    """``expr`` with sqrt(2) written as a root (display only; the checks use ``expr``)."""
    return expr.xreplace({sp.sqrt(2): ROOT2})


def _walls() -> Step:
    a = sp.Symbol("alpha", positive=True)
    sub = {P[-1]: 0, F[-1]: 0, alpha[-1]: a, alpha[0]: a}
    horizontal, vertical, _ = (e.subs(sub) for e in balance_of_grain(sp.Integer(0)))
    n0 = P[0] * sp.sin(a) - F[0] * sp.cos(a)
    w0 = m[0] * g - P[0] * sp.cos(a) - F[0] * sp.sin(a)
    rest = [sp.simplify(e.subs({N[0]: n0, W[0]: w0})) for e in (horizontal, vertical)]
    if rest != [0, 0]:
        raise VerificationError(f"fne-walls: the balances leave {rest}")
    check = Check("identity", "both force balances of grain 0 vanish identically with them")
    return Step(
        "fne-walls",
        "One grain: the walls' forces",
        "Without overweight ($P_{-1,0}=F_{-1,0}=0$) and with one angle $\\alpha$, the "
        "horizontal and vertical balances of grain 0 give its wall forces; the cones "
        "$0\\le F\\le\\mu_{\\max}P$, $N_0\\ge0$, $0\\le W_0\\le\\sigma_{\\max}N_0$ then bound a "
        "polygon in the $(P,F)$ plane.",
        N[0],
        n0,
        check,
        extra=((W[0], w0),),
        extra_checks=(check,),
    )


def _section(p0: sp.Expr, mu_: sp.Expr, sg: sp.Expr) -> sp.Expr:
    """The length of the admissible set of ``F_{0,1}`` at ``P_{0,1} = p0``, computed anew from
    grain 0's balances and cones at that ``P`` (not from the polygon's rows and bounding lines
    that :func:`one_grain_density` integrates): each cone is linear in ``F``, a bound on it."""
    f = sp.Symbol("F", real=True)
    a = sp.pi * sp.nsimplify(FIG4.alpha_deg) / 180
    sub = {P[-1]: 0, F[-1]: 0, alpha[-1]: a, alpha[0]: a, m[0]: sp.nsimplify(FIG4.mass), g: 1}
    sub.update({P[0]: p0, F[0]: f})
    horizontal, vertical, _ = (e.subs(sub) for e in balance_of_grain(sp.Integer(0)))
    walls = sp.solve([horizontal, vertical], [N[0], W[0]], dict=True)[0]
    n0, w0 = walls[N[0]], walls[W[0]]
    lower: list[sp.Expr] = []
    upper: list[sp.Expr] = []
    for e in (f, mu_ * p0 - f, n0, w0, sg * n0 - w0):  # each >= 0
        slope, rest = sp.radsimp(e.diff(f)), sp.radsimp(e.subs(f, 0))
        if slope.is_zero:
            if rest.is_negative:
                return sp.Integer(0)
            continue
        (lower if slope.is_positive else upper).append(-rest / slope)
    return sp.Max(0, sp.Min(*upper) - sp.Max(*lower))


def _density() -> tuple[Step, Step]:
    mu_, sg = sp.nsimplify(ENVELOPE.mu_max), sp.nsimplify(ENVELOPE.sigma_max)
    d = one_grain_density(mu_, sg, FIG4.alpha_deg, FIG4.mass)
    # each piece against the section length over the area at both ends and the middle of its
    # interval: the section of a convex polygon has concave length, and a concave function
    # equal to a linear one at three such points equals it on the whole interval
    for k, ((piece, _), x0, x1) in enumerate(
        zip(d.density.args[:-1], d.breaks[:-1], d.breaks[1:], strict=True)
    ):
        if sp.degree(piece, d.P) > 1:  # the three points prove a linear piece only
            raise VerificationError(f"fne-density: piece {k + 1} is not linear in P")
        for x in (x0, (x0 + x1) / 2, x1):
            gap = sp.simplify(sp.radsimp(piece.subs(d.P, x) - _section(x, mu_, sg) / d.area))
            if gap != 0:
                raise VerificationError(f"fne-density: piece {k + 1} is off by {gap} at P = {x}")
    total = sp.nsimplify(sp.radsimp(sp.integrate(d.density, (d.P, *d.support))))
    if total != 1:
        raise VerificationError(f"fne-density: the density integrates to {total}")
    cdf_end = sp.radsimp(d.cdf.subs(d.P, d.support[1]))
    if sp.nsimplify(cdf_end) != 1:
        raise VerificationError(f"fne-density: the distribution function ends at {cdf_end}")
    mean = sp.radsimp(sp.integrate(d.P * d.density, (d.P, *d.support)))
    pv = sp.Symbol("P", positive=True)
    pieces = [e.subs(d.P, pv) for e, _ in d.density.args[:-1]]
    bounds = ", ".join(
        f"$[{sp.latex(_shown(x0))},{sp.latex(_shown(x1))}]$"
        for x0, x1 in zip(d.breaks[:-1], d.breaks[1:], strict=True)
    )
    names = [sp.Function(f"p_{k + 1}") for k in range(len(pieces))]
    check = Check(
        PIECEWISE_LINEAR,
        "each piece equals the polygon's section length over its area at both ends and the "
        "middle of its interval, the section computed anew from the balances and cones at "
        "each of these P; together the pieces integrate to 1",
    )
    dens_step = Step(
        "fne-density",
        "One grain: the exact density of its contact force",
        f"With Fig.~4's grain ($m={FIG4.mass:g}$\\,g, $\\alpha=\\pi/4$) and the envelope's "
        f"bounds $\\mu_{{\\max}}={ENVELOPE.mu_max:g}$, $\\sigma_{{\\max}}={ENVELOPE.sigma_max:g}$ "
        "(forces in g): the section length of the polygon over its area "
        f"${sp.latex(d.area)}$, linear between the points where two bounding lines cross: "
        f"$p=p_k$ on the $k$-th of the intervals {bounds}, 0 elsewhere; the support runs from "
        "the envelope's minimum to $m/\\cos\\alpha$.",
        names[0](pv),
        _shown(pieces[0]),
        check,
        extra=tuple((f(pv), _shown(e)) for f, e in zip(names[1:], pieces[1:], strict=True)),
        extra_checks=(check,) * (len(pieces) - 1),
    )
    mean_step = Step(
        "fne-mean",
        "One grain: the mean contact force",
        # the decimal in prose: a displayed "= 11.0067939275" would be a rounding, not an
        # equality
        f"Its first moment, exact (about {float(sp.N(mean, 20)):.6g}\\,g); \\texttt{{mumodel "
        "sample} reproduces it within its Monte Carlo error (a test).",
        mean_P,
        _shown(mean),
        Check("identity", "SymPy integrates P times the exact density over its support"),
    )
    return dens_step, mean_step


def build_fne() -> list[Step]:
    """The section's steps, each checked before it is returned."""
    return [_walls(), *_density()]


SECTION = Section("fne", TITLE, LABEL, INTRO, (build_fne,))
