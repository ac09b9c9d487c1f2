"""The step verifier: every displayed line is checked before its step exists."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import sympy as sp

from mumodel.symbolic.derivation.checks import Check, VerificationError, verify_equal
from mumodel.symbolic.derivation.steps import Definition, Step, expand_definitions


def _explicit(expr: sp.Basic) -> sp.Basic:
    if isinstance(expr, sp.MatrixExpr):
        return sp.ImmutableMatrix(expr.as_explicit())
    if isinstance(expr, sp.MatrixBase):
        return sp.ImmutableMatrix(expr)
    return expr


_STRENGTH = ["identity", "rational points", "numeric (50 digits)"]


def _verify_pair(lhs: sp.Basic, rhs: sp.Basic, verify_kw: dict[str, Any]) -> Check:
    """Verify expanded ``lhs == rhs`` (componentwise for matrices, limits and series too)."""
    lhs, rhs = _explicit(lhs), _explicit(rhs)
    if isinstance(lhs, sp.MatrixBase):
        if not isinstance(rhs, sp.MatrixBase) or lhs.shape != rhs.shape:
            raise VerificationError("a matrix equals a matrix of the same shape only")
        checks = [_verify_pair(a, b, verify_kw) for a, b in zip(lhs, rhs, strict=True)]
        worst = max(checks, key=lambda ch: _STRENGTH.index(ch.method))
        return Check(worst.method, f"{worst.detail}, for each component")
    if rhs.has(sp.Order):
        (order,) = rhs.atoms(sp.Order)
        (var,) = order.variables
        power = sp.degree(order.expr, var)
        series = sp.series(lhs, var, 0, power).removeO()
        verify_equal(series, rhs.removeO(), **verify_kw)
        return Check(
            "series",
            f"series in ${sp.latex(var)}$ about 0 to order {power - 1}, coefficients equal",
        )
    return verify_equal(lhs, rhs, **verify_kw)


def verified_step(
    key: str,
    title: str,
    statement: str,
    lhs: sp.Basic,
    rhs: sp.Basic,
    *,
    paper: str = "",
    check: Check | None = None,
    extra: Sequence[tuple[sp.Basic | None, sp.Basic]] = (),
    extra_checks: Sequence[Check | None] = (),
    where: Sequence[Definition] = (),
    **verify_kw: Any,
) -> Step:
    """Verify every displayed line, then construct the step.

    A line is verified after :func:`expand_definitions` with ``where``; a given ``check``
    (or entry of ``extra_checks``) replaces the verification of that line and must have been
    computed by the caller.  A ``None`` left side continues the chain of the line before:
    its right side is compared with the right side of that line.
    """
    where = tuple(where)
    given = list(extra_checks) + [None] * (len(extra) - len(extra_checks))
    lines = [
        (lhs, rhs, check),
        *((a, b, chk) for (a, b), chk in zip(extra, given, strict=True)),
    ]
    checks: list[Check] = []
    head: sp.Basic = lhs
    try:
        for number, (a, b, chk) in enumerate(lines, start=1):
            # a continuation line "= b" is checked against the right side before it
            head = a if a is not None else lines[number - 2][1]
            if chk is None:
                # a series is compared as written: its O(...) term fixes the variable
                defs = () if b.has(sp.Order) else where
                try:
                    chk = _verify_pair(
                        expand_definitions(head, defs), expand_definitions(b, defs), verify_kw
                    )
                except VerificationError as exc:
                    raise VerificationError(f"line {number}: {exc}") from exc
                if head.has(sp.Limit):
                    chk = Check("limit", f"SymPy limit, then {chk.method} ({chk.detail})")
                elif where and chk.method != "series":
                    chk = Check(chk.method, f"{chk.detail} after substituting the definitions")
            checks.append(chk)
    except VerificationError as exc:
        raise VerificationError(f"step {key!r} ({title}) failed verification: {exc}") from exc
    return Step(
        key,
        title,
        statement,
        lhs,
        rhs,
        checks[0],
        paper,
        extra=tuple(extra),
        extra_checks=tuple(checks[1:]),
        where=where,
    )


def require_identity(
    key: str, display: sp.Basic, reference: sp.Basic, where: Sequence[Definition]
) -> None:
    """The displayed form, definitions substituted, is identically ``reference``."""
    diff = sp.simplify(sp.expand(expand_definitions(display, where) - reference))
    if diff != 0:
        raise VerificationError(
            f"step {key!r} failed verification: displayed form differs from the derived "
            f"one by {diff}"
        )
