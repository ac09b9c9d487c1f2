"""The fit: Jacobian, closed-form homogeneous quantities, round trip, coverage, identifiability.

Independent paths: the Jacobian (sensitivity recursion of the generated derivative kernels)
is compared with central differences of the *linear* solver (the full 2N system) on packings
built here with ``Packing.from_arrays`` and interpolated with ``numpy.interp``; the
homogeneous fit is compared with the classical Janssen fit on the same data (a different
model function, fitted separately) and with hand-computed closed forms.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import binom

from mumodel.numeric.errors import DataError, ParameterError
from mumodel.numeric.fit import FitSetup, MeasuredCurve, fit_curve, make_model
from mumodel.numeric.fit.janssen import fit_janssen
from mumodel.numeric.fit.model import interpolation, off_grid
from mumodel.numeric.fit.statistics import CHI2_PROBABILITY_MIN, summarize
from mumodel.numeric.packing import Packing, mu_profile
from mumodel.numeric.solvers import solve

# ---------------------------------------------------------------- independent forward model


def _apparent_linear(kind: str, setup: FitSetup, theta: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Apparent mass at ``x`` from the linear solver, written without the fit module."""
    grains = max(1, math.ceil(float(np.max(x)) / setup.mass - 1e-9))
    if kind == "homogeneous":
        mu = np.full(grains, theta[0])
        bulk = theta[0]
    else:
        mu = mu_profile(theta[0], theta[1], theta[2], grains)
        bulk = theta[0]
    fitted = (kind == "homogeneous" and len(theta) == 2) or setup.fit_sigma
    assert fitted or setup.sigma is not None
    sigma = float(theta[-1]) if fitted else float(setup.sigma or 0.0)
    alpha = math.radians(setup.alpha_deg)
    top_alpha = alpha if setup.top_alpha_deg is None else math.radians(setup.top_alpha_deg)
    top_mu = bulk if setup.top_mu is None else setup.top_mu
    p = Packing.from_arrays(
        mu=mu,
        sigma=sigma,
        alpha=alpha,
        m=setup.mass,
        P0=setup.overweight,
        top_mu=top_mu,
        top_alpha=top_alpha,
        grains=grains,
    )
    res = solve(p, "linear")
    if setup.apparent == "normal":
        top, at = setup.overweight, res.P[0]
    else:
        top = (math.cos(top_alpha) + top_mu * math.sin(top_alpha)) * setup.overweight
        at = res.vertical[0]
    xs = setup.mass * np.arange(grains + 1)
    return np.asarray(np.interp(x, xs, np.concatenate([[top], at])), dtype=np.float64)


CASES = [
    ("homogeneous", FitSetup(overweight=50.0), [0.6, 0.3]),
    ("homogeneous", FitSetup(overweight=50.0, apparent="vertical"), [0.6, 0.3]),
    ("homogeneous", FitSetup(sigma=0.2, alpha_deg=50.0), [0.7]),
    ("profile", FitSetup(overweight=80.8, sigma=0.25), [0.65, -0.1, 0.5]),
    (
        "profile",
        FitSetup(overweight=80.8, fit_sigma=True, apparent="vertical"),
        [0.6, 0.1, 0.3, 0.27],
    ),
    (
        "profile",
        FitSetup(overweight=30.0, sigma=0.25, top_mu=0.4, top_alpha_deg=40.0),
        [0.65, 0.1, 0.5],
    ),
]


@pytest.mark.parametrize(("kind", "setup", "theta"), CASES)
def test_jacobian_matches_central_differences_of_the_linear_solver(
    kind: str, setup: FitSetup, theta: list[float]
) -> None:
    model = make_model(kind, setup)
    th = np.array(theta)
    x = np.array([0.0, 4.0, 10.0, 15.0, 20.0, 37.5, 100.0, 250.0, 333.3, 400.0])
    value, jac = model.evaluate(th, x)
    assert value == pytest.approx(_apparent_linear(kind, setup, th, x), rel=1e-10)
    for q in range(th.size):
        h = 1e-6 * max(1.0, abs(th[q]))
        up, down = th.copy(), th.copy()
        up[q] += h
        down[q] -= h
        fd = (_apparent_linear(kind, setup, up, x) - _apparent_linear(kind, setup, down, x)) / (
            2 * h
        )
        # central differences: error O(h^2 f''') plus rounding ~1e-16 f / h ~ 1e-8
        assert jac[:, q] == pytest.approx(fd, rel=1e-6, abs=1e-6), model.names[q]


# ------------------------------------------------ homogeneous fit against closed form / Janssen


def test_homogeneous_fit_equals_janssen_and_closed_form() -> None:
    """At the contacts, without overweight, the homogeneous normal force is exactly
    P_inf (1 - t^{i+1}) with P_inf = m/(2 sigma vartheta), t = (eta - sigma)/(eta + sigma);
    the Janssen fit of the same data must give the same curve, P_inf, lambda = m/(-ln t)
    and (delta method vs direct) the same standard errors."""
    setup = FitSetup()
    x = np.asarray(10.0 * np.arange(1, 61), dtype=np.float64)
    y, _ = make_model("homogeneous", setup).evaluate(np.array([0.6, 0.3]), x)
    rng = np.random.default_rng(11)
    y = np.asarray(y + rng.normal(0.0, 0.3, x.size), dtype=np.float64)
    res = fit_curve(MeasuredCurve(x, y, np.full(x.size, 0.3)), "homogeneous", setup)
    jan = fit_janssen(x, y, np.full(x.size, 0.3))
    mu, sigma = res.values
    a = math.pi / 4
    vt = math.sin(a) - mu * math.cos(a)
    eta = (1 + mu * math.tan(a)) / (math.tan(a) - mu)
    t = (eta - sigma) / (eta + sigma)
    p_inf = 10.0 / (2 * sigma * vt)
    assert res.derived["P_inf"]["value"] == pytest.approx(p_inf, rel=1e-12)
    assert res.derived["decay_factor"]["value"] == pytest.approx(t, rel=1e-12)
    assert res.derived["decay_length"]["value"] == pytest.approx(10.0 / -math.log(t), rel=1e-12)
    assert jan.p_inf == pytest.approx(p_inf, rel=1e-6)
    assert jan.decay_length == pytest.approx(10.0 / -math.log(t), rel=1e-6)
    assert res.stats.chi2 == pytest.approx(jan.stats.chi2, rel=1e-8)
    assert res.derived["P_inf"]["stderr"] == pytest.approx(jan.stats.stderr[0], rel=1e-4)
    assert res.derived["decay_length"]["stderr"] == pytest.approx(jan.stats.stderr[1], rel=1e-4)


def test_exact_data_recover_the_paper_saturation() -> None:
    """Noise-free Fig. 4 bottom-curve data (mu = 0.65, sigma = 0.25): the fit returns them and
    the saturation 80.812 g of the README / Sec. 2.2 (m/(2 sigma vartheta))."""
    setup = FitSetup()
    x = np.asarray(10.0 * np.arange(1, 51), dtype=np.float64)
    y, _ = make_model("homogeneous", setup).evaluate(np.array([0.65, 0.25]), x)
    res = fit_curve(MeasuredCurve(x, y, None), "homogeneous", setup)
    assert res.values == pytest.approx([0.65, 0.25], abs=1e-7)
    assert round(res.derived["P_inf"]["value"], 3) == 80.812
    assert res.derived["kJ_paper"]["value"] == pytest.approx(0.6298, abs=5e-5)  # README
    assert res.derived["kJ_depth"]["value"] == pytest.approx(0.5126, abs=5e-5)


def test_a_chi2_the_model_makes_improbable_is_a_warning_at_the_stated_probability() -> None:
    """For 2 degrees of freedom a chi-square above x has probability exp(-x/2) (closed form,
    not SciPy's function): the limit 1e-6 lies at x = 12 ln 10 = 27.63."""
    jac = np.array([[1.0], [1.0], [1.0]])  # 3 points, 1 parameter: 2 degrees of freedom
    for chi2 in (27.0, 28.5):
        res = np.array([math.sqrt(chi2), 0.0, 0.0])
        warned = [w for w in summarize(["a"], np.zeros(1), jac, res, given=True).warnings if
                  "does not describe these data" in w]  # fmt: skip
        assert bool(warned) == (math.exp(-chi2 / 2) < CHI2_PROBABILITY_MIN), chi2
        # without uncertainties chi2 is in g^2: no probability, no such warning
        assert not any("describe" in w for w in summarize(
            ["a"], np.zeros(1), jac, res, given=False).warnings)  # fmt: skip


def test_data_far_beyond_their_uncertainties_are_not_reported_as_a_good_fit() -> None:
    """Apparent masses of 1e30 g with uncertainties of 1e-30 g: the optimiser could not move
    from its start, whose standard errors (1e-31) were printed without a word."""
    x = np.array([10.0, 20.0, 30.0, 40.0])
    data = MeasuredCurve(x, np.array([1e30, 0.0, 1e30, 0.0]), np.array([1e-30] * 3 + [1e30]))
    res = fit_curve(data, "homogeneous", FitSetup())
    assert any(w.startswith("the model does not describe these data") for w in res.warnings)


# ---------------------------------------------------------------- round trip and coverage


@pytest.mark.parametrize(
    ("kind", "setup", "truth"),
    [
        ("homogeneous", FitSetup(overweight=40.0), [0.6, 0.3]),
        ("profile", FitSetup(overweight=80.8, sigma=0.25), [0.65, 0.1, 0.5]),
        ("profile", FitSetup(overweight=80.8, fit_sigma=True), [0.65, -0.1, 0.5, 0.25]),
    ],
)
def test_round_trip_within_standard_errors(kind: str, setup: FitSetup, truth: list[float]) -> None:
    """Solver data plus seeded noise come back within three standard errors (each parameter
    alone has a 0.27 % chance to miss for a correct covariance); the 1-sigma statistics are
    the coverage test's job."""
    x = np.asarray(10.0 * np.arange(1, 51), dtype=np.float64)
    y, _ = make_model(kind, setup).evaluate(np.array(truth), x)
    rng = np.random.default_rng(2026)
    u = np.full(x.size, 0.3)
    res = fit_curve(MeasuredCurve(x, y + rng.normal(0.0, 0.3, x.size), u), kind, setup)
    assert res.stats.kind == "given"
    assert not res.warnings
    for j, name in enumerate(res.model.names):
        err = res.stats.stderr[j]
        assert err is not None
        assert err > 0
        assert abs(res.values[j] - truth[j]) < 3 * err, name
    # chi2 of a correct model with correct errors: dof +/- 4 sqrt(2 dof)
    dof = res.stats.dof
    assert abs(res.stats.chi2 - dof) < 4 * math.sqrt(2 * dof)


@pytest.mark.slow
def test_coverage_of_one_sigma_intervals() -> None:
    """Over 250 seeded noise draws the 1-sigma intervals of mu and sigma cover the truth about
    68.27 % of the time.  Acceptance: the central 99.9 % of Binomial(250, 0.6827) for each
    parameter, i.e. a correct covariance fails with probability 0.1 %; a covariance whose
    standard errors are 1.5x too small (coverage 50 %) or too large (87 %) falls outside it
    with probability above 99 % (checked below from the same distribution)."""
    setup = FitSetup()
    truth = np.array([0.6, 0.3])
    x = np.asarray(10.0 * np.arange(1, 41), dtype=np.float64)
    y, _ = make_model("homogeneous", setup).evaluate(truth, x)
    u = np.full(x.size, 0.3)
    n = 250
    rng = np.random.default_rng(68)
    hits = np.zeros(2, dtype=int)
    for _ in range(n):
        res = fit_curve(
            MeasuredCurve(x, y + rng.normal(0.0, 0.3, x.size), u),
            "homogeneous",
            setup,
            starts=[np.array([0.65, 0.25])],
        )
        err = np.array(res.stats.stderr, dtype=float)
        hits += np.abs(res.values - truth) < err
    p = math.erf(1 / math.sqrt(2))
    lo, hi = binom.ppf(0.0005, n, p), binom.ppf(0.9995, n, p)
    for wrong in (math.erf(1 / 1.5 / math.sqrt(2)), math.erf(1.5 / math.sqrt(2))):
        miss = binom.cdf(lo - 1, n, wrong) + binom.sf(hi, n, wrong)
        assert miss > 0.99
    assert all(lo <= h <= hi for h in hits), (hits, lo, hi)


def test_estimated_covariance_is_the_given_one_scaled_by_reduced_chi2() -> None:
    setup = FitSetup()
    x = np.asarray(10.0 * np.arange(1, 31), dtype=np.float64)
    y, _ = make_model("homogeneous", setup).evaluate(np.array([0.6, 0.3]), x)
    y = y + np.random.default_rng(5).normal(0.0, 0.2, x.size)
    est = fit_curve(MeasuredCurve(x, y, None), "homogeneous", setup)
    unit = fit_curve(MeasuredCurve(x, y, np.ones(x.size)), "homogeneous", setup)
    assert est.stats.kind == "estimated from residuals"
    assert unit.stats.kind == "given"
    assert est.values == pytest.approx(unit.values, rel=1e-8)
    red = est.stats.chi2 / est.stats.dof
    assert est.stats.covariance == pytest.approx(unit.stats.covariance * red, rel=1e-6)


# ---------------------------------------------------------------- identifiability


def test_flat_profile_makes_c_unidentifiable() -> None:
    """With b = 0 in the data the fit finds b ~ 0, where c has almost no effect: its
    standard error exceeds its admissible range [0, 50] and the output says so."""
    setup = FitSetup(overweight=80.8, sigma=0.25)
    x = np.asarray(10.0 * np.arange(1, 51), dtype=np.float64)
    y, _ = make_model("homogeneous", setup).evaluate(np.array([0.65]), x)
    res = fit_curve(MeasuredCurve(x, y, np.full(x.size, 0.3)), "profile", setup)
    assert any(w.startswith("c is not identifiable") for w in res.warnings), res.warnings


def test_summarize_flags_nearly_collinear_columns() -> None:
    """Columns (1, 1, 1) and (1, 1 + e, 1 - e): scaled condition number ~ 2.4/e."""
    e = 1e-6
    jac = np.array([[1.0, 1.0], [1.0, 1.0 + e], [1.0, 1.0 - e]])
    st = summarize(("a", "b"), np.zeros(2), jac, np.zeros(3), given=True)
    assert st.condition > 1e6
    assert any("near-singular covariance" in w and "a, b" in w for w in st.warnings)
    ok = summarize(("a", "b"), np.zeros(2), np.eye(3)[:, :2], np.zeros(3), given=True)
    assert ok.condition == pytest.approx(1.0)
    assert ok.warnings == []


def test_pascal_data_put_sigma_at_its_bound() -> None:
    """Smooth walls (sigma = 0) give Pascal's law; fitted, sigma sits at its lower bound."""
    setup = FitSetup()
    x = np.asarray(10.0 * np.arange(1, 31), dtype=np.float64)
    a = math.pi / 4
    y = x / (math.cos(a) + 0.6 * math.sin(a))  # theta P = weight: P_i = (i+1) m / theta
    res = fit_curve(MeasuredCurve(x, y, np.full(x.size, 0.1)), "homogeneous", setup)
    assert any("sigma is at its lower bound" in w for w in res.warnings), res.warnings


def test_summarize_flags_a_zero_column() -> None:
    jac = np.array([[1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
    st = summarize(("a", "b"), np.zeros(2), jac, np.zeros(3), given=True)
    assert any("b is not identifiable" in w for w in st.warnings)
    assert st.stderr[1] is None


# ---------------------------------------------------------------- setup and interpolation


def test_interpolation_between_contacts() -> None:
    lo, w = interpolation(np.array([0.0, 5.0, 10.0, 25.0, 30.0]), 10.0, 3)
    assert lo.tolist() == [0, 0, 1, 2, 2]
    assert w.tolist() == [0.0, 0.5, 0.0, 0.5, 1.0]
    assert off_grid(np.array([0.0, 5.0, 10.0, 30.000000000001]), 10.0) == 1


def test_profile_needs_a_sigma_choice_named_as_the_library_spells_it() -> None:
    with pytest.raises(ParameterError, match=r"^model profile needs sigma \(fixed\) or fit_sigma$"):
        make_model("profile", FitSetup())
    with pytest.raises(ParameterError, match="exclude"):
        make_model("profile", FitSetup(sigma=0.2, fit_sigma=True))
    with pytest.raises(ParameterError, match="model must be one of"):
        make_model("quadratic", FitSetup())


def test_large_fixed_sigma_raises_the_lower_mu_bound() -> None:
    """eta(mu_lo) = sigma: mu_lo = (sigma tan a - 1)/(tan a + sigma), hand-solved."""
    setup = FitSetup(sigma=1.5)
    model = make_model("homogeneous", setup)
    mu_lo = model.lower[0]
    assert mu_lo == pytest.approx((1.5 - 1) / (1 + 1.5))
    assert (1 + mu_lo) / (1 - mu_lo) == pytest.approx(1.5)


def test_too_few_points() -> None:
    x = np.array([10.0, 20.0])
    with pytest.raises(DataError, match="at least 3 points"):
        fit_curve(MeasuredCurve(x, x, None, "d.csv"), "profile", FitSetup(sigma=0.25))
    with pytest.raises(DataError, match="at least 3 points are needed to estimate"):
        fit_curve(MeasuredCurve(x, x, None, "d.csv"), "homogeneous", FitSetup())


# ---------------------------------------------------------------- edges of the box and data


@pytest.mark.parametrize(
    ("kind", "setup", "x", "y"),
    [
        ("profile", FitSetup(sigma=0.25), [10.0, 20.0, 30.0, 40.0], [8.0, 15.0, 21.0, 25.0]),
        ("homogeneous", FitSetup(sigma=0.1), [10.0, 20.0, 30.0, 40.0, 50.0],
         [7.0, 14.0, 21.0, 28.0, 35.0]),
    ],
)  # fmt: skip
def test_a_fit_that_reaches_mu_equal_tan_alpha_ends_with_the_bound_warning(
    kind: str, setup: FitSetup, x: list[float], y: list[float]
) -> None:
    """Data that rise faster than any saturating column drive mu to tan(alpha), where
    vartheta = sin(alpha) - mu cos(alpha) = 0: no saturation, so P_inf and the decay length do
    not exist; the fit says so instead of dividing by zero."""
    res = fit_curve(MeasuredCurve(np.array(x), np.array(y), None), kind, setup)
    assert any("upper bound" in w for w in res.warnings), res.warnings
    for key in ("P_inf", "decay_length", "kJ_paper", "kJ_depth"):
        entry = res.derived.get(key)
        assert entry is None or entry["value"] is None or math.isfinite(entry["value"])


def _exact(kind: str, setup: FitSetup, theta: list[float], x: np.ndarray) -> np.ndarray:
    return make_model(kind, setup).evaluate(np.array(theta), x)[0]


def test_exact_data_give_zero_errors_everywhere() -> None:
    """Data exactly on the model without an uncertainty column: the residual variance is 0,
    so every residual-scaled error is 0 -- the parameters' and the derived quantities' alike
    -- the correlations stay those of the Jacobian, and a note says why."""
    setup = FitSetup()
    x = np.asarray(10.0 * np.arange(1, 51), dtype=np.float64)
    y = _exact("homogeneous", setup, [0.6, 0.3], x)
    res = fit_curve(MeasuredCurve(x, y, None), "homogeneous", setup)
    assert res.stats.chi2 == 0.0  # the same kernels: the fit lands on the data exactly
    assert res.stats.stderr == [0.0, 0.0]
    assert np.all(np.isfinite(res.stats.correlation))
    assert abs(res.stats.correlation[0, 1]) < 1
    for key in ("P_inf", "decay_length", "kJ_paper", "kJ_depth"):
        assert res.derived[key]["stderr"] == 0.0, key
    assert any("chi2 = 0" in n for n in res.notes), res.notes


def test_errors_of_derived_quantities_are_undefined_with_the_parameters() -> None:
    """One informative point (contact 0) for two parameters: the covariance is singular, the
    parameters' errors are undefined, and so are those of P_inf, the decay length and k_J."""
    setup = FitSetup()
    x, y, u = np.array([0.0, 0.0, 10.0]), np.array([0.0, 0.0, 8.0]), np.ones(3)
    res = fit_curve(MeasuredCurve(x, y, u), "homogeneous", setup)
    assert res.stats.stderr == [None, None]
    for key in ("P_inf", "decay_length", "kJ_paper", "kJ_depth"):
        entry = res.derived.get(key)
        assert entry is None or entry["stderr"] is None, key
    assert any("not identifiable" in w for w in res.warnings), res.warnings


def test_data_only_at_filled_mass_zero_are_refused() -> None:
    """At filled mass 0 the apparent mass is the overweight whatever the friction."""
    x = np.zeros(3)
    with pytest.raises(DataError, match="filled mass 0"):
        fit_curve(MeasuredCurve(x, x, None, "d.csv"), "homogeneous", FitSetup())


def test_the_residuals_are_computed_once() -> None:
    """The report reads them per row: recomputing them there would make it quadratic."""
    x = np.asarray(10.0 * np.arange(1, 21), dtype=np.float64)
    y = _exact("homogeneous", FitSetup(), [0.6, 0.3], x) + 0.1 * np.cos(x)
    res = fit_curve(MeasuredCurve(x, y, None), "homogeneous", FitSetup())
    assert res.residuals is res.residuals
    assert res.residuals == pytest.approx(y - res.fitted, abs=0)


@pytest.mark.parametrize(
    ("starts", "message"),
    [
        ([], "starts must hold at least one start point"),
        ([np.array([0.5])], "starts: each start point must have 2 values (mu, sigma)"),
        ([np.array([0.5, 5.0])], "starts: the start point [0.5, 5] lies outside the admissible"),
        ([np.array([0.5, np.nan])], "starts: the start point [0.5, nan] lies outside"),
    ],
)
def test_fit_curve_validates_its_start_points(starts: list[np.ndarray], message: str) -> None:
    x = np.asarray(10.0 * np.arange(1, 11), dtype=np.float64)
    data = MeasuredCurve(x, _exact("homogeneous", FitSetup(), [0.6, 0.3], x), None)
    with pytest.raises(ParameterError) as exc:
        fit_curve(data, "homogeneous", FitSetup(), starts=starts)
    assert message in str(exc.value)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mass": 1e31}, "mass must lie in [1e-30, 1e+30] g"),
        ({"mass": -1.0}, "mass must lie in [1e-30, 1e+30] g"),
        ({"overweight": 1e160}, "overweight must lie in [0, 1e+30] g"),
        ({"alpha_deg": 90.0}, "alpha_deg must lie in [1e-06, 90) degrees"),
        ({"top_alpha_deg": 0.0}, "top_alpha_deg must lie in [1e-06, 90) degrees"),
        ({"sigma": 1e15}, "sigma must lie in [0, 1e+06]"),
        ({"top_mu": float("inf")}, "top_mu must lie in [0, 1e+06]"),
        ({"apparent": "sideways"}, "apparent must be one of normal, vertical"),
    ],
)
def test_fit_setup_checks_the_range_table(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ParameterError) as exc:
        FitSetup(**kwargs)  # type: ignore[arg-type]
    assert message in str(exc.value)


@pytest.mark.parametrize(
    ("setup", "x", "y", "u"),
    [
        (FitSetup(alpha_deg=1e-6), [10.0, 20.0, 30.0], [8.0, 15.0, 21.0], None),
        (FitSetup(alpha_deg=89.9999999), [10.0, 20.0, 30.0], [8.0, 15.0, 21.0], None),
        (FitSetup(sigma=1e6), [10.0, 20.0, 30.0], [8.0, 15.0, 21.0], None),
        (FitSetup(overweight=1e30), [10.0, 20.0, 30.0], [1e30, 1e30, 1e30], None),
        (FitSetup(), [10.0, 20.0, 30.0], [1e30, 15.0, 21.0], [1e-30, 1e-30, 1e-30]),
    ],
)
def test_fits_at_the_edges_of_the_ranges_are_finite(
    setup: FitSetup, x: list[float], y: list[float], u: list[float] | None
) -> None:
    """Inside the table's ranges every reported number is finite or says it is undefined."""
    from mumodel.numeric.fit.report import payload

    data = MeasuredCurve(np.array(x), np.array(y), None if u is None else np.array(u), "e.csv")
    doc = payload(fit_curve(data, "homogeneous", setup))

    def floats(obj: object) -> list[float]:
        if isinstance(obj, dict):
            return [v for item in obj.values() for v in floats(item)]
        if isinstance(obj, (list, tuple, np.ndarray)):
            return [v for item in obj for v in floats(item)]
        return [float(obj)] if isinstance(obj, (float, np.floating)) else []

    values = floats(doc)
    assert values
    assert all(math.isfinite(v) for v in values)


# ---------------------------------------------------------------- many points, few contacts


def test_the_reduced_problem_has_the_chi2_of_the_full_one() -> None:
    """chi2 = |U y - z|^2 + const against the direct sum over the points, at random contact
    values, with points on contacts (w = 0), between them and contacts no point touches."""
    from mumodel.numeric.fit.compress import reduce_points

    rng = np.random.default_rng(4)
    lo = rng.choice(np.array([0, 1, 2, 5, 6]), size=200)
    w = np.where(rng.random(200) < 0.3, 0.0, rng.random(200))
    inv_u, d = 1.0 / rng.uniform(0.1, 2.0, 200), rng.normal(10.0, 3.0, 200)
    red = reduce_points(lo, w, inv_u, d, 8)
    assert red is not None
    assert red.index.tolist() == [0, 1, 2, 3, 5, 6, 7]  # contact 4: no point touches it
    for _ in range(5):
        y = rng.normal(10.0, 3.0, 8)
        r = ((1 - w) * y[lo] + w * y[lo + 1] - d) * inv_u
        assert red.chi2(y) == pytest.approx(float(r @ r), rel=1e-10)
    # one point between two contacts: a difference of the two is invisible -> no reduction
    assert reduce_points(np.array([0]), np.array([0.5]), np.ones(1), np.ones(1), 2) is None


def test_many_points_on_few_contacts_fit_like_the_full_problem(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """600 noisy points on 30 grains: the starts run on the reduced problem; the result equals
    the fit on the full residuals (the reduction switched off), a different path."""
    import mumodel.numeric.fit.estimate as est

    setup = FitSetup(overweight=30.0)
    rng = np.random.default_rng(7)
    x = rng.uniform(0.0, 300.0, 600)
    y = _exact("homogeneous", setup, [0.6, 0.3], x) + rng.normal(0.0, 0.3, x.size)
    data = MeasuredCurve(x, y, np.full(x.size, 0.3))
    seen: list[object] = []
    real = est.reduce_points  # type: ignore[attr-defined]

    def spy(*args: object) -> object:
        seen.append(real(*args))  # type: ignore[arg-type]
        return seen[-1]

    monkeypatch.setattr(est, "reduce_points", spy)
    reduced = fit_curve(data, "homogeneous", setup)
    assert seen
    assert seen[0] is not None
    monkeypatch.setattr(est, "reduce_points", lambda *args: None)
    full = fit_curve(data, "homogeneous", setup)
    assert reduced.values == pytest.approx(full.values, rel=1e-7)
    assert reduced.stats.chi2 == pytest.approx(full.stats.chi2, rel=1e-10)
    assert reduced.stats.stderr == pytest.approx(full.stats.stderr, rel=1e-5)


def test_a_filled_mass_near_zero_is_interpolated_not_rounded_onto_the_top() -> None:
    """The whole-multiple tolerance is relative to the multiple: near 0 it would be absolute,
    and 1e-10 g of a 10 g grain counted as 0 (the model value there came out 0)."""
    lo, w = interpolation(np.array([1e-10, 10.0 * (1 + 1e-12), 0.0]), 10.0, 3)
    assert lo.tolist() == [0, 1, 0]
    # between the top (0) and contact 0 (1 grain), not snapped
    assert w[0] == pytest.approx(1e-11, rel=1e-12)
    assert w[1] == 0.0  # a whole multiple up to rounding
    assert w[2] == 0.0  # and 0 itself
    assert off_grid(np.array([1e-10, 10.0, 0.0]), 10.0) == 1


def test_the_janssen_fit_of_data_near_1e_minus_30_g_reproduces_them() -> None:
    """Bounds and starts relative to the data, and 1 - exp(-z/lambda) as -expm1: at z/lambda
    ~ 1e-30 the law lost every digit and the fit stayed at its start."""
    z = np.array([1e-30, 2e-30, 3e-30, 4e-30])
    y = 5e-30 * -np.expm1(-z / 2e-30)
    fit = fit_janssen(z, y, None)
    assert fit.p_inf == pytest.approx(5e-30, rel=1e-6)
    assert fit.decay_length == pytest.approx(2e-30, rel=1e-6)
    assert fit.at(z) == pytest.approx(y, rel=1e-9)


@pytest.mark.parametrize("kind", ["homogeneous", "profile"])
def test_a_fit_without_uncertainties_does_not_depend_on_the_unit_of_mass(kind: str) -> None:
    """The optimiser's tolerances are absolute: data in ng (here 2^-30 g, an exact scaling)
    stopped it at its start, reported as the answer without a warning."""
    setup = FitSetup(mass=10.0, sigma=None if kind == "homogeneous" else 0.25)
    x = 10.0 * np.arange(1, 11, dtype=np.float64)
    y = np.array([8.6, 15.1, 22.5, 27.4, 33.9, 37.6, 42.9, 45.8, 50.3, 52.4])
    grams = fit_curve(MeasuredCurve(x, y, None), kind, setup)
    small = FitSetup(mass=math.ldexp(10.0, -30), sigma=setup.sigma)
    tiny = fit_curve(MeasuredCurve(np.ldexp(x, -30), np.ldexp(y, -30), None), kind, small)
    assert tiny.stats.chi2 == pytest.approx(math.ldexp(grams.stats.chi2, -60), rel=1e-9)
    assert tiny.values == pytest.approx(grams.values, rel=1e-7)


@pytest.mark.parametrize("kind", ["homogeneous", "profile"])
def test_a_common_uncertainty_does_not_move_the_best_fit(kind: str) -> None:
    """Scaling every uncertainty by one factor scales chi2 and the errors, not the estimates
    (weighted least squares); at 1e8 g the weighted residuals fell below the optimiser's
    absolute tolerances and it stopped at its start values, for the Janssen fit too."""
    setup = FitSetup(mass=10.0, sigma=None if kind == "homogeneous" else 0.25)
    x = 10.0 * np.arange(1, 11, dtype=np.float64)
    y = np.array([8.6, 15.1, 22.5, 27.4, 33.9, 37.6, 42.9, 45.8, 50.3, 52.4])
    fits = [fit_curve(MeasuredCurve(x, y, np.full(x.size, u)), kind, setup) for u in (0.5, 5e7)]
    assert fits[1].values == pytest.approx(fits[0].values, rel=1e-7)
    assert fits[1].stats.chi2 == pytest.approx(fits[0].stats.chi2 * 1e-16, rel=1e-7)
    one, big = (f.janssen for f in fits)
    assert one is not None
    assert big is not None
    assert [big.p_inf, big.decay_length] == pytest.approx([one.p_inf, one.decay_length], rel=1e-7)


def test_a_janssen_fit_without_uncertainties_says_why() -> None:
    """Under an overweight the curve starts above 0, which the Janssen form cannot follow:
    its decay length collapsed to 0.004 g and its errors printed as "(undefined)" unexplained."""
    from mumodel.numeric.experiments import profile_curve

    curve = profile_curve(b=-0.1, c=0.5, overweight=80.8)
    rng = np.random.default_rng(3)
    noisy = curve.apparent + rng.normal(0.0, 0.3, curve.apparent.size)
    data = MeasuredCurve(curve.filled_mass, noisy, np.full(noisy.size, 0.3))
    res = fit_curve(data, "profile", FitSetup(overweight=80.8, sigma=0.25))
    assert res.janssen is not None
    assert None in res.janssen.stats.stderr  # (seeded: the collapse this note explains)
    assert any(n.startswith("the Janssen fit's uncertainties are undefined") for n in res.notes)
    assert any("cannot follow a curve that starts above it" for n in res.notes)
