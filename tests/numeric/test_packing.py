"""Validation of packings and the admissibility report."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mumodel.numeric.errors import InadmissibleError, ParameterError
from mumodel.numeric.packing import Packing, mu_profile
from mumodel.numeric.solvers import solve


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mu": 0.5, "sigma": 0.2, "grains": 0}, "grains must be an integer >= 1"),
        ({"mu": 0.5, "sigma": 0.2, "grains": 2.5}, "grains must be an integer >= 1"),
        ({"mu": -0.1, "sigma": 0.2, "grains": 2}, "mu must be >= 0"),
        ({"mu": 0.5, "sigma": -0.2, "grains": 2}, "sigma must be >= 0"),
        ({"mu": 0.5, "sigma": 0.2, "m": -1, "grains": 2}, "mass must be > 0"),
        ({"mu": 0.5, "sigma": 0.2, "m": 0, "grains": 2}, "mass must be > 0"),
        ({"mu": float("nan"), "sigma": 0.2, "grains": 2}, "mu must be a finite number"),
        ({"mu": 0.5, "sigma": 0.2, "alpha": 0.0, "grains": 2}, r"alpha must lie in \[1e-300, 90\)"),
        ({"mu": 0.5, "sigma": 0.2, "alpha": math.pi / 2, "grains": 2}, "alpha must lie"),
        ({"mu": 0.5, "sigma": 0.2, "P0": -3, "grains": 2}, r"P0 \(the overweight\) must be >= 0"),
        ({"mu": [0.5, 0.4, 0.3], "sigma": [0.2, 0.1], "grains": 3}, "sigma has shape"),
        ({"mu": "abc", "sigma": 0.2, "grains": 2}, "mu must be numeric"),
        ({"mu": 0.8, "sigma": 0.2, "grains": 2, "mu_max": 0.7}, r"Coulomb bound"),
    ],
)
def test_bad_parameters(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        Packing.from_arrays(**kwargs)  # type: ignore[arg-type]


def test_errors_are_value_errors_and_one_line() -> None:
    with pytest.raises(ValueError, match="sigma") as info:
        Packing.from_arrays(mu=0.5, sigma=-1, grains=1)
    assert "\n" not in str(info.value)


def test_profile_matches_fig5_range() -> None:
    """Fig. 5 / Sec. 3.1: mu changes 'from 0.55 to 0.65' for mu = 0.65 - 0.1 e^{-0.5 i}."""
    mu = mu_profile(0.65, -0.1, 0.5, 50)
    assert mu[0] == pytest.approx(0.55, abs=1e-15)
    assert mu[-1] == pytest.approx(0.65, abs=1e-10)


def test_wall_in_tension_is_reported_with_the_grain() -> None:
    """Two consecutive contacts above tan 45 deg = 1: both terms of N_2 are negative."""
    mu = [0.5, 1.3, 1.3, 0.5]
    p = Packing.from_arrays(mu=mu, sigma=0.2)
    r = solve(p)
    assert not r.admissible
    first_bad = int(np.flatnonzero(r.N[0] < 0)[0])
    with pytest.raises(InadmissibleError, match=f"wall at grain {first_bad} would pull"):
        r.require_admissible()


def test_one_contact_above_tan_alpha_can_still_be_held() -> None:
    """A single contact with mu > tan(alpha) is compensated by its neighbours' wall push:
    N_i = vartheta_{i-1} P_{i-1} + vartheta_i P_i stays positive, so this is admissible."""
    r = solve(Packing.from_arrays(mu=[0.5, 0.5, 1.3, 0.5], sigma=0.2))
    assert r.admissible
    assert float(r.N.min()) > 0


def test_contact_in_tension_is_reported() -> None:
    """sigma above eta of the contact above: a large overweight pulls the next contact."""
    p = Packing.from_arrays(mu=0.0, sigma=[0.2, 2.5, 0.2], alpha=math.radians(30), P0=500.0)
    r = solve(p)
    assert any("contact (1,2) would be in tension" in v for v in r.violations())


def test_paper_configuration_is_admissible() -> None:
    p = Packing.profile(grains=50, b=-0.1, c=0.5, P0=80.8)
    assert solve(p).admissible


def test_top_contact_defaults_to_bulk() -> None:
    p = Packing.profile(grains=5, mu0=0.6, b=-0.1, c=1.0)
    assert float(p.top_mu[0]) == 0.6
    assert float(p.top_alpha[0]) == pytest.approx(math.pi / 4)
    q = Packing.from_arrays(mu=np.array([0.3, 0.4]), sigma=0.1)
    assert float(q.top_mu[0]) == 0.3
