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

from mumodel.symbolic.model.contact import pythagorean_remainder

__all__ = [
    "VERIFY_SEED",
    "Check",
    "Domain",
    "VerificationError",
    "exact_zero_at",
    "rational_identity",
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
PIECEWISE_LINEAR = "piecewise linear"
"""A linear piece shown equal, exactly, to a concave function at both ends and the middle of
its interval, hence on all of it."""


_TRIG = (sp.sin, sp.cos, sp.tan, sp.cot, sp.sec, sp.csc)

COMMON_DENOMINATOR = "lhs - rhs = 0 over a common denominator"
"""How :func:`rational_identity` proves an identity (the detail of its :class:`Check`)."""


def _angle(arg: sp.Basic) -> bool:
    """An angle variable: a symbol or an indexed symbol (``alpha[i]``)."""
    return bool(arg.is_Symbol) or isinstance(arg, sp.Indexed)


def rational_identity(diff: sp.Expr) -> str | None:
    """Prove ``diff == 0`` as an identity of rational functions, or return None.

    Every sine, cosine, tangent, ... of an angle ``x`` (a symbol or ``alpha[i]``) becomes
    ``s_x`` or ``c_x`` (or their quotients; other arguments are expanded first with
    ``expand_trig``); every other
    non-rational part (a power with a symbolic exponent, an exponential, a sum, ...) is kept
    as an independent variable.  ``diff`` is put over a common denominator and its numerator
    expanded; it is an identity when the numerator is 0 after dividing out
    ``s_x^2 + c_x^2 - 1`` (polynomial remainder in ``s_x``) and the denominator is not
    (``0/0`` is no identity).  Treating the other parts as
    independent only makes the test stricter, so a returned description is a proof (wherever
    the denominator does not vanish, as for ``simplify``); None means "not shown", never
    "false".

    Returns
    -------
    str or None
        The proof's description, or None.

    Examples
    --------
    >>> a, m = sp.symbols("alpha m", positive=True)
    >>> rational_identity(m * sp.tan(a) * sp.cos(a) - m * sp.sin(a)) is not None
    True
    >>> rational_identity(sp.sin(a)**2 + sp.cos(a)**2 - 1)
    'lhs - rhs = 0 over a common denominator, with sin^2 + cos^2 = 1'
    >>> rational_identity(m - 1) is None
    True
    """
    expr = sp.sympify(diff)
    trig = expr.atoms(*_TRIG)
    if not all(_angle(f.args[0]) for f in trig):
        expr = sp.expand_trig(expr)
        trig = expr.atoms(*_TRIG)
        if not all(_angle(f.args[0]) for f in trig):
            return None
    pairs: list[tuple[sp.Dummy, sp.Dummy]] = []
    reps: dict[sp.Expr, sp.Expr] = {}
    for x in sorted({f.args[0] for f in trig}, key=str):
        s, c = sp.Dummy(f"s_{x}"), sp.Dummy(f"c_{x}")
        pairs.append((s, c))
        reps.update(
            {
                sp.sin(x): s,
                sp.cos(x): c,
                sp.tan(x): s / c,
                sp.cot(x): c / s,
                sp.sec(x): 1 / c,
                sp.csc(x): 1 / s,
            }
        )
    num, den = sp.fraction(sp.together(expr.xreplace(reps)))
    num, den = pythagorean_remainder(num, pairs), pythagorean_remainder(den, pairs)
    if num is None or den is None or den[0] == 0:  # 0/0 is no identity: nothing is shown
        return None
    if num[0] != 0:
        return None
    return COMMON_DENOMINATOR + (", with sin^2 + cos^2 = 1" if num[1] else "")


class VerificationError(AssertionError):
    """A derivation step failed its verification; the message names the step."""


@dataclass(frozen=True)
class Check:
    """Outcome of a verification.

    Attributes
    ----------
    method : str
        ``"identity"`` (:func:`rational_identity`, or ``simplify(lhs - rhs) == 0``),
        ``"rational points"`` (exact zero
        at seeded random rational points) or ``"numeric (50 digits)"``.
    detail : str
        Human-readable description, e.g. the number of points used.
    """

    method: str
    detail: str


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

    First the difference is shown to vanish as a rational function
    (:func:`rational_identity`), else ``simplify(lhs - rhs) == 0`` is tried; if that does not
    give zero, the difference is evaluated exactly at ``points`` seeded random rational
    points (angles through ``alpha = 2 atan(t)`` with rational ``t`` in (0, 1)); if SymPy
    cannot decide exact zero, at 50 digits with mpmath.  A nonzero value at any point raises
    :class:`VerificationError`.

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
        proof = rational_identity(diff)
        if proof is not None:
            return Check(IDENTITY, proof)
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
                # not a number (a symbol left, an undefined function) or NaN decides nothing:
                # it had passed as zero
                if not value.is_number or not abs(complex(value)) <= 1e-40:
                    raise VerificationError(f"lhs - rhs = {value} at {point}")
    if undecided:
        return Check(NUMERIC, f"zero to 40 digits at {points} seeded random points")
    return Check(RATIONAL, f"exact zero at {points} seeded random rational points")
