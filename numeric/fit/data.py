"""Measured apparent-mass curves read from CSV, validated row by row.

The file has a header line naming the columns ``filled_mass`` and ``apparent_mass`` (g) and
optionally ``uncertainty`` (g, one standard deviation per row), in any order.  Lines that
start with ``#`` before the header are comments (the package's own CSV files carry such
lines); blank lines are skipped.  Every problem is a :class:`~mumodel.numeric.errors.DataError`
with a one-line message naming the row (data rows count from 1, lines from 1).

Examples
--------
>>> import pathlib, tempfile
>>> path = pathlib.Path(tempfile.mkdtemp()) / "d.csv"
>>> _ = path.write_text("filled_mass,apparent_mass\\n10,9.5\\n20,17.9\\n")
>>> data = read_curve(path)
>>> data.filled_mass.tolist(), data.uncertainty is None
([10.0, 20.0], True)
>>> _ = path.write_text("filled_mass,apparent_mass\\n10,nan\\n")
>>> read_curve(path)
Traceback (most recent call last):
...
mumodel.numeric.errors.DataError: ... row 1 (line 2): apparent_mass is not a finite number ...
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import DataError

__all__ = ["COLUMNS", "MAX_BYTES", "OPTIONAL_COLUMNS", "MeasuredCurve", "read_curve"]

Array = NDArray[np.float64]

COLUMNS = ("filled_mass", "apparent_mass")
"""Required columns (g)."""

OPTIONAL_COLUMNS = ("uncertainty",)
"""Optional column: one standard deviation of ``apparent_mass`` per row (g)."""

MAX_BYTES = 64 * 2**20
"""Largest data file read (64 MiB)."""


@dataclass(frozen=True)
class MeasuredCurve:
    """Apparent mass against filled mass as measured.

    Attributes
    ----------
    filled_mass, apparent_mass : ndarray (n,)
        In g, in file order.
    uncertainty : ndarray (n,) or None
        One standard deviation of each apparent mass (g), if the file gives it.
    source : str
        Where the data came from (the path).
    """

    filled_mass: Array
    apparent_mass: Array
    uncertainty: Array | None
    source: str = ""

    @property
    def size(self) -> int:
        """Number of data points."""
        return int(self.filled_mass.shape[0])


def _text(path: Path) -> str:
    where = f"DATA {path}"
    try:
        if path.is_dir():
            raise DataError(f"{where} is a directory, not a CSV file")
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise DataError(f"{where} is larger than {MAX_BYTES // 2**20} MiB")
        raw = path.read_bytes()
    except FileNotFoundError:
        raise DataError(f"{where} does not exist") from None
    except PermissionError:
        raise DataError(f"{where} cannot be read (permission denied)") from None
    except OSError as exc:
        raise DataError(f"{where} cannot be read: {exc.strerror or exc}") from None
    if b"\x00" in raw:
        raise DataError(f"{where} is a binary file, not a CSV text file")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise DataError(f"{where} is not UTF-8 text (a binary file?), not a CSV file") from None


def _number(where: str, name: str, cell: str) -> float:
    text = cell.strip()
    try:
        value = float(text)
    except ValueError:
        raise DataError(f"{where}: {name} is not a number (got {text!r})") from None
    if not math.isfinite(value):
        raise DataError(f"{where}: {name} is not a finite number (got {text!r})")
    return value


def read_curve(path: str | os.PathLike[str]) -> MeasuredCurve:
    """Read and validate a measured curve (see the module docstring for the format)."""
    p = Path(path)
    text = _text(p)
    where = f"DATA {p}"
    lines = [
        (no, line)
        for no, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise DataError(
            f"{where} is empty: expected a header line {','.join(COLUMNS)}[,uncertainty] "
            "and data rows"
        )
    rows = list(csv.reader(io.StringIO("\n".join(line for _, line in lines))))
    header = [h.strip() for h in rows[0]]
    head_no = lines[0][0]
    allowed = (*COLUMNS, *OPTIONAL_COLUMNS)
    unknown = [h for h in header if h not in allowed]
    missing = [c for c in COLUMNS if c not in header]
    if missing or unknown:
        got = ",".join(header)
        parts = [f"missing column {missing[0]!r}"] if missing else []
        parts += [f"unknown column {unknown[0]!r}"] if unknown else []
        problem = " and ".join(parts)
        raise DataError(
            f"{where}: {problem} in the header (line {head_no}: {got!r}); expected the "
            f"columns {', '.join(COLUMNS)} and optionally {OPTIONAL_COLUMNS[0]}"
        )
    dup = [h for h in header if header.count(h) > 1]
    if dup:
        raise DataError(f"{where}: column {dup[0]!r} appears twice in the header")
    if len(rows) == 1:
        raise DataError(f"{where} has a header but no data rows")
    idx = {name: header.index(name) for name in header}
    has_u = "uncertainty" in idx
    x, y, u = [], [], []
    for k, (row, (no, _)) in enumerate(zip(rows[1:], lines[1:], strict=True), start=1):
        at = f"{where} row {k} (line {no})"
        if len(row) != len(header):
            raise DataError(f"{at} has {len(row)} cells; the header has {len(header)}")
        xv = _number(at, "filled_mass", row[idx["filled_mass"]])
        yv = _number(at, "apparent_mass", row[idx["apparent_mass"]])
        if xv < 0:
            raise DataError(f"{at}: filled_mass must be >= 0 g (got {xv:g})")
        if yv < 0:
            raise DataError(f"{at}: apparent_mass must be >= 0 g (got {yv:g})")
        x.append(xv)
        y.append(yv)
        if has_u:
            uv = _number(at, "uncertainty", row[idx["uncertainty"]])
            if uv <= 0:
                raise DataError(f"{at}: uncertainty must be > 0 g (got {uv:g})")
            u.append(uv)
    return MeasuredCurve(
        np.asarray(x, dtype=np.float64),
        np.asarray(y, dtype=np.float64),
        np.asarray(u, dtype=np.float64) if has_u else None,
        str(p),
    )
