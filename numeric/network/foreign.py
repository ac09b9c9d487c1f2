"""Packings from other programs: LAMMPS/LIGGGHTS dumps of a 2D run, and PeGS2 output.

Both need the experiment's or the simulation's straight boundaries, which neither file holds:
a ``boundaries.csv`` of the plain format (:mod:`mumodel.numeric.network.plain`) beside them.

**LAMMPS / LIGGGHTS** (a folder with ``atoms.dump``, optionally ``pairs.dump``):

* ``atoms.dump``: a ``dump custom`` file with at least ``id x y radius`` (``z`` and ``mass``
  optional; without ``mass`` it is ``density`` times the disk's area).  The last snapshot is
  read.  A packing whose ``z`` spreads by more than 10⁻⁹ of its size is not planar: refused.
* ``pairs.dump``: a ``dump local`` of ``compute pair/gran/local`` whose first two columns are
  the ids of the two atoms (its ``id`` keyword; the forces that follow are not read).  Without
  it the grain contacts are found from the geometry; contacts with the boundaries always are
  (LAMMPS keeps wall contacts in its wall fixes, not in the dump).

**PeGS2** (a folder with ``particle_positions.txt`` and ``Adjacency_list.txt``):

* ``particle_positions.txt``: rows ``frame, id, x, y, r, edge`` in pixels, image coordinates
  (``y`` down; read with ``y`` up, the image's ``y`` negated: ``boundaries.csv`` is in that
  frame);
* ``Adjacency_list.txt``: rows ``frame, id1, id2, tangential, normal``; ``id2 = -1`` is a
  wall, taken to be the boundary nearest to the grain (a grain's second wall row, the next
  nearest: PeGS2 does not say which wall).  One frame is read (the first unless
  ``frame`` is given); the forces are data, not read into the statics.

Examples
--------
>>> import pathlib, tempfile
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = (d / "atoms.dump").write_text(
...     "ITEM: TIMESTEP\\n0\\nITEM: NUMBER OF ATOMS\\n2\\nITEM: BOX BOUNDS pp pp pp\\n"
...     "0 4\\n0 4\\n0 1\\nITEM: ATOMS id type x y z radius\\n1 1 1 1 0 1\\n2 1 3 1 0 1\\n")
>>> _ = (d / "boundaries.csv").write_text("id,x,y,nx,ny,mu\\n-1,0,0,0,1,0.5\\n")
>>> read_lammps(d).network.pair.tolist()
[[0, 1], [0, -1], [1, -1]]
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from mumodel.numeric.errors import DataError, shown
from mumodel.numeric.limits import NETWORK_DUMP_MAX_BYTES, NETWORK_LENGTH_MAX
from mumodel.numeric.network.packing import MU_DEFAULT
from mumodel.numeric.network.plain import (
    GAP_DEFAULT,
    Packing2D,
    assemble,
    check_disk,
    check_options,
    disk_mass,
    find_contacts,
    optional_file,
    read_boundaries,
    read_cell,
    read_id,
)
from mumodel.numeric.text_files import read_text, require_file

__all__ = ["read_lammps", "read_pegs2"]

PLANAR = 1e-9
"""Largest spread of ``z``, relative to the packing's size, of a planar LAMMPS packing."""


def _text(path: Path) -> list[str]:
    hint = "; keep the snapshot or the frame that is read (e.g. the dump's last, with tail)"
    return read_text(path, path.name, NETWORK_DUMP_MAX_BYTES, "a text file", hint).splitlines()


def _last_section(
    path: Path, item: str
) -> tuple[list[str], list[tuple[int, list[str]]], str | None]:
    """The columns and rows (with their line numbers) of the last ``ITEM: <item>`` block,
    and its timestep (None in a dump without ``ITEM: TIMESTEP``).  The last snapshot must be
    whole: its count (``ITEM: NUMBER OF <item>``) must match the rows and a snapshot begun
    after the block must have one, so a dump cut short by a run that stopped while writing
    is refused, not read as a smaller or an earlier packing."""
    lines = _text(path)
    starts = [k for k, ln in enumerate(lines) if ln.startswith(f"ITEM: {item}")]
    if not starts:
        raise DataError(f"{path.name}: no 'ITEM: {item}' section (not a LAMMPS dump)")
    k = starts[-1]
    steps = [c for c, ln in enumerate(lines) if ln.startswith("ITEM: TIMESTEP")]
    if steps and steps[-1] > k:
        raise DataError(f"{path.name}: the snapshot begun at line {steps[-1] + 1} has no "
                        f"'ITEM: {item}' rows (cut short?)")  # fmt: skip
    step = lines[steps[-1] + 1].strip() if steps and steps[-1] + 1 < k else None
    cols = lines[k].split()[2:]
    twice = sorted({c for c in cols if cols.count(c) > 1})
    if twice:  # which of the two would be read is a guess
        raise DataError(f"{path.name}: the {item} column {twice[0]} is given twice")
    rows = []
    for j in range(k + 1, len(lines)):
        if lines[j].startswith("ITEM:"):
            break
        if lines[j].strip():
            rows.append((j + 1, lines[j].split()))
    counts = [c for c in range(k) if lines[c].startswith(f"ITEM: NUMBER OF {item}")]
    if counts and counts[-1] + 1 < k:
        c = counts[-1] + 1
        n = read_id(f"{path.name} line {c + 1}", f"the number of {item.lower()}", lines[c])
        if n != len(rows):
            raise DataError(f"{path.name}: the last snapshot has {len(rows)} {item.lower()} "
                            f"rows where its header says {n} (cut short?)")  # fmt: skip
    return cols, rows, step


def read_lammps(
    folder: str | os.PathLike[str], mu: float = MU_DEFAULT, density: float = 1.0,
    gap: float = GAP_DEFAULT,
) -> Packing2D:  # fmt: skip
    """The packing of a LAMMPS/LIGGGHTS 2D run (see the module docstring)."""
    check_options(mu, density, gap)
    root = Path(folder)
    ap, pp = root / "atoms.dump", root / "pairs.dump"
    require_file(ap)
    bids, bounds = read_boundaries(root / "boundaries.csv")
    cols, rows, step = _last_section(ap, "ATOMS")
    need = [c for c in ("id", "x", "y", "radius") if c not in cols]
    if need:
        raise DataError(f"{ap.name}: the ATOMS columns lack {', '.join(need)}")
    at = {c: cols.index(c) for c in cols}
    ids: dict[int, int] = {}
    grains: list[tuple[float, float, float, float]] = []
    zs = []
    for line, cells in rows:
        if len(cells) != len(cols):
            raise DataError(f"{ap.name} line {line}: {len(cells)} values for {len(cols)} columns")
        where = f"{ap.name} line {line}"
        aid = read_id(where, "id", cells[at["id"]])
        if aid in ids:
            raise DataError(f"{where}: id {aid} is given twice")
        x, y, r = (read_cell(where, c, cells[at[c]]) for c in ("x", "y", "radius"))
        check_disk(where, x, y, r, "radius")
        m = (
            read_cell(where, "mass", cells[at["mass"]])
            if "mass" in at
            else disk_mass(where, density, r)
        )
        if "z" in at:
            zs.append(read_cell(where, "z", cells[at["z"]]))
            if not abs(zs[-1]) <= NETWORK_LENGTH_MAX:
                raise DataError(f"{where}: z must be at most {NETWORK_LENGTH_MAX:g} in absolute "
                                f"value (got {shown(zs[-1])})")  # fmt: skip
        ids[aid] = len(grains)
        grains.append((x, y, r, m))
    if not grains:
        raise DataError(f"{ap.name}: no atoms in the last snapshot")
    g = np.asarray(grains)
    size = float(np.ptp(g[:, :2], axis=0).max() + 2 * g[:, 2].max())
    if zs and float(np.ptp(zs)) > PLANAR * size:
        raise DataError(f"{ap.name}: the packing is not planar (z spreads by {np.ptp(zs):.3g})")
    walls = [p for p in find_contacts(g[:, :2], g[:, 2], bounds, gap) if p[1] < 0]
    if optional_file(pp) is not None:
        _, prow, pair_step = _last_section(pp, "ENTRIES")
        if None not in (step, pair_step) and step != pair_step:
            raise DataError(f"{pp.name}: its last snapshot is timestep {pair_step}, "
                            f"{ap.name}'s is {step}: they must be the same")  # fmt: skip
        seen: set[tuple[int, int]] = set()
        pairs = []
        for line, cells in prow:
            where = f"{pp.name} line {line}"
            if len(cells) < 2:
                raise DataError(f"{where}: expected the ids of two atoms")
            a, b = (read_id(where, "an atom id", c) for c in cells[:2])
            if a not in ids or b not in ids:
                raise DataError(f"{where}: atom {a} or {b} is unknown")
            key = (min(ids[a], ids[b]), max(ids[a], ids[b]))
            if key[0] == key[1] or key in seen:
                raise DataError(f"{where}: a self or repeated pair")
            seen.add(key)
            pairs.append(key)
        found = False
    else:
        pairs = [p for p in find_contacts(g[:, :2], g[:, 2], bounds, gap) if p[1] >= 0]
        found = True
    pair = sorted(pairs) + walls
    per_mu = [mu if j >= 0 else bounds[-1 - j].mu for _, j in pair]
    return assemble(g, list(ids), bounds, pair, per_mu, [0] * len(pair), found,
                    (pp.name if not found else "the geometry", ap.name), list(bids))  # fmt: skip


def read_pegs2(
    folder: str | os.PathLike[str], mu: float = MU_DEFAULT, density: float = 1.0,
    frame: int | None = None,
) -> Packing2D:  # fmt: skip
    """One frame of PeGS2 output (see the module docstring)."""
    check_options(mu, density, GAP_DEFAULT)
    root = Path(folder)
    pos, adj = root / "particle_positions.txt", root / "Adjacency_list.txt"
    for p in (pos, adj):
        require_file(p)
    bids, bounds = read_boundaries(root / "boundaries.csv")
    rows = [(k + 1, ln.replace(",", " ").split()) for k, ln in enumerate(_text(pos)) if ln.strip()]
    if not rows:
        raise DataError(f"{pos.name}: no particles")
    want = frame if frame is not None else read_id(f"{pos.name} line {rows[0][0]}", "frame",
                                                   rows[0][1][0])  # fmt: skip
    ids: dict[int, int] = {}
    grains: list[tuple[float, float, float, float]] = []
    for line, cells in rows:
        if len(cells) < 5:
            raise DataError(f"{pos.name} line {line}: expected frame, id, x, y, r[, edge]")
        where = f"{pos.name} line {line}"
        f, pid = read_id(where, "frame", cells[0]), read_id(where, "id", cells[1])
        x, y, r = (read_cell(where, c, t) for c, t in zip("xyr", cells[2:5], strict=True))
        if f != want:
            continue
        if pid in ids:
            raise DataError(f"{where}: id {pid} is given twice in frame {want}")
        check_disk(where, x, y, r)
        ids[pid] = len(grains)
        grains.append((x, -y, r, disk_mass(where, density, r)))  # image y points down
    if not grains:
        raise DataError(f"{pos.name}: no particles in frame {want}")
    g = np.asarray(grains)
    seen: set[tuple[int, int]] = set()
    pair: list[tuple[int, int]] = []
    for k, ln in enumerate(_text(adj)):
        if not ln.strip():
            continue
        cells = ln.replace(",", " ").split()
        if len(cells) < 3:
            raise DataError(f"{adj.name} line {k + 1}: expected frame, id1, id2, ...")
        where = f"{adj.name} line {k + 1}"
        f, a, b = (
            read_id(where, c, t) for c, t in zip(("frame", "id1", "id2"), cells[:3], strict=True)
        )
        if f != want:
            continue
        if a not in ids or (b >= 0 and b not in ids):
            raise DataError(f"{where}: particle {a} or {b} is not in frame {want}")
        if a == b:
            raise DataError(f"{where}: particle {a} cannot touch itself")
        if b >= 0:
            key = (min(ids[a], ids[b]), max(ids[a], ids[b]))
        else:  # a wall: the nearest boundary the grain's earlier wall rows have not taken
            away = [abs(float(bd.distance(g[[ids[a]], :2])[0]) - g[ids[a], 2]) for bd in bounds]
            free = [b for b in np.argsort(away, kind="stable") if (ids[a], -1 - int(b)) not in seen]
            if not free:
                raise DataError(f"{where}: particle {a} has more wall contacts "
                                "than there are boundaries")  # fmt: skip
            key = (ids[a], -1 - int(free[0]))
        if key not in seen:  # PeGS2 lists a contact from both grains
            seen.add(key)
            pair.append(key)
    per_mu = [mu if j >= 0 else bounds[-1 - j].mu for _, j in pair]
    return assemble(g, list(ids), bounds, pair, per_mu, [0] * len(pair), False,
                    (adj.name, pos.name), list(bids))  # fmt: skip
