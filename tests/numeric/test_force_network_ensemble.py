"""The force network ensemble of the column: exact one-grain law, admissibility of every draw,
agreement across seeds, chains and workers, boundedness and caps."""

from __future__ import annotations

import importlib
import math
import re

import numpy as np
import pytest
import sympy as sp
from scipy import stats

from mumodel.numeric.envelope import StaticProblem, envelope, grain_rows
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.sampling.fne import RunSpec, force_polytope, sample
from mumodel.symbolic.model.fne import one_grain_density


def _problem(grains: int = 4, **kw: object) -> StaticProblem:
    base: dict[str, object] = {"mu_max": 0.65, "sigma_max": 0.25, "P0": 20.0}
    base.update(kw)
    return StaticProblem.build(grains=grains, **base)  # type: ignore[arg-type]


def test_one_grain_contact_force_follows_the_exact_polygon_law() -> None:
    # SymPy integrates the section length of the (P, F) polygon of the grain's own balances
    exact = one_grain_density(sp.Rational(13, 20), sp.Rational(1, 4), 45, 10)
    cdf = sp.lambdify(exact.P, exact.cdf, "numpy")
    run = sample(force_polytope(_problem(1, P0=0.0)), RunSpec(samples=3000, seed=7, thin=2))
    assert run.polytope.chart.dimension == 2
    P = run.P[0].ravel()
    lo, hi = (float(x) for x in exact.support)
    assert lo - 1e-9 <= P.min()
    assert P.max() <= hi + 1e-9
    sub = P[::6]  # 2000 nearly independent draws
    assert stats.kstest(sub, lambda x: np.asarray(cdf(x), dtype=float)).pvalue > 1e-3
    # and the law is not the uniform one on the same support (the test has power)
    assert stats.kstest(sub, stats.uniform(lo, hi - lo).cdf).pvalue < 1e-6
    mean = float(sp.integrate(exact.P * exact.density, (exact.P, *exact.support)))
    assert abs(float(run.summary.mean[0]) - mean) <= 4 * float(run.summary.mean_mcse[0])


def test_where_polyround_does_not_converge_the_chains_run_unrounded_and_say_so(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The fallback frame (the chart's axes at the Chebyshev centre) samples the same set:
    every draw admissible, means within 4 MCSE of the rounded run's."""
    import mumodel.numeric.sampling.polytope as polytope_module
    from mumodel.numeric.sampling.rounding import RoundingError

    prob = _problem(2, P0=0.0)
    rounded = sample(force_polytope(prob), RunSpec(samples=2000, seed=4))

    def refuse(g: np.ndarray, h: np.ndarray) -> None:
        raise RoundingError("internal error: rounding the polytope: did not converge")

    monkeypatch.setattr(polytope_module, "round_polytope", refuse)
    fp = force_polytope(prob)
    assert fp.chart.frame.rounded is False
    plain = sample(fp, RunSpec(samples=2000, seed=4))
    a, b = rounded.summary, plain.summary
    assert np.all(np.abs(a.mean - b.mean) <= 4 * np.hypot(a.mean_mcse, b.mean_mcse))
    env = envelope(prob)
    P = plain.P.reshape(prob.grains, -1)
    assert np.all(P.min(axis=1) >= env.lower - 1e-9 * env.lower)
    assert np.all(P.max(axis=1) <= env.upper + 1e-9 * env.upper)


def test_a_frictionless_column_is_sampled_with_no_contact_friction() -> None:
    """mu_max = 0 leaves rows that differ only by rounding noise, on which PolyRound failed;
    every draw has F = 0 and lies inside the envelope."""
    prob = _problem(2, mu_max=0.0, P0=0.0)
    run = sample(force_polytope(prob), RunSpec(samples=200, seed=5))
    n = prob.grains
    x = run.draws.reshape(-1, run.draws.shape[-1])
    assert float(np.abs(x[:, n : 2 * n]).max()) <= 1e-9 * float(x[:, :n].max())
    env = envelope(prob)
    P = x[:, :n]
    assert np.all(env.lower - 1e-9 * env.lower <= P)
    assert np.all(env.upper + 1e-9 * env.upper >= P)
    assert float(np.ptp(P[:, -1])) > 0  # the wall friction still lets the forces vary


@pytest.mark.parametrize(
    "options",
    [{}, {"torque": True}, {"cones": "coulomb", "torque": True, "rolling": 0.05}],
    ids=["paper", "paper-torque", "coulomb-torque-rolling"],
)
def test_every_draw_is_admissible_and_inside_the_envelope(options: dict[str, object]) -> None:
    prob = _problem(3, **options)
    run = sample(force_polytope(prob), RunSpec(samples=300, seed=3))
    n = prob.grains
    x = run.draws.reshape(-1, run.draws.shape[-1])
    P, F, N, W, F_top = (
        x[:, :n],
        x[:, n : 2 * n],
        x[:, 2 * n : 3 * n],
        x[:, 3 * n : 4 * n],
        x[:, 4 * n],
    )
    load = prob.P0 + float(prob.mass.sum())
    a = float(prob.alpha[0])
    for i in range(n):  # the balances of every grain, written from grain_rows directly
        rows = grain_rows(a, a)
        p_prev = np.full(len(x), prob.P0) if i == 0 else P[:, i - 1]
        f_prev = F_top if i == 0 else F[:, i - 1]
        val = {"P_prev": p_prev, "F_prev": f_prev, "P": P[:, i], "F": F[:, i], "N": N[:, i],
               "W": W[:, i]}  # fmt: skip
        hor = sum(c * val[k] for k, c in rows["horizontal"].items())
        ver = sum(c * val[k] for k, c in rows["vertical"].items()) - prob.mass[i]
        assert np.abs(hor).max() <= 1e-9 * load
        assert np.abs(ver).max() <= 1e-9 * load
    tol = 1e-9 * load
    mu, sg = 0.65, 0.25
    assert np.all(-tol <= P)
    assert np.all(-tol <= N)
    assert np.all(np.abs(F) <= mu * P + tol)
    assert np.all(np.abs(W) <= sg * N + tol)
    if options.get("cones", "paper") == "paper":
        assert np.all(-tol <= F)
        assert np.all(-tol <= W)
    env = envelope(prob)
    assert np.all(env.lower - tol <= P)
    assert np.all((env.upper + tol >= P) | np.isnan(env.upper))


def test_means_agree_across_seeds_chains_and_workers_within_four_mcse() -> None:
    fp = force_polytope(_problem(4))
    a = sample(fp, RunSpec(chains=4, samples=1500, seed=1, workers=1))
    b = sample(fp, RunSpec(chains=3, samples=2000, seed=2, workers=2))
    sa, sb = a.summary, b.summary
    bound = 4 * np.sqrt(sa.mean_mcse**2 + sb.mean_mcse**2)
    assert np.all(np.abs(sa.mean - sb.mean) <= bound)
    bound = 4 * np.sqrt(sa.quantiles_mcse**2 + sb.quantiles_mcse**2)
    assert np.all(np.abs(sa.quantiles - sb.quantiles) <= bound)


def test_draws_are_bit_identical_for_any_number_of_workers() -> None:
    fp = force_polytope(_problem(3, torque=True))
    runs = [sample(fp, RunSpec(chains=3, samples=200, seed=4, workers=w)) for w in (1, 2, 3)]
    assert np.array_equal(runs[0].draws, runs[1].draws)
    assert np.array_equal(runs[0].draws, runs[2].draws)


def test_a_short_run_is_not_converged_and_a_longer_one_is() -> None:
    fp = force_polytope(_problem(3))
    short = sample(fp, RunSpec(samples=20, seed=5))
    assert not short.converged
    assert short.summary.ess_bulk.min() < 400
    full = sample(fp, RunSpec(ess=400, seed=5))
    assert full.converged
    assert full.target_met


def test_unbounded_cones_need_a_cap_and_the_cap_holds() -> None:
    prob = _problem(3, cones="coulomb")  # walls may pull: wedged self-stress, no upper bound
    with pytest.raises(ParameterError, match="give force_cap X"):
        force_polytope(prob)
    fp = force_polytope(prob, force_cap=500.0)
    assert not fp.bounded
    assert fp.force_cap == 500.0
    run = sample(fp, RunSpec(samples=200, seed=6))
    assert np.abs(run.draws).max() <= 500.0 * (1 + 1e-9)
    assert math.isfinite(float(run.summary.mean.max()))


def test_dimension_is_unknowns_minus_the_rank_of_the_balances() -> None:
    # 4N + 1 unknowns, 2N balances (3N with the moment balance); F_top is fixed at 0 without
    # overweight, and the paper cones with mu_max = 0 fix every F (an implicit equality)
    assert force_polytope(_problem(5)).chart.dimension == 4 * 5 + 1 - 2 * 5
    assert force_polytope(_problem(5, torque=True)).chart.dimension == 4 * 5 + 1 - 3 * 5
    assert force_polytope(_problem(5, P0=0.0)).chart.dimension == 4 * 5 - 2 * 5
    fp = force_polytope(_problem(5, mu_max=0.0))
    assert fp.chart.dimension == 4 * 5 + 1 - 2 * 5 - 5 - 1


@pytest.mark.parametrize(
    ("field", "value", "needle"),
    [
        ("chains", 1, "chains must be an integer from 2 to 64 (got 1): R-hat compares chains"),
        ("max_steps", 0, "max_steps must be an integer from 1 to 1000000000"),
        ("workers", 9, "workers must be an integer from 1 to 8"),
        ("ess", 2.5, "ess must be an integer"),
    ],
)
def test_the_library_names_the_parameter_out_of_its_range(
    field: str, value: object, needle: str
) -> None:
    with pytest.raises(ParameterError, match=re.escape(needle)):
        RunSpec(**{field: value})  # type: ignore[arg-type]


def test_progress_counts_every_step_per_chain_within_the_budget() -> None:
    fp = force_polytope(_problem(2))
    spec = RunSpec(samples=50, seed=3)
    ticks: list[int] = []
    run = sample(fp, spec, progress=ticks.append)
    assert sum(ticks) == run.warm_up + run.steps == spec.budget(fp.chart.dimension)


def test_recorded_draws_are_capped_in_bytes(monkeypatch: pytest.MonkeyPatch) -> None:
    import mumodel.numeric.sampling.fne as fne
    import mumodel.numeric.sampling.run as run_module
    from mumodel.numeric.sampling.output import sample_payload

    fp = force_polytope(_problem(2))
    per_draw = 2 * fp.polytope.size * 8  # two chains of float64 coordinates
    monkeypatch.setattr(run_module, "SAMPLE_DRAWS_BYTES_MAX", 300 * per_draw)
    assert fne.most_draws(fp, 2) == 300
    with pytest.raises(ParameterError, match="at most 300 with 2 chains of this column"):
        sample(fp, RunSpec(chains=2, samples=301, seed=1))
    run = sample(fp, RunSpec(chains=2, ess=10**6, seed=1))  # an ESS no cap lets it reach
    assert run.draws.shape[1] == 300
    assert run.memory_capped
    assert not run.target_met
    message = sample_payload(run, None, False, 0)["convergence"]["message"]
    assert "memory cap" in message


def test_hopsy_and_our_chains_agree_in_law_within_four_mcse() -> None:
    pytest.importorskip("hopsy")  # the optional extra; CI installs it
    fp = force_polytope(_problem(4, torque=True))
    ours = sample(fp, RunSpec(chains=4, samples=1500, seed=1))
    theirs = sample(fp, RunSpec(chains=4, samples=1500, seed=1, sampler="hopsy"))
    assert not np.array_equal(ours.draws, theirs.draws)  # two engines, two streams
    assert theirs.converged
    a, b = ours.summary, theirs.summary
    assert np.all(np.abs(a.mean - b.mean) <= 4 * np.sqrt(a.mean_mcse**2 + b.mean_mcse**2))
    bound = 4 * np.sqrt(a.quantiles_mcse**2 + b.quantiles_mcse**2)
    assert np.all(np.abs(a.quantiles - b.quantiles) <= bound)
    excess = fp.polytope.violation(theirs.draws.reshape(-1, fp.polytope.size) / fp.load)[1]
    assert float(excess.max()) <= 1e-9  # hopsy's draws are admissible too


def test_without_the_extra_hopsy_is_one_line_naming_it(monkeypatch: pytest.MonkeyPatch) -> None:
    import mumodel.numeric.sampling.hopsy_chains as hc

    def missing(name: str) -> object:
        raise ImportError(name)

    monkeypatch.setattr(importlib, "import_module", missing)
    assert not hc.available()
    with pytest.raises(ParameterError, match=re.escape("pip install 'mumodel[hopsy]'")):
        sample(force_polytope(_problem(2)), RunSpec(samples=10, sampler="hopsy"))


def test_hopsy_runs_in_one_process_and_says_so() -> None:
    with pytest.raises(ParameterError, match="workers must be 1 with the hopsy sampler"):
        RunSpec(sampler="hopsy", workers=2)


@pytest.mark.parametrize(("field", "value"), [("thin", 2**70), ("warm_up", 10**12)])
def test_a_thin_or_warm_up_beyond_the_step_budget_is_refused(field: str, value: int) -> None:
    """A chain may take at most 10^9 steps (``--max-steps``'s bound): thin = 2**70 ran
    without end."""
    with pytest.raises(ParameterError, match=f"{field} must be an integer from "):
        RunSpec(samples=10, **{field: value})  # type: ignore[arg-type]


def test_a_thread_executor_leaves_this_processs_blas_threads_as_they_were() -> None:
    """Each thread limited BLAS to one thread and restored what it had found: overlapping,
    the last to leave restored another's limit, and BLAS stayed on one thread after the run."""
    from concurrent.futures import ThreadPoolExecutor

    from threadpoolctl import threadpool_info

    fp = force_polytope(StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25, P0=10.0))
    spec = RunSpec(chains=4, samples=50, seed=0, workers=2)
    alone = sample(fp, spec)  # BLAS is loaded by now

    def blas_threads() -> list[int]:
        return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]

    before = blas_threads()
    if not before or max(before) < 2:
        pytest.skip("BLAS runs on one thread here: nothing to restore")
    for _ in range(3):
        with ThreadPoolExecutor(2) as ex:
            threads = sample(fp, spec, executor=ex)
        assert blas_threads() == before
    np.testing.assert_array_equal(threads.draws, alone.draws)  # the same bits
