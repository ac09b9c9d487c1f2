"""The engine's contact forces beside a packing in the plain format: ``engine_forces.csv``.

Columns ``i,j,N,T``: a contact by its bodies (a grain id and a grain or boundary id, as in
``contacts.csv``), its normal and tangential force in g with the signs of
:mod:`mumodel.numeric.network.statics` (``N >= 0`` compressive along ``-n``, ``T`` along
``t = (-n_y, n_x)``, ``n`` from grain ``i`` to the other body).  :func:`engine_forces` reads
them back in a network's contact order as the unknowns ``x = (N, T)`` of
:func:`~mumodel.numeric.network.statics.network_system`.

Examples
--------
>>> import pathlib, tempfile
>>> from mumodel.numeric.network.packing import Boundary, Network
>>> floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
>>> net = Network.build([(0.0, 1.0, 1.0, 2.0)], [floor], [(0, -1)])
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = write_engine_forces(net, [2.0], [0.0], d / ENGINE_FORCES)
>>> engine_forces(d, net).tolist()
[2.0, 0.0]
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import DataError, ParameterError, given, real_array, shown
from mumodel.numeric.io import write_csv
from mumodel.numeric.limits import FORCE_MAX
from mumodel.numeric.network.packing import Network
from mumodel.numeric.network.plain import (
    ENGINE_FORCES,
    optional_file,
    read_cell,
    read_id,
    read_rows,
)

__all__ = ["ENGINE_FORCES", "engine_forces", "write_engine_forces"]


def _key(net: Network, k: int) -> tuple[int, int]:
    """Contact ``k`` by its bodies' ids (``net.ids``, ``net.boundary_ids``)."""
    i, j = (int(v) for v in net.pair[k])
    other = net.ids[j] if j >= 0 else net.boundary_ids[-1 - j]
    return int(net.ids[i]), int(other)


def write_engine_forces(
    net: Network,
    normal: Sequence[float] | NDArray[np.float64],
    tangential: Sequence[float] | NDArray[np.float64],
    path: str | os.PathLike[str],
) -> Path:
    """Write one row per contact of ``net`` (atomically; floats exact).

    Raises
    ------
    ParameterError
        ``normal`` or ``tangential`` is not one finite number per contact, or a normal force
        is negative (the reader refuses tension: the file would not read back).
    """
    arrays = []
    for name, values in (("normal", normal), ("tangential", tangential)):
        try:
            raw = np.asarray(values)
            ok = real_array(raw) and raw.shape == (net.contacts,)
            a = np.asarray(raw, dtype=np.float64) if ok else None
        except (TypeError, ValueError, OverflowError):
            a = None
        if a is None or not np.all(np.abs(a) <= FORCE_MAX):  # (NaN too)
            raise ParameterError(
                f"{name} must be {net.contacts} numbers of at most {FORCE_MAX:g} g, one per "
                f"contact (got {given(values)})"
            )
        arrays.append(a)
    if np.any(arrays[0] < 0):
        k = int(np.flatnonzero(arrays[0] < 0)[0])
        raise ParameterError(
            f"normal must be >= 0: contact {net.contact_name(k)} is in tension "
            f"(got {shown(float(arrays[0][k]))})"
        )
    rows = [[*_key(net, k), float(arrays[0][k]), float(arrays[1][k])] for k in range(net.contacts)]
    return write_csv(path, ["i", "j", "N", "T"], rows)


def engine_forces(
    folder: str | os.PathLike[str], net: Network, rattlers: Sequence[int] = ()
) -> NDArray[np.float64] | None:
    """``x = (N, T)`` of ``net``'s contacts from ``folder``'s :data:`ENGINE_FORCES`, or None
    when the folder has none.  Rows of the grains ``rattlers`` (ids the reader set aside,
    :attr:`~.plain.Packing2D.rattlers`) are skipped: the engine wrote the whole pour.

    Raises
    ------
    DataError
        A row is bad (the message names it: a number against the number rule, a normal
        force in tension or beyond :data:`~mumodel.numeric.packing.FORCE_MAX`), or a contact
        of ``net`` has no row.
    """
    path = optional_file(Path(folder) / ENGINE_FORCES)
    if path is None:
        return None
    found: dict[tuple[int, int], tuple[float, float]] = {}
    for row, r in read_rows(path, ("i", "j", "N", "T")):
        at = f"{path.name} row {row}"
        key = (read_id(at, "i", r["i"]), read_id(at, "j", r["j"]))
        normal, tangential = read_cell(at, "N", r["N"]), read_cell(at, "T", r["T"])
        if not 0 <= normal <= FORCE_MAX:
            what = "a contact in tension" if normal < 0 else "beyond the largest force"
            raise DataError(
                f"{at}: N must lie in [0, {FORCE_MAX:g}] g (got {shown(normal)}: {what})"
            )
        if not abs(tangential) <= FORCE_MAX:
            raise DataError(f"{at}: |T| must be at most {FORCE_MAX:g} g (got {shown(tangential)})")
        if key in found:
            raise DataError(f"{at}: contact {key[0]},{key[1]} is given twice")
        found[key] = (normal, tangential)
    x = np.zeros(2 * net.contacts)
    keys = [_key(net, k) for k in range(net.contacts)]
    for k, key in enumerate(keys):
        if key not in found:
            raise DataError(f"{path.name}: no row for contact {key[0]},{key[1]}")
        x[k], x[net.contacts + k] = found[key]
    known = set(keys)
    aside = set(rattlers)
    bodies = aside | {int(v) for v in net.ids} | {int(v) for v in net.boundary_ids}
    # a rattler's row is not used, but both its bodies must exist
    extra = [
        key for key in found if key not in known and not (aside & set(key) and set(key) <= bodies)
    ]  # in the file's order
    if extra:
        a, b = extra[0]
        hint = f" (the packing lists it as {b},{a})" if (b, a) in known else ""
        raise DataError(f"{path.name}: {a},{b} is not a contact of the packing{hint}")
    return x
