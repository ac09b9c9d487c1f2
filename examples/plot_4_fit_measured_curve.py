"""
Fit a measured apparent-mass curve
==================================

You have measured the apparent mass at the bottom of a column while filling it, and you want
the friction the model needs to explain it. :func:`~mumodel.numeric.fit.fit_curve` (the
command ``mumodel fit``) fits the model by least squares inside the box where every packing is
admissible, and fits the classical Janssen form to the same data beside it.

The "measurement" here is made up, so that we know the answer: the top curve of the paper's
Fig. 4 (the friction profile as printed), one point per grain, plus Gaussian noise of a stated
size. The example writes it as the CSV file ``mumodel fit`` reads (in a temporary folder) and
reads it back.
"""

import csv
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from mumodel.numeric import Packing, solve
from mumodel.numeric.fit import FitResult, FitSetup, fit_curve, read_curve
from mumodel.numeric.paper import EQUATION_NUMBERS, FIG4, profile_text

NOISE = 0.3
"""Standard deviation of the made-up measurement noise, g (our choice)."""
SEED = 4
"""Seed of the noise (our choice)."""

# %%
# A curve to fit
# --------------
# The contact forces of Fig. 4's top curve from the closed form, with noise added, written
# with an ``uncertainty`` column (one standard deviation per row, so the fit's errors are
# absolute).

truth = solve(Packing.profile(grains=FIG4.grains, b=FIG4.b, c=FIG4.c, P0=FIG4.overweight))
filled = truth.filled_mass[0]
measured = truth.P[0] + np.random.default_rng(SEED).normal(0.0, NOISE, filled.size)
with tempfile.TemporaryDirectory() as folder:  # put your own file's path here instead
    path = Path(folder) / "measured.csv"
    with path.open("w", newline="", encoding="utf-8") as f:
        out = csv.writer(f)
        out.writerow(["filled_mass", "apparent_mass", "uncertainty"])
        out.writerows([m, p, NOISE] for m, p in zip(filled, measured, strict=True))
    print(*path.read_text(encoding="utf-8").splitlines()[:3], "...", sep="\n")
    data = read_curve(path)
print(f"{data.size} points, noise {NOISE:g} g")
print(f"true profile: mu_(i,i+1) = {profile_text()} (the paper's eq. ({EQUATION_NUMBERS['mui']}))")

# %%
# The profile fit
# ---------------
# The settings that are not fitted are those of the measurement: the grains' mass and angle,
# the overweight, and the wall friction sigma (fixed here). The profile model fits mu0, b and
# c of mu_(i,i+1) = mu0 + b e^(-c i). Each parameter comes with its standard error; the
# warnings say when an error is not an interval (a parameter at a bound of the box, a
# near-singular covariance); the notes say how the errors were obtained.

setup = FitSetup(overweight=FIG4.overweight, sigma=FIG4.sigma)


def report(fit: FitResult) -> None:
    """Print a fit's parameters with their standard errors, chi2, warnings and notes."""
    st = fit.stats
    for name, value, err in zip(st.names, fit.values, st.stderr, strict=True):
        print(f"{name:>6} = {value:8.4f} +/- " + ("undefined" if err is None else f"{err:.4f}"))
    print(f"chi2 = {st.chi2:.1f} for {st.dof} degrees of freedom; uncertainty {st.kind}")
    if not fit.warnings:
        print("warnings: none")
    for line in fit.warnings:
        print("warning:", line)
    for line in fit.notes:
        print("note:", line)


profile = fit_curve(data, "profile", setup)
report(profile)

# %%
# The homogeneous model and the Janssen fit beside it
# ---------------------------------------------------
# A single mu for every contact cannot follow the dip below the overweight: its best fit sits
# at the edge of the admissible box (mu = 0), and the warning says that its standard error is
# then no interval; a note says that mu and sigma are nearly redundant. The classical Janssen
# form p(z) = p_inf (1 - exp(-z/lambda)) starts at 0 and cannot follow an overweight at all:
# it jumps to p_inf within the first grain. Compare the chi2 of the three fits with their
# degrees of freedom: only the profile's is near it.

homogeneous = fit_curve(data, "homogeneous", FitSetup(overweight=FIG4.overweight))
janssen = profile.janssen
assert janssen is not None
report(homogeneous)
print(
    f"Janssen: chi2 = {janssen.stats.chi2:.1f}, dof {janssen.stats.dof}, "
    f"p_inf = {janssen.p_inf:.2f} g, lambda = {janssen.decay_length:.3g} g of filled mass"
)
print("Janssen parameters at a bound:", ", ".join(janssen.at_bound) or "none")
p_inf = profile.derived["P_inf"]
print(f"profile fit's saturation P_inf = {p_inf['value']:.3f} +/- {p_inf['stderr']:.3f} g")

# %%
# The plot
# --------
# Data with their error bars, the three fits, and the residuals (data minus fit, in the fits'
# colours) below.

fig, (top, bottom) = plt.subplots(
    2, 1, figsize=(6.4, 5.2), sharex=True, height_ratios=(3, 1.4), layout="constrained"
)
top.errorbar(filled, measured, yerr=NOISE, fmt="o", ms=3, color="k", label="data")
top.plot(profile.curve_filled, profile.curve_apparent, color="C3", label="mu-model, profile")
top.plot(homogeneous.curve_filled, homogeneous.curve_apparent, color="C0", label="mu-model, one mu")
top.plot(filled, janssen.model, "--", color="C2", label="Janssen")
top.set_ylabel("apparent mass (g)")
top.legend(fontsize="small")
for fit, color in ((profile, "C3"), (homogeneous, "C0")):
    bottom.plot(filled, fit.residuals, ".", color=color)
bottom.plot(filled, measured - janssen.model, ".", color="C2")
bottom.axhline(0.0, color="0.5", lw=0.8)
bottom.set_xlabel("filled mass (g)")
bottom.set_ylabel("residual (g)")

plt.show()
