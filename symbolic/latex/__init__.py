"""LaTeX rendering of derivations in the paper's notation."""

from __future__ import annotations

__all__ = ["paper_latex"]

from mumodel.symbolic.latex.printer import paper_latex
