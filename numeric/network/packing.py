"""A 2D packing of disks between fixed boundaries, and its contact network.

Grains are disks (centre, radius, mass); boundaries are fixed straight lines (a point on the
line, the unit normal pointing *into* the packing, a friction coefficient) or pistons that
press with a given total normal force (``load``, g).  A contact joins grain ``i`` to grain
``j`` or to boundary ``b`` (stored as ``-1 - b``: boundaries are negative, as in the plain
format).  Each contact has a unit normal ``n`` pointing from grain ``i`` towards the other
body, a friction coefficient, and an optional friction sense (``+1``: the tangential force
``T`` along ``t = (-n_y, n_x)`` is >= 0, ``-1``: <= 0, ``0``: either).

Examples
--------
>>> net = Network.build(
...     grains=[(0.0, 1.0, 1.0, 2.0)],
...     boundaries=[Boundary((0.0, 0.0), (0.0, 1.0), 0.5)],
...     contacts=[(0, -1)],
... )
>>> net.normals()[0, 1], net.grains, net.contacts
(np.float64(-1.0), 1, 1)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import (
    DataError,
    ParameterError,
    finite_real,
    given,
    real_array,
    shown,
)
from mumodel.numeric.frozen import freeze_arrays, restore_frozen
from mumodel.numeric.limits import FORCE_MAX, NETWORK_LENGTH_MAX, NETWORK_MASS_MIN, RANGES
from mumodel.numeric.paper import ENVELOPE

__all__ = ["MU_DEFAULT", "Boundary", "Network"]

Array = NDArray[np.float64]
IntArray = NDArray[np.intp]

MU_DEFAULT = ENVELOPE.mu_max
"""Friction coefficient of the grain contacts that have none of their own: the paper's bound
(:data:`mumodel.numeric.paper.ENVELOPE`), as the command line's ``--mu``."""


def _number(name: str, value: object) -> float:
    """:func:`~mumodel.numeric.errors.finite_real`, its error a :class:`DataError` (a
    packing's data, named as its readers name it)."""
    try:
        return finite_real(name, value)
    except ParameterError as exc:
        raise DataError(str(exc)) from None


@dataclass(frozen=True)
class Boundary:
    """A fixed straight boundary (wall or floor), or a piston when ``load`` is given.

    Attributes
    ----------
    point : (float, float)
        A point of the line.
    normal : (float, float)
        Unit normal pointing into the packing (normalised on construction, unless it is a
        unit vector to rounding already).
    mu : float
        Friction coefficient of its contacts.
    load : float or None
        A piston's total normal force on the packing, g; None for a fixed boundary.
    name : str
        A label for reports (``floor``, ``left``, ...).
    """

    point: tuple[float, float]
    normal: tuple[float, float]
    mu: float
    load: float | None = None
    name: str = ""

    def __post_init__(self) -> None:
        name: object = self.name  # (from Python, anything)
        if not (isinstance(name, str) and name.isprintable()):
            raise DataError(
                f"a boundary's name must be printable text on one line (got {given(self.name)})"
            )
        if name != name.strip():  # a file's cells are read stripped: it would come back changed
            raise DataError(
                f"a boundary's name must not begin or end with a space (got {given(self.name)})"
            )
        label = f"boundary {self.name or '?'}"
        vectors = []
        for what in ("point", "normal"):
            value = getattr(self, what)
            try:
                pair = tuple(_number(f"{label}: {what}", v) for v in value)
            except TypeError:
                pair = ()
            if len(pair) != 2:
                raise DataError(f"{label}: {what} must be two numbers (got {given(value)})")
            vectors.append(pair)
        object.__setattr__(self, "mu", _number(f"{label}: mu", self.mu))
        if self.load is not None:
            object.__setattr__(self, "load", _number(f"{label}: load", self.load))
        nx, ny = vectors[1]
        norm = math.hypot(nx, ny)
        if not (math.isfinite(norm) and norm > 0):
            raise DataError(f"boundary {self.name or '?'}: the normal must be a nonzero vector")
        if abs(norm - 1.0) > 2 * np.finfo(np.float64).eps:  # a unit normal is kept as given:
            nx, ny = nx / norm, ny / norm  # normalised twice, a written one changed its bits
        object.__setattr__(self, "normal", (nx, ny))
        object.__setattr__(self, "point", vectors[0])
        if not max(abs(v) for v in self.point) <= NETWORK_LENGTH_MAX:  # (NaN too)
            raise DataError(
                f"boundary {self.name or '?'}: the point must be finite and lie within "
                f"{NETWORK_LENGTH_MAX:g} of the origin in each coordinate"
            )
        mu = RANGES["network"]["mu"]  # the range of --mu
        if mu.first_outside(np.array([self.mu], dtype=np.float64)) is not None:
            raise DataError(
                f"boundary {self.name or '?'}: mu must lie in {mu} (got {shown(self.mu)})"
            )
        if self.load is not None and not (math.isfinite(self.load) and self.load >= 0):
            raise DataError(f"boundary {self.name or '?'}: load must be a finite number >= 0")

    def distance(self, xy: Array) -> Array:
        """Signed distance of points (rows of ``xy``) from the line, positive inside."""
        return np.asarray((xy - np.asarray(self.point)) @ np.asarray(self.normal))


_INTP = np.iinfo(np.intp)
"""The integers an index, an id or a sense may be (NumPy's ``intp``; one beyond wrapped)."""


def _array(name: str, value: object) -> np.ndarray:
    """``value`` as a NumPy array, or a :class:`DataError` naming ``name`` (ragged rows)."""
    try:
        return np.asarray(value)
    except (ValueError, TypeError, OverflowError):
        raise DataError(f"{name} must be an array of numbers (got {given(value)})") from None


def _integers(name: str, value: object) -> IntArray:
    """``value`` as a copy of integers (``intp``), or a :class:`DataError` naming ``name``
    (a float was truncated: contact 0.5 became 0)."""
    raw = _array(name, value)
    if raw.size == 0:
        return np.zeros(raw.shape, dtype=np.intp)
    if raw.dtype.kind not in "iu" or raw.max() > _INTP.max or raw.min() < _INTP.min:
        raise DataError(f"{name} must hold integers (got {given(value)})")
    return np.array(raw, dtype=np.intp)


@dataclass(frozen=True)
class Network:
    """Grains, boundaries and the contacts between them (see the module docstring).

    Attributes
    ----------
    xy : ndarray (G, 2)
        Centres.
    radius, mass : ndarray (G,)
        Radii and masses (g).
    boundaries : tuple of Boundary
    pair : ndarray (C, 2) of int
        ``(i, j)`` per contact; ``j < 0`` is boundary ``-1 - j``.
    mu : ndarray (C,)
        Friction coefficient of every contact.
    sense : ndarray (C,) of int
        Friction sense of every contact (``+1``, ``-1`` or ``0``).
    ids : ndarray (G,) of int
        The grains' ids in the input (reports name grains by them).
    boundary_ids : ndarray (B,) of int
        The boundaries' ids in the input, negative (default ``-1 - b``, the ids of
        :func:`~mumodel.numeric.network.plain.write_plain`).
    """

    xy: Array
    radius: Array
    mass: Array
    boundaries: tuple[Boundary, ...]
    pair: IntArray
    mu: Array
    sense: IntArray
    ids: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.intp))
    boundary_ids: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.intp))

    __setstate__ = restore_frozen  # a network sent to a worker keeps its arrays read-only

    def __repr__(self) -> str:  # the arrays are as long as the packing
        names = [self.boundary_name(b) for b in range(min(len(self.boundaries), 5))]
        more = f", ... ({len(self.boundaries)})" if len(self.boundaries) > 5 else ""
        return (
            f"Network(grains={self.grains}, contacts={self.contacts}, "
            f"boundaries=[{', '.join(names)}{more}])"
        )

    def __post_init__(self) -> None:
        put = object.__setattr__  # frozen: the defaults and the checked ids are stored
        self._check_shapes()
        ids = _integers("ids", self.ids)
        if ids.size == 0:  # the default: the grains' indices
            ids = np.arange(self.grains, dtype=np.intp)
        if ids.shape != (self.grains,) or np.unique(ids).size < ids.size:
            raise DataError(f"ids must be {self.grains} distinct integers, one per grain")
        put(self, "ids", ids)
        bids = _integers("boundary_ids", self.boundary_ids).reshape(-1)
        if bids.size == 0:
            bids = -1 - np.arange(len(self.boundaries), dtype=np.intp)
        if (
            bids.size != len(self.boundaries)
            or np.any(bids >= 0)
            or np.unique(bids).size < bids.size
        ):
            raise DataError(
                f"boundary_ids must be {len(self.boundaries)} distinct negative integers, one "
                "per boundary (ids >= 0 are grains')"
            )
        put(self, "boundary_ids", bids)
        size = np.maximum(np.abs(self.xy).max(axis=1, initial=0.0), np.abs(self.radius))
        far = np.flatnonzero(~(size <= NETWORK_LENGTH_MAX))
        if far.size:
            g = int(far[0])
            raise DataError(
                f"grain {int(self.ids[g])}: x, y and r must be finite and at most "
                f"{NETWORK_LENGTH_MAX:g} in absolute value (got x = {self.xy[g, 0]:g}, "
                f"y = {self.xy[g, 1]:g}, r = {self.radius[g]:g})"
            )
        light = np.flatnonzero(~((self.mass >= NETWORK_MASS_MIN) & (self.mass <= FORCE_MAX)))
        if light.size:
            g = int(light[0])
            raise DataError(
                f"grain {int(self.ids[g])}: mass must lie in [{NETWORK_MASS_MIN:g}, "
                f"{FORCE_MAX:g}] g (got {shown(self.mass[g])})"
            )
        self.check_load(FORCE_MAX)
        names = [self.boundary_name(b) for b in range(len(self.boundaries))]
        if len(set(names)) < len(names):  # the zigzag has a boundary per grain: no pair loop
            twice = next(n for n in names if names.count(n) > 1)
            raise DataError(
                f"two boundaries are named {twice!r}: a name labels a boundary's contacts and "
                "its load, so each must have its own"
            )
        mu = RANGES["network"]["mu"]  # the range of --mu
        k = mu.first_outside(self.mu)
        if k is not None:
            i, j = (int(v) for v in self.pair[k])
            other = f"boundary {self.boundary_name(-1 - j)}" if j < 0 else f"grain {self.ids[j]}"
            raise DataError(
                f"the contact of grain {int(self.ids[i])} and {other}: mu must lie in {mu} "
                f"(got {shown(float(self.mu[k]))})"
            )
        freeze_arrays(self)  # checked: no later edit in place may bypass the checks

    def _check_shapes(self) -> None:
        """Arrays of the documented shapes and kinds, contacts between bodies that exist
        (a self-contact has no normal; an index past the grains failed deep in a solve).
        Each is a copy: a caller's array edited later must not change a checked network."""
        put = object.__setattr__
        for name in ("xy", "radius", "mass", "mu"):
            raw = _array(name, getattr(self, name))
            if not real_array(raw):
                raise DataError(f"{name} must hold numbers (got {given(getattr(self, name))})")
            put(self, name, np.array(raw, dtype=np.float64))
        g = self.xy.shape[0] if self.xy.ndim == 2 else -1
        if self.xy.shape != (g, 2) or self.radius.shape != (g,) or self.mass.shape != (g,):
            raise DataError(
                f"xy must be (G, 2), radius and mass (G,) (got {self.xy.shape}, "
                f"{self.radius.shape}, {self.mass.shape})"
            )
        if not np.all(self.radius > 0):
            k = int(np.flatnonzero(~(self.radius > 0))[0])
            got = shown(float(self.radius[k]))
            raise DataError(f"the radius of grain index {k} must be > 0 (got {got})")
        for name in ("pair", "sense"):
            put(self, name, _integers(name, getattr(self, name)))
        c = self.pair.shape[0] if self.pair.ndim == 2 else -1
        if self.pair.shape != (c, 2) or self.mu.shape != (c,) or self.sense.shape != (c,):
            raise DataError(
                f"pair must be (C, 2), mu and sense (C,) (got {self.pair.shape}, "
                f"{self.mu.shape}, {self.sense.shape})"
            )
        i, j = self.pair[:, 0], self.pair[:, 1]
        bad = (i < 0) | (i >= g) | (j >= g) | (j < -len(self.boundaries)) | (i == j)
        if np.any(bad):
            k = int(np.flatnonzero(bad)[0])
            raise DataError(
                f"contact {k} = ({int(i[k])}, {int(j[k])}) must join a grain index in [0, {g}) "
                f"and another grain or a boundary -1 .. -{len(self.boundaries)}"
            )
        if not np.all(np.isin(self.sense, (-1, 0, 1))):
            k = int(np.flatnonzero(~np.isin(self.sense, (-1, 0, 1)))[0])
            raise DataError(f"sense of contact {k} must be -1, 0 or 1 (got {int(self.sense[k])})")

    @classmethod
    def build(
        cls,
        grains: Sequence[tuple[float, float, float, float]],
        boundaries: Sequence[Boundary],
        contacts: Sequence[tuple[int, int]],
        mu: float | Sequence[float] = MU_DEFAULT,
        sense: Sequence[int] | None = None,
    ) -> Network:
        """A network from ``(x, y, r, mass)`` rows and ``(i, j)`` contacts (``j < 0``:
        boundary ``-1 - j``).  A boundary contact takes its boundary's friction coefficient;
        a grain contact ``mu`` (one value, or one per contact)."""
        g = _array("grains", grains)
        if g.ndim != 2 or g.shape[1] != 4 or not real_array(g):
            raise DataError(f"grains must be rows (x, y, r, mass) of numbers (got {given(grains)})")
        pair = _array("contacts", contacts)
        if pair.size == 0:
            pair = np.zeros((0, 2), dtype=np.intp)
        if pair.ndim != 2 or pair.shape[1] != 2 or pair.dtype.kind not in "iu":
            raise DataError(f"contacts must be pairs (i, j) of integers (got {given(contacts)})")
        mus = _array("mu", mu)
        if not real_array(mus) or mus.ndim > 1 or mus.size not in (1, pair.shape[0]):
            raise DataError(
                f"mu must be one number or one per contact ({pair.shape[0]}; got {given(mu)})"
            )
        per = np.broadcast_to(mus.astype(np.float64), (pair.shape[0],)).copy()
        bounds = tuple(boundaries)
        if not all(isinstance(b, Boundary) for b in bounds):
            raise DataError("boundaries must be Boundary objects")
        inside = (pair[:, 1] < 0) & (pair[:, 1] >= -len(bounds))  # others: refused in __init__
        for k in np.flatnonzero(inside):
            per[k] = bounds[-1 - int(pair[k, 1])].mu
        sn = np.zeros(pair.shape[0], dtype=np.intp) if sense is None else _integers("sense", sense)
        g = g.astype(np.float64)
        return cls(g[:, :2], g[:, 2], g[:, 3], bounds, pair, per, sn)

    @property
    def grains(self) -> int:
        """Number of grains."""
        return int(self.xy.shape[0])

    @property
    def contacts(self) -> int:
        """Number of contacts."""
        return int(self.pair.shape[0])

    def normals(self) -> Array:
        """Unit normal of every contact, from grain ``i`` towards the other body ``(C, 2)``."""
        i, j = self.pair[:, 0], self.pair[:, 1]
        out = np.empty((self.contacts, 2))
        grain = j >= 0
        d = self.xy[j[grain]] - self.xy[i[grain]]
        out[grain] = d / np.hypot(d[:, :1], d[:, 1:])  # no square: no underflow at 1e-165
        for k in np.flatnonzero(~grain):
            out[k] = -np.asarray(self.boundaries[-1 - int(j[k])].normal)
        return out

    def boundary_name(self, b: int) -> str:
        """Boundary ``b``'s name, or its id (:attr:`boundary_ids`) when it has none."""
        return self.boundaries[b].name or str(int(self.boundary_ids[b]))

    def contact_name(self, k: int) -> str:
        """Contact ``k`` named by its bodies: grain ids, or a boundary's name (``3-floor``)."""
        i, j = (int(v) for v in self.pair[k])
        other = str(int(self.ids[j])) if j >= 0 else self.boundary_name(-1 - j)
        return f"{int(self.ids[i])}-{other}"

    def boundary_contacts(self, b: int) -> IntArray:
        """The contacts with boundary ``b``."""
        return np.flatnonzero(self.pair[:, 1] == -1 - b)

    def grain_contacts(self, g: int) -> IntArray:
        """The contacts of grain ``g`` (an index, not an id), with grains and boundaries."""
        return np.flatnonzero((self.pair[:, 0] == g) | (self.pair[:, 1] == g))

    def load(self) -> float:
        """The packing's load: the grains' weight plus the pistons' loads, g."""
        pistons = sum(b.load or 0.0 for b in self.boundaries)
        return float(self.mass.sum()) + float(pistons)

    def check_load(self, bound: float) -> None:
        """Refuse a load (:meth:`load`) beyond ``bound`` g: every packing's is at most
        :data:`~mumodel.numeric.packing.FORCE_MAX`, the programmes' at most
        :data:`~mumodel.numeric.limits.ENVELOPE_LOAD_MAX`.

        Raises
        ------
        DataError
            The load is above ``bound`` or beyond the largest float.
        """
        total = self.load()
        if not total <= bound:
            got = f"{total:.3g} g" if math.isfinite(total) else "a sum beyond the largest float"
            raise DataError(
                f"the grains' weight and the pistons' loads must add up to at most {bound:g} g "
                f"(got {got})"
            )
