"""
One step of the derivation, in a notebook
=========================================

:mod:`mumodel.symbolic` derives the model with SymPy, step by step, and verifies every displayed
line before the step exists. A :class:`~mumodel.symbolic.derivation.steps.Step` renders itself
in Jupyter: its ``_repr_latex_`` is the LaTeX a notebook typesets when the step is the last
expression of a cell.

Forming the whole derivation (:func:`mumodel.symbolic.derive`) takes a while;
:func:`~mumodel.symbolic.derivation.section_steps` forms one section alone. Here: the section
of the closed form of the contact forces.
"""

import textwrap

import matplotlib.pyplot as plt

from mumodel.numeric.paper import EQUATION_NUMBERS
from mumodel.symbolic.derivation import section_steps
from mumodel.symbolic.latex.printer import paper_latex

steps = section_steps("closed_form")
print("steps of the section:", ", ".join(s.key for s in steps))

# %%
# The step and its check
# ----------------------
# Each step records which equation of the paper it is (the LaTeX label of the paper's source;
# ``EQUATION_NUMBERS`` gives its printed number) and how it was verified.

step = steps[0]
print(f"{step.key}: {step.title}, the paper's eq. ({EQUATION_NUMBERS[step.paper]})")
print(textwrap.fill(step.statement, 88))
print(f"verified by: {step.check.method}")
print(textwrap.fill(f"how: {step.check.detail}", 88))

# %%
# What a notebook shows
# ---------------------
# In Jupyter, ``step`` alone in a cell displays the typeset equation. This is the LaTeX it
# receives (the step's equation, and the definition of T it uses):

print(step._repr_latex_())

# %%
# The same equation, typeset
# --------------------------
# Outside a notebook, matplotlib's mathtext can typeset the same LaTeX: the step's equation
# (``Step.latex``) and its definition of T, in the paper's notation, with display-style
# fractions.


def display(latex: str) -> str:
    """Mathtext in display style (``\\dfrac`` for ``\\frac``)."""
    return "$" + latex.replace(r"\frac", r"\dfrac") + "$"


fig = plt.figure(figsize=(6.4, 2.2))
fig.text(0.03, 0.68, display(step.latex()), fontsize=14)
(definition,) = (d for d in step.where if d.shown)
where = f"{paper_latex(definition.symbol)} = {paper_latex(definition.value)}"
fig.text(0.03, 0.18, "where  " + display(where), fontsize=14)
fig.text(0.98, 0.03, f"paper's eq. ({EQUATION_NUMBERS[step.paper]})", ha="right", fontsize=9)

plt.show()
