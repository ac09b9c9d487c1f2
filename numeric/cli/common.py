"""Shared argument types and output writers of the command line."""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
from collections.abc import Mapping, Sequence
from typing import Any

from mumodel.numeric.errors import ParameterError

__all__ = [
    "FORMATS",
    "add_apparent_argument",
    "emit",
    "finite_float",
    "float_list",
    "nonneg_float",
    "positive_int",
    "render_table",
    "seed_int",
]

FORMATS = ("table", "csv", "json")


def add_apparent_argument(p: argparse.ArgumentParser) -> None:
    """``--apparent normal|vertical`` (see ``mumodel.numeric.result.APPARENT_MASS_CONVENTIONS``)."""
    p.add_argument(
        "--apparent",
        choices=("normal", "vertical"),
        default="normal",
        help="apparent mass as the normal force P (default) or the vertical load theta P",
    )


def finite_float(name: str) -> Any:
    """argparse type: a finite float; the error names ``name``."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number (got {text!r})") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{name} must be a finite number (got {text!r})")
        return value

    return parse


def nonneg_float(name: str) -> Any:
    """argparse type: a finite float >= 0."""
    base = finite_float(name)

    def parse(text: str) -> float:
        value = float(base(text))
        if value < 0:
            raise argparse.ArgumentTypeError(f"{name} must be >= 0 (got {text})")
        return value

    return parse


def positive_int(name: str, maximum: int | None = None, minimum: int = 1) -> Any:
    """argparse type: an integer >= ``minimum`` (default 1) and <= ``maximum``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{name} must be a positive integer (got {text!r})"
            ) from None
        if value < minimum or (maximum is not None and value > maximum):
            hi = f", <= {maximum}" if maximum is not None else ""
            raise argparse.ArgumentTypeError(
                f"{name} must be an integer >= {minimum}{hi} (got {text})"
            )
        return value

    return parse


def seed_int(name: str) -> Any:
    """argparse type: an integer >= 0 (a random seed)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{name} must be an integer >= 0 (got {text!r})"
            ) from None
        if value < 0:
            raise argparse.ArgumentTypeError(f"{name} must be an integer >= 0 (got {text})")
        return value

    return parse


def float_list(name: str) -> Any:
    """argparse type: ``a,b,c`` or ``START:STOP:NUM`` (NUM points, both ends included)."""
    base = finite_float(name)

    def parse(text: str) -> list[float]:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise argparse.ArgumentTypeError(
                    f"{name} range must be START:STOP:NUM (got {text!r})"
                )
            start, stop = float(base(parts[0])), float(base(parts[1]))
            num = positive_int(f"{name} NUM", 10_000_000)(parts[2])
            if num == 1:
                return [start]
            step = (stop - start) / (num - 1)
            return [start + j * step for j in range(num)]
        items = text.split(",")
        if not text.strip():
            raise argparse.ArgumentTypeError(f"{name} must list at least one number")
        if any(not s.strip() for s in items):
            raise argparse.ArgumentTypeError(
                f"{name} must be numbers separated by commas (empty item in {text!r})"
            )
        return [float(base(s.strip())) for s in items]

    return parse


def _fmt(value: Any, digits: int = 10) -> str:
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return str(value)


def render_table(columns: Sequence[str], rows: Sequence[Sequence[Any]], digits: int = 10) -> str:
    """Right-aligned plain-text table.

    Examples
    --------
    >>> print(render_table(["a", "b"], [[1, 2.5]]))
    a    b
    1  2.5
    """
    cells = [[_fmt(v, digits) for v in row] for row in rows]
    widths = [max(len(c), *(len(r[j]) for r in cells)) for j, c in enumerate(columns)]
    lines = ["  ".join(c.rjust(w) for c, w in zip(columns, widths, strict=True)).rstrip()]
    lines += ["  ".join(v.rjust(w) for v, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join(lines)


def emit(
    fmt: str,
    columns: Sequence[str],
    rows: Sequence[Sequence[Any]],
    payload: Mapping[str, Any],
    header: str = "",
) -> None:
    """Write ``rows`` as a table or CSV, or ``payload`` as JSON, to standard output."""
    if fmt == "json":
        text = json.dumps(payload, indent=2, allow_nan=False)
    elif fmt == "csv":
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(columns)
        w.writerows([[_fmt(v, 17) for v in r] for r in rows])
        text = buf.getvalue().rstrip("\n")
    elif fmt == "table":
        text = (header + "\n" if header else "") + render_table(columns, rows)
    else:
        raise ParameterError(f"format must be one of {', '.join(FORMATS)} (got {fmt!r})")
    sys.stdout.write(text + "\n")
