"""The Janssen coefficient k_J: the paper's and the depth-based one."""

from __future__ import annotations

from fractions import Fraction

import sympy as sp

from mumodel.symbolic.derivation.display import (
    M_,
    k_Jh,
    lam_h,
)
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.steps import Definition, Step
from mumodel.symbolic.derivation.verify import verified_step
from mumodel.symbolic.model import continuum as cont
from mumodel.symbolic.model import homogeneous as hom
from mumodel.symbolic.symbols import (
    d,
    k_J,
    lam,
    mu_w,
)


def build_janssen() -> list[Step]:
    e, vt, z = hom.eta_sym, hom.vartheta_sym, cont.zeta_sym
    printed = M_(vt * z / 2, e / mu_w + 1, sp.log((e / mu_w + 1) / (e / mu_w - 1)))
    dom = {mu_w: (Fraction(1, 50), Fraction(1, 2)), e: (Fraction(1), Fraction(5))}
    hidden = [
        Definition(lam_h, cont.lambda_depth(), shown=False),
        Definition(lam, cont.lambda_paper(), shown=False),
    ]
    return [
        verified_step(
            "kJ-paper",
            "Janssen coefficient (paper)",
            "Comparing the paper's $\\lambda$ with the Janssen length of a slab, "
            "$d/(2\\mu_w k_J)$ (the paper's Eq.~(8)), gives $k_J$; the last line is the "
            "paper's Eq.~(9) as printed.",
            k_J,
            d / (2 * mu_w * lam),
            extra=(
                (None, vt * z * (e + mu_w) * cont.log_ratio() / (2 * mu_w)),
                (None, printed),
            ),
            where=[Definition(k_J, cont.kJ_paper(), shown=False), *hidden],
            paper="kj",
            domain=dom,
        ),
        verified_step(
            "kJ-depth",
            "Janssen coefficient (depth-based)",
            "Comparing instead the decay length in real depth, $\\lambda_h$, with "
            "$d/(2\\mu_w k_J)$.",
            k_Jh,
            d / (2 * mu_w * lam_h),
            extra=((None, z * cont.log_ratio() / (2 * mu_w)),),
            where=[Definition(k_Jh, cont.kJ_depth(), shown=False), *hidden],
            domain=dom,
        ),
    ]


SECTION = Section(
    "janssen",
    "The Janssen coefficient",
    "sec:janssen",
    (
        "The paper compares its $\\lambda$ with the Janssen length of a slab, "
        "$\\lambda=d/(2\\mu_w k_J)$ (its Eq.~(8))."
    ),
    (build_janssen,),
)
