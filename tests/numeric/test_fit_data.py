"""Reading a measured curve: the bytes actually read are capped, every cell follows the
command line's number rule, and any CSV quirk is one line naming the row."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from cli_run import run_exit

from mumodel.numeric.errors import DataError, ParameterError
from mumodel.numeric.fit import MeasuredCurve, read_curve
from mumodel.numeric.fit.data import MAX_BYTES

HEAD = "filled_mass,apparent_mass\n"


def _one_error(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("mumodel: error: DATA ")
    assert "Traceback" not in err
    return lines[0]


@pytest.mark.parametrize("cell", ["1_5", "\u0662\u0661", "\uff15", "\u22121", "0x10", "1e"])
def test_cells_follow_the_command_line_number_rule(tmp_path: Path, cell: str) -> None:
    path = tmp_path / "d.csv"
    path.write_text(HEAD + f"10,8\n20,{cell}\n30,21\n", encoding="utf-8")
    with pytest.raises(DataError, match=r"row 2 \(line 3\): apparent_mass must be"):
        read_curve(path)


def test_a_cell_of_an_ascii_number_is_read_exactly(tmp_path: Path) -> None:
    path = tmp_path / "d.csv"
    path.write_text(HEAD + "10, 8.25\n+2e1,1.5E1\n", encoding="utf-8")
    data = read_curve(path)
    assert data.filled_mass.tolist() == [10.0, 20.0]
    assert data.apparent_mass.tolist() == [8.25, 15.0]


def test_a_quoted_line_break_in_the_last_cell(tmp_path: Path) -> None:
    path = tmp_path / "d.csv"
    path.write_text(HEAD + '10,8\n20,15\n30,"21\n"\n40,25\n', encoding="utf-8")
    data = read_curve(path)  # the cell is the number 21 with a line break around it
    assert data.apparent_mass.tolist() == [8.0, 15.0, 21.0, 25.0]
    path.write_text(HEAD + '10,8\n20,15\n30,"21\n', encoding="utf-8")  # never closed
    with pytest.raises(DataError, match=r"row 3 \(line 4\)"):
        read_curve(path)


def test_a_cell_beyond_the_csv_field_limit(tmp_path: Path) -> None:
    path = tmp_path / "d.csv"
    path.write_text(HEAD + "10,8\n20," + "1" * 200_000 + "\n", encoding="utf-8")
    with pytest.raises(DataError, match=r"line 3"):
        read_curve(path)


def test_a_long_number_cell_is_refused_by_the_number_rule(tmp_path: Path) -> None:
    path = tmp_path / "d.csv"
    path.write_text(HEAD + "10,8\n20," + "1" * 500 + "\n", encoding="utf-8")
    with pytest.raises(DataError, match=r"row 2 \(line 3\): apparent_mass must be a number of "
                       r"at most 100 characters"):  # fmt: skip
        read_curve(path)


@pytest.mark.parametrize("source", ["/dev/zero", "/dev/urandom"])
def test_devices_are_capped_by_the_bytes_read(
    capsys: pytest.CaptureFixture[str], source: str
) -> None:
    code, out, err = run_exit(capsys, "fit", source, "--model", "homogeneous")
    assert (code, out) == (2, "")
    assert f"larger than {MAX_BYTES // 2**20} MiB" in _one_error(err)


def test_a_pipe_is_capped_by_the_bytes_read(tmp_path: Path) -> None:
    """``cat big.csv | mumodel fit /dev/stdin``: the cap holds though the size is unknown."""
    script = (
        "import sys\n"
        "from mumodel.numeric.cli import main\n"
        "sys.exit(main(['fit', '/dev/stdin', '--model', 'homogeneous']))\n"
    )
    rows = b"10,8\n" * ((MAX_BYTES // 5) + 10)
    proc = subprocess.run(
        [sys.executable, "-c", script],
        input=HEAD.encode() + rows,
        capture_output=True,
        check=False,
        env=dict(os.environ, MPLBACKEND="Agg"),
    )
    assert proc.returncode == 2, proc.stderr[-400:]
    assert f"larger than {MAX_BYTES // 2**20} MiB" in _one_error(proc.stderr.decode())


def test_a_pipe_below_the_cap_is_read(tmp_path: Path) -> None:
    script = (
        "import sys\n"
        "from mumodel.numeric.fit import read_curve\n"
        "print(read_curve('/dev/stdin').size)\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", script],
        input=(HEAD + "10,8\n20,15\n30,21\n").encode(),
        capture_output=True,
        check=True,
    )
    assert proc.stdout.decode().strip() == "3"


def test_the_row_cap_is_checked_before_the_fit(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import mumodel.numeric.fit.data as data
    from mumodel.numeric.limits import DATA_MAX_BYTES

    row = "1,1\n"
    # the shortest rows past the cap fit under the byte cap, so the row cap is what refuses
    assert len(HEAD) + len(row) * (data.MAX_ROWS + 1) < DATA_MAX_BYTES
    # the reading is the same for any cap; a small one keeps the file small
    monkeypatch.setattr(data, "MAX_ROWS", 2000)
    path = tmp_path / "d.csv"
    path.write_text(HEAD + row * 2001, encoding="utf-8")
    with pytest.raises(DataError, match="more than 2000 data rows"):
        read_curve(path)
    path.write_text(HEAD + row * 2000, encoding="utf-8")
    assert read_curve(path).filled_mass.size == 2000


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ("10,1e31,1", "apparent_mass must lie in [0, 1e+30] g"),
        ("1e31,8,1", "filled_mass must lie in [0, 1e+30] g"),
        ("10,8,1e-320", "uncertainty must lie in [1e-30, 1e+30] g"),
        ("10,8,0", "uncertainty must lie in [1e-30, 1e+30] g"),
        ("10,-8,1", "apparent_mass must lie in [0, 1e+30] g"),
        # the smallest nonzero data mass: the message names the file's row like the others
        ("10,1e-31,1", "apparent_mass must be 0 or at least 1e-30 g (got 1e-31)"),
        # below the smallest double the literal reads as 0, which was accepted
        ("1e-400,8,1", "filled_mass must be a number a double holds (got 1e-400: below"),
    ],
)
def test_data_ranges_come_from_the_range_table(tmp_path: Path, row: str, message: str) -> None:
    path = tmp_path / "d.csv"
    path.write_text("filled_mass,apparent_mass,uncertainty\n" + row + "\n", encoding="utf-8")
    with pytest.raises(DataError, match=r"row 1 \(line 2\)") as exc:
        read_curve(path)
    assert message in str(exc.value)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"filled_mass": [10.0, -20.0]}, "filled_mass must lie in [0, 1e+30] g"),
        ({"apparent_mass": [8.0, -1.0]}, "apparent_mass must lie in [0, 1e+30] g"),
        ({"apparent_mass": [8.0, float("nan")]}, "apparent_mass must lie in [0, 1e+30] g"),
        ({"uncertainty": [1.0, -1.0]}, "uncertainty must lie in [1e-30, 1e+30] g"),
        ({"apparent_mass": [8.0, 9.0, 10.0]}, "apparent_mass has 3 values; filled_mass has 2"),
        ({"uncertainty": [1.0]}, "uncertainty has 1 values; filled_mass has 2"),
        ({"filled_mass": [[10.0, 20.0]]}, "filled_mass must be one-dimensional"),
    ],
)
def test_measured_curve_validates_like_the_reader(kwargs: dict[str, object], message: str) -> None:
    args: dict[str, object] = {
        "filled_mass": [10.0, 20.0],
        "apparent_mass": [8.0, 15.0],
        "uncertainty": [1.0, 1.0],
    }
    args.update(kwargs)
    with pytest.raises(ParameterError) as exc:
        MeasuredCurve(
            np.asarray(args["filled_mass"], dtype=float),
            np.asarray(args["apparent_mass"], dtype=float),
            np.asarray(args["uncertainty"], dtype=float),
        )
    assert message in str(exc.value)


def test_a_header_of_many_unknown_columns_is_quoted_short(tmp_path: Path) -> None:
    path = tmp_path / "d.csv"
    header = ",".join(f"c{k}" for k in range(100_000))
    path.write_text(header + "\n1\n", encoding="utf-8")
    with pytest.raises(DataError, match="missing column 'filled_mass'") as exc:
        read_curve(path)
    assert len(str(exc.value)) < 500  # was the whole header, 600 kB
    assert "(100000 columns)" in str(exc.value)


def test_a_dash_for_standard_input_says_to_give_dev_stdin(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """It said "DATA - does not exist"; a file named - is still read."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(DataError, match=r"^DATA -: to read standard input, give /dev/stdin$"):
        read_curve("-")
    Path("-").write_text("filled_mass,apparent_mass\n10,9\n20,17\n", "utf-8")
    assert read_curve("-").size == 2


def test_too_few_points_are_counted_in_words_that_agree(tmp_path: Path) -> None:
    from mumodel.numeric.fit import FitSetup, fit_curve

    path = tmp_path / "one.csv"
    path.write_text("filled_mass,apparent_mass\n10,9\n", "utf-8")
    with pytest.raises(DataError, match=r"has 1 point; the homogeneous model has 2 parameters"):
        fit_curve(read_curve(path), "homogeneous", FitSetup())
