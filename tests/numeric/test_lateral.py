"""Classical lateral-pressure ratios against hand-computed values, and ``kj --compare``."""

from __future__ import annotations

import json
import math

import pytest

from mumodel.numeric import lateral
from mumodel.numeric.cli import main
from mumodel.numeric.figures import figure_data

# (mu, sin(arctan mu)) with sin(arctan mu) = mu / sqrt(1 + mu^2) in closed form:
#   mu = 0: 0;  mu = 3/4: 3/5 (the 3-4-5 triangle);  mu = 1: 1/sqrt(2);  mu = 4/3: 4/5
HAND = [
    # mu, K0 = 1 - s, Ka = (1 - s)/(1 + s), K_EN = 1.1 (1 - s)
    (0.0, 1.0, 1.0, 1.1),
    (0.75, 2 / 5, 1 / 4, 1.1 * 2 / 5),
    (1.0, 1 - 1 / math.sqrt(2), 3 - 2 * math.sqrt(2), 1.1 * (1 - 1 / math.sqrt(2))),
    (4 / 3, 1 / 5, 1 / 9, 1.1 / 5),
]


@pytest.mark.parametrize(("mu", "k0", "ka", "ken"), HAND)
def test_ratios_against_hand_values(mu: float, k0: float, ka: float, ken: float) -> None:
    assert float(lateral.jaky_k0(mu)) == pytest.approx(k0, rel=1e-14, abs=1e-15)
    assert float(lateral.rankine_ka(mu)) == pytest.approx(ka, rel=1e-14, abs=1e-15)
    assert float(lateral.en1991_4_k(mu)) == pytest.approx(ken, rel=1e-14, abs=1e-15)


def test_rankine_is_tan_squared() -> None:
    """Ka = tan^2(pi/4 - phi/2), the textbook form, at phi = arctan(0.65) = 33.024 deg."""
    phi = math.atan(0.65)
    assert float(lateral.rankine_ka(0.65)) == pytest.approx(math.tan(math.pi / 4 - phi / 2) ** 2)
    assert float(lateral.friction_angle_deg(0.65)) == pytest.approx(33.02386756, abs=1e-8)


@pytest.mark.parametrize("bad", [-0.1, float("nan"), "0.5", True])
def test_mu_that_is_not_a_friction_coefficient_is_refused(bad: object) -> None:
    for f in (lateral.jaky_k0, lateral.rankine_ka, lateral.friction_angle_deg):
        with pytest.raises(ValueError, match="mu must be finite numbers >= 0"):
            f(bad)  # type: ignore[arg-type]


@pytest.mark.parametrize("mu", [1e8, 1e10, 1e100, 1e200])
def test_large_mu_keeps_its_digits(mu: float) -> None:
    """For large mu, 1 - sin(phi) = 1/(2 mu^2) (1 + O(mu^-2)) and Ka = 1/(4 mu^2): written as
    1 - mu/sqrt(1 + mu^2) they lost every digit (0 from about 1e8, and 1 once mu^2
    overflowed)."""
    assert float(lateral.jaky_k0(mu)) == pytest.approx(0.5 / mu**2 if mu < 1e150 else 0.0)
    assert float(lateral.rankine_ka(mu)) == pytest.approx(0.25 / mu**2 if mu < 1e150 else 0.0)


def test_kj_compare_columns_name_their_sources(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["kj", "--mu", "0.75", "--mu-w", "0.25", "--compare", "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    row = doc["rows"][0]
    assert row["K0_jaky"] == pytest.approx(0.4)
    assert row["Ka_rankine"] == pytest.approx(0.25)
    assert row["K_en1991_4"] == pytest.approx(0.44)
    assert doc["columns"]["K0_jaky"].startswith("Jaky (1944)")
    assert doc["columns"]["Ka_rankine"].startswith("Rankine (1857)")
    assert doc["columns"]["K_en1991_4"].startswith("EN 1991-4")
    assert "arctan(mu)" in doc["columns"]["phi_deg"]
    assert main(["kj", "--mu", "0.75", "--mu-w", "0.25", "--compare"]) == 0
    out = capsys.readouterr().out
    assert "K0_jaky" in out
    assert "Rankine" in out


def test_kj_without_compare_is_unchanged(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["kj", "--mu", "0.65", "--mu-w", "0.25", "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert "K0_jaky" not in doc["rows"][0]


def test_figkj_data_agrees_with_the_ratios() -> None:
    d = figure_data("figkj")
    col = {c: j for j, c in enumerate(d.columns)}
    for row in d.rows[::17]:
        mu = row[col["mu"]]
        assert row[col["K0_jaky"]] == pytest.approx(1 - mu / math.sqrt(1 + mu * mu))
    assert "Not a figure of the paper" in d.caption
