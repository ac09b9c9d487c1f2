"""The library refuses bad input with the package's own one-line errors, naming the
parameter: no TypeError, KeyError or AttributeError from deep inside, no silent default.
(The calls pass wrong types on purpose: mypy is told so.)"""

# mypy: disable-error-code="arg-type"

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from mumodel.numeric import Packing, solve
from mumodel.numeric.errors import MuModelError

P = Packing.homogeneous(grains=3, mu=0.5, sigma=0.2)


def _cases() -> list[Any]:
    from mumodel.numeric.ensemble.spec import EnsembleSpec
    from mumodel.numeric.ensemble.stats import run_ensemble
    from mumodel.numeric.envelope import envelope
    from mumodel.symbolic.audit import run_audit
    from mumodel.symbolic.formula import check_formula

    def quantile() -> object:
        st = run_ensemble(EnsembleSpec(configs=20, grains=3), quantiles=(0.5,))
        return st.quantile(0.3)

    return [
        pytest.param(lambda: solve(P, []), "method must be one of", id="a list as method"),
        pytest.param(lambda: check_formula("x", ["kJ"]), "against must be one of", id="against"),
        pytest.param(lambda: envelope("x"), "prob must be a StaticProblem", id="envelope"),
        pytest.param(lambda: run_ensemble({}), "spec must be an EnsembleSpec", id="ensemble"),
        pytest.param(
            lambda: solve(P).apparent_mass("Normal"), "convention must be one of", id="convention"
        ),
        pytest.param(quantile, "level must be one of the levels computed, [0.5]", id="level"),
        pytest.param(
            lambda: run_audit(Path("/nonexistent.tex")), "cannot read the paper", id="missing paper"
        ),
        pytest.param(lambda: run_audit(cache="no"), "cache must be True or False", id="cache"),
        pytest.param(
            lambda: Packing.from_arrays(mu=0.5, sigma=0.2, mu_max="0.5"),
            "mu_max must be a number",
            id="mu_max text",
        ),
        pytest.param(
            lambda: Packing.from_arrays(mu=0.5, sigma=0.2, mu_max=float("nan")),
            "mu_max must be a finite number",
            id="mu_max NaN",
        ),
        pytest.param(
            lambda: Packing.homogeneous(grains=3, mu=10**400, sigma=0.2),
            "mu must be numeric",
            id="an int beyond the floats",
        ),
    ]


@pytest.mark.parametrize(("call", "needle"), _cases())
def test_bad_input_is_the_packages_one_line_error(call: Callable[[], object], needle: str) -> None:
    with pytest.raises(MuModelError) as info:
        call()
    assert needle in str(info.value)
    assert "\n" not in str(info.value)
