"""Many data points on few contacts: the least-squares problem reduced to one row per contact.

Every model value at a data point interpolates two contact values ``y``: the weighted residuals
are ``r = M y - d/u`` with a sparse ``M`` (``(1 - w_k)/u_k`` at ``lo_k``, ``w_k/u_k`` at
``lo_k + 1``).  So ``chi2(y) = y^T N y - 2 b^T y + c`` with ``N = M^T M`` tridiagonal (over
the contacts the data touch), ``b = M^T d/u`` and ``c = |d/u|^2``.  With the banded Cholesky
factor ``N = U^T U`` (``scipy.linalg.cholesky_banded``) and ``U^T z = b``,

.. math:: \\chi^2(y) = |U y - z|^2 + (c - |z|^2),

a least-squares problem with one residual per touched contact, whose gradient ``J^T r`` and
Gauss-Newton matrix ``J^T J`` are those of the full problem at every ``y``: the optimiser
takes the same steps at a cost per step of the contacts, not of the data points.  The fit
reports its statistics from the full residuals at the solution; this module only shortens the
way there.

Examples
--------
>>> lo = np.array([0, 0, 1, 1, 1]); w = np.array([0.0, 0.5, 0.0, 0.25, 1.0])
>>> inv_u = np.ones(5); d = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
>>> red = reduce_points(lo, w, inv_u, d, 3)
>>> y = np.array([1.0, 3.0, 5.0])
>>> full = (1 - w) * y[lo] + w * y[lo + 1] - d
>>> bool(np.isclose(red.chi2(y), full @ full))
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import LinAlgError, cholesky_banded, solve_banded

__all__ = ["Reduced", "reduce_points"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Reduced:
    """The reduced problem: ``residual(y) = U y[index] - z``, ``chi2 = |residual|^2 + const``.

    Attributes
    ----------
    index : ndarray of int
        The contacts (indices into the contact values) that some data point depends on.
    factor : ndarray (2, T)
        ``U`` in ``scipy.linalg``'s upper banded form (row 0: superdiagonal, row 1: diagonal).
    z : ndarray (T,)
        ``U^{-T} b``.
    const : float
        ``c - |z|^2``: the part of chi-square no parameter changes.
    """

    index: NDArray[np.intp]
    factor: Array
    z: Array
    const: float

    def apply(self, values: Array) -> Array:
        """``U values[index]`` for ``values`` of shape ``(contacts,)`` or ``(contacts, Q)``."""
        v = values[self.index]
        diag, sup = self.factor[1], self.factor[0]
        out = (diag * v.T).T
        out[:-1] += (sup[1:] * v[1:].T).T
        return np.asarray(out, dtype=np.float64)

    def residual(self, y: Array) -> Array:
        """The reduced residuals at the contact values ``y``."""
        return self.apply(y) - self.z

    def chi2(self, y: Array) -> float:
        """Chi-square of the full problem at ``y``."""
        r = self.residual(y)
        return float(r @ r) + self.const


def reduce_points(lo: NDArray[np.intp], w: Array, inv_u: Array, d: Array, contacts: int) -> (
    Reduced | None
):  # fmt: skip
    """The reduced problem of data ``d`` (weights ``inv_u``) interpolated at ``(lo, w)`` over
    ``contacts`` contact values, or ``None`` when ``N`` is not positive definite (some
    combination of contact values no data point sees)."""
    a, b = (1.0 - w) * inv_u, w * inv_u
    dw = d * inv_u
    diag = np.bincount(lo, a * a, contacts) + np.bincount(lo + 1, b * b, contacts)
    off = np.bincount(lo, a * b, contacts)  # N[j, j+1]
    rhs = np.bincount(lo, a * dw, contacts) + np.bincount(lo + 1, b * dw, contacts)
    index = np.flatnonzero(diag > 0)
    if index.size == 0:
        return None
    adjacent = np.diff(index) == 1
    band = np.zeros((2, index.size))
    band[1] = diag[index]
    band[0, 1:] = np.where(adjacent, off[index[:-1]], 0.0)
    try:
        factor = cholesky_banded(band, lower=False)
    except LinAlgError:
        return None
    lower = np.zeros((2, index.size))  # U^T in lower banded form
    lower[0] = factor[1]
    lower[1, :-1] = factor[0, 1:]
    z = solve_banded((1, 0), lower, rhs[index])
    return Reduced(index, factor, np.asarray(z, dtype=np.float64), float(dw @ dw - z @ z))
