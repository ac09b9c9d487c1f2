"""Measured apparent-mass curves read from CSV, validated row by row.

The file has a header line naming the columns ``filled_mass`` and ``apparent_mass`` (g) and
optionally ``uncertainty`` (g, one standard deviation per row), in any order.  Lines that
start with ``#`` are comments (the package's own CSV files carry such lines); blank lines are
skipped.  Cells follow the command line's number rule (:mod:`mumodel.numeric.number_rule`:
``1_5`` or Arabic-Indic digits are refused) and the ranges of
``mumodel.numeric.limits.RANGES["data"]``; a quoted cell may span lines.  Every problem is a
:class:`~mumodel.numeric.errors.DataError` with a one-line message naming the row (data rows
count from 1, lines from 1).

Input is capped in the bytes actually read (:data:`MAX_BYTES`), so a pipe, ``/dev/stdin`` or
a device is capped like a file, and in rows (:data:`MAX_ROWS`); reading is one pass, linear in
the input.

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
mumodel.numeric.errors.DataError: ... row 1 (line 2): apparent_mass must be a finite number ...
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import DataError, ParameterError, given, real_array, shown
from mumodel.numeric.frozen import freeze_arrays, restore_frozen, short_repr
from mumodel.numeric.limits import DATA_MASS_MIN, DATA_MAX_BYTES, DATA_MAX_ROWS, RANGES
from mumodel.numeric.number_rule import NumberRuleError, read_number
from mumodel.numeric.text_files import read_text
from mumodel.numeric.text_files import records as csv_records

__all__ = [
    "COLUMNS",
    "MAX_BYTES",
    "MAX_ROWS",
    "OPTIONAL_COLUMNS",
    "MeasuredCurve",
    "read_curve",
]

Array = NDArray[np.float64]

COLUMNS = ("filled_mass", "apparent_mass")
"""Required columns (g)."""

OPTIONAL_COLUMNS = ("uncertainty",)
"""Optional column: one standard deviation of ``apparent_mass`` per row (g)."""

MAX_BYTES = DATA_MAX_BYTES
"""Largest data file read (64 MiB, counted in bytes read)."""

MAX_ROWS = DATA_MAX_ROWS
"""Most data rows."""


@dataclass(frozen=True)
class MeasuredCurve:
    """Apparent mass against filled mass as measured.

    Validated on construction like a file's rows (:class:`ParameterError` naming the field
    and the point): one-dimensional arrays of equal length, values in the ranges of
    ``RANGES["data"]``.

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

    __setstate__ = restore_frozen
    __repr__ = short_repr

    def __post_init__(self) -> None:
        n = None
        for name in (*COLUMNS, *OPTIONAL_COLUMNS):
            raw = getattr(self, name)
            if raw is None and name in OPTIONAL_COLUMNS:
                continue
            try:
                if not real_array(np.asarray(raw)):  # not True for 1, "0.5" for 0.5
                    raise TypeError
                # a copy: a caller's array edited later must not change validated data
                values = np.array(raw, dtype=np.float64)
            except (TypeError, ValueError):
                raise ParameterError(
                    f"{name} must be numbers, one per point (got {given(raw)})"
                ) from None
            if values.ndim != 1:
                raise ParameterError(f"{name} must be one-dimensional, one value per point")
            if n is None:
                n = values.size
            elif values.size != n:
                raise ParameterError(f"{name} has {values.size} values; filled_mass has {n}")
            interval = RANGES["data"][name]
            k = interval.first_outside(values)
            if k is not None:
                interval.check(name, float(values[k]), f" at point {k}")
            tiny = np.flatnonzero((values != 0) & (np.abs(values) < DATA_MASS_MIN))
            if tiny.size:
                k = int(tiny[0])
                raise ParameterError(_too_small(name, float(values[k]), f" at point {k}"))
            object.__setattr__(self, name, values)
        freeze_arrays(self)  # validated: no edit in place may bypass the checks

    @property
    def size(self) -> int:
        """Number of data points."""
        return int(self.filled_mass.shape[0])


def _number(at: str, name: str, cell: str) -> float:
    try:
        value = float(read_number(cell))
    except NumberRuleError as exc:
        raise DataError(f"{at}: {name} must {exc}") from None
    interval = RANGES["data"][name]
    if value not in interval:
        raise DataError(f"{at}: {name} must lie in {interval} (got {cell.strip()})")
    if value != 0 and abs(value) < DATA_MASS_MIN:
        raise DataError(f"{at}: {_too_small(name, value)}")
    return value


def _too_small(name: str, value: float, where: str = "") -> str:
    """The rule for a data mass near zero (its square would underflow in the fit)."""
    return f"{name} must be 0 or at least {DATA_MASS_MIN:g} g (got {shown(value)}{where})"


def _header(where: str, line: int, header: list[str]) -> dict[str, int]:
    allowed = (*COLUMNS, *OPTIONAL_COLUMNS)
    unknown = [h for h in header if h not in allowed]
    missing = [c for c in COLUMNS if c not in header]
    if missing or unknown:
        got = ",".join(header)
        if len(got) > 200:  # one line, also for a header of 100 000 columns
            got = got[:200] + f"... ({len(header)} columns)"
        parts = [f"missing column {missing[0]!r}"] if missing else []
        parts += [f"unknown column {unknown[0]!r}"] if unknown else []
        problem = " and ".join(parts)
        raise DataError(
            f"{where}: {problem} in the header (line {line}: {got!r}); expected the "
            f"columns {', '.join(COLUMNS)} and optionally {OPTIONAL_COLUMNS[0]}"
        )
    dup = [h for h in header if header.count(h) > 1]
    if dup:
        raise DataError(f"{where}: column {dup[0]!r} appears twice in the header")
    return {name: header.index(name) for name in header}


def read_curve(path: str | os.PathLike[str]) -> MeasuredCurve:
    """Read and validate a measured curve (see the module docstring for the format)."""
    p = Path(path)
    where = f"DATA {p}"
    if str(path) == "-" and not p.exists():  # the convention of many programs, not a file
        raise DataError(f"{where}: to read standard input, give /dev/stdin")
    records = csv_records(read_text(p, where, MAX_BYTES), where)
    first = next(records, None)
    if first is None:
        raise DataError(
            f"{where} is empty: expected a header line {','.join(COLUMNS)}[,uncertainty] "
            "and data rows"
        )
    header = [h.strip() for h in first[1]]
    idx = _header(where, first[0], header)
    names = [n for n in (*COLUMNS, *OPTIONAL_COLUMNS) if n in idx]
    columns: dict[str, list[float]] = {n: [] for n in names}
    for k, (no, row) in enumerate(records, start=1):
        at = f"{where} row {k} (line {no})"
        if k > MAX_ROWS:
            raise DataError(f"{where} has more than {MAX_ROWS} data rows (the cap of fit)")
        if len(row) != len(header):
            raise DataError(f"{at} has {len(row)} cells; the header has {len(header)}")
        for name in names:
            columns[name].append(_number(at, name, row[idx[name]]))
    if not columns["filled_mass"]:
        raise DataError(f"{where} has a header but no data rows")
    arrays = {n: np.asarray(v, dtype=np.float64) for n, v in columns.items()}
    return MeasuredCurve(
        arrays["filled_mass"], arrays["apparent_mass"], arrays.get("uncertainty"), str(p)
    )
