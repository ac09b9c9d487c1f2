"""Janssen coefficient k_J and the saturation length, vectorised (generated kernels).

Two variants are always reported side by side:

* ``kJ_paper``: the paper's eq. (9), from comparing its lambda (a length in the effective
  height) with the slab Janssen length ``d/(2 mu_w k_J)``;
* ``kJ_depth``: from comparing the decay length in real depth ``lambda_h`` instead.

Both need ``0 < mu < tan(alpha)`` (so ``eta > 0``) and ``0 < mu_w < eta``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import ParameterError, finite_real, given, real_array, shown
from mumodel.numeric.frozen import freeze_arrays, restore_frozen, short_repr
from mumodel.numeric.limits import KJ_POINTS_MAX, PARAMETERS, check_kj_range
from mumodel.numeric.packing import NEAR_SINGULAR, check_angles

__all__ = ["KJ_ROUNDING", "KjCurve", "check_kj_domain", "kj_curve"]

Array = NDArray[np.float64]


KJ_ROUNDING = 3e-10
"""The relative rounding error of k_J at the edges of the accepted band (the largest over
random angles and mu_w against 60-digit SymPy: 2.6e-10 at mu_w = eta (1 - NEAR_SINGULAR),
1.6e-10 at mu = tan(alpha) (1 - NEAR_SINGULAR)); inside, it is smaller."""


def check_kj_domain(
    mu: Array, mu_w: Array, alpha: float, names: Mapping[str, str] = PARAMETERS
) -> None:
    """Raise :class:`ParameterError` where k_J is undefined; the messages name ``names["mu"]``
    and ``names["mu_w"]`` (the parameters by default, the options on the command line)."""
    nm, nw = names["mu"], names["mu_w"]
    check_angles("alpha", alpha)
    for name, arr in ((nm, mu), (nw, mu_w)):
        if not np.all(np.isfinite(arr)):
            raise ParameterError(f"{name} must be finite numbers (got NaN or infinity)")
    tan_a = math.tan(alpha)
    if np.any(mu < 0) or np.any(mu >= tan_a):
        bad = float(mu[(mu < 0) | (mu >= tan_a)][0])
        raise ParameterError(
            f"{nm} must lie in [0, tan(alpha)) = [0, {shown(tan_a)}) for k_J (got {shown(bad)})"
        )
    # vartheta = sin(alpha) - mu cos(alpha) = cos(alpha) (tan(alpha) - mu) carries a rounding
    # error of about eps sin(alpha): relative to sin(alpha) it must stay above NEAR_SINGULAR,
    # i.e. mu <= tan(alpha) (1 - NEAR_SINGULAR) (a small angle alone costs no digits)
    near = mu > tan_a * (1 - NEAR_SINGULAR)
    if np.any(near):
        j = int(np.argmax(near))
        raise ParameterError(
            f"{nm} must lie in [0, tan(alpha) (1 - {NEAR_SINGULAR:g})] = [0, "
            f"{shown(tan_a * (1 - NEAR_SINGULAR))}] for k_J (got {shown(float(mu[j]))}): nearer "
            f"tan(alpha) vartheta = sin(alpha) - mu cos(alpha) is so small that rounding would "
            f"cost k_J more than {KJ_ROUNDING:g} of its value"
        )
    if np.any(mu_w <= 0):
        raise ParameterError(f"{nw} must be > 0 for k_J (got {shown(float(mu_w[mu_w <= 0][0]))})")
    with np.errstate(over="ignore", divide="ignore"):  # eta = inf for alpha ~ 1e-322 rad:
        eta = np.asarray(kern.eta(mu, alpha))  # check_kj_range names that case
    # eta carries rounding error (tan 45 degrees is 0.9999999999999999): a mu_w within a few
    # units in the last place of it may be eta itself, where k_J is infinite, and nearer than
    # NEAR_SINGULAR the logarithm magnifies that rounding by 1/(1 - mu_w/eta)
    reach = 1 - NEAR_SINGULAR
    for j, e in enumerate(eta):
        if np.any(mu_w >= e * reach):
            bound = shown(float(e * reach))
            raise ParameterError(
                f"{nw} must lie in (0, eta (1 - {NEAR_SINGULAR:g})) = (0, {bound}) for mu "
                f"= {mu[j]:g} (got {shown(float(mu_w[mu_w >= e * reach][0]))}): k_J takes "
                "ln((eta+mu_w)/(eta-mu_w)), whose rounding nearer eta would cost more than "
                f"{KJ_ROUNDING:g} of it"
            )


@dataclass(frozen=True, eq=False)  # arrays: identity, not an ambiguous ==
class KjCurve:
    """k_J against mu_w for several mu (rows: mu, columns: mu_w)."""

    mu: Array
    mu_w: Array
    alpha: float
    kJ_paper: Array
    kJ_depth: Array
    lambda_paper: Array
    """Eq. (6) in units of the chute width d (a length in the effective height)."""
    lambda_depth: Array
    """Decay length in real depth, in units of d."""

    __repr__ = short_repr
    __setstate__ = restore_frozen

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def rows(self) -> list[dict[str, float]]:
        """Flat records ``{mu, mu_w, kJ_paper, kJ_depth}``."""
        out = []
        for j, u in enumerate(self.mu):
            for q, w in enumerate(self.mu_w):
                out.append(
                    {
                        "mu": float(u),
                        "mu_w": float(w),
                        "kJ_paper": float(self.kJ_paper[j, q]),
                        "kJ_depth": float(self.kJ_depth[j, q]),
                        "lambda_paper_over_d": float(self.lambda_paper[j, q]),
                        "lambda_depth_over_d": float(self.lambda_depth[j, q]),
                    }
                )
        return out


def kj_curve(
    mu: Sequence[float] | ArrayLike, mu_w: ArrayLike, alpha: float = math.pi / 4
) -> KjCurve:
    """k_J and lambda/d for every pair of ``mu`` and ``mu_w`` (``alpha`` in radians).

    ``lambda_paper = d/(2 mu_w kJ_paper)`` and ``lambda_depth = d/(2 mu_w kJ_depth)`` by
    construction.

    Examples
    --------
    >>> c = kj_curve([0.65], [0.25])
    >>> round(float(c.kJ_paper[0, 0]), 4), round(float(c.kJ_depth[0, 0]), 4)
    (0.6298, 0.5126)
    """
    arrays = []
    for name, value in (("mu", mu), ("mu_w", mu_w)):
        try:
            raw = np.asarray(value)
            if not real_array(raw) or raw.ndim > 1:
                raise TypeError
            # a copy: the curve keeps its own values whatever the caller does to its array
            arrays.append(np.atleast_1d(np.array(raw, dtype=np.float64)))
        except (TypeError, ValueError, OverflowError):
            raise ParameterError(
                f"{name} must be a number or a one-dimensional list of numbers (got {given(value)})"
            ) from None
    mu_a, w_a = arrays
    if mu_a.size * w_a.size > KJ_POINTS_MAX:
        raise ParameterError(
            f"mu and mu_w give {mu_a.size * w_a.size} pairs; at most {KJ_POINTS_MAX} (memory cap)"
        )
    alpha = finite_real("alpha", alpha)
    check_kj_domain(mu_a, w_a, alpha)
    check_kj_range(mu_a, w_a, alpha)  # k_J and both lengths finite (none came out infinite)
    u, w = mu_a[:, None], w_a[None, :]
    return KjCurve(
        mu_a,
        w_a,
        alpha,
        np.asarray(kern.kJ_paper(u, w, alpha), dtype=np.float64),
        np.asarray(kern.kJ_depth(u, w, alpha), dtype=np.float64),
        np.asarray(kern.lambda_paper(u, w, alpha, 1.0), dtype=np.float64),
        np.asarray(kern.lambda_depth(u, w, alpha, 1.0), dtype=np.float64),
    )
