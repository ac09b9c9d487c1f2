"""The range of one parameter (:class:`Interval`): its bounds, open or closed ends, unit, and
the one-line error naming the parameter when a value lies outside."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import ParameterError, shown

__all__ = ["Interval"]


def _as_float(value: object) -> float:
    """``float(value)``, with an integer too large for a float taken as the infinity of its sign
    (so that it lies outside every finite interval instead of raising OverflowError)."""
    try:
        return float(value)  # type: ignore[arg-type]
    except OverflowError:
        if isinstance(value, (int, np.integer)):
            return math.inf if int(value) > 0 else -math.inf
        raise


@dataclass(frozen=True)
class Interval:
    """The range of one parameter: bounds, which ends are open, unit, integer or not.

    Examples
    --------
    >>> from mumodel.numeric.limits import RANGES
    >>> alpha = RANGES["solve"]["alpha"]
    >>> str(alpha), 45.0 in alpha, 90.0 in alpha
    ('[1e-300, 90) degrees', True, False)
    >>> alpha.check("alpha_deg", 95)
    Traceback (most recent call last):
    ...
    mumodel.numeric.errors.ParameterError: alpha_deg must lie in [1e-300, 90) degrees (got 95)
    """

    lo: float
    hi: float
    lo_open: bool = False
    hi_open: bool = False
    unit: str = ""
    integer: bool = False

    def __str__(self) -> str:
        if self.integer:
            return f"{int(self.lo)} to {int(self.hi)}"
        left, right = "(" if self.lo_open else "[", ")" if self.hi_open else "]"
        text = f"{left}{self.lo:g}, {self.hi:g}{right}"
        return f"{text} {self.unit}" if self.unit else text

    def __contains__(self, value: object) -> bool:
        if isinstance(value, (bool, np.bool_, str, bytes)):
            return False  # float("10") would take a string for the number it spells
        try:
            x = _as_float(value)
        except (TypeError, ValueError):
            return False
        if self.integer and not (math.isfinite(x) and x == math.floor(x)):
            return False  # 2.5 workers
        # plain comparisons: a data file checks a million values one by one, and an array of
        # one for each (first_outside) took five times as long
        low = x > self.lo if self.lo_open else x >= self.lo
        high = x < self.hi if self.hi_open else x <= self.hi
        return low and high  # False for NaN

    def first_outside(self, values: NDArray[np.float64]) -> int | None:
        """Index of the first of ``values`` outside the interval (NaN included), or ``None``."""
        low = values > self.lo if self.lo_open else values >= self.lo
        high = values < self.hi if self.hi_open else values <= self.hi
        bad = np.flatnonzero(~(low & high))
        return int(bad[0]) if bad.size else None

    def check(self, name: str, value: object, where: str = "") -> float:
        """``value`` as a float if it lies in the interval, else a :class:`ParameterError`
        naming ``name`` (and ``where``, e.g. the grain)."""
        if value not in self:
            got = shown(value)
            raise ParameterError(f"{name} must lie in {self} (got {got}{where})")
        return _as_float(value)
