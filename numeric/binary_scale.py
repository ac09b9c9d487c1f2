"""Exact rescaling by powers of two: units in which squares of forces near 1e300 or 1e-300 g
neither overflow nor underflow.

Multiplying by ``2**-k`` changes only a double's exponent, so a computation of sums,
products, quotients and square roots done in those units and scaled back gives the same bits
as in grams wherever grams do not overflow.

Examples
--------
>>> x = np.array([3e300, -1e300])
>>> k = exponent(np.max(np.abs(x)))
>>> u = np.ldexp(x, -k)
>>> bool(np.all(np.abs(u) < 1)), bool(np.array_equal(np.ldexp(u, k), x))
(True, True)
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["exponent"]


def exponent(size: Any) -> Any:
    """``k`` with ``2**(k-1) <= size < 2**k`` (elementwise; 1 where the size is 0 or not
    finite), so that ``np.ldexp(x, -k)`` lies in (-1, 1) for ``|x| <= size``."""
    s = np.asarray(size, dtype=np.float64)
    return np.frexp(np.where(np.isfinite(s) & (s > 0), s, 1.0))[1]
