"""Contact geometry and the paper's contact functions vartheta, theta and eta.

Frame of a grain (its *local frame*): ``x`` points horizontally away from the wall the grain
touches, ``y`` points up.  Grain ``i`` touches grain ``i+1`` below it and grain ``i-1`` above
it, both on the side away from its wall; the line of centres of contact ``i`` makes the angle
``alpha[i]`` with the vertical.  Grains alternate between the two walls, so the local frame of
grain ``i+1`` is the mirror image (``x -> -x``) of that of grain ``i``.
"""

from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

__all__ = [
    "eta_of",
    "lower_normal",
    "lower_point",
    "lower_tangent",
    "pythagorean",
    "pythagorean_remainder",
    "theta_of",
    "upper_normal",
    "upper_point",
    "upper_tangent",
    "vartheta_of",
]


def lower_normal(a: sp.Expr) -> sp.Matrix:
    """Unit normal of the force that the grain below exerts on a grain (local frame)."""
    return sp.Matrix([-sp.sin(a), sp.cos(a)])


def lower_tangent(a: sp.Expr) -> sp.Matrix:
    """Unit tangent along which friction from the grain below acts (up the contact plane)."""
    return sp.Matrix([sp.cos(a), sp.sin(a)])


def lower_point(a: sp.Expr, radius: sp.Expr) -> sp.Matrix:
    """Contact point with the grain below, relative to the grain's centre."""
    return radius * sp.Matrix([sp.sin(a), -sp.cos(a)])


def upper_normal(a: sp.Expr) -> sp.Matrix:
    """Unit normal of the force that the grain above exerts on a grain (local frame)."""
    return sp.Matrix([-sp.sin(a), -sp.cos(a)])


def upper_tangent(a: sp.Expr) -> sp.Matrix:
    """Unit tangent along which friction from the grain above acts (down the contact plane)."""
    return sp.Matrix([sp.cos(a), -sp.sin(a)])


def upper_point(a: sp.Expr, radius: sp.Expr) -> sp.Matrix:
    """Contact point with the grain above, relative to the grain's centre."""
    return radius * sp.Matrix([sp.sin(a), sp.cos(a)])


def vartheta_of(mu: sp.Expr, a: sp.Expr) -> sp.Expr:
    """The paper's :math:`\\vartheta = \\sin\\alpha - \\mu\\cos\\alpha`.

    Examples
    --------
    >>> vartheta_of(sp.Integer(0), sp.pi / 2)
    1
    """
    return sp.sin(a) - mu * sp.cos(a)


def theta_of(mu: sp.Expr, a: sp.Expr) -> sp.Expr:
    """The paper's :math:`\\theta = \\cos\\alpha + \\mu\\sin\\alpha`."""
    return sp.cos(a) + mu * sp.sin(a)


def eta_of(mu: sp.Expr, a: sp.Expr) -> sp.Expr:
    """The paper's :math:`\\eta = (1 + \\mu\\tan\\alpha)/(\\tan\\alpha - \\mu)`.

    Examples
    --------
    >>> eta_of(sp.Integer(0), sp.pi / 4)
    1
    """
    return (1 + mu * sp.tan(a)) / (sp.tan(a) - mu)


def pythagorean_remainder(
    expr: sp.Expr, pairs: Sequence[tuple[sp.Symbol, sp.Symbol]]
) -> tuple[sp.Expr, bool] | None:
    """``expr`` expanded and reduced modulo every ``s^2 + c^2 - 1``, and whether that
    reduction was needed; None when ``expr`` is not a polynomial in the ``s``.

    ``pairs`` are the ``(s, c)`` that stand for the sine and cosine of one angle; the
    remainder is taken in ``s``, so the result has degree below 2 in every ``s``, a normal
    form: two polynomials are equal on the unit circles exactly when their remainders are.

    Examples
    --------
    >>> s, c, u = sp.symbols("s c u")
    >>> pythagorean_remainder(u * s**2 + u * c**2, [(s, c)])
    (u, True)
    """
    out = sp.expand(expr)
    if out == 0 or not any(out.has(s) for s, _ in pairs):
        return out, False
    sines = {s: c for s, c in pairs if out.has(s)}
    if not out.is_polynomial(*sines):
        return None
    # s^k = s^(k mod 2) (1 - c^2)^(k div 2) modulo s^2 + c^2 - 1: the remainder in every s
    powers = {
        p: p.base ** (p.exp % 2) * (1 - sines[p.base] ** 2) ** (p.exp // 2)
        for p in out.atoms(sp.Pow)
        if p.base in sines and p.exp >= 2
    }
    return sp.expand(out.xreplace(powers)), True


def pythagorean(expr: sp.Expr) -> sp.Expr:
    """``expr``, a polynomial in the sines and cosines of angles, with ``sin^2 + cos^2 = 1``.

    The exact and fast counterpart of ``expand(trigsimp(expand(expr)))`` for the balances
    and torques of a grain (:func:`pythagorean_remainder` with the sine of each angle as
    the variable): the result is expanded and has no ``sin(x)**2``.

    Examples
    --------
    >>> a, u = sp.symbols("alpha u")
    >>> pythagorean(u * sp.sin(a) ** 2 + u * sp.cos(a) ** 2 - sp.sin(a))
    u - sin(alpha)
    """
    angles = sorted({f.args[0] for f in expr.atoms(sp.sin, sp.cos)}, key=str)
    dummies = [(sp.Dummy("s"), sp.Dummy("c")) for _ in angles]
    forward = {}
    for x, (s, c) in zip(angles, dummies, strict=True):
        forward.update({sp.sin(x): s, sp.cos(x): c})
    reduced = pythagorean_remainder(expr.xreplace(forward), dummies)
    if reduced is None:
        raise ValueError(f"not a polynomial in sines and cosines: {expr}")
    back = {v: k for k, v in forward.items()}
    return sp.expand(reduced[0].xreplace(back))
