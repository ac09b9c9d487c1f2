"""Packings from LAMMPS dumps and PeGS2 output, written here: the same network as the plain
format gives, and bad files in one line."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from mumodel.numeric.errors import DataError
from mumodel.numeric.network.foreign import read_lammps, read_pegs2
from mumodel.numeric.network.plain import read_plain

H = math.sqrt(4 - 1.2**2)
PYRAMID = [(10, -1.2, 1.0, 1.0), (11, 1.2, 1.0, 1.0), (12, 0.0, 1.0 + H, 1.0)]
BOUNDS = "id,x,y,nx,ny,mu,load,name\n-1,0,0,0,1,0.5,,floor\n-2,-2.2,0,1,0,0.2,,left\n" \
         "-3,2.2,0,-1,0,0.2,,right\n"  # fmt: skip


def _plain(d: Path) -> Path:
    d.mkdir()
    rows = "".join(f"{i},{x!r},{y!r},{r!r}\n" for i, x, y, r in PYRAMID)
    (d / "grains.csv").write_text("id,x,y,r\n" + rows, encoding="utf-8")
    (d / "boundaries.csv").write_text(BOUNDS, encoding="utf-8")
    return d


def _lammps(d: Path, pairs: bool, z: float = 0.0) -> Path:
    d.mkdir()
    atoms = "".join(
        f"{i} 1 {x!r} {y!r} {z if i == 12 else 0.0!r} {r!r}\n" for i, x, y, r in PYRAMID
    )
    text = ("ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp pp pp\n"
            "-3 3\n0 5\n-1 1\nITEM: ATOMS id type x y z radius\n")  # fmt: skip
    early = "".join(f"{i} 1 {x + 10!r} {y!r} 0.0 {r!r}\n" for i, x, y, r in PYRAMID)
    (d / "atoms.dump").write_text(text.replace("100", "0") + early + text + atoms)  # two steps
    if pairs:
        (d / "pairs.dump").write_text(
            "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS pp pp pp\n"
            "-3 3\n0 5\n-1 1\nITEM: ENTRIES c_p[1] c_p[2] c_p[3] c_p[4]\n12 10 0 0.3\n"
            "11 12 0 0.3\n"
        )
    (d / "boundaries.csv").write_text(BOUNDS, encoding="utf-8")
    return d


def _pegs2(d: Path) -> Path:
    d.mkdir()
    # image coordinates: y down; two frames, the second shifted (it must not be read)
    pos = "".join(f"1,{i},{x!r},{-y!r},{r!r},0\n" for i, x, y, r in PYRAMID)
    pos += "".join(f"2,{i},{x + 50!r},{-y!r},{r!r},0\n" for i, x, y, r in PYRAMID)
    (d / "particle_positions.txt").write_text(pos, encoding="utf-8")
    adj = ("1,10,12,0.1,0.6\n1,12,10,-0.1,0.6\n1,11,12,0.1,0.6\n1,10,-1,0,1.5\n"
           "1,11,-1,0,1.5\n1,10,-1,0,0.4\n1,11,-1,0,0.4\n2,10,11,0,1\n")  # fmt: skip
    (d / "Adjacency_list.txt").write_text(adj, encoding="utf-8")
    (d / "boundaries.csv").write_text(BOUNDS, encoding="utf-8")
    return d


def _contacts(pk: object) -> set[str]:
    net = pk.network  # type: ignore[attr-defined]
    return {net.contact_name(k) for k in range(net.contacts)}


@pytest.mark.parametrize("pairs", [False, True])
def test_a_lammps_run_gives_the_plain_formats_network(tmp_path: Path, pairs: bool) -> None:
    want = read_plain(_plain(tmp_path / "plain"))
    got = read_lammps(_lammps(tmp_path / "lmp", pairs))
    assert np.array_equal(got.network.xy, want.network.xy)  # the last snapshot
    assert _contacts(got) == _contacts(want)
    assert got.found_contacts is not pairs


def test_pegs2_gives_the_plain_formats_network_with_walls_by_proximity(tmp_path: Path) -> None:
    want = read_plain(_plain(tmp_path / "plain"))
    got = read_pegs2(_pegs2(tmp_path / "pegs"))
    assert np.allclose(got.network.xy, want.network.xy)  # frame 1, y flipped back up
    # 10-12 listed from both grains; each grain's two -1 rows: its two nearest boundaries
    assert _contacts(got) == {"10-12", "11-12", "10-floor", "11-floor", "10-left", "11-right"}


def test_a_packing_that_is_not_planar_is_refused(tmp_path: Path) -> None:
    with pytest.raises(DataError, match=r"atoms\.dump: the packing is not planar"):
        read_lammps(_lammps(tmp_path / "lmp", False, z=0.5))


@pytest.mark.parametrize(
    ("z", "x", "needle"),
    [
        (1e308, -1.2, "line 24: z must be at most 1e+100 in absolute value (got 1e+308)"),
        (0.0, 1e200, "line 22: x, y and radius must be at most 1e+100 in absolute value"),
    ],
)
def test_coordinates_beyond_the_length_cap_name_their_line(
    tmp_path: Path, z: float, x: float, needle: str
) -> None:
    """Far beyond it the spread of z and the contact search overflowed: a warning, inf in
    the message, a traceback from SciPy."""
    d = _lammps(tmp_path / "lmp", False, z=z)
    text = (d / "atoms.dump").read_text(encoding="utf-8")
    (d / "atoms.dump").write_text(text.replace("\n10 1 -1.2 ", f"\n10 1 {x!r} "), "utf-8")
    with pytest.raises(DataError) as info:
        read_lammps(d)
    assert needle in str(info.value)
    assert "inf" not in str(info.value)


def test_a_column_given_twice_in_a_dump_is_refused_not_read_from_its_first(
    tmp_path: Path,
) -> None:
    d = _lammps(tmp_path / "lmp", False)
    dump = d / "atoms.dump"
    dump.write_text(dump.read_text().replace("z radius", "radius radius"))
    with pytest.raises(DataError, match=r"^atoms\.dump: the ATOMS column radius is given twice$"):
        read_lammps(d)


def test_an_unknown_atom_in_the_pairs_names_the_line(tmp_path: Path) -> None:
    d = _lammps(tmp_path / "lmp", True)
    (d / "pairs.dump").write_text("ITEM: ENTRIES c_p[1] c_p[2]\n12 99\n", encoding="utf-8")
    with pytest.raises(DataError, match=r"pairs\.dump line 2: atom 12 or 99 is unknown"):
        read_lammps(d)


def test_a_dump_cut_short_is_refused_not_read_as_a_smaller_packing(tmp_path: Path) -> None:
    d = _lammps(tmp_path / "lmp", False)
    text = (d / "atoms.dump").read_text(encoding="utf-8")
    (d / "atoms.dump").write_text(text[: text.rindex("\n12 ")], encoding="utf-8")
    with pytest.raises(DataError, match=r"2 atoms rows where its header says 3 \(cut short\?\)"):
        read_lammps(d)


def test_a_dump_cut_after_a_snapshots_header_is_refused_not_read_as_the_one_before(
    tmp_path: Path,
) -> None:
    d = _lammps(tmp_path / "lmp", False)
    with (d / "atoms.dump").open("a", encoding="utf-8") as fh:
        fh.write("ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n3\n")
    with pytest.raises(DataError, match=r"the snapshot begun at line \d+ has no 'ITEM: ATOMS'"):
        read_lammps(d)


def test_pairs_of_another_timestep_than_the_atoms_are_refused(tmp_path: Path) -> None:
    d = _lammps(tmp_path / "lmp", True)
    text = (d / "pairs.dump").read_text(encoding="utf-8")
    (d / "pairs.dump").write_text(text.replace("TIMESTEP\n100", "TIMESTEP\n90"), "utf-8")
    with pytest.raises(DataError, match=r"pairs\.dump: its last snapshot is timestep 90, atoms"):
        read_lammps(d)


@pytest.mark.parametrize(
    ("entries", "needle"),
    [
        ("12\n", "pairs.dump line 2: expected the ids of two atoms"),
        ("12.5 10\n", "pairs.dump line 2: an atom id must be an integer (got '12.5')"),
    ],
)
def test_a_bad_pairs_row_names_its_line(tmp_path: Path, entries: str, needle: str) -> None:
    d = _lammps(tmp_path / "lmp", True)
    (d / "pairs.dump").write_text("ITEM: ENTRIES c_p[1] c_p[2]\n" + entries, encoding="utf-8")
    with pytest.raises(DataError) as info:
        read_lammps(d)
    assert needle in str(info.value)


@pytest.mark.parametrize(
    ("row", "needle"),
    [
        ("1,12,12,0,1\n", "Adjacency_list.txt line 9: particle 12 cannot touch itself"),
        ("1,10.5,12,0,1\n", "Adjacency_list.txt line 9: id1 must be an integer (got '10.5')"),
    ],
)
def test_a_bad_pegs2_contact_names_its_line(tmp_path: Path, row: str, needle: str) -> None:
    d = _pegs2(tmp_path / "pegs")
    with (d / "Adjacency_list.txt").open("a", encoding="utf-8") as fh:
        fh.write(row)
    with pytest.raises(DataError) as info:
        read_pegs2(d)
    assert needle in str(info.value)


@pytest.mark.parametrize("name", ["atoms.dump", "boundaries.csv"])
def test_a_lammps_file_that_is_not_a_file_is_named_for_what_it_is(
    tmp_path: Path, name: str
) -> None:
    """A boundaries.csv that was a folder read "is missing"; an atoms.dump that was one sent
    the folder to the plain reader ("grains.csv is missing")."""
    from mumodel.numeric.network.study import read_packing

    d = _lammps(tmp_path / "l", pairs=False)
    (d / name).unlink()
    (d / name).mkdir()
    with pytest.raises(DataError, match=rf"{name} is not a regular file \(a folder\)$"):
        read_packing(d)


def test_a_dump_beyond_its_readers_cap_says_to_keep_the_snapshot_that_is_read(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from mumodel.numeric.network import foreign

    d = _lammps(tmp_path / "l", pairs=False)
    size = len((d / "atoms.dump").read_bytes())
    monkeypatch.setattr(foreign, "NETWORK_DUMP_MAX_BYTES", size - 1)
    with pytest.raises(DataError, match=r"^atoms\.dump is larger than .*; keep the snapshot"):
        read_lammps(d)
    monkeypatch.setattr(foreign, "NETWORK_DUMP_MAX_BYTES", size)
    assert read_lammps(d).network.grains == 3
