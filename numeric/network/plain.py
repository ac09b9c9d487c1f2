"""The plain format of a packing (read and written), contacts from the geometry, rattlers.

The plain format is a folder of UTF-8 CSV files with a header row each:

``grains.csv``
    ``id,x,y,r[,mass]``: integer ids >= 0, centre, radius > 0, mass in g (default: the
    disk's area times ``density``).
``boundaries.csv``
    ``id,x,y,nx,ny,mu[,load][,name]``: negative integer ids, a point of the straight line,
    its normal pointing into the packing, the friction coefficient, and for a piston its total
    normal load in g (empty for a fixed wall or floor).
``contacts.csv`` (optional)
    ``i,j[,mu][,sense]``: a grain id and a grain or boundary id; ``mu`` defaults to the
    command's ``--mu`` for grain pairs and to the boundary's for boundary contacts; ``sense``
    (``1``, ``-1``, or empty) fixes the sign of the tangential force.  Without the file the
    contacts are found from the geometry: grains whose gap is at most ``gap`` times the mean
    radius, and grains within that gap of a boundary line.

Grains with fewer than two contacts (rattlers, found again after each removal) are set aside,
as the literature does, and reported.  Bad input is one line naming the file and the row: an
unknown id, a duplicate or self contact, a non-finite number, a radius <= 0, two grains that
overlap by more than :data:`OVERLAP_MAX` of the smaller radius, or that ``contacts.csv``
lists in contact but stand that far apart.  Rows are numbered by the file's lines (the header
is row 1); a row of more or fewer cells than the header is refused, numbers follow the one
number rule of the command line (:mod:`mumodel.numeric.number_rule`), and an id may be written
as a decimal with no fractional part (``3.0``).

Examples
--------
>>> import pathlib, tempfile
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = (d / "grains.csv").write_text("id,x,y,r\\n0,0,1,1\\n1,2,1,1\\n")
>>> _ = (d / "boundaries.csv").write_text("id,x,y,nx,ny,mu\\n-1,0,0,0,1,0.5\\n")
>>> p = read_plain(d)
>>> p.network.grains, p.network.pair.tolist(), p.rattlers
(2, [[0, 1], [0, -1], [1, -1]], ())
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from mumodel.numeric.errors import DataError, MuModelError, shown
from mumodel.numeric.io import staged_files, write_csv
from mumodel.numeric.limits import (
    FORCE_MAX,
    NETWORK_LENGTH_MAX,
    NETWORK_MASS_MIN,
    NETWORK_MAX_BYTES,
    RANGES,
)
from mumodel.numeric.network.packing import MU_DEFAULT, Boundary, Network
from mumodel.numeric.number_rule import NumberRuleError, read_number
from mumodel.numeric.text_files import present, read_text, records, require_file

__all__ = [
    "ENGINE_FORCES",
    "GAP_DEFAULT",
    "MU_DEFAULT",
    "OVERLAP_MAX",
    "PLAIN_FILES",
    "Packing2D",
    "check_disk",
    "check_options",
    "disk_mass",
    "find_contacts",
    "optional_file",
    "read_cell",
    "read_csv_files",
    "read_id",
    "read_plain",
    "read_rows",
    "write_plain",
]

Array = NDArray[np.float64]

ID_MAX = 2**63 - 1
"""Largest absolute value of a grain or boundary id (ids are stored as 64-bit integers)."""

PLAIN_FILES = ("grains.csv", "boundaries.csv", "contacts.csv")
"""The files :func:`write_plain` writes."""

ENGINE_FORCES = "engine_forces.csv"
"""The engine's contact forces beside a packing (:mod:`~mumodel.numeric.network.engine_forces`),
read with the packing when its folder holds them."""

GAP_DEFAULT = 1e-3
"""Default contact gap, in mean radii: geometry written to a few digits leaves such gaps."""

OVERLAP_MAX = 0.1
"""Largest overlap of two grains (or a grain and a boundary), in units of the smaller radius:
soft-sphere DEM overlaps are a few per cent; more means the geometry is wrong.  The largest
gap of a contact a file lists, too: bodies that far apart do not touch."""


@dataclass(frozen=True)
class Packing2D:
    """A packing read from files: its network (rattlers set aside) and what was set aside.

    ``rattler_weight`` is the set-aside grains' weight (g): it is in no load the statics of
    ``network`` computes (a floor load falls short of the file's total weight by it).
    """

    network: Network
    rattlers: tuple[int, ...]
    found_contacts: bool
    rattler_weight: float = 0.0

    def __repr__(self) -> str:  # a large packing's rattlers are many
        return (
            f"Packing2D({self.network!r}, rattlers={len(self.rattlers)}, "
            f"found_contacts={self.found_contacts}, rattler_weight={self.rattler_weight:.6g})"
        )


def read_rows(
    path: Path, required: tuple[str, ...], optional: tuple[str, ...] = ()
) -> list[tuple[int, dict[str, str]]]:
    """The rows of a CSV file as ``(line, {column: cell})``, read through
    :func:`~mumodel.numeric.text_files.read_text` (at most
    :data:`~mumodel.numeric.limits.NETWORK_MAX_BYTES`; ``#`` lines are comments); a row of
    more or fewer cells than the header, a repeated column, a column neither ``required``
    nor ``optional`` (a misspelt ``mass`` or ``load`` would silently fall back to its
    default) and a cell beyond :mod:`csv`'s field limit are refused naming the line."""
    text = read_text(path, path.name, NETWORK_MAX_BYTES)
    rows = records(text, path.name, by_line=True)
    header = [f.strip() for f in next(rows, (0, []))[1]]
    missing = [c for c in required if c not in header]
    if missing and any(
        set(required) <= {c.strip() for c in line.lstrip().lstrip("#").split(",")}
        for line in text.splitlines()
        if line.lstrip().startswith("#")
    ):
        raise DataError(
            f"{path.name}: missing column(s) {', '.join(missing)} (the header is commented "
            "out: a line that starts with # is a comment)"
        )
    twice = sorted({f for f in header if header.count(f) > 1})
    if twice:
        raise DataError(f"{path.name}: column {twice[0]} is given twice")
    if missing:
        raise DataError(f"{path.name}: missing column(s) {', '.join(missing)}")
    unknown = [c for c in header if c not in required + optional]
    if unknown:
        raise DataError(
            f"{path.name}: unknown column {unknown[0]!r} (the columns are "
            f"{', '.join(required + optional)})"
        )
    out = []
    for line, cells in rows:
        if len(cells) != len(header):
            raise DataError(f"{path.name} row {line}: {len(cells)} cells "
                            f"for {len(header)} columns")  # fmt: skip
        out.append((line, dict(zip(header, (c.strip() for c in cells), strict=True))))
    return out


def read_cell(where: str, name: str, text: str) -> float:
    """The number a data cell writes, by the one number rule; ``where`` names the file and
    its row for the message (``grains.csv row 3``)."""
    try:
        return float(read_number(text))
    except NumberRuleError as exc:
        raise DataError(f"{where}: {name} must {exc}") from None


def read_id(where: str, name: str, text: str) -> int:
    """An integer id: an integer literal within :data:`ID_MAX`, or a number with no
    fractional part written as a decimal (software that writes every column as a float)
    within 2**53, where a double holds every integer."""
    try:
        value = int(read_number(text, integer=True))
    except NumberRuleError:
        f = read_cell(where, name, text)
        if f != math.floor(f) or abs(f) > 2**53:
            raise DataError(f"{where}: {name} must be an integer (got {text.strip()!r})") from None
        value = int(f)
    if abs(value) > ID_MAX:
        raise DataError(f"{where}: {name} must be an integer of at most {ID_MAX} in absolute "
                        f"value (got {text.strip()!r})")  # fmt: skip
    return value


def check_options(mu: float, density: float, gap: float) -> None:
    """Refuse a reader's ``mu``, ``density`` or ``gap`` outside the ranges of the network
    commands' options (:data:`~mumodel.numeric.limits.RANGES`), naming it."""
    table = RANGES["network"]
    for name, value in (("mu", mu), ("density", density), ("gap", gap)):
        table[name].check(name, value)


def check_disk(where: str, x: float, y: float, r: float, radius: str = "r") -> None:
    """Refuse a disk whose radius (the column ``radius``) is not > 0, or whose ``x``, ``y``
    or radius exceed :data:`~mumodel.numeric.limits.NETWORK_LENGTH_MAX` in absolute value:
    checked as each row is read, before a distance or an area of them can overflow."""
    if not r > 0:
        raise DataError(f"{where}: {radius} must be > 0 (got {shown(r)})")
    if not max(abs(x), abs(y), r) <= NETWORK_LENGTH_MAX:
        raise DataError(
            f"{where}: x, y and {radius} must be at most {NETWORK_LENGTH_MAX:g} in absolute "
            f"value (got x = {shown(x)}, y = {shown(y)}, {radius} = {shown(r)})"
        )


def disk_mass(where: str, density: float, r: float) -> float:
    """``density`` times the area of a disk of radius ``r`` (at most
    :data:`~mumodel.numeric.limits.NETWORK_LENGTH_MAX`, :func:`check_disk`): a grain's mass
    where the file gives none, refused naming ``density`` outside the masses a packing
    takes."""
    m = density * math.pi * r**2
    if not NETWORK_MASS_MIN <= m <= FORCE_MAX:
        got = f"{shown(m)} g" if math.isfinite(m) else f"more than {FORCE_MAX:g} g"
        raise DataError(
            f"{where}: density times the disk's area, {got}, lies outside "
            f"[{NETWORK_MASS_MIN:g}, {FORCE_MAX:g}] g: give a mass or change density"
        )
    return m


def optional_file(path: Path) -> Path | None:
    """``path`` when it is a file, None when nothing is there; a folder or a broken link of
    that name is refused (a contact list the user meant to give is never silently
    replaced)."""
    return require_file(path) if present(path) else None


def find_contacts(
    xy: Array, radius: Array, boundaries: tuple[Boundary, ...], gap: float
) -> list[tuple[int, int]]:
    """Grain pairs within ``gap`` mean radii of touching, then grains within it of a
    boundary line (``(i, -1 - b)``), in a fixed order (by ``i``, then the other body)."""
    tol = gap * float(radius.mean()) if radius.size else 0.0
    tree = cKDTree(xy)
    reach = 2 * float(radius.max(initial=0.0)) + tol
    pairs = sorted(
        (int(a), int(b))
        for a, b in tree.query_pairs(reach)
        if math.dist(xy[a], xy[b]) <= radius[a] + radius[b] + tol
    )
    walls = [
        (int(g), -1 - b)
        for b, bd in enumerate(boundaries)
        for g in np.flatnonzero(bd.distance(xy) <= radius + tol)
    ]
    return sorted(pairs + walls, key=lambda p: (p[0], p[1] < 0, abs(p[1])))


def _overlap(net: Network, a: int, b: int) -> tuple[float, float, str]:
    """How far grain ``a`` and body ``b`` (a grain, or a boundary ``-1 - b``) overlap, the
    smaller radius, and the other body's name."""
    if b >= 0:
        overlap = net.radius[a] + net.radius[b] - math.dist(net.xy[a], net.xy[b])
        return float(overlap), float(min(net.radius[a], net.radius[b])), f"grain {net.ids[b]}"
    bd = net.boundaries[-1 - b]
    overlap = net.radius[a] - float(bd.distance(net.xy[[a]])[0])
    return float(overlap), float(net.radius[a]), f"boundary {bd.name}"


def _check_overlaps(
    net: Network, names: tuple[str, str], listed: bool, rows: Sequence[int] = ()
) -> None:
    """Refuse a contact whose bodies overlap by more than :data:`OVERLAP_MAX` of the smaller
    radius, or, for contacts a file lists (``listed``), stand that far apart; ``rows``: the
    contacts' rows in that file, for the message."""
    # only the contacts: bodies a file does not list in contact may overlap (the zigzag's
    # grains two apart do at steep angles, and its support and piston lines cut through
    # grains they do not hold)
    for k, (a, b) in enumerate((int(a), int(b)) for a, b in net.pair):
        overlap, small, other = _overlap(net, a, b)
        where = f"{names[0]} row {rows[k]}" if rows else names[0]
        if listed and -overlap > OVERLAP_MAX * small:
            raise DataError(
                f"{where}: grain {net.ids[a]} and {other} are listed in contact but "
                f"stand {-overlap:.3g} apart (more than {OVERLAP_MAX:g} of the smaller radius, "
                f"{small:.3g}): check the geometry in {names[1]}"
            )
        if overlap > OVERLAP_MAX * small:
            raise DataError(
                f"{where}: grain {net.ids[a]} and {other} overlap by {overlap:.3g} (more than "
                f"{OVERLAP_MAX:g} of the smaller radius, {small:.3g}): check the geometry in "
                f"{names[1]}"
            )


def _without_rattlers(net: Network) -> tuple[Network, tuple[int, ...]]:
    """``net`` without grains of fewer than two contacts (repeatedly), and their ids."""
    keep = np.ones(net.grains, dtype=bool)
    live = np.ones(net.contacts, dtype=bool)
    while True:
        count = np.zeros(net.grains, dtype=np.intp)
        np.add.at(count, net.pair[live, 0], 1)
        grain_j = net.pair[live, 1]
        np.add.at(count, grain_j[grain_j >= 0], 1)
        drop = keep & (count < 2)
        if not drop.any():
            break
        keep &= ~drop
        i, j = net.pair[:, 0], net.pair[:, 1]
        live &= keep[i] & ((j < 0) | keep[np.maximum(j, 0)])
    rattlers = tuple(int(g) for g in net.ids[~keep])
    new = -np.ones(net.grains, dtype=np.intp)
    new[keep] = np.arange(int(keep.sum()))
    pair = net.pair[live].copy()
    pair[:, 0] = new[pair[:, 0]]
    grain = pair[:, 1] >= 0
    pair[grain, 1] = new[pair[grain, 1]]
    out = Network(net.xy[keep], net.radius[keep], net.mass[keep], net.boundaries, pair,
                  net.mu[live], net.sense[live], net.ids[keep], net.boundary_ids)  # fmt: skip
    return out, rattlers


def read_boundaries(bp: Path) -> tuple[dict[int, int], tuple[Boundary, ...]]:
    """``boundaries.csv``: ``(id -> index, boundaries)``; ids are negative."""
    require_file(bp)
    bids: dict[int, int] = {}
    bounds: list[Boundary] = []
    for row, r in read_rows(bp, ("id", "x", "y", "nx", "ny", "mu"), ("load", "name")):
        at = f"{bp.name} row {row}"
        bid = read_id(at, "id", r["id"])
        if bid >= 0 or bid in bids:
            raise DataError(f"{at}: id must be a new negative integer (got {bid})")
        vals = [read_cell(at, c, r[c]) for c in ("x", "y", "nx", "ny", "mu")]
        load = read_cell(at, "load", r["load"]) if r.get("load") else None
        try:
            bd = Boundary((vals[0], vals[1]), (vals[2], vals[3]), vals[4], load,
                          r.get("name") or str(bid))  # fmt: skip
        except DataError as exc:
            raise DataError(f"{at}: {exc}") from None
        bids[bid] = len(bounds)
        bounds.append(bd)
    if not bounds:
        raise DataError(f"{bp.name}: no boundaries")
    return bids, tuple(bounds)


def assemble(
    grains: Array,
    ids: list[int],
    bounds: tuple[Boundary, ...],
    pair: list[tuple[int, int]],
    mu: list[float],
    sense: list[int],
    found: bool,
    names: tuple[str, str],
    boundary_ids: Sequence[int] = (),
    rows: Sequence[int] = (),
) -> Packing2D:
    """The packing from rows ``(x, y, r, mass)``, their ids and the contacts (indices; a
    boundary ``b`` as ``-1 - b``): overlaps checked (``names``: where the contacts and the
    geometry come from, for the message), rattlers set aside.  ``boundary_ids``: the
    boundaries' ids in the input (default ``-1 - b``); ``rows``: the contacts' rows in their
    file (messages name them)."""
    net = Network(
        grains[:, :2].copy(), grains[:, 2].copy(), grains[:, 3].copy(), bounds,
        np.asarray(pair, dtype=np.intp).reshape(-1, 2), np.asarray(mu, dtype=np.float64),
        np.asarray(sense, dtype=np.intp), np.asarray(ids, dtype=np.intp),
        np.asarray(boundary_ids, dtype=np.intp),
    )  # fmt: skip
    _check_overlaps(net, names, not found, rows)
    kept, rattlers = _without_rattlers(net)
    if kept.grains == 0:
        raise DataError(f"{names[1]}: every grain is a rattler (fewer than two contacts)")
    aside = float(net.mass[np.isin(net.ids, rattlers)].sum())
    return Packing2D(kept, rattlers, found, aside)


def read_plain(
    folder: str | os.PathLike[str],
    mu: float = MU_DEFAULT,
    density: float = 1.0,
    gap: float = GAP_DEFAULT,
) -> Packing2D:
    """The packing in ``folder`` (see the module docstring).

    Raises
    ------
    DataError
        A file is missing or unreadable, or a row is bad (the message names it).
    """
    root = Path(folder)
    if not root.is_dir():
        raise DataError(f"{root}: not a folder of grains.csv, boundaries.csv[, contacts.csv]")
    return read_csv_files(root / "grains.csv", root / "boundaries.csv",
                          optional_file(root / "contacts.csv"), mu, density, gap)  # fmt: skip


def read_csv_files(
    grains_csv: str | os.PathLike[str],
    boundaries_csv: str | os.PathLike[str],
    contacts_csv: str | os.PathLike[str] | None = None,
    mu: float = MU_DEFAULT,
    density: float = 1.0,
    gap: float = GAP_DEFAULT,
) -> Packing2D:
    """The packing in the plain format's files, wherever they are and however they are named
    (``contacts_csv`` None: the contacts from the geometry); :func:`read_plain` reads a folder.

    Raises
    ------
    DataError
        A file is missing or unreadable, or a row is bad (the message names it).
    """
    check_options(mu, density, gap)
    gp, bp = Path(grains_csv), Path(boundaries_csv)
    for given in (gp, bp, None if contacts_csv is None else Path(contacts_csv)):
        if given is not None:
            require_file(given)
    ids: dict[int, int] = {}
    grains: list[tuple[float, float, float, float]] = []
    for row, r in read_rows(gp, ("id", "x", "y", "r"), ("mass",)):
        at = f"{gp.name} row {row}"
        gid = read_id(at, "id", r["id"])
        if gid < 0 or gid in ids:
            raise DataError(f"{at}: id must be a new integer >= 0 (got {gid})")
        x, y, rad = (read_cell(at, c, r[c]) for c in ("x", "y", "r"))
        check_disk(at, x, y, rad)
        m = read_cell(at, "mass", r["mass"]) if r.get("mass") else disk_mass(at, density, rad)
        if not NETWORK_MASS_MIN <= m <= FORCE_MAX:
            raise DataError(
                f"{at}: mass must lie in [{NETWORK_MASS_MIN:g}, {FORCE_MAX:g}] g (got {shown(m)})"
            )
        ids[gid] = len(grains)
        grains.append((x, y, rad, m))
    if not grains:
        raise DataError(f"{gp.name}: no grains")
    bids, btuple = read_boundaries(bp)
    g = np.asarray(grains)
    pair: list[tuple[int, int]] = []
    per_mu: list[float] = []
    sense: list[int] = []
    rows: list[int] = []
    found = contacts_csv is None
    if contacts_csv is None:
        pair = find_contacts(g[:, :2], g[:, 2], btuple, gap)
        per_mu = [mu if j >= 0 else btuple[-1 - j].mu for _, j in pair]
        sense = [0] * len(pair)
    else:
        cp = Path(contacts_csv)
        seen: set[tuple[int, int]] = set()
        for row, r in read_rows(cp, ("i", "j"), ("mu", "sense")):
            at = f"{cp.name} row {row}"
            a, b = read_id(at, "i", r["i"]), read_id(at, "j", r["j"])
            if a not in ids:
                raise DataError(f"{at}: i = {a} is not a grain id")
            if (b >= 0 and b not in ids) or (b < 0 and b not in bids):
                raise DataError(f"{at}: j = {b} is not a grain or boundary id")
            if a == b:
                raise DataError(f"{at}: a grain cannot touch itself ({a})")
            key = (min(a, b), max(a, b)) if b >= 0 else (a, b)
            if key in seen:
                raise DataError(f"{at}: contact {a},{b} is given twice")
            seen.add(key)
            j = ids[b] if b >= 0 else -1 - bids[b]
            pair.append((ids[a], j))
            default = mu if b >= 0 else btuple[bids[b]].mu
            m_ = read_cell(at, "mu", r["mu"]) if r.get("mu") else default
            if m_ not in RANGES["network"]["mu"]:  # the range of --mu
                raise DataError(f"{at}: mu must lie in {RANGES['network']['mu']} (got {shown(m_)})")
            per_mu.append(m_)
            rows.append(row)
            s = read_id(at, "sense", r["sense"]) if r.get("sense") else 0
            if s not in (-1, 0, 1):
                raise DataError(f"{at}: sense must be 1, -1 or empty (got {s})")
            sense.append(s)
    source = "the geometry" if contacts_csv is None else Path(contacts_csv).name
    return assemble(g, list(ids), btuple, pair, per_mu, sense, found, (source, gp.name),
                    list(bids), rows)  # fmt: skip


def write_plain(net: Network, folder: str | os.PathLike[str]) -> Path:
    """Write ``net`` in the plain format (floats exact), contacts included; returns the
    folder.  The three files move in together, or none does.

    Raises
    ------
    MuModelError
        The folder holds :data:`ENGINE_FORCES`: the forces of an earlier packing, which would
        be read with this one wherever the contacts match.  Remove the file or choose another
        folder, and write this packing's forces after it
        (:func:`~mumodel.numeric.network.engine_forces.write_engine_forces`).
    """
    root = Path(folder)
    if os.path.lexists(root / ENGINE_FORCES):
        raise MuModelError(
            f"{root} holds {ENGINE_FORCES}, the forces of an earlier packing, which would be "
            "read with this one: remove it or choose another folder"
        )
    grains = [[int(net.ids[g]), float(net.xy[g, 0]), float(net.xy[g, 1]), float(net.radius[g]),
               float(net.mass[g])] for g in range(net.grains)]  # fmt: skip
    bounds = [
        [
            int(net.boundary_ids[b]),
            bd.point[0],
            bd.point[1],
            bd.normal[0],
            bd.normal[1],
            bd.mu,
            bd.load,
            bd.name,
        ]
        for b, bd in enumerate(net.boundaries)
    ]
    contacts = []
    for k in range(net.contacts):
        i, j = (int(v) for v in net.pair[k])
        other = int(net.ids[j]) if j >= 0 else int(net.boundary_ids[-1 - j])
        sense = int(net.sense[k]) or None
        contacts.append([int(net.ids[i]), other, float(net.mu[k]), sense])
    with staged_files(root, "folder") as stage:
        gfile, bfile, cfile = (stage.path(name) for name in PLAIN_FILES)
        write_csv(gfile, ["id", "x", "y", "r", "mass"], grains)
        write_csv(bfile, ["id", "x", "y", "nx", "ny", "mu", "load", "name"], bounds)
        write_csv(cfile, ["i", "j", "mu", "sense"], contacts)
    return root
