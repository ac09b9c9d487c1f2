"""Shared argument types and output writers of the command line.

Numbers on the command line follow the one rule of :mod:`mumodel.numeric.number_rule` (README,
"Numbers"), which data files follow too.  A value that starts with ``-`` is a (negative)
number, never an option name, so ``--overweight -inf`` reaches the range check.

Standard output is written by :func:`emit`: tables, CSV and the large parts of JSON are
streamed row by row (never built as one string), and every float is checked to be finite
*before* the first byte is written; a non-finite number is an
:class:`~mumodel.numeric.errors.InternalError`, so no command prints ``inf`` or ``NaN``.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
from collections.abc import Iterable, Iterator, Mapping, Sequence
from typing import Any, TextIO

import numpy as np

from mumodel.numeric.errors import InternalError, ParameterError
from mumodel.numeric.formats import TABLE_FORMATS
from mumodel.numeric.interrupt import raise_if_interrupted
from mumodel.numeric.limits import RANGES, SEED_MAX, Interval
from mumodel.numeric.number_rule import (
    FLOAT,
    INT,
    MAX_CHARS,
    NONFINITE,
    NumberRuleError,
    read_number,
)

__all__ = [
    "FLAGS",
    "FORMATS",
    "OPTIONS",
    "Broadcast",
    "Records",
    "add_apparent_argument",
    "add_cache_argument",
    "add_options",
    "add_quiet_argument",
    "emit",
    "emit_columns",
    "emit_properties",
    "finite_float",
    "float_list",
    "interval_float",
    "one_line",
    "out_path",
    "parse_number",
    "positive_float",
    "positive_int",
    "ranged",
    "render_table",
    "require_finite",
    "seed_int",
    "write_out",
]

FORMATS = TABLE_FORMATS


def parse_number(name: str, text: str, integer: bool = False) -> float | int:
    """Parse ``text`` by the number rule (:mod:`mumodel.numeric.number_rule`); errors name ``name``.

    Examples
    --------
    >>> parse_number("--mass", "-1.5e3")
    -1500.0
    >>> parse_number("--grains", "\\uff15", integer=True)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: --grains must be written with ASCII digits with '-' ...
    """
    try:
        return read_number(text, integer)
    except NumberRuleError as exc:
        raise argparse.ArgumentTypeError(f"{name} must {exc}") from None


def add_apparent_argument(p: argparse.ArgumentParser) -> None:
    """``--apparent normal|vertical`` (see ``mumodel.numeric.result.APPARENT_MASS_CONVENTIONS``)."""
    p.add_argument(
        "--apparent",
        choices=("normal", "vertical"),
        default="normal",
        help="apparent mass as the normal force P (default) or the vertical load theta P",
    )


def add_quiet_argument(p: Any) -> None:
    """``--quiet``: no progress bar (progress goes to standard error, only on a terminal)."""
    p.add_argument(
        "--quiet",
        action="store_true",
        help="no progress bar (shown on stderr only when it is a terminal; never on stdout)",
    )


def add_cache_argument(p: argparse.ArgumentParser) -> None:
    """``--no-cache``: compute the audit even where the cache folder holds it."""
    p.add_argument(
        "--no-cache",
        action="store_true",
        help="compute the audit even when an earlier run of this version on the same paper "
        "left its entries in the cache folder (MUMODEL_CACHE_DIR, default the user's cache "
        "folder for mumodel; MUMODEL_NO_CACHE=1 turns it off)",
    )


def one_line(text: object) -> str:
    """``text`` on one line, its runs of white space as single spaces."""
    return " ".join(str(text).split())


def out_path(text: str) -> str:
    """argparse type of ``--out``: any path but the empty string, which the file system would
    take for the current folder."""
    if not text:
        raise argparse.ArgumentTypeError("out must name a file or folder (got an empty string)")
    return text


def finite_float(name: str) -> Any:
    """argparse type: a finite float; the error names ``name``."""

    def parse(text: str) -> float:
        return float(parse_number(name, text))

    return parse


def positive_float(name: str, zero: bool = False) -> Any:
    """argparse type: a finite float > 0 (``zero``: >= 0).

    Examples
    --------
    >>> positive_float("mass")("10")
    10.0
    >>> positive_float("mass")("-2")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: mass must be a finite number > 0 (got -2)
    """

    def parse(text: str) -> float:
        value = float(parse_number(name, text))
        if value < 0 or (value == 0 and not zero):
            raise argparse.ArgumentTypeError(
                f"{name} must be a finite number {'>=' if zero else '>'} 0 (got {text.strip()})"
            )
        return value

    return parse


def interval_float(name: str, interval: Interval) -> Any:
    """argparse type: a float in ``interval``; the error names ``name`` and the interval.

    Examples
    --------
    >>> interval_float("--mu", Interval(0.0, 1e6))("-1")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: --mu must lie in [0, 1e+06] (got -1)
    """

    def parse(text: str) -> float:
        s = text.strip()
        infinite = NONFINITE.fullmatch(s) and not s.lower().endswith("nan")
        if infinite or (FLOAT.fullmatch(s) and math.isinf(float(s))):
            raise argparse.ArgumentTypeError(f"{name} must lie in {interval} (got {s})")
        value = float(parse_number(name, text))
        if value not in interval:
            raise argparse.ArgumentTypeError(f"{name} must lie in {interval} (got {s})")
        return value

    return parse


def ranged(command: str, option: str) -> Any:
    """argparse type of ``--option`` of ``command``, from the range table
    (:data:`mumodel.numeric.limits.RANGES`).

    Examples
    --------
    >>> ranged("envelope", "mu-max")("1e15")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: --mu-max must lie in [0, 100] (got 1e15)
    """
    interval = RANGES[command][option]
    if interval.integer:
        return positive_int(f"--{option}", int(interval.hi), minimum=int(interval.lo))
    return interval_float(f"--{option}", interval)


OPTIONS: dict[str, str] = {
    "grains": "number of grains",
    "mass": "grain mass",
    "alpha": "contact angle",
    "mu": "friction coefficient",
    "mu-b": "profile amplitude b",
    "mu-c": "profile decay c",
    "sigma": "wall friction",
    "overweight": "P0 (normal force of the top contact)",
    "top-mu": "friction of the top contact",
    "top-alpha": "angle of the top contact",
    "mu-max": "Coulomb bound of the contacts",
    "sigma-max": "Coulomb bound of the walls",
    "top-mu-max": "friction bound of the top contact",
    "rolling": "rolling resistance R",
    "force-cap": "the largest magnitude X of every force coordinate",
    "chains": "independent chains",
    "samples": "recorded draws per chain",
    "ess": "target E of bulk and tail ESS (with R-hat <= 1.01)",
    "max-steps": "step cap",
    "workers": "worker processes",
    "width": "inner width of the box",
    "polydispersity": "relative spread p of the radii (uniform in r(1-p) to r(1+p))",
    "load": "a piston on top pressing with this load",
    "density": "mass per unit area for grains without a mass",
    "gap": "contacts found from the geometry when contacts.csv is absent: gaps up to this",
    "configs": "configurations K",
    "bins": "histogram bins per depth",
    "chunk": "configurations per chunk",
    "timeout": "hard bound in seconds on all work on the formula",
}
"""The words of every ranged option's help, the same for every command that takes it;
:func:`add_options` adds its range (:data:`~mumodel.numeric.limits.RANGES`), the command's
note and the default."""

UNSET = {
    "top-mu": "the bulk mu",
    "top-alpha": "--alpha",
    "top-mu-max": "--mu-max",
    "load": "no piston",
    "gap": "1e-3",
    "rolling": "no rolling resistance",
    "workers": "the usable cores",
}
"""What an option that defaults to ``None`` stands for, where it stands for something."""

METAVARS = {"force-cap": "X", "samples": "K", "ess": "E", "rolling": "R"}


FLAGS = {k: f"--{k}" for k in ("grains", "mass", "overweight", "mu", "sigma")}
FLAGS |= {"b": "--mu-b", "c": "--mu-c", "mu_w": "--mu-w", "force_cap": "--force-cap"}
FLAGS |= {"top_mu": "--top-mu", "top_alpha_deg": "--top-alpha", "fit_sigma": "--fit-sigma"}
FLAGS |= {"model": "--model"}
"""The option of each parameter the library's checks name
(:data:`~mumodel.numeric.limits.PARAMETERS`, :data:`~mumodel.numeric.fit.model.FIT_PARAMETERS`):
the command line passes it for them."""


def _shown(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def add_options(
    p: Any, command: str, defaults: Mapping[str, Any], notes: Mapping[str, str] | None = None
) -> None:
    """Add ``--NAME`` for each NAME of ``defaults`` (NAME -> its default) to ``p``.

    The type and the range are those of ``RANGES[command][NAME]``; the help is the words of
    :data:`OPTIONS`, the range, ``notes[NAME]`` and the default.  A command's options are
    declared here once, however many commands take them.

    Examples
    --------
    >>> p = argparse.ArgumentParser()
    >>> add_options(p, "kj", {"alpha": 45.0})
    >>> p.parse_args(["--alpha", "30"]).alpha, p._actions[-1].help
    (30.0, 'contact angle, in [1e-300, 90) degrees (default 45)')
    """
    for name, default in defaults.items():
        interval = RANGES[command][name]
        text = f"{OPTIONS[name]}, {'' if interval.integer else 'in '}{interval}"
        if notes and name in notes:
            text += f"; {notes[name]}"
        if default is not None:
            text += f" (default {_shown(default)})"
        elif name in UNSET:
            text += f" (default: {UNSET[name]})"
        p.add_argument(
            f"--{name}",
            type=ranged(command, name),
            default=default,
            metavar=METAVARS.get(name),
            help=text,
        )


def positive_int(name: str, maximum: int | None = None, minimum: int = 1) -> Any:
    """argparse type: an integer >= ``minimum`` (default 1) and <= ``maximum``."""
    hi = f", <= {maximum}" if maximum is not None else ""

    def parse(text: str) -> int:
        s = text.strip()
        if not s.isascii() or len(s) > MAX_CHARS:
            parse_number(name, s, integer=True)  # raises the rule's message
        if not INT.fullmatch(s):
            raise argparse.ArgumentTypeError(
                f"{name} must be an integer >= {minimum}{hi} (got {text!r})"
            )
        value = int(s)
        if value < minimum or (maximum is not None and value > maximum):
            raise argparse.ArgumentTypeError(
                f"{name} must be an integer >= {minimum}{hi} (got {text.strip()})"
            )
        return value

    return parse


def seed_int(name: str) -> Any:
    """argparse type: an integer in [0, 2**128 - 1] (a random seed)."""
    return positive_int(name, SEED_MAX, minimum=0)


LIST_MAX = 1_000_000
"""Most values one list option (``a,b,c`` or ``START:STOP:NUM``) may hold."""


def float_list(name: str, maximum: int = LIST_MAX, interval: Interval | None = None) -> Any:
    """argparse type: ``a,b,c`` or ``START:STOP:NUM`` (NUM points, both ends included), each
    in ``interval`` when one is given."""
    base = finite_float(name) if interval is None else interval_float(name, interval)

    def parse(text: str) -> list[float]:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise argparse.ArgumentTypeError(
                    f"{name} range must be START:STOP:NUM (got {text!r})"
                )
            start, stop = float(base(parts[0])), float(base(parts[1]))
            num = positive_int(f"{name} NUM", maximum)(parts[2])
            if num == 1:
                return [start]
            with np.errstate(all="ignore"):
                values = np.linspace(start, stop, num)
            if not np.all(np.isfinite(values)):
                raise argparse.ArgumentTypeError(
                    f"{name} range START:STOP must span less than the largest double"
                )
            return [float(v) for v in values]
        items = text.split(",")
        if not text.strip():
            raise argparse.ArgumentTypeError(f"{name} must list at least one number")
        if len(items) > maximum:
            raise argparse.ArgumentTypeError(f"{name} must list at most {maximum} numbers")
        if any(not s.strip() for s in items):
            raise argparse.ArgumentTypeError(
                f"{name} must be numbers separated by commas (empty item in {text!r})"
            )
        return [float(base(s)) for s in items]

    return parse


# ---------------------------------------------------------------------------- output


def _fmt(value: Any, digits: int = 10) -> str:
    if value is None:  # no value (an unbounded maximum): as the column envelope writes it
        return "none"
    if isinstance(value, float):
        text = f"{value:.{digits}g}"
        return "0" if text == "-0" else text
    return str(value)


def render_table(columns: Sequence[str], rows: Sequence[Sequence[Any]], digits: int = 10) -> str:
    """The right-aligned plain-text table :func:`emit` writes, as one string.

    Examples
    --------
    >>> print(render_table(["a", "b"], [[1, 2.5]]))
    a    b
    1  2.5
    """
    buf = io.StringIO()
    emit("table", columns, rows, {}, out=buf, digits=digits)
    return buf.getvalue().removesuffix("\n")


_CHUNK = 8192


class Broadcast:
    """A column of one value per grid row or per grid column, laid out over a grid of
    ``shape`` row after row without being stored: ``axis=0`` repeats each of ``values`` for a
    whole row, ``axis=1`` repeats ``values`` in every row.  Slices are NumPy arrays.

    Examples
    --------
    >>> col = Broadcast(np.array([1.0, 2.0]), (2, 3), axis=0)
    >>> len(col), col[1:5].tolist()
    (6, [1.0, 1.0, 2.0, 2.0])
    """

    def __init__(self, values: Any, shape: tuple[int, int], axis: int) -> None:
        self.values = np.asarray(values)
        self.axis = axis
        view = self.values[:, None] if axis == 0 else self.values[None, :]
        self.grid = np.broadcast_to(view, shape)
        self.dtype = self.values.dtype

    def __len__(self) -> int:
        return int(self.grid.size)

    def __getitem__(self, rows: slice) -> Any:
        return self.grid.flat[rows]  # a copy of those rows only

    def first_nonfinite(self) -> int | None:
        """The first row whose value is not finite, or ``None``."""
        if self.dtype.kind not in "fc" or bool(np.all(np.isfinite(self.values))):
            return None
        j = int(np.argmax(~np.isfinite(self.values)))
        return j * self.grid.shape[1] if self.axis == 0 else j


def _as_column(values: Any) -> Any:
    if isinstance(values, (np.ndarray, Broadcast)):
        return values
    return list(values)


def _column_chunks(columns: Sequence[Any], n: int) -> Iterator[list[list[Any]]]:
    """Rows in chunks of :data:`_CHUNK`, as Python scalars (floats stay floats)."""
    for start in range(0, n, _CHUNK):
        stop = min(start + _CHUNK, n)
        parts = []
        for col in columns:
            part = col[start:stop]
            parts.append(part.tolist() if isinstance(part, np.ndarray) else list(part))
        yield [list(r) for r in zip(*parts, strict=True)]


class Records:
    """A JSON list of records ``{name: value}`` from equal-length columns, written one record
    at a time by :func:`write_json_stream`.

    Examples
    --------
    >>> len(Records({"a": np.array([1.0, 2.0])}))
    2
    """

    def __init__(self, columns: Mapping[str, Any]) -> None:
        self.columns = {
            k: v if isinstance(v, Broadcast) else np.asarray(v) for k, v in columns.items()
        }
        self.n = len(next(iter(self.columns.values()))) if self.columns else 0

    def __len__(self) -> int:
        return self.n


def _nonfinite_where(obj: Any, path: str) -> str | None:
    """The path of the first non-finite float in ``obj``, or ``None``."""
    if isinstance(obj, Broadcast):
        j = obj.first_nonfinite()
        return None if j is None else f"{path}[{j}]"
    if isinstance(obj, Records):
        for k, col in obj.columns.items():
            if isinstance(col, Broadcast):
                j = col.first_nonfinite()
                if j is not None:
                    return f"{path}[{j}].{k}"
            elif col.dtype.kind in "fc" and not bool(np.all(np.isfinite(col))):
                j = int(np.argmax(~np.isfinite(col)))
                return f"{path}[{j}].{k}"
        return None
    if isinstance(obj, (float, np.floating)):
        return None if math.isfinite(float(obj)) else path
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind in "fc" and not bool(np.all(np.isfinite(obj))):
            return path
        if obj.dtype.kind == "O":
            return _nonfinite_where(obj.tolist(), path)
        return None
    if isinstance(obj, Mapping):
        for k, v in obj.items():
            where = _nonfinite_where(v, f"{path}.{k}" if path else str(k))
            if where is not None:
                return where
        return None
    if isinstance(obj, (list, tuple)):
        for j, v in enumerate(obj):
            where = _nonfinite_where(v, f"{path}[{j}]")
            if where is not None:
                return where
    return None


def require_finite(obj: Any, what: str) -> None:
    """Raise :class:`InternalError` at the first non-finite float of ``obj`` (a payload, a
    column), so that a command can check its output before it writes any file."""
    where = _nonfinite_where(obj, "")
    if where is not None:
        raise InternalError(
            f"internal error: {what} {where or 'value'} is not finite (inf or NaN); nothing "
            "was printed"
        )


def _json_scalar(value: Any) -> str:
    """What :func:`json.dumps` writes for a Python value from ``tolist()``, sooner."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    return json.dumps(value, allow_nan=False)


def _plain(value: Any) -> Any:
    """NumPy values as the Python ones :mod:`json` writes (``default`` of :func:`json.dumps`)."""
    if isinstance(value, (np.ndarray, np.generic)):
        return value.tolist()
    raise TypeError(f"Object of type {type(value).__name__} is not JSON serializable")


def write_json_stream(obj: Any, out: TextIO, indent: int = 0) -> None:
    """Write ``obj`` as JSON laid out like ``json.dumps(obj, indent=2)``.

    Numeric 1-D arrays (``solve``'s columns, up to 2 000 000 grains; ``fit``'s points) and
    :class:`Records` (``kj``'s rows) are written in chunks, so a large payload is never one
    string; everything else goes through :func:`json.dumps`.  Call :func:`require_finite`
    first, for the path of a non-finite number.

    Examples
    --------
    >>> import io
    >>> buf = io.StringIO()
    >>> write_json_stream({"a": np.array([1.5, 2.0]), "b": "x"}, buf)
    >>> json.loads(buf.getvalue())
    {'a': [1.5, 2.0], 'b': 'x'}
    """
    pad = " " * (indent + 2)
    if isinstance(obj, Mapping) and obj:  # its values may hold Records
        out.write("{")
        for j, (k, v) in enumerate(obj.items()):
            out.write(("," if j else "") + "\n" + pad + json.dumps(str(k)) + ": ")
            write_json_stream(v, out, indent + 2)
        out.write("\n" + " " * indent + "}")
        return
    if isinstance(obj, np.ndarray) and obj.ndim == 1 and obj.dtype.kind in "fiub" and obj.size:
        out.write("[")
        for start in range(0, obj.size, _CHUNK):
            part = obj[start : start + _CHUNK].tolist()
            sep = ",\n" + pad
            out.write(("," if start else "") + "\n" + pad + sep.join(map(_json_scalar, part)))
        out.write("\n" + " " * indent + "]")
        return
    if isinstance(obj, Records) and len(obj):
        inner = " " * (indent + 4)
        keys = [json.dumps(str(k)) for k in obj.columns]
        out.write("[")
        first = True
        for start in range(0, obj.n, _CHUNK):
            parts = [c[start : start + _CHUNK].tolist() for c in obj.columns.values()]
            pieces = []
            for row in zip(*parts, strict=True):
                fields = ",\n".join(
                    f"{inner}{k}: {_json_scalar(v)}" for k, v in zip(keys, row, strict=True)
                )
                pieces.append(
                    ("" if first else ",") + "\n" + pad + "{\n" + fields + "\n" + pad + "}"
                )
                first = False
            out.write("".join(pieces))
        out.write("\n" + " " * indent + "]")
        return
    text = json.dumps(
        [] if isinstance(obj, Records) else obj, indent=2, allow_nan=False, default=_plain
    )
    out.write(text.replace("\n", "\n" + " " * indent))  # JSON strings hold no raw newline


def write_out(text: str) -> None:
    """Write ``text`` to standard output, unless a stop Python swallowed is pending (it is
    raised instead: nothing is printed)."""
    raise_if_interrupted()
    sys.stdout.write(text)


def emit_columns(
    fmt: str,
    names: Sequence[str],
    columns: Sequence[Any],
    payload: Mapping[str, Any],
    header: str = "",
    out: TextIO | None = None,
    digits: int = 10,
) -> None:
    """Stream a table or CSV of ``columns`` (equal-length 1-D arrays), or ``payload`` as JSON.

    Every float is checked to be finite before anything is written (see the module
    docstring); the table is right-aligned from a first pass over the cells' widths, its
    floats shown with ``digits`` significant digits (CSV: 17, exact).
    """
    stream = sys.stdout if out is None else out
    if fmt not in FORMATS:
        raise ParameterError(f"format must be one of {', '.join(FORMATS)} (got {fmt!r})")
    raise_if_interrupted()  # a stop Python swallowed: nothing is printed
    if fmt == "json":
        require_finite(payload, "the JSON field")
        write_json_stream(payload, stream)
        stream.write("\n")
        return
    cols = [_as_column(c) for c in columns]
    n = len(cols[0]) if cols else 0
    if any(len(c) != n for c in cols):
        raise InternalError("internal error: output columns of different lengths")
    for name, col in zip(names, cols, strict=True):
        require_finite(col, f"the column {name} at row")
    if fmt == "csv":
        w = csv.writer(stream, lineterminator="\n")
        w.writerow(names)
        for chunk in _column_chunks(cols, n):
            w.writerows([[_fmt(v, 17) for v in r] for r in chunk])
        return
    widths = [len(c) for c in names]
    for chunk in _column_chunks(cols, n):
        for r in chunk:
            for j, v in enumerate(r):
                widths[j] = max(widths[j], len(_fmt(v, digits)))
    if header:
        stream.write(header + "\n")
    stream.write("  ".join(c.rjust(w) for c, w in zip(names, widths, strict=True)).rstrip() + "\n")
    for chunk in _column_chunks(cols, n):
        stream.write(
            "".join(
                "  ".join(_fmt(v, digits).rjust(w) for v, w in zip(r, widths, strict=True)) + "\n"
                for r in chunk
            )
        )


def emit(
    fmt: str,
    columns: Sequence[str],
    rows: Iterable[Sequence[Any]],
    payload: Mapping[str, Any],
    header: str = "",
    out: TextIO | None = None,
    digits: int = 10,
) -> None:
    """Write ``rows`` as a table or CSV, or ``payload`` as JSON, to ``out`` (standard output).

    The rows are transposed into columns and written by :func:`emit_columns` (finite numbers
    only, streamed).

    Examples
    --------
    >>> emit("csv", ["a", "b"], [[1, 0.5]], {})
    a,b
    1,0.5

    A cell without a value (an unbounded maximum) is ``none``, in every table and CSV:

    >>> emit("csv", ["a", "max"], [[1, None]], {})
    a,max
    1,none
    """
    if fmt == "json":
        emit_columns(fmt, columns, [], payload, header, out)
        return
    rows = list(rows)
    cols: list[list[Any]] = [[r[j] for r in rows] for j in range(len(columns))]
    emit_columns(fmt, columns, cols, payload, header, out, digits)


def emit_properties(fmt: str, properties: Mapping[str, Any]) -> None:
    """``properties`` as a table or CSV of ``property,value`` rows (lists and mappings as
    text), or as JSON."""
    rows = [[k, str(v) if isinstance(v, (dict, list)) else v] for k, v in properties.items()]
    emit(fmt, ["property", "value"], rows, properties)
