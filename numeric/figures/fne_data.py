"""Data of the ``fne`` figure: the force network ensemble beside the mu-model ensemble.

For the top :data:`~mumodel.numeric.sampling.measure.DEFAULT_GRAINS` grains of Fig. 4's
column (overweight 80.8 g, bounds of :data:`mumodel.numeric.paper.ENVELOPE`): the mean and
the 5-95 % band of every contact force under the flat measure on the admissible forces with
the paper's cones, with the paper's cones and the moment balance, and under the mu-model
ensemble (mu_i, sigma_i uniform in the same bounds), inside the envelope of the paper's
cones; and the distribution of ``f = P/<P>`` pooled over the contacts.  The
:data:`~mumodel.numeric.sampling.measure.FIGURE_CHAINS` chains run until every contact's P
has R-hat <= 1.01 and bulk and tail ESS >= 400, like ``sample``; the caption states the draws
and the diagnostics they reach.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mumodel.numeric.envelope import StaticProblem, envelope
from mumodel.numeric.figures.data import FigureData, FigureOptions
from mumodel.numeric.paper import ENVELOPE, FIG4
from mumodel.numeric.sampling.diagnostics import ESS_MIN, LEVELS, RHAT_MAX
from mumodel.numeric.sampling.fne import Run, RunSpec, force_polytope, sample
from mumodel.numeric.sampling.measure import (
    DEFAULT_GRAINS,
    DEFAULT_SEED,
    ENSEMBLE_CONFIGS,
    FIGURE_CHAINS,
    MEASURE,
)
from mumodel.numeric.sampling.report import mu_model_ensemble

__all__ = ["F_BINS", "fne_figure"]

F_BINS = np.linspace(0.0, 2.5, 26)
"""Bins of ``f = P/<P>`` in the distribution panel."""


def _problem(torque: bool) -> StaticProblem:
    return StaticProblem.fig4(grains=DEFAULT_GRAINS, torque=torque)


def _f_density(P: np.ndarray) -> np.ndarray:
    f = (P / P.mean(axis=1, keepdims=True)).ravel()
    counts, _ = np.histogram(f, bins=F_BINS)
    return np.asarray(counts / (f.size * np.diff(F_BINS)), dtype=np.float64)


def _verdict(*diags: dict[str, Any]) -> str:
    if all(d["converged"] for d in diags):
        return f"converged at every contact (R-hat <= {RHAT_MAX:g}, ESS >= {ESS_MIN})"
    return f"NOT converged at every contact (wanted R-hat <= {RHAT_MAX:g}, ESS >= {ESS_MIN})"


def fne_figure(options: FigureOptions) -> FigureData:
    """The ``fne`` figure's data (two short runs of the sampler and one mu-model ensemble)."""
    spec = RunSpec(chains=FIGURE_CHAINS, seed=DEFAULT_SEED)
    runs: dict[str, Run] = {
        "fne_paper": sample(force_polytope(_problem(False)), spec),
        "fne_paper_torque": sample(force_polytope(_problem(True)), spec),
    }
    prob = _problem(False)
    env = envelope(prob)
    ens_P, _ = mu_model_ensemble(prob, ENSEMBLE_CONFIGS, DEFAULT_SEED)
    pooled = {k: r.P.reshape(r.P.shape[0], -1) for k, r in runs.items()}
    pooled["mu_model"] = ens_P
    stats = {
        k: (P.mean(axis=1), np.quantile(P, LEVELS[0], axis=1), np.quantile(P, LEVELS[-1], axis=1))
        for k, P in pooled.items()
    }
    fm = prob.filled_mass()
    columns = ["i", "filled_mass", "envelope_min", "envelope_max"]
    for k in stats:
        columns += [f"{k}_mean", f"{k}_q05", f"{k}_q95"]
    rows: list[list[Any]] = []
    for i in range(prob.grains):
        row: list[Any] = [i, float(fm[i]), float(env.lower[i]), float(env.upper[i])]
        for mean, lo, hi in stats.values():
            row += [float(mean[i]), float(lo[i]), float(hi[i])]
        rows.append(row)
    dens = {k: _f_density(P) for k, P in pooled.items()}
    diag = {
        k: {
            "rhat_max": float(r.summary.rhat.max()),
            "ess_bulk_min": float(r.summary.ess_bulk.min()),
            "ess_tail_min": float(r.summary.ess_tail.min()),
            "converged": r.converged,
            "dimension": r.polytope.chart.dimension,
            "draws_per_chain": int(r.draws.shape[1]),
        }
        for k, r in runs.items()
    }
    fp, ft = diag["fne_paper"], diag["fne_paper_torque"]
    bottom = prob.grains - 1
    caption = (
        f"The force network ensemble (every admissible force configuration equally likely) of "
        f"the top {prob.grains} grains of Fig. 4's column (grains of {FIG4.mass:g} g, alpha = "
        f"pi/4, overweight {FIG4.overweight:g} g, mu_max = {ENVELOPE.mu_max:g}, sigma_max = "
        f"{ENVELOPE.sigma_max:g}), against filled mass: mean (line) and 5-95 % band (dashed "
        f"edges) of the contact force P_{{i,i+1}} with the paper's cones (blue; a polytope of "
        f"dimension {fp['dimension']}), with the paper's cones and the moment balance (red; "
        f"dimension {ft['dimension']}), and for the mu-model ensemble, mu_i ~ U[0, "
        f"{ENVELOPE.mu_max:g}], sigma_i ~ U[0, {ENVELOPE.sigma_max:g}] ({ENSEMBLE_CONFIGS} "
        f"packings; green), on the same support as the blue one, inside the envelope of the "
        f"paper's cones (grey). At "
        f"the bottom contact the means are {stats['fne_paper'][0][bottom]:.1f} g, "
        f"{stats['fne_paper_torque'][0][bottom]:.1f} g and {stats['mu_model'][0][bottom]:.1f} "
        f"g: the same support, different measures. Right: the density of f = P/<P> pooled "
        f"over the contacts, beside exp(-f). {FIGURE_CHAINS} chains of "
        f"{fp['draws_per_chain']} and {ft['draws_per_chain']} draws each, "
        f"{_verdict(fp, ft)} (R-hat at most {fp['rhat_max']:.3f} and {ft['rhat_max']:.3f}, "
        f"bulk ESS at least {fp['ess_bulk_min']:.0f} and {ft['ess_bulk_min']:.0f}, tail ESS "
        f"at least {fp['ess_tail_min']:.0f} and {ft['ess_tail_min']:.0f})."
    )
    params = {
        "grains": prob.grains,
        "mass": FIG4.mass,
        "alpha_deg": FIG4.alpha_deg,
        "overweight": FIG4.overweight,
        "mu_max": ENVELOPE.mu_max,
        "sigma_max": ENVELOPE.sigma_max,
        "measure": MEASURE,
        "chains": FIGURE_CHAINS,
        "seed": DEFAULT_SEED,
        "mu_model_configs": ENSEMBLE_CONFIGS,
        "diagnostics": diag,
        "f_bins": F_BINS.tolist(),
        "f_density": {k: v.tolist() for k, v in dens.items()},
        "options": options.as_dict(),
    }
    series = {
        "filled_mass": fm, "envelope": env, "stats": stats, "f_bins": F_BINS, "f_density": dens,
    }  # fmt: skip
    return FigureData(
        "fne",
        "The force network ensemble beside the mu-model ensemble",
        columns,
        rows,
        params,
        caption,
        [],
        series,
    )
