"""The payload, table and saved draws of ``mumodel sample``.

Every draw is checked before anything is written: the balances to
:data:`~mumodel.numeric.envelope.RESIDUAL_TOLERANCE` relative to the load, and every
inequality and bound to the same tolerance; a draw that fails is an internal error.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.envelope import RESIDUAL_TOLERANCE, envelope
from mumodel.numeric.errors import InternalError
from mumodel.numeric.io import atomic_path
from mumodel.numeric.sampling.diagnostics import ESS_MIN, LEVELS, RHAT_MAX, Summary
from mumodel.numeric.sampling.fne import Run
from mumodel.numeric.sampling.measure import ALGORITHM, MEASURE
from mumodel.numeric.sampling.report import (
    force_distribution,
    mu_model_ensemble,
    neighbour_correlation,
)

__all__ = ["check_draws", "sample_payload", "save_samples", "table_footer", "table_rows"]

Array = NDArray[np.float64]


def check_draws(run: Run) -> tuple[float, float]:
    """``(largest balance residual, largest inequality excess)`` of the draws, relative to the
    load; raises :class:`~mumodel.numeric.errors.InternalError` above the tolerance."""
    fp = run.polytope
    x = run.draws.reshape(-1, run.draws.shape[-1]) / fp.load
    eq, ub = fp.polytope.violation(x)
    res, exc = float(eq.max(initial=0.0)), float(ub.max(initial=0.0))
    if res > RESIDUAL_TOLERANCE or exc > RESIDUAL_TOLERANCE:
        raise InternalError(
            f"internal error: a draw violates the balances by {res:.3g} or an inequality by "
            f"{exc:.3g} (relative); tolerance {RESIDUAL_TOLERANCE:g}"
        )
    return res, exc


def _key(q: float) -> str:
    return f"q{round(100 * q):02d}"


def _verdict(s: Summary, memory_capped: bool = False) -> dict[str, Any]:
    w = s.worst()
    bad = []
    if w["rhat_max"] > RHAT_MAX:
        bad.append(f"R-hat {w['rhat_max']:.4g} at contact {w['rhat_at']} (limit {RHAT_MAX})")
    if w["ess_bulk_min"] < ESS_MIN:
        bad.append(
            f"bulk ESS {w['ess_bulk_min']:.4g} at contact {w['ess_bulk_at']} (limit {ESS_MIN})"
        )
    if w["ess_tail_min"] < ESS_MIN:
        bad.append(
            f"tail ESS {w['ess_tail_min']:.4g} at contact {w['ess_tail_at']} (limit {ESS_MIN})"
        )
    more = (
        "the recorded draws reached their memory cap (fewer chains or a shorter column)"
        if memory_capped
        else "draw more (--samples, --ess, --max-steps)"
    )
    msg = "; ".join(bad) + f"; {more}" if bad else "converged"
    return {
        "converged": not bad,
        "criteria": {"rhat_max": RHAT_MAX, "ess_bulk_min": ESS_MIN, "ess_tail_min": ESS_MIN},
        **w,
        "message": msg,
    }


def _opt(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _contacts(run: Run) -> list[dict[str, Any]]:
    s = run.summary
    prob = run.polytope.problem
    env = envelope(prob)
    fm = prob.filled_mass()
    rows = []
    for i in range(prob.grains):
        row: dict[str, Any] = {
            "contact": i,
            "filled_mass": float(fm[i]),
            "envelope_min": _opt(float(env.lower[i])),
            "mean": float(s.mean[i]),
            "mean_mcse": float(s.mean_mcse[i]),
            "std": float(s.std[i]),
            "std_mcse": float(s.std_mcse[i]),
        }
        for j, q in enumerate(LEVELS):
            row[_key(q)] = float(s.quantiles[j, i])
            row[_key(q) + "_mcse"] = float(s.quantiles_mcse[j, i])
        row |= {
            "rhat": float(s.rhat[i]),
            "ess_bulk": float(s.ess_bulk[i]),
            "ess_tail": float(s.ess_tail[i]),
            "envelope_max": _opt(float(env.upper[i])),
            "envelope_max_status": env.status_max[i],
        }
        rows.append(row)
    return rows


def _doubling(run: Run, doubled: Run) -> dict[str, Any]:
    a, b = run.summary, doubled.summary
    z = (b.mean - a.mean) / np.sqrt(a.mean_mcse**2 + b.mean_mcse**2)
    rel = (b.mean - a.mean) / a.mean
    return {
        "force_cap": doubled.polytope.force_cap,
        "mean": b.mean.tolist(),
        "mean_mcse": b.mean_mcse.tolist(),
        "relative_change_of_mean": rel.tolist(),
        "largest_relative_change": float(np.abs(rel).max()),
        "largest_change_in_mcse": float(np.abs(z).max()),
        "converged": doubled.converged,
    }


def sample_payload(
    run: Run, doubled: Run | None, compare: bool, compare_configs: int
) -> dict[str, Any]:
    """The JSON payload (every other format is drawn from it)."""
    residual, excess = check_draws(run)
    fp, spec = run.polytope, run.spec
    pooled = run.P.reshape(run.P.shape[0], -1)
    payload: dict[str, Any] = {
        "parameters": {
            **fp.problem.describe(),
            "force_cap": fp.force_cap,
            "chains": spec.chains,
            "samples": spec.samples,
            "ess_target": None if spec.samples is not None else spec.ess,
            "max_steps": spec.max_steps,
            "seed": spec.seed,
            "workers": spec.workers,
        },
        "measure": {
            "description": MEASURE,
            "coordinates": list(fp.names),
            "unknowns": fp.unknowns,
            "rank_of_equalities": fp.chart.rank,
            "dimension": fp.chart.dimension,
            "bounded": fp.bounded,
            "force_cap": fp.force_cap,
            "units": "forces in g (force / g)",
        },
        "sampler": {
            "algorithm": ALGORITHM,
            "rounded": fp.chart.frame.rounded,
            "engine": spec.sampler,
            "chains": spec.chains,
            "warm_up_steps_per_chain": run.warm_up,
            "steps_per_chain": run.steps,
            "thin": run.thin,
            "draws_per_chain": int(run.draws.shape[1]),
            # no target with a fixed --samples: null, not a 'met' the run never aimed at
            "ess_target_met": run.target_met if spec.samples is None else None,
            "largest_balance_residual": residual,
            "largest_inequality_excess": excess,
        },
        "convergence": _verdict(run.summary, run.memory_capped),
        "contacts": _contacts(run),
        "force_distribution": force_distribution(pooled),
        "neighbour_correlation": neighbour_correlation(pooled),
    }
    if doubled is not None:
        check_draws(doubled)
        payload["cap_doubled"] = _doubling(run, doubled)
    if compare:
        P, stats = mu_model_ensemble(fp.problem, compare_configs, spec.seed)
        stats["force_distribution"] = force_distribution(P)
        stats["neighbour_correlation"] = neighbour_correlation(P)
        same = fp.problem.cones == "paper" and not fp.problem.torque
        stats["support"] = (
            "the same polytope (paper cones without moment balance: exactly the mu-model's "
            "solutions)"
            if same
            else "not the same: the mu-model's solutions satisfy neither the moment balance "
            "nor need full cones; shown beside it only"
        )
        payload["mu_model_ensemble"] = stats
    return payload


def table_rows(run: Run, payload: dict[str, Any]) -> tuple[list[str], list[list[Any]], str]:
    """Columns, rows and header of the table and CSV formats."""
    keys = ["contact", "filled_mass", "envelope_min", "mean", "mean_mcse", "std", "std_mcse"]
    for q in LEVELS:
        keys += [_key(q), _key(q) + "_mcse"]
    keys += ["rhat", "ess_bulk", "ess_tail", "envelope_max"]
    names = ["i" if k == "contact" else k for k in keys]
    rows: list[list[Any]] = [
        [("unbounded" if c[k] is None else c[k]) for k in keys] for c in payload["contacts"]
    ]
    ens = payload.get("mu_model_ensemble")
    if ens is not None:
        names += ["ens_mean", "ens_std", "ens_q05", "ens_q50", "ens_q95"]
        for i, r in enumerate(rows):
            r += [ens["mean"][i], ens["std"][i]] + [ens["quantiles"][str(q)][i] for q in LEVELS]
    m, smp = payload["measure"], payload["sampler"]
    p = payload["parameters"]
    what = f"{p['cones']} cones" + (", moment balance" if p["torque"] else "")
    what += f", rolling R = {p['rolling']:g}" if p["rolling"] is not None else ""
    what += f", force cap {m['force_cap']:g} g" if m["force_cap"] is not None else ""
    header = (
        f"# force network ensemble ({what}): flat measure on a polytope of dimension "
        f"{m['dimension']} ({m['unknowns']} force coordinates, rank of the balances "
        f"{m['rank_of_equalities']}); {smp['chains']} chains x {smp['draws_per_chain']} draws "
        f"(thin {smp['thin']}, {smp['steps_per_chain']} steps after "
        f"{smp['warm_up_steps_per_chain']} of warm-up"
        f"{'' if smp['rounded'] else '; unrounded: PolyRound did not converge'}); "
        f"{payload['convergence']['message']}; forces in g"
    )
    return names, rows, header


def table_footer(payload: dict[str, Any]) -> str:
    """The force distribution, the neighbour correlations and the cap test, as ``#`` lines."""
    lines = []
    for b in payload["force_distribution"]["bands"]:
        tail = ", ".join(
            f"f>{t['f']:g}: {t['sampled']:.4g} (exp {t['exp']:.4g}, gauss {t['gaussian']:.4g})"
            for t in b["tail"]
        )
        lines.append(
            f"# f = P/<P>, contacts {b['contacts'][0]}..{b['contacts'][1]}: std {b['std_f']:.4g}; "
            f"{tail}"
        )
    corr = payload["neighbour_correlation"]
    if corr:
        lines.append("# corr(P_i, P_i+1): " + ", ".join(f"{c:.3f}" for c in corr))
    cap = payload.get("cap_doubled")
    if cap is not None:
        lines.append(
            f"# force cap doubled to {cap['force_cap']:g} g: means move by at most "
            f"{100 * cap['largest_relative_change']:.3g} % "
            f"({cap['largest_change_in_mcse']:.3g} MCSE)"
        )
    return "".join(line + "\n" for line in lines)


def save_samples(path: str, run: Run, payload: dict[str, Any], option: str = "path") -> None:
    """Every recorded draw, ``(chains, draws, coordinates)`` in g, with the coordinates' names
    and the parameters, in one ``.npz`` written atomically (an error names ``option``)."""
    meta = {k: payload[k] for k in ("parameters", "measure", "sampler", "convergence")}
    with atomic_path(path, suffix=".npz", option=option) as tmp, open(tmp, "wb") as fh:
        np.savez_compressed(
            fh,
            forces=run.draws,
            coordinates=np.array(run.polytope.names),
            metadata=np.array(json.dumps(meta, allow_nan=False)),
        )
