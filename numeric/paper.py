"""The paper's facts: its parameters, printed numbers and equation numbers, each with its source.

Every default, caption, audit sentence and document paragraph that quotes the paper reads it
from here; a test renders the generated texts with these values perturbed and finds none of
the original values left over.

>>> FIG4.overweight, FIG6.stated_saturation, EQUATION_NUMBERS["eq3"]
(80.8, 80.32, 4)
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

__all__ = [
    "DISPLAY",
    "ENVELOPE",
    "EQUATION_NUMBERS",
    "FIG2",
    "FIG4",
    "FIG5",
    "FIG6",
    "FIT_BENCH_SEED",
    "NUMBERED_ENVIRONMENTS",
    "UNNUMBERED",
    "VENDORED_PAPER",
    "EnvelopeParameters",
    "Fig2Parameters",
    "Fig4Parameters",
    "Fig5Parameters",
    "Fig6Parameters",
    "display_rows",
    "equation_number",
    "equation_numbers",
    "profile_latex",
    "profile_text",
    "stated_number_id",
    "vendored_paper_path",
]

VENDORED_PAPER = "mu-model.tex"
"""File name of the byte-identical copy of the paper's LaTeX source shipped in this package."""


def vendored_paper_path() -> Path:
    """The vendored copy of the paper (``mumodel/numeric/mu-model.tex``)."""
    return Path(str(resources.files("mumodel.numeric").joinpath(VENDORED_PAPER)))


NUMBERED_ENVIRONMENTS = ("equation", "multline", "align", "flalign", "gather", "eqnarray")
"""The displays LaTeX numbers (their starred forms are not numbered): ``equation`` and
``multline`` once, the others once per row."""

DISPLAY = re.compile(r"\\begin\{(" + "|".join(NUMBERED_ENVIRONMENTS) + r")\}(.*?)\\end\{\1\}", re.S)
"""A numbered display: its environment and its body."""

_LABEL = re.compile(r"\\label\{([^{}]+)\}")
UNNUMBERED = re.compile(r"\\(?:nonumber|notag)(?![A-Za-z])")
"""What keeps a row of an ``align`` from its number."""

_ROW_TOKEN = re.compile(r"\\\\(?:\[[^\]]*\])?|\\begin\{[^}]*\}|\\end\{[^}]*\}|\\[{}]|[{}]")


def display_rows(environment: str, body: str) -> list[tuple[int, str, bool]]:
    """``(offset, text, numbered)`` of every row of a display: the whole body for
    ``equation`` and ``multline``, else each ``\\\\`` outside braces and inner
    environments (``array``, ``cases``), numbered unless it holds ``\\nonumber`` or
    ``\\notag``.

    Examples
    --------
    >>> body = r"a &= b \\nonumber\\\\ c &= \\begin{cases} d \\\\ e \\end{cases}"
    >>> rows = display_rows("align", body)
    >>> [(at, numbered) for at, _, numbered in rows]
    [(0, False), (18, True)]
    """
    if environment in ("equation", "multline"):
        return [(0, body, True)]
    rows: list[tuple[int, str]] = []
    depth = start = 0
    for m in _ROW_TOKEN.finditer(body):
        tok = m.group(0)
        if tok == "{" or tok.startswith("\\begin"):
            depth += 1
        elif tok == "}" or tok.startswith("\\end"):
            depth -= 1
        elif tok.startswith("\\\\") and depth == 0:
            rows.append((start, body[start : m.start()]))
            start = m.end()
    rows.append((start, body[start:]))
    return [(at, row, not UNNUMBERED.search(row)) for at, row in rows if row.strip()]


def equation_numbers(source: str) -> dict[str, int]:
    """Printed number of each labelled equation of a LaTeX source, by label.

    LaTeX numbers every ``equation`` environment, and every row of an ``align`` (and the
    other :data:`NUMBERED_ENVIRONMENTS`) without ``\\nonumber``, in the order of the source,
    labelled or not (``equation*`` and ``\\[...\\]`` are not numbered); comments are left
    out.

    Examples
    --------
    >>> equation_numbers(r"\\begin{equation}a\\end{equation} \\[c\\] "
    ...                  r"\\begin{equation}\\label{b} b\\end{equation}")
    {'b': 2}
    >>> equation_numbers(r"\\begin{align} x \\nonumber \\\\ y \\label{y} \\\\ "
    ...                  r"z \\label{z}\\end{align}")
    {'y': 1, 'z': 2}
    """
    text = re.sub(r"(?<!\\)%[^\n]*", "", source)
    out: dict[str, int] = {}
    number = 0
    for m in DISPLAY.finditer(text):
        for _, row, numbered in display_rows(m.group(1), m.group(2)):
            number += numbered
            for label in _LABEL.findall(row):
                out[label] = number
    return out


EQUATION_NUMBERS: dict[str, int] = equation_numbers(vendored_paper_path().read_text("utf-8"))
"""Printed equation number of each labelled equation of the paper, read from its source."""


def equation_number(label: str) -> int:
    """The printed number of the paper's equation with LaTeX label ``label``.

    >>> equation_number("kj")
    9
    """
    return EQUATION_NUMBERS[label]


@dataclass(frozen=True)
class Fig4Parameters:
    """Sec. 2.2 and the caption of Fig. 4."""

    grains: int = 50  # "Vessel contains 50 grains"
    mass: float = 10.0  # "each one of mass 10 g"
    alpha_deg: float = 45.0  # "alpha_{i,i+1} = pi/4"
    sigma: float = 0.25  # "sigma_i = 0.25"
    mu0: float = 0.65  # "mu_{i,i+1} = 0.65"
    overweight: float = 80.8  # "P_0 = 80.8 g"
    b: float = -0.1  # "mu_{i,i+1} = 0.65 - 0.1 e^{-0.5 i}"
    c: float = 0.5


@dataclass(frozen=True)
class Fig2Parameters:
    """Sec. 2 text and the caption of Fig. 2."""

    grains: int = 50
    configs: int = 100  # "averaging was performed over the 100 configurations"
    mass: float = 10.0
    alpha_deg: float = 45.0
    mu_range: tuple[float, float] = (0.63, 0.73)
    sigma_range: tuple[float, float] = (0.25, 0.27)
    seed: int = 2007  # our choice: the paper gives no seed


@dataclass(frozen=True)
class Fig6Parameters:
    """Caption of Fig. 6 (b from -0.2 to 0 through 0.02; saturated pressure 80.32 g)."""

    b_start: float = -0.2
    b_stop: float = 0.0
    b_step: float = 0.02
    stated_saturation: float = 80.32  # caption of Fig. 6
    stated_overweight_fig7: float = 80.83  # caption of Fig. 7


@dataclass(frozen=True)
class Fig5Parameters:
    """Sec. 3.1 on Fig. 5."""

    stated_mu_range: tuple[float, float] = (0.55, 0.65)  # "mu changes from 0.55 to 0.65"


FIG4 = Fig4Parameters()


@dataclass(frozen=True)
class EnvelopeParameters:
    """Bounds of the full static problem (``mumodel envelope`` and its figure).

    The paper states only that each mu lies in [0, mu_f] (Sec. 1, after its eq. (2)); it gives no
    mu_f.  The defaults take the largest values of Fig. 4's printed profile: mu_max = the bulk
    mu0 (which the profile mu0 + b e^{-c i} with b < 0 never exceeds) and sigma_max = its sigma.
    """

    mu_max: float = FIG4.mu0
    sigma_max: float = FIG4.sigma
    rolling: tuple[float, float] = (0.01, 0.05)  # our choice: well below and near the paper's R*
    tolerance: float = 1e-9  # violation accepted, relative to the size of the grain's balances


ENVELOPE = EnvelopeParameters()
FIG5 = Fig5Parameters()
FIG2 = Fig2Parameters()
FIG6 = Fig6Parameters()

FIT_BENCH_SEED = 60
"""Seed of the noise on the synthetic curves of the fit benchmark (our choice, not the paper's)."""


def profile_text(mu0: float | None = None, b: float | None = None, c: float | None = None) -> str:
    """The profile ``mu_{i,i+1} = mu0 + b e^{-c i}`` in plain text (default: Fig. 4's).

    Examples
    --------
    >>> profile_text(), profile_text(0.65, 0.1, 0.5)
    ('0.65 - 0.1 e^(-0.5 i)', '0.65 + 0.1 e^(-0.5 i)')
    """
    mu0 = FIG4.mu0 if mu0 is None else mu0
    b = FIG4.b if b is None else b
    c = FIG4.c if c is None else c
    return f"{mu0:g} {'-' if b < 0 else '+'} {abs(b):g} e^(-{c:g} i)"


def profile_latex(b: float | None, mu0: float | None = None, c: float | None = None) -> str:
    """The profile of Fig. 4 in LaTeX math (no dollars) with ``b``; ``b=None`` writes ``b``.

    Examples
    --------
    >>> print(profile_latex(-0.1), profile_latex(b=None))
    0.65-0.1\\,e^{-0.5i} 0.65+b\\,e^{-0.5i}
    """
    mu0 = FIG4.mu0 if mu0 is None else mu0
    c = FIG4.c if c is None else c
    term = "+b" if b is None else f"{b:+g}"
    return f"{mu0:g}{term}\\,e^{{-{c:g}i}}"


def stated_number_id(which: str) -> str:
    """Audit id of a number the paper states: ``"overweight"``, ``"fig6"`` or ``"fig7"``.

    >>> stated_number_id("fig6")
    'num:fig6-80.32'
    """
    value = {
        "overweight": FIG4.overweight,
        "fig6": FIG6.stated_saturation,
        "fig7": FIG6.stated_overweight_fig7,
    }[which]
    return f"num:{which}-{value:g}"
