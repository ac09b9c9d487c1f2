"""Four independent solvers of the per-grain equilibrium.

* ``iterative``: the first-order recursion, grain by grain (finite at ``tan alpha = mu``);
* ``closed``: the paper's eq. (4), O(N) through cumulative log-products;
* ``linear``: the full 2N force-balance system (eq. (3)) as a banded linear solve;
* ``mpmath``: eq. (4) at 50 significant digits (reference).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import ParameterError
from mumodel.numeric.packing import Packing, require_packing
from mumodel.numeric.result import ForceProfile
from mumodel.numeric.solvers.closed import solve_closed
from mumodel.numeric.solvers.iterative import solve_iterative
from mumodel.numeric.solvers.linear import solve_linear
from mumodel.numeric.solvers.reference import solve_mpmath

__all__ = ["METHODS", "solve", "solve_P"]

METHODS = ("iterative", "closed", "linear", "mpmath")


_SOLVERS: dict[str, Callable[[Packing], NDArray[np.float64]]] = {
    "iterative": solve_iterative,
    "closed": solve_closed,
    "linear": solve_linear,
    "mpmath": solve_mpmath,
}


def _solver(method: str) -> Callable[[Packing], NDArray[np.float64]]:
    name: object = method  # (from Python, anything: a list is unhashable)
    if not isinstance(name, str) or name not in _SOLVERS:
        raise ParameterError(f"method must be one of {', '.join(METHODS)} (got {method!r})")
    return _SOLVERS[method]


def solve_P(packing: Packing, method: str = "iterative") -> NDArray[np.float64]:
    """Normal forces ``P_{i,i+1}`` of shape ``(K, N)`` by ``method``."""
    return _solver(method)(require_packing(packing))


def solve(packing: Packing, method: str = "iterative") -> ForceProfile:
    """Solve ``packing`` with ``method`` (one of :data:`METHODS`).

    Examples
    --------
    >>> from mumodel.numeric.packing import Packing
    >>> p = Packing.homogeneous(grains=3, mu=0.65, sigma=0.25)
    >>> a, b = solve(p, "iterative").P, solve(p, "linear").P
    >>> bool(abs(a - b).max() < 1e-12)
    True
    """
    with np.errstate(over="ignore", invalid="ignore"):  # a force beyond the floats: below
        P = solve_P(packing, method)
    return ForceProfile.mu_model(packing, P, method).require_finite()
