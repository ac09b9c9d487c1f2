"""The full 2N equilibrium system (paper eq. (3)) solved as one banded linear system.

Unknowns per configuration, in this order: ``x = (N_0, P_{0,1}, N_1, P_{1,2}, ...)``.
Rows ``2i`` and ``2i+1`` are the horizontal and vertical balances of grain ``i``:

.. math::

    N_i - \\vartheta_{i,i+1} P_{i,i+1} = \\vartheta_{i-1,i} P_{i-1,i}, \\qquad
    \\sigma_i N_i + \\theta_{i,i+1} P_{i,i+1} - \\theta_{i-1,i} P_{i-1,i} = m_i g,

with ``P_{-1,0} = P_0`` moved to the right-hand side.  The matrix has one upper and two lower
diagonals; it is assembled from the ``vartheta``/``theta`` kernels, not from the recursion.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.packing import Packing

__all__ = ["banded_system", "solve_linear"]

Array = NDArray[np.float64]


def banded_system(p: Packing, k: int, g: float = 1.0) -> tuple[Array, Array]:
    """Banded matrix ``ab`` (``solve_banded((2, 1), ...)`` layout) and right-hand side."""
    n = p.shape[1]
    vt = np.asarray(kern.vartheta(p.mu[k], p.alpha[k]))
    th = np.asarray(kern.theta(p.mu[k], p.alpha[k]))
    vt_top = float(kern.vartheta(p.top_mu[k], p.top_alpha[k]))
    th_top = float(kern.theta(p.top_mu[k], p.top_alpha[k]))
    size = 2 * n
    ab = np.zeros((4, size))
    rhs = np.zeros(size)

    def put(row: int, col: int, value: Array | float) -> None:
        ab[1 + row - col, col] = value

    rows_h = np.arange(0, size, 2)
    rows_v = rows_h + 1
    # horizontal: N_i - vt_i P_i - vt_{i-1} P_{i-1} = 0
    put(rows_h, rows_h, 1.0)  # type: ignore[arg-type]
    put(rows_h, rows_h + 1, -vt)  # type: ignore[arg-type]
    put(rows_h[1:], rows_h[1:] - 1, -vt[:-1])  # type: ignore[arg-type]
    # vertical: sigma_i N_i + th_i P_i - th_{i-1} P_{i-1} = m_i g
    put(rows_v, rows_v - 1, p.sigma[k])  # type: ignore[arg-type]
    put(rows_v, rows_v, th)  # type: ignore[arg-type]
    put(rows_v[1:], rows_v[1:] - 2, -th[:-1])  # type: ignore[arg-type]
    rhs[rows_v] = p.m[k] * g
    rhs[0] += vt_top * p.P0[k]
    rhs[1] += th_top * p.P0[k]
    return ab, rhs


REFINEMENTS = 4
"""Most steps of iterative refinement of one banded solve."""

REFINED = 1e-14
"""A refinement stops once no unknown changes by more than this fraction of itself: about
50 ulps, far below the 1e-12 to which admissibility is judged."""


def _refined(ab: Array, rhs: Array) -> Array:
    """The banded solve with iterative refinement, each unknown to its own precision.

    A banded LU solve is accurate relative to the column's largest force, so a light grain
    under a heavy one came out with the wrong sign (relative errors up to 11 in a fuzz of
    columns whose masses span 35 decades, against 50-digit mpmath).  Each step solves for
    the residual, which is formed row by row at each row's own magnitude, with the same
    factors; three steps bring those errors to 4e-14.  SciPy exposes LAPACK's banded
    factorisation (``gbtrf``/``gbtrs``) but not its refinement (``gbrfs``), hence this loop.
    """
    # scipy.linalg takes about 0.3 s to import; only this method needs it, so a numeric
    # command that solves by another method does not pay for it at start-up
    from scipy.linalg.lapack import dgbtrf, dgbtrs
    from scipy.sparse import dia_array

    work = np.zeros((6, rhs.size), order="F")  # gbtrf's layout: two more rows for fill-in
    work[2:] = ab
    lu, piv, info = dgbtrf(work, 2, 1, overwrite_ab=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"singular matrix (pivot {info})")  # named by the caller
    x, _ = dgbtrs(lu, 2, 1, rhs, piv)
    # the same band as a sparse matrix for the residual (dia's data rows are ab's: offsets
    # 1, 0, -1, -2)
    matrix = dia_array((ab, [1, 0, -1, -2]), shape=(rhs.size, rhs.size))
    for _ in range(REFINEMENTS):
        step, _ = dgbtrs(lu, 2, 1, rhs - matrix @ x, piv)
        x = x + step
        if np.all(np.abs(step) <= REFINED * np.abs(x)):  # changes at rounding level only
            break
    return np.asarray(x, dtype=np.float64)


def solve_linear(p: Packing, g: float = 1.0) -> Array:
    """Normal forces ``P_{i,i+1}`` (mass units) from the full 2N system.

    Examples
    --------
    >>> from mumodel.numeric.packing import Packing
    >>> P = solve_linear(Packing.homogeneous(grains=2, mu=0.0, sigma=0.0, alpha_deg=60))
    >>> P.round(6).tolist()
    [[20.0, 40.0]]
    """
    kk, n = p.shape
    out = np.empty((kk, n))
    for k in range(kk):
        try:
            out[k] = _refined(*banded_system(p, k, g))[1::2]
        except np.linalg.LinAlgError:
            raise _singular(p, k) from None
    return out


def _singular(p: Packing, k: int) -> ParameterError:
    """The grain whose balances cannot be solved: the system is block triangular with
    grain i's block ``[[1, -vartheta], [sigma, theta]]``, singular where ``theta + sigma
    vartheta = vartheta (eta + sigma) = 0`` (mu beyond tan(alpha) and sigma = -eta)."""
    vt = np.asarray(kern.vartheta(p.mu[k], p.alpha[k]))
    th = np.asarray(kern.theta(p.mu[k], p.alpha[k]))
    i = int(np.argmin(np.abs(th + p.sigma[k] * vt) / th))
    return ParameterError(
        f"method linear: the balances of grain {i} (configuration {k}) are singular, eta + "
        f"sigma = 0 there (mu_{{{i},{i + 1}}} = {p.mu[k, i]:g} beyond tan(alpha) and sigma_{i} "
        f"= {p.sigma[k, i]:.17g} = -eta): no force holds the grain"
    )
