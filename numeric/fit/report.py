"""A fit as JSON and as a plain-text report (what ``mumodel fit`` prints).

Examples
--------
>>> import numpy as np
>>> from mumodel.numeric.fit.data import MeasuredCurve
>>> from mumodel.numeric.fit.estimate import fit_curve
>>> from mumodel.numeric.fit.model import FitSetup
>>> x = 10.0 * np.arange(1, 21)
>>> y = 80 * (1 - np.exp(-x / 60)) + 0.1 * np.cos(x)
>>> doc = payload(fit_curve(MeasuredCurve(x, y, None, "demo"), "homogeneous", FitSetup()))
>>> sorted(doc["parameters"]), doc["uncertainty"], doc["dof"]
(['mu', 'sigma'], 'estimated from residuals', 18)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.fit.estimate import FitResult
from mumodel.numeric.fit.janssen import JanssenFit
from mumodel.numeric.fit.statistics import Uncertainty

__all__ = ["payload", "text_report"]


def _num(v: float | None) -> float | None:
    return None if v is None or not math.isfinite(float(v)) else float(v)


def _matrix(a: NDArray[np.float64]) -> list[list[float | None]]:
    return [[_num(float(v)) for v in row] for row in a]


def _stats(st: Uncertainty) -> dict[str, Any]:
    return {
        "parameters": {
            name: {"value": float(st.values[j]), "stderr": _num(st.stderr[j])}
            for j, name in enumerate(st.names)
        },
        "correlation": {"names": list(st.names), "matrix": _matrix(st.correlation)},
        "covariance": {"names": list(st.names), "matrix": _matrix(st.covariance)},
        "chi2": st.chi2,
        "dof": st.dof,
        "reduced_chi2": _num(st.reduced_chi2),
        "uncertainty": st.kind,
        "condition_number": _num(st.condition),
    }


def _janssen(j: JanssenFit, res: FitResult) -> dict[str, Any]:
    return {
        "form": "p(z) = p_inf (1 - exp(-z/lambda)), z = filled mass (g), lambda in g",
        **_stats(j.stats),
        "model": j.model,
        "residuals": res.data.apparent_mass - j.model,
        "at_bound": j.at_bound,
    }


def payload(res: FitResult) -> dict[str, Any]:
    """The JSON document of a fit (keys as documented in the README, "Fitting").

    The per-point and per-contact vectors are NumPy arrays, for a streaming JSON writer
    (``mumodel.numeric.cli.common.emit``) to write in chunks."""
    m = res.model
    d = res.data
    out: dict[str, Any] = {
        "model": m.kind,
        "profile": "mu_{i,i+1} = mu0 + b exp(-c i)" if m.kind == "profile" else "mu_{i,i+1} = mu",
        **_stats(res.stats),
        "uncertainty_meaning": (
            "covariance absolute, from the uncertainty column"
            if res.stats.kind == "given"
            else "no uncertainty column: covariance scaled by the reduced chi2; chi2 is the "
            "sum of squared residuals in g^2"
        ),
        "settings": m.setup.describe(),
        "bounds": {
            name: [float(m.lower[j]), float(m.upper[j])] for j, name in enumerate(m.internal)
        },
        "bounds_meaning": "admissible box of the internal coordinates (mu_first = mu0 + b = "
        "mu_{0,1}); every packing in it is admissible",
        "data": {"source": d.source, "points": d.size},
        "curve": {
            "filled_mass": res.curve_filled,
            "apparent_mass": res.curve_apparent,
            "meaning": "fitted apparent mass at filled mass 0 (top contact) and at every contact",
        },
        "residuals": {
            "filled_mass": d.filled_mass,
            "apparent_mass": d.apparent_mass,
            "uncertainty": d.uncertainty,
            "model": res.fitted,
            "residual": res.residuals,
            "meaning": "residual = data - model (g)",
        },
        "derived": res.derived,
        "janssen": None if res.janssen is None else _janssen(res.janssen, res),
        "warnings": res.warnings,
        "notes": res.notes,
        "evaluations": res.evaluations,
    }
    return out


def _pm(value: float | None, err: float | None, digits: int = 6) -> str:
    if value is None:
        return "-"
    if err is None:
        return f"{value:.{digits}g} +/- (undefined)"
    return f"{value:.{digits}g} +/- {err:.2g}"


def text_report(res: FitResult, table: Any) -> tuple[str, list[str], list[Any], str]:
    """The plain-text report as ``(text before, names, columns, text after)`` its residual
    table, one row per data point, whose columns (arrays, or ``"-"`` for a missing
    uncertainty) a streaming writer renders; ``table(columns, rows)`` renders the small
    tables of the text."""
    st, m = res.stats, res.model
    lines = [
        f"# mumodel fit: {m.kind} model, {res.data.size} points from {res.data.source}; "
        f"apparent mass {m.setup.apparent}; masses in g",
        "",
        table(
            ["parameter", "value", "stderr"],
            [
                [n, float(st.values[j]), st.stderr[j] if st.stderr[j] is not None else "undefined"]
                for j, n in enumerate(st.names)
            ],
        ),
        "",
        f"uncertainty: {st.kind}",
        "correlation:",
        table(
            ["", *st.names],
            [
                [n, *[("undefined" if not math.isfinite(v) else round(float(v), 4)) for v in row]]
                for n, row in zip(st.names, st.correlation, strict=True)
            ],
        ),
        "",
        "side by side with the classical Janssen fit p(z) = p_inf (1 - exp(-z/lambda)):",
    ]
    j = res.janssen
    der = res.derived
    rows: list[list[Any]] = [
        ["parameters", len(st.names), 2 if j else "-"],
        ["chi2", st.chi2, j.stats.chi2 if j else "-"],
        ["dof", st.dof, j.stats.dof if j else "-"],
        [
            "reduced chi2",
            st.reduced_chi2 if st.reduced_chi2 is not None else "-",
            (j.stats.reduced_chi2 if j and j.stats.reduced_chi2 is not None else "-"),
        ],
    ]
    p_inf = der.get("P_inf")
    lam = der.get("decay_length")
    rows.append(
        [
            "P_inf (g)",
            _pm(p_inf["value"], p_inf["stderr"]) if p_inf else "-",
            _pm(j.p_inf, j.stats.stderr[0]) if j else "-",
        ]
    )
    rows.append(
        [
            "decay length (g filled)",
            _pm(lam["value"], lam["stderr"]) if lam else "-",
            _pm(j.decay_length, j.stats.stderr[1]) if j else "-",
        ]
    )
    rows.append(
        [
            "value at filled mass 0 (g)",
            float(res.curve_apparent[0]),
            0.0 if j else "-",
        ]
    )
    lines.append(table(["", "mu-model", "Janssen"], rows))
    lines.append("")
    kj = [(k, der.get(k)) for k in ("kJ_paper", "kJ_depth")]
    if all(v for _, v in kj):
        lines.append(
            "k_J of the fitted bulk: "
            + "; ".join(f"{k} = {_pm(v['value'], v['stderr'])}" for k, v in kj if v)
        )
    d = res.data
    columns: list[Any] = [
        d.filled_mass,
        d.apparent_mass,
        d.uncertainty if d.uncertainty is not None else ["-"] * d.size,
        res.fitted,
        res.residuals,
    ]
    names = ["filled_mass", "apparent_mass", "uncertainty", "mu_model", "residual"]
    if j is not None:
        columns += [j.model, d.apparent_mass - j.model]
        names += ["janssen", "janssen_residual"]
    after = [f"WARNING: {w}" for w in res.warnings] + [f"note: {n}" for n in res.notes]
    return "\n".join(lines) + "\n\n", names, columns, "".join(line + "\n" for line in after)
