"""
Check your own formula against the model
========================================

You have a formula for the Janssen coefficient from your notes, or from another paper. Is it
the model's? :func:`~mumodel.symbolic.formula.check_formula` (the command
``mumodel check-formula``) takes the formula as LaTeX, reads it with a strict parser (it is
never executed), and compares it with one of the model's results: as an identity of rational
functions if it can, else by simplification, else at seeded random points of the admissible
domain.

Here we check two formulas against the model's Janssen coefficient ``kJ``: the paper's own,
written in the paper's notation, and a plausible one that is not the same.
"""

import math
import textwrap

import matplotlib.pyplot as plt
import numpy as np

from mumodel.numeric.janssen import kj_curve
from mumodel.numeric.paper import EQUATION_NUMBERS, FIG4
from mumodel.symbolic.formula import TARGETS, check_formula

print(f"kJ: {TARGETS['kJ']}")

# %%
# A formula that is the model's
# -----------------------------
# The paper's k_J written with eta, vartheta and zeta (the paper's notation is replaced by its
# definitions before the comparison). ``equal`` is True and ``method`` says how it was decided:
# an identity is a proof, not a numerical coincidence.

paper_kj = (
    r"\frac{\vartheta \zeta}{2} \left(\frac{\eta}{\mu_w} + 1\right)"
    r" \ln\left(\frac{\eta/\mu_w + 1}{\eta/\mu_w - 1}\right)"
)
same = check_formula(paper_kj, "kJ")
print(f"equal: {same.equal}")
print(f"method: {same.method}")
print(textwrap.fill(f"as understood: {same.formula}", 88))

# %%
# A formula that is not
# ---------------------
# Drop the factor vartheta (eta + mu_w) and you get the Janssen coefficient of the decay length
# in real depth, which the package reports beside the paper's (``kJ_depth``). Against ``kJ``
# the answer is ``equal: False``, with a point of the admissible domain where the two differ
# and both values there: a counterexample you can check by hand.

other_kj = r"\frac{\zeta}{2 \mu_w} \ln\left(\frac{\eta + \mu_w}{\eta - \mu_w}\right)"
different = check_formula(other_kj, "kJ")
print(f"equal: {different.equal}")
print(textwrap.fill(f"method: {different.method}", 88))
print(textwrap.fill(f"detail: {different.detail}", 88))
print(f"and against kJ_depth: equal = {check_formula(other_kj, 'kJ_depth').equal}")

# %%
# How far apart they are
# ----------------------
# The two coefficients at the paper's alpha = 45 deg, from the numeric side
# (:func:`~mumodel.numeric.janssen.kj_curve`, kernels generated from the same results). They
# differ by the factor vartheta (eta + mu_w), which is not 1.

mu_w = np.linspace(0.05, 0.5, 46)
fig, ax = plt.subplots(figsize=(7.2, 4.0), layout="constrained")
for mu in (0.5, FIG4.mu0, 0.8):
    curve = kj_curve([mu], mu_w, math.radians(FIG4.alpha_deg))
    (line,) = ax.plot(mu_w, curve.kJ_paper[0], label=f"paper, mu = {mu:g}")
    ax.plot(mu_w, curve.kJ_depth[0], "--", color=line.get_color(), label=f"depth, mu = {mu:g}")
ax.set_xlabel("wall friction mu_w")
ax.set_ylabel("Janssen coefficient k_J")
ax.set_title(f"k_J of eq. ({EQUATION_NUMBERS['kj']}) (solid) and from the depth (dashed)")
fig.legend(loc="outside right upper", fontsize="small")

# The wall friction of Fig. 4 (the paper's sigma is the wall's mu_w)
at = kj_curve([FIG4.mu0], [FIG4.sigma], math.radians(FIG4.alpha_deg))
print(
    f"at mu = {FIG4.mu0:g}, mu_w = {FIG4.sigma:g}: kJ = {at.kJ_paper[0, 0]:.4f}, "
    f"kJ_depth = {at.kJ_depth[0, 0]:.4f}"
)

plt.show()
