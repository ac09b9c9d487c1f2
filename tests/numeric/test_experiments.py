"""Overweight experiments (Figs. 4-7) against the 50-digit reference solver and hand formulas."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mumodel.numeric.errors import ParameterError
from mumodel.numeric.experiments import (
    b_family,
    b_values,
    fig4_curves,
    overweight_for,
    peak,
    profile_curve,
    saturation,
    signed_b,
)
from mumodel.numeric.packing import Packing
from mumodel.numeric.paper import FIG4, FIG6
from mumodel.numeric.solvers import solve
from mumodel.numeric.verdicts import findings


def _mpmath_profile(b: float, p0: float) -> np.ndarray:
    """Fig. 4 set-up solved by eq. 3 at 50 digits (independent of the recursion)."""
    p = Packing.profile(grains=FIG4.grains, b=b, c=FIG4.c, P0=p0)
    profile: np.ndarray = solve(p, "mpmath").P[0]
    return profile


def test_saturation_is_the_hand_formula() -> None:
    # m g / (2 sigma vartheta), vartheta = sin a - mu cos a (Sec. 2.1 homogeneous limit)
    a = math.radians(45)
    hand = 10.0 / (2 * 0.25 * (math.sin(a) - 0.65 * math.cos(a)))
    assert saturation() == pytest.approx(hand, rel=1e-15)
    long = solve(Packing.homogeneous(grains=3000, mu=0.65, sigma=0.25), "closed").P[0, -1]
    assert long == pytest.approx(hand, rel=1e-12)


def test_fig4_curves_match_the_reference_solver() -> None:
    curves = fig4_curves()
    refs = [_mpmath_profile(0.0, 0.0), _mpmath_profile(0.0, 80.8), _mpmath_profile(-0.1, 80.8)]
    for cv, ref in zip(curves, refs, strict=True):
        np.testing.assert_allclose(cv.apparent, ref, rtol=1e-12)
    np.testing.assert_allclose(curves[0].filled_mass, 10.0 * np.arange(1, 51))


def test_printed_sign_peaks_at_the_first_contact() -> None:
    ref = _mpmath_profile(-0.1, 80.8)
    pk = peak(profile_curve(b=-0.1, c=0.5, overweight=80.8))
    assert pk.index == int(np.argmax(ref)) == 0
    assert pk.location == "first contact"
    assert pk.value == pytest.approx(ref[0], rel=1e-12)
    # falls below the overweight, then rises monotonically: no interior maximum
    i_min = int(np.argmin(ref))
    assert ref[i_min] < 80.8
    assert np.all(np.diff(ref[i_min:]) > 0)
    assert np.all(np.diff(ref[: i_min + 1]) < 0)
    assert pk.interior_value is None
    assert pk.minimum_index == i_min


def test_mirrored_sign_has_an_interior_maximum() -> None:
    ref = _mpmath_profile(0.1, 80.8)
    pk = peak(profile_curve(b=0.1, c=0.5, overweight=80.8))
    j = int(np.argmax(ref))
    assert 0 < j < len(ref) - 1
    assert ref[j] > 80.8
    assert (pk.location, pk.index, pk.interior_index) == ("interior", j, j)
    assert pk.value == pytest.approx(ref[j], rel=1e-12)


def test_b_values_and_sign_option() -> None:
    bs = b_values()
    assert len(bs) == 11
    np.testing.assert_allclose(bs, np.linspace(-0.2, 0.0, 11), atol=1e-15)
    assert math.copysign(1.0, bs[-1]) == 1.0  # +0.0, not -0.0
    np.testing.assert_allclose(b_values(b_sign="mirrored"), -bs)
    assert signed_b(-0.1, "mirrored") == 0.1
    with pytest.raises(ParameterError, match="b-sign must be one of"):
        signed_b(0.1, "flipped")


def test_b_family_matches_the_closed_form() -> None:
    fam = b_family(80.32)
    for cv in fam:
        p = Packing.profile(grains=50, b=cv.b, c=0.5, P0=80.32)
        np.testing.assert_allclose(cv.apparent, solve(p, "closed").P[0], rtol=1e-12)


def test_overweights_of_the_captions() -> None:
    """The built-in overweights are the numbers printed in the captions of Figs. 6 and 7,
    read here from the paper's source (the vendored copy)."""
    import re

    from mumodel.symbolic.parsing.source import read_paper

    captions = read_paper().captions
    fig6 = float(re.search(r"equals\s+\$?([0-9.]+)\$?\s*g", captions["fig6"]).group(1))  # type: ignore[union-attr]
    fig7 = float(re.search(r"([0-9.]+)\s*g\s+overweight", captions["fig7"]).group(1))  # type: ignore[union-attr]
    assert overweight_for("fig6") == FIG6.stated_saturation == fig6
    assert overweight_for("fig7") == FIG6.stated_overweight_fig7 == fig7
    assert overweight_for("fig6", "fig4") == FIG4.overweight
    assert overweight_for("fig7", "saturation") == saturation()
    with pytest.raises(ParameterError):
        overweight_for("fig6", "guess")


def test_vertical_convention_is_theta_times_p() -> None:
    cv = profile_curve(b=-0.1, c=0.5, overweight=80.8, convention="vertical")
    mu = 0.65 - 0.1 * np.exp(-0.5 * np.arange(50))
    a = math.radians(45)
    theta = np.cos(a) + mu * np.sin(a)  # theta_{i,i+1} of eq. 2
    np.testing.assert_allclose(cv.apparent, theta * _mpmath_profile(-0.1, 80.8), rtol=1e-12)


def test_findings_state_what_the_model_gives() -> None:
    f = {x.id: x for x in findings()}
    assert {x.status for x in f.values()} <= {"agrees", "differs", "ambiguous"}
    # 80.8 g (Sec. 2.2) is the saturation 80.812 g at one decimal; 80.32 is not; 80.83 is
    # not at two decimals (|80.83 - 80.812| > 0.005), but is Sec. 2.2's 80.8 at one
    assert f["num:overweight-80.8"].status == "agrees"
    assert f["num:fig6-80.32"].status == "differs"
    assert f["num:fig7-80.83"].status == "ambiguous"
    # the printed b gives no interior maximum (shown above against mpmath)
    assert f["claim:fig4-maximum"].status == "differs"
    assert f"first contact {_mpmath_profile(-0.1, 80.8)[0]:.2f} g" in (
        f["claim:fig4-maximum"].derived
    )
    assert f["claim:fig6-family"].status == "differs"  # no interior maximum for any b < 0
    # the maxima per b are Fig. 7's, at its overweight of 80.83 g (they were at 80.8 g)
    top = _mpmath_profile(-0.2, FIG6.stated_overweight_fig7).max()
    assert f"-0.2: {top:.2f} g at contact 0" in f["claim:fig6-family"].derived
    assert f["claim:moment"].status == "differs"
    assert f["num:fig5-mu-range"].status == "agrees"
    # 'almost the same' without overweight: 1 % or more apart, yet less than half the
    # difference with overweight
    assert f["claim:no-overweight-same"].status == "ambiguous"


def test_the_moment_residual_of_a_saturated_column_is_the_wall_friction_carrying_the_weight() -> (
    None
):
    """claim:moment says so of the bottom grain of the homogeneous Fig. 4 column: there the
    contact frictions cancel (mu P - mu P') and the residual is -sigma N, which carries m g."""
    p = Packing.homogeneous(grains=50, mu=0.65, sigma=0.25)
    res = solve(p)
    wall = 0.25 * res.N[0, -1]
    assert res.moment_residual[0, -1] == pytest.approx(-wall, abs=0.01 * 10.0)
    assert wall == pytest.approx(10.0, rel=0.01)
    claim = {x.id: x for x in findings()}["claim:moment"]
    assert f"{res.moment_residual[0, -1]:.4g} g at grain 49" in claim.detail
