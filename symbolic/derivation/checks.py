"""Verification of symbolic equalities: identities, exact rational points, 50-digit numerics.

Every displayed equation of a derivation passes through :func:`verify_equal` before it may
be rendered.  The function returns a :class:`Check` that names the method that succeeded, so a
reader of the LaTeX can see *how* an equation was verified.
"""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction

import mpmath
import sympy as sp

__all__ = [
    "VERIFY_SEED",
    "Check",
    "Domain",
    "VerificationError",
    "exact_zero_at",
    "rational_points",
    "verify_equal",
]

VERIFY_SEED = 2026
"""Seed of the random rational points of every point check (derivation, audit, formulas)."""

Domain = Mapping[sp.Symbol, tuple[Fraction, Fraction]]
"""Open intervals ``(lo, hi)`` per symbol from which rational test points are drawn."""

IDENTITY = "identity"
RATIONAL = "rational points"
NUMERIC = "numeric (50 digits)"


class VerificationError(AssertionError):
    """A derivation step failed its verification; the message names the step."""


@dataclass(frozen=True)
class Check:
    """Outcome of a verification.

    Attributes
    ----------
    method : str
        ``"identity"`` (``simplify(lhs - rhs) == 0``), ``"rational points"`` (exact zero
        at seeded random rational points) or ``"numeric (50 digits)"``.
    detail : str
        Human-readable description, e.g. the number of points used.
    """

    method: str
    detail: str

    def sentence(self) -> str:
        """One sentence describing the check, for the LaTeX margin.

        Examples
        --------
        >>> Check("identity", "simplify(lhs - rhs) = 0").sentence()
        'Verified: identity, simplify(lhs - rhs) = 0.'
        """
        return f"Verified: {self.method}, {self.detail}."


def rational_points(
    symbols: Sequence[sp.Symbol], domain: Domain, count: int, seed: int
) -> list[dict[sp.Symbol, sp.Rational]]:
    """Seeded random rational points inside ``domain``.

    Symbols without an entry in ``domain`` are drawn from ``(1/10, 3)``.  Angles are drawn as
    ``tan(alpha/2) = t`` rational, so that sine, cosine and tangent stay rational.

    Examples
    --------
    >>> x = sp.Symbol("x")
    >>> pts = rational_points([x], {x: (Fraction(1), Fraction(2))}, 2, seed=1)
    >>> all(1 < p[x] < 2 for p in pts)
    True
    """
    rng = random.Random(seed)
    points = []
    for _ in range(count):
        point: dict[sp.Symbol, sp.Rational] = {}
        for s in symbols:
            lo, hi = domain.get(s, (Fraction(1, 10), Fraction(3)))
            q = rng.randint(7, 97)
            num = rng.randint(1, q - 1)
            value = lo + (hi - lo) * Fraction(num, q)
            point[s] = sp.Rational(value.numerator, value.denominator)
        points.append(point)
    return points


def _exact_value(expr: sp.Expr, point: Mapping[sp.Symbol, sp.Expr]) -> sp.Expr:
    value = sp.expand_trig(expr.xreplace(dict(point)))
    return sp.expand_log(sp.radsimp(sp.together(value)), force=True)


def exact_zero_at(expr: sp.Expr, point: Mapping[sp.Symbol, sp.Expr]) -> bool | None:
    """Whether ``expr`` is exactly zero at ``point``; ``None`` if SymPy cannot decide.

    Examples
    --------
    >>> x = sp.Symbol("x")
    >>> exact_zero_at(x**2 - 1, {x: sp.Integer(1)})
    True
    >>> exact_zero_at(x**2 - 1, {x: sp.Integer(2)})
    False
    """
    value = sp.simplify(_exact_value(expr, point))
    if value == 0:
        return True
    if value.is_number and value.is_zero is False:
        return False
    return None


def verify_equal(
    lhs: sp.Expr,
    rhs: sp.Expr,
    *,
    domain: Domain | None = None,
    angles: Sequence[sp.Symbol] = (),
    points: int = 6,
    seed: int = VERIFY_SEED,
    try_identity: bool = True,
) -> Check:
    """Verify ``lhs == rhs`` and say how.

    First ``simplify(lhs - rhs) == 0`` is tried; if that does not give zero, the difference is
    evaluated exactly at ``points`` seeded random rational points (angles through
    ``alpha = 2 atan(t)`` with rational ``t`` in (0, 1)); if SymPy cannot decide exact zero, at
    50 digits with mpmath.  A nonzero value at any point raises :class:`VerificationError`.

    Parameters
    ----------
    lhs, rhs : sympy.Expr
        The two sides.
    domain : mapping, optional
        Open rational intervals for the free symbols (see :data:`Domain`).
    angles : sequence of sympy.Symbol
        Free symbols that are angles in (0, pi/2).
    points : int
        Number of random points.
    seed : int
        Seed of the point generator.
    try_identity : bool
        Skip the simplification attempt when ``False`` (for large expressions).

    Returns
    -------
    Check

    Examples
    --------
    >>> a = sp.Symbol("a", positive=True)
    >>> verify_equal(sp.sin(a)**2 + sp.cos(a)**2, sp.Integer(1)).method
    'identity'
    >>> verify_equal(a, a + 1)
    Traceback (most recent call last):
    ...
    mumodel.symbolic.derivation.checks.VerificationError: lhs - rhs = -1 is not zero
    """
    diff = sp.sympify(lhs) - sp.sympify(rhs)
    if try_identity:
        simplified = sp.simplify(diff)
        if simplified == 0:
            return Check(IDENTITY, "simplify(lhs - rhs) = 0")
        if simplified.is_number and simplified.is_zero is False:
            raise VerificationError(f"lhs - rhs = {simplified} is not zero")
    free = sorted(diff.free_symbols, key=lambda s: s.name)
    dom = dict(domain or {})
    angle_set = set(angles)
    plain = [s for s in free if s not in angle_set]
    pts = rational_points(plain, dom, points, seed)
    tvals = rational_points(
        [a for a in free if a in angle_set],
        {a: (Fraction(1, 20), Fraction(19, 20)) for a in angle_set},
        points,
        seed + 1,
    )
    undecided = 0
    for p, tv in zip(pts, tvals, strict=True):
        point: dict[sp.Symbol, sp.Expr] = dict(p)
        point.update({a: 2 * sp.atan(t) for a, t in tv.items()})
        verdict = exact_zero_at(diff, point)
        if verdict is False:
            raise VerificationError(f"lhs - rhs is not zero at {point}")
        if verdict is None:
            undecided += 1
            with mpmath.workdps(50):
                value = sp.N(diff.xreplace(point), 50)
                if value.is_number and abs(complex(value)) > 1e-40:
                    raise VerificationError(f"lhs - rhs = {value} at {point}")
    if undecided:
        return Check(NUMERIC, f"zero to 40 digits at {points} seeded random points")
    return Check(RATIONAL, f"exact zero at {points} seeded random rational points")
