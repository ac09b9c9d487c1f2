"""The mu-model derivation as an object with an explicit ``form`` step.

>>> from mumodel.symbolic import derive
>>> dv = derive()
>>> dv.step("closed-form").check.method
'induction + unrolled recursion'
>>> dv.results["saturation"]
g*m/(2*mu_w*(-mu*cos(alpha) + sin(alpha)))

Before :meth:`Derivation.form` is called the results are not available:

>>> Derivation().results
Traceback (most recent call last):
...
mumodel.symbolic.derivation.NotFormedError: call Derivation.form() first

The steps are grouped in sections (:mod:`mumodel.symbolic.derivation.sections`), each with
its title and introduction.  Every displayed line of every step is verified before the step is
constructed (:func:`~mumodel.symbolic.derivation.verify.verified_step`): the line's abstract
symbols are replaced by their definitions
(:class:`~mumodel.symbolic.derivation.steps.Definition`, shown ones are displayed with the
step, hidden ones refer to earlier steps) and the two sides are compared by
:func:`~mumodel.symbolic.derivation.checks.verify_equal`; a line whose left side is a limit is
checked as a limit, a right side with an ``O(...)`` term as a series.  Paper equations are cited
by their printed number: the source labels janss, eq1, eq2, eq3, ph, lambda, ph1, myjanss, kj,
mui, mu0, mui1 are the printed Eqs. (1) to (12).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import cache

import sympy as sp

from mumodel.symbolic.derivation.display import homogeneous_defs
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.sections import SECTIONS
from mumodel.symbolic.derivation.steps import Step, Steps
from mumodel.symbolic.latex.printer import paper_latex
from mumodel.symbolic.model import continuum as cont
from mumodel.symbolic.model import homogeneous as hom
from mumodel.symbolic.model.closed_form import closed_P
from mumodel.symbolic.model.equilibrium import moment_balance
from mumodel.symbolic.model.recursion import recursion_p_form_named
from mumodel.symbolic.symbols import i

__all__ = [
    "Derivation",
    "NotFormedError",
    "Section",
    "derive",
    "result",
    "results",
    "section_steps",
]


class NotFormedError(RuntimeError):
    """A result of a :class:`Derivation` was read before :meth:`Derivation.form`."""


class Derivation:
    """The ordered, verified steps of the mu-model derivation.

    Call :meth:`form` to run every step; each displayed line is verified before its step is
    stored, and a failing verification raises :class:`VerificationError` naming the step.

    Parameters
    ----------
    sections : sequence of Section
        The sections to form, in document order (default: the whole derivation,
        :data:`mumodel.symbolic.derivation.sections.SECTIONS`).

    Attributes
    ----------
    steps : Steps
        The steps in document order (after :meth:`form`): a list of :class:`Step` that a
        notebook shows as LaTeX.
    results : dict
        Named results as SymPy expressions over the documented symbols of
        :mod:`mumodel.symbolic.symbols` (after :meth:`form`).
    """

    def __init__(self, sections: Sequence[Section] = SECTIONS) -> None:
        self._plan = tuple(sections)
        self._steps: list[Step] | None = None
        self._results: dict[str, sp.Expr] | None = None
        self._sections: list[tuple[Section, list[Step]]] | None = None

    # -- read-only results -------------------------------------------------------------
    @property
    def steps(self) -> Steps:
        if self._steps is None:
            raise NotFormedError("call Derivation.form() first")
        return Steps(self._steps)

    @property
    def results(self) -> dict[str, sp.Expr]:
        if self._results is None:
            raise NotFormedError("call Derivation.form() first")
        return dict(self._results)

    def step(self, key: str) -> Step:
        """The step with identifier ``key``."""
        for s in self.steps:
            if s.key == key:
                return s
        raise KeyError(f"no step {key!r}; the steps: {', '.join(s.key for s in self.steps)}")

    def latex(self, name: str) -> str:
        """LaTeX of the result ``name`` in the paper's notation.

        Examples
        --------
        >>> derive().latex("zeta")
        '\\\\frac{\\\\sin {\\\\alpha} + 1}{\\\\cos {\\\\alpha}}'
        """
        results = self.results
        if name not in results:
            raise KeyError(f"no result {name!r}; the results: {', '.join(results)}")
        return paper_latex(results[name])

    def __repr__(self) -> str:
        if self._steps is None:
            return f"Derivation(not formed: {len(self._plan)} sections)"
        return f"Derivation({len(self._steps)} verified steps, {len(self._results or {})} results)"

    def _repr_latex_(self) -> str:
        if self._steps is None:
            return r"$\text{Derivation (not formed)}$"
        return Steps(self._steps)._repr_latex_()

    @property
    def sections(self) -> list[tuple[Section, Steps]]:
        """Each section (title, introduction) with its verified steps, in document order."""
        if self._sections is None:
            raise NotFormedError("call Derivation.form() first")
        return [(sec, Steps(steps)) for sec, steps in self._sections]

    # -- forming -------------------------------------------------------------------------
    def form(self) -> Derivation:
        """Run and verify every step of every section (idempotent). Returns ``self``."""
        if self._steps is not None:
            return self
        built = [(section, section.build()) for section in self._plan]
        self._sections = built
        self._steps = [s for _, steps in built for s in steps]
        self._results = self._collect()
        return self

    def _collect(self) -> dict[str, sp.Expr]:
        return results()


_CACHE: Derivation | None = None


def derive() -> Derivation:
    """The formed derivation (formed once per process and cached)."""
    global _CACHE
    if _CACHE is None:
        _CACHE = Derivation().form()
    return _CACHE


def _homogeneous(expr: Callable[[], sp.Expr]) -> Callable[[], sp.Expr]:
    return lambda: expr().xreplace(homogeneous_defs())


_RESULTS: dict[str, Callable[[], sp.Expr]] = {
    "vartheta": lambda: hom.vartheta_h,
    "theta": lambda: hom.theta_h,
    "eta": lambda: hom.eta_h,
    "zeta": lambda: cont.zeta_paper,
    "recursion": lambda: recursion_p_form_named(i),
    "P": lambda: closed_P(i),
    "saturation": _homogeneous(hom.P_saturation),
    "decay": _homogeneous(hom.decay_per_grain),
    "lambda": _homogeneous(cont.lambda_paper),
    "lambda_depth": _homogeneous(cont.lambda_depth),
    "htilde": _homogeneous(cont.htilde_consistent),
    "htilde_printed": _homogeneous(cont.htilde_paper),
    "kJ": _homogeneous(cont.kJ_paper),
    "kJ_depth": _homogeneous(cont.kJ_depth),
    "moment": lambda: moment_balance(i),
}
"""How each named result is computed from the model (the order is that of ``results``)."""


@cache
def result(name: str) -> sp.Expr:
    """One named result, computed alone (and cached); see :func:`results`.

    Examples
    --------
    >>> result("decay")
    (-mu_w + (mu*tan(alpha) + 1)/(-mu + tan(alpha)))/(mu_w + (mu*tan(alpha) + 1)/(-mu + tan(alpha)))
    """
    return _RESULTS[name]()


def results() -> dict[str, sp.Expr]:
    """The named results, straight from the model's functions, without forming the steps.

    The steps of :func:`derive` verify these same functions; a command that only needs a
    result (``mumodel check-formula``) reads it here in a fraction of a second, and a second
    call in one process reuses the first.

    Examples
    --------
    >>> results()["saturation"]
    g*m/(2*mu_w*(-mu*cos(alpha) + sin(alpha)))
    """
    return {name: result(name) for name in _RESULTS}


@cache
def section_steps(key: str) -> tuple[Step, ...]:
    """The verified steps of one section (``"closed_form"``, ...), formed alone and cached.

    Examples
    --------
    >>> [s.key for s in section_steps("closed_form")][:2]
    ['closed-form', 'one-grain']
    """
    for section in SECTIONS:
        if section.key == key:
            return tuple(section.build())
    raise KeyError(key)
