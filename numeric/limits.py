"""Where the computations stay finite, and the size caps that keep memory bounded.

Every numeric command-line option has a documented range (README, "Ranges and caps") built
from these constants, and the ranges are checked before any work.  They come from two
sources:

* **Finite arithmetic.** Every force a command reports (P, N = vartheta P + ..., the vertical
  load theta P, the friction mu P, the moment residual) must stay below :data:`FORCE_MAX`.
  Eq. (3) is linear in the overweight and the masses,
  ``P_i = P_0 G_i + sum_k s_k G_i/G_k`` with the gains ``g_k`` and sources ``s_k`` of the
  recursion and ``G_i = prod_{k<=i} g_k``, so :func:`check_force_range` bounds the largest
  force from the gains in logarithms (no overflow is possible while it does so) and names the
  option whose share is too large: ``--overweight``, ``--mass`` or, when the chain itself
  amplifies beyond the double range, ``--grains``.  Friction coefficients are capped at
  :data:`COEFF_MAX`, so that products of two coefficients with a force stay finite.
* **Memory.** Sizes are capped so that the peak resident memory stays below about 1 GiB
  (checked under ``resource.setrlimit`` in the tests): :data:`SOLVE_GRAINS_MAX` grains for
  ``solve`` (measured peak 0.37 GiB with the recursion, 0.6 GiB with the linear system, for
  the packing, the forces and the streamed output), :data:`KJ_POINTS_MAX` (mu, mu_w) pairs
  for ``kj`` (0.18 GiB).

Examples
--------
>>> from mumodel.numeric.packing import Packing
>>> check_force_range(Packing.homogeneous(grains=50, mu=0.65, sigma=0.25, P0=80.8))
>>> check_force_range(  # doctest: +ELLIPSIS
...     Packing.homogeneous(grains=50, mu=0.65, sigma=0.25, P0=1.7e308)
... )
Traceback (most recent call last):
...
mumodel.numeric.errors.ParameterError: --overweight must lie in [0, 1.11e+299] for these ...
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.packing import Packing
from mumodel.numeric.solvers.iterative import recursion_coefficients

__all__ = [
    "CHAIN_LOG_MAX",
    "COEFF_MAX",
    "FORCE_MAX",
    "KJ_POINTS_MAX",
    "PAPER_MAX_BYTES",
    "SOLVE_GRAINS_MAX",
    "ChainRangeError",
    "check_force_range",
    "check_kj_range",
    "check_profile",
]

Array = NDArray[np.float64]

FORCE_MAX = 1e300
"""Largest force (g) any command computes: 1e8 below the largest double, room for sums."""

COEFF_MAX = 1e6
"""Largest friction coefficient (mu, sigma, top mu, and every mu of a profile)."""

SOLVE_GRAINS_MAX = 2_000_000
"""Most grains of ``mumodel solve`` (peak memory 0.6 GiB at the cap, linear method)."""

KJ_POINTS_MAX = 2_000_000
"""Most (mu, mu_w) pairs of ``mumodel kj`` (peak memory 0.18 GiB at the cap)."""

PAPER_MAX_BYTES = 1 << 20
"""Largest ``--paper`` file (1 MiB; the paper is about 30 KiB): read in one pass, never more."""

CHAIN_LOG_MAX = 345.0
"""Largest log of the chain's gain product (about 1e150): beyond it ``--grains`` is named."""


class ChainRangeError(ParameterError):
    """The chain itself amplifies beyond the double range within :attr:`grains` grains."""

    def __init__(self, message: str, grains: int) -> None:
        super().__init__(message)
        self.grains = grains


_NAMES = {"overweight": "--overweight", "mass": "--mass", "grains": "--grains"}


def check_profile(mu0: float, b: float, c: float, grains: int, names: Mapping[str, str]) -> None:
    """Refuse a profile ``mu0 + b exp(-c i)`` that leaves ``[0, COEFF_MAX]`` at some contact.

    The message names the option (``names["b"]``, ``names["c"]``) and the contact.

    Examples
    --------
    >>> names = {"b": "--mu-b", "c": "--mu-c", "mu": "--mu"}
    >>> check_profile(0.65, -1.0, 0.0, 50, names)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    mumodel.numeric.errors.ParameterError: --mu-b = -1 makes mu_{0,1} = ... = -0.35 < 0 at ...
    """
    if b == 0:
        return
    nb, nc, nm = names["b"], names["c"], names["mu"]
    last = max(grains - 1, 0)
    # exponent -c i over i = 0 .. last; its extremes sit at the ends
    expo_max = max(0.0, -c * last)
    if math.log(abs(b)) + expo_max > math.log(2 * COEFF_MAX):
        # only c < 0 gets here (|b| <= COEFF_MAX): bound c so |b| exp(-c last) <= 2 COEFF_MAX
        bound = (math.log(abs(b)) - math.log(2 * COEFF_MAX)) / max(last, 1)
        raise ParameterError(
            f"{nc} must be >= {bound:.6g} for {grains} grains with {nb} = {b:g} (got {c:g}): "
            f"mu = {nm} + {nb} exp(-({nc}) i) must stay below {COEFF_MAX:g}"
        )
    i = np.arange(grains, dtype=np.float64)
    values = mu0 + b * np.exp(-c * i)
    low = np.flatnonzero(values < 0)
    if low.size:
        k = int(low[0])
        bound = -mu0 * math.exp(c * (0 if c >= 0 else last))
        raise ParameterError(
            f"{nb} = {b:g} makes mu_{{{k},{k + 1}}} = {nm} + {nb} exp(-({nc}) {k}) = "
            f"{values[k]:.6g} < 0 at contact ({k},{k + 1}); here {nb} must be >= {bound:.6g}"
        )
    high = np.flatnonzero(values > COEFF_MAX)
    if high.size:
        k = int(high[0])
        raise ParameterError(
            f"{nb} = {b:g} makes mu_{{{k},{k + 1}}} = {values[k]:.6g} > {COEFF_MAX:g} at "
            f"contact ({k},{k + 1})"
        )


def _log_abs(x: Array, floor: float = 1e-300) -> Array:
    return np.log(np.maximum(np.abs(x), floor))


def check_force_range(p: Packing, names: Mapping[str, str] | None = None) -> None:
    """Refuse parameters whose largest force would exceed :data:`FORCE_MAX` (module docstring).

    Works on the recursion's gains and sources in logarithms, before any solve.  Only the
    first configuration is checked when all share their parameters; otherwise every row.
    """
    nm = {**_NAMES, **(names or {})}
    source, gain = recursion_coefficients(p)
    bad = ~(np.isfinite(source) & np.isfinite(gain))
    if np.any(bad):
        k, i = (int(v) for v in np.argwhere(bad)[0])
        raise ParameterError(
            f"the vertical balance of grain {i} is singular (theta + sigma vartheta = 0 at "
            f"contact ({i},{i + 1}), configuration {k}): change --sigma or --mu"
        )
    # scale of every reported force relative to P: N, theta P, mu P, sigma N, moments
    coeff = max(float(np.max(p.mu)), float(np.max(p.top_mu)), 1.0)
    scale = 4.0 * coeff * (1.0 + float(np.max(p.sigma)))
    budget = math.log(FORCE_MAX / scale)
    with np.errstate(over="ignore", under="ignore"):
        cg = np.cumsum(_log_abs(gain), axis=1)
        ls = _log_abs(source, 1e-320)
        lm = cg + np.logaddexp.accumulate(ls - cg, axis=1)
    chain = float(np.max(cg))
    mass_part = float(np.max(lm))
    p0 = float(np.max(p.P0))
    over_part = math.log(p0) + chain if p0 > 0 else -math.inf
    if np.logaddexp(mass_part, over_part) <= budget:
        return
    half = budget - math.log(2.0)
    if chain > CHAIN_LOG_MAX:
        row = np.max(cg, axis=0)
        n_ok = int(np.argmax(row > CHAIN_LOG_MAX))
        raise ChainRangeError(
            f"{nm['grains']} must be <= {max(n_ok, 1)} for these friction and angle values "
            f"(got {p.shape[1]}): the chain multiplies forces by more than e^{CHAIN_LOG_MAX:g}",
            max(n_ok, 1),
        )
    if over_part > half:
        bound = math.exp(half - chain)
        raise ParameterError(
            f"{nm['overweight']} must lie in [0, {bound:.3g}] for these parameters (got "
            f"{p0:g}): every force must stay below {FORCE_MAX:g} g"
        )
    m = float(np.max(p.m))
    bound = m * math.exp(half - mass_part)
    raise ParameterError(
        f"{nm['mass']} must lie in (0, {bound:.3g}] for these parameters (got {m:g}): every "
        f"force must stay below {FORCE_MAX:g} g"
    )


def check_kj_range(mu: Array, mu_w: Array, alpha: float) -> None:
    """Refuse (mu, mu_w) where k_J or a Janssen length leaves the double range.

    Needs ``0 <= mu < tan(alpha)`` with ``vartheta = sin(alpha) - mu cos(alpha) > 0`` after
    rounding, and ``mu_w >= max(eta/zeta, 1/(vartheta zeta))/(2 FORCE_MAX)`` (and
    ``mu_w >= 1e-290 eta``), so that both lengths ``d/(2 mu_w k_J)`` stay below
    ``FORCE_MAX d``: ``k_J,depth >= zeta/eta`` and ``k_J,paper >= vartheta zeta``, because
    ``atanh(x) >= x``.
    """
    vt = np.asarray(kern.vartheta(mu, alpha))
    eta = np.asarray(kern.eta(mu, alpha))
    ok = (vt > 0) & np.isfinite(eta) & (eta > 0)
    if not np.all(ok):
        bad = float(mu[~ok][0])
        raise ParameterError(
            f"--mu = {bad!r} is tan(alpha) = {math.tan(alpha)!r} to rounding: vartheta = "
            "sin(alpha) - mu cos(alpha) must be > 0"
        )
    zeta = float(kern.zeta(alpha))
    low = np.maximum(np.maximum(eta / zeta, 1.0 / (vt * zeta)) / (2 * FORCE_MAX), 1e-290 * eta)
    for j in range(mu.size):
        small = mu_w < low[j]
        if np.any(small):
            raise ParameterError(
                f"--mu-w must be >= {low[j]:.3g} at mu = {mu[j]:g} (got "
                f"{float(mu_w[small][0]):g}): the Janssen lengths d/(2 mu_w k_J) must stay "
                f"below {FORCE_MAX:g} d"
            )
