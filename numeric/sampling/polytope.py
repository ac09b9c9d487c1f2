"""A polytope ``{x : a_eq x = b_eq, a_ub x <= b_ub, lower <= x <= upper}`` in the coordinates
of its affine hull.

:func:`chart` writes every point of the polytope as ``x = origin + basis @ y`` with an
orthonormal ``basis`` of the null space of the equalities (SVD), so that the flat (Lebesgue)
measure on the polytope in ``x`` is the flat measure in ``y`` (an isometry), and the
inequalities become ``g @ y <= h`` (rows of unit length).  Bounds with ``lower == upper``
count as equalities, and so do inequalities that hold with equality at every point (found by
linear programmes when the polytope has no interior in the null space): the dimension
reported is that of the polytope itself.

Boundedness is decided by a linear programme on the recession cone ``{y : g y <= 0}``:
maximise ``-sum(g y)`` over ``-1 <= g y <= 0``.  Its optimum is 0 when the cone is ``{0}``
(bounded; ``g`` has full column rank after the reduction) and at least 1 otherwise (a ray
scaled so that its most negative row is -1), so the decision has a margin of 1/2 whatever the
solver's tolerances.  The Chebyshev centre (the centre of the largest ball inside) is another
programme.  Both use ``scipy.optimize.linprog(method="highs")``.  The chart carries its
rounding (:mod:`.rounding`), which the chains step in.

Examples
--------
>>> import numpy as np
>>> simplex = Polytope(np.ones((1, 3)), np.array([3.0]), np.zeros((0, 3)), np.zeros(0),
...                    np.zeros(3), np.full(3, np.inf))
>>> c = chart(simplex)
>>> c.dimension, c.rank, bool(np.allclose(c.point(c.centre), 1.0))
(2, 1, True)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import null_space, svd
from scipy.optimize import linprog

from mumodel.numeric.errors import InadmissibleError, InternalError, ParameterError, shown
from mumodel.numeric.frozen import FrozenArrays
from mumodel.numeric.limits import CAP_FACTOR, PARAMETERS
from mumodel.numeric.sampling.rounding import Frame, RoundingError, centred_frame, round_polytope

__all__ = ["Chart", "Polytope", "UnboundedError", "capped_chart", "chart", "recession_ray"]

Array = NDArray[np.float64]

_TOL = 1e-9
"""Relative tolerance of the reduction (rank, constant rows, interior)."""


class UnboundedError(ParameterError):
    """The polytope is unbounded: the flat measure has no normalisation (a cap is needed)."""


@dataclass(frozen=True)
class Polytope(FrozenArrays):
    """``{x : a_eq x = b_eq, a_ub x <= b_ub, lower <= x <= upper}`` (dense arrays; infinite
    bounds where there is none)."""

    a_eq: Array
    b_eq: Array
    a_ub: Array
    b_ub: Array
    lower: Array
    upper: Array

    @property
    def size(self) -> int:
        """Number of coordinates of ``x``."""
        return int(self.lower.shape[0])

    def violation(self, x: Array) -> tuple[Array, Array]:
        """Per point (rows of ``x``): the largest balance residual and the largest excess of
        an inequality or bound (0 where every one holds)."""
        x = np.atleast_2d(x)
        eq = np.abs(x @ self.a_eq.T - self.b_eq).max(axis=1, initial=0.0)
        ub = np.maximum(x @ self.a_ub.T - self.b_ub, 0.0).max(axis=1, initial=0.0)
        lo = np.maximum(self.lower - x, 0.0).max(axis=1, initial=0.0)
        hi = np.maximum(x - self.upper, 0.0).max(axis=1, initial=0.0)
        return eq, np.maximum(ub, np.maximum(lo, hi))


@dataclass(frozen=True)
class Chart(FrozenArrays):
    """The polytope as ``{origin + basis @ y : g @ y <= h}``.

    Attributes
    ----------
    origin : ndarray (n,)
        A point of the affine hull.
    basis : ndarray (n, d)
        Orthonormal basis of the directions of the affine hull.
    g, h : ndarray (r, d), (r,)
        The inequalities in ``y`` (unit rows).
    centre : ndarray (d,)
        The Chebyshev centre; ``radius`` the radius of its ball.
    rank : int
        Rank of the equalities (balances, fixed coordinates and implicit equalities).
    frame : Frame
        The rounding: ``y = frame.shift + frame.transform @ z`` maps the unit ball onto the
        polytope's maximum-volume inscribed ellipsoid (:mod:`.rounding`).
    """

    origin: Array
    basis: Array
    g: Array
    h: Array
    centre: Array
    radius: float
    rank: int
    frame: Frame

    @property
    def dimension(self) -> int:
        """Dimension of the polytope."""
        return int(self.basis.shape[1])

    def point(self, y: Array) -> Array:
        """``x`` of the coordinates ``y`` (one point, or one per row)."""
        return np.asarray(self.origin + y @ self.basis.T, dtype=np.float64)


def _rows(p: Polytope) -> tuple[Array, Array]:
    """Every inequality as rows ``a x <= b``: ``a_ub`` then the finite bounds."""
    n = p.size
    eye = np.eye(n)
    lo, hi = np.isfinite(p.lower), np.isfinite(p.upper)
    free = p.lower < p.upper
    a = np.vstack([p.a_ub, -eye[lo & free], eye[hi & free]])
    b = np.concatenate([p.b_ub, -p.lower[lo & free], p.upper[hi & free]])
    return a, b


def _affine(a_eq: Array, b_eq: Array, n: int) -> tuple[Array, Array, int]:
    """``(origin, basis, rank)`` of ``{x : a_eq x = b_eq}``; refuses an inconsistent system."""
    if a_eq.shape[0] == 0:
        return np.zeros(n), np.eye(n), 0
    s = svd(a_eq, compute_uv=False)
    tol = _TOL * float(s.max(initial=0.0))
    rank = int(np.sum(s > tol))
    basis = null_space(a_eq, rcond=tol / max(float(s.max(initial=1.0)), 1e-300))
    origin = np.linalg.lstsq(a_eq, b_eq, rcond=None)[0]
    scale = max(1.0, float(np.abs(b_eq).max(initial=0.0)))
    if float(np.abs(a_eq @ origin - b_eq).max(initial=0.0)) > 1e-8 * scale:
        raise InadmissibleError("the balances have no solution with these fixed forces")
    return np.asarray(origin, dtype=np.float64), np.asarray(basis, dtype=np.float64), rank


def _reduce(
    a: Array, b: Array, origin: Array, basis: Array
) -> tuple[Array, Array, NDArray[np.intp]]:
    """Inequalities in ``y`` as unit rows, without rows that do not depend on ``y``; returns
    ``(g, h, kept)`` with ``kept`` the indices of the rows kept."""
    g = a @ basis
    h = b - a @ origin
    norm = np.linalg.norm(g, axis=1)
    scale = np.maximum(np.linalg.norm(a, axis=1), 1e-300)
    kept = np.flatnonzero(norm > _TOL * scale)
    const = np.setdiff1d(np.arange(a.shape[0]), kept)
    if const.size and float((h[const] / scale[const]).min()) < -1e-9:
        raise InadmissibleError("no admissible configuration: a bound contradicts the balances")
    return g[kept] / norm[kept, None], h[kept] / norm[kept], kept


def _chebyshev(g: Array, h: Array) -> tuple[Array, float]:
    d = g.shape[1]
    res = linprog(
        np.r_[np.zeros(d), -1.0],
        A_ub=np.hstack([g, np.ones((g.shape[0], 1))]),
        b_ub=h,
        bounds=[(None, None)] * d + [(0.0, None)],
        method="highs",
    )
    if res.status == 2:
        raise InadmissibleError("no admissible configuration: the polytope is empty")
    if res.status == 3:  # pragma: no cover - bounded polytopes are checked first
        raise InternalError("internal error: the Chebyshev ball of a bounded polytope grows")
    if res.status != 0:
        raise InternalError(f"internal error: Chebyshev centre: {res.message}")
    return np.asarray(res.x[:d], dtype=np.float64), float(res.x[d])


def recession_ray(g: Array) -> Array | None:
    """A direction ``y != 0`` with ``g y <= 0`` (the polytope is unbounded along it), or None
    when the recession cone is ``{0}`` (see the module docstring)."""
    d = g.shape[1]
    if d == 0:
        return None
    if g.shape[0] == 0 or np.linalg.matrix_rank(g) < d:  # a line: g y = 0 for some y != 0
        return np.asarray(null_space(g if g.shape[0] else np.zeros((1, d)))[:, 0])
    res = linprog(
        g.sum(axis=0),
        A_ub=np.vstack([g, -g]),
        b_ub=np.r_[np.zeros(g.shape[0]), np.ones(g.shape[0])],
        bounds=[(None, None)] * d,
        method="highs",
    )
    if res.status != 0:
        raise InternalError(f"internal error: recession cone: {res.message}")
    return None if -float(res.fun) < 0.5 else np.asarray(res.x, dtype=np.float64)


def _implicit(g: Array, h: Array) -> NDArray[np.intp]:
    """Rows of ``g y <= h`` that hold with equality on the whole (bounded) polytope."""
    d = g.shape[1]
    tight = []
    for i in range(g.shape[0]):
        res = linprog(g[i], A_ub=g, b_ub=h, bounds=[(None, None)] * d, method="highs")
        if res.status != 0:
            raise InternalError(f"internal error: implicit equalities: {res.message}")
        if h[i] - float(res.fun) <= 1e-9 * max(1.0, abs(float(h[i]))):
            tight.append(i)
    return np.asarray(tight, dtype=np.intp)


def _nonempty(g: Array, h: Array) -> None:
    """Raise :class:`InadmissibleError` when no point has ``g z <= h``."""
    res = linprog(np.zeros(g.shape[1]), A_ub=g, b_ub=h, bounds=[(None, None)] * g.shape[1],
                  method="highs")  # fmt: skip
    if res.status == 2:
        raise InadmissibleError("no admissible configuration: the polytope is empty")
    if res.status != 0:
        raise InternalError(f"internal error: feasibility of the polytope: {res.message}")


def chart(p: Polytope) -> Chart:
    """The polytope in the coordinates of its affine hull (see the module docstring).

    Raises
    ------
    UnboundedError
        The polytope is unbounded (its message names a coordinate that grows along a ray).
    InadmissibleError
        The polytope is empty.
    """
    n = p.size
    fixed = np.flatnonzero(p.lower == p.upper)
    a_eq = np.vstack([p.a_eq, np.eye(n)[fixed]])
    b_eq = np.concatenate([p.b_eq, p.lower[fixed]])
    a, b = _rows(p)
    for _ in range(n + 1):
        origin, basis, rank = _affine(a_eq, b_eq, n)
        g, h, kept = _reduce(a, b, origin, basis)
        ray = recession_ray(g)
        if ray is not None:
            _nonempty(g, h)  # an empty set has rays too: it is reported as empty
            x = basis @ ray
            j = int(np.argmax(np.abs(x)))
            raise UnboundedError(f"the polytope is unbounded (coordinate {j} grows along a ray)")
        if basis.shape[1] == 0:
            z = np.zeros(0)
            frame = Frame(np.zeros((0, 0)), z, np.zeros((g.shape[0], 0)), h.copy())
            return Chart(origin, basis, g, h, z, 0.0, rank, frame)
        centre, radius = _chebyshev(g, h)
        thick = radius > _TOL * max(1.0, float(np.abs(h).max(initial=0.0)))
        tight = np.zeros(0, dtype=np.intp) if thick else kept[_implicit(g, h)]
        if tight.size == 0 and radius > 0:  # thin perhaps, but no row holds with equality
            try:
                frame = round_polytope(g, h)
            except RoundingError:  # too elongated for PolyRound: sample unrounded
                frame = centred_frame(g, h, centre)
            return Chart(origin, basis, g, h, centre, radius, rank, frame)
        if tight.size == 0:
            raise InternalError("internal error: a polytope without interior and no tight row")
        a_eq = np.vstack([a_eq, a[tight]])
        b_eq = np.concatenate([b_eq, b[tight]])
        a, b = np.delete(a, tight, axis=0), np.delete(b, tight)
    raise InternalError("internal error: the reduction of the polytope did not end")


def capped_chart(
    make: Callable[[float | None], Polytope],
    force_cap: float | None,
    load: float,
    names: Mapping[str, str] = PARAMETERS,
    empty: Callable[[], str] | None = None,
) -> tuple[Polytope, Chart, bool]:
    """``(polytope, chart, bounded)`` of the admissible forces: ``make(None)`` when it is
    bounded and no cap is given, else ``make(force_cap)`` (every force at most the cap, g).
    The messages call the cap ``names["force_cap"]``; ``empty()`` says why there is no
    admissible configuration (the chart's own words when None).

    Raises
    ------
    InadmissibleError
        No admissible configuration, or none with every force at most the cap.
    ParameterError
        Unbounded without a cap (the flat measure has no normalisation), or a cap that is
        not a finite number > 0 or is more than :data:`~mumodel.numeric.limits.CAP_FACTOR`
        times the ``load`` (g; beyond, HiGHS no longer resolves the balances, as for the
        envelope).
    """
    cap = names["force_cap"]
    if force_cap is not None and not (math.isfinite(force_cap) and force_cap > 0):
        raise ParameterError(f"{cap} must be a finite number > 0 (got {force_cap!r})")
    if force_cap is not None and force_cap > CAP_FACTOR * load:
        raise ParameterError(
            f"{cap} must be at most {CAP_FACTOR:g} times the load of {load:.6g} g, "
            f"{CAP_FACTOR * load:.6g} g (got {shown(force_cap)}): beyond, HiGHS no longer "
            "resolves the balances"
        )
    poly = make(None)
    try:
        ch = chart(poly)
        bounded = True
    except InadmissibleError as exc:
        raise InadmissibleError(str(exc) if empty is None else empty()) from None
    except UnboundedError:
        if force_cap is None:
            raise ParameterError(
                "the admissible forces are unbounded (self-stresses the cones admit grow "
                f"without limit), so the flat measure has no normalisation: give {cap} X "
                "(every force at most X g)"
            ) from None
        bounded = False
    if force_cap is not None:
        poly = make(force_cap)
        try:
            ch = chart(poly)
        except InadmissibleError:  # admissible forces exist (above), none below the cap
            raise InadmissibleError(
                f"no admissible configuration has every force at most {cap} = "
                f"{shown(force_cap)} g (the load is {load:.6g} g): raise {cap}"
            ) from None
    return poly, ch, bounded
