"""The context of one audit run: the paper, the parameters of Fig. 4 and checked solutions."""

from __future__ import annotations

import math
import re
from functools import cached_property
from typing import Any

import numpy as np
import sympy as sp

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import InadmissibleError, ParameterError
from mumodel.numeric.janssen import check_kj_domain
from mumodel.numeric.packing import Packing, check_profile
from mumodel.numeric.verdicts import Fig4Statement, solve_statement
from mumodel.numeric.verdicts import solve_checked as checked
from mumodel.symbolic.audit.entry import MissingError
from mumodel.symbolic.audit.helpers import ETA, UNIT, VT, eq_ref, find_statement, printed_number
from mumodel.symbolic.derivation import results
from mumodel.symbolic.derivation.sections.closed_form import build_closed_form
from mumodel.symbolic.derivation.steps import Step
from mumodel.symbolic.model.continuum import zeta_sym
from mumodel.symbolic.parsing.safeparse import FormulaError, parse_relation
from mumodel.symbolic.parsing.source import Paper, squeeze
from mumodel.symbolic.parsing.tables import local_table
from mumodel.symbolic.symbols import alpha_s, g, i, m_s, mu_s, mu_w


class AuditContext:
    """The paper, the derivation's results and cached numeric results of one audit run."""

    def __init__(self, paper: Paper) -> None:
        self.paper = paper
        self._unread: list[str] = []  # the text statements of Sec. 2.2 that could not be read

    @property
    def results(self) -> dict[str, Any]:
        """The derivation's named results (without forming every step)."""
        return results()

    @cached_property
    def closed_form_step(self) -> Step:
        """The verified closed form (eq. (4)), built alone (its proof runs, no other step), or
        the derivation's step when it was formed already in this process."""
        return build_closed_form()

    # sections and captions
    def section(self, label: str) -> str:
        if label not in self.paper.sections:
            raise MissingError(f"section {label!r} was not found in the paper")
        return squeeze(self.paper.sections[label])

    def caption(self, label: str) -> str:
        if label not in self.paper.captions:
            raise MissingError(f"the caption of {label!r} was not found in the paper")
        return squeeze(self.paper.captions[label])

    def equation(self, label: str) -> Any:
        if label not in self.paper.equations:
            raise MissingError(eq_ref(label) + " was not found in the paper")
        found = self.paper.equations[label]
        if not found.relations:
            raise MissingError(eq_ref(label) + " holds no relation to read")
        return found

    @cached_property
    def fig4(self) -> Fig4Statement:
        cap = self.caption("fig4")
        text = self.section("sec2/2")
        ow_mid = find_statement(
            rf"with\$?([0-9.]+){UNIT}overweightfor\$\\mu_\{{i,i\+1\}}=([0-9.]+)\$",
            cap,
            "Fig. 4 (middle)",
        )
        top = find_statement(
            rf"with\$?([0-9.]+){UNIT}overweightfor\$\\mu_\{{i,i\+1\}}=([^$]*(?:e\^|\\exp)[^$]*)\$",
            cap,
            "Fig. 4 (top)",
        )
        sigma_match = find_statement(r"\$\\sigma_\{?i\}?=([0-9.]+)\$", cap, "sigma in Fig. 4")
        alp = find_statement(r"\$\\alpha_\{i,i\+1\}=\\pi/(\d+)\$", cap, "alpha in Fig. 4")
        mas = find_statement(rf"\$m_\{{?i\}}?=([0-9.]+){UNIT}", cap, "the mass in Fig. 4")
        # the text's own statements: the section holds the caption, which is not the text
        text = re.sub(r"\\label\{[^}]*\}", "", text).replace(cap, "")  # the caption's labels
        # are stripped from it, wherever they stand
        t_sig = self._text_number(r"\$\\sigma_\{?i\}?=([^$]*)\$", text, "sigma of Sec. 2.2")
        # the unit inside the math or after it: $P_0=80.8 g$, $P_{0}=80.8$~g
        overweight = r"\$P_\{?0\}?=([^$]*?)(?:(?:~|\\,)?g)?\$"
        t_ow = self._text_number(overweight, text, "the overweight of Sec. 2.2", "overweight")
        t_n = find_statement(r"contains(\d+)grains,eachoneofmass([0-9.]+)g", text, "Sec. 2.2 sizes")
        b, cc, mu0 = _profile_parameters(top.group(2))
        if abs(mu0 - printed_number(ow_mid.group(2), "mu of Fig. 4", "coefficient")) > 1e-12:
            raise MissingError("the top and middle curves of Fig. 4 have different bulk mu")
        printed_number(ow_mid.group(1), "the overweight of Fig. 4", "overweight")
        statement = Fig4Statement(
            grains=int(printed_number(t_n.group(1), "the grains of Sec. 2.2", "grains")),
            mass=printed_number(mas.group(1), "the mass of Fig. 4", "mass"),
            alpha_deg=180.0 / printed_number(alp.group(1), "alpha = pi/n of Fig. 4", "pi over"),
            sigma=printed_number(sigma_match.group(1), "sigma of Fig. 4", "coefficient"),
            mu0=mu0,
            overweight=ow_mid.group(1),
            top_overweight=top.group(1),
            b=b,
            c=cc,
            profile_latex=top.group(2),
            text_sigma=None if t_sig is None else float(t_sig),
            text_overweight=t_ow,
            text_mass=printed_number(t_n.group(2), "the mass of Sec. 2.2", "mass"),
        )
        _check_computable(statement)
        return statement

    def _text_number(
        self, pattern: str, text: str, what: str, kind: str = "coefficient"
    ) -> str | None:
        """The number the text states for ``what`` as printed, or None (the reason is kept
        for :meth:`require_text`) when it is absent or not a number in range."""
        try:
            found = find_statement(pattern, text, what).group(1)
            printed_number(found, what, kind)
        except MissingError as exc:
            self._unread.append(str(exc))
            return None
        return found

    def require_text(self) -> None:
        """Raise :class:`MissingError` when the text of Sec. 2.2 did not state its sigma and
        overweight readably (the entries comparing it with the caption need them)."""
        self.fig4  # noqa: B018 - reads the statements
        if self._unread:
            raise MissingError(self._unread[0])

    # numeric solutions (iterative solver, cross-checked against the full linear system)
    def solve(
        self,
        *,
        b: float = 0.0,
        P0: float = 0.0,
        grains: int | None = None,
        top_mu: float | None = None,
        sigma: float | None = None,
    ) -> Any:
        return solve_statement(self.fig4, b=b, P0=P0, grains=grains, top_mu=top_mu, sigma=sigma)

    def tan_alpha_deviations(self, alpha_deg: float) -> tuple[float, float]:
        """Homogeneous column of Fig. 4 at ``mu = tan(alpha)``, ``alpha`` in degrees.

        Returns the largest ``|P_{i,i+1} - (i+1) m cos(alpha)|`` and the largest ``|N_i|``.
        """

        f = self.fig4
        a = math.radians(alpha_deg)
        res = solve_checked(
            Packing.homogeneous(
                grains=f.grains, mu=math.tan(a), sigma=f.sigma, alpha_deg=alpha_deg, mass=f.mass
            )
        )
        expected = f.mass * math.cos(a) * np.arange(1, f.grains + 1)
        return float(np.abs(res.P[0] - expected).max()), float(np.abs(res.N[0]).max())


def homogeneous_numbers(ctx: AuditContext) -> dict[Any, float]:
    """Values of the homogeneous column's symbols at the parameters of Fig. 4 (``g = 1``)."""
    f = ctx.fig4
    a = math.radians(f.alpha_deg)
    u, w = f.mu0, f.sigma
    vt, et, ze = float(kern.vartheta(u, a)), float(kern.eta(u, a)), float(kern.zeta(a))
    return {mu_s: u, mu_w: w, alpha_s: a, VT: vt, ETA: et, zeta_sym: ze, m_s: f.mass, g: 1.0}


def solve_checked(packing: Any) -> Any:
    """:func:`mumodel.numeric.verdicts.solve_checked`; a configuration the model cannot hold is
    a statement the audit cannot compute."""
    try:
        return checked(packing)
    except InadmissibleError as exc:
        raise MissingError(f"the model cannot hold these parameters: {exc}") from None


def _check_computable(f: Fig4Statement) -> None:
    """Refuse (:class:`MissingError`: the entries that need them are not read) a profile or
    a wall friction outside the model's domain (``sigma`` in ``(0, eta)``, where the
    saturation is finite)."""
    try:
        check_profile(f.mu0, f.b, f.c, f.grains)
        sigmas = np.array([f.sigma] + ([] if f.text_sigma is None else [f.text_sigma]))
        check_kj_domain(np.array([f.mu0]), sigmas, math.radians(f.alpha_deg))
    except ParameterError as exc:
        raise MissingError(
            f"the parameters of Fig. 4 lie outside the model's domain: {exc}"
        ) from None


def _profile_parameters(latex: str) -> tuple[float, float, float]:
    """``(b, c, mu0)`` of a printed profile ``mu0 + b e^{-c i}``."""
    try:
        expr = parse_relation(latex, local_table({"i": i}), max_chars=500).rhs
    except FormulaError as exc:
        raise MissingError(f"the printed mu profile could not be read: {exc}") from None
    const, rest = expr.as_independent(i, as_Add=True)
    b, e = rest.as_independent(i, as_Add=False)
    if not isinstance(e, sp.exp) or not const.is_number or not b.is_number:
        raise MissingError(f"the printed mu profile {latex!r} is not of the form mu0 + b e^(-c i)")
    rate = -sp.expand(e.args[0]).coeff(i)
    if not rate.is_number or sp.expand(e.args[0] + rate * i) != 0:
        raise MissingError(f"the printed mu profile {latex!r} is not of the form mu0 + b e^(-c i)")
    return float(b), float(rate), float(const)
