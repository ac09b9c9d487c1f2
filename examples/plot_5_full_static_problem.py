"""
The full static problem: envelopes, with and without the moment balance
=======================================================================

The μ-model fixes every friction force to its Coulomb bound (F = μP at the contacts, W = σN at
the walls). The full static problem only bounds them: every contact and wall force is an
unknown of its own, and any configuration that satisfies the balances of every grain within
the friction cones is admissible. :func:`~mumodel.numeric.envelope.envelope` computes, for
every contact, the smallest and the largest normal force over all admissible configurations
(two linear programmes per contact).

The paper imposes the two force balances of each grain. Adding the third, the moment
balance, changes the answer qualitatively: the smallest possible contact force grows with
depth without limit, so the column cannot saturate.
"""

import math

import matplotlib.pyplot as plt

from mumodel.numeric.envelope import StaticProblem, envelope
from mumodel.numeric.figures import figure_data
from mumodel.numeric.figures.envelope_data import column_bound
from mumodel.numeric.paper import ENVELOPE, EQUATION_NUMBERS, FIG4

# %%
# Two problems, one column
# ------------------------
# Fig. 4's column (its grains, angle and overweight), with the friction bounded by the
# largest values of its printed profile (``ENVELOPE``). ``cones="paper"`` keeps the paper's
# friction senses, 0 <= F <= mu_max P and 0 <= W <= sigma_max N.


def column(torque: bool) -> StaticProblem:
    """Fig. 4's column with the paper's cones, with or without the moment balance."""
    return StaticProblem.fig4(cones="paper", torque=torque)


forces_only = envelope(column(torque=False))
with_moments = envelope(column(torque=True))
print(f"balances: the paper's force balances, eq. ({EQUATION_NUMBERS['eq2']}), per grain")
print(f"mu_max = {ENVELOPE.mu_max:g}, sigma_max = {ENVELOPE.sigma_max:g}")
print(f"{'contact':>7} {'filled (g)':>10}   {'forces only (g)':>17}   {'with moments (g)':>17}")
filled = forces_only.problem.filled_mass()
for i in (0, 1, 2, 5, 10, 20, FIG4.grains - 1):
    print(
        f"{i:>7} {filled[i]:10.0f}   {forces_only.lower[i]:7.2f} - {forces_only.upper[i]:7.2f}"
        f"   {with_moments.lower[i]:7.2f} - {with_moments.upper[i]:7.2f}"
    )
print("statuses:", set(forces_only.status_max), set(with_moments.status_max))

# %%
# Why the minimum grows
# ---------------------
# Sum the moment balances and the vertical balances of all grains above a contact: every wall
# force cancels. What is left ties the contact's normal and tangential force to the weight
# above it, whatever the walls carry, so the friction the walls supply must be balanced in
# torque by the contact's own friction. With F <= mu_max P this bounds the contact force from
# below by a line in the filled mass (``column_bound``): it grows by a fixed amount per gram
# filled, and the linear programmes attain it from the third contact down.

bound = column_bound(filled, FIG4.overweight, FIG4.alpha_deg, ENVELOPE.mu_max)
a = math.radians(FIG4.alpha_deg)
slope = 1.0 / (math.cos(a) + ENVELOPE.mu_max * (1.0 + math.sin(a)))
print(
    f"lower bound at the bottom: {bound[-1]:.2f} g; the envelope's minimum: "
    f"{with_moments.lower[-1]:.2f} g"
)
print(f"growth: {slope:.4f} g of contact force per g filled")
print(
    f"largest gap between the minimum and the bound from contact 2 on: "
    f"{max(abs(with_moments.lower[2:] - bound[2:])):.2g} g"
)

# %%
# The μ-model inside
# ------------------
# Every μ-model solution with friction coefficients in the bounds is admissible for the force
# balances alone, so Fig. 4's curves lie inside the first band. They saturate near 80.8 g;
# with the moment balance imposed, no admissible configuration does.

fig4 = figure_data("fig4")
fig, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
ax.fill_between(
    filled,
    forces_only.lower,
    forces_only.upper,
    color="C0",
    alpha=0.25,
    label="force balances only",
)
ax.fill_between(
    filled,
    with_moments.lower,
    with_moments.upper,
    color="C3",
    alpha=0.3,
    label="with the moment balance",
)
ax.plot(filled, bound, ":", color="C3", label="lower bound (moment balance)")
for curve in fig4.series["curves"][1:]:
    ax.plot(curve.filled_mass, curve.apparent, color="k", lw=1)
ax.plot([], [], color="k", lw=1, label="Fig. 4's curves (mu-model)")
ax.set_xlabel("filled mass (g)")
ax.set_ylabel("contact force P_(i,i+1) (g)")
ax.set_xlim(0, float(filled[-1]))
ax.set_ylim(0, None)
ax.legend(loc="upper left", fontsize="small")

plt.show()
