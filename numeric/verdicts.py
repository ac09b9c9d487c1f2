"""The verdicts on the paper's statements about Figs. 4 to 7: one judgement, read by two readers.

Each function here judges one statement of the paper (a number it prints, a shape it
describes) against the model and returns a :class:`~mumodel.numeric.comparison.Comparison`
whose id is the audit's (``claim:fig4-maximum``, ``num:fig5-mu-range``, ...).  The audit
(:mod:`mumodel.symbolic.audit`) reads the printed values from the paper's source and calls
these functions; the figures (:mod:`mumodel.numeric.figures`) call them with the values of
:mod:`mumodel.numeric.paper` (which a test checks against the source) and show the verdict of
the statement a figure illustrates.  Nothing else decides these statuses.

Examples
--------
>>> v = fig4_maximum(fig4_statement())
>>> v.id, v.status
('claim:fig4-maximum', 'differs')
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cache
from typing import Any

import numpy as np

from mumodel.numeric import _kernels as kern
from mumodel.numeric.comparison import (
    Comparison,
    ConsistencyError,
    agrees_at_printed_precision,
    decimals,
    fixed,
    interior_maxima,
    sig,
)
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.experiments import b_values
from mumodel.numeric.packing import Packing, mu_profile
from mumodel.numeric.paper import FIG4, FIG5, FIG6, profile_latex, stated_number_id
from mumodel.numeric.result import ForceProfile
from mumodel.numeric.solvers import solve

__all__ = [
    "Fig4Statement",
    "fig4_maximum",
    "fig4_statement",
    "fig5_mu_range",
    "fig6_family",
    "findings",
    "moment_omitted",
    "no_overweight_same",
    "saturation_of",
    "solve_checked",
    "solve_statement",
    "stated_fig6",
    "stated_fig7",
    "stated_overweight",
    "verdict",
    "with_text",
]


@dataclass(frozen=True)
class Fig4Statement:
    """Parameters of Sec. 2.2 and Fig. 4 as printed (the overweights as printed text)."""

    grains: int
    mass: float
    alpha_deg: float
    sigma: float
    mu0: float
    overweight: str
    b: float
    c: float
    profile_latex: str
    text_sigma: float | None
    text_overweight: str | None
    text_mass: float
    top_overweight: str | None = None
    """``text_sigma`` and ``text_overweight``: the values of the text of Sec. 2.2, or None where
    a paper's text does not state them readably (only the verdicts comparing them need them);
    ``top_overweight``: the caption's overweight of the top curve as printed (None: the same as
    ``overweight``, the middle curve's)."""

    def text_value(self) -> str:
        """The overweight of Sec. 2.2 for a sentence, or what stands in for it."""
        return f"{self.text_overweight} g" if self.text_overweight is not None else "unreadable"


def fig4_statement() -> Fig4Statement:
    """The statement of Fig. 4 with the values of :data:`mumodel.numeric.paper.FIG4`."""
    ow = f"{FIG4.overweight:g}"
    return Fig4Statement(
        FIG4.grains, FIG4.mass, FIG4.alpha_deg, FIG4.sigma, FIG4.mu0, ow, FIG4.b, FIG4.c,
        profile_latex(FIG4.b), FIG4.sigma, ow, FIG4.mass,
    )  # fmt: skip


def solve_checked(packing: Packing) -> ForceProfile:
    """The iterative solution, admissible, and equal to the full linear system (<= 400 grains).

    Raises :class:`~mumodel.numeric.errors.InadmissibleError` for a configuration the model
    cannot hold and :class:`~mumodel.numeric.comparison.ConsistencyError` when the two
    solvers disagree.
    """
    res = solve(packing, "iterative").require_admissible()
    if packing.shape[1] <= 400:
        other = solve(packing, "linear").P
        scale = max(1.0, float(np.abs(res.P).max()))
        if not np.allclose(res.P, other, rtol=1e-9, atol=1e-9 * scale):
            raise ConsistencyError("the iterative and linear solvers disagree")
    return res


def solve_statement(
    f: Fig4Statement,
    *,
    b: float = 0.0,
    P0: float = 0.0,
    grains: int | None = None,
    top_mu: float | None = None,
    sigma: float | None = None,
) -> ForceProfile:
    """The column of Fig. 4 with the profile's ``b``, an overweight and optional changes."""
    packing = Packing.profile(
        grains=f.grains if grains is None else grains,
        mu0=f.mu0,
        b=b,
        c=f.c,
        sigma=f.sigma if sigma is None else sigma,
        alpha_deg=f.alpha_deg,
        mass=f.mass,
        P0=P0,
        top_mu=top_mu,
    )
    return solve_checked(packing)


def saturation_of(f: Fig4Statement) -> float:
    """The saturation ``m g / (2 sigma vartheta)`` at the parameters of Fig. 4 (``g = 1``)."""
    return float(kern.saturation(f.mass, 1.0, f.mu0, f.sigma, math.radians(f.alpha_deg)))


def stated_overweight(f: Fig4Statement) -> Comparison:
    """Sec. 2.2 and Fig. 4: the overweight is the saturation (at the printed precision)."""
    if f.text_overweight is None:
        raise ParameterError("the overweight of Sec. 2.2 is not known: nothing to compare")
    sat = saturation_of(f)
    vert = sat * float(kern.theta(f.mu0, math.radians(f.alpha_deg)))
    off = [
        f"{value} g ({where})"
        for value, where in ((f.text_overweight, "Sec. 2.2"), (f.overweight, "caption of Fig. 4"))
        if not agrees_at_printed_precision(sat, value)
    ]
    ok = not off
    return Comparison(
        stated_number_id("overweight"),
        "Sec. 2.2 and caption of Fig. 4",
        f"$P_0={f.text_overweight}$ g (with $\\sigma_i={sig(f.sigma)}$, $\\mu={sig(f.mu0)}$, "
        f"$\\alpha={sig(f.alpha_deg)}^\\circ$, $m={sig(f.mass)}$ g)",
        f"$P_\\infty=m g/(2\\sigma\\vartheta)={fixed(sat, 3)}$ g",
        "agrees" if ok else "differs",
        (
            "Sec. 2.2 takes the overweight from Ref. [clement]; it is the saturation value of "
            f"the normal contact force to the printed precision ({fixed(sat, 3)} g: kernel, "
            "solver at 2000 grains and the symbolic result agree). That an overweight is a "
            "saturated pressure is Sec. 3.1's premise ('another silo ... in which the pressure "
            "has reached its saturated value') and Fig. 6's caption ('Overweight and saturated "
            f"pressure equals ...'); reading {f.text_value()} as this saturation is the audit's "
            "inference from them. It fixes the apparent-mass convention: the vertical load "
            f"$\\theta P$ saturates at {fixed(vert, 1)} g instead."
        )
        if ok
        else (
            f"The printed overweight {' and '.join(off)} is not the saturation value "
            f"{fixed(sat, 3)} g of these parameters."
        ),
    )


def stated_fig6(f: Fig4Statement, stated: str) -> Comparison:
    """Caption of Fig. 6: 'overweight and saturated pressure equals ``stated`` g'."""
    sat = saturation_of(f)
    prof = solve_statement(f, grains=200).P[0]
    at_n = float(prof[f.grains - 1])
    nearest = int(np.argmin(np.abs(prof - float(stated)))) + 1
    ok = agrees_at_printed_precision(sat, stated)
    return Comparison(
        stated_number_id("fig6"),
        "caption of Fig. 6",
        f"'Overweight and saturated pressure equals {stated} g'",
        f"$P_\\infty={fixed(sat, 3)}$ g",
        "agrees" if ok else "differs",
        (
            f"The saturation of these parameters is {fixed(sat, 3)} g (Sec. 2.2 uses "
            f"{f.text_value()}). "
            f"Without overweight the contact force at the bottom of {f.grains} grains is "
            f"{fixed(at_n, 3)} g; {stated} g is reached at about {nearest} grains "
            f"({fixed(float(prof[nearest - 1]), 3)} g). The source of {stated} g cannot be "
            "identified."
        )
        if not ok
        else f"{stated} g is the saturation {fixed(sat, 3)} g.",
    )


def stated_fig7(f: Fig4Statement, stated: str, fig6_stated: str) -> Comparison:
    """Caption of Fig. 7: '``stated`` g overweight' (``fig6_stated``: Fig. 6's value).

    ``agrees`` if it is the saturation to its printed precision; ``ambiguous`` if it is not,
    but is the overweight of Sec. 2.2 to that one's precision (the caption does not say that
    it means the saturation); else ``differs``.
    """
    sat = saturation_of(f)
    ok = agrees_at_printed_precision(sat, stated)
    text = f.text_overweight
    as_text = text is not None and agrees_at_printed_precision(float(stated), text)
    off = (
        f"{stated} g is not the saturation {fixed(sat, 3)} g of these parameters to its own "
        f"precision (it is {fixed(abs(float(stated) - sat), 3)} g off, more than "
        f"{0.5 * 10 ** -decimals(stated):g} g)"
    )
    return Comparison(
        stated_number_id("fig7"),
        "caption of Fig. 7",
        f"'{stated} g overweight'",
        f"$P_\\infty={fixed(sat, 3)}$ g",
        "agrees" if ok else ("ambiguous" if as_text else "differs"),
        f"{stated} g is the saturation {fixed(sat, 3)} g to the printed precision."
        if ok
        else (
            f"{off}, but it is the overweight {f.text_value()} of Sec. 2.2 to that one's "
            "precision. The caption does not call it a saturation; only Sec. 3.1's premise "
            "(an overweight is a column at its saturated pressure) would make it one. The "
            f"paper quotes the overweight of the one family as {f.text_value()} (Sec. 2.2), "
            f"{fig6_stated} g (Fig. 6) and {stated} g (Fig. 7)."
            if as_text
            else f"{off}, nor the overweight {f.text_value()} of Sec. 2.2."
        ),
    )


def fig5_mu_range(f: Fig4Statement, lo: str, hi: str) -> Comparison:
    """Sec. 3.1 on Fig. 5: 'mu changes from ``lo`` to ``hi``'."""
    prof = mu_profile(f.mu0, f.b, f.c, f.grains)
    first, last = float(prof[0]), float(prof[-1])
    ok = agrees_at_printed_precision(first, lo) and agrees_at_printed_precision(last, hi)
    within = int(np.argmax(np.abs(prof - f.mu0) < 1e-3))
    return Comparison(
        "num:fig5-mu-range",
        "Sec. 3.1 (Fig. 5)",
        f"'$\\mu$ changes from ${lo}$ to ${hi}$'",
        f"$\\mu_{{0,1}}={sig(first)}$, $\\mu_{{{f.grains - 1},{f.grains}}}={sig(last)}$",
        "agrees" if ok else "differs",
        f"With the printed profile of Fig. 4 ($b={sig(f.b)}$, $c={sig(f.c)}$), $\\mu$ rises "
        f"from $\\mu_0+b$ to $\\mu_0$; it is within 0.001 of $\\mu_0$ from contact {within} on "
        f"(filled mass {sig((within + 1) * f.mass)} g): a thin layer, as stated. With the "
        f"mirrored sign $b={sig(-f.b)}$ (the sign that gives a maximum, claim:fig4-maximum) "
        f"$\\mu$ would fall from {sig(f.mu0 - f.b)} to {sig(f.mu0)}.",
    )


def _shape(P_: Any) -> str:
    mx = interior_maxima(list(P_))
    j_min = int(np.argmin(P_))
    s = f"first contact {fixed(float(P_[0]))} g"
    if j_min > 0:
        s += f", minimum {fixed(float(P_[j_min]))} g at contact {j_min}"
    if mx:
        s += f", interior maximum {fixed(float(P_[mx[0]]))} g at contact {mx[0]}"
    else:
        s += ", no interior maximum"
    return s + f", bottom {fixed(float(P_[-1]))} g"


def fig4_maximum(f: Fig4Statement) -> Comparison:
    """Sec. 2.2 and Fig. 4: the top curve has a maximum inside the silo.

    ``agrees`` if the printed profile gives an interior maximum of the normal force;
    ``ambiguous`` if only the vertical load or a top-contact variant gives one; else
    ``differs``.
    """
    printed = f.top_overweight or f.overweight  # the top curve's own overweight
    ow = float(printed)
    top = solve_statement(f, b=f.b, P0=ow)
    mirror = solve_statement(f, b=-f.b, P0=ow)
    P_ = top.P[0]
    mx = interior_maxima(list(P_))
    variants, shapes = [], []
    any_interior = bool(mx)
    for name, tm in (
        ("$\\mu_{-1,0}=\\mu_{0,1}$", f.mu0 + f.b),
        ("$\\mu_{-1,0}=\\mu_0+b e^{c}$", f.mu0 + f.b * math.exp(f.c)),
    ):
        r = solve_statement(f, b=f.b, P0=ow, top_mu=tm)
        for conv in ("normal", "vertical"):
            v = r.apparent_mass(conv)[0]
            any_interior = any_interior or bool(interior_maxima(list(v)))
        variants.append(name)
        shapes.append(f"{name} ({sig(tm)}): {_shape(r.P[0])}")
    vert = top.apparent_mass("vertical")[0]
    any_interior = any_interior or bool(interior_maxima(list(vert)))
    mm = interior_maxima(list(mirror.P[0]))
    status = "ambiguous" if any_interior and not mx else ("agrees" if mx else "differs")
    return Comparison(
        "claim:fig4-maximum",
        "Sec. 2.2 and caption of Fig. 4 (top curve)",
        f"with $\\mu_{{i,i+1}}={f.profile_latex}$ and {printed} g overweight the apparent "
        "mass has a maximum (the top curve)",
        f"printed profile: {_shape(P_)}",
        status,
        (
            f"Under the model, with the printed sign ($b={sig(f.b)}$) the apparent mass has "
            f"a maximum inside the column: {fixed(float(P_[mx[0]]))} g at contact {mx[0]} "
            f"(filled mass {sig((mx[0] + 1) * f.mass)} g), as the described top curve."
        )
        if mx
        else (
            f"Under the model, with the printed sign ($b={sig(f.b)}$) the normal force has no "
            "maximum inside the column; only the vertical load or a top-contact variant "
            f"({'; '.join(variants)}) has one, so the statement depends on the convention."
        )
        if any_interior
        else (
            f"Under the model, with the printed sign ($b={sig(f.b)}$) the apparent mass jumps "
            f"to {fixed(float(P_[0]))} g at the first grain, then falls below the overweight "
            f"(minimum {fixed(float(np.min(P_)))} g at contact {int(np.argmin(P_))}, filled "
            f"mass {sig((int(np.argmin(P_)) + 1) * f.mass)} g) and approaches "
            f"{fixed(float(P_[-1]))} g from below: no maximum inside the column, unlike the "
            "described top curve. "
            + (
                "The jump comes from the top contact's friction "
                f"$\\mu_{{-1,0}}=\\mu_0={sig(f.mu0)}$ above $\\mu_{{0,1}}={sig(f.mu0 + f.b)}$ "
                "(the convention, README); the absence of an interior maximum does not depend "
                "on it. "
                if f.b < 0
                else ""
            )
            + "The vertical load has no interior maximum either, nor have the top-contact "
            f"variants, whose shapes differ: {'; '.join(shapes)}. With the mirrored sign "
            f"$b={sig(-f.b)}$: "
            f"{_shape(mirror.P[0])}"
            + (
                f" -- the described shape (filled mass {sig((mm[0] + 1) * f.mass)} g), but with "
                f"$\\mu$ falling from {sig(f.mu0 - f.b)} to {sig(f.mu0)} with depth, against "
                f"Sec. 3.1 and Fig. 5, where $\\mu$ rises from $\\mu_0+b={sig(f.mu0 + f.b)}$ to "
                f"{sig(f.mu0)} (num:fig5-mu-range), and the negative $b$ of Fig. 6: the paper "
                "contradicts itself here, not only in one sign."
                if mm
                else "."
            )
            + " The figures show the printed parameters; the mirrored sign is a named option."
        ),
    )


def fig6_family(
    f: Fig4Statement,
    start: float,
    stop: float,
    step: float,
    upper_b: float,
    overweight: float,
    peak_overweight: float,
) -> Comparison:
    """Captions of Figs. 6 and 7: for ``b`` from ``start`` to ``stop`` the apparent mass has a
    maximum depending on ``b``, and the upper curve is ``b = upper_b``.

    The family is solved at Fig. 6's ``overweight`` and the maximum per ``b`` (what Fig. 7
    plots) at Fig. 7's ``peak_overweight``, as the figures draw them.  ``agrees`` if some
    ``b != 0`` of the family gives an interior maximum, else ``differs``; the detail says where
    the curves cross (the upper/bottom order holds only near the top).
    """
    bs = [float(b) for b in b_values(replace(FIG6, b_start=start, b_stop=stop, b_step=step))]
    ow = float(overweight)
    interior: list[str] = []
    firsts: dict[float, float] = {}
    at5: dict[float, float] = {}
    peak: list[str] = []
    for b in bs:
        P_ = solve_statement(f, b=b, P0=ow).P[0]
        mx = interior_maxima(list(P_))
        if mx and abs(b) > 1e-12:
            interior.append(f"b={sig(b)}")
        firsts[b] = float(P_[0])
        at5[b] = float(P_[5])
        top = solve_statement(f, b=b, P0=float(peak_overweight)).P[0]
        peak.append(f"{sig(b)}: {fixed(float(top.max()))} g at contact {int(np.argmax(top))}")
    highest_first = max(firsts, key=lambda k: firsts[k])
    lowest_5 = min(at5, key=lambda k: at5[k])
    nonzero = [b for b in bs if abs(b) > 1e-12]
    mirror = [solve_statement(f, b=-b, P0=float(peak_overweight)).P[0] for b in nonzero]
    mirror_max = [
        f"{sig(-b)}: {fixed(float(p[interior_maxima(list(p))[0]]))} g"
        for b, p in zip(nonzero, mirror, strict=True)
        if interior_maxima(list(p))
    ]
    ok = bool(interior)
    return Comparison(
        "claim:fig6-family",
        "captions of Figs. 6 and 7, Sec. 3.2",
        f"for $b$ from ${sig(start)}$ to ${sig(stop)}$ (step ${sig(step)}$) the apparent "
        "mass has a "
        f"maximum depending on $b$; the upper curve is $b={sig(upper_b)}$",
        f"maximum of $P$ per $b$ (Fig. 7, overweight {sig(peak_overweight)} g): " + "; ".join(peak),
        "agrees" if ok else "differs",
        (
            f"Fig. 6's family at its overweight of {sig(ow)} g: "
            f"for every $b<0$ the largest apparent mass is at the first contact "
            f"(one grain below the overweight) and the curve then dips below the overweight; "
            f"interior maxima: {', '.join(interior) if interior else 'none'}. The curve "
            f"$b={sig(highest_first)}$ is the highest at the first contact; at contact 5 the "
            f"lowest is $b={sig(lowest_5)}$ -- the curves cross, so 'upper' and 'bottom' hold "
            f"only near the top. With "
            f"the mirrored signs the interior maxima (at Fig. 7's overweight) are: "
            f"{'; '.join(mirror_max) or 'none'}."
        ),
    )


def no_overweight_same(f: Fig4Statement) -> Comparison:
    """Sec. 3.1: without overweight constant and changing mu give almost the same curves.

    Rule: ``agrees`` below 1 % without overweight; ``differs`` if the largest difference in
    grams without overweight is at least half of that with it; ``ambiguous`` in between.
    """
    ow = float(f.overweight)
    a0, a1 = solve_statement(f).P[0], solve_statement(f, b=f.b).P[0]
    w0, w1 = solve_statement(f, P0=ow).P[0], solve_statement(f, b=f.b, P0=ow).P[0]
    d_abs, d_rel = float(np.abs(a1 - a0).max()), float((np.abs(a1 - a0) / a0).max())
    j_rel = int(np.argmax(np.abs(a1 - a0) / a0))
    j_abs = int(np.argmax(np.abs(a1 - a0)))
    o_abs, o_rel = float(np.abs(w1 - w0).max()), float((np.abs(w1 - w0) / w0).max())
    status = "agrees" if d_rel < 0.01 else ("differs" if d_abs >= o_abs / 2 else "ambiguous")
    return Comparison(
        "claim:no-overweight-same",
        "Sec. 3.1 ('When there is no overweight ... almost the same')",
        "without overweight the curves for constant and changing $\\mu$ are almost the same",
        f"without overweight: differences up to {fixed(d_abs)} g and up to "
        f"{fixed(100 * d_rel, 1)} %; with "
        f"{f.overweight} g: up to {fixed(o_abs)} g and up to {fixed(100 * o_rel, 1)} %",
        status,
        f"Profile $\\mu_{{i,i+1}}={f.profile_latex}$ against $\\mu={sig(f.mu0)}$, {f.grains} "
        f"grains. In grams the largest difference without overweight (at contact {j_abs}) is "
        f"{sig(o_abs / d_abs, 2)} times "
        f"smaller than with it, which supports the statement; relative to the constant-$\\mu$ "
        f"normal force the largest is {fixed(100 * d_rel, 1)} % (at contact {j_rel}) against "
        f"{fixed(100 * o_rel, 1)} % with overweight -- comparable. 'Almost the same' holds "
        "in absolute, not in relative terms "
        "(rule: agrees below 1 % without overweight, differs if the largest difference in "
        "grams without overweight is at least half of that with it, ambiguous in between).",
    )


def moment_omitted(f: Fig4Statement) -> Comparison:
    """Sec. 1: the paper omits the moment balance; ``differs`` if its forces violate it.

    The audit adds the balance in LaTeX and the column bound of the full static problem.
    """
    res = solve_statement(f, b=f.b, P0=float(f.overweight))
    r = res.moment_residual[0]
    hom = solve_statement(f).moment_residual[0]
    violated = float(np.abs(r).max()) > 1e-9 or float(np.abs(hom).max()) > 1e-9
    return Comparison(
        "claim:moment",
        "Sec. 1 ('We omit the equation for the moment of force')",
        "the moment balance is omitted",
        "mu_(i,i+1) P_(i,i+1) - mu_(i-1,i) P_(i-1,i) - sigma_i N_i = 0 (torque about the "
        "centre over the radius)",
        "differs" if violated else "agrees",
        "Normal forces pass through the centre, so the torque comes from the three friction "
        "forces. The forces of eq. (4) do not satisfy it: for the top curve of Fig. 4 the "
        f"residual is {sig(float(r[0]))} g at grain 0 and its largest magnitude is "
        f"{sig(float(np.abs(r).max()))} g; without overweight and with constant $\\mu$ it is "
        f"{sig(float(hom[0]))} g at grain 0 and {sig(float(hom[-1]))} g at grain {hom.size - 1}: "
        "where the column saturates the contact frictions cancel, and what is left is the "
        f"wall's friction, which carries each grain's weight $m g$ = {sig(f.mass)} g. The "
        "paper's force configuration is not a full static equilibrium of rigid grains.",
    )


@cache
def findings() -> tuple[Comparison, ...]:
    """The verdicts at the values of :mod:`mumodel.numeric.paper` (what the figures show).

    Examples
    --------
    >>> {v.id: v.status for v in findings()}["num:overweight-80.8"]
    'agrees'
    """
    f = fig4_statement()
    fig6, fig7 = f"{FIG6.stated_saturation:g}", f"{FIG6.stated_overweight_fig7:g}"
    lo, hi = (f"{x:g}" for x in FIG5.stated_mu_range)
    return (
        stated_overweight(f),
        stated_fig6(f, fig6),
        stated_fig7(f, fig7, fig6),
        fig5_mu_range(f, lo, hi),
        fig4_maximum(f),
        fig6_family(
            f,
            FIG6.b_start,
            FIG6.b_stop,
            FIG6.b_step,
            FIG6.b_start,
            FIG6.stated_saturation,
            FIG6.stated_overweight_fig7,
        ),
        no_overweight_same(f),
        moment_omitted(f),
    )


def verdict(vid: str) -> Comparison:
    """The verdict with audit id ``vid`` at the values of :mod:`mumodel.numeric.paper`."""
    return next(v for v in findings() if v.id == vid)


def with_text(v: Comparison, **texts: str) -> Comparison:
    """``v`` with other wording (``printed``, ``derived``, ``detail``); the status is kept."""
    if "status" in texts:
        raise ValueError("a verdict's status is decided here only")
    return replace(v, **texts)
