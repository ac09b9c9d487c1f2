"""Settings of the LaTeX output, as one frozen dataclass (the latexify pattern).

Everything that changes how a formula or the document looks is a field here, so two renders
with equal configurations are byte-identical.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

__all__ = ["DEFAULT", "LatexConfig"]


@dataclass(frozen=True)
class LatexConfig:
    """How formulas are printed and how long display lines are broken.

    Attributes
    ----------
    mul_symbol : {"juxtaposition", "cdot"}
        Products as ``m g`` (juxtaposition, the default) or ``m \\cdot g``.  Numbers next to
        each other always get ``\\cdot``.
    fold_function_brackets : bool
        ``\\sin\\alpha`` instead of ``\\sin(\\alpha)`` when the argument is a single symbol.
    long_frac_ratio : float or None
        A sum or product in the numerator of a fraction is moved out of it
        (``\\frac{g}{\\vartheta}\\sum ...``) when the numerator is this many times wider than the
        denominator; ``None`` keeps every numerator whole.
    font_size_pt : {10, 11, 12}
        Body font size of the document (``\\documentclass[11pt]{article}``).
    text_width_pt : float
        Width of the text block in points (A4 with the margins of :attr:`margin`).
    margin : str
        The ``geometry`` margin.
    number_width_pt : float
        Room left for an equation number ``(27)`` and its separation from the formula.
    continuation : str
        LaTeX that indents continuation rows of a broken equation.

    Examples
    --------
    >>> LatexConfig().row_width_pt
    405.0
    >>> LatexConfig(mul_symbol="cdot").multiplication
    ' \\\\cdot '
    """

    mul_symbol: Literal["juxtaposition", "cdot"] = "juxtaposition"
    fold_function_brackets: bool = True
    long_frac_ratio: float | None = 2.0
    font_size_pt: int = 11
    text_width_pt: float = 455.0
    margin: str = "2.5cm"
    number_width_pt: float = 50.0
    continuation: str = r"\quad"

    def __post_init__(self) -> None:
        if self.mul_symbol not in ("juxtaposition", "cdot"):
            raise ValueError(
                f"mul_symbol must be 'juxtaposition' or 'cdot' (got {self.mul_symbol!r})"
            )
        if self.font_size_pt not in (10, 11, 12):
            raise ValueError(f"font_size_pt must be 10, 11 or 12 (got {self.font_size_pt})")
        if not self.number_width_pt < self.text_width_pt:
            raise ValueError("number_width_pt must be smaller than text_width_pt")

    @property
    def row_width_pt(self) -> float:
        """Width one row of a displayed equation may take."""
        return self.text_width_pt - self.number_width_pt

    @property
    def multiplication(self) -> str:
        """The LaTeX between two factors."""
        return " \\cdot " if self.mul_symbol == "cdot" else " "


DEFAULT = LatexConfig()
"""The configuration ``mumodel derive`` uses (``derivations/`` is rendered with it)."""
