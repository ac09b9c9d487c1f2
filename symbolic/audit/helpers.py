"""Helpers the audit entries share: display of LaTeX, reading, checking (numbers are shown by
:func:`mumodel.numeric.comparison.sig` and :func:`~mumodel.numeric.comparison.fixed`)."""

from __future__ import annotations

import math
import re
from fractions import Fraction
from typing import Any

import sympy as sp

from mumodel.numeric.limits import COEFF_MAX, RANGES, Interval
from mumodel.numeric.paper import EQUATION_NUMBERS
from mumodel.symbolic.audit.entry import MissingError
from mumodel.symbolic.derivation.checks import VerificationError, verify_equal
from mumodel.symbolic.latex.printer import paper_latex
from mumodel.symbolic.model import contact as c
from mumodel.symbolic.model.continuum import zeta_sym
from mumodel.symbolic.model.homogeneous import eta_sym, vartheta_sym
from mumodel.symbolic.parsing.safeparse import FormulaError, Relation, parse_relation
from mumodel.symbolic.symbols import alpha, i, mu, mu_w

ETA, VT = eta_sym, vartheta_sym


def eq_ref(label: str) -> str:
    """The paper's equation ``label`` by its printed number (``"eq3"`` -> ``"eq. (4)"``)."""
    return f"eq. ({EQUATION_NUMBERS[label]})" if label in EQUATION_NUMBERS else f"eq. ({label})"


def tex(expr: sp.Basic) -> str:
    return f"${paper_latex(expr)}$"


def paper_source_tex(latex: str) -> str:
    """The paper's LaTeX for display: ``\\f`` spelled ``\\frac``, ``tg`` as ``\\tan``."""
    s = re.sub(r"\\f(?![A-Za-z])", r"\\frac", latex)
    s = re.sub(r"(?<![A-Za-z\\])tg(?![A-Za-z])", r"\\tan ", s)
    return "$" + re.sub(r"\s+", " ", s).strip() + "$"


def equal_or_reason(lhs: sp.Expr, rhs: sp.Expr, **kw: Any) -> tuple[bool, str]:
    try:
        chk = verify_equal(lhs, rhs, **kw)
    except VerificationError as exc:
        return False, str(exc)
    return True, f"{chk.method}: {chk.detail}"


def scalarize(*exprs: sp.Expr) -> tuple[list[sp.Expr], list[sp.Symbol], dict[Any, Any]]:
    """Replace Indexed atoms by plain symbols so that :func:`verify_equal` can sample them."""
    atoms: set[sp.Indexed] = set()
    for e in exprs:
        atoms |= e.atoms(sp.Indexed)
    mapping: dict[sp.Indexed, sp.Symbol] = {}
    angles: list[sp.Symbol] = []
    domain: dict[Any, Any] = {}
    for a in sorted(atoms, key=str):
        name = f"{a.base}_{str(a.indices[0]).replace(' ', '')}"
        s = sp.Symbol(name, positive=True)
        mapping[a] = s
        if str(a.base) == "alpha":
            angles.append(s)
        elif str(a.base) == "mu":
            domain[s] = (Fraction(1, 50), Fraction(1, 10))
    out = [e.xreplace(mapping) for e in exprs]
    return out, angles, domain


def read_relation(text: str, table: Any) -> Relation:
    try:
        return parse_relation(text, table, max_chars=5000)
    except FormulaError as exc:
        raise MissingError(f"the printed formula could not be read: {exc}") from None


def printed_value(expr: sp.Expr, what: str) -> float:
    """``float(expr)`` of a printed formula at numbers, or :class:`MissingError` when it has
    no finite real value there (a paper whose formula divides by zero, say).

    Examples
    --------
    >>> printed_value(sp.Rational(3, 2), "x")
    1.5
    >>> printed_value(sp.sqrt(-1), "eq. (6)")
    Traceback (most recent call last):
    ...
    mumodel.symbolic.audit.entry.MissingError: eq. (6) as printed has no finite real value here
    """
    try:
        value = complex(expr)
    except (TypeError, ValueError):
        value = complex("nan")
    if value.imag != 0 or not math.isfinite(value.real):
        raise MissingError(f"{what} as printed has no finite real value here")
    return value.real


AUDIT_GRAINS_MAX = 200
"""Most grains a column the paper describes may have for the audit: Fig. 6's statement is
judged on a column of 200 grains (the paper prints 50)."""

PRINTED = {
    "grains": Interval(1, AUDIT_GRAINS_MAX, integer=True),
    "configurations": Interval(1, 10_000, integer=True),  # the paper averages over 100
    "pi over": Interval(3, 10**6, integer=True),  # alpha = pi/n below 90 degrees
    "mass": RANGES["solve"]["mass"],
    "overweight": Interval(0.0, RANGES["solve"]["overweight"].hi, lo_open=True, unit="g"),
    "coefficient": Interval(0.0, COEFF_MAX),
    "b": Interval(-COEFF_MAX, COEFF_MAX),
    "step": Interval(1e-3, COEFF_MAX),  # at most a few thousand members of a family
}
"""The range of each kind of number the audit reads from the paper and computes with: a
paper whose values lie outside gets its entries "not read" (with the reason) instead of an
error, a NaN or a run without end."""


def printed_number(text: str, what: str, kind: str) -> float:
    """The number ``text`` the paper prints for ``what``, in the range :data:`PRINTED` gives
    for ``kind``, or :class:`MissingError` saying why not (the patterns take digits and
    dots: ``80.8.8`` is no number).

    Examples
    --------
    >>> printed_number("50", "the grains of Sec. 2.2", "grains")
    50.0
    >>> printed_number("0", "the overweight of Fig. 4", "overweight")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    mumodel.symbolic.audit.entry.MissingError: the overweight of Fig. 4 must lie in (0, ...
    """
    try:
        value = float(text)
    except ValueError:
        raise MissingError(f"{what} '{text}' is not a number") from None  # LaTeX as printed
    if value not in PRINTED[kind]:
        raise MissingError(f"{what} must lie in {PRINTED[kind]} for the audit (got {text})")
    return value


UNIT = r"(?:\(?g\)?\$|\$\(?g\)?|\(?g\)?)"
"""The unit gram after a number in squeezed prose (:func:`~mumodel.symbolic.parsing.source.squeeze`
writes every way of setting it as ``g``): inside the math, after it, or in prose, with or
without parentheses."""


def find_statement(pattern: str, text: str, what: str) -> re.Match[str]:
    m = re.search(pattern, text)
    if m is None:
        raise MissingError(f"the statement of {what} was not found in the paper")
    return m


HOM_DOMAIN = {
    ETA: (Fraction(1), Fraction(5)),
    mu_w: (Fraction(1, 50), Fraction(1, 2)),
}
# for formulas in the homogeneous coefficients vartheta and zeta as well
LAMBDA_DOMAIN = {**HOM_DOMAIN, VT: (1, 3), zeta_sym: (1, 3)}


def contact_coefficients() -> tuple[sp.Expr, sp.Expr]:
    """Horizontal (towards the wall) and vertical components per unit normal force."""
    a = alpha[i]
    unit = c.lower_normal(a) + mu[i] * c.lower_tangent(a)
    return sp.expand(-unit[0]), sp.expand(unit[1])
