"""Fit the mu-model to a measured apparent-mass curve (``mumodel fit``).

:func:`fit_curve` runs ``scipy.optimize.least_squares`` (trust-region reflective, bounded to
the admissible box of :mod:`mumodel.numeric.fit.model`) from a few start values, with the
Jacobian of the sensitivity recursion (:mod:`mumodel.numeric.fit.sensitivity`, from the
generated derivative kernels), keeps the best solution, and reports the statistics of
:mod:`mumodel.numeric.fit.statistics`, the quantities the fitted bulk implies, and the
classical Janssen fit on the same data.

Examples
--------
>>> import numpy as np
>>> from mumodel.numeric.fit.data import MeasuredCurve
>>> from mumodel.numeric.fit.model import FitSetup, make_model
>>> truth = make_model("homogeneous", FitSetup())
>>> x = 10.0 * np.arange(1, 31)
>>> y, _ = truth.evaluate(np.array([0.6, 0.3]), x)
>>> res = fit_curve(MeasuredCurve(x, y, np.full(30, 0.5)), "homogeneous", FitSetup())
>>> [round(float(v), 6) for v in res.values]
[0.6, 0.3]
>>> res.stats.kind
'given'
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares

from mumodel.numeric import _kernels as kern
from mumodel.numeric.binary_scale import exponent
from mumodel.numeric.errors import DataError, InadmissibleError, ParameterError, given, real_array
from mumodel.numeric.fit.compress import reduce_points
from mumodel.numeric.fit.data import MeasuredCurve
from mumodel.numeric.fit.janssen import JanssenFit, fit_janssen
from mumodel.numeric.fit.model import (
    FIT_PARAMETERS,
    FitModel,
    FitSetup,
    grains_for,
    interpolation,
    make_model,
    off_grid,
)
from mumodel.numeric.fit.statistics import LSQ_OPTIONS, Uncertainty, summarize
from mumodel.numeric.frozen import FrozenArrays, read_only
from mumodel.numeric.solvers import solve

__all__ = ["FitResult", "derived_quantities", "fit_curve"]

Array = NDArray[np.float64]

BOUND_TOL = 1e-6
"""A parameter within this fraction of its box width from a bound counts as at the bound."""


@dataclass(frozen=True)
class FitResult(FrozenArrays):
    """A fitted mu-model with its statistics, derived quantities and the Janssen fit."""

    model: FitModel
    data: MeasuredCurve
    values: Array
    """Reported parameters (``model.names``)."""
    stats: Uncertainty
    fitted: Array
    """Model apparent mass at the data's filled masses."""
    curve_filled: Array
    curve_apparent: Array
    """The fitted curve at filled mass 0 (top contact) and at every contact."""
    derived: dict[str, Any]
    janssen: JanssenFit | None
    warnings: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    evaluations: int = 0

    @cached_property
    def residuals(self) -> Array:
        """Data minus model (g), computed once (the report reads it per row)."""
        return read_only(np.asarray(self.data.apparent_mass - self.fitted, dtype=np.float64))


def _janssen_undefined(janssen: JanssenFit, x: Array) -> str:
    """Why the Janssen fit has no uncertainties (its covariance is singular at the optimum)."""
    text = "the Janssen fit's uncertainties are undefined (its covariance is singular)"
    first = float(np.min(x[x > 0], initial=np.inf))
    if janssen.decay_length < 0.01 * first:  # its curve is p_inf at every point of the data
        text += (
            f": its decay length {janssen.decay_length:.3g} g is far below the smallest filled "
            f"mass, {first:g} g, so its curve is flat at p_inf over the data (the Janssen form "
            "starts at 0 and cannot follow a curve that starts above it, as an overweight's)"
        )
    return text


def _complex_grad(f: Callable[[complex, complex], Any], mu: float, sigma: float) -> Array:
    """``(df/dmu, df/dsigma)`` by the complex step (exact to rounding for analytic ``f``)."""
    h = 1e-30
    return np.array(
        [
            float(np.imag(f(mu + 1j * h, sigma + 0j)) / h),
            float(np.imag(f(mu + 0j, sigma + 1j * h)) / h),
        ]
    )


def derived_quantities(
    model: FitModel, values: Array, cov: Array, defined: bool = True
) -> dict[str, Any]:
    """Homogeneous quantities of the fitted bulk (``mu`` resp. ``mu0``, and ``sigma``).

    Standard errors by the delta method with the complex-step gradient of the generated
    kernels (``saturation``, ``decay``, ``kJ_paper``, ``kJ_depth``, ``lambda_depth``);
    ``defined=False`` (the parameters' own errors are undefined: a singular covariance) leaves
    them undefined too.  At ``mu = tan(alpha)`` (``vartheta = 0``) the column does not
    saturate: there is no P_inf, decay length or k_J.
    """
    s = model.setup
    mu = float(values[0])
    sigma = float(values[model.names.index("sigma")]) if "sigma" in model.names else s.sigma
    assert sigma is not None
    a, m = s.alpha, s.mass
    idx = [0] + ([model.names.index("sigma")] if "sigma" in model.names else [])

    def with_err(f: Callable[[Any, Any], Any]) -> dict[str, float | None]:
        with np.errstate(all="ignore"):
            value = float(np.real(f(mu, sigma)))
            grad = _complex_grad(f, mu, sigma)[: len(idx)]
            sub = cov[np.ix_(idx, idx)]
            var = float(grad @ sub @ grad)
        ok = defined and math.isfinite(var) and var >= 0 and math.isfinite(value)
        return {
            "value": value if math.isfinite(value) else None,
            "stderr": math.sqrt(var) if ok else None,
        }

    def p_inf(u: Any, w: Any) -> Any:
        sat = kern.saturation(m, 1.0, u, w, a)
        return sat if s.apparent == "normal" else kern.theta(u, a) * sat

    out: dict[str, Any] = {
        "at": {"mu": mu, "sigma": sigma, "alpha_deg": s.alpha_deg, "mass": m},
        "note": "homogeneous packing with the fitted bulk friction (mu, resp. mu0) and sigma; "
        "standard errors by the delta method (complex-step gradients of the generated kernels)",
    }
    flat = float(kern.vartheta(mu, a)) <= 0
    if sigma <= 0 or flat:
        out["note"] += (
            "; sigma = 0: no saturation (Pascal's law), k_J undefined"
            if sigma <= 0
            else "; mu = tan(alpha): vartheta = sin(alpha) - mu cos(alpha) = 0, the column "
            "does not saturate (P grows without bound), so P_inf, the decay length and k_J do "
            "not exist"
        )
        for key in (
            "P_inf",
            "decay_factor",
            "decay_length",
            "decay_length_depth",
            "kJ_paper",
            "kJ_depth",
        ):
            out[key] = None
        return out
    out["P_inf"] = with_err(p_inf) | {
        "unit": "g",
        "meaning": "saturated apparent mass ("
        + ("normal force m/(2 sigma vartheta)" if s.apparent == "normal" else "vertical load")
        + ")",
    }
    out["decay_factor"] = with_err(lambda u, w: kern.decay(u, w, a)) | {
        "meaning": "t = (eta - sigma)/(eta + sigma) per grain"
    }
    # -ln t = 2 atanh(sigma/eta) = 1/(zeta lambda_h(d = 1)): ln t lost every digit once t
    # rounded to 1 (mu near 0), and the finite length came out as none
    out["decay_length"] = with_err(
        lambda u, w: m * kern.lambda_depth(u, w, a, 1.0) * kern.zeta(a)
    ) | {
        "unit": "g of filled mass",
        "meaning": "m / (-ln t): the 1/e length of P - P_inf in filled mass",
    }
    eta = float(kern.eta(mu, a))
    if sigma < eta:
        out["decay_length_depth"] = with_err(lambda u, w: kern.lambda_depth(u, w, a, 1.0)) | {
            "unit": "chute widths d",
            "meaning": "lambda_h, decay length in real depth",
        }
        out["kJ_paper"] = with_err(lambda u, w: kern.kJ_paper(u, w, a)) | {"source": "eq. (9)"}
        out["kJ_depth"] = with_err(lambda u, w: kern.kJ_depth(u, w, a)) | {
            "source": "zeta ln((eta + mu_w)/(eta - mu_w))/(2 mu_w), mu_w = sigma"
        }
    return out


def _at_bound(model: FitModel, x: Array, active: Array) -> list[str]:
    width = model.upper - model.lower
    out = []
    for j, name in enumerate(model.internal):
        near_lo = x[j] - model.lower[j] <= BOUND_TOL * width[j]
        near_hi = model.upper[j] - x[j] <= BOUND_TOL * width[j]
        if active[j] != 0 or near_lo or near_hi:
            side = "lower" if (active[j] < 0 or near_lo) else "upper"
            bound = model.lower[j] if side == "lower" else model.upper[j]
            label = "mu_{0,1} = mu0 + b" if name == "mu_first" else name
            out.append(
                f"{label} is at its {side} bound {bound:.6g} of the admissible box: the fit "
                "wants to leave the domain, so its standard error is not a valid interval"
            )
    return out


def _too_wide(model: FitModel, stats: Uncertainty) -> list[str]:
    """Parameters whose 1-sigma interval is wider than their admissible range."""
    a = model.reported_matrix()
    out = []
    for j, name in enumerate(model.names):
        # admissible range of the reported parameter (b = mu_first - mu0 spans both widths)
        width = float(np.abs(a[j]) @ (model.upper - model.lower))
        err = stats.stderr[j]
        if err is not None and math.isfinite(width) and err > width:
            out.append(
                f"{name} is not identifiable from these data: its standard error {err:.3g} "
                f"exceeds its admissible range {width:.3g}"
            )
    return out


Evaluator = Callable[[Array], tuple[Array, Array]]


def _optimise(
    model: FitModel, x: Array, y: Array, inv_w: Array, starts: Sequence[Array]
) -> tuple[Any, int]:
    """The best least-squares solution over ``starts`` (internal coordinates) and the number
    of model evaluations.

    With many more points than contacts the starts run on the reduced problem of
    :mod:`~mumodel.numeric.fit.compress` (the same steps at a cost per contact; checked
    against the full chi-square at the first start), and the best is polished on the full
    residuals, whose solution is the one reported.
    """
    a = model.reported_matrix()
    grains = grains_for(x, model.setup.mass)
    count = [0]

    def cached(f: Evaluator) -> Evaluator:
        last: dict[bytes, tuple[Array, Array]] = {}

        def g(z: Array) -> tuple[Array, Array]:
            key = np.asarray(z, dtype=np.float64).tobytes()
            if key not in last:
                count[0] += 1
                last.clear()
                last[key] = f(a @ z)
            return last[key]

        return g

    at_points = cached(model.at(x))
    # einsum, not a BLAS product: (n, Q) @ (Q, Q) is slow in threaded BLAS for tall n
    full = (
        lambda z: np.asarray((at_points(z)[0] - y) * inv_w, dtype=np.float64),
        lambda z: np.einsum("nq,qr,n->nr", at_points(z)[1], a, inv_w),
    )
    problem = full
    lo, wt = interpolation(x, model.setup.mass, grains)
    reduced = reduce_points(lo, wt, inv_w, y, grains + 1) if x.size > 2 * (grains + 1) else None
    if reduced is not None:
        red = reduced
        at_contacts = cached(lambda theta: model.contacts_curve(theta, grains)[1:])
        short = (
            lambda z: red.residual(at_contacts(z)[0]),
            lambda z: red.apply(np.einsum("qc,qr->cr", at_contacts(z)[1], a)),
        )
        r0, scale = full[0](starts[0]), float((y * inv_w) @ (y * inv_w))
        if abs(red.chi2(at_contacts(starts[0])[0]) - float(r0 @ r0)) <= 1e-8 * scale:
            problem = short
        else:
            reduced = None

    def run(fun: Callable[[Array], Array], jac: Callable[[Array], Array], z0: Array) -> Any:
        bounds = (model.lower, model.upper)
        return least_squares(fun, z0, jac=jac, bounds=bounds, **LSQ_OPTIONS, max_nfev=500)

    best = None
    for start in starts:
        res = run(*problem, start)
        if best is None or res.cost < best.cost:
            best = res
    assert best is not None
    if reduced is not None:
        best = run(*full, best.x)
    return best, count[0]


def _check_starts(model: FitModel, starts: Any) -> list[Array]:
    """The start points as arrays, each inside the admissible box (:class:`ParameterError`)."""
    try:
        if isinstance(starts, (str, bytes)):
            raise TypeError
        points = [np.asarray(s) for s in starts]
        if not all(real_array(z) for z in points):
            raise TypeError
        points = [z.astype(np.float64) for z in points]
    except (TypeError, ValueError, OverflowError):
        raise ParameterError(
            f"starts must be a list of start points, each {model.size} numbers (got "
            f"{given(starts)})"
        ) from None
    if not points:
        raise ParameterError(
            "starts must hold at least one start point (or be None for the model's own)"
        )
    names = ", ".join(model.internal)
    for z in points:
        if z.shape != (model.size,):
            raise ParameterError(
                f"starts: each start point must have {model.size} values ({names}) "
                f"(got shape {z.shape})"
            )
        if not (np.all(z >= model.lower) and np.all(z <= model.upper)):  # NaN fails too
            shown = "[" + ", ".join(f"{v:g}" for v in z) + "]"
            box = ", ".join(
                f"{name} in [{lo:g}, {hi:g}]"
                for name, lo, hi in zip(model.internal, model.lower, model.upper, strict=True)
            )
            raise ParameterError(
                f"starts: the start point {shown} lies outside the admissible box ({box})"
            )
    return points


def fit_curve(
    data: MeasuredCurve,
    kind: str,
    setup: FitSetup,
    starts: Sequence[Array] | None = None,
    names: Mapping[str, str] = FIT_PARAMETERS,
) -> FitResult:
    """Fit the mu-model ``kind`` (homogeneous | profile) to ``data``.

    ``starts`` are start points in the internal coordinates of the model (default
    :meth:`~mumodel.numeric.fit.model.FitModel.start_values`); the best solution is kept.
    ``evaluations`` of the result counts model evaluations (each gives values and Jacobian).
    The messages call the settings ``names[field]`` (default the library's,
    :data:`~mumodel.numeric.fit.model.FIT_PARAMETERS`; the command line passes its options).
    """
    for name, value, kind_ in (("data", data, MeasuredCurve), ("setup", setup, FitSetup)):
        if not isinstance(value, kind_):
            raise ParameterError(f"{name} must be a {kind_.__name__} (got {type(value).__name__})")
    model = make_model(kind, setup, names)
    n, p = data.size, model.size
    given = data.uncertainty is not None
    where = f"DATA {data.source}" if data.source else "the data"  # (built in Python: no file)
    if starts is not None:
        starts = _check_starts(model, starts)
    if n and not np.any(data.filled_mass > 0):
        raise DataError(
            f"{where}: every point is at filled mass 0, where the apparent mass is "
            "the overweight whatever the friction: the data cannot determine the model"
        )
    if n < p:
        raise DataError(
            f"{where} has {n} point{'s' if n != 1 else ''}; the {kind} model has "
            f"{p} parameters ({', '.join(model.names)}): at least {p} points are needed"
        )
    if not given and n == p:
        raise DataError(
            f"{where} has {n} points for {p} parameters and no uncertainty column: "
            f"at least {p + 1} points are needed to estimate the errors from the residuals"
        )
    x, y = data.filled_mass, data.apparent_mass
    w = data.uncertainty if data.uncertainty is not None else np.ones(n)
    inv_w = 1.0 / w
    grains_for(x, setup.mass, names)  # a grain mass too light for the data, named here
    # the optimiser's tolerances are absolute: it works in a power of two near the largest
    # weighted apparent mass (an exact scaling; without uncertainties, the largest apparent
    # mass), or data in ng, or uncertainties of 1e8 g, would stop it at its start
    unit = float(np.ldexp(1.0, exponent(np.max(np.abs(y) * inv_w, initial=0.0))))
    best, evaluations = _optimise(model, x, y, inv_w / unit, starts or model.start_values())
    z = best.x
    theta = model.reported_matrix() @ z
    fitted, j_rep = model.evaluate(theta, x)
    stats = summarize(model.names, theta, j_rep / w[:, None], (fitted - y) / w, given=given)
    warnings = _at_bound(model, z, best.active_mask) + list(stats.warnings)
    warnings += _too_wide(model, stats)
    if not best.success:
        warnings.append(f"the optimiser stopped without converging: {best.message}")
    notes = list(stats.notes)
    if not given:
        notes.append(
            "no uncertainty column: chi2 is the sum of squared residuals (g^2) and the "
            "covariance is scaled by the reduced chi2 (the residual variance)"
        )
    k = off_grid(x, setup.mass)
    if k:
        notes.append(
            f"{k} of {n} filled masses are not whole multiples of the grain mass "
            f"{setup.mass:g} g: evaluated by linear interpolation between contacts"
        )
    grains = grains_for(x, setup.mass)
    packing = model.packing(theta, grains)
    violations = solve(packing, "iterative").violations()
    if violations:
        raise InadmissibleError(
            f"the best fit is a packing the model cannot hold ({violations[0]}); the admissible "
            "box guarantees admissibility only for a top contact like the bulk: check "
            f"{names['top_mu']}/{names['top_alpha_deg']} and {names['overweight']}"
        )
    cx, cy, _ = model.contacts_curve(theta, grains)
    defined = all(e is not None for e in stats.stderr)
    derived = derived_quantities(model, theta, stats.covariance, defined)
    janssen = fit_janssen(x, y, data.uncertainty) if n >= 2 and not (n == 2 and not given) else None
    if janssen is None:
        notes.append("the classical Janssen fit needs at least 2 points (3 without uncertainties)")
    elif any(e is None for e in janssen.stats.stderr):
        notes.append(_janssen_undefined(janssen, x))
    return FitResult(
        model, data, theta, stats, fitted, cx, cy, derived, janssen, warnings, notes, evaluations
    )
