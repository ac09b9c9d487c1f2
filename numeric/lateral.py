"""Classical lateral-pressure ratios, for comparison with the mu-model's k_J.

All three take a friction angle ``phi = arctan(mu)``, where ``mu`` is the grain-grain
(internal) friction coefficient -- in the mu-model, the bulk contact friction ``mu`` (``mu0``
of a profile).  None depends on the wall friction ``mu_w`` or on the packing angle
``alpha``; the mu-model's k_J depends on both.  The condition of the comparison: the
classical formulas take the macroscopic angle of internal friction of the bulk material
(from shear tests), in general not arctan of a contact's coefficient, and the mu-model's
``mu`` is a mobilised value within Coulomb's bound; the forms are set side by side at
``phi = arctan(mu)``, the angles are not identified.  With
``sin(arctan mu) = mu/sqrt(1 + mu^2)``:

* :func:`jaky_k0`: at-rest ratio ``K0 = 1 - sin(phi)`` (J. Jaky, "The coefficient of earth
  pressure at rest", J. Soc. Hungarian Architects and Engineers 78, 355, 1944);
* :func:`rankine_ka`: active ratio ``Ka = (1 - sin(phi))/(1 + sin(phi)) = tan^2(pi/4 - phi/2)``
  (W. J. M. Rankine, Phil. Trans. R. Soc. 147, 9, 1857);
* :func:`en1991_4_k`: the silo-design lateral pressure ratio ``K = 1.1 (1 - sin(phi))`` of
  EN 1991-4:2006 (Eurocode 1, part 4: silos and tanks), its estimate of the mean ratio from
  the mean angle of internal friction when ``K`` is not measured; the factor 1.1 accounts
  for the difference between Jaky's ``K0`` and ratios measured on confined samples.

Examples
--------
>>> [round(float(f(0.75)), 6) for f in (jaky_k0, rankine_ka, en1991_4_k)]  # sin(phi) = 3/5
[0.4, 0.25, 0.44]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mumodel.numeric.errors import ParameterError, given, real_array

__all__ = ["SOURCES", "en1991_4_k", "friction_angle_deg", "jaky_k0", "rankine_ka"]

Array = NDArray[np.float64]

SOURCES = {
    "K0_jaky": "Jaky (1944): K0 = 1 - sin(phi), at rest",
    "Ka_rankine": "Rankine (1857): Ka = (1 - sin(phi))/(1 + sin(phi)), active",
    "K_en1991_4": "EN 1991-4:2006 (Eurocode 1, silos): K = 1.1 (1 - sin(phi)), design estimate",
}
"""Column name -> where the ratio comes from (``phi = arctan(mu)``, ``mu`` internal)."""


def _friction(mu: ArrayLike) -> Array:
    """``mu`` as finite floats >= 0 (never bools or strings), or a one-line error."""
    try:
        raw = np.asarray(mu)
        m = np.asarray(raw, dtype=np.float64) if real_array(raw) else None
    except (TypeError, ValueError, OverflowError):
        m = None
    if m is None or not np.all(np.isfinite(m)) or np.any(m < 0):
        raise ParameterError(
            f"mu must be finite numbers >= 0 for the classical ratios (got {given(mu)})"
        )
    return m


def _parts(mu: ArrayLike) -> tuple[Array, Array]:
    """``(h, h + mu)`` with ``h = sqrt(1 + mu^2)``: ``1 - sin(phi) = 1/(h (h + mu))`` and
    ``1 + sin(phi) = (h + mu)/h`` without overflow (``hypot``) or cancellation (``1 - mu/h``
    loses every digit from ``mu`` about 1e8: the ratios came out 0, and 1 beyond 1e154)."""
    m = _friction(mu)
    h = np.hypot(1.0, m)
    return h, h + m


def friction_angle_deg(mu: ArrayLike) -> Array:
    """``phi = arctan(mu)`` in degrees."""
    return np.asarray(np.degrees(np.arctan(_friction(mu))), dtype=np.float64)


def jaky_k0(mu: ArrayLike) -> Array:
    """Jaky's at-rest ratio ``1 - sin(arctan mu)``.

    Examples
    --------
    >>> round(float(jaky_k0(1e10)) * 1e20, 12)  # 1/(2 mu^2): no digit lost to 1 - sin(phi)
    0.5
    """
    h, s = _parts(mu)
    return np.asarray(1.0 / h / s, dtype=np.float64)  # (h s overflows from mu ~ 1e154)


def rankine_ka(mu: ArrayLike) -> Array:
    """Rankine's active ratio ``(1 - sin phi)/(1 + sin phi) = 1/(h + mu)^2``,
    ``phi = arctan mu``."""
    _, s = _parts(mu)
    return np.asarray(1.0 / s / s, dtype=np.float64)


def en1991_4_k(mu: ArrayLike) -> Array:
    """EN 1991-4's ``K = 1.1 (1 - sin phi)``, ``phi = arctan mu``."""
    return np.asarray(1.1 * jaky_k0(mu), dtype=np.float64)
