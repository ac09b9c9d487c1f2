"""The four solvers agree; limits; values the paper states.

Independent paths: ``iterative`` runs the recursion (N_i eliminated), ``closed`` evaluates
eq. 3 (products and sums), ``linear`` solves the raw 2N balances of eq. 2 and ``mpmath``
evaluates eq. 3 at 50 digits without NumPy.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.packing import Packing
from mumodel.numeric.solvers import METHODS, solve, solve_P

GRID = list(
    itertools.product(
        [0.0, 0.3, 0.65],  # mu0
        [0.0, 0.1, 0.27],  # sigma
        [30.0, 45.0, 70.0],  # alpha (deg)
        [0.0, 80.8],  # overweight
        [(0.0, 0.0), (-0.1, 0.5), (0.15, 0.2)],  # profile (b, c)
    )
)


def _admissible_grid() -> list[tuple[float, float, float, float, tuple[float, float]]]:
    out = []
    for mu0, sigma, alpha, p0, (b, c) in GRID:
        mus = mu0 + b * np.exp(-c * np.arange(50))
        if mus.min() < 0 or mus.max() >= math.tan(math.radians(alpha)):
            continue
        out.append((mu0, sigma, alpha, p0, (b, c)))
    return out


CASES = _admissible_grid()


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


@pytest.mark.parametrize(("mu0", "sigma", "alpha", "p0", "bc"), CASES)
def test_four_solvers_agree_on_a_grid(
    mu0: float, sigma: float, alpha: float, p0: float, bc: tuple[float, float]
) -> None:
    p = Packing.profile(grains=50, mu0=mu0, b=bc[0], c=bc[1], sigma=sigma, alpha_deg=alpha, P0=p0)
    ref = solve_P(p, "mpmath")
    for method in ("iterative", "closed", "linear"):
        assert _rel(solve_P(p, method), ref) < 1e-10, method


def test_grid_is_not_trivial() -> None:
    assert len(CASES) >= 100


def test_long_chain_against_mpmath() -> None:
    """10^4 grains, paper parameters: double precision to 1e-12 relative (well-conditioned:
    the recursion contracts, |gain| < 1)."""
    p = Packing.profile(grains=10_000, b=-0.1, c=0.5, P0=80.8)
    ref = solve_P(p, "mpmath")
    assert _rel(solve_P(p, "iterative"), ref) < 1e-12
    assert _rel(solve_P(p, "linear"), ref) < 1e-12
    assert _rel(solve_P(p, "closed"), ref) < 1e-11  # log-domain products: error ~ N eps


def test_vectorised_equals_one_by_one() -> None:
    rng = np.random.default_rng(7)
    mu = rng.uniform(0.63, 0.73, (5, 40))
    sigma = rng.uniform(0.25, 0.27, (5, 40))
    batch = Packing.from_arrays(mu=mu, sigma=sigma, P0=[0, 10, 20, 30, 80.8])
    for method in METHODS:
        together = solve_P(batch, method)
        for k in range(5):
            single = Packing.from_arrays(mu=mu[k], sigma=sigma[k], P0=float(batch.P0[k]))
            assert _rel(solve_P(single, method)[0], together[k]) < 1e-13, method


def test_global_vertical_balance() -> None:
    """Whole column 0..i: weight + vertical push of the overweight = theta P_i + sum sigma N.
    Independent of the elimination: uses only the solved P and N of eq. 2."""
    p = Packing.profile(grains=60, b=-0.1, c=0.5, P0=80.8)
    r = solve(p, "closed")
    top = kern.theta(p.top_mu, p.top_alpha) * p.P0
    lhs = np.cumsum(p.m, axis=1) + top[:, None]
    rhs = r.vertical + np.cumsum(p.sigma * r.N, axis=1)
    np.testing.assert_allclose(lhs, rhs, rtol=1e-12)


def test_per_grain_balances_hold_for_the_iterative_solution() -> None:
    p = Packing.profile(grains=30, b=0.1, c=0.3, sigma=0.2, P0=40)
    r = solve(p, "iterative")
    vt, th = kern.vartheta(p.mu, p.alpha), kern.theta(p.mu, p.alpha)
    vt_prev = np.concatenate([kern.vartheta(p.top_mu, p.top_alpha)[:, None], vt[:, :-1]], 1)
    th_prev = np.concatenate([kern.theta(p.top_mu, p.top_alpha)[:, None], th[:, :-1]], 1)
    horizontal = r.N - r.P_prev * vt_prev - r.P * vt  # eq. (2), first line
    vertical = -p.m + p.sigma * r.N - r.P_prev * th_prev + r.P * th  # second line
    assert np.abs(horizontal).max() < 1e-12
    assert np.abs(vertical).max() < 1e-12


def test_homogeneous_exact_discrete_solution() -> None:
    """P_i = P_sat + (P0 - P_sat) t^(i+1) from the symbolic homogeneous step."""
    p = Packing.homogeneous(grains=200, mu=0.5, sigma=0.2, alpha_deg=50, P0=30)
    a = math.radians(50)
    ps = kern.saturation(10.0, 1.0, 0.5, 0.2, a)
    t = kern.decay(0.5, 0.2, a)
    i = np.arange(200)
    np.testing.assert_allclose(
        solve_P(p, "iterative")[0], ps + (30 - ps) * t ** (i + 1), rtol=1e-12
    )


def test_smooth_walls_give_pascal_law() -> None:
    """sigma = 0 (Sec. 2): vertical load = weight above + vertical push of the overweight."""
    p = Packing.profile(grains=40, mu0=0.4, b=0.1, c=0.2, sigma=0.0, P0=12.0)
    r = solve(p, "linear")
    expected = np.cumsum(p.m[0]) + float(kern.theta(p.top_mu, p.top_alpha)[0]) * 12.0
    np.testing.assert_allclose(r.vertical[0], expected, rtol=1e-12)


def test_tan_alpha_equals_mu_iterative_gives_ph1() -> None:
    """mu = tan alpha (eq. ph1): P = rho g h cos alpha, i.e. (i+1) m cos alpha; no wall force."""
    alpha = 50.0
    mu = math.tan(math.radians(alpha))
    p = Packing.homogeneous(grains=25, mu=mu, sigma=0.25, alpha_deg=alpha)
    r = solve(p, "iterative")
    i = np.arange(25)
    np.testing.assert_allclose(r.P[0], (i + 1) * 10 * math.cos(math.radians(alpha)), rtol=1e-12)
    assert np.abs(r.N).max() < 1e-10


def test_tan_alpha_equals_mu_closed_form_refuses() -> None:
    p = Packing.homogeneous(grains=3, mu=1.0, sigma=0.25, alpha_deg=45.0)
    with pytest.raises(ParameterError, match="singular at mu = tan"):
        solve_P(p, "closed")


def test_single_grain_by_hand() -> None:
    """One grain: P_{0,1} = (m + P0 (theta - sigma vartheta)) / (theta + sigma vartheta)."""
    a, mu, s, p0 = math.radians(40), 0.3, 0.2, 7.0
    th, vt = math.cos(a) + mu * math.sin(a), math.sin(a) - mu * math.cos(a)
    hand = (10 + p0 * (th - s * vt)) / (th + s * vt)
    p = Packing.homogeneous(grains=1, mu=mu, sigma=s, alpha_deg=40, P0=p0)
    for method in METHODS:
        assert solve_P(p, method)[0, 0] == pytest.approx(hand, rel=1e-14), method


def test_paper_overweight_keeps_constant_mu_flat() -> None:
    """Sec. 2.2 / Fig. 4 middle curve: P0 = P_sat keeps the apparent mass flat."""
    ps = kern.saturation(10.0, 1.0, 0.65, 0.25, math.pi / 4)
    p = Packing.homogeneous(grains=50, mu=0.65, sigma=0.25, P0=float(ps))
    np.testing.assert_allclose(solve_P(p, "closed")[0], ps, rtol=1e-13)


def test_fig4_profile_values_are_independent_of_solver() -> None:
    """Fig. 4 top curve parameters; first contact by hand from the recursion."""
    p = Packing.profile(grains=50, b=-0.1, c=0.5, P0=80.8)
    s = math.sqrt(0.5)
    th_top, vt_top = s * 1.65, s * 0.35
    th0, vt0 = s * 1.55, s * 0.45
    hand = (10 + 80.8 * (th_top - 0.25 * vt_top)) / (th0 + 0.25 * vt0)
    assert solve_P(p, "mpmath")[0, 0] == pytest.approx(hand, rel=1e-14)


def test_unknown_method() -> None:
    p = Packing.homogeneous(grains=2, mu=0.5, sigma=0.2)
    with pytest.raises(ParameterError, match="method must be one of"):
        solve_P(p, "magic")


def test_tiles_and_blocks_do_not_change_results() -> None:
    """More configurations than one tile and more contacts than one block (both solvers
    work in tiles): iterative against closed over the whole array, and a few rows against
    the 50-digit reference."""
    rng = np.random.default_rng(11)
    k, n = 1100, 300
    p = Packing.from_arrays(
        # eta = cot(alpha - atan mu) >= cot(0.9) = 0.79 > sigma: the closed form applies
        mu=rng.uniform(0.0, 0.5, (k, n)),
        sigma=rng.uniform(0.0, 0.4, (k, n)),
        alpha=rng.uniform(0.6, 0.9, (k, n)),
        m=rng.uniform(1.0, 20.0, (k, n)),
        P0=rng.uniform(0.0, 100.0, k),
    )
    it = solve_P(p, "iterative")
    assert _rel(it, solve_P(p, "closed")) < 1e-10
    for row in (0, 1023, 1024, 1099):
        single = Packing.from_arrays(
            mu=p.mu[row],
            sigma=p.sigma[row],
            alpha=p.alpha[row],
            m=p.m[row],
            P0=float(p.P0[row]),
            top_mu=float(p.top_mu[row]),
            top_alpha=float(p.top_alpha[row]),
        )
        assert _rel(it[row], solve_P(single, "mpmath")[0]) < 1e-11


def test_kj_curve_lengths_are_janssen_lengths() -> None:
    """lambda = d/(2 mu_w k_J) (eq. myjanss) for both variants, vectorised over mu x mu_w."""
    from mumodel.numeric.janssen import kj_curve

    c = kj_curve([0.3, 0.65], np.linspace(0.05, 0.5, 7))
    w = c.mu_w[None, :]
    np.testing.assert_allclose(c.lambda_paper, 1 / (2 * w * c.kJ_paper), rtol=1e-13)
    np.testing.assert_allclose(c.lambda_depth, 1 / (2 * w * c.kJ_depth), rtol=1e-13)
    assert c.kJ_paper.shape == (2, 7)


def test_depth_decay_length_matches_the_discrete_solution() -> None:
    """t^(h zeta/d) = exp(-h/lambda_h): the homogeneous solution decays by 1/e over lambda_h."""
    from mumodel.numeric.janssen import kj_curve

    c = kj_curve([0.65], [0.25])
    a = math.pi / 4
    t = kern.decay(0.65, 0.25, a)
    grains_per_d = float(kern.zeta(a))  # i = h zeta / d
    assert t ** (grains_per_d * c.lambda_depth[0, 0]) == pytest.approx(math.exp(-1), rel=1e-13)


def test_wall_forces_near_the_largest_double_are_not_zeroed() -> None:
    # the forces are linear in the loads: the column with 1e300 g on top of grains of
    # 1e300 g is 1e300 times the same column with 1 g on grains of 1 g, wall forces included
    # (a tolerance that overflowed zeroed them); near 90 degrees P = weight / cos(alpha)
    # comes within a factor 20 of the largest double
    kw = {"grains": 3, "mu0": 0.0, "sigma": 0.0, "alpha_deg": 89.99998}
    big = solve(Packing.profile(mass=1e300, P0=1e300, **kw))  # type: ignore[arg-type]
    small = solve(Packing.profile(mass=1.0, P0=1.0, **kw))  # type: ignore[arg-type]
    assert big.P.max() > 8e306
    assert np.all(big.N > 0)
    np.testing.assert_allclose(big.N, small.N * 1e300, rtol=1e-12)


def test_walls_that_pull_near_the_largest_double_are_inadmissible() -> None:
    # mu = 2 > tan(45 degrees): every wall would pull, at any load
    res = solve(Packing.homogeneous(grains=3, mu=2.0, sigma=0.25, P0=1e300, mass=1e300))
    assert not bool(np.any(res.admissible))
    # near 90 degrees P = weight / cos(alpha) is beyond the floats: no result, an error
    # naming the cause
    with pytest.raises(ParameterError, match="the forces exceed the largest float"):
        solve(Packing.homogeneous(grains=3, mu=0.0, sigma=0.0, mass=1e300, alpha_deg=89.9999999999))


@pytest.mark.parametrize("mass", [1e-13, 1e-6, 10.0, 1e13])
def test_admissibility_does_not_depend_on_the_unit_of_mass(mass: float) -> None:
    """mu = 2 > tan(45 degrees): the walls pull at any mass (with an absolute floor of 1 g
    in the tolerance, grains of 1e-13 g were called admissible)."""
    r = solve(Packing.homogeneous(grains=5, mu=2.0, sigma=0.25, mass=mass))
    assert not r.admissible
    assert "the wall at grain 0 would pull" in r.violations()[0]
    assert solve(Packing.homogeneous(grains=5, mu=0.5, sigma=0.25, mass=mass)).admissible


@pytest.mark.parametrize("method", ["iterative", "closed", "linear", "torque"])
def test_forces_beyond_the_floats_are_an_error_not_a_result(method: str) -> None:
    from mumodel.numeric.torque import solve_torque

    # P = weight / cos(alpha) without friction: 1e300 g over cos(89.9999999999 deg) = 1.7e-12
    p = Packing.homogeneous(grains=5, mu=0.0, sigma=0.0, mass=1e300, alpha_deg=89.9999999999)
    with pytest.raises(ParameterError, match=r"^the forces exceed the largest float"):
        solve_torque(p) if method == "torque" else solve(p, method)


def test_the_torque_solver_refuses_what_is_not_a_packing() -> None:
    from mumodel.numeric.torque import solve_torque

    with pytest.raises(ParameterError, match="packing must be a Packing"):
        solve_torque("x")  # type: ignore[arg-type]


def test_a_wall_pulling_at_the_top_of_a_growing_column_is_named_first() -> None:
    """mu0 = 1.2 > tan(45 degrees): every wall pulls and the forces grow with depth; judged
    against the column's largest force (1e89 g at 5000 grains) the top wall's -0.93 g was
    rounding, and grain 4424 was named first."""
    r = solve(Packing.profile(grains=5000, mu0=1.2))
    assert r.violations()[0].startswith("configuration 0: the wall at grain 0 would pull")


def test_the_linear_solve_is_accurate_at_each_grains_own_scale() -> None:
    """Columns whose masses span 35 decades, against 50-digit mpmath contact by contact:
    the banded solve alone was accurate only to the column's largest force (relative
    errors up to 11 at a light grain under a heavy one); refined, to 1e-12 everywhere."""
    rng = np.random.default_rng(1)
    checked = 0
    while checked < 100:
        n = int(rng.integers(2, 8))
        p = Packing.from_arrays(
            mu=rng.uniform(0, 0.9, n),
            sigma=rng.uniform(0, 0.5, n),
            alpha=float(rng.uniform(0.95, 1.3)),  # above 43.5 degrees: tan(alpha) > 0.95 > mu
            m=10.0 ** rng.uniform(-25, 10, n),
            P0=float(10.0 ** rng.uniform(-25, 5)),
        )
        assert _rel(solve_P(p, "linear"), solve_P(p, "mpmath")) < 1e-12
        checked += 1


def test_the_closed_form_solves_heavy_grains_whose_prefix_product_is_small() -> None:
    """Grains of 1e30 g at sigma = 4.01 (t = 0.08): the product of 256 contacts is 1.6e-280,
    in range, but a / c overflowed and the method said the forces exceed the floats (they
    are 5e29 g)."""
    p = Packing.homogeneous(grains=300, mu=0.65, sigma=4.01, mass=1e30)
    assert _rel(solve_P(p, "closed"), solve_P(p, "mpmath")) < 1e-11


def test_the_closed_form_takes_small_angles_and_refuses_only_near_tan_alpha() -> None:
    """At 1e-5 degrees vartheta is 1.7e-7 and exact: an absolute band |vartheta| < 1e-6
    refused every mu there; relative to sin(alpha) and mu cos(alpha), only mu near
    tan(alpha) is refused."""
    p = Packing.homogeneous(grains=3, mu=0.0, sigma=0.25, alpha_deg=1e-5)
    assert _rel(solve_P(p, "closed"), solve_P(p, "mpmath")) < 1e-13
    near = Packing.homogeneous(grains=3, mu=math.tan(math.radians(1e-5)) * (1 - 1e-7),
                               sigma=0.25, alpha_deg=1e-5)  # fmt: skip
    with pytest.raises(ParameterError, match="singular at mu = tan"):
        solve_P(near, "closed")


def test_a_singular_linear_system_names_the_grain() -> None:
    """mu = 1.5 > tan(45 degrees) with sigma = -eta: grain 0's balances are singular; the
    banded factorisation raised a bare LinAlgError with LAPACK's pivot index."""
    p = Packing.from_arrays(mu=1.5, sigma=4.999999999999997, alpha=math.pi / 4, m=[1.0, 1.0])
    with pytest.raises(ParameterError, match=r"balances of grain 0 \(configuration 0\) are "):
        solve(p, "linear")


def test_the_linear_solve_reports_a_wall_that_pulls_above_a_heavy_grain() -> None:
    """The top wall pulls with -5.7e-4 g (mpmath), under 1e-12 of the 1e9 g grain below:
    judged by its column's rounding the linear solve had called the packing admissible."""
    p = Packing.from_arrays(
        mu=0.65, sigma=0.25, alpha=math.pi / 4, m=[1e-3, 1e9], P0=1e-3, top_mu=3.0
    )
    assert float(solve(p, "mpmath").N[0, 0]) < -5e-4
    for method in ("iterative", "linear"):
        first = solve(p, method).violations()[0]
        assert first.startswith("configuration 0: the wall at grain 0 would pull"), method


def test_a_witness_says_whether_it_is_admissible() -> None:
    from mumodel.numeric.envelope import StaticProblem, witness

    w = witness(StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25, torque=True), 2)
    assert w.admissible  # it raised: a witness has no packing to read the top contact from
    assert w.violations() == []


def test_an_overweight_beyond_the_torque_solves_resolution_is_refused() -> None:
    """Under 1e100 g on 50 grains of 10 g the walls' N came out -1.7e84 g (rounding noise)
    and the configuration was called admissible; 1e12 times the weight, 5e14 g, is held."""
    from mumodel.numeric.torque import solve_torque

    held = solve_torque(Packing.homogeneous(grains=50, mu=0.65, sigma=0.25, P0=5e14))
    assert held.admissible
    assert float(held.N.min()) > 0
    with pytest.raises(ParameterError, match=r"^P0 must be at most 1e\+12 times the grains'"):
        solve_torque(Packing.homogeneous(grains=50, mu=0.65, sigma=0.25, P0=1e100))


def test_the_torque_models_vertical_load_is_its_own_and_balances_the_column() -> None:
    """The moment balance fixes F, so the packing's mu is not the model's: the vertical load
    through contact i must be the weight above it (with the overweight's push) less the walls'
    friction, as the summed vertical balances of grains 0..i give, whatever mu is held (it
    followed mu: 152 g at mu = 0, 289 g at 0.9, for 296 g)."""
    from mumodel.numeric.torque import solve_torque

    loads = []
    for mu, P0 in itertools.product((0.0, 0.65, 0.9), (0.0, 20.0)):
        p = Packing.homogeneous(grains=50, mu=mu, sigma=0.25, P0=P0)
        r = solve_torque(p)  # the top contact's friction top_mu P0 is the packing's
        top = np.cos(p.top_alpha) * p.P0 + np.sin(p.top_alpha) * r.F_top
        weight_above = np.cumsum(p.m, axis=1) + top[:, None]
        np.testing.assert_allclose(
            r.apparent_mass("vertical"), weight_above - np.cumsum(r.W, axis=1), rtol=1e-12
        )
        if P0 == 0.0:
            loads.append(r.vertical)
    np.testing.assert_array_equal(loads[0], loads[2])  # no overweight: mu is not used


def test_the_depth_limit_of_a_witness_reads_its_column_not_its_first_contact() -> None:
    from mumodel.numeric.envelope import StaticProblem, witness

    w = witness(StaticProblem.build(grains=4, mu_max=0.65, sigma_max=0.25), 3, "max")
    ratio = np.abs(w.F) / w.P  # by the rows of the witness itself
    first = int(np.flatnonzero(ratio > 0.5 + 1e-9)[0])
    assert w.depth_limit(0.5) == first
    assert w.depth_limit(0.0) == int(np.flatnonzero(np.abs(w.F) > 1e-9 * w.P.max())[0])
    assert w.depth_limit(0.65) is None  # the programme's own bound


def test_the_closed_form_names_the_condition_that_fails() -> None:
    """mu_{10,11} = 0.1 + 0.3 e^{0.5} > tan(30 deg) makes eta_{10,11} + sigma_10 negative:
    it blamed eta_{9,10} > sigma_10, which held (193.9 > 0.9)."""
    p = Packing.profile(grains=30, mu0=0.1, b=0.3, c=-0.05, sigma=0.9, alpha_deg=30, P0=100)
    with pytest.raises(ParameterError, match=r"needs eta_\{10,11\} \+ sigma_10 > 0 .*eta = -77"):
        solve(p, "closed")
    with pytest.raises(ParameterError, match=r"needs eta_\{-1,0\} > sigma_0 "):
        solve(Packing.homogeneous(grains=3, mu=0.65, sigma=5.0), "closed")
