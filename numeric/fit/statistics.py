"""Covariance, standard errors and identifiability of a least-squares solution.

For weighted residuals ``r_k = (model_k - data_k)/u_k`` with Jacobian ``J`` at the solution,
the linearised covariance is ``C = (J^T J)^{-1}``.  It is *absolute* when the ``u_k`` are the
measured standard deviations (``uncertainty`` = "given").  Without them ``u_k = 1`` and ``C``
is scaled by the reduced chi-square ``chi2/dof`` -- the residual variance -- ("estimated from
residuals"), which assumes that the model is right and the errors equal and independent.

``C`` is computed from the singular values of ``J`` with its columns scaled to unit length,
so the condition number that decides identifiability does not depend on the parameters'
units.

Examples
--------
>>> J = np.array([[1.0, 0.0], [0.0, 2.0], [1.0, 1.0]])
>>> u = summarize(("a", "b"), np.array([1.0, 2.0]), J, np.zeros(3), given=True)
>>> [round(s, 4) for s in u.stderr]  # J^T J = [[2, 1], [1, 5]]: sqrt(5/9), sqrt(2/9)
[0.7454, 0.4714]
>>> u.kind, u.dof
('given', 1)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.special import chdtrc  # the chi-square survival function

from mumodel.numeric.frozen import FrozenArrays

__all__ = [
    "CHI2_PROBABILITY_MIN",
    "CONDITION_LIMIT",
    "CORRELATION_LIMIT",
    "LSQ_OPTIONS",
    "Uncertainty",
    "summarize",
]

Array = NDArray[np.float64]

CONDITION_LIMIT = 1e4
"""Condition number of the column-scaled Jacobian above which the covariance is called
near-singular: some unit combination of the parameters then has a variance 10^8 times that
of the best-determined one (for two parameters: a correlation beyond 1 - 2e-8), i.e. the
data constrain it hardly at all."""

LSQ_OPTIONS: dict[str, object] = {
    "method": "trf",
    "x_scale": "jac",
    "ftol": 1e-12,
    "xtol": 1e-12,
    "gtol": 1e-12,
}
"""Settings of every ``scipy.optimize.least_squares`` call (the mu-model and the Janssen fit):
bounded trust-region reflective, scaled by the Jacobian, tight tolerances."""

CORRELATION_LIMIT = 0.99
"""Absolute correlation above which a note says that two parameters are strongly correlated (their
standard errors are then mostly those of one combination)."""

CHI2_PROBABILITY_MIN = 1e-6
"""With an uncertainty column: the probability of a chi-square at least as large as the fit's
(for its degrees of freedom, were the model right and the uncertainties Gaussian) below which
a warning says that the model does not describe the data within their uncertainties (the
standard errors, from the curvature at the best fit, then say nothing about the model)."""

KINDS = {True: "given", False: "estimated from residuals"}


@dataclass(frozen=True)
class Uncertainty(FrozenArrays):
    """Statistics of a fit.

    Attributes
    ----------
    names : tuple of str
        Parameters, in order.
    values : ndarray (p,)
        Best-fit values.
    covariance : ndarray (p, p)
        Linearised covariance (absolute or scaled, see ``kind``).
    stderr : list of float or None
        ``sqrt(diag(covariance))``; ``None`` where undefined.
    correlation : ndarray (p, p)
    chi2 : float
        Sum of squared weighted residuals (with unit weights: the sum of squares in g^2).
    dof : int
        Points minus parameters.
    kind : str
        ``given`` or ``estimated from residuals``.
    condition : float
        Condition number of the column-scaled Jacobian.
    warnings : list of str
        Identifiability warnings (a parameter the model does not depend on, a near-singular
        covariance).
    notes : list of str
        Strong correlations (not a warning: correlated parameters may still be determined).
    """

    names: tuple[str, ...]
    values: Array
    covariance: Array
    stderr: list[float | None]
    correlation: Array
    chi2: float
    dof: int
    kind: str
    condition: float
    warnings: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def reduced_chi2(self) -> float | None:
        """``chi2/dof`` (``None`` for ``dof = 0``)."""
        return self.chi2 / self.dof if self.dof > 0 else None


def summarize(
    names: Sequence[str],
    values: Array,
    jac: Array,
    residuals: Array,
    *,
    given: bool,
) -> Uncertainty:
    """Covariance and diagnostics from the weighted Jacobian ``jac`` (n, p) and residuals."""
    n, p = jac.shape
    chi2 = float(residuals @ residuals)
    dof = n - p
    norms = np.linalg.norm(jac, axis=0)
    scale = np.where(norms > 0, norms, 1.0)
    _, s, vt = np.linalg.svd(jac / scale, full_matrices=False)
    warnings: list[str] = []
    smax = float(s.max()) if s.size else 0.0
    cutoff = smax * 1e-13
    rank = int(np.count_nonzero(s > cutoff))
    condition = math.inf if rank < p or smax == 0 else smax / float(s.min())
    inv = np.where(s > cutoff, 1.0 / np.where(s > cutoff, s, 1.0) ** 2, 0.0)
    unscaled = (vt.T * inv) @ vt / np.outer(scale, scale)
    cov = unscaled if given else unscaled * (chi2 / dof if dof > 0 else math.nan)
    notes: list[str] = []
    if not given and dof > 0 and chi2 == 0:
        notes.append(
            "the residuals are all zero (chi2 = 0): the data lie exactly on the model, so the "
            "errors scaled by the residual variance are 0 -- give an uncertainty column for "
            "errors from the measurement"
        )
    if given and dof > 0:
        probability = float(chdtrc(dof, chi2))
        if probability < CHI2_PROBABILITY_MIN:
            warnings.append(
                f"the model does not describe these data within their uncertainties: chi2 "
                f"{chi2:.6g} for {dof} degrees of freedom (reduced {chi2 / dof:.6g}; a larger "
                f"chi2 has probability {probability:.3g} under the model, limit "
                f"{CHI2_PROBABILITY_MIN:g}): the standard errors say nothing about the model"
            )
    zero = [names[j] for j in range(p) if norms[j] == 0]
    for name in zero:
        warnings.append(
            f"{name} is not identifiable: the model does not depend on it at the fit (zero "
            "column of the Jacobian)"
        )
    if condition > CONDITION_LIMIT:
        weak = vt[-1]
        involved = [names[j] for j in range(p) if abs(weak[j]) > 0.3]
        warnings.append(
            "near-singular covariance (condition number "
            + ("infinite" if math.isinf(condition) else f"{condition:.3g}")
            + f" of the scaled Jacobian, limit {CONDITION_LIMIT:g}): the combination of "
            + ", ".join(involved)
            + " is not identifiable from these data; their standard errors are not reliable"
        )
    diag = np.diag(cov)
    stderr: list[float | None] = [
        float(math.sqrt(v)) if math.isfinite(v) and v >= 0 and rank == p else None for v in diag
    ]
    # correlations do not depend on the scale of the covariance: from the unscaled one, so
    # they stay defined when the residual variance is 0
    base = np.diag(unscaled)
    with np.errstate(invalid="ignore", divide="ignore"):
        sd = np.sqrt(np.where(base > 0, base, np.nan))
        corr = unscaled / np.outer(sd, sd)
    corr = np.where(np.isfinite(corr), np.clip(corr, -1.0, 1.0), np.nan)
    np.fill_diagonal(corr, 1.0)
    notes += [
        f"{names[a]} and {names[b]} are strongly correlated ({corr[a, b]:+.4f})"
        for a in range(p)
        for b in range(a + 1, p)
        if abs(corr[a, b]) > CORRELATION_LIMIT
    ]
    return Uncertainty(
        tuple(names),
        np.array(values, dtype=np.float64),  # a copy: the fit's values are read-only
        cov,
        stderr,
        corr,
        chi2,
        dof,
        KINDS[given],
        condition,
        warnings,
        notes,
    )
