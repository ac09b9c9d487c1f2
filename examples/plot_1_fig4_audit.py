"""
Fig. 4 of the paper, and where its top curve differs
====================================================

The paper's Fig. 4 shows the apparent mass at the bottom of a column of grains against the
mass filled in, three times: without overweight, with an overweight on top and a constant
friction, and with the same overweight and a friction that changes near the top (the "top
curve", which the paper describes as having a maximum inside the silo).

This example computes the figure's data with the library, plots it, and then reads the audit
entry on the top curve: with the friction profile exactly as printed, the model gives no
maximum inside the column.
"""

import textwrap

import matplotlib.pyplot as plt

from mumodel.numeric.experiments import peak
from mumodel.numeric.figures import figure_data
from mumodel.numeric.paper import EQUATION_NUMBERS, FIG4, profile_text
from mumodel.symbolic.audit import run_audit

# %%
# The figure's data
# -----------------
# :func:`~mumodel.numeric.figures.figure_data` computes every curve of the figure from the
# paper's printed parameters (``FIG4``), solving the closed form of the contact forces. The
# series hold the three curves of the paper and, for comparison, the top curve with the sign of
# the profile's *b* mirrored (not a value the paper prints).

data = figure_data("fig4")
no_overweight, constant_mu, top = data.series["curves"]
mirrored = data.series["other"]

print(f"{FIG4.grains} grains of {FIG4.mass:g} g, sigma = {FIG4.sigma:g}, alpha = 45 deg")
print(f"contact forces: the closed form, the paper's eq. ({EQUATION_NUMBERS['eq3']})")
print(
    f"top curve: mu_(i,i+1) = {profile_text()}, the paper's eq. ({EQUATION_NUMBERS['mui']}), "
    f"overweight {FIG4.overweight:g} g"
)
print(f"saturation of the homogeneous column: {data.parameters['saturation']:.3f} g")
print()
print(f"{'curve':<34} {'first contact':>13} {'minimum':>8} {'largest':>8} {'bottom':>8}")
for name, curve in (
    ("no overweight", no_overweight),
    (f"{FIG4.overweight:g} g, constant mu", constant_mu),
    (f"{FIG4.overweight:g} g, profile as printed", top),
    (f"{FIG4.overweight:g} g, profile, b mirrored", mirrored),
):
    p = curve.apparent
    print(f"{name:<34} {p[0]:13.2f} {p.min():8.2f} {p.max():8.2f} {p[-1]:8.2f}")

# %%
# The plot
# --------
# Apparent mass (the normal force of the bottom contact, g) against filled mass. The dotted
# line is the overweight: the printed top curve (red) jumps above it at the first grain and
# then dips *below* it before it returns; only the mirrored sign (grey) has a maximum inside.

fig, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
ax.plot(top.filled_mass, top.apparent, "o-", ms=3, color="C3", label=f"mu = {profile_text()}")
ax.plot(constant_mu.filled_mass, constant_mu.apparent, color="C0", label=f"mu = {FIG4.mu0:g}")
ax.plot(no_overweight.filled_mass, no_overweight.apparent, color="k", label="no overweight")
ax.plot(
    mirrored.filled_mass,
    mirrored.apparent,
    "--",
    color="0.5",
    label=f"mu = {profile_text(b=-FIG4.b)} (sign mirrored, not printed)",
)
ax.axhline(FIG4.overweight, ls=":", lw=0.8, color="0.3")
ax.set_xlabel("filled mass (g)")
ax.set_ylabel("apparent mass (g)")
ax.set_xlim(0, float(top.filled_mass[-1]))
ax.set_ylim(0, 1.15 * float(mirrored.apparent.max()))
ax.legend(loc="lower right", fontsize="small")
ax.set_title(f"Fig. 4 from the model ({FIG4.overweight:g} g overweight)")
zoom = ax.inset_axes((0.45, 0.42, 0.5, 0.3))  # the top curves near the overweight
for curve, style, color in ((top, "o-", "C3"), (constant_mu, "-", "C0"), (mirrored, "--", "0.5")):
    zoom.plot(curve.filled_mass, curve.apparent, style, ms=2, color=color)
zoom.axhline(FIG4.overweight, ls=":", lw=0.8, color="0.3")
zoom.set_xlim(0, 200)
zoom.tick_params(labelsize="x-small")

# %%
# What the figure's finding says
# ------------------------------
# The data carry their verdicts: each compares a statement of the paper with the model, and
# it is the audit's own judgement of that statement (one judgement, under the audit's id).

(finding,) = data.findings
top_peak = peak(top)
print(f"{finding.id}: {finding.status}")
print(textwrap.fill(f"paper: {finding.printed}", 88))
print(textwrap.fill(f"model: {finding.derived}", 88))
print(f"largest value at contact {top_peak.index}, interior maximum: {top_peak.interior_value}")
print(f"audit entry: {finding.id}")

# %%
# The audit entry
# ---------------
# :func:`~mumodel.symbolic.audit.run_audit` audits every equation, number and claim of the
# printed paper (the copy shipped with the package) against the model; here we read the one
# entry the figure points to. ``differs`` means the printed paper and the model disagree, and
# the detail says where and by how much.

entries = {entry.id: entry for entry in run_audit()}
entry = entries[finding.id]
print(f"{entry.id} ({entry.source}): {entry.status}")
print(textwrap.fill(f"printed: {entry.printed}", 88))
print(textwrap.fill(f"derived: {entry.derived}", 88))
print(textwrap.fill(f"detail: {entry.detail}", 88))

plt.show()
