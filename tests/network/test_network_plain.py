"""The plain format: round trips, contacts from the geometry, rattlers and bad rows."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from mumodel.numeric.envelope import StaticProblem
from mumodel.numeric.errors import DataError, MuModelError
from mumodel.numeric.network.engine_forces import engine_forces, write_engine_forces
from mumodel.numeric.network.plain import read_plain, write_plain
from mumodel.numeric.network.zigzag import zigzag_network

_BOUNDS = "id,x,y,nx,ny,mu,load,name\n-1,0,0,0,1,0.5,,floor\n-2,-2.2,0,1,0,0,,left\n" \
          "-3,2.2,0,-1,0,0,,right\n"  # fmt: skip


def _write(d: Path, grains: str, bounds: str = _BOUNDS, contacts: str | None = None) -> Path:
    d.mkdir(exist_ok=True)
    (d / "grains.csv").write_text(grains, encoding="utf-8")
    (d / "boundaries.csv").write_text(bounds, encoding="utf-8")
    if contacts is not None:
        (d / "contacts.csv").write_text(contacts, encoding="utf-8")
    return d


def test_the_zigzag_network_survives_a_round_trip_bit_for_bit(tmp_path: Path) -> None:
    prob = StaticProblem.build(grains=5, mu_max=0.65, sigma_max=0.25, P0=80.8)
    net = zigzag_network(prob)
    back = read_plain(write_plain(net, tmp_path / "z")).network
    assert np.array_equal(back.xy, net.xy)
    assert np.array_equal(back.mass, net.mass)
    assert np.array_equal(back.pair, net.pair)
    assert np.array_equal(back.mu, net.mu)
    assert np.array_equal(back.sense, net.sense)
    assert [b.load for b in back.boundaries] == [b.load for b in net.boundaries]


def test_contacts_come_from_the_geometry_and_rattlers_are_set_aside(tmp_path: Path) -> None:
    # a pyramid of three touching disks and a fourth disk floating above it
    h = math.sqrt(4 - 1.2**2)
    grains = f"id,x,y,r\n10,-1.2,1,1\n11,1.2,1,1\n12,0,{1 + h!r},1\n13,0,9,0.5\n"
    pk = read_plain(_write(tmp_path / "p", grains), mu=0.3)
    assert pk.rattlers == (13,)
    assert pk.found_contacts
    names = [pk.network.contact_name(k) for k in range(pk.network.contacts)]
    assert names == ["10-12", "10-floor", "10-left", "11-12", "11-floor", "11-right"]
    assert pk.network.mu.tolist() == [0.3, 0.5, 0.0, 0.3, 0.5, 0.0]
    assert pk.network.mass == pytest.approx([math.pi] * 3)  # density 1 times the area
    assert pk.rattler_weight == pytest.approx(math.pi * 0.5**2)  # the floating disk's area


def test_a_grain_on_a_rattler_is_a_rattler_too(tmp_path: Path) -> None:
    # 1 rests on 0 only, 0 on the floor only: neither has two contacts
    grains = "id,x,y,r\n0,0,1,1\n1,0,3,1\n"
    with pytest.raises(DataError, match="every grain is a rattler"):
        read_plain(_write(tmp_path / "r", grains))


def test_a_spreadsheets_byte_order_mark_and_ids_written_as_decimals_are_read(
    tmp_path: Path,
) -> None:
    grains = "\ufeffid,x,y,r\n0.0,-1.2,1,1\n1,1.2,1,1\n"  # Excel's UTF-8 with a BOM, a float id
    p = read_plain(_write(tmp_path / "bom", grains))
    assert p.network.ids.tolist() == [0, 1]
    assert p.network.contacts == 4  # each on the floor and at its wall


@pytest.mark.parametrize(
    ("grains", "contacts", "needle"),
    [
        ("id,x,y,r\n0,0,1,1\n0,2,1,1\n", None, "grains.csv row 3: id must be a new integer"),
        ("id,x,y,r\n0,0,1,nan\n", None, "grains.csv row 2: r must be a finite number"),
        ("id,x,y,r\n0,0,1,-1\n", None, "grains.csv row 2: r must be > 0"),
        ("id,x,y,r\n0,0,1,1\n1,0.5,1,1\n", None, "grain 0 and grain 1 overlap by 1.5"),
        ("id,x,y,r\n0,0,1,1\n1,2,1,1\n", "i,j\n0,7\n", "contacts.csv row 2: j = 7 is not"),
        ("id,x,y,r\n0,0,1,1\n1,2,1,1\n", "i,j\n0,1\n1,0\n", "row 3: contact 1,0 is given twice"),
        ("id,x,y,r\n0,0,1,1\n1,2,1,1\n", "i,j\n0,0\n", "row 2: a grain cannot touch itself"),
        # a listed contact between grains 1 apart (0.2 of the smaller radius)
        (
            "id,x,y,r\n0,-1.1,1,1\n1,1.1,1,1\n",
            "i,j\n0,1\n0,-1\n1,-1\n",
            "contacts.csv row 2: grain 0 and grain 1 are listed in contact but stand 0.2 apart",
        ),
        (
            "id,x,y,r\n0,0,1.5,1\n1,2,1,1\n",
            "i,j\n0,1\n0,-1\n1,-1\n",
            "contacts.csv row 3: grain 0 and boundary floor",
        ),
        ("id,x,y,r,mass\n0,0,1,1,1e-320\n", None, "grains.csv row 2: mass must lie in [1e-300"),
        ("id,x,y\n0,0,1\n", None, "grains.csv: missing column(s) r"),
        ("id,x,y,r\n0,0,1e999,1\n", None, "grains.csv row 2: y must be a finite number"),
        # the one number rule of the command line, in data cells too
        ("id,x,y,r\n0,1_0,1,1\n", None, "grains.csv row 2: x must be a number (got '1_0')"),
        ("id,x,y,r\n0,\uff15,1,1\n", None, "grains.csv row 2: x must be written with ASCII"),
        ("id,x,y,r\n1.5,0,1,1\n", None, "grains.csv row 2: id must be an integer (got '1.5')"),
        ("id,x,y,r\n9223372036854775808,0,1,1\n", None, "id must be an integer of at most"),
        # a cell beyond the header is data the reader would drop: refused, as is a short row
        ("id,x,y,r\n0,0,1,1,7\n", None, "grains.csv row 2: 5 cells for 4 columns"),
        ("id,x,y,r\n0,0,1\n", None, "grains.csv row 2: 3 cells for 4 columns"),
        ("id,x,x,r\n0,0,1,1\n", None, "grains.csv: column x is given twice"),
        # a misspelt optional column would fall back to its default (here density x area)
        ("id,x,y,r,mass_g\n0,0,1,1,5\n", None, "grains.csv: unknown column 'mass_g'"),
        (
            "id,x,y,r\n0,0,1,1\n1,2,1,1\n",
            "i,j,friction\n0,1,0.3\n",
            "contacts.csv: unknown column 'friction' (the columns are i, j, mu, sense)",
        ),
        # rows are numbered by the file's lines, blank lines counted
        ("id,x,y,r\n\n0,0,1,1\n0,2,1,1\n", None, "grains.csv row 4: id must be a new integer"),
        # and comment lines: a comment before the header is no header (it was "missing
        # column(s) id, x, y, r")
        (
            "# from a DEM run\nid,x,y,r\n# grains\n0,0,1,1\n0,2,1,1\n",
            None,
            "grains.csv row 5: id must be a new integer",
        ),
        # numpy's savetxt writes its header as a comment: the first row read as the header
        # said "column 0 is given twice"
        (
            "# id,x,y,r\n0,0,1,1\n1,2,1,1\n",
            None,
            "grains.csv: missing column(s) id, x, y, r (the header is commented out",
        ),
        pytest.param(
            "id,x,y,r\n0," + "1" * 200_000 + ",1,1\n",
            None,
            "grains.csv row 2: not valid CSV: a cell is longer than 131072 characters",
            id="a cell beyond the csv field limit",
        ),
        # squared distances would overflow (a traceback from the contact search), and so
        # would the area of a disk without a mass: refused as the row is read
        ("id,x,y,r\n0,1e300,1,1\n", None, "grains.csv row 2: x, y and r must be at most 1e+100"),
        ("id,x,y,r\n0,1e160,1,1\n1,3,1,1\n", None, "row 2: x, y and r must be at most 1e+100"),
        ("id,x,y,r\n0,1,1,1e160\n1,3,1,1\n", None, "row 2: x, y and r must be at most 1e+100"),
        (
            "id,x,y,r\n0,0,1,1\n1,2,1,1\n",
            "i,j,mu\n0,1,1e300\n0,-1,0.5\n1,-1,0.5\n",
            "contacts.csv row 2: mu must lie in [0, 100] (got 1e+300)",
        ),
    ],
)
def test_a_bad_row_is_one_line_naming_it(
    tmp_path: Path, grains: str, contacts: str | None, needle: str
) -> None:
    with pytest.raises(DataError) as info:
        read_plain(_write(tmp_path / "b", grains, contacts=contacts))
    assert needle in str(info.value)
    assert "\n" not in str(info.value)


def test_a_misspelt_load_column_is_refused_not_read_as_a_fixed_wall(tmp_path: Path) -> None:
    """Without its ``load`` column a piston would be a fixed wall: another packing."""
    bounds = _BOUNDS.replace("load", "Load")
    with pytest.raises(DataError, match=r"^boundaries\.csv: unknown column 'Load' \(the col"):
        read_plain(_write(tmp_path / "b", "id,x,y,r\n0,0,1,1\n", bounds))


def test_a_boundarys_friction_beyond_the_range_of_mu_names_its_row(tmp_path: Path) -> None:
    bounds = _BOUNDS.replace("-1,0,0,0,1,0.5,,floor", "-1,0,0,0,1,500,,floor")
    with pytest.raises(DataError) as info:
        read_plain(_write(tmp_path / "b", "id,x,y,r\n0,-1.2,1,1\n1,1.2,1,1\n", bounds))
    assert (
        str(info.value) == "boundaries.csv row 2: boundary floor: mu must lie in [0, 100] (got 500)"
    )


@pytest.mark.parametrize("density", [1e300, 1e-320])
def test_a_density_that_gives_a_mass_out_of_range_is_named(tmp_path: Path, density: float) -> None:
    with pytest.raises(DataError, match=r"grains.csv row 2: density times the disk's area") as info:
        read_plain(_write(tmp_path / "d", "id,x,y,r\n0,-1.2,1,1\n1,1.2,1,1\n"), density=density)
    assert str(info.value).endswith("give a mass or change density")


def test_a_density_whose_mass_overflows_says_so_without_inf(tmp_path: Path) -> None:
    d = _write(tmp_path / "d", "id,x,y,r\n0,-1.2,1,1e60\n1,1.2,1,1\n")
    with pytest.raises(DataError) as info:
        read_plain(d, density=1e200)
    assert "density times the disk's area, more than 1e+300 g" in str(info.value)
    assert "inf" not in str(info.value)


def test_pistons_whose_loads_overflow_together_are_refused_without_inf(tmp_path: Path) -> None:
    bounds = _BOUNDS.replace("0,,left", "0,1e308,left").replace("0,,right", "0,1e308,right")
    with pytest.raises(
        DataError
    ) as info:  # every packing's load is finite, not only a solved one's
        read_plain(_write(tmp_path / "p", "id,x,y,r\n0,-1.2,1,1\n1,1.2,1,1\n", bounds))
    assert "must add up to at most 1e+300 g (got a sum beyond the largest float)" in str(info.value)
    assert "inf" not in str(info.value)


def test_a_boundary_name_on_two_lines_is_refused(tmp_path: Path) -> None:
    """A name goes into one-line messages and tables: a line break in it would split them."""
    bounds = _BOUNDS.replace(",,floor", ',,"fl\noor"')
    with pytest.raises(DataError) as info:
        read_plain(_write(tmp_path / "n", "id,x,y,r\n0,-1.2,1,1\n1,1.2,1,1\n", bounds))
    assert str(info.value) == (
        "boundaries.csv row 2: a boundary's name must be printable text on one line "
        "(got 'fl\\noor')"
    )


@pytest.mark.parametrize("name", ["contacts.csv", "grains.csv", "boundaries.csv"])
@pytest.mark.parametrize("kind", ["a broken link", "a folder", "a device, a pipe or a socket"])
def test_a_packing_file_that_is_not_a_file_is_refused_naming_what_it_is(
    tmp_path: Path, kind: str, name: str
) -> None:
    """A contacts file is never replaced by the geometry; grains.csv and boundaries.csv
    were only "not a file"."""
    d = _write(tmp_path / "c", "id,x,y,r\n0,-1.2,1,1\n1,1.2,1,1\n")
    (d / name).unlink(missing_ok=True)
    if kind == "a folder":
        (d / name).mkdir()
    elif kind == "a broken link":
        (d / name).symlink_to(d / "my_contacts.csv")  # a typo: nothing there
    else:  # it was called "a folder or a broken link"
        (d / name).symlink_to("/dev/zero")
    with pytest.raises(DataError, match=rf"{name} is not a regular file \({kind}\)$"):
        read_plain(d)


def test_a_packing_file_beyond_the_readers_cap_is_refused_before_it_is_parsed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A file of any size was read whole: 130 MiB of grains took 2.7 GB before the first
    check."""
    from mumodel.numeric.network import plain

    d = _write(tmp_path / "big", "id,x,y,r\n0,-1.2,1,1\n1,1.2,1,1\n")
    largest = max(len(f.read_bytes()) for f in d.iterdir())  # boundaries.csv
    monkeypatch.setattr(plain, "NETWORK_MAX_BYTES", largest - 1)
    with pytest.raises(DataError, match=r"^boundaries\.csv is larger than 0 MiB"):
        read_plain(d)
    monkeypatch.setattr(plain, "NETWORK_MAX_BYTES", largest)
    assert read_plain(d).network.grains == 2


def test_engine_forces_of_contacts_the_packing_does_not_have_are_refused(
    tmp_path: Path,
) -> None:
    d = _write(tmp_path / "e", "id,x,y,r,mass\n0,-1,1,1,1\n1,1,1,1,1\n")
    rows = "i,j,N,T\n0,1,0,0\n0,-1,1,0\n1,-1,1,0\n"
    net = read_plain(d).network
    (d / "engine_forces.csv").write_text(rows, "utf-8")
    assert engine_forces(d, net) is not None
    (d / "engine_forces.csv").write_text(rows + "99,98,1,1\n", "utf-8")
    with pytest.raises(DataError, match=r"99,98 is not a contact of the packing$"):
        engine_forces(d, net)
    (d / "engine_forces.csv").write_text(rows + "1,0,1,0\n", "utf-8")  # the pair reversed
    with pytest.raises(DataError, match=r"1,0 is not a contact .*lists it as 0,1\)$"):
        engine_forces(d, net)
    # the engine wrote the whole pour: the rows of grains the reader set aside are skipped
    (d / "engine_forces.csv").write_text(rows + "7,-1,1,0\n", "utf-8")
    assert engine_forces(d, net, rattlers=(7,)) is not None
    (d / "engine_forces.csv").write_text(rows + "7,99999,1,0\n", "utf-8")  # no such body
    with pytest.raises(DataError, match=r"7,99999 is not a contact of the packing"):
        engine_forces(d, net, rattlers=(7,))


def test_engine_forces_are_matched_to_boundaries_by_their_ids(tmp_path: Path) -> None:
    # boundaries listed in the reverse order of their ids: the floor (id -1) is the third row
    bounds = "id,x,y,nx,ny,mu,load,name\n-3,2,0,-1,0,0,,right\n-2,0,0,1,0,0,,left\n" \
             "-1,0,0,0,1,0,,floor\n"  # fmt: skip
    d = _write(tmp_path / "e", "id,x,y,r,mass\n0,1,1,1,1\n", bounds)
    (d / "engine_forces.csv").write_text("i,j,N,T\n0,-1,1,0\n0,-2,0,0\n0,-3,0,0\n", "utf-8")
    net = read_plain(d).network
    x = engine_forces(d, net)
    assert x is not None
    on = {net.contact_name(k): float(x[k]) for k in range(net.contacts)}
    assert on == {"0-floor": 1.0, "0-left": 0.0, "0-right": 0.0}


def test_the_files_boundary_ids_are_kept_when_written_again(tmp_path: Path) -> None:
    bounds = "id,x,y,nx,ny,mu\n-7,0,0,0,1,0.5\n-4,-2.2,0,1,0,0\n"
    d = _write(tmp_path / "a", "id,x,y,r\n3,-1.2,1,1\n", bounds, "i,j\n3,-7\n3,-4\n")
    net = read_plain(d).network
    out = write_plain(net, tmp_path / "b")
    rows = (out / "boundaries.csv").read_text("utf-8").splitlines()[1:]
    assert [r.split(",")[0] for r in rows] == ["-7", "-4"]
    contacts = (out / "contacts.csv").read_text("utf-8").splitlines()[1:]
    assert [r.split(",")[:2] for r in contacts] == [["3", "-7"], ["3", "-4"]]
    write_engine_forces(net, [2.0, 0.5], [0.0, 0.0], out / "engine_forces.csv")
    x = engine_forces(out, read_plain(out).network)
    assert x is not None
    assert x.tolist() == [2.0, 0.5, 0.0, 0.0]


def test_a_packing_is_not_written_beside_the_forces_of_another(tmp_path: Path) -> None:
    """An earlier packing's engine_forces.csv was read with the new one wherever the
    contacts matched (the same grains with other masses: the forces of the old weights)."""
    net = zigzag_network(StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25))
    out = write_plain(net, tmp_path / "z")
    forces = np.ones(net.contacts)
    write_engine_forces(net, forces, 0 * forces, out / "engine_forces.csv")
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    with pytest.raises(MuModelError, match=r"holds engine_forces\.csv, the forces of an earlier"):
        write_plain(net, out)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_the_three_files_move_in_together_or_not_at_all(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from mumodel.numeric.io import write_csv as real

    net = zigzag_network(StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25))

    def full_disk(target: Path, columns: list[str], rows: list[list[object]]) -> Path:
        if Path(target).name == "contacts.csv":
            raise OSError(28, "No space left on device")
        return real(target, columns, rows)

    monkeypatch.setattr("mumodel.numeric.network.plain.write_csv", full_disk)
    with pytest.raises(OSError, match="No space left"):
        write_plain(net, tmp_path / "z")
    assert list(tmp_path.iterdir()) == []  # the folder made for it is gone too


def test_two_boundaries_of_one_name_are_refused(tmp_path: Path) -> None:
    # a name labels the boundary's contacts and its load: two walls named alike would merge
    bounds = _BOUNDS.replace(",left", ",wall").replace(",right", ",wall")
    with pytest.raises(DataError, match="two boundaries are named 'wall'"):
        read_plain(_write(tmp_path / "w", "id,x,y,r\n0,-1.2,1,1\n", bounds))


@pytest.mark.parametrize(("alpha", "top_alpha"), [(80.0, None), (60.0, 30.0), (45.0, 85.0)])
def test_a_steep_zigzag_survives_a_round_trip(
    tmp_path: Path, alpha: float, top_alpha: float | None
) -> None:
    # grains two apart overlap at steep angles and the support and piston lines cut through
    # grains they do not hold: bodies a file does not list in contact are not checked
    prob = StaticProblem.build(grains=20, mu_max=0.65, sigma_max=0.25, alpha_deg=alpha,
                               top_alpha_deg=top_alpha)  # fmt: skip
    net = zigzag_network(prob)
    back = read_plain(write_plain(net, tmp_path / "z")).network
    assert np.array_equal(back.pair, net.pair)


@pytest.mark.parametrize("ids", [[2], [-1, -2, -3], [-3, -3]])
def test_boundary_ids_must_be_negative_distinct_and_one_per_boundary(ids: list[int]) -> None:
    from mumodel.numeric.network.packing import Boundary, Network

    # two boundaries: [2] is a grain's id, three ids are one too many, [-3, -3] a repeat
    walls = tuple(Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name=f"w{k}") for k in range(2))
    if ids == [2]:
        walls = walls[:1]
    with pytest.raises(DataError, match="boundary_ids must be"):
        Network(np.array([[0.0, 1.0]]), np.ones(1), np.ones(1), walls, np.array([[0, -1]]),
                np.array([0.5]), np.zeros(1, dtype=np.intp), np.zeros(1, dtype=np.intp),
                np.array(ids))  # fmt: skip


def test_a_written_packing_reads_back_with_the_same_bits(tmp_path: Path) -> None:
    """A normal normalised again on reading changed its last bits, though the files are
    written with floats exact."""
    from mumodel.numeric.network.packing import Boundary, Network

    slant = Boundary((0.0, 0.0), (0.1, 1.0), 0.5, name="slant")  # normalised once, here
    wall = Boundary((-1.0, 0.0), (1.0, 0.0), 0.3, name="left")
    net = Network.build([(0.0, 1.0, 1.0, 2.0)], [slant, wall], [(0, -1), (0, -2)])
    back = read_plain(write_plain(net, tmp_path / "p")).network
    assert [b.normal for b in back.boundaries] == [b.normal for b in net.boundaries]
    assert [b.name for b in back.boundaries] == ["slant", "left"]


@pytest.mark.parametrize("name", [" floor", "floor ", "   "])
def test_a_boundary_name_with_spaces_at_its_ends_is_refused(name: str) -> None:
    """The reader strips cells: ' floor ' came back as 'floor', and 'floor' beside 'floor '
    was written but could not be read ("two boundaries are named 'floor'")."""
    from mumodel.numeric.network.packing import Boundary

    with pytest.raises(DataError, match="must not begin or end with a space"):
        Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name=name)


@pytest.mark.parametrize(
    ("normal", "needle"),
    [([2.0, 5.0, 1.0], "normal must be 2 numbers of at most 1e+300 g"),
     ([float("nan"), 1.0], "normal must be 2 numbers"), (2.0, "normal must be 2 numbers"),
     (["2", "1"], "normal must be 2 numbers"), ([1e305, 1.0], "of at most 1e+300 g"),
     ([-1.0, 1.0], "normal must be >= 0: contact 0-1 is in tension")],
)  # fmt: skip
def test_engine_forces_are_checked_before_they_are_written(
    tmp_path: Path, normal: object, needle: str
) -> None:
    """Each was written (truncated, an empty cell, in tension) into a file the reader refused."""
    from mumodel.numeric.errors import ParameterError

    net = read_plain(_write(tmp_path / "e", "id,x,y,r,mass\n0,-1,1,1,1\n1,1,1,1,1\n")).network
    net = type(net)(net.xy, net.radius, net.mass, net.boundaries, net.pair[:2], net.mu[:2],
                    net.sense[:2], net.ids, net.boundary_ids)  # fmt: skip
    with pytest.raises(ParameterError, match=re.escape(needle)):
        write_engine_forces(net, normal, [0.0, 0.0], tmp_path / "f.csv")  # type: ignore[arg-type]
    assert not (tmp_path / "f.csv").exists()
