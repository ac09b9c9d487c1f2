"""Contact geometry and the paper's contact functions vartheta, theta and eta.

Frame of a grain (its *local frame*): ``x`` points horizontally away from the wall the grain
touches, ``y`` points up.  Grain ``i`` touches grain ``i+1`` below it and grain ``i-1`` above
it, both on the side away from its wall; the line of centres of contact ``i`` makes the angle
``alpha[i]`` with the vertical.  Grains alternate between the two walls, so the local frame of
grain ``i+1`` is the mirror image (``x -> -x``) of that of grain ``i``.
"""

from __future__ import annotations

import sympy as sp

__all__ = [
    "eta_of",
    "lower_normal",
    "lower_point",
    "lower_tangent",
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
