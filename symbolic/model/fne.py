"""The force network ensemble of one grain: the exact distribution of its contact force.

One grain without overweight (``P_{-1} = F_{-1} = 0``) has the unknowns ``P, F, N, W`` of its
lower contact and its wall, and two balances (:func:`~.statics.balance_of_grain`), which fix
``N`` and ``W`` given ``(P, F)``.  The admissible set is a polygon in the ``(P, F)`` plane:
the paper's cones ``0 <= F <= mu P``, ``0 <= W <= sigma N`` and ``N >= 0``.  The map
``(P, F) -> (P, F, N, W)`` is affine, so its Jacobian is constant and the flat measure on the
polytope in the force coordinates is the flat measure on the polygon.  The density of ``P`` is
therefore the length of the polygon's section at ``P``, over the polygon's area: piecewise
linear, with breaks where two of the bounding lines cross.  :func:`one_grain_density`
integrates it exactly (rational and algebraic numbers; ``g`` = 1, forces in mass units).

Examples
--------
>>> import sympy as sp
>>> d = one_grain_density(mu=sp.Rational(13, 20), sigma=sp.Rational(1, 4), alpha_deg=45, mass=10)
>>> sp.nsimplify(sp.integrate(d.density, (d.P, d.support[0], d.support[1])))
1
>>> d.support  # the envelope's minimum (8.139 g, mumodel envelope) and m / cos(alpha)
(800*sqrt(2)/139, 10*sqrt(2))
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations, pairwise

import sympy as sp

from mumodel.symbolic.model.statics import balance_of_grain
from mumodel.symbolic.symbols import F, N, P, W, alpha, g, m

__all__ = ["OneGrainDensity", "one_grain_density", "one_grain_polygon"]


@dataclass(frozen=True)
class OneGrainDensity:
    """The exact law of ``P`` for one grain: ``density`` and ``cdf`` (Piecewise in ``P``) on
    ``support``, the polygon's ``area``, and its ``breaks`` (where the density bends)."""

    P: sp.Symbol
    density: sp.Expr
    cdf: sp.Expr
    support: tuple[sp.Expr, sp.Expr]
    area: sp.Expr
    breaks: tuple[sp.Expr, ...]


def one_grain_polygon(
    mu: sp.Expr, sigma: sp.Expr, alpha_deg: sp.Expr, mass: sp.Expr
) -> tuple[list[tuple[sp.Expr, sp.Expr, sp.Expr]], sp.Symbol, sp.Symbol]:
    """The polygon as rows ``(a, b, c)`` meaning ``a P + b F <= c``, and the symbols
    ``(P, F)``; ``N`` and ``W`` eliminated with the grain's balances."""
    zero = sp.Integer(0)
    p, f = sp.symbols("P F", real=True)
    a = sp.pi * sp.nsimplify(alpha_deg) / 180
    horizontal, vertical, _ = balance_of_grain(zero)
    subs = {
        P[-1]: 0, F[-1]: 0, alpha[-1]: a, alpha[0]: a, m[0]: sp.nsimplify(mass), g: 1,
        P[0]: p, F[0]: f,
    }  # fmt: skip
    sol = sp.solve([horizontal.subs(subs), vertical.subs(subs)], [N[0], W[0]], dict=True)[0]
    n_, w_ = sp.expand(sol[N[0]]), sp.expand(sol[W[0]])
    mu_, sg = sp.nsimplify(mu), sp.nsimplify(sigma)
    exprs = [-f, f - mu_ * p, -n_, -w_, w_ - sg * n_, -p]  # each <= 0
    rows = []
    for e in exprs:
        poly = sp.Poly(sp.expand(e), p, f)
        rows.append((poly.coeff_monomial(p), poly.coeff_monomial(f), -poly.coeff_monomial(1)))
    return rows, p, f


def one_grain_density(
    mu: sp.Expr, sigma: sp.Expr, alpha_deg: sp.Expr, mass: sp.Expr
) -> OneGrainDensity:
    """The exact density and distribution function of ``P`` (see the module docstring)."""
    rows, p, _ = one_grain_polygon(mu, sigma, alpha_deg, mass)
    lower = [(c - a * p) / b for a, b, c in rows if b.is_negative]  # F >= (c - a P) / b
    upper = [(c - a * p) / b for a, b, c in rows if b.is_positive]
    p_lo = [c / a for a, b, c in rows if b.is_zero and a.is_negative]
    p_hi = [c / a for a, b, c in rows if b.is_zero and a.is_positive]
    lines = lower + upper
    cands: set[sp.Expr] = set()
    for e1, e2 in combinations(lines, 2):
        cands.update(sp.solve(sp.Eq(e1, e2), p))
    cands.update(p_lo + p_hi)

    def width(x: sp.Expr) -> sp.Expr:
        return sp.nsimplify(
            sp.Min(*[u.subs(p, x) for u in upper]) - sp.Max(*[lo.subs(p, x) for lo in lower])
        )

    def inside(x: sp.Expr) -> bool:
        return all(x >= v for v in p_lo) and all(x <= v for v in p_hi) and width(x) >= 0

    pts = sorted({sp.nsimplify(sp.radsimp(x)) for x in cands if x.is_real and inside(x)},
                 key=lambda x: float(x))  # fmt: skip
    pieces, cdf_pieces = [], []
    area = sp.Integer(0)
    lengths = []
    for x0, x1 in pairwise(pts):
        mid = (x0 + x1) / 2
        lo = max(lower, key=lambda e: float(e.subs(p, mid)))
        up = min(upper, key=lambda e: float(e.subs(p, mid)))
        lengths.append((x0, x1, sp.expand(up - lo)))
    for x0, x1, ln in lengths:
        area += sp.integrate(ln, (p, x0, x1))
    area = sp.radsimp(sp.nsimplify(area))
    acc = sp.Integer(0)
    for x0, x1, ln in lengths:
        dens = sp.radsimp(sp.expand(ln / area))
        pieces.append((dens, (p >= x0) & (p <= x1)))
        cdf_pieces.append((acc + sp.integrate(dens, (p, x0, p)), (p >= x0) & (p <= x1)))
        acc = sp.radsimp(acc + sp.integrate(dens, (p, x0, x1)))
    density = sp.Piecewise(*pieces, (0, True))
    cdf = sp.Piecewise((0, p < pts[0]), *cdf_pieces, (1, True))
    return OneGrainDensity(p, density, cdf, (pts[0], pts[-1]), area, tuple(pts))
