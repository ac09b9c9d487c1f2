"""What saturation needs with rolling resistance: the depth-independent column, R*, and the
levelling-off of the minimum.

References: the issue's independent estimates (a flat column at the mu-model's saturation is
admissible from R of about 0.036 with the paper's senses); a direct search with the
envelope's programmes over a long column whose contact forces are all held at the saturation
(it approaches the depth-independent threshold from below: its ends may differ); the
derivation's R* = sigma vartheta / (1 + vartheta).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from mumodel.numeric.envelope import StaticProblem, linear_system, witness
from mumodel.numeric.envelope_lp import Programmes
from mumodel.numeric.experiments import saturation
from mumodel.numeric.paper import FIG4
from mumodel.numeric.rolling import flat_state, r_star, saturation_threshold

SAT = saturation(FIG4)
BOUNDS: dict[str, float] = dict(mass=10.0, alpha_deg=45.0, mu_max=0.65, sigma_max=0.25)


def _flat_column(grains: int, rolling: float, cones: str) -> bool:
    """A column of ``grains`` with the saturation as overweight and every P held at it."""
    prob = StaticProblem.build(
        grains=grains, mu_max=0.65, sigma_max=0.25, mass=10.0, P0=SAT, cones=cones,
        torque=True, rolling=rolling,
    )  # fmt: skip
    s = linear_system(prob)
    b = s.bounds_array.copy()
    b[:grains] = SAT
    lp = Programmes(s.a_eq, s.b_eq, s.a_ub, s.b_ub, b[:, 0], b[:, 1])
    return lp.solve_cost(np.zeros(lp.size), "a flat column").status == "optimal"


@pytest.mark.parametrize(("cones", "value"), [("paper", 0.0362), ("coulomb", 0.0286)])
def test_saturated_column_threshold_against_a_direct_search(cones: str, value: float) -> None:
    thr = saturation_threshold(SAT, cones=cones, **BOUNDS)
    assert thr == pytest.approx(value, abs=1e-4)
    assert flat_state(SAT, thr * (1 + 1e-4), cones=cones, **BOUNDS)
    assert not flat_state(SAT, thr * (1 - 1e-4), cones=cones, **BOUNDS)
    # a long column held flat: admissible above the threshold, not 1 % below it
    assert _flat_column(200, thr * (1 + 1e-4), cones)
    assert not _flat_column(200, thr * (1 - 1e-2), cones)


def test_paper_threshold_is_the_issues_and_below_r_star() -> None:
    thr = saturation_threshold(SAT, cones="paper", **BOUNDS)
    assert thr == pytest.approx(0.036, abs=5e-4)  # the issue's independent estimate
    rs = r_star(mu=0.65, sigma=0.25, alpha_deg=45.0)
    assert rs == pytest.approx(0.0496, abs=5e-5)
    assert thr < rs
    # R* balances the mu-model's own saturated state, whose torque needs every couple
    a = math.pi / 4
    vt = math.sin(a) - 0.65 * math.cos(a)
    sat, needed = SAT, 10.0 / (2 * SAT + 10.0 / 0.25)  # m g / (2 P_inf + N_inf)
    assert needed == pytest.approx(rs, rel=1e-3)
    assert sat == pytest.approx(10.0 / (2 * 0.25 * vt), rel=1e-12)


@pytest.mark.parametrize(("rolling", "level"), [(0.05, 32.923), (0.1, 22.274)])
def test_any_rolling_resistance_levels_the_minimum_off(rolling: float, level: float) -> None:
    """The README's levels: the bottom minimum no longer grows with depth."""
    mins = []
    for grains in (200, 400):
        prob = StaticProblem.build(grains=grains, mu_max=0.65, sigma_max=0.25, P0=80.8,
                                   torque=True, rolling=rolling)  # fmt: skip
        mins.append(float(witness(prob, grains - 1).P[-1]))
    assert mins[1] == pytest.approx(mins[0], rel=1e-9)
    assert mins[1] == pytest.approx(level, abs=5e-4)
