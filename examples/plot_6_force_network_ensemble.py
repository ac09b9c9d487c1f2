"""
The force network ensemble beside the μ-model ensemble
======================================================

The envelope says what each contact force *can* be. The force network ensemble says what it
*typically* is when every admissible force configuration is equally likely: the flat measure
on the polytope of admissible forces (Snoeijer, Vlugt, van Hecke & van Saarloos, PRL 92,
054302 (2004)). :func:`~mumodel.numeric.sampling.fne.sample` draws from it with hit-and-run
chains and reports their diagnostics (R-hat, effective sample size, Monte Carlo standard
errors): a mean without them is not a result.

Beside it, the μ-model ensemble on the same bounds: random friction coefficients, each
packing solved exactly. The two are different measures, and the plot shows how different.
"""

import textwrap

import matplotlib.pyplot as plt
import numpy as np

from mumodel.numeric.envelope import StaticProblem, envelope
from mumodel.numeric.paper import EQUATION_NUMBERS, FIG4
from mumodel.numeric.sampling.diagnostics import ESS_MIN, LEVELS, RHAT_MAX
from mumodel.numeric.sampling.fne import RunSpec, force_polytope, sample
from mumodel.numeric.sampling.measure import DEFAULT_SEED, ENSEMBLE_CONFIGS, MEASURE
from mumodel.numeric.sampling.report import mu_model_ensemble

GRAINS = 6
"""The top of Fig. 4's column: small, so that the chains converge in a second or two."""

# %%
# The polytope and the chains
# ---------------------------
# :func:`~mumodel.numeric.sampling.fne.force_polytope` builds the admissible set of a
# :class:`~mumodel.numeric.envelope.StaticProblem` (the paper's cones, its force balances,
# and the moment balance when ``torque=True``). With ``RunSpec()``, the defaults of ``mumodel
# sample``, the chains run until every contact has R-hat and bulk and tail ESS within the
# limits.

print(textwrap.fill(f"measure: {MEASURE}", 88))
print(f"balances: the paper's force balances, eq. ({EQUATION_NUMBERS['eq2']}) (and moments)")
runs = {}
for torque in (False, True):
    problem = StaticProblem.fig4(grains=GRAINS, torque=torque)
    run = sample(force_polytope(problem), RunSpec())
    runs[torque] = run
    s = run.summary
    print(
        f"moment balance {torque!s:>5}: dimension {run.polytope.chart.dimension}, "
        f"{run.draws.shape[0]} chains x {run.draws.shape[1]} draws, converged {run.converged} "
        f"(max R-hat {s.rhat.max():.4f} <= {RHAT_MAX:g}, min ESS bulk {s.ess_bulk.min():.0f}, "
        f"tail {s.ess_tail.min():.0f} >= {ESS_MIN})"
    )

# %%
# Per contact: the envelope, the two ensembles
# --------------------------------------------
# The mean of every contact force under the flat measure, without and with the moment
# balance, each with its Monte Carlo standard error, and the mean of the μ-model ensemble
# (mu_i, sigma_i uniform in the same bounds, independent per contact).

flat = runs[False]
problem = flat.polytope.problem
env = envelope(problem)
ensemble, stats = mu_model_ensemble(problem, ENSEMBLE_CONFIGS, DEFAULT_SEED)
print(f"mu-model ensemble: {stats['draws']}, {stats['configs']} packings")
print(
    f"{'contact':>7} {'envelope (g)':>16} {'FNE mean (g)':>16} {'with moments (g)':>16} "
    f"{'mu-model (g)':>12}"
)
for i in range(GRAINS):
    means = [f"{r.summary.mean[i]:8.2f} +/- {r.summary.mean_mcse[i]:4.2f}" for r in runs.values()]
    print(
        f"{i:>7} {env.lower[i]:7.2f} - {env.upper[i]:6.2f} {means[0]:>16} {means[1]:>16} "
        f"{stats['mean'][i]:12.2f}"
    )

# %%
# The plot
# --------
# Mean (line) and 5-95 % band (dashed edges) of every contact force against filled mass,
# inside the envelope (black, dashed). The measures differ: under the flat measure the mean
# contact force is about 100 g, well above the overweight, while the μ-model ensemble's mean
# stays close to the overweight, as the solutions of Fig. 4 do. The moment balance shrinks the
# admissible set (a polytope of lower dimension) and, in these top grains, moves the flat
# measure's mean down towards the μ-model's; deeper in the column its lower bound grows with
# the filled mass (the previous example).

filled = problem.filled_mass()
lo, hi = LEVELS[0], LEVELS[-1]
fig, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
ax.plot(filled, env.lower, "k--", lw=0.8, label="envelope (force balances)")
ax.plot(filled, env.upper, "k--", lw=0.8)
bands = {
    "FNE, force balances": (runs[False].P.reshape(GRAINS, -1), "C0"),
    "FNE, with the moment balance": (runs[True].P.reshape(GRAINS, -1), "C3"),
    "mu-model ensemble": (ensemble, "C2"),
}
for label, (P, color) in bands.items():
    low, high = np.quantile(P, lo, axis=1), np.quantile(P, hi, axis=1)
    # faint fills with dashed edges: where bands overlap, each one's extent still shows
    ax.fill_between(filled, low, high, color=color, alpha=0.1)
    ax.plot(filled, low, filled, high, color=color, lw=0.6, ls="--")
    ax.plot(filled, P.mean(axis=1), color=color, label=label)
ax.set_xlabel("filled mass (g)")
ax.set_ylabel("contact force P_(i,i+1) (g)")
ax.set_title(f"top {GRAINS} grains of Fig. 4's column, {FIG4.overweight:g} g overweight")
ax.legend(loc="upper left", fontsize="small")

plt.show()
