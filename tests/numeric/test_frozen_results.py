"""Packings and results as a notebook keeps them: read-only arrays, short reprs, JSON."""

from __future__ import annotations

import json

import numpy as np
import pytest

from mumodel.numeric import Packing, solve
from mumodel.numeric.torque import solve_torque


def test_a_packing_cannot_be_changed_in_place_after_it_was_validated() -> None:
    p = Packing.homogeneous(grains=4, mu=0.5, sigma=0.2)
    with pytest.raises(ValueError, match="read-only"):
        p.sigma[0, 2] = float("nan")  # would have bypassed the validation
    with pytest.raises(ValueError, match="read-only"):
        p.top(2).mu[0, 0] = 0.9  # a view of it


def test_a_result_does_not_change_when_its_packing_or_its_arrays_are_written() -> None:
    mu = np.full(4, 0.5)
    p = Packing.from_arrays(mu=mu, sigma=0.2)
    r = solve(p)
    before = r.filled_mass.copy()
    mu[:] = 0.9  # the caller's array: copied when the packing was made
    with pytest.raises(ValueError, match="read-only"):
        p.m[:] = 1000.0
    with pytest.raises(ValueError, match="read-only"):
        r.P[0, 0] = 0.0
    assert np.array_equal(r.filled_mass, before)
    assert np.array_equal(solve(p).P, r.P)


@pytest.mark.parametrize("make", [solve, solve_torque])
def test_the_repr_of_a_long_column_is_short(make: object) -> None:
    p = Packing.homogeneous(grains=10_000, mu=0.5, sigma=0.2)
    r = make(p)  # type: ignore[operator]
    assert len(repr(p)) < 400
    assert len(repr(r)) < 600
    assert "<array 1x10000 float64>" in repr(r)


def test_a_models_forces_are_json_without_nan() -> None:
    d = solve(Packing.homogeneous(grains=3, mu=0.5, sigma=0.2)).as_dict()
    assert d["residual"] is None  # no programme checked a model's forces
    json.dumps(d, allow_nan=False)
