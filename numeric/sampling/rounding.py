"""The rounding of a polytope ``{y : g y <= h}``: an affine frame ``y = shift + transform @ z``
in which the polytope's maximum-volume inscribed ellipsoid is the unit ball.

Hit-and-run mixes in a number of steps that grows with the square of the polytope's aspect
ratio; in the frame of its maximum-volume inscribed ellipsoid (John's ellipsoid) the ratio is at
most the dimension ``d`` (the polytope lies inside the ellipsoid scaled by ``d``), whatever the
column's forces do with depth.  The ellipsoid is computed by PolyRound (Theorell et al.,
Bioinformatics 38, 566 (2022); the iterated maximum-volume-ellipsoid rounding it shares with
hopsy), a maintained implementation, not a home-made one.  Any fixed frame leaves the flat
measure stationary (the chains only change where they look), so the rounding decides how fast
the chains mix, never what they sample.

Examples
--------
>>> import numpy as np
>>> g = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
>>> fr = round_polytope(g, np.array([100.0, 0.0, 1.0, 0.0]))
>>> z = np.array([[1.0, 0.0], [0.0, 1.0]])           # two points of the unit ball
>>> bool(np.all(g @ fr.point(z).T <= np.array([[100.0], [0.0], [1.0], [0.0]]) + 1e-9))
True
>>> bool(np.all(fr.h > 0))                           # the frame's origin is interior
True
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from mumodel.numeric.errors import InternalError
from mumodel.numeric.frozen import FrozenArrays

__all__ = ["Frame", "RoundingError", "centred_frame", "round_polytope"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Frame(FrozenArrays):
    """``y = shift + transform @ z``; the polytope is ``{z : g z <= h}`` in the frame.

    Attributes
    ----------
    transform, shift : ndarray (d, d), (d,)
        The frame (``transform`` invertible).
    g, h : ndarray (r, d), (r,)
        The chart's inequalities in ``z``: ``g_chart @ transform`` and ``h_chart - g_chart @
        shift``, row for row (``h > 0``: ``z = 0`` is interior).
    rounded : bool
        Whether the frame is PolyRound's (else the chart's own axes at an interior point,
        :func:`centred_frame`).
    """

    transform: Array
    shift: Array
    g: Array
    h: Array
    rounded: bool = True

    def point(self, z: Array) -> Array:
        """``y`` of the frame coordinates ``z`` (one point, or one per row)."""
        return np.asarray(self.shift + z @ self.transform.T, dtype=np.float64)


class RoundingError(InternalError):
    """PolyRound found no maximum-volume-ellipsoid frame (it did not converge)."""


def centred_frame(g: Array, h: Array, centre: Array) -> Frame:
    """The chart's own axes with the origin moved to ``centre``, an interior point: the frame
    of a polytope PolyRound does not round (hit-and-run in it is as exact, and mixes
    slower where the polytope is elongated, which the diagnostics then show).

    Examples
    --------
    >>> g = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    >>> fr = centred_frame(g, np.array([100.0, 0.0, 1.0, 0.0]), np.array([50.0, 0.5]))
    >>> fr.h.tolist(), fr.rounded
    ([50.0, 50.0, 0.5, 0.5], False)
    """
    d = g.shape[1]
    return Frame(np.eye(d), np.asarray(centre, dtype=np.float64), g.copy(), h - g @ centre, False)


def round_polytope(g: Array, h: Array) -> Frame:
    """The maximum-volume-ellipsoid frame of the bounded, full-dimensional ``{y : g y <= h}``.

    Raises
    ------
    RoundingError
        PolyRound fails.
    InternalError
        Its frame does not have the polytope's interior at ``z = 0``.
    """
    # imported here for start-up time: PolyRound (with optlang, sympy and pandas) takes about
    # 0.7 s, which every command that never rounds a polytope would pay
    import pandas as pd
    from PolyRound.api import PolyRoundApi
    from PolyRound.mutable_classes.polytope import Polytope as _PRPolytope
    from PolyRound.settings import PolyRoundSettings

    d = g.shape[1]

    def rounded(rows: Array, bounds: Array) -> Any:
        poly = _PRPolytope(pd.DataFrame(rows), pd.Series(bounds))
        # BLAS on one thread: the matrices are small (d of a few hundred at most), and
        # threads spinning for a busy core made the 10-grain rounding 10x slower (measured)
        with warnings.catch_warnings(), threadpool_limits(1, user_api="blas"):
            # PolyRound's LPs (optlang/GLPK) warn about their own tolerances; the frame is
            # checked below, which is what matters here
            warnings.simplefilter("ignore")
            return PolyRoundApi.round_polytope(poly, PolyRoundSettings())

    try:
        out = rounded(g, h)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError):
        # near-copies of a row (rounding noise below 1e-12 of a unit row: frictionless
        # columns) made PolyRound fail: it tries again on the rows with that noise cleared
        # and the rows that then coincide merged into the tightest.  Its frame only
        # preconditions the sampler; the frame's inequalities below are the exact ones.
        clean = np.where(np.abs(g) < 1e-12, 0.0, g)
        rows, which = np.unique(clean, axis=0, return_inverse=True)
        tightest = np.full(rows.shape[0], np.inf)
        np.minimum.at(tightest, which.ravel(), h)
        try:
            out = rounded(rows, tightest)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            raise RoundingError(f"internal error: rounding the polytope: {exc}") from None
    transform = np.asarray(out.transformation.to_numpy(), dtype=np.float64).reshape(d, d)
    shift = np.asarray(out.shift.to_numpy(), dtype=np.float64).reshape(d)
    gz = g @ transform
    hz = h - g @ shift
    if not (np.all(np.isfinite(gz)) and np.all(np.isfinite(hz)) and float(hz.min()) > 0):
        raise InternalError("internal error: the rounded frame's origin is not interior")
    return Frame(transform, shift, gz, hz)
