"""``check-formula``: is a user's LaTeX formula the model's result ``NAME``?

The formula is read by :mod:`mumodel.symbolic.parsing.safeparse` (screened, normalised, parsed
with SymPy's strict LaTeX parser, rebuilt from a whitelist -- never executed) and compared with
the model's result (:func:`mumodel.symbolic.derivation.results`, the results ``derive()`` verifies):

1. the paper's notation is replaced by its definitions (``eta``, ``vartheta``, ``theta``,
   ``zeta``, ``rho = m zeta/d``, ``lambda``), so a formula may use it or primitive symbols only;
2. ``formula - model`` is shown to vanish as a rational function
   (:func:`~mumodel.symbolic.derivation.checks.rational_identity`), else
   ``sympy.simplify(formula - model)`` is tried; each under a time bound (``simplify_seconds``);
3. otherwise (or for the closed form ``P``, which contains sums and products) both sides are
   evaluated at seeded random points of the admissible domain -- exactly in rational
   arithmetic where SymPy can decide, else at 50 digits -- and the verdict says which;
4. for ``P``, whose points are columns of a few sizes, an induction on ``i`` then proves the
   formula for every size when it can (:func:`_induction`); the verdict says whether it did.

All of the work on the untrusted formula runs in a child process (``multiprocessing``, forked)
with its address space capped, killed after ``timeout`` seconds, so neither the parser nor
SymPy can hang the caller or exhaust its memory.  It is its own process, never a pool's
worker: the bound must hold even where a pool would run its tasks in process.

Admissible domain of the random points: ``0 < alpha < pi/2`` (``alpha = 2 atan(t)``, ``t``
rational in (1/20, 19/20)), ``0 < mu < tan(alpha)``, ``0 < mu_w < eta``, and positive
``d, h, m, g, P_0``; per contact of the indexed results likewise, with ``sigma_i`` in (1/50, 1/2).
"""

from __future__ import annotations

import itertools
import math
import multiprocessing
import os
import random
import signal
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import sympy as sp

from mumodel.numeric.errors import ParameterError, check_int, finite_real, shown
from mumodel.numeric.limits import RANGES, check_seed
from mumodel.numeric.paper import equation_number
from mumodel.numeric.pool import default_stop_signals, die_with
from mumodel.symbolic.derivation import result
from mumodel.symbolic.derivation.checks import VERIFY_SEED, exact_zero_at, rational_identity
from mumodel.symbolic.latex.printer import paper_latex
from mumodel.symbolic.model import contact as c
from mumodel.symbolic.model.continuum import htilde_sym, zeta_paper, zeta_sym
from mumodel.symbolic.model.finite_sums import (
    fresh_bound,
    normal_form,
    opaque,
    shifted_down,
    written_out,
)
from mumodel.symbolic.model.homogeneous import eta_h, eta_sym, theta_h, vartheta_h, vartheta_sym
from mumodel.symbolic.model.recursion import eta, theta, vartheta
from mumodel.symbolic.parsing.safeparse import (
    MAX_CHARS,
    FormulaError,
    SymbolTable,
    load_parser,
    parse_relation,
    screen,
)
from mumodel.symbolic.parsing.tables import LAMBDA, THETA_H, homogeneous_table, indexed_table
from mumodel.symbolic.symbols import P, alpha, alpha_s, d, i, m_s, mu, mu_s, mu_w, rho

__all__ = ["TARGETS", "FormulaError", "FormulaVerdict", "check_formula"]

TARGETS: Mapping[str, str] = {
    "P": f"closed form of the contact force P_{{i,i+1}} (eq. ({equation_number('eq3')}))",
    "recursion": f"P_{{i,i+1}} in terms of P_{{i-1,i}} (N_i eliminated from eq. "
    f"({equation_number('eq2')}))",
    "eta": "eta = (1 + mu tan alpha)/(tan alpha - mu)",
    "vartheta": "vartheta = sin alpha - mu cos alpha",
    "theta": "theta = cos alpha + mu sin alpha",
    "zeta": "zeta = (1 + sin alpha)/cos alpha",
    "saturation": "saturation value of P: m g/(2 mu_w vartheta)",
    "decay": "decay of the gap to saturation per grain: (eta - mu_w)/(eta + mu_w)",
    "htilde": "effective height consistent with the discrete solution: h/(vartheta(eta + mu_w))",
    "lambda": f"the paper's lambda (eq. ({equation_number('lambda')})), a length in the "
    "effective height",
    "lambda_depth": "decay length in real depth: d/(zeta ln((eta+mu_w)/(eta-mu_w)))",
    "kJ": f"the paper's Janssen coefficient (eq. ({equation_number('kj')}))",
    "kJ_depth": "Janssen coefficient from the decay length in depth",
}
"""Names accepted by ``--against`` and what they are."""

_INDEXED = ("P", "recursion")


@dataclass(frozen=True)
class FormulaVerdict:
    """Outcome of :func:`check_formula`.

    Attributes
    ----------
    name : str
        The model's result that was compared.
    equal : bool
        Whether the formula equals it.
    method : str
        How: an identity (``"identity (rational function)"``, ``"identity (simplification)"``,
        ``"identity for every column size ..."``), or evaluation at random points (exact or 50
        digits).
    detail : str
        For a difference: the point and both values; else a short confirmation.
    formula : str
        The formula as understood (LaTeX, definitions substituted).
    model : str
        The model's result (LaTeX).
    """

    name: str
    equal: bool
    method: str
    detail: str
    formula: str
    model: str

    @property
    def proven(self) -> bool:
        """Whether equality is proven (an identity), not only seen at the tested points."""
        return self.equal and self.method.startswith("identity")


# -- definitions and tables --------------------------------------------------------------------


def _homogeneous_definitions() -> dict[sp.Symbol, sp.Expr]:
    return {
        eta_sym: eta_h,
        vartheta_sym: vartheta_h,
        THETA_H: theta_h,
        zeta_sym: zeta_paper,
        rho: m_s * zeta_paper / d,
        LAMBDA: result("lambda"),
        htilde_sym: result("htilde"),
    }


def _contact_definitions(expr: sp.Expr) -> sp.Expr:
    """Replace the abstract ``eta[j]``, ``vartheta[j]``, ``theta[j]`` by their definitions."""
    rules: dict[sp.Expr, sp.Expr] = {}
    for a in expr.atoms(sp.Indexed):
        j = a.indices[0]
        if a.base == eta:
            rules[a] = c.eta_of(mu[j], alpha[j])
        elif a.base == vartheta:
            rules[a] = c.vartheta_of(mu[j], alpha[j])
        elif a.base == theta:
            rules[a] = c.theta_of(mu[j], alpha[j])
    return expr.xreplace(rules)


def _table(name: str) -> SymbolTable:
    if name in _INDEXED:
        return indexed_table()
    return homogeneous_table()


# -- random admissible points ------------------------------------------------------------------


@dataclass(frozen=True)
class _Angle:
    t: sp.Rational

    @property
    def sin(self) -> sp.Rational:
        return 2 * self.t / (1 + self.t**2)

    @property
    def cos(self) -> sp.Rational:
        return (1 - self.t**2) / (1 + self.t**2)

    @property
    def tan(self) -> sp.Rational:
        return 2 * self.t / (1 - self.t**2)

    @property
    def value(self) -> sp.Expr:
        return 2 * sp.atan(self.t)


def _rational(rng: random.Random, lo: Fraction, hi: Fraction) -> sp.Rational:
    q = rng.randint(7, 97)
    value = lo + (hi - lo) * Fraction(rng.randint(1, q - 1), q)
    return sp.Rational(value.numerator, value.denominator)


def _point(
    expr_atoms: set[sp.Basic], rng: random.Random
) -> tuple[dict[Any, Any], dict[Any, _Angle]]:
    """Values for the free symbols and Indexed atoms of an expression, in the domain."""
    values: dict[Any, Any] = {}
    angles: dict[Any, _Angle] = {}
    unit = (Fraction(1, 20), Fraction(19, 20))

    def angle(key: Any) -> _Angle:
        if key not in angles:
            angles[key] = _Angle(_rational(rng, *unit))
        return angles[key]

    # angles first, then friction below tan(alpha), then wall friction below eta
    for a in sorted(expr_atoms, key=str):
        if a == alpha_s or (isinstance(a, sp.Indexed) and a.base == alpha):
            angle(a)
    for a in sorted(expr_atoms, key=str):
        if a == mu_s:
            values[a] = _rational(rng, *unit) * angle(alpha_s).tan
        elif isinstance(a, sp.Indexed) and a.base == mu:
            values[a] = _rational(rng, *unit) * angle(alpha[a.indices[0]]).tan
    for a in sorted(expr_atoms, key=str):
        if a in values or a in angles:
            continue
        if a == mu_w:
            u = values.get(mu_s)
            if u is None:
                u = _rational(rng, *unit) * angle(alpha_s).tan
                values[mu_s] = u
            t = angle(alpha_s).tan
            eta_v = (1 + u * t) / (t - u)
            values[a] = _rational(rng, *unit) * eta_v
        elif isinstance(a, sp.Indexed) and str(a.base) == "sigma":
            values[a] = _rational(rng, Fraction(1, 50), Fraction(1, 2))
        else:
            values[a] = _rational(rng, Fraction(1, 10), Fraction(3))
    return values, angles


def _substitute(expr: sp.Expr, values: Mapping[Any, Any], angles: Mapping[Any, _Angle]) -> sp.Expr:
    rules: dict[Any, Any] = {}
    for key, ang in angles.items():
        rules[sp.sin(key)] = ang.sin
        rules[sp.cos(key)] = ang.cos
        rules[sp.tan(key)] = ang.tan
    out = expr.xreplace(rules)
    return out.xreplace({**dict(values), **{k: a.value for k, a in angles.items()}})


def _describe_point(values: Mapping[Any, Any], angles: Mapping[Any, _Angle]) -> str:

    parts = [
        f"{paper_latex(k)} = {v} ({float(v):.6g})" if not isinstance(v, int) else f"{k} = {v}"
        for k, v in sorted(values.items(), key=lambda kv: str(kv[0]))
    ]
    parts += [
        f"{paper_latex(k)} = 2 atan({a.t}) ({math.degrees(2 * math.atan(float(a.t))):.4g} deg)"
        for k, a in sorted(angles.items(), key=lambda kv: str(kv[0]))
    ]
    return ", ".join(parts)


# -- the comparison (runs in the child) --------------------------------------------------------


class _TimeoutError(Exception):
    pass


def _within(seconds: float, fn: Callable[[sp.Expr], Any], expr: sp.Expr) -> Any:
    """``fn(expr)``, or None when it takes more than ``seconds``."""

    def handler(signum: int, frame: Any) -> None:
        raise _TimeoutError

    old = signal.signal(signal.SIGALRM, handler)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        return fn(expr)
    except _TimeoutError:
        return None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _free_atoms(expr: sp.Expr) -> set[sp.Basic]:
    """Indexed atoms and plain symbols to be given values (not index variables, not labels)."""
    indexed = expr.atoms(sp.Indexed)
    out: set[sp.Basic] = set(indexed)
    out |= {s for s in expr.free_symbols if not isinstance(s, sp.Indexed)}
    out -= {a for idx in indexed for a in idx.indices[0].free_symbols}
    out -= {idx.base.label for idx in indexed}
    return {s for s in out if not (isinstance(s, sp.Symbol) and s.is_integer)}


def _written_out(expr: sp.Expr, size: sp.Integer) -> sp.Expr:
    """``expr`` for a column of ``size + 1`` grains (``i = size``), its sums and products
    written out."""
    out = written_out(expr.subs(i, size))
    return out.doit() if out.has(sp.Sum, sp.Product) else out


def _value(expr: sp.Expr) -> complex:
    return complex(sp.N(expr, 50))


CLOSER_DIGITS = (120, 400)
"""Digits of the evaluations that follow one at 50 whose difference looked like zero: a
formula that differs from the model by 1e-45, say, is told apart here, before an exact
simplification (which can take minutes on such a constant) is tried."""


def _grains(count: int) -> str:
    return f"{count} grain" if count == 1 else f"{count} grains"


def _nonzero_when_closer(at: sp.Expr, scale: float) -> bool:
    """Whether ``at`` (a number) is clearly not zero at :data:`CLOSER_DIGITS` digits: larger
    than ``10^(20 - digits)`` times ``scale`` (SymPy's evaluation controls its error, and 20
    digits of margin absorb what it cannot)."""
    for digits in CLOSER_DIGITS:
        size = sp.Abs(sp.N(at, digits))
        if size.is_Number and bool(
            size > sp.Float(scale, digits) * sp.Float(10, digits) ** (20 - digits)
        ):
            return True
    return False


def _first_difference(
    cand: sp.Expr,
    model: sp.Expr,
    cases: list[sp.Integer | None],
    points: int,
    rng: random.Random,
    method_note: str,
) -> tuple[dict[str, Any] | None, int, int]:
    """Evaluate ``cand - model`` at random admissible points (``points`` in all, at least two a
    case; a case is a column size ``i``, or None); the verdict at the first point where they
    differ (None if there is none), the number of points decided in 50 digits rather than
    exactly, and the number of points evaluated."""
    numeric = 0
    total = 0
    for case in cases:
        c_expr = cand if case is None else _written_out(cand, case)
        m_expr = model if case is None else _written_out(model, case)
        if case is not None:
            c_expr, m_expr = _contact_definitions(c_expr), _contact_definitions(m_expr)
        diff = c_expr - m_expr
        atoms = _free_atoms(c_expr) | _free_atoms(m_expr)
        per_case = max(2, points // len(cases))
        for _ in range(per_case):
            values, angles = _point(atoms, rng)
            at = _substitute(diff, values, angles)
            dv = _value(at)
            mv = _value(_substitute(m_expr, values, angles))
            if not (math.isfinite(abs(dv)) and math.isfinite(abs(mv))):
                raise FormulaError("the formula or the model is not finite at a test point")
            verdict: bool | None = abs(dv) <= 1e-30 * max(1.0, abs(mv))
            if verdict and _nonzero_when_closer(at, max(1.0, abs(mv))):
                verdict = False
            if verdict:
                exact = exact_zero_at(at, {})
                if exact is None:
                    numeric += 1
                else:
                    verdict = exact
            total += 1
            if not verdict:
                fv = _value(_substitute(c_expr, values, angles))
                where = _describe_point(values, angles)
                if case is not None:
                    where = f"i = {case} ({_grains(int(case) + 1)}), " + where
                return (
                    {
                        "equal": False,
                        "method": "evaluation at random points of the admissible domain "
                        f"({method_note})",
                        "detail": f"at {where}: the formula gives {_fmt(fv)}, the model {_fmt(mv)}"
                        + (f" (formula minus model: {_fmt(dv)})" if _fmt(fv) == _fmt(mv) else ""),
                    },
                    numeric,
                    total,
                )
    return None, numeric, total


def _compare(
    latex: str,
    name: str,
    target: sp.Expr,
    defs: Mapping[sp.Symbol, sp.Expr],
    simplify_seconds: float,
    points: int,
    seed: int,
) -> dict[str, Any]:

    rel = parse_relation(latex, _table(name))
    if rel.lhs is not None:
        raise FormulaError(
            "the left side of '=' must be a name ('k_J = formula'), not an expression; "
            "give the formula alone or as NAME = formula"
        )
    cand = rel.rhs
    if name in _INDEXED:
        cand = _contact_definitions(cand)
        model = _contact_definitions(target)
    else:
        cand = cand.xreplace(dict(defs))
        model = target
    if not isinstance(cand, sp.Expr) or cand.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise FormulaError("the formula is not a finite expression")
    unbound = sorted(str(v) for v in cand.free_symbols if v.is_integer and v != i)
    if unbound:
        raise FormulaError(
            f"the index {unbound[0]} is not the variable of a sum or product around it (a "
            "formula may hold i, and k, n, i_1, i_2 only as the variables of its sums and "
            "products)"
        )
    open_ended = [
        lim for op in cand.atoms(sp.Sum, sp.Product) for lim in op.limits
        if not all(bound.is_number for bound in lim[1:])
    ]  # fmt: skip
    if name != "P" and open_ended:
        raise FormulaError(
            f"sums and products (\\sum, \\prod) up to a symbol are compared only against P, "
            f"the closed form over a column (got one against {name})"
        )
    out: dict[str, Any] = {"formula": paper_latex(cand), "model": paper_latex(model)}
    if name == "P":
        # every sum and product its own variable: a value put into a body never captures one
        # (a sum over k inside one over n whose limits hold k looked proven, 12 grains on);
        # the model's renamed alike, so that their terms written out are shared
        cand, model = fresh_bound(cand), fresh_bound(model)
    if name != "P":
        # a formula that differs shows it at the first point, in a small part of the time a
        # simplification takes to give up on it
        probe, _, _ = _first_difference(
            cand, model, [None], 1, random.Random(seed), "a difference found before simplifying"
        )
        if probe is not None:
            return {**out, **probe}
        proof = _within(simplify_seconds, rational_identity, cand - model)
        if proof is not None:
            detail = proof.replace("lhs - rhs", "formula - model")
            return {
                **out,
                "equal": True,
                "method": "identity (rational function)",
                "detail": detail,
            }
        simplified = _within(simplify_seconds, sp.simplify, cand - model)
        if simplified is not None and simplified == 0:
            return {**out, "equal": True, "method": "identity (simplification)", "detail": ""}
        method_note = (
            f"simplification did not finish within {simplify_seconds:g} s"
            if simplified is None
            else "simplification did not reduce the difference to 0"
        )
    rng = random.Random(seed)
    cases: list[sp.Integer | None] = [None]
    if name == "P":
        # every column of 1..5 grains and two random longer ones (a formula could agree on
        # any finite set of sizes; the verdict names the sizes tested)
        sizes = [*range(5), *sorted(rng.sample(range(5, 16), 2))]
        cases = [sp.Integer(j) for j in sizes]
        columns = ", ".join(str(j + 1) for j in sizes)
        method_note = (
            f"sums and products evaluated for columns of {columns} grains (equality for other "
            "sizes is not proven)"
        )
    difference, numeric, total = _first_difference(cand, model, cases, points, rng, method_note)
    if difference is not None:
        return {**out, **difference}
    how = (
        "exact rational arithmetic"
        if numeric == 0
        else (f"exact where decidable, 50 digits at {numeric} of them")
    )
    if name == "P":
        proof = _within(simplify_seconds, _induction, cand)
        if proof is not None:
            return {
                **out,
                "equal": True,
                "method": "identity for every column size where the formula is defined "
                "(induction on i)",
                "detail": f"{proof}; and equal at {total} random points of the admissible "
                f"domain ({how}) for columns of {columns} grains",
            }
        method_note = (
            f"sums and products evaluated for columns of {columns} grains (equality for other "
            f"sizes is not proven: no proof by induction on i was found within "
            f"{simplify_seconds:g} s)"
        )
    return {
        **out,
        "equal": True,
        "method": f"equal at {total} random points of the admissible domain ({how}); {method_note}",
        "detail": "",
    }


def _peeled_agrees(peeled: sp.Expr, cand: sp.Expr, start: int) -> bool:
    """Whether the peeled formula has the formula's value for the three column sizes from
    ``i = start`` on, where the peel holds, at a seeded rational point: the peeling rules,
    checked on this formula by another path (a rule that captured a bound variable gave
    another expression)."""
    rng = random.Random(VERIFY_SEED)
    for size in range(start, start + 3):
        a = _contact_definitions(_written_out(peeled, sp.Integer(size)))
        b = _contact_definitions(_written_out(cand, sp.Integer(size)))
        values, angles = _point(_free_atoms(a) | _free_atoms(b), rng)
        if exact_zero_at(_substitute(a - b, values, angles), {}) is not True:
            return False
    return True


BASE_CASES_MAX = 5
"""Most column sizes proven one by one before the induction step (a product whose range is
empty for the first columns can be peeled only from where it is not)."""

MEETING_SIZE_MAX = 20
"""Largest ``i`` at which two indexed symbols of the formula may meet (``m_i`` and ``m_{20}``)
for a proof: that size is proven on its own, a larger one is not tried."""


def _meeting_sizes(expr: sp.Expr) -> set[int] | None:
    """The ``i >= 0`` at which two indexed symbols of one base written with different indices
    become one (``m_i`` and ``m_5`` at 5, ``alpha_{i+1}`` and ``alpha_{2i}`` at 1), or None
    when an index is not an integer multiple of ``i`` plus an integer.

    An identity of rational functions holds with every symbol a variable of its own; where
    two merge, the formula can be 0/0 (``(m_i^2 - m_5^2)/((m_i - m_5)(m_i + m_5))`` at
    ``i = 5``) though the identity holds, so those sizes are proven one by one.
    """
    indices: dict[sp.Basic, set[tuple[sp.Expr, ...]]] = {}
    for atom in expr.atoms(sp.Indexed):
        indices.setdefault(atom.base, set()).add(tuple(atom.indices))
    sizes: set[int] = set()
    for found in indices.values():
        for u, v in itertools.combinations(sorted(found, key=str), 2):
            roots: set[int | None] = set()  # None: never the same
            for a, b in zip(u, v, strict=True):
                gap = sp.expand(a - b)
                slope = gap.coeff(i)
                rest = sp.expand(gap - slope * i)
                if not (slope.is_Integer and rest.is_Integer):
                    return None
                if slope != 0:
                    root = -rest / slope
                    roots.add(int(root) if root.is_Integer and root >= 0 else None)
                elif rest != 0:
                    roots.add(None)
            if len(roots) == 1 and (root := roots.pop()) is not None:
                sizes.add(root)
    return sizes


def _sum_in_a_denominator(expr: sp.Expr) -> bool:
    """Whether a sum stands in a denominator of ``expr``: the terms of ``S - m_0 - ... - m_6``
    cancel at one size, which no pair of indexed symbols shows (:func:`_meeting_sizes`)."""
    return any(
        isinstance(a, sp.Pow) and a.exp.is_negative and a.base.has(sp.Sum)
        for a in sp.preorder_traversal(expr)
    )


def _induction(cand: sp.Expr) -> str | None:
    """A proof that ``cand`` (definitions substituted) is the closed form ``P_{i,i+1}`` for
    every column, or None.

    Step: for ``i >= s`` ``cand`` satisfies the model's recursion (``P_{i,i+1}`` from
    ``P_{i-1,i}``, eq. (3) with ``N_i`` eliminated, derived by
    :mod:`mumodel.symbolic.derivation`) with ``cand(i - 1)`` in place of ``P_{i-1,i}``: the last
    terms of its sums and products are peeled off (:func:`~.finite_sums.shifted_down`, valid
    from ``i = s`` on: ``s = 1`` unless a product's range is empty for the first columns),
    the sums and products put in one form (:func:`~.finite_sums.normal_form`) and the
    difference shown to vanish with every remaining sum and product an independent variable
    (:func:`~.finite_sums.opaque`, :func:`~.checks.rational_identity`).  Base: for the ``s``
    columns of 1 to ``s`` grains, and for every size at which two of the indexed symbols
    meet (:func:`_meeting_sizes`), ``cand`` is the model's ``P`` as an identity of rational
    functions.  Every rule holds as the paper reads limits (an upper limit below the lower is
    an empty range).  The returned text is a proof wherever the formula's denominators do not
    vanish; None means "not shown", never "false".
    """
    # i itself outside the indices and the limits ((i - 5)^-2, say) could make the formula
    # undefined at one size, where the identities do not reach: no proof is claimed then,
    # nor with a sum in a denominator
    flat = opaque(normal_form(cand, i))[0]
    if i in flat.xreplace({a: sp.Dummy() for a in flat.atoms(sp.Indexed)}).free_symbols:
        return None
    if _sum_in_a_denominator(cand):
        return None
    start, peeled = next(
        (
            (s, peeled)
            for s in range(1, BASE_CASES_MAX + 1)
            if (peeled := shifted_down(cand, i, s)) is not None
        ),
        (0, None),
    )
    if peeled is None or not _peeled_agrees(peeled, cand, start):
        return None
    previous = _contact_definitions(written_out(cand.subs(i, i - 1)))
    step = _contact_definitions(peeled - result("recursion").xreplace({P[i - 1]: previous}))
    flat_step = opaque(normal_form(step, i))[0]
    meeting = _meeting_sizes(flat + flat_step)
    if meeting is None or any(size > MEETING_SIZE_MAX for size in meeting):
        return None
    model = fresh_bound(_contact_definitions(result("P")))
    for size in sorted(set(range(start)) | meeting):
        base = _contact_definitions(written_out(cand.subs(i, size)))
        base -= _contact_definitions(written_out(model.subs(i, size)))
        if rational_identity(opaque(normal_form(base, i))[0]) is None:
            return None
    if rational_identity(flat_step) is None:
        return None
    first = (
        "for one grain the formula is the model's P_{0,1}"
        if start == 1
        else f"for columns of 1 to {start} grains the formula is the model's P"
    )
    alone = sorted(size for size in meeting if size >= start)
    counts = [str(size + 1) for size in alone]
    listed = " and ".join([", ".join(counts[:-1]), counts[-1]] if len(counts) > 1 else counts)
    also = (
        f" (and for columns of {listed} grains, where two of its indexed symbols are one)"
        if alone
        else ""
    )
    return (
        f"{first}{also}, and for i >= {start} it satisfies the model's recursion from "
        f"P_{{i-1,i}} (eq. ({equation_number('eq2')}), N_i eliminated), both identities of "
        "rational functions with the sums and products of the column of i grains as "
        "independent variables, so equal wherever the formula's denominators do not vanish"
    )


def _fmt(z: complex) -> str:
    if abs(z.imag) <= 1e-30 * max(1.0, abs(z.real)):
        return f"{z.real:.15g}"
    return f"{z.real:.12g}{z.imag:+.12g}i"


# -- the bounded child -------------------------------------------------------------------------


def _limit_memory(extra_bytes: int) -> None:
    try:
        import resource

        with open("/proc/self/statm", encoding="ascii") as fh:
            pages = int(fh.read().split()[0])
        current = pages * resource.getpagesize()
        limit = current + extra_bytes
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    except (OSError, ValueError, ImportError, AttributeError):
        pass


def _child(conn: Any, parent: int, fn: Callable[..., Any], args: tuple[Any, ...]) -> None:
    default_stop_signals()
    die_with(parent)
    _limit_memory(2 * 1024**3)
    try:
        conn.send(("ok", fn(*args)))
    except FormulaError as exc:
        conn.send(("error", str(exc)))
    except (RecursionError, MemoryError):
        conn.send(("error", "the formula is too complex to evaluate"))
    except Exception as exc:
        conn.send(("error", f"the formula could not be evaluated ({type(exc).__name__})"))
    finally:
        conn.close()


def _run_bounded(fn: Callable[..., Any], args: tuple[Any, ...], timeout: float) -> Any:
    ctx = multiprocessing.get_context("fork")
    receive, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(send, os.getpid(), fn, args), daemon=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        proc.start()
    send.close()
    result = None
    try:
        if receive.poll(timeout):
            try:
                result = receive.recv()
            except EOFError:
                result = None
    finally:
        if proc.is_alive():
            proc.kill()
        proc.join(10)
        receive.close()
    if result is None:
        raise FormulaError(
            f"no verdict within {timeout:g} s: the formula is too expensive to check"
        )
    kind, payload = result
    if kind == "error":
        raise FormulaError(str(payload))
    return payload


POINTS_MAX = 1000
"""Most random points of one comparison (each is an evaluation at 50 digits and more)."""


def check_formula(
    latex: str,
    against: str,
    *,
    timeout: float = 60.0,
    simplify_seconds: float = 5.0,
    points: int = 8,
    seed: int = VERIFY_SEED,
    max_chars: int = MAX_CHARS,
) -> FormulaVerdict:
    """Compare the LaTeX formula ``latex`` with the model's result ``against``.

    Parameters
    ----------
    latex : str
        The formula, optionally as ``NAME = formula`` (the left side is ignored). Untrusted.
    against : str
        One of :data:`TARGETS`.
    timeout : float
        Hard bound (seconds) on all work on the formula (parse, simplification, evaluation).
    simplify_seconds : float
        Time bound of the simplification attempt.
    points : int
        Number of random points when simplification does not decide.

    Raises
    ------
    FormulaError
        Invalid input (unknown name, unparseable, disallowed construct, too large, too slow).

    Examples
    --------
    Invalid input is rejected before any work (the SymPy derivation is formed on first use):

    >>> check_formula(r"\\input{/etc/passwd}", "kJ")
    Traceback (most recent call last):
    ...
    mumodel.symbolic.parsing.safeparse.FormulaError: unknown LaTeX command \\input (allowed: ...)
    >>> sorted(TARGETS)[:3]
    ['P', 'decay', 'eta']
    """
    name: object = against  # (from Python, anything: a list is unhashable)
    if not isinstance(name, str) or name not in TARGETS:
        raise FormulaError(f"against must be one of {', '.join(TARGETS)} (got {against!r})")
    timeout = RANGES["check-formula"]["timeout"].check("timeout", timeout)
    simplify_seconds = finite_real("simplify_seconds", simplify_seconds)
    if not simplify_seconds > 0:
        raise ParameterError(f"simplify_seconds must be > 0 (got {shown(simplify_seconds)})")
    simplify_seconds = min(simplify_seconds, timeout)  # within the bound on all the work
    points = check_int("points", points, 1, POINTS_MAX)
    seed = check_seed("seed", seed)
    max_chars = check_int("max_chars", max_chars, 1)  # the timeout bounds the work
    screen(latex, max_chars=max_chars)

    target = result(against)
    defs = _homogeneous_definitions()
    # the child inherits the parser: a second call in this process does not load it again
    load_parser()
    out = _run_bounded(
        _compare, (latex, against, target, defs, simplify_seconds, points, seed), timeout
    )
    return FormulaVerdict(
        against, bool(out["equal"]), out["method"], out["detail"], out["formula"], out["model"]
    )
